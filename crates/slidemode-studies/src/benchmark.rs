//! benchmark: eight acceleration-level laws on six plants, each continuous and sampled at 1 ms
//! with sensor noise (`scripts/gen-benchmark` writes the runs from the shipped scenarios), with
//! the standard metrics in one table and the orderings the literature states checked.

use serde_json::json;
use slidemode_plot::{Figure, Panel, Series};

use crate::claims::{Claim, Verdict};
use crate::measure::{metrics, num};
use crate::registry::StudyDef;
use crate::runner::{Options, Run};

/// The plants, in table order.
const PLANTS: [&str; 6] = [
    "pendulum",
    "two_link_arm",
    "dc_motor_pendulum",
    "double_integrator",
    "surface_vessel",
    "quadrotor",
];
/// The laws, in table order (the implicit form runs sampled only).
const LAWS: [&str; 8] = [
    "pd",
    "relay",
    "relay_tanh",
    "twisting",
    "super_twisting",
    "super_twisting_implicit",
    "smc_linear",
    "smc_fast_terminal",
];
const MODES: [&str; 2] = ["continuous", "sampled"];

/// The study.
pub const STUDY: StudyDef = StudyDef {
    name: "benchmark",
    title: "Benchmark: eight laws on six plants, continuous and sampled",
    citation: "slidemode's own benchmark of its laws on the plants of `plants.md` (P1-P3) and `plants-m2.md` (P6, P11, P13)",
    source: "the benchmark",
    introduction: "Every law acts on accelerations: the controller premultiplies by the plant's input matrix (J for the \
pendulum, M(q) for the arm, J/ku for the DC motor-pendulum, 1 for the double integrator, M R(psi)^T for the vessel, \
diag(m/(c phi c theta), Ixx, Iyy, Izz) for the quadrotor), so one set of gains serves every plant: a PD \
e'' = -25 e - 10 e', a relay of gain 30 on s = e' + 5 e (ideal, and with a tanh layer of width 0.05), twisting \
r1 = 40, r2 = 20, super-twisting on the same surface with Levant's rule for L = 40 (k1 = 1.5 sqrt(L), k2 = 1.1 L), \
explicit and, when sampled, implicit, and the composable smc (equivalent control r'' - Gamma, relay of gain 30, implicit \
when sampled) on the linear surface e' + 5 e and on the fast terminal surface e' + 5 e + 5 sig(e)^1/2. Each plant keeps the references and disturbances of its shipped scenario. \
Continuous: the loop integrated with the law at every RK4 stage and the exact output rate. Sampled: a 1 ms \
zero-order hold, a 1 ms backward difference and uniform sensor noise of 1e-4 sampled at 1 ms. 10 s per run. The \
terms the laws do not model (gravity, Coriolis, friction, the vessel's damping) are disturbances to them.",
    substitutes: "- **Gains.** One acceleration-level tuning for all plants (above), not a per-plant optimum: the table \
compares laws, not tunings; the two-link arm's unmodelled gravity and coupling exceed what these gains reject, and \
every law shows it.\n\
- **Plants.** The shipped scenarios' parameters (the underactuated cart-pole and cranes need laws the catalogue does \
not have yet and are left out; the PMSM has no acceleration-level input matrix).\n\
- **Metrics.** Summed over channels (RMS, IAE, ITAE, energy, total variation per second); settling time and \
overshoot are the worst channel's; all over the whole run, at every step.",
    scenarios: crate::benchmark_scenarios::SCENARIOS,
    evaluate,
    figures,
    full_resolution: &[],
    conventions: &[],
    tables,
};

/// The run `plant__law__mode`, if it exists and finished.
fn run_metrics<'a>(
    runs: &'a [Run],
    plant: &str,
    law: &str,
    mode: &str,
) -> Option<&'a slidemode_sim::Metrics> {
    metrics(runs, &format!("{plant}__{law}__{mode}"))
}

/// Total variation per second of the applied input, summed over channels.
fn total_variation(m: &slidemode_sim::Metrics) -> f64 {
    m.inputs
        .values()
        .map(|u| u.total_variation_per_second)
        .sum()
}

/// The worst channel's time to the band (infinite where a channel never reaches it).
fn time_to_band(m: &slidemode_sim::Metrics) -> f64 {
    m.errors
        .values()
        .map(|e| e.time_to_band.unwrap_or(f64::INFINITY))
        .fold(0.0, f64::max)
}

/// The worst channel's steady-state error.
fn steady_state(m: &slidemode_sim::Metrics) -> f64 {
    m.errors
        .values()
        .map(|e| e.steady_state_max_abs)
        .fold(0.0, f64::max)
}

/// One claim per plant: `measure(a) < measure(b)` in `mode`.
#[allow(clippy::too_many_arguments)]
fn per_plant(
    runs: &[Run],
    id: &str,
    claim: &str,
    source: &str,
    metric: &str,
    (a, b): (&str, &str),
    mode: &str,
    measure: fn(&slidemode_sim::Metrics) -> f64,
    note: &str,
) -> Vec<Claim> {
    PLANTS
        .iter()
        .map(|plant| {
            let pair = run_metrics(runs, plant, a, mode).zip(run_metrics(runs, plant, b, mode));
            let values = pair.map(|(ma, mb)| (measure(ma), measure(mb)));
            let verdict = Verdict::judge(values, |(x, y)| x < y);
            let value = values.map_or(
                serde_json::Value::Null,
                |(x, y)| json!({ a: num(Some(x)), b: num(Some(y)), "ratio": num(Some(x / y)) }),
            );
            // The note explains a failure; a claim that holds needs none.
            let note = if verdict == Verdict::DoesNotHold {
                note
            } else {
                ""
            };
            let details = match values {
                Some((x, y)) => format!("{plant}, {mode}: {a} {x:.4e}, {b} {y:.4e}{note}"),
                None => format!("{plant}, {mode}: a run did not finish"),
            };
            Claim::new(
                &format!("{id}_{mode}_{plant}"),
                claim,
                source,
                metric,
                value,
                verdict,
                details,
            )
        })
        .collect()
}

fn evaluate(runs: &[Run], _options: &Options) -> Vec<Claim> {
    let mut claims = Vec::new();
    for mode in MODES {
        claims.extend(per_plant(
            runs,
            "sta_total_variation_below_relay",
            "The super-twisting law's control is continuous, so its total variation is below the relay's",
            "Levant 1993; Shtessel et al. 2014 (ch. 4)",
            "total_variation_per_second of the applied input, summed over channels",
            ("super_twisting", "relay"),
            mode,
            total_variation,
            "",
        ));
    }
    claims.extend(per_plant(
        runs,
        "implicit_total_variation_below_explicit",
        "Sampled, the implicit discretization of super-twisting chatters less than the explicit one",
        "Acary & Brogliato 2010; Brogliato et al. 2020",
        "total_variation_per_second of the applied input, summed over channels (sampled at 1 ms)",
        ("super_twisting_implicit", "super_twisting"),
        "sampled",
        total_variation,
        ". With measurement noise and a 1 ms backward difference in the loop, the input's variation \
         comes from the noise through the surface, which both forms pass alike",
    ));
    for mode in MODES {
        claims.extend(per_plant(
            runs,
            "sta_steady_state_below_pd",
            "Super-twisting rejects bounded-rate perturbations that a PD of the same bandwidth only attenuates: its steady-state error is below the PD's",
            "Levant 1993; Shtessel et al. 2014 (ch. 4)",
            "steady_state_max_abs of the worst channel over the final window",
            ("super_twisting", "pd"),
            mode,
            steady_state,
            "",
        ));
    }
    for mode in MODES {
        claims.extend(per_plant(
            runs,
            "terminal_surface_faster_than_linear",
            "A fast terminal sliding surface brings the error to the band sooner than the linear one it extends",
            "Man, Paplinski & Wu 1994; Yu & Man 2002",
            "time_to_band of the worst channel (never: infinite), smc with the equivalent control and the same relay",
            ("smc_fast_terminal", "smc_linear"),
            mode,
            time_to_band,
            ". The band is the scenario's; where neither law reaches it, the terminal surface's finite-time \
             sliding cannot show against the perturbation the relay leaves",
        ));
    }
    claims
}

/// One figure per mode: a panel per metric (log10), each law along x, one line per plant
/// (a missing value, e.g. a band never reached, leaves a gap).
fn figures(runs: &[Run]) -> Vec<(String, Figure)> {
    MODES
        .iter()
        .map(|mode| {
            let laws: Vec<&str> = LAWS
                .iter()
                .copied()
                .filter(|l| *mode == "sampled" || *l != "super_twisting_implicit")
                .collect();
            let series = |f: &dyn Fn(&slidemode_sim::Metrics) -> f64| -> Vec<Series> {
                PLANTS
                    .iter()
                    .enumerate()
                    .map(|(k, plant)| {
                        let (x, y): (Vec<f64>, Vec<f64>) = laws
                            .iter()
                            .enumerate()
                            .filter_map(|(i, law)| {
                                run_metrics(runs, plant, law, mode)
                                    .map(|m| (i as f64, f(m).log10()))
                            })
                            .unzip();
                        Series {
                            label: plant.to_string(),
                            x,
                            y,
                            dashed: false,
                            colour: Some(k),
                            markers: false,
                        }
                    })
                    .collect()
            };
            let sum = |f: fn(&slidemode_sim::metrics::ErrorMetrics) -> f64| {
                move |m: &slidemode_sim::Metrics| m.errors.values().map(f).sum::<f64>()
            };
            let worst_settling = |m: &slidemode_sim::Metrics| {
                m.errors
                    .values()
                    .map(|e| e.settling_time.unwrap_or(f64::NAN))
                    .fold(0.0, f64::max)
            };
            let worst_overshoot = |m: &slidemode_sim::Metrics| {
                m.errors.values().map(|e| e.overshoot).fold(0.0, f64::max)
            };
            let energy =
                |m: &slidemode_sim::Metrics| m.inputs.values().map(|u| u.energy).sum::<f64>();
            let short = |l: &str| match l {
                "pd" => "PD",
                "relay" => "relay",
                "relay_tanh" => "tanh",
                "twisting" => "twist",
                "super_twisting" => "STA",
                "super_twisting_implicit" => "STA-i",
                "smc_linear" => "lin",
                "smc_fast_terminal" => "FTSM",
                _ => "?",
            };
            let panels = vec![
                ("RMS error", series(&sum(|e| e.rms))),
                ("IAE", series(&sum(|e| e.iae))),
                ("ITAE", series(&sum(|e| e.itae))),
                ("settle [s]", series(&worst_settling)),
                ("overshoot", series(&worst_overshoot)),
                ("energy", series(&energy)),
                ("TV [u/s]", series(&total_variation)),
            ]
            .into_iter()
            .enumerate()
            .map(|(i, (y_label, mut series))| {
                // One legend, on the first panel: every panel has the same plants in the same
                // colours, and a legend per panel would hide the same laws seven times.
                if i > 0 {
                    series.iter_mut().for_each(|s| s.label.clear());
                }
                Panel {
                    y_label: y_label.into(),
                    series,
                }
            })
            .collect::<Vec<_>>();
            let figure = Figure {
                title: format!("benchmark, {mode}: log10 of each metric"),
                x_label: format!(
                    "law: {}",
                    laws.iter()
                        .enumerate()
                        .map(|(i, l)| format!("{i} {}", short(l)))
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
                height: 110 + 200 * panels.len() as u32,
                panels,
                width: 1100,
                shade: None,
                zoom: None,
            };
            (format!("ranking_{mode}"), figure)
        })
        .collect()
}

fn cell(v: Option<f64>) -> String {
    match v {
        Some(x) if x.is_finite() => format!("{x:.4}"),
        _ => "—".into(),
    }
}

/// The metrics of every run in one table.
fn tables(runs: &[Run]) -> String {
    let mut s = String::from(
        "## All runs\n\nSummed over channels (settling time and overshoot: the worst channel; — when not reached).\n\n\
| plant | law | mode | RMS | IAE | ITAE | settling [s] | overshoot | energy | total variation [/s] |\n\
|---|---|---|---|---|---|---|---|---|---|\n",
    );
    for plant in PLANTS {
        for law in LAWS {
            for mode in MODES {
                let Some(m) = run_metrics(runs, plant, law, mode) else {
                    continue;
                };
                let sum = |f: &dyn Fn(&slidemode_sim::metrics::ErrorMetrics) -> f64| {
                    m.errors.values().map(f).sum::<f64>()
                };
                let settling = m
                    .errors
                    .values()
                    .map(|e| e.settling_time)
                    .try_fold(0.0_f64, |acc, t| t.map(|t| acc.max(t)));
                let overshoot = m.errors.values().map(|e| e.overshoot).fold(0.0, f64::max);
                let energy: f64 = m.inputs.values().map(|u| u.energy).sum();
                s.push_str(&format!(
                    "| {plant} | {law} | {mode} | {} | {} | {} | {} | {} | {} | {} |\n",
                    cell(Some(sum(&|e| e.rms))),
                    cell(Some(sum(&|e| e.iae))),
                    cell(Some(sum(&|e| e.itae))),
                    cell(settling),
                    cell(Some(overshoot)),
                    cell(Some(energy)),
                    cell(Some(total_variation(m))),
                ));
            }
        }
    }
    s
}
