//! salgado2014: I. Salgado, I. Chairez, O. Camacho, C. Yañez, "Super-twisting sliding mode
//! differentiation for improving PD controllers performance of second order systems", ISA Trans.
//! 53 (2014).

use serde_json::{json, Value};
use slidemode_core::analysis::lyapunov::{solve_lyapunov, LyapunovConvention};
use slidemode_core::analysis::matrix::Matrix;
use slidemode_core::analysis::riccati::{riccati_solutions, RiccatiForm};
use slidemode_plot::{Figure, Panel, Series};

use crate::claims::{Claim, Verdict};
use crate::measure::{column, full, held_energy_after, metrics, num, series};
use crate::plots::figure;
use crate::registry::StudyDef;
use crate::runner::{Options, Run};

const SCENARIOS: &[(&str, &str)] = &[
    (
        "arm_pd_clean",
        include_str!("../../../scenarios/studies/salgado2014/arm_pd_clean.toml"),
    ),
    (
        "arm_pd_noise",
        include_str!("../../../scenarios/studies/salgado2014/arm_pd_noise.toml"),
    ),
    (
        "arm_pdsta_clean",
        include_str!("../../../scenarios/studies/salgado2014/arm_pdsta_clean.toml"),
    ),
    (
        "arm_pdsta_noise",
        include_str!("../../../scenarios/studies/salgado2014/arm_pdsta_noise.toml"),
    ),
    (
        "arm_spdsta_clean",
        include_str!("../../../scenarios/studies/salgado2014/arm_spdsta_clean.toml"),
    ),
    (
        "arm_spdsta_noise",
        include_str!("../../../scenarios/studies/salgado2014/arm_spdsta_noise.toml"),
    ),
    (
        "arm_twt_clean",
        include_str!("../../../scenarios/studies/salgado2014/arm_twt_clean.toml"),
    ),
    (
        "arm_twt_noise",
        include_str!("../../../scenarios/studies/salgado2014/arm_twt_noise.toml"),
    ),
    (
        "pendulum_pd_half_pi",
        include_str!("../../../scenarios/studies/salgado2014/pendulum_pd_half_pi.toml"),
    ),
    (
        "pendulum_pd_pi",
        include_str!("../../../scenarios/studies/salgado2014/pendulum_pd_pi.toml"),
    ),
    (
        "pendulum_pdsta_half_pi",
        include_str!("../../../scenarios/studies/salgado2014/pendulum_pdsta_half_pi.toml"),
    ),
    (
        "pendulum_pdsta_pi",
        include_str!("../../../scenarios/studies/salgado2014/pendulum_pdsta_pi.toml"),
    ),
    (
        "pendulum_pdsta_sampled_implicit",
        include_str!("../../../scenarios/studies/salgado2014/pendulum_pdsta_sampled_implicit.toml"),
    ),
    (
        "pendulum_spdsta_half_pi",
        include_str!("../../../scenarios/studies/salgado2014/pendulum_spdsta_half_pi.toml"),
    ),
    (
        "pendulum_spdsta_pi",
        include_str!("../../../scenarios/studies/salgado2014/pendulum_spdsta_pi.toml"),
    ),
    (
        "pendulum_twt_half_pi",
        include_str!("../../../scenarios/studies/salgado2014/pendulum_twt_half_pi.toml"),
    ),
    (
        "pendulum_twt_pi",
        include_str!("../../../scenarios/studies/salgado2014/pendulum_twt_pi.toml"),
    ),
];

/// The study.
pub const STUDY: StudyDef = StudyDef {
    name: "salgado2014",
    title: "Super-twisting sliding mode differentiation for improving PD controllers (Salgado, Chairez, Camacho, Yañez 2014)",
    citation: "I. Salgado, I. Chairez, O. Camacho, C. Yañez, ISA Transactions 53 (2014), doi:10.1016/j.isatra.2014.04.003",
    source: "the paper",
    introduction: "PD controllers whose derivative comes from the super-twisting differentiator (PDSTA), with a sign term \
(SPDSTA), against a PD with a backward difference and a twisting controller (TWT), on a pendulum (§4.1) and a two-link \
arm (§4.2), with gain certificates from a Lyapunov (22) and a Riccati (23) equation.",
    substitutes: "- Pendulum: J = M L² = 1.1 (not given). The set point: x* = π/2 (text) and x* = π (Fig. 2 caption); both are run.\n\
- Arm: q(0) = (0.5, −0.5), p(t) = 0; the STA gains for §4.2 are not given: k1 = 1.5·√L, k2 = 1.1·L with L = 100 rad/s² \
(Levant's rule for a bound on the error's second derivative during tracking); noise is uniform ±1e-3 rad held at 1 kHz.\n\
- The differentiator acts on the error and starts at its first sample (z0(0) = e(0), z1(0) = 0, per joint), the usual \
practice; the paper does not state its start, so z0(0) = 0 is run too (convention `differentiator_start`). `d = z0'` (the \
paper's (13)), integrated with the plant.\n\
- The numeric laws of (43) and (52) are premultiplied by J or M(q) through the plant's nominal input matrix.\n\
- Thresholds: \"reach the reference\" = max |e| over the last 5 s below 0.05 rad; \"zero error\" = below 1e-3 rad; \
reaching time = settling into |e| < 0.02 rad (pendulum) / 0.05 rad (arm); \"about four times\" = a ratio in [2, 8]; \
\"much more energy\" = at least twice; steady-state energy = ∫u² over the last 5 s; \"cannot track\" = max |e| over the \
last 5 s above 0.05 rad on a joint.",
    scenarios: SCENARIOS,
    evaluate,
    figures,
    full_resolution: &["input.torque"],
    conventions: &[crate::conventions::Convention {
        id: "differentiator_start",
        name: "the super-twisting differentiator's start",
        used: "z0(0) = e(0), z1(0) = 0 (first sample, per channel)",
        alternative: "z0(0) = z1(0) = 0",
        overrides: &[("derivative.start", "\"zero\"")],
        applies: uses_differentiator,
    }],
    tables: crate::registry::no_tables,
};

/// The runs whose derivative comes from the super-twisting differentiator (PDSTA, SPDSTA).
fn uses_differentiator(name: &str) -> bool {
    name.contains("pdsta")
}

fn m2(v: [f64; 4]) -> Matrix {
    Matrix::from_rows(2, 2, &v).expect("2 x 2")
}

fn matrix_json(p: &Matrix) -> Value {
    json!([[p[(0, 0)], p[(0, 1)]], [p[(1, 0)], p[(1, 1)]]])
}

fn close_to(p: &Matrix, printed: [f64; 4], rel: f64) -> bool {
    (0..4).all(|k| {
        let (v, w) = (p[(k / 2, k % 2)], printed[k]);
        (v - w).abs() <= rel * w.abs().max(1e-3)
    })
}

fn certificates(claims: &mut Vec<Claim>) {
    let (l1, l2) = (10.0, 9.0);
    let a1 = m2([-l1, 1.0, -2.0 * l2, 0.0]);
    let q1 = m2([590.0, -50.0, -50.0, 5.0]);
    let printed1 = [29.5139, 0.1389, 0.1389, 582.639];
    let first = solve_lyapunov(&a1, &q1, LyapunovConvention::TransposeFirst).ok();
    let last = solve_lyapunov(&a1, &q1, LyapunovConvention::TransposeLast).ok();
    let matches = |p: &Option<Matrix>| p.as_ref().is_some_and(|p| close_to(p, printed1, 1e-3));
    claims.push(Claim::new(
        "cert_p1_printed_equation",
        "the Lyapunov equation (22), A1ᵀ P1 + P1 A1 = −Q1, yields the printed P1 (45)",
        "(22), (44)-(45)",
        "P1 solved in both conventions and compared entrywise with (45) (relative 1e-3)",
        json!({
            "printed": [[printed1[0], printed1[1]], [printed1[2], printed1[3]]],
            "transpose_first": first.as_ref().map(matrix_json),
            "transpose_last": last.as_ref().map(matrix_json),
        }),
        Verdict::judge(first.as_ref(), |p| close_to(p, printed1, 1e-3)),
        format!(
            "AᵀP + PA = −Q gives {}; A P + P Aᵀ = −Q gives {}: the printed matrix is the solution of the {} convention",
            first.as_ref().map_or("no solution".into(), |p| format!("{p:?}")),
            last.as_ref().map_or("no solution".into(), |p| format!("{p:?}")),
            if matches(&last) { "A P + P Aᵀ = −Q" } else if matches(&first) { "Aᵀ P + P A = −Q" } else { "neither" }
        ),
    ));
    let a2 = m2([0.0, 1.0, -60.0, -49.0]);
    let r2 = m2([2.0, 0.0, 0.0, 2.0]);
    let q2 = m2([4.6828, 0.0, 0.0, 4.6828]);
    let printed2 = [2.8655, -0.0023, -0.0023, 0.0497];
    // Every plausible reading of (23), enumerated: the transposition convention (A as printed,
    // or Aᵀ: AP + PAᵀ), the sign of the quadratic term (+PRP as printed, or the standard
    // −PRP), and the shift of A by 0, α (as printed) or 2α (a decay rate α in V̇ ≤ −2αV).
    let alpha = 1.0;
    let mut tried = Vec::new();
    let mut reproduced: Vec<String> = Vec::new();
    let mut printed_form_solutions = 0;
    let printed_reading = "A, +PRP, shift α";
    for (transpose, a) in [(false, a2), (true, a2.transpose())] {
        for plus in [true, false] {
            for (shift_label, shift) in [("0", 0.0), ("α", alpha), ("2α", 2.0 * alpha)] {
                let label = format!(
                    "{}, {}PRP, shift {shift_label}",
                    if transpose { "Aᵀ" } else { "A" },
                    if plus { "+" } else { "−" }
                );
                let equation = format!(
                    "{0} + {1} {2} PRP + Q = 0",
                    if transpose { "P(A+sI)ᵀ" } else { "P(A+sI)" },
                    if transpose { "(A+sI)P" } else { "(A+sI)ᵀP" },
                    if plus { "+" } else { "−" }
                )
                .replace('s', &format!("{shift}"));
                let (form, matrix) = if plus {
                    (RiccatiForm::Salgado2014 { alpha: shift }, a)
                } else {
                    let mut shifted = a;
                    shifted[(0, 0)] += shift;
                    shifted[(1, 1)] += shift;
                    (RiccatiForm::Standard, shifted)
                };
                let mut sols = Vec::new();
                let report =
                    riccati_solutions(&matrix, &r2, &q2, form, |s| sols.push((s.p, s.stabilizing)));
                if label == printed_reading {
                    printed_form_solutions = report.map_or(0, |r| r.solutions);
                }
                if sols.iter().any(|(p, _)| close_to(p, printed2, 2e-2)) {
                    reproduced.push(label.clone());
                }
                tried.push(json!({
                    "reading": label,
                    "equation": equation,
                    "real_symmetric_solutions": sols.iter().map(|(p, s)| json!({ "p": matrix_json(p), "stabilizing": s })).collect::<Vec<_>>(),
                    "imaginary_axis_eigenvalues": report.map_or(Value::Null, |r| json!(r.imaginary_axis_eigenvalues)),
                }));
            }
        }
    }
    let count = tried.len();
    claims.push(Claim::new(
        "cert_p2_printed_equation",
        "the Riccati equation (23) with A2, R2 = 2I, Q2 = 4.6828 I, α = 1 (47) yields the printed P2 (48)",
        "(23), (47)-(48)",
        "every real symmetric solution of each of the 12 readings (A or Aᵀ; +PRP or −PRP; A shifted by 0, α or 2α), compared with (48) (relative 2e-2); holds if the printed reading (A, +PRP, α) reproduces it",
        json!({ "printed": [[printed2[0], printed2[1]], [printed2[2], printed2[3]]], "readings": tried }),
        Verdict::from(reproduced.iter().any(|r| r == printed_reading)),
        format!(
            "the printed equation has {printed_form_solutions} real symmetric solution(s); readings of the {count} tried that reproduce (48): {}",
            if reproduced.is_empty() { "none".to_string() } else { reproduced.join("; ") }
        ),
    ));
}

/// `(name, x*)` suffixes of the pendulum runs.
const READINGS: [(&str, &str); 2] = [("half_pi", "x* = pi/2"), ("pi", "x* = pi")];

fn pendulum(runs: &[Run], claims: &mut Vec<Claim>, final_from: f64) {
    for (suffix, reading) in READINGS {
        let m = |law: &str| metrics(runs, &format!("pendulum_{law}_{suffix}"));
        let (Some(pd), Some(pdsta), Some(twt), Some(spdsta)) =
            (m("pd"), m("pdsta"), m("twt"), m("spdsta"))
        else {
            continue;
        };
        let ss = |x: &slidemode_sim::Metrics| x.errors["theta"].steady_state_max_abs;
        let settle = |x: &slidemode_sim::Metrics| x.errors["theta"].settling_time;
        let energy = |x: &slidemode_sim::Metrics| x.inputs["torque"].energy;
        let tag = |id: &str| format!("pendulum_{id}_{suffix}");
        claims.push(Claim::new(
            &tag("pdsta_twt_reach"),
            "PDSTA and TWT reach the reference",
            "§4.1, Figs. 1-2",
            "max |e| over the final window; holds if both < 0.05 rad",
            json!({ "pdsta": ss(pdsta), "twt": ss(twt) }),
            Verdict::from(ss(pdsta) < 0.05 && ss(twt) < 0.05),
            format!("{reading}; runs pendulum_pdsta_{suffix}, pendulum_twt_{suffix}"),
        ));
        let others: Vec<f64> = [settle(pdsta), settle(twt), settle(spdsta)]
            .into_iter()
            .flatten()
            .collect();
        let ratio = settle(pd)
            .filter(|_| !others.is_empty())
            .map(|t| t / (others.iter().sum::<f64>() / others.len() as f64));
        claims.push(Claim::new(
            &tag("pd_reaching_4x"),
            "PD's reaching time is about four times longer than the others'",
            "§4.1",
            "settling time into |e| < 0.02 rad, PD / mean of the others; holds if in [2, 8]",
            json!({ "pd": num(settle(pd)), "pdsta": num(settle(pdsta)), "twt": num(settle(twt)), "spdsta": num(settle(spdsta)), "ratio": num(ratio) }),
            Verdict::judge(ratio, |r| (2.0..=8.0).contains(r)),
            format!("{reading}; a controller that never settles has no reaching time (null)"),
        ));
        claims.push(Claim::new(
            &tag("zero_error_only_twt"),
            "neither PD nor PDSTA reaches zero error under η, TWT does",
            "§4.1",
            "max |e| over the final window; holds if PD, PDSTA > 1e-3 rad and TWT < 1e-3 rad",
            json!({ "pd": ss(pd), "pdsta": ss(pdsta), "twt": ss(twt) }),
            Verdict::from(ss(pd) > 1e-3 && ss(pdsta) > 1e-3 && ss(twt) < 1e-3),
            reading.into(),
        ));
        claims.push(Claim::new(
            &tag("twt_energy"),
            "TWT needs much more energy than PD and PDSTA",
            "§4.1, Fig. 5",
            "∫u² dt over the run; holds if TWT ≥ 2× PD and ≥ 2× PDSTA",
            json!({ "pd": energy(pd), "pdsta": energy(pdsta), "twt": energy(twt) }),
            Verdict::from(energy(twt) >= 2.0 * energy(pd) && energy(twt) >= 2.0 * energy(pdsta)),
            reading.into(),
        ));
        let sse = |law: &str| {
            full(runs, &format!("pendulum_{law}_{suffix}"))
                .and_then(|ts| held_energy_after(ts, "input.torque", final_from))
        };
        let (e_pd, e_pdsta) = (sse("pd"), sse("pdsta"));
        let (o_pd, o_pdsta) = (
            pd.errors["theta"].overshoot,
            pdsta.errors["theta"].overshoot,
        );
        claims.push(Claim::new(
            &tag("pdsta_overshoot_energy"),
            "PDSTA has a higher overshoot than PD but less steady-state energy",
            "§4.1, Figs. 1, 5",
            "overshoot (crossing past the reference) and ∫u² over the final window; holds if overshoot PDSTA > PD and energy PDSTA < PD",
            json!({ "overshoot_pd": o_pd, "overshoot_pdsta": o_pdsta, "steady_energy_pd": num(e_pd), "steady_energy_pdsta": num(e_pdsta) }),
            Verdict::judge(e_pd.zip(e_pdsta), |(a, b)| o_pdsta > o_pd && b < a),
            format!("{reading}; steady-state energy at every integration step, a left sum (exact for the held part of u)"),
        ));
        claims.push(Claim::new(
            &tag("spdsta_rejects_and_faster"),
            "SPDSTA rejects η and converges faster than PDSTA",
            "§4.1, Fig. 4",
            "max |e| over the final window < 1e-3 rad, and settling time SPDSTA < PDSTA",
            json!({ "spdsta_steady": ss(spdsta), "settle_spdsta": num(settle(spdsta)), "settle_pdsta": num(settle(pdsta)) }),
            Verdict::from(ss(spdsta) < 1e-3 && settle(spdsta).is_some_and(|a| settle(pdsta).is_none_or(|b| a < b))),
            reading.into(),
        ));
    }
}

fn joints_max(m: &slidemode_sim::Metrics) -> f64 {
    m.errors
        .values()
        .map(|e| e.steady_state_max_abs)
        .fold(0.0, f64::max)
}

fn arm(runs: &[Run], claims: &mut Vec<Claim>) {
    let m = |name: &str| metrics(runs, name);
    let energy = |x: &slidemode_sim::Metrics| x.inputs.values().map(|i| i.energy).sum::<f64>();
    if let (Some(pd), Some(pdsta)) = (m("arm_pd_noise"), m("arm_pdsta_noise")) {
        claims.push(Claim::new(
            "arm_noise_pd_cannot_pdsta_can",
            "under noise PD cannot track but PDSTA can",
            "§4.2, Figs. 9-10",
            "max |e| over the final window, worst joint; holds if PD > 0.05 rad and PDSTA < 0.05 rad",
            json!({ "pd": joints_max(pd), "pdsta": joints_max(pdsta) }),
            Verdict::from(joints_max(pd) > 0.05 && joints_max(pdsta) < 0.05),
            "runs arm_pd_noise, arm_pdsta_noise".into(),
        ));
    }
    if let (Some(pd), Some(pdsta), Some(twt), Some(spdsta)) = (
        m("arm_pd_clean"),
        m("arm_pdsta_clean"),
        m("arm_twt_clean"),
        m("arm_spdsta_clean"),
    ) {
        claims.push(Claim::new(
            "arm_pdsta_twt_reach",
            "PDSTA and TWT both reach the trajectory",
            "§4.2, Figs. 7-8",
            "max |e| over the final window, worst joint; holds if both < 0.05 rad",
            json!({ "pdsta": joints_max(pdsta), "twt": joints_max(twt) }),
            Verdict::from(joints_max(pdsta) < 0.05 && joints_max(twt) < 0.05),
            "noise-free runs".into(),
        ));
        claims.push(Claim::new(
            "arm_twt_energy",
            "TWT uses more energy than PDSTA",
            "§4.2, Figs. 11-12",
            "∫‖u‖² dt over the run; holds if TWT > PDSTA",
            json!({ "twt": energy(twt), "pdsta": energy(pdsta) }),
            Verdict::from(energy(twt) > energy(pdsta)),
            "noise-free runs".into(),
        ));
        // Fig. 10 compares the error norms of PDSTA, PD and TWT; "reduced" is read as a material
        // reduction: at most half of each other law's.
        let (z_pdsta, z_pd, z_twt) = (joints_max(pdsta), joints_max(pd), joints_max(twt));
        let noisy = |law: &str| m(&format!("arm_{law}_noise")).map(joints_max);
        claims.push(Claim::new(
            "arm_pdsta_shrinks_zone",
            "the zone of convergence is reduced with PDSTA (against the laws of Fig. 10: PD and TWT)",
            "§4.2, Fig. 10",
            "max |e| over the final window, worst joint (the zone's size); holds if PDSTA ≤ 0.5 × PD and ≤ 0.5 × TWT (a material reduction: at least a factor 2)",
            json!({
                "pdsta": z_pdsta, "pd": z_pd, "twt": z_twt,
                "ratio_to_pd": z_pdsta / z_pd, "ratio_to_twt": z_pdsta / z_twt,
                "noisy": { "pdsta": num(noisy("pdsta")), "pd": num(noisy("pd")), "twt": num(noisy("twt")) },
            }),
            Verdict::from(z_pdsta <= 0.5 * z_pd && z_pdsta <= 0.5 * z_twt),
            format!(
                "noise-free runs (the noisy runs' values for reference); PDSTA/PD = {:.3}, PDSTA/TWT = {:.3}",
                z_pdsta / z_pd,
                z_pdsta / z_twt
            ),
        ));
        let settle = spdsta
            .errors
            .values()
            .map(|e| e.settling_time)
            .collect::<Option<Vec<f64>>>()
            .map(|v| v.into_iter().fold(0.0, f64::max));
        claims.push(Claim::new(
            "arm_spdsta_within_5s",
            "SPDSTA tracks within 5 s",
            "§4.2",
            "settling time into |e| < 0.05 rad, worst joint; holds if ≤ 5 s",
            num(settle),
            Verdict::judge(settle, |t| *t <= 5.0),
            "noise-free run arm_spdsta_clean".into(),
        ));
    }
}

fn beyond(runs: &[Run], claims: &mut Vec<Claim>) {
    if let (Some(c), Some(s)) = (
        metrics(runs, "pendulum_pdsta_half_pi"),
        metrics(runs, "pendulum_pdsta_sampled_implicit"),
    ) {
        let (a, b) = (
            c.errors["theta"].steady_state_max_abs,
            s.errors["theta"].steady_state_max_abs,
        );
        let (ea, eb) = (
            c.inputs["torque"].total_variation_per_second,
            s.inputs["torque"].total_variation_per_second,
        );
        claims.push(Claim::new(
            "beyond_pdsta_sampled_implicit",
            "beyond the paper: PDSTA keeps its steady-state accuracy as a 1 ms sampled-data loop with the implicit STA differentiator",
            "beyond the paper (§4.1, x* = π/2, controller and differentiator at 1 ms with ZOH)",
            "max |e| over the final window, sampled vs continuous; holds if within a factor 2; also the control's total variation",
            json!({ "continuous": a, "sampled_implicit": b, "tv_per_s_continuous": ea, "tv_per_s_sampled": eb }),
            Verdict::from(b <= 2.0 * a),
            "runs pendulum_pdsta_half_pi and pendulum_pdsta_sampled_implicit".into(),
        ).extending("pendulum_pdsta_twt_reach_half_pi"));
    }
}

fn evaluate(runs: &[Run], options: &Options) -> Vec<Claim> {
    let mut claims = Vec::new();
    certificates(&mut claims);
    let horizon = options.fast_duration.unwrap_or(20.0).min(20.0);
    pendulum(runs, &mut claims, horizon - 5.0_f64.min(0.5 * horizon));
    arm(runs, &mut claims);
    beyond(runs, &mut claims);
    // The claims whose numbers share one unit.
    crate::claims::set_units(
        &mut claims,
        &[
            ("pendulum_pdsta_twt_reach", "rad"),
            ("pendulum_zero_error_only_twt", "rad"),
            ("pendulum_twt_energy", "N^2 m^2 s"),
            ("arm_noise_pd_cannot_pdsta_can", "rad"),
            ("arm_pdsta_twt_reach", "rad"),
            ("arm_twt_energy", "N^2 m^2 s"),
            ("arm_spdsta_within_5s", "s"),
        ],
    );
    claims
}

fn line(
    ts: &slidemode_sim::recorder::TimeSeries,
    col: &str,
    label: &str,
    colour: usize,
) -> Option<Series> {
    let (x, y) = column(ts, col)?;
    Some(Series {
        label: label.into(),
        x,
        y,
        dashed: false,
        colour: Some(colour),
        markers: false,
    })
}

fn cumulative_energy(
    ts: &slidemode_sim::recorder::TimeSeries,
    cols: &[&str],
    label: &str,
    colour: usize,
) -> Option<Series> {
    let t = ts.column("time")?;
    let values: Vec<Vec<f64>> = cols.iter().map(|c| ts.column(c)).collect::<Option<_>>()?;
    let mut acc = 0.0;
    let mut y = vec![0.0; t.len()];
    for i in 1..t.len() {
        let p = |k: usize| values.iter().map(|v| v[k] * v[k]).sum::<f64>();
        acc += 0.5 * (p(i) + p(i - 1)) * (t[i] - t[i - 1]);
        y[i] = acc;
    }
    Some(Series {
        label: label.into(),
        x: t,
        y,
        dashed: false,
        colour: Some(colour),
        markers: false,
    })
}

fn error_norm(
    ts: &slidemode_sim::recorder::TimeSeries,
    label: &str,
    colour: usize,
) -> Option<Series> {
    let t = ts.column("time")?;
    let (e1, e2) = (ts.column("error.q1")?, ts.column("error.q2")?);
    let y = e1
        .iter()
        .zip(&e2)
        .map(|(a, b)| (a * a + b * b).sqrt())
        .collect();
    Some(Series {
        label: label.into(),
        x: t,
        y,
        dashed: false,
        colour: Some(colour),
        markers: false,
    })
}

const LAWS: [(&str, &str); 4] = [
    ("pd", "PD"),
    ("pdsta", "PDSTA"),
    ("twt", "TWT"),
    ("spdsta", "SPDSTA"),
];

fn figures(runs: &[Run]) -> Vec<(String, Figure)> {
    let mut out = Vec::new();
    for (suffix, reading) in READINGS {
        let get = |law: &str| series(runs, &format!("pendulum_{law}_{suffix}"));
        let mut pos = Vec::new();
        let mut vel = Vec::new();
        let mut ctl = Vec::new();
        let mut eng = Vec::new();
        for (k, (law, label)) in LAWS.iter().enumerate() {
            if let Some(ts) = get(law) {
                pos.extend(line(ts, "state.theta", label, k));
                vel.extend(line(ts, "state.omega", label, k));
                ctl.extend(line(ts, "input.torque", label, k));
                eng.extend(cumulative_energy(ts, &["input.torque"], label, k));
            }
        }
        if let Some(ts) = get("pd") {
            if let Some((x, y)) = column(ts, "reference.theta") {
                pos.push(Series {
                    label: "x*".into(),
                    x,
                    y,
                    dashed: true,
                    colour: None,
                    markers: false,
                });
            }
        }
        let n = if suffix == "pi" { "2" } else { "1" };
        out.push((
            format!("fig{n}_pendulum_positions_{suffix}"),
            figure(
                &format!("salgado2014: pendulum positions, {reading}"),
                vec![Panel {
                    y_label: "x1 [rad]".into(),
                    series: pos,
                }],
            ),
        ));
        if suffix == "half_pi" {
            out.push((
                "fig3_pendulum_velocities".into(),
                figure(
                    "salgado2014: pendulum velocities, x* = pi/2",
                    vec![Panel {
                        y_label: "x2 [rad/s]".into(),
                        series: vel,
                    }],
                ),
            ));
            out.push((
                "fig4_pendulum_control".into(),
                figure(
                    "salgado2014: control torques, x* = pi/2",
                    vec![Panel {
                        y_label: "u [N m]".into(),
                        series: ctl,
                    }],
                ),
            ));
            out.push((
                "fig5_pendulum_energy".into(),
                figure(
                    "salgado2014: energy int u^2 dt, x* = pi/2",
                    vec![Panel {
                        y_label: "energy [N^2 m^2 s]".into(),
                        series: eng,
                    }],
                ),
            ));
        }
    }
    let mut q1 = Vec::new();
    let mut q2 = Vec::new();
    let mut norms = Vec::new();
    let mut norms_noise = Vec::new();
    let mut energy = Vec::new();
    for (k, (law, label)) in LAWS.iter().enumerate() {
        if let Some(ts) = series(runs, &format!("arm_{law}_clean")) {
            q1.extend(line(ts, "state.q1", label, k));
            q2.extend(line(ts, "state.q2", label, k));
            norms.extend(error_norm(ts, label, k));
            energy.extend(cumulative_energy(
                ts,
                &["input.tau1", "input.tau2"],
                label,
                k,
            ));
        }
        if let Some(ts) = series(runs, &format!("arm_{law}_noise")) {
            norms_noise.extend(error_norm(ts, label, k));
        }
    }
    if let Some(ts) = series(runs, "arm_pd_clean") {
        if let Some((x, y)) = column(ts, "reference.q1") {
            q1.push(Series {
                label: "reference".into(),
                x: x.clone(),
                y: y.clone(),
                dashed: true,
                colour: None,
                markers: false,
            });
            q2.push(Series {
                label: "reference".into(),
                x,
                y,
                dashed: true,
                colour: None,
                markers: false,
            });
        }
    }
    out.push((
        "fig7_8_arm_positions".into(),
        figure(
            "salgado2014: arm joint positions (noise-free)",
            vec![
                Panel {
                    y_label: "q1 [rad]".into(),
                    series: q1,
                },
                Panel {
                    y_label: "q2 [rad]".into(),
                    series: q2,
                },
            ],
        ),
    ));
    out.push((
        "fig9_10_arm_error_norms".into(),
        figure(
            "salgado2014: arm tracking-error norms",
            vec![
                Panel {
                    y_label: "|e| clean [rad]".into(),
                    series: norms,
                },
                Panel {
                    y_label: "|e| noisy [rad]".into(),
                    series: norms_noise,
                },
            ],
        ),
    ));
    out.push((
        "fig11_12_arm_energy".into(),
        figure(
            "salgado2014: arm energy int |u|^2 dt (noise-free)",
            vec![Panel {
                y_label: "energy [N^2 m^2 s]".into(),
                series: energy,
            }],
        ),
    ));
    // The final window the claims read, shaded; the control torques zoomed on the last 0.2 s,
    // where TWT's and SPDSTA's chattering is the point.
    if let Some(m) = metrics(runs, "pendulum_pd_half_pi") {
        let [a, b] = m.final_window;
        for (stem, fig) in &mut out {
            if stem.starts_with("fig1") || stem.starts_with("fig2") || stem.starts_with("fig4") {
                fig.shade = Some(slidemode_plot::Shade {
                    from: a,
                    to: b,
                    label: "final window (claims)".into(),
                });
            }
            if stem.starts_with("fig4") {
                fig.zoom = Some(crate::plots::zoom_on_last(b, 0.2, None));
            }
        }
    }
    out
}
