//! aguilar2012: C. Aguilar-Ibañez, R. Garrido-Moctezuma, J. Davila, "Output feedback trajectory
//! stabilization of the uncertainty DC servomechanism system", ISA Trans. 51 (2012) 801–807.

use serde_json::json;
use slidemode_core::analysis::conditions::{pd_estimator_bound, pd_estimator_conditions};
use slidemode_core::analysis::gains::super_twisting_observer_conditions;
use slidemode_plot::{Figure, Panel, Series};

use crate::claims::{Claim, Verdict};
use crate::measure::{
    convergence_time, full, max_abs_after, max_abs_difference_after, num, series, settling_time,
};
use crate::plots::{figure, line, panel};
use crate::registry::StudyDef;
use crate::runner::{Options, Run};

const SCENARIOS: &[(&str, &str)] = &[
    (
        "sim_printed",
        include_str!("../../../scenarios/studies/aguilar2012/sim_printed.toml"),
    ),
    (
        "sim_lemma1",
        include_str!("../../../scenarios/studies/aguilar2012/sim_lemma1.toml"),
    ),
    (
        "sim_sampled_1ms",
        include_str!("../../../scenarios/studies/aguilar2012/sim_sampled_1ms.toml"),
    ),
    (
        "lab_estimator",
        include_str!("../../../scenarios/studies/aguilar2012/lab_estimator.toml"),
    ),
    (
        "lab_pd",
        include_str!("../../../scenarios/studies/aguilar2012/lab_pd.toml"),
    ),
    (
        "lab_estimator_explicit",
        include_str!("../../../scenarios/studies/aguilar2012/lab_estimator_explicit.toml"),
    ),
];

/// The study.
pub const STUDY: StudyDef = StudyDef {
    name: "aguilar2012",
    title: "Output feedback trajectory stabilization of the uncertain DC servomechanism (Aguilar-Ibañez, Garrido-Moctezuma, Davila 2012)",
    citation: "C. Aguilar-Ibañez, R. Garrido-Moctezuma, J. Davila, ISA Transactions 51 (2012) 801–807, doi:10.1016/j.isatra.2012.06.015",
    source: "the paper",
    introduction: "A DC motor–pendulum tracks a reference with a PD law plus a smooth uncertainty estimator ŵ (15), (24), \
the velocity coming from a super-twisting observer (12). §4.1 is a simulation (RK4, 1e-4 s); §4.2 a laboratory experiment, \
replicated here with an encoder quantizer, 1 ms sampled-data control and the paper's filtered reference.",
    substitutes: "- The observer's nominal model is `x̂2' = −f0 x̂2 + u`: the paper prints `+f0 x̂2`, its own error equation (13) requires `−`.\n\
- The sign of the `k L sech²` term: both the printed (24)/(26) `+` and Lemma 1's `−` are run (§4.1).\n\
- §4.2: the paper does not say how its platform discretized the estimator. At its gains (KM = 6000, 1 ms) explicit Euler is \
unstable (h·KM = 6 > 2), so the replica uses implicit Euler on ŵ (unconditionally stable) and reports the explicit run as a finding.\n\
- §4.2: the observer runs at the controller's 1 ms with explicit Euler on the quantized angle; the pendulum starts at rest at 0; \
`l` is computed from (21) by the estimator from the lab gains (the paper prints 38.04).\n\
- §4.2, Fig. 5's \"classical PD\" is `u = −kp e − kd ė` with the observer's velocity, without the estimator and the feedforward terms.\n\
- Thresholds: \"after about one second\" is read as settling into |x1 − xr| < 0.05 rad (5 % of the amplitude) within 2 s; \
\"clearly larger\" as at least twice; \"in the 1e-3 rad range\" as max |e| < 1e-2 rad. Steady state is t ≥ 5 s (§4.1) and t ≥ 4 s (§4.2).",
    scenarios: SCENARIOS,
    evaluate,
    figures,
    full_resolution: &["error.theta", "controller.theta.sliding_variable", "derivative.theta.x2_hat", "state.omega", "output.theta", "reference.theta"],
    conventions: &[],
    tables: crate::registry::no_tables,
};

fn evaluate(runs: &[Run], options: &Options) -> Vec<Claim> {
    let mut claims = Vec::new();
    // Steady-state windows start at 5 s (§4.1) and 4 s (§4.2); a fast run starts them halfway.
    let from = |t: f64| options.fast_duration.map_or(t, |d| t.min(0.5 * d));
    let (ss_sim, ss_lab) = (from(5.0), from(4.0));
    let claim = Claim::new;
    let missing = |id: &str, text: &str, source: &str, run: &str| Claim {
        id: id.into(),
        claim: text.into(),
        source: source.into(),
        metric: "-".into(),
        value: serde_json::Value::Null,
        verdict: Verdict::NotTestable,
        details: format!(
            "the run `{run}` did not finish (see its divergence message in the report)"
        ),
        conventions: Vec::new(),
        extends: None,
        unit: None,
    };

    // §4.1: both sign readings.
    for (run, reading) in [("sim_printed", "printed"), ("sim_lemma1", "lemma1")] {
        let Some(ts) = full(runs, run) else {
            claims.push(missing(&format!("sim_{reading}"), "§4.1 runs", "§4.1", run));
            continue;
        };
        let settle = settling_time(ts, "error.theta", 0.05);
        claims.push(claim(
            &format!("sim_follows_after_one_second_{reading}"),
            "the pendulum follows xr = sin(t/2) after about one second",
            "§4.1, Fig. 1",
            "settling time of |x1 − xr| into 0.05 rad; holds if ≤ 2 s",
            num(settle),
            Verdict::judge(settle, |t| *t <= 2.0),
            format!("run {run} (sign reading: {reading})"),
        ));
        let s_max = max_abs_after(ts, "controller.theta.sliding_variable", ss_sim);
        claims.push(claim(
            &format!("sim_s_below_8e-3_{reading}"),
            "|s| < 8e-3 in steady state",
            "§4.1, from (25)",
            "max |s| over t ≥ 5 s; holds if < 8e-3",
            num(s_max),
            Verdict::judge(s_max, |v| *v < 8e-3),
            format!("run {run} (sign reading: {reading})"),
        ));
        let e_max = max_abs_after(ts, "error.theta", ss_sim);
        claims.push(claim(
            &format!("sim_error_below_2.3e-3_{reading}"),
            "|x1 − xr| ≤ 2.3e-3 rad in steady state",
            "§4.1, Fig. 2",
            "max |x1 − xr| over t ≥ 5 s; holds if ≤ 2.3e-3 rad",
            num(e_max),
            Verdict::judge(e_max, |v| *v <= 2.3e-3),
            format!(
                "run {run} (sign reading: {reading}); x1 is the true angle (noise-free simulation)"
            ),
        ));
    }
    if let Some(ts) = full(runs, "sim_printed") {
        let t = convergence_time(ts, "derivative.theta.x2_hat", "state.omega", 1e-2);
        let late = max_abs_difference_after(ts, "derivative.theta.x2_hat", "state.omega", ss_sim);
        claims.push(claim(
            "sim_observer_finite_time",
            "the observer converges in finite time",
            "§4.1, Fig. 2 (observed velocity error), Lemma 2",
            "time after which |x̂2 − x2| < 1e-2 rad/s for good; holds if it converges before the end",
            json!({ "convergence_time": num(t), "max_error_after_5s": num(late) }),
            Verdict::from(t.is_some()),
            "run sim_printed".into(),
        ));
    }
    // Lemma 2 with d0 = 17.4, p = 0.5.
    let c = super_twisting_observer_conditions(3.7, 41.6, 17.4, 0.5);
    claims.push(claim(
        "lemma2_gains",
        "the observer gains a1 = 3.7, a2 = 41.6 satisfy Lemma 2 with d0 = 17.4, p = 0.5",
        "§3.2 Lemma 2, §4.1",
        "the Davila–Fridman–Levant inequalities a2 > d0 and a1 > sqrt(2/(a2 − d0))(a2 + d0)(1 + p)/(1 − p); holds if both",
        json!({ "a2": 41.6, "d0": 17.4, "a1": 3.7, "a1_bound": c[1].rhs, "printed_form_a1_gt_d0": c[2].holds }),
        Verdict::from(c[0].holds && c[1].holds),
        format!(
            "a2 > d0 holds (margin {:.3}); a1 > {:.3} is violated by {:.3}. The Lemma as printed (a1 > d0, a2 > ...) is violated too. \
             The observer still converges in the runs: the rule is sufficient, not necessary.",
            c[0].margin, c[1].rhs, -c[1].margin
        ),
    ));
    // The bound (25) and the design conditions (26).
    let (kp, kd, f0, b, r, l_slope, km) = (16.0_f64, 8.4, 0.1, 4.0, 15.32, 40.0, 12000.0);
    let disc = ((kd + f0) * (kd + f0) - 4.0 * kp).sqrt();
    let (ki, l) = (0.5 * (kd + f0) + 0.5 * disc, 0.5 * (kd + f0) - 0.5 * disc);
    let m = pd_estimator_bound(ki, b, r, l_slope, km);
    claims.push(claim(
        "bound_25",
        "the bound (25) gives |s| < 8e-3, hence |x1 − xr| ≤ 2.3e-3 rad",
        "(25), §4.1",
        "the root m of p(x) = ki|x| + b r tanh(L|x|) − r − L b r²/KM, and the error bound m/l it implies; holds if m < 8e-3 and m/l ≤ 2.3e-3 rad (both parts)",
        json!({ "m": num(m), "m_over_l": num(m.map(|m| m / l)), "l": l, "ki": ki }),
        Verdict::judge(m, |m| *m < 8e-3 && m / l <= 2.3e-3),
        format!(
            "l = {l:.4} from (21) (the paper prints 2.81); m/l is the steady-state error bound implied by s = ė + l e. \
             First part (m < 8e-3): {}; second part (m/l ≤ 2.3e-3 rad): {}",
            m.map_or("no root".into(), |m| format!("{} (m = {m:.4e})", if m < 8e-3 { "holds" } else { "fails" })),
            m.map_or("no root".into(), |m| format!("{} (m/l = {:.4e} rad)", if m / l <= 2.3e-3 { "holds" } else { "fails" }, m / l)),
        ),
    ));
    let cond = pd_estimator_conditions(kp, kd, f0, b, r, l_slope, km);
    claims.push(claim(
        "design_conditions_26",
        "the §4.1 gains satisfy the design conditions (26): (kd + f0)² > 4kp, KM > L b r², b, L > 1",
        "(26), §4.1",
        "each inequality evaluated; holds if all",
        json!(cond.iter().map(|c| json!({ "id": c.id, "lhs": c.lhs, "rhs": c.rhs, "holds": c.holds })).collect::<Vec<_>>()),
        Verdict::from(cond.iter().all(|c| c.holds)),
        format!("KM = {km} against L b r² = {:.1}", cond[1].rhs),
    ));

    // §4.2 laboratory replica.
    match (full(runs, "lab_estimator"), full(runs, "lab_pd")) {
        (Some(est), Some(pd)) => {
            let s_max = max_abs_after(est, "controller.theta.sliding_variable", ss_lab);
            claims.push(claim(
                "lab_s_below_0.06",
                "|s| < 0.06 in the experiment",
                "§4.2, from (25)",
                "max |s| over t ≥ 4 s; holds if < 0.06",
                num(s_max),
                Verdict::judge(s_max, |v| *v < 0.06),
                "run lab_estimator (s built from the observer's velocity and the quantized angle)"
                    .into(),
            ));
            let e_est = max_abs_after(est, "error.theta", ss_lab);
            let e_true = crate::measure::max_abs_difference_after(
                est,
                "output.theta",
                "reference.theta",
                4.0,
            );
            claims.push(claim(
                "lab_error_below_1.5e-3",
                "|x1 − xr| ≤ 1.5e-3 rad in the experiment",
                "§4.2, Fig. 4",
                "max |measured x1 − xr| over t ≥ 4 s; holds if ≤ 1.5e-3 rad",
                json!({ "measured": num(e_est), "true": num(e_true) }),
                Verdict::judge(e_est, |v| *v <= 1.5e-3),
                "run lab_estimator; measured = encoder angle, true = plant angle".into(),
            ));
            claims.push(claim(
                "lab_error_in_1e-3_range",
                "the tracking error stays in the 1e-3 rad range",
                "§4.2, Fig. 4",
                "max |x1 − xr| over t ≥ 4 s; holds if < 1e-2 rad",
                num(e_est),
                Verdict::judge(e_est, |v| *v < 1e-2),
                "run lab_estimator".into(),
            ));
            let e_pd = max_abs_after(pd, "error.theta", ss_lab);
            let ratio = e_pd.zip(e_est).map(|(a, b)| a / b);
            claims.push(claim(
                "lab_pd_error_larger",
                "with ŵ ≡ 0 (plain PD) the error is clearly larger",
                "§4.2, Figs. 4–5",
                "max |e| over t ≥ 4 s, PD / estimator; holds if ≥ 2",
                json!({ "pd": num(e_pd), "estimator": num(e_est), "ratio": num(ratio) }),
                Verdict::judge(ratio, |r| *r >= 2.0),
                "runs lab_pd and lab_estimator".into(),
            ));
        }
        _ => claims.push(missing(
            "lab",
            "§4.2 laboratory claims",
            "§4.2",
            "lab_estimator / lab_pd",
        )),
    }

    // Beyond the paper.
    if let (Some(cont), Some(samp)) = (full(runs, "sim_printed"), full(runs, "sim_sampled_1ms")) {
        let (a, b) = (
            max_abs_after(cont, "error.theta", ss_sim),
            max_abs_after(samp, "error.theta", ss_sim),
        );
        claims.push(claim(
            "beyond_sampled_1ms_keeps_2.3e-3",
            "beyond the paper: the §4.1 accuracy |x1 − xr| ≤ 2.3e-3 rad survives a 1 ms sampled-data implementation",
            "beyond the paper (§4.1 setup, observer and controller at 1 ms with ZOH, implicit ŵ)",
            "max |x1 − xr| over t ≥ 5 s, sampled vs continuous; holds if the sampled one is ≤ 2.3e-3",
            json!({ "continuous": num(a), "sampled_1ms": num(b) }),
            Verdict::judge(b, |v| *v <= 2.3e-3),
            "runs sim_printed and sim_sampled_1ms".into(),
        ).extending("sim_error_below_2.3e-3_printed"));
    }
    if let Some(r) = crate::measure::run(runs, "lab_estimator_explicit") {
        let (value, diverged) = match &r.outcome {
            Err(e) => (json!({ "diverged_at": e.time, "state": e.state }), true),
            Ok(_) => (json!({ "diverged_at": null }), false),
        };
        claims.push(claim(
            "beyond_explicit_estimator_at_lab_gains",
            "beyond the paper: the §4.2 estimator gains work with an explicit-Euler implementation at 1 ms",
            "beyond the paper (§4.2 gains, explicit Euler on ŵ)",
            "whether the run stays bounded; h·KM = 6 predicts instability (explicit Euler needs h·KM < 2)",
            value,
            Verdict::from(!diverged),
            "run lab_estimator_explicit".into(),
        ));
    }
    // s = ė + l e is a rate [rad/s]; errors are angles.
    crate::claims::set_units(
        &mut claims,
        &[
            ("sim_s_below", "rad/s"),
            ("lab_s_below", "rad/s"),
            ("sim_error_below", "rad"),
            ("lab_error_below", "rad"),
            ("lab_error_in", "rad"),
            ("beyond_sampled_1ms", "rad"),
        ],
    );
    claims
}

fn figures(runs: &[Run]) -> Vec<(String, Figure)> {
    let mut out = Vec::new();
    if let Some(ts) = series(runs, "sim_printed") {
        let panels = vec![
            panel(
                "position [rad]",
                [
                    line(ts, "state.theta", "x1", false, 0, 0.0),
                    line(ts, "reference.theta", "xr", true, 5, 0.0),
                ],
            ),
            panel(
                "velocity [rad/s]",
                [
                    line(ts, "state.omega", "x2", false, 0, 0.0),
                    line(
                        ts,
                        "derivative.theta.x2_hat",
                        "observer x2_hat",
                        false,
                        1,
                        0.0,
                    ),
                ],
            ),
            panel(
                "input [V]",
                [line(ts, "input.voltage", "tau", false, 2, 0.0)],
            ),
        ];
        out.push((
            "fig1_simulation".into(),
            figure(
                "aguilar2012 Fig. 1: closed loop, section 4.1 (printed sign)",
                panels,
            ),
        ));
    }
    let mut errors = Vec::new();
    for (k, (run, label)) in [
        ("sim_printed", "printed sign"),
        ("sim_lemma1", "Lemma-1 sign"),
    ]
    .iter()
    .enumerate()
    {
        if let Some(ts) = series(runs, run) {
            errors.extend(line(ts, "error.theta", label, false, k, 2.0));
        }
    }
    let mut observer = Vec::new();
    if let Some(ts) = series(runs, "sim_printed") {
        if let (Some((t, a)), Some((_, b))) = (
            crate::measure::column(ts, "derivative.theta.x2_hat"),
            crate::measure::column(ts, "state.omega"),
        ) {
            let (x, y): (Vec<f64>, Vec<f64>) = t
                .iter()
                .zip(a.iter().zip(&b))
                .filter(|(t, _)| **t >= 2.0)
                .map(|(t, (a, b))| (*t, a - b))
                .unzip();
            observer.push(Series {
                label: "x2_hat - x2".into(),
                x,
                y,
                dashed: false,
                colour: Some(2),
                markers: false,
            });
        }
    }
    out.push((
        "fig2_errors".into(),
        figure(
            "aguilar2012 Fig. 2: tracking and observer errors from 2 s",
            vec![
                Panel {
                    y_label: "x1 - xr [rad]".into(),
                    series: errors,
                },
                Panel {
                    y_label: "observer error [rad/s]".into(),
                    series: observer,
                },
            ],
        ),
    ));
    if let (Some(est), Some(pd)) = (series(runs, "lab_estimator"), series(runs, "lab_pd")) {
        let panels = vec![
            panel(
                "position [rad]",
                [
                    line(est, "output.theta", "x1 (estimator)", false, 0, 0.0),
                    line(est, "reference.theta", "xr", true, 5, 0.0),
                ],
            ),
            panel(
                "x1 - xr [rad]",
                [
                    line(pd, "error.theta", "plain PD (Fig. 5)", false, 1, 0.0),
                    line(est, "error.theta", "PD + estimator (Fig. 4)", false, 0, 0.0),
                ],
            ),
            panel(
                "input [V]",
                [
                    line(est, "input.voltage", "estimator", false, 0, 0.0),
                    line(pd, "input.voltage", "plain PD", false, 1, 0.0),
                ],
            ),
        ];
        out.push((
            "fig4_5_laboratory".into(),
            figure(
                "aguilar2012 Figs. 4-5: laboratory replica, with and without the estimator",
                panels,
            ),
        ));
    }
    // The steady-state window of the §4.1 claims (t ≥ 5 s), shaded on Fig. 1.
    if let Some(m) = crate::measure::metrics(runs, "sim_printed") {
        for (stem, fig) in &mut out {
            if stem == "fig1_simulation" {
                fig.shade = Some(slidemode_plot::Shade {
                    from: 5.0_f64.min(m.window[1]),
                    to: m.window[1],
                    label: "t >= 5 s (claims)".into(),
                });
            }
        }
    }
    out
}
