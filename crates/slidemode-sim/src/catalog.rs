//! Everything a scenario can name, with one line each (`slidemode list`).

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

/// One key of a kind's table: what `slidemode list KIND` prints and `slidemode new KIND` writes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct KeyDoc {
    /// The key, e.g. `k1`.
    pub name: &'static str,
    /// Its TOML type, e.g. `number`, `list` (one number per plant output), `string`.
    pub ty: &'static str,
    /// SI unit, ASCII (`-` for dimensionless; `depends` where it follows the plant's units).
    pub unit: &'static str,
    /// `None`: required; `Some(v)`: the default, as TOML or in words.
    pub default: Option<&'static str>,
    /// Admissible values, e.g. `> 0`, `(0, 1)`, `explicit_euler | implicit_euler`.
    pub range: &'static str,
    /// One line: the symbol and its role, with its source.
    pub doc: &'static str,
    /// A valid TOML value for a template (`slidemode new`).
    pub example: &'static str,
}

impl KeyDoc {
    /// A key the table must give.
    pub const fn required(
        name: &'static str,
        ty: &'static str,
        unit: &'static str,
        range: &'static str,
        doc: &'static str,
        example: &'static str,
    ) -> Self {
        KeyDoc {
            name,
            ty,
            unit,
            default: None,
            range,
            doc,
            example,
        }
    }
    /// A key with a default.
    pub const fn optional(
        name: &'static str,
        ty: &'static str,
        unit: &'static str,
        default: &'static str,
        range: &'static str,
        doc: &'static str,
        example: &'static str,
    ) -> Self {
        KeyDoc {
            name,
            ty,
            unit,
            default: Some(default),
            range,
            doc,
            example,
        }
    }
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
/// ([`crate::laws::LAWS`]) after the plants and the registered derivative sources
/// ([`crate::kinds::derivatives::DERIVATIVES`]) before their discretizations.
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
    let split = CATALOG
        .iter()
        .rposition(|e| e.key == "plant.kind")
        .map_or(0, |i| i + 1);
    let mut all = CATALOG[..split].to_vec();
    all.extend(laws);
    all.extend_from_slice(&CATALOG[split..]);
    // The registered derivative sources, before their discretizations.
    let derivatives = crate::kinds::derivatives::DERIVATIVES
        .iter()
        .map(|d| Entry {
            key: "derivative.kind",
            kind: d.name,
            summary: d.summary,
            keys: d.keys,
            documented: true,
        });
    let at = all
        .iter()
        .position(|e| e.key == "derivative.discretization")
        .unwrap_or(all.len());
    all.splice(at..at, derivatives);
    // The plain serde tables: keys generated from their definitions (`table_keys`).
    use crate::table_keys::{
        DYNAMICS_KEYS, INPUT_GAIN_KEYS, NOISE_KEYS, PLANT_KEYS, SIGNAL_KEYS, TABLE_KEYS,
    };
    for e in all.iter_mut() {
        let source: &[(&str, &[KeyDoc])] = match e.key {
            "plant.kind" => PLANT_KEYS,
            "reference/disturbance/signal kind" | "reference kind" => SIGNAL_KEYS,
            "sensor.noise.kind" => NOISE_KEYS,
            "actuator.dynamics.kind" => DYNAMICS_KEYS,
            "controller.input_gain.kind" => INPUT_GAIN_KEYS,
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
    all
}

/// The kinds besides the laws and the derivative sources, grouped by key (see [`catalog`]).
#[rustfmt::skip]
pub const CATALOG: &[Entry] = &[
    e("type", "closed_loop", "a plant in closed loop (the default)"),
    e("type", "differentiation", "open-loop study: a test signal through a sensor, several [[differentiator]]s side by side"),
    e("plant.kind", "pendulum", "P1 damped pendulum, seed 000 (42); input torque [N m], disturbance eta [rad/s^2]"),
    e("plant.kind", "two_link_arm", "P2 planar two-link arm, seed 000 (49)-(51); torques [N m], disturbance p(t) [N m]"),
    e("plant.kind", "electropneumatic_actuator", "P4 electropneumatic bench, seeds 002/003: ISO 6358 valves, servo dynamics, stiction; voltage [V], force [N]"),
    e("plant.kind", "hydraulic_manipulator", "P5 2-DOF deep-sea hydraulic manipulator, seed 004: cylinders, flow law, servo valves, end stops; valve commands, torques [N m]"),
    e("plant.kind", "double_integrator", "P6 chain of n integrators (plants-m2), x_n' = u + d; order 1-8 (default 2), output position or full"),
    e("plant.kind", "cart_pole", "P8 inverted pendulum on a cart (plants-m2), Gymnasium's CartPole defaults; force [N], disturbances cart force (matched) and pole torque (unmatched); output both, angle or position"),
    e("plant.kind", "crane", "P9 single-pendulum overhead crane (plants-m2), fixed rope; force [N], disturbances trolley force (matched) and payload force (unmatched); output both, position or angle"),
    e("plant.kind", "double_pendulum_crane", "P10 overhead crane with hook and payload (plants-m2), M(q) q'' = Q; force [N], disturbances trolley force (matched) and payload force (unmatched); output all or position"),
    e("plant.kind", "quadrotor", "P11 quadrotor (plants-m2), '+' rotors, Z-Y-X Euler angles, z up; input wrench or thrusts, output altitude_attitude or pose; input matrix diag(m/(c phi c theta), Ixx, Iyy, Izz)"),
    e("plant.kind", "pmsm", "P12 surface PMSM in the dq frame (plants-m2), BLY171D by default; voltages v_d, v_q [V], load torque [N m]; output currents_and_speed or d_current_and_speed"),
    e("plant.kind", "surface_vessel", "P13 3-DOF surface vessel (Fossen), CyberShip II coefficients by default; body-frame forces [N, N, N m], outputs north, east, heading; input matrix M R(psi)^T"),
    e("plant.kind", "state_space", "P7 linear plant x' = Ax + Bu + Ed, y = Cx + Du from matrices (rows); up to 12 states, 6 inputs/outputs/disturbances"),
    e("plant.kind", "external", "a plant whose equations a program supplies (Python: slidemode.CallablePlant); states, inputs, outputs (state indices), disturbances, initial_state"),
    e("plant.kind", "dc_motor_pendulum", "P3 DC motor-pendulum, seed 001 (1)-(4); input voltage [V], load Z/J [rad/s^2]"),
    e("controller.input_gain.kind", "plant", "premultiply by the plant's nominal input matrix (J, M(q), J/ku), seed 000"),
    e("controller.input_gain.kind", "constant", "premultiply each channel by a constant gain"),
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
    e("sensor.noise.kind", "uniform", "uniform noise in [-amplitude, amplitude), held at its sample time, seeded"),
    e("sensor.noise.kind", "gaussian", "Gaussian noise with std_dev, held at its sample time, seeded"),
    e("actuator.dynamics.kind", "first_order", "1/(tau s + 1)"),
    e("actuator.dynamics.kind", "second_order", "wn^2/(s^2 + 2 zeta wn s + wn^2)"),
    e("simulation.integrator", "rk4", "classic fourth-order Runge-Kutta (the papers' convention)"),
    e("simulation.integrator", "euler", "explicit Euler"),
    e("assumptions", "disturbance_bound", "|w| <= d0 (B1) or |c| <= C (C3), for slidemode check"),
    e("assumptions", "uncertainty_bound", "r of C8 (|w| <= r), default disturbance_bound"),
    e("assumptions", "disturbance_rate_bound", "|delta'| <= C (C4), for slidemode check"),
    e("assumptions", "lipschitz", "|f''| <= L of the differentiated signal (A1), for slidemode check"),
    e("assumptions", "input_gain_min/max", "phi_m, phi_M of the sliding dynamics (C3), default 1"),
    e("assumptions", "observer_p", "p in (0, 1) of the B1 gain rule"),
];
