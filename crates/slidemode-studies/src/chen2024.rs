//! chen2024: "Practical Finite-Time Observer-Based Adaptive Backstepping Super-Twisting Sliding
//! Mode Control for Deep-Sea Hydraulic Manipulator" (Chen et al., IEEE, 2024–25), seed 004.

use std::fmt::Write;

use serde_json::{json, Value};
use slidemode_core::controllers::backstepping_super_twisting::HydraulicModel;
use slidemode_plants::HydraulicManipulator;
use slidemode_sim::laws::backstepping_super_twisting::BacksteppingSuperTwisting;
use slidemode_sim::laws::pid::Pid;
use slidemode_sim::scenario::HydraulicManipulatorSpec;
use slidemode_sim::Scenario;

use crate::claims::{Claim, Verdict};
use crate::measure::{convergence_time, max_abs_difference_after, metrics, num, run, series};
use crate::plots::{figure, line, panel};
use crate::registry::StudyDef;
use crate::runner::{Options, Run};

macro_rules! scenario {
    ($name:literal) => {
        (
            $name,
            include_str!(concat!(
                "../../../scenarios/studies/chen2024/",
                $name,
                ".toml"
            )),
        )
    };
}

const SCENARIOS: &[(&str, &str)] = &[
    scenario!("case1_pfto_abstc"),
    scenario!("case1_eso_abstc"),
    scenario!("case1_abstc"),
    scenario!("case1_pid"),
    scenario!("case2_pfto_abstc"),
    scenario!("case2_eso_abstc"),
    scenario!("case2_abstc"),
    scenario!("case2_pid"),
    scenario!("case1_pfto_abstc_implicit"),
    scenario!("case1_eso_abstc_implicit"),
    scenario!("case1_abstc_implicit"),
    scenario!("case2_pfto_abstc_implicit"),
    scenario!("case2_eso_abstc_implicit"),
    scenario!("case2_abstc_implicit"),
    scenario!("design_case1_pfto_abstc"),
    scenario!("design_case1_eso_abstc"),
    scenario!("design_case1_abstc"),
    scenario!("design_case1_pid"),
    scenario!("design_case2_pfto_abstc"),
    scenario!("design_case2_eso_abstc"),
    scenario!("design_case2_abstc"),
    scenario!("design_case2_pid"),
    scenario!("sens_pfto_levant_l200"),
    scenario!("sens_pfto_integral_1"),
    scenario!("sens_pfto_sigma_modification_1"),
    scenario!("sens_pfto_initial_pressure_1pa"),
    scenario!("sens_pfto_internal_leakage"),
    scenario!("sens_pid_internal_leakage"),
    scenario!("sens_pfto_box_30"),
    scenario!("sens_pfto_links_plus30"),
    scenario!("sens_pfto_spec_valve"),
    scenario!("sens_pid_spec_valve"),
    scenario!("sens_pfto_theta1_adaptation_only"),
    scenario!("sens_pfto_sampled_0.1ms"),
    scenario!("sens_pfto_gains_div10"),
];

/// The study.
pub const STUDY: StudyDef = StudyDef {
    name: "chen2024",
    title: "PFTO-based adaptive backstepping super-twisting control of a deep-sea hydraulic manipulator (Chen et al. 2024)",
    citation: "Chen et al., \"Practical Finite-Time Observer-Based Adaptive Backstepping Super-Twisting Sliding Mode Control for Deep-Sea Hydraulic Manipulator\", IEEE, 2024–25 (seed 004)",
    source: "the paper",
    introduction: "The 2-DOF deep-sea hydraulic manipulator P5 (rotary joint about the vertical, pitch joint; one valve-controlled \
cylinder per joint; second-order servo valves; Coulomb and viscous friction, quadratic drag and 2 sin(0.5t) N m of external torque) \
tracks q1d = 0.35 sin(ωt), q2d = −0.35 sin(ωt) with ω = 0.6 rad/s (Case 1) and 1.25 rad/s (Case 2), sampled at 5 ms, under four \
controllers with the paper's printed gains: C1 PFTO-ABSTC (C9 with the practical finite-time observers B3), C2 ESO-ABSTC (C9 with \
the ESOs B2), C3 ABSTC (no disturbance compensation) and C4 PID. Velocity comes from the A1 differentiator (seed 004 (2)); θ1…θ3 \
are adapted with the projection law (11)–(12), (31). The paper's numbers come from hardware; this is a simulation replica on a \
substitute plant, so orders of magnitude are compared, and the rankings are the claims. Three readings run: **printed** (the law \
evaluated at the sampled sliding variables, as written), **implicit** (the sliding terms evaluated at the implicit-Euler s⁺, the \
chattering-free discretization; the paper does not say how it discretizes) and, beyond the paper, a **design** reading that makes \
the loop implementable (below).",
    substitutes: "- **Plant (spec P5 [S]).** Links 15 kg / 0.5 m and 10 kg / 0.4 m, slender rods, added inertia 20 %, drag 2 N m s²/rad², \
Fc = 5 N m, b = 2 N m s, bore 40 mm / rod 20 mm (A = 9.42e-4 m²), V0 = 1.2e-4 m³, lever 0.05 m (stroke ±0.1 m: end stops at ±2 rad), \
Pr = 0.3 MPa, βe = 700 MPa, valve 100 Hz, ζ = 0.7; Ps = 13 MPa (seed 004). Gravity acts on the pitch joint as m2 g r2 cos q2.\n\
- **Valve gain: the one departure from the spec.** The spec's `kq = 1.8e-7 m³/(s√Pa)` per unit u ∈ [−1, 1] makes the paper's PID \
(kp = 75, 225 per rad on the valve command) oscillate with its chamber pressures at their limits (row \
`beyond_sensitivity_pid_spec_valve`: its AME and `plant_projections`, the steps that needed clamping). A P-controlled valve is a \
velocity source, so the paper's PID errors bound its velocity gain: AME ≈ q̇d,max / (kp · Kv) with the paper's AMEs (Tables I–II) \
gives the Kv the paper's bench had (row `paper_pid_valve_gain`, which also lists the spec valve's). The study therefore reads u as the valve voltage, \
±10 V (`valve_range = 10`), with `kq = 1.8e-9 m³/(s√Pa V)`, i.e. the spec valve's full-scale flow divided by ten, reached at \
10 V. Both valves are in the sensitivity rows.\n\
- **Not given by the paper (named, chosen):** integral-manifold gains a1 = a2 = 10 1/s; σ-modification ψ = 1e-3; projection box \
[0.5, 1.5] × the nominal θ with θ̂(0) = 0.8 × nominal (the model's φ's are the plant's; the 20 % error in θ is what adaptation \
must remove); A1 gains ℓ1 = 1.5√L, ℓ2 = 1.1 L with L = 10 rad/s² (above the reference's largest acceleration, 0.35 · 1.25² rad/s²), implicit \
Euler at the 5 ms sample; C3 uses C1's Γ (the paper lists none for it); α2c′ is the backward difference of α2 (spec C9).\n\
- **Units of the printed gains.** k1, k11, k21 are rates [1/s] in any unit system, so h·k11 = 2.5 and h·k21 = 10 at 5 ms whatever \
the paper's units (row `printed_sampling_supports_gains`). Γ is not: in SI the regressors of θ2 and θ3 (φ4 v z3, φ5 u z3, with φ4, φ5 of order 1/V0 and √Ps/V0) are many orders of \
magnitude larger than θ2, θ3, so the printed Γ throw the estimates from bound to bound (rows `*_adaptation_settles`, figure \
`case1_adaptation`).\n\
- **Design reading (beyond the paper).** To see what the printed structure does when the loop can be implemented: sampled at \
0.1 ms, the sliding gains k11, k12, k21, k22 divided by 10, adaptation off (θ̂ frozen at 0.8 × nominal), L = 200 rad/s² \
(the observers read A1's velocity, so it must be fast next to the loop); C4 sampled at 0.1 ms too. These choices follow from \
the sampling and force-slew limits above, not from the claims; rows `beyond_design_*`.\n\
- **Metrics.** AME, MSE (seed 004's: the variance of the error) and SD per joint over the whole 20 s run, from the plant's \
joint angles at every integration step; observer errors from the recorded (1 ms) samples: x̂2 against the true joint velocity, \
x̂3 against the measured pressure force A(P1 − P2); \"converges\" = the time after which the error stays within twice \
its own late maximum; \"late\" = the last 5 s.\n\
- **Paper tables.** Table I labels the pitch joint's last row \"C1\"; it is read as C4 (the other three rows are C1–C3).\n\
- **Leakage.** Seed 004's model has no internal leakage and neither has the plant by default; without it the hydraulic \
resonance is damped only by friction and drag, and C4's rotary joint rings at it (figure `case1_errors`). `internal_leakage` \
is a plant parameter; two sensitivity rows add Cl = 2e-12 m³/(s Pa).\n\
- **Sensitivity.** Each `sens_*` run changes one substitute of `case1_pfto_abstc` (or of `case1_pid`); its row says whether \
C1's Case-1 AME stays within a factor 2. `sens_pfto_initial_pressure_1pa` changes nothing physical: its ratio is the spread \
of the chattering loop's indices under a negligible perturbation, so differences between C1, C2 and C3 in the printed and \
implicit readings that are of that size are not resolved by a single run.",
    scenarios: SCENARIOS,
    evaluate,
    figures,
    full_resolution: &[],
    conventions: &[crate::conventions::Convention {
        id: "degenerate_gain",
        name: "C9's command where its gain θ̂3 φ5 vanishes (both chambers at their bounds in the demanded direction)",
        used: "u = 0",
        alternative: "the printed law's limit, u = ±input_limit in the demanded direction",
        overrides: &[("controller.law.degenerate_gain", "\"limit\"")],
        applies: |name| name.starts_with("case") && !name.contains("pid"),
    }],
    tables,
};

/// `(run stem, label)` of the four controllers.
const CONTROLLERS: [(&str, &str); 4] = [
    ("pfto_abstc", "C1 PFTO-ABSTC"),
    ("eso_abstc", "C2 ESO-ABSTC"),
    ("abstc", "C3 ABSTC"),
    ("pid", "C4 PID"),
];

/// `(output name, label)` of the joints.
const JOINTS: [(&str, &str); 2] = [("q1", "rotary"), ("q2", "pitch")];

/// Seed 004 Tables I and II: `[case][joint][controller] = (AME, MSE, SD)` (hardware results).
const PAPER: [[[(f64, f64, f64); 4]; 2]; 2] = [
    [
        [
            (1.41e-2, 1.57e-5, 4.01e-3),
            (2.44e-2, 4.70e-5, 6.90e-3),
            (2.97e-2, 6.81e-5, 8.35e-3),
            (4.23e-2, 4.99e-4, 2.03e-2),
        ],
        [
            (1.27e-2, 9.37e-6, 3.10e-3),
            (2.26e-2, 3.76e-5, 6.15e-3),
            (2.72e-2, 6.13e-5, 7.81e-3),
            (4.14e-2, 6.10e-4, 2.48e-2),
        ],
    ],
    [
        [
            (1.89e-2, 2.65e-5, 5.10e-3),
            (3.29e-2, 7.85e-5, 8.92e-3),
            (3.96e-2, 1.14e-4, 1.12e-2),
            (6.12e-2, 1.52e-3, 3.90e-2),
        ],
        [
            (1.62e-2, 1.76e-5, 4.20e-3),
            (2.76e-2, 6.51e-5, 8.10e-3),
            (3.67e-2, 9.89e-5, 1.05e-2),
            (7.78e-2, 1.41e-3, 3.64e-2),
        ],
    ],
];

/// The improvements seed 004 prints for C1's maximum error over C2, C3, C4 \[%\], per case.
const PRINTED_IMPROVEMENT: [[f64; 3]; 2] = [[42.21, 52.53, 66.67], [41.30, 50.76, 71.66]];

/// The spec's thresholds for "C1's maximum error is at least … below" C2, C3, C4 \[%\].
const IMPROVEMENT_THRESHOLDS: [f64; 3] = [41.0, 50.0, 66.0];

/// The three readings: `(id prefix, label)`.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Reading {
    Printed,
    Implicit,
    Design,
}

impl Reading {
    fn prefix(self) -> &'static str {
        match self {
            Reading::Printed => "printed",
            Reading::Implicit => "implicit",
            Reading::Design => "beyond_design",
        }
    }
    fn short(self) -> &'static str {
        match self {
            Reading::Printed => "printed",
            Reading::Implicit => "implicit",
            Reading::Design => "design reading",
        }
    }
    fn label(self) -> &'static str {
        match self {
            Reading::Printed => "printed gains, explicit sliding terms, 5 ms",
            Reading::Implicit => "printed gains, implicit sliding terms, 5 ms",
            Reading::Design => "design reading: 0.1 ms, sliding gains / 10, no adaptation",
        }
    }
    /// The run of controller `stem` in `case`.
    fn run(self, case: usize, stem: &str) -> String {
        match (self, stem) {
            (Reading::Design, _) => format!("design_case{case}_{stem}"),
            (Reading::Implicit, s) if s != "pid" => format!("case{case}_{s}_implicit"),
            _ => format!("case{case}_{stem}"),
        }
    }
}

/// `(AME, MSE, SD)` of one joint of one run.
fn indices(runs: &[Run], name: &str, joint: &str) -> Option<(f64, f64, f64)> {
    let e = metrics(runs, name)?.errors.get(joint)?;
    Some((e.ame, e.mse, e.sd))
}

/// `[joint][controller]` indices of a reading and case (`None` where a run is missing).
type Table = [[Option<(f64, f64, f64)>; 4]; 2];

fn table(runs: &[Run], reading: Reading, case: usize) -> Table {
    core::array::from_fn(|j| {
        core::array::from_fn(|c| indices(runs, &reading.run(case, CONTROLLERS[c].0), JOINTS[j].0))
    })
}

/// The table as JSON rows for a claim's value.
fn table_json(t: &Table) -> Value {
    let mut rows = serde_json::Map::new();
    for (j, (joint, _)) in JOINTS.iter().enumerate() {
        let mut r = serde_json::Map::new();
        for (c, (stem, _)) in CONTROLLERS.iter().enumerate() {
            r.insert(
                stem.to_string(),
                match t[j][c] {
                    Some((a, m, s)) => json!({ "ame": a, "mse": m, "sd": s }),
                    None => Value::Null,
                },
            );
        }
        rows.insert(joint.to_string(), Value::Object(r));
    }
    Value::Object(rows)
}

/// `100 (1 − C1/Ck)` of the AME for k = C2, C3, C4, per joint.
fn improvements(t: &Table) -> Option<[[f64; 3]; 2]> {
    let mut out = [[0.0; 3]; 2];
    for j in 0..2 {
        let c1 = t[j][0]?.0;
        for k in 0..3 {
            out[j][k] = 100.0 * (1.0 - c1 / t[j][k + 1]?.0);
        }
    }
    Some(out)
}

/// Late error and convergence time of one observer channel for the PFTO and the ESO:
/// `(late max, time after which the error stays within twice that late max)`.
type ObserverPair = ((f64, Option<f64>), (f64, Option<f64>));

fn observer_pair(
    runs: &[Run],
    pfto: &str,
    eso: &str,
    truth: &str,
    estimate: &str,
    late_from: f64,
) -> Option<ObserverPair> {
    let one = |name: &str| -> Option<(f64, Option<f64>)> {
        let ts = series(runs, name)?;
        let late = max_abs_difference_after(ts, truth, estimate, late_from)?;
        Some((late, convergence_time(ts, truth, estimate, 2.0 * late)))
    };
    Some((one(pfto)?, one(eso)?))
}

fn reading_claims(runs: &[Run], options: &Options, reading: Reading, case: usize) -> Vec<Claim> {
    let mut claims = Vec::new();
    let p = reading.prefix();
    let t = table(runs, reading, case);
    let complete = t.iter().all(|row| row.iter().all(Option::is_some));
    let runs_text = format!(
        "reading: {}; runs {}",
        reading.label(),
        CONTROLLERS
            .iter()
            .map(|(s, _)| reading.run(case, s))
            .collect::<Vec<_>>()
            .join(", ")
    );
    let source = if case == 1 {
        "§IV-B Case 1, Table I"
    } else {
        "§IV-B Case 2, Table II"
    };

    let smallest = complete.then(|| {
        (0..2).all(|j| {
            let row = t[j].map(|x| x.expect("complete"));
            (1..4).all(|c| row[0].0 < row[c].0 && row[0].1 < row[c].1 && row[0].2 < row[c].2)
        })
    });
    claims.push(Claim::new(
        &format!("{p}_case{case}_c1_smallest"),
        &format!("Case {case}: C1 has the smallest AME, MSE and SD on both joints"),
        source,
        "AME, MSE, SD of z1 = q − qd per joint over the run; holds if C1's three are below every other controller's on both joints",
        table_json(&t),
        Verdict::judge(smallest, |b| *b),
        runs_text.clone(),
    ));

    let ranking = complete.then(|| {
        (0..2).all(|j| {
            (0..3).all(|c| t[j][c].expect("complete").0 < t[j][c + 1].expect("complete").0)
        })
    });
    let order: Value = JOINTS
        .iter()
        .enumerate()
        .map(|(j, (joint, _))| {
            let mut idx: Vec<usize> = (0..4).filter(|c| t[j][*c].is_some()).collect();
            idx.sort_by(|a, b| {
                t[j][*a]
                    .expect("filtered")
                    .0
                    .total_cmp(&t[j][*b].expect("filtered").0)
            });
            (
                joint.to_string(),
                json!(idx.iter().map(|c| CONTROLLERS[*c].1).collect::<Vec<_>>()),
            )
        })
        .collect::<serde_json::Map<_, _>>()
        .into();
    claims.push(Claim::new(
        &format!("{p}_case{case}_ranking"),
        &format!("Case {case}: the controllers rank C1 < C2 < C3 < C4 (tracking error)"),
        source,
        "AME per joint; holds if strictly increasing from C1 to C4 on both joints; value: the controllers from smallest to largest AME",
        order,
        Verdict::judge(ranking, |b| *b),
        runs_text.clone(),
    ));

    let imp = improvements(&t);
    let printed = PRINTED_IMPROVEMENT[case - 1];
    claims.push(Claim::new(
        &format!("{p}_case{case}_improvement"),
        &format!("Case {case}: C1's maximum error is at least 41 % below C2's, 50 % below C3's and 66 % below C4's"),
        "abstract; §IV-B",
        "100 (1 − AME_C1/AME_Ck) per joint for k = C2, C3, C4; holds if ≥ 41, 50, 66 on both joints",
        json!({
            "measured": imp.map(|v| json!({ "q1": v[0], "q2": v[1] })),
            "paper_printed_percent": printed,
        }),
        Verdict::judge(imp, |v| {
            v.iter()
                .all(|row| row.iter().zip(IMPROVEMENT_THRESHOLDS).all(|(x, th)| *x >= th))
        }),
        runs_text.clone(),
    ));

    let late_from = options.fast_duration.map_or(15.0, |d| 0.75 * d);
    let c1 = reading.run(case, "pfto_abstc");
    let input = |run: &str, j: usize| {
        metrics(runs, run)
            .and_then(|m| m.inputs.get(["u1", "u2"][j]))
            .map(|c| (c.high_frequency_power_share, c.total_variation_per_second))
    };
    let shares: Option<Vec<f64>> = (0..2).map(|j| input(&c1, j).and_then(|c| c.0)).collect();
    claims.push(Claim::new(
        &format!("{p}_case{case}_c1_chattering_free"),
        &format!("Case {case}: C1's control is chattering-free"),
        "abstract; §I contribution 2",
        "share of the valve command's power above 20 Hz (the references are below 0.2 Hz) per joint; holds if below 1 % on both; \
         value also gives the total variation per second, and C4's for comparison",
        json!({
            "c1_power_share_above_20hz": shares,
            "c1_total_variation_per_s": (0..2).map(|j| num(input(&c1, j).map(|c| c.1))).collect::<Vec<_>>(),
            "c4_power_share_above_20hz": (0..2).map(|j| num(input(&reading.run(case, "pid"), j).and_then(|c| c.0))).collect::<Vec<_>>(),
            "c4_total_variation_per_s": (0..2).map(|j| num(input(&reading.run(case, "pid"), j).map(|c| c.1))).collect::<Vec<_>>(),
        }),
        Verdict::judge(shares, |v| v.iter().all(|x| *x < 0.01)),
        format!("run {c1}"),
    ));
    if reading != Reading::Design {
        let swings = adaptation_swings(runs, &c1, late_from);
        claims.push(Claim::new(
            &format!("{p}_case{case}_adaptation_settles"),
            &format!("Case {case}: the projection adaptation of θ1…θ3 settles inside its bounds"),
            "§III-A (11)–(12), (31); Fig. 6",
            "per joint and parameter, over the last 5 s: swings from one projection bound to the other per second and the share of \
             samples at a bound; holds if every estimate swings less than once per second",
            json!(swings),
            Verdict::judge(swings.as_ref(), |s| {
                s.iter().all(|joint| joint.iter().all(|(rate, _)| *rate < 1.0))
            }),
            format!("run {c1}; bounds from its scenario (theta_min_factor, theta_max_factor × nominal)"),
        ));
    }
    {
        let (c1, c2) = (
            reading.run(case, "pfto_abstc"),
            reading.run(case, "eso_abstc"),
        );
        let mut value = serde_json::Map::new();
        // Per channel: closer (late error), faster (convergence time; `None` when both are at
        // their neighbourhood from the first sample, which cannot rank them).
        let mut verdicts: Vec<Option<(bool, Option<bool>)>> = Vec::new();
        for (joint, _) in JOINTS {
            for (channel, truth, estimate) in [
                (
                    "x2",
                    format!("state.{joint}_rate"),
                    format!("controller.{joint}.velocity_estimate"),
                ),
                (
                    "x3",
                    format!("controller.{joint}.force"),
                    format!("controller.{joint}.force_estimate"),
                ),
            ] {
                let pair = observer_pair(runs, &c1, &c2, &truth, &estimate, late_from);
                verdicts.push(pair.map(|((la, ta), (lb, tb))| {
                    let faster = match (ta, tb) {
                        (Some(a), Some(b)) if a == 0.0 && b == 0.0 => None,
                        (Some(a), Some(b)) => Some(a < b),
                        (Some(_), None) => Some(true),
                        _ => Some(false),
                    };
                    (la < lb, faster)
                }));
                value.insert(
                    format!("{joint}.{channel}"),
                    match pair {
                        Some(((la, ta), (lb, tb))) => json!({
                            "pfto_late_error": la, "pfto_convergence_time": num(ta),
                            "eso_late_error": lb, "eso_convergence_time": num(tb),
                        }),
                        None => Value::Null,
                    },
                );
            }
        }
        claims.push(Claim::new(
            &format!("{p}_case{case}_pfto_vs_eso"),
            &format!("Case {case}: the PFTO estimates converge to a bounded neighbourhood faster and closer than the ESO's"),
            "§IV-B, Figs. 7–8, 11–12",
            "per joint and channel (x̂2 vs the true velocity, x̂3 vs A(P1 − P2)), C1's PFTO vs C2's ESO in their own loops: \
             late max error (last 5 s) and the time after which the error stays within twice its own late max \
             (its bounded neighbourhood); holds if the PFTO's is smaller and earlier on all four; not testable if it is \
             closer everywhere but both sit in their neighbourhood from the first sample",
            Value::Object(value),
            observer_verdict(&verdicts),
            format!("runs {c1} and {c2}"),
        ));
    }
    claims
}

/// Per joint and parameter of run `name` over `t ≥ from`: `(bound-to-bound swings per second,
/// share of samples at a bound)`.
fn adaptation_swings(runs: &[Run], name: &str, from: f64) -> Option<Vec<Vec<(f64, f64)>>> {
    let ts = series(runs, name)?;
    let (law, _) = law_of(runs, name)?;
    let nominal = nominal_theta(runs, name)?;
    JOINTS
        .iter()
        .map(|(joint, _)| {
            (0..3)
                .map(|k| {
                    let (t, v) =
                        crate::measure::column(ts, &format!("controller.{joint}.theta{}", k + 1))?;
                    let (lo, hi) = (
                        law.theta_min_factor[k] * nominal[k],
                        law.theta_max_factor[k] * nominal[k],
                    );
                    let tol = 1e-9 * hi.abs();
                    let (mut last, mut swings, mut at, mut n) = (0_i8, 0usize, 0usize, 0usize);
                    for (t, v) in t.iter().zip(&v) {
                        if *t < from {
                            continue;
                        }
                        n += 1;
                        let side = if *v <= lo + tol {
                            -1
                        } else if *v >= hi - tol {
                            1
                        } else {
                            0
                        };
                        if side != 0 {
                            at += 1;
                            if last != 0 && side != last {
                                swings += 1;
                            }
                            last = side;
                        }
                    }
                    let span = t.last()? - from.max(t[0]);
                    (n > 0 && span > 0.0).then(|| (swings as f64 / span, at as f64 / n as f64))
                })
                .collect()
        })
        .collect()
}

/// Does not hold if any channel is farther or slower; not testable if a run is missing or the
/// speeds cannot be ranked; holds otherwise.
fn observer_verdict(channels: &[Option<(bool, Option<bool>)>]) -> Verdict {
    if channels
        .iter()
        .any(|c| matches!(c, Some((false, _)) | Some((_, Some(false)))))
    {
        Verdict::DoesNotHold
    } else if channels
        .iter()
        .all(|c| matches!(c, Some((true, Some(true)))))
    {
        Verdict::Holds
    } else {
        Verdict::NotTestable
    }
}

/// The C9 law and the controller period of a run's scenario.
fn law_of(runs: &[Run], name: &str) -> Option<(BacksteppingSuperTwisting, f64)> {
    let s = Scenario::from_toml(&run(runs, name)?.text).ok()?;
    let spec = s.controller.law.get::<BacksteppingSuperTwisting>()?.clone();
    Some((spec, s.controller.sample_time?))
}

/// The nominal `(θ1, θ2, θ3)` of a run's plant.
fn nominal_theta(runs: &[Run], name: &str) -> Option<[f64; 3]> {
    Some(plant_of(runs, name)?.nominal_parameters()[0])
}

/// The hydraulic manipulator of a run's scenario.
fn plant_of(runs: &[Run], name: &str) -> Option<HydraulicManipulator<f64>> {
    let scenario = Scenario::from_toml(&run(runs, name)?.text).ok()?;
    let p = scenario.plant.get::<HydraulicManipulatorSpec>()?;
    HydraulicManipulator::new(p.params().ok()?).ok()
}

fn paper_claims(runs: &[Run]) -> Vec<Claim> {
    let mut claims = Vec::new();
    let law = law_of(runs, "case1_pfto_abstc");
    let r = law.as_ref().and_then(|(l, _)| l.pfto_r.clone());
    claims.push(Claim::new(
        "printed_pfto_r_above_2",
        "the PFTO exponents satisfy r > 2 (Theorem 1's condition)",
        "§III-B (16), §IV-A",
        "the r of the four observers as printed (f1 joint 1, joint 2, f2 joint 1, joint 2)",
        json!(r),
        Verdict::judge(r.as_ref(), |r| r.iter().all(|x| *x > 2.0)),
        "read from case1_pfto_abstc; r = 2 gives the exponent 1/2, accepted by the implementation"
            .into(),
    ));
    let sampling = law.as_ref().map(|(l, h)| {
        json!({
            "h": h,
            "h_k1": l.k1.iter().map(|k| h * k).collect::<Vec<_>>(),
            "h_k11": l.k11.iter().map(|k| h * k).collect::<Vec<_>>(),
            "h_k21": l.k21.iter().map(|k| h * k).collect::<Vec<_>>(),
        })
    });
    let ok = law
        .as_ref()
        .map(|(l, h)| l.k1.iter().chain(&l.k11).chain(&l.k21).all(|k| h * k < 2.0));
    claims.push(Claim::new(
        "printed_sampling_supports_gains",
        "the printed C1 gains can be implemented at the platform's 5 ms sampling",
        "§IV-A",
        "h·k for the linear rates k1, k11, k21 [1/s]; a sampled first-order loop s' = −k s overshoots without bound (explicit Euler) when h·k ≥ 2; holds if all < 2",
        sampling.unwrap_or(Value::Null),
        Verdict::judge(ok, |b| *b),
        "read from case1_pfto_abstc; unit-free (rates)".into(),
    ));
    let consistent: Vec<Value> = (0..2)
        .map(|case| {
            let from_table: Vec<f64> = (0..3)
                .map(|k| {
                    (0..2)
                        .map(|j| 100.0 * (1.0 - PAPER[case][j][0].0 / PAPER[case][j][k + 1].0))
                        .fold(f64::INFINITY, f64::min)
                })
                .collect();
            json!({ "case": case + 1, "printed": PRINTED_IMPROVEMENT[case], "from_tables_min_over_joints": from_table })
        })
        .collect();
    let agree = (0..2).all(|case| {
        (0..3).all(|k| {
            let min = (0..2)
                .map(|j| 100.0 * (1.0 - PAPER[case][j][0].0 / PAPER[case][j][k + 1].0))
                .fold(f64::INFINITY, f64::min);
            (min - PRINTED_IMPROVEMENT[case][k]).abs() < 0.01
        })
    });
    claims.push(Claim::new(
        "paper_percentages_match_tables",
        "the printed improvement percentages follow from Tables I and II",
        "§IV-B, Tables I–II",
        "100 (1 − AME_C1/AME_Ck), the smaller of the two joints, from the paper's own tables; holds if each printed percentage is reproduced to 0.01",
        json!(consistent),
        Verdict::from(agree),
        "paper-internal consistency; no run involved".into(),
    ));
    claims.push(valve_gain_claim(runs));
    for case in 1..=2 {
        let t = table(runs, Reading::Printed, case);
        let ratios: Option<Vec<f64>> = (0..2)
            .flat_map(|j| (0..4).map(move |c| (j, c)))
            .map(|(j, c)| t[j][c].map(|x| x.0 / PAPER[case - 1][j][c].0))
            .collect();
        claims.push(Claim::new(
            &format!("printed_case{case}_orders_of_magnitude"),
            "the simulated AMEs are of the paper's order of magnitude",
            if case == 1 { "Table I" } else { "Table II" },
            "AME (simulation) / AME (paper) for the 8 joint × controller cells; holds if all within [0.1, 10]",
            json!(ratios),
            Verdict::judge(ratios, |r| r.iter().all(|x| (0.1..=10.0).contains(x))),
            "printed reading; the paper's values are hardware results".into(),
        ));
    }
    claims
}

/// The no-load velocity gain `kq sqrt((Ps − Pr)/2) / (A ra)` \[rad/s per unit command\] of a
/// run's valve.
fn valve_gain(runs: &[Run], name: &str) -> Option<f64> {
    let plant = plant_of(runs, name)?;
    let p = plant.params();
    let ra = plant.nominal_parameters()[0][0];
    Some(
        p.flow_gain * (0.5 * (p.supply_pressure - p.return_pressure)).sqrt() / (p.piston_area * ra),
    )
}

fn valve_gain_claim(runs: &[Run]) -> Claim {
    let kp = Scenario::from_toml(run(runs, "case1_pid").map_or("", |r| &r.text))
        .ok()
        .and_then(|s| Some(s.controller.law.get::<Pid>()?.kp.clone()));
    // A P-loop on a velocity source lags a ramp-like reference by q̇d/(kp Kv): the paper's PID
    // AME and kp give Kv ≈ q̇d,max / (kp · AME).
    let implied: Option<Vec<f64>> = kp.as_ref().map(|kp| {
        (0..2)
            .flat_map(|c| (0..2).map(move |j| (c, j)))
            .map(|(c, j)| 0.35 * [0.6, 1.25][c] / (kp[j] * PAPER[c][j][3].0))
            .collect()
    });
    let (study, spec) = (
        valve_gain(runs, "case1_pid"),
        valve_gain(runs, "sens_pid_spec_valve"),
    );
    let within = implied
        .as_ref()
        .zip(study)
        .map(|(imp, k)| imp.iter().all(|i| (0.1..=10.0).contains(&(k / i))));
    Claim::new(
        "paper_pid_valve_gain",
        "the study's valve has the velocity gain the paper's PID results imply",
        "Tables I–II (C4), §IV-A (C4 gains)",
        "Kv implied = q̇d,max / (kp · AME_C4,paper) per case and joint (case 1 rotary, pitch, case 2 rotary, pitch) against the \
         no-load Kv = kq √((Ps − Pr)/2) / (A ra) of the study's and the spec's valve; holds if the study's is within ×10 of every implied value",
        json!({ "implied": implied, "study_valve": num(study), "spec_valve": num(spec) }),
        Verdict::judge(within, |b| *b),
        "runs case1_pid (study valve) and sens_pid_spec_valve (spec valve); the paper's values are hardware results".into(),
    )
}

/// `(run, base run, what changed)` of the sensitivity rows.
const SENSITIVITY: &[(&str, &str, &str)] = &[
    (
        "sens_pfto_initial_pressure_1pa",
        "case1_pfto_abstc",
        "1 Pa more in one chamber at t = 0",
    ),
    (
        "sens_pfto_levant_l200",
        "case1_pfto_abstc",
        "the differentiator's L = 200 instead of 10 rad/s²",
    ),
    (
        "sens_pfto_integral_1",
        "case1_pfto_abstc",
        "a1 = a2 = 1 instead of 10 1/s",
    ),
    (
        "sens_pfto_sigma_modification_1",
        "case1_pfto_abstc",
        "the σ-modification ψ = 1 instead of 1e-3",
    ),
    (
        "sens_pfto_internal_leakage",
        "case1_pfto_abstc",
        "internal leakage Cl = 2e-12 m³/(s Pa) (seed 004 assumes none)",
    ),
    (
        "sens_pid_internal_leakage",
        "case1_pid",
        "internal leakage Cl = 2e-12 m³/(s Pa) under C4 PID",
    ),
    (
        "sens_pfto_box_30",
        "case1_pfto_abstc",
        "the projection box [0.7, 1.3] instead of [0.5, 1.5] × nominal",
    ),
    (
        "sens_pfto_links_plus30",
        "case1_pfto_abstc",
        "link masses +30 % (plant and model)",
    ),
    (
        "sens_pfto_spec_valve",
        "case1_pfto_abstc",
        "the spec's valve (kq = 1.8e-7 per unit u ∈ [−1, 1])",
    ),
    (
        "sens_pid_spec_valve",
        "case1_pid",
        "the spec's valve under C4 PID",
    ),
    (
        "sens_pfto_theta1_adaptation_only",
        "case1_pfto_abstc",
        "Γ of θ2, θ3 set to 0",
    ),
    (
        "sens_pfto_sampled_0.1ms",
        "case1_pfto_abstc",
        "sampled at 0.1 ms instead of 5 ms",
    ),
    (
        "sens_pfto_gains_div10",
        "case1_pfto_abstc",
        "k11, k12, k21, k22 divided by 10",
    ),
];

fn sensitivity_claims(runs: &[Run]) -> Vec<Claim> {
    SENSITIVITY
        .iter()
        .map(|(name, base, change)| {
            let ame = |r: &str| -> Option<[f64; 2]> {
                Some([indices(runs, r, "q1")?.0, indices(runs, r, "q2")?.0])
            };
            let (a, b) = (ame(name), ame(base));
            let ratio = a.zip(b).map(|(a, b)| [a[0] / b[0], a[1] / b[1]]);
            Claim::new(
                &format!("beyond_sensitivity_{}", name.trim_start_matches("sens_")),
                &format!("the Case-1 AME of {base} changes by less than a factor 2 with {change}"),
                "substitutes",
                "AME per joint of the changed run over the base run's; holds if both ratios are in [0.5, 2]",
                json!({
                    "ame": a, "base_ame": b, "ratio": ratio,
                    "plant_projections": metrics(runs, name).map(|m| m.plant_projections),
                }),
                Verdict::judge(ratio, |r| r.iter().all(|x| (0.5..=2.0).contains(x))),
                format!("runs {name} and {base}"),
            )
        })
        .collect()
}

fn evaluate(runs: &[Run], options: &Options) -> Vec<Claim> {
    let mut claims = paper_claims(runs);
    for reading in [Reading::Printed, Reading::Implicit, Reading::Design] {
        for case in 1..=2 {
            claims.extend(reading_claims(runs, options, reading, case));
        }
    }
    claims.extend(sensitivity_claims(runs));
    // The claims whose numbers share one unit: the improvements, in percent. The others are
    // ratios and exponents (no unit) or mix errors in rad, rates, forces, power shares and
    // times, whose units the metric column names.
    for c in claims.iter_mut().filter(|c| c.id.ends_with("_improvement")) {
        c.unit = Some("%".into());
    }
    claims
}

/// The Tables I–II analogue of each reading, with the paper's values.
fn tables(runs: &[Run]) -> String {
    let mut md = String::from(
        "## Tables I–II analogue\n\nAME, MSE (seed 004's: the error's variance) and SD of z1 \\[rad\\] over the run, \
         per joint and controller; the paper's hardware values in parentheses.\n",
    );
    let f = |x: Option<f64>| x.map_or("-".to_string(), |v| format!("{v:.3e}"));
    for reading in [Reading::Printed, Reading::Implicit, Reading::Design] {
        for case in 1..=2 {
            let t = table(runs, reading, case);
            let _ = writeln!(
                md,
                "\n### Case {case}, {}\n\n| joint | controller | AME | MSE | SD |\n|---|---|---|---|---|",
                reading.label()
            );
            for (j, (_, joint)) in JOINTS.iter().enumerate() {
                for (c, (_, label)) in CONTROLLERS.iter().enumerate() {
                    let (pa, pm, ps) = PAPER[case - 1][j][c];
                    let v = t[j][c];
                    let _ = writeln!(
                        md,
                        "| {joint} | {label} | {} ({pa:.2e}) | {} ({pm:.2e}) | {} ({ps:.2e}) |",
                        f(v.map(|x| x.0)),
                        f(v.map(|x| x.1)),
                        f(v.map(|x| x.2))
                    );
                }
            }
            if let Some(imp) = improvements(&t) {
                let _ = writeln!(
                    md,
                    "\nC1's AME below C2, C3, C4 [%]: rotary {:.1}, {:.1}, {:.1}; pitch {:.1}, {:.1}, {:.1} (paper: {:?}).",
                    imp[0][0], imp[0][1], imp[0][2], imp[1][0], imp[1][1], imp[1][2],
                    PRINTED_IMPROVEMENT[case - 1]
                );
            }
        }
    }
    md
}

fn figures(runs: &[Run]) -> Vec<(String, slidemode_plot::Figure)> {
    let mut out = Vec::new();
    for (reading, cases) in [(Reading::Printed, [1, 2]), (Reading::Design, [1, 2])] {
        for case in cases {
            let stem = match reading {
                Reading::Design => format!("design_case{case}"),
                _ => format!("case{case}"),
            };
            let each = |column: &dyn Fn(&str) -> String, j: usize| {
                CONTROLLERS
                    .iter()
                    .enumerate()
                    .map(|(c, (s, label))| {
                        series(runs, &reading.run(case, s))
                            .and_then(|ts| line(ts, &column(JOINTS[j].0), label, false, c, 0.0))
                    })
                    .collect::<Vec<_>>()
            };
            if reading == Reading::Printed {
                let mut panels = Vec::new();
                for (j, (joint, name)) in JOINTS.iter().enumerate() {
                    let mut lines = each(&|q| format!("output.{q}"), j);
                    lines.push(series(runs, &reading.run(case, "pid")).and_then(|ts| {
                        line(ts, &format!("reference.{joint}"), "reference", true, 5, 0.0)
                    }));
                    panels.push(panel(&format!("{name} q [rad]"), lines));
                }
                out.push((
                    format!("{stem}_tracking"),
                    figure(
                        &format!("Case {case} ({}): tracking", reading.short()),
                        panels,
                    ),
                ));
            }
            let panels = JOINTS
                .iter()
                .enumerate()
                .map(|(j, (_, name))| {
                    panel(
                        &format!("{name} z1 [rad]"),
                        each(&|q| format!("error.{q}"), j),
                    )
                })
                .collect();
            // No zoom inset: these panels compare the laws' and observers' error envelopes over
            // the whole run (large oscillations, not a thin chattering band), and an inset
            // would hide part of them (tried: it showed nothing the panel does not).
            out.push((
                format!("{stem}_errors"),
                figure(
                    &format!("Case {case} ({}): tracking errors", reading.short()),
                    panels,
                ),
            ));
            let mut panels = Vec::new();
            for (joint, name) in JOINTS {
                for (channel, truth, estimate, unit) in [
                    (
                        "x2",
                        format!("state.{joint}_rate"),
                        format!("controller.{joint}.velocity_estimate"),
                        "rad/s",
                    ),
                    (
                        "x3",
                        format!("controller.{joint}.force"),
                        format!("controller.{joint}.force_estimate"),
                        "N",
                    ),
                ] {
                    let lines = [("pfto_abstc", "C1 PFTO", 0), ("eso_abstc", "C2 ESO", 1)].map(
                        |(s, label, colour)| {
                            series(runs, &reading.run(case, s)).and_then(|ts| {
                                let (t, x) = crate::measure::column(ts, &truth)?;
                                let (_, y) = crate::measure::column(ts, &estimate)?;
                                Some(slidemode_plot::Series {
                                    label: label.into(),
                                    x: t,
                                    y: y.iter().zip(&x).map(|(y, x)| y - x).collect(),
                                    dashed: false,
                                    colour: Some(colour),
                                    markers: false,
                                })
                            })
                        },
                    );
                    panels.push(panel(
                        &format!("{name} {channel} est. error [{unit}]"),
                        lines,
                    ));
                }
            }
            out.push((
                format!("{stem}_observers"),
                figure(
                    &format!("Case {case} ({}): PFTO vs ESO errors", reading.short()),
                    panels,
                ),
            ));
            if reading == Reading::Printed {
                let name = reading.run(case, "pfto_abstc");
                if let (Some(ts), Some(nominal)) = (series(runs, &name), nominal_theta(runs, &name))
                {
                    let panels = (0..3)
                        .map(|k| {
                            let lines = JOINTS.iter().enumerate().map(|(j, (joint, label))| {
                                let (t, v) = crate::measure::column(
                                    ts,
                                    &format!("controller.{joint}.theta{}", k + 1),
                                )?;
                                Some(slidemode_plot::Series {
                                    label: label.to_string(),
                                    x: t,
                                    y: v.iter().map(|v| v / nominal[k]).collect(),
                                    dashed: false,
                                    colour: Some(j),
                                    markers: false,
                                })
                            });
                            panel(&format!("theta{} / nominal", k + 1), lines)
                        })
                        .collect();
                    out.push((
                        format!("{stem}_adaptation"),
                        figure(
                            &format!("Case {case} ({}): C1 adaptation", reading.short()),
                            panels,
                        ),
                    ));
                }
            }
        }
    }
    out
}
