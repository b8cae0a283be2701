//! Everything a scenario can name, with one line each (`slidemode list`).

pub use crate::keys::KeyDoc;

/// One nameable kind.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Entry {
    /// The scenario key that selects it, e.g. `plant.kind`.
    pub key: &'static str,
    /// The value, e.g. `pendulum`.
    pub kind: &'static str,
    /// What it is, with its source.
    pub summary: &'static str,
    /// Its keys.
    pub keys: &'static [KeyDoc],
    /// Whether `keys` is its documentation (false: not documented per key yet).
    pub documented: bool,
}

const fn e(key: &'static str, kind: &'static str, summary: &'static str) -> Entry {
    Entry {
        key,
        kind,
        summary,
        keys: &[],
        documented: false,
    }
}

/// Every nameable kind, grouped by key: [`CATALOG`] with the registered laws
/// ([`crate::laws::LAWS`]) and input gains after the plants, and the registered sensor noise
/// and actuator dynamics ([`crate::kinds`]) before the integrators.
pub fn catalog() -> &'static [Entry] {
    static ALL: std::sync::OnceLock<Vec<Entry>> = std::sync::OnceLock::new();
    ALL.get_or_init(build_catalog)
}

fn build_catalog() -> Vec<Entry> {
    let mut laws = Vec::new();
    for l in crate::laws::LAWS {
        laws.push(Entry {
            key: "controller.law.kind",
            kind: l.name,
            summary: l.summary,
            keys: l.keys,
            documented: true,
        });
    }
    for l in crate::laws::LAWS {
        for nested in l.nested {
            // `controller.law.smc.surface.kind`, built once per process.
            let key: &'static str = Box::leak(
                format!("controller.law.{}.{}.kind", l.name, nested.key).into_boxed_str(),
            );
            for (kind, summary, keys) in nested.kinds {
                laws.push(Entry {
                    key,
                    kind,
                    summary,
                    keys,
                    documented: true,
                });
            }
        }
    }
    // The plants after the scenario types, then the laws, then the rest.
    let split = CATALOG
        .iter()
        .rposition(|e| e.key == "type")
        .map_or(0, |i| i + 1);
    let mut all = CATALOG[..split].to_vec();
    all.extend(crate::kinds::plants::PLANTS.iter().map(|p| Entry {
        key: "plant.kind",
        kind: p.name,
        summary: p.summary,
        keys: p.keys,
        documented: true,
    }));
    all.extend(laws);
    all.extend_from_slice(&crate::kinds::input_gains::LISTED);
    all.extend_from_slice(&CATALOG[split..]);
    // The measurement and actuation stages' kinds, before the integrators.
    let stages = all
        .iter()
        .position(|e| e.key == "simulation.integrator")
        .unwrap_or(all.len());
    all.splice(
        stages..stages,
        [
            crate::kinds::noise::NOISES,
            crate::kinds::actuator_dynamics::DYNAMICS,
        ]
        .concat(),
    );
    // The plain serde tables: keys generated from their definitions (`table_keys`).
    use crate::table_keys::{SIGNAL_KEYS, TABLE_KEYS};
    for e in all.iter_mut() {
        let source: &[(&str, &[KeyDoc])] = match e.key {
            "reference/disturbance/signal kind" | "reference kind" => SIGNAL_KEYS,
            _ => continue,
        };
        if let Some((_, keys)) = source.iter().find(|(k, _)| *k == e.kind) {
            e.keys = keys;
            e.documented = true;
        }
    }
    for (table, keys) in TABLE_KEYS {
        all.push(Entry {
            key: "table",
            kind: table,
            summary: match *table {
                "scenario" => "the file's top level: schema_version, name, seed and the tables",
                "simulation" => "[simulation]: integrator, step, duration, divergence bound",
                "sensor" => "[sensor]: noise, quantization, sampling and delay of the measurement",
                "actuator" => "[actuator]: saturation, rate limit and dynamics of the input",
                "controller" => {
                    "[controller]: sampling, input gain, the law, pre-feedback, compensation"
                }
                "metrics" => "[metrics]: window, band, final window, chattering cutoff",
                "output" => "[output]: decimation of the record",
                "assumptions" => {
                    "[assumptions]: the bounds `slidemode check` evaluates conditions against"
                }
                _ => "a scenario table",
            },
            keys,
            documented: true,
        });
    }
    for e in all.iter_mut().filter(|e| e.key == "derivative.kind") {
        if let Some((_, keys)) = crate::derivative_keys::DERIVATIVE_KEYS
            .iter()
            .find(|(k, _)| *k == e.kind)
        {
            e.keys = keys;
            e.documented = true;
        }
    }
    all
}

/// The kinds besides the laws, grouped by key (see [`catalog`]).
#[rustfmt::skip]
pub const CATALOG: &[Entry] = &[
    e("type", "closed_loop", "a plant in closed loop (the default)"),
    e("type", "differentiation", "open-loop study: a test signal through a sensor, several [[differentiator]]s side by side"),
    e("derivative.kind", "measured", "exact output rate from the plant state (idealized velocity sensor)"),
    e("derivative.kind", "backward_difference", "A4 backward difference d_k = (e_k - e_{k-1})/Ts, held (seed 000's Euler derivation)"),
    e("derivative.kind", "filtered_derivative", "A4 filtered derivative s/(tau s + 1); continuous, or Tustin with sample_time"),
    e("derivative.kind", "super_twisting", "A1 super-twisting differentiator (Levant 1998); k1, k2 or lipschitz; estimate z1 or z0_rate"),
    e("derivative.kind", "levant", "A2 arbitrary-order Levant differentiator, order 1..5, published lambdas"),
    e("derivative.kind", "super_twisting_observer", "B1 super-twisting observer (DFL 2005, seed 001 (12)), model -f0 x2 + b u; acts on y"),
    e("derivative.kind", "disturbance_observer", "O1 nonlinear disturbance observer (Chen et al. 2000) on the output rate, model x'' = -damping x' + input_gain u: bandwidth; the rate passes through, d-hat feeds controller.disturbance_compensation"),
    e("derivative.kind", "high_gain_observer", "O2 high-gain observer (Khalil-Praly 2014) on y, model x2' = b u: epsilon, alpha (2, 1), input_gain, estimate_limit (the peaking remedy); continuous or Tustin"),
    e("derivative.discretization", "explicit_euler", "x+ = x + h f(x): chatters numerically at the sample rate"),
    e("derivative.discretization", "implicit_euler", "A1 closed-form implicit Euler (set-valued sign): chattering-free"),
    e("derivative.discretization", "taylor_augmented", "A2 explicit with Taylor terms (Livne & Levant 2014): keeps continuous accuracy"),
    e("reference/disturbance/signal kind", "constant", "a constant value"),
    e("reference/disturbance/signal kind", "step", "initial before `time`, final after"),
    e("reference/disturbance/signal kind", "ramp", "slope * max(t - start, 0)"),
    e("reference/disturbance/signal kind", "sine", "offset + amplitude sin(angular_frequency t + phase)"),
    e("reference/disturbance/signal kind", "square", "offset +/- amplitude with a period"),
    e("reference/disturbance/signal kind", "chirp", "amplitude sin(w0 t + beta t^2/2 + phase)"),
    e("reference/disturbance/signal kind", "polynomial", "sum c_j t^j"),
    e("reference/disturbance/signal kind", "piecewise_polynomial", "polynomial pieces in local time t - start"),
    e("reference/disturbance/signal kind", "sum", "sum of signals"),
    e("reference kind", "third_order_filter", "xr''' + 3a xr'' + 3a^2 xr' + a^3 xr = a^3 rho(t), aguilar2012 section 2"),
    e("simulation.integrator", "rk4", "classic fourth-order Runge-Kutta (the papers' convention)"),
    e("simulation.integrator", "euler", "explicit Euler"),
    e("assumptions", "disturbance_bound", "|w| <= d0 (B1) or |c| <= C (C3), for slidemode check"),
    e("assumptions", "uncertainty_bound", "r of C8 (|w| <= r), default disturbance_bound"),
    e("assumptions", "disturbance_rate_bound", "|delta'| <= C (C4), for slidemode check"),
    e("assumptions", "lipschitz", "|f''| <= L of the differentiated signal (A1), for slidemode check"),
    e("assumptions", "input_gain_min/max", "phi_m, phi_M of the sliding dynamics (C3), default 1"),
    e("assumptions", "observer_p", "p in (0, 1) of the B1 gain rule"),
];
