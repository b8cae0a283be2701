//! shtessel2012: Y. Shtessel, M. Taleb, F. Plestan, "A novel adaptive-gain supertwisting sliding
//! mode controller: methodology and application", Automatica 48 (2012) 759–769, §4.

use serde_json::json;

use crate::claims::{Claim, Verdict};
use crate::measure::{column, full, max_abs_after, mean_after, metrics, num, series};
use crate::plots::{figure, line, panel, zoom_on_last};
use crate::registry::StudyDef;
use crate::runner::{Options, Run};

const SCENARIOS: &[(&str, &str)] = &[
    (
        "astw_1000N",
        include_str!("../../../scenarios/studies/shtessel2012/astw_1000N.toml"),
    ),
    (
        "astw_500N",
        include_str!("../../../scenarios/studies/shtessel2012/astw_500N.toml"),
    ),
    (
        "constant_4000_1000N",
        include_str!("../../../scenarios/studies/shtessel2012/constant_4000_1000N.toml"),
    ),
    (
        "astw_1000N_mass_plus30",
        include_str!("../../../scenarios/studies/shtessel2012/astw_1000N_mass_plus30.toml"),
    ),
    (
        "astw_1000N_mass_minus30",
        include_str!("../../../scenarios/studies/shtessel2012/astw_1000N_mass_minus30.toml"),
    ),
    (
        "astw_1000N_model_acceleration",
        include_str!("../../../scenarios/studies/shtessel2012/astw_1000N_model_acceleration.toml"),
    ),
];

/// The study.
pub const STUDY: StudyDef = StudyDef {
    name: "shtessel2012",
    title: "Adaptive-gain super-twisting control of an electropneumatic actuator (Shtessel, Taleb, Plestan 2012, §4)",
    citation: "Y. Shtessel, M. Taleb, F. Plestan, Automatica 48 (2012) 759–769, doi:10.1016/j.automatica.2012.02.024",
    source: "the paper",
    introduction: "The electropneumatic actuator P4 (simulation model: ISO 6358 valve flows, second-order servodistributor, \
stiction and Stribeck friction, ±10 V command) tracks a reference with the adaptive-gain super-twisting law C5 applied to \
σ = ë + 2ξωn ė + ωn² e (59), ξ = 0.7, ωn = 50 rad/s, through the pre-feedback u = b0⁻¹(−a0 + ν) (61) computed from the \
control model (polytropic chambers, q = φ + ψ u). Controller sampled at 1 ms with ZOH, tuning ε = 1, γ1 = 2, ω1 = 200, \
αm = η = 0.01, μ = 0.7 as printed; an unknown external force of 1000 N and of 500 N; the constant gain α = 4000 for comparison. \
The paper's results are experimental; this is a simulation replica.",
    substitutes: "- **Plant.** The paper gives the bench only in outline; the simulation model's numbers (area, stroke, dead volume, \
conductance, critical ratio, friction levels, valve bandwidth, mass 17 kg, viscous friction 30 N s/m) are the spec's **[S]** \
values (`spec/plants.md` P4), not the bench's. The control model shares them (no mismatch) except in the sensitivity runs.\n\
- **Reference.** Fig. 5's trajectory is only drawn; a 3 cm, 1 rad/s sine is used (smooth, derivatives to the third exist).\n\
- **Perturbation.** Fig. 9's force is only drawn; the load is ramped from 0 at 3 s to its level at 3.5 s (a step cannot be \
applied by a load actuator) and held to the end, opposing positive motion.\n\
- **Measurement path.** Pressures, velocity and position are read from the plant state (no noise, no differentiator lag: \
an idealization); the acceleration in σ and in a0 is the backward difference of the velocity at the 1 ms controller sample, \
as the bench differentiates its measurements (seed 003 §3.1 describes the same bench). The other reading, the acceleration \
from the control model's force balance `(A(pP − pN) − bv v)/M`, is run too (`astw_1000N_model_acceleration`): it cannot see \
the unknown force, so the force enters σ' as `2ξωn F/M` and, even with σ driven to 0, the position \
keeps the bias `F/(M ωn²)`; the row `beyond_model_acceleration` shows what that does.\n\
- **Constant gain.** `α = 4000` is read as the same law with α frozen and `β = 2εα = 8000`, explicit Euler at 1 ms.\n\
- **Thresholds.** \"Accurate tracking\" is read as max |e| ≤ 3 mm (10 % of the amplitude) over t ≥ 1 s; \"far from \
saturation\" as peak |u| ≤ 5 V (half the range); chattering as the input's total variation per second.\n\
- **Sensitivity.** The plant mass is changed by ±30 % while the control model keeps 17 kg; the rows marked \
*beyond the paper* compare the tracking error with the nominal run. How far the conclusions depend on the substitutes is \
read from those rows: the mass moves the result little (the rows `beyond_mass_*`), the acceleration path decides it \
(`beyond_model_acceleration`), and the load profile sets the transient: the largest error comes at the load's onset, and \
a slower ramp than the 0.5 s substitute would lower it, a step would raise it (the adaptation rate ω1·sqrt(γ1/2) = 200 s⁻¹ \
limits how fast α and β = 2εα can follow).",
    scenarios: SCENARIOS,
    evaluate,
    figures,
    full_resolution: &["error.position", "controller.position.alpha"],
    conventions: &[crate::conventions::Convention {
        id: "stage_pressures",
        name: "the pressures the pressure rates and the piston force read inside an RK4 stage",
        used: "clamped to [p_e, p_s], as the flows read them",
        alternative: "the stage's raw pressures (the flows still clamped)",
        overrides: &[("plant.stage_pressures", "\"raw\"")],
        applies: |_| true,
    }],
    tables: crate::registry::no_tables,
};

const ERROR: &str = "error.position";
const ALPHA: &str = "controller.position.alpha";
const IN_BAND: &str = "controller.position.in_band";
const INPUT: &str = "input.voltage";
/// `α_m` of every shtessel2012 scenario, with room for rounding: at the floor α' = η > 0 by
/// design, which is the rule too.
const ALPHA_FLOOR: f64 = 0.01 * 1.01;
/// Load onset [s] of every shtessel2012 scenario.
const LOAD_START: f64 = 3.0;

/// Samples of α that follow the rule's direction: decreasing (or at the floor) while
/// |σ| < μ, increasing while |σ| ≥ μ; and the number of re-growth episodes (a decrease followed
/// by an increase).
fn adaptation_pattern(
    ts: &slidemode_sim::recorder::TimeSeries,
) -> Option<(f64, f64, usize, usize)> {
    let (_, a) = column(ts, ALPHA)?;
    let (_, b) = column(ts, IN_BAND)?;
    let (mut in_band, mut in_band_down, mut out, mut out_up) = (0usize, 0usize, 0usize, 0usize);
    let (mut decreases, mut regrowths, mut falling) = (0usize, 0usize, false);
    for k in 0..a.len().saturating_sub(1) {
        let d = a[k + 1] - a[k];
        if b[k] > 0.5 {
            in_band += 1;
            if d < 0.0 || a[k] <= ALPHA_FLOOR {
                in_band_down += 1;
            }
        } else {
            out += 1;
            if d > 0.0 {
                out_up += 1;
            }
        }
        if d < 0.0 && !falling {
            decreases += 1;
            falling = true;
        } else if d > 0.0 && falling {
            regrowths += 1;
            falling = false;
        }
    }
    let share = |n: usize, of: usize| if of == 0 { 0.0 } else { n as f64 / of as f64 };
    Some((
        share(in_band_down, in_band),
        share(out_up, out),
        decreases,
        regrowths,
    ))
}

fn evaluate(runs: &[Run], options: &Options) -> Vec<Claim> {
    let mut claims = Vec::new();
    let from = options
        .fast_duration
        .map_or(1.0, |d| (1.0_f64).min(0.25 * d));
    let claim = Claim::new;
    let e_max =
        |run: &str, after: f64| full(runs, run).and_then(|ts| max_abs_after(ts, ERROR, after));
    let peak = |run: &str| {
        metrics(runs, run)
            .and_then(|m| m.inputs.get("voltage"))
            .map(|c| c.peak)
    };
    let tv = |run: &str| {
        metrics(runs, run)
            .and_then(|m| m.inputs.get("voltage"))
            .map(|c| c.total_variation_per_second)
    };

    for (run, level) in [("astw_1000N", "1000 N"), ("astw_500N", "500 N")] {
        let e = e_max(run, from);
        let settled = e_max(run, LOAD_START + 1.5);
        claims.push(claim(
            &format!("accurate_tracking_{}", run.trim_start_matches("astw_")),
            &format!("the position tracking is accurate despite the unknown {level} perturbation"),
            "§4, Figs. 5–6 (1000 N), Fig. 10 (500 N)",
            "max |y − yd| over t ≥ 1 s (the verdict; load transient included); holds if ≤ 3 mm. Also max over t ≥ 4.5 s (after the load transient)",
            json!({ "max_after_1s": num(e), "max_after_4.5s": num(settled) }),
            Verdict::judge(e, |v| *v <= 3e-3),
            format!("run {run}; the load ramps in from 3 s"),
        ));
    }

    let pattern = series(runs, "astw_1000N").and_then(adaptation_pattern);
    let (down, up, decreases, regrowths) = match pattern {
        Some((d, u, n1, n2)) => (Some(d), Some(u), n1, n2),
        None => (None, None, 0, 0),
    };
    claims.push(claim(
        "alpha_decreases_in_sliding",
        "the gain α decreases once the real sliding mode |σ| < μ is established",
        "§3 (14), §4, Fig. 7",
        "share of controller samples with |σ| < μ in which α decreases (or sits at αm), and the number of decrease episodes; holds if the share ≥ 0.95 and α decreased at least once",
        json!({ "share": num(down), "decrease_episodes": decreases }),
        Verdict::judge(down, |d| *d >= 0.95 && decreases >= 1),
        "run astw_1000N".into(),
    ));
    claims.push(claim(
        "alpha_regrows_when_lost",
        "α re-grows when the real sliding mode is lost",
        "§3 (14), §4, Fig. 7",
        "share of samples with |σ| ≥ μ in which α increases, and the number of re-growth episodes after a decrease; holds if the share ≥ 0.95 and at least one re-growth",
        json!({ "share": num(up), "regrowth_episodes": regrowths }),
        Verdict::judge(up, |u| *u >= 0.95 && regrowths >= 1),
        "run astw_1000N".into(),
    ));

    let load_from = options
        .fast_duration
        .map_or(LOAD_START, |d| LOAD_START.min(0.75 * d));
    let mean_alpha = |run: &str| full(runs, run).and_then(|ts| mean_after(ts, ALPHA, load_from));
    let (a1000, a500) = (mean_alpha("astw_1000N"), mean_alpha("astw_500N"));
    claims.push(claim(
        "alpha_lower_at_500N",
        "α is lower with the 500 N perturbation than with 1000 N",
        "§4, Figs. 7 and 11",
        "mean α over t ≥ 3 s (the loaded part), 500 N vs 1000 N; holds if lower",
        json!({ "1000N": num(a1000), "500N": num(a500) }),
        Verdict::judge(a1000.zip(a500), |(a, b)| b < a),
        "runs astw_1000N and astw_500N".into(),
    ));
    let (e1000, e500) = (
        e_max("astw_1000N", load_from),
        e_max("astw_500N", load_from),
    );
    claims.push(claim(
        "error_smaller_at_500N",
        "the tracking error is smaller with the 500 N perturbation",
        "§4, Figs. 6 and 10",
        "max |y − yd| over t ≥ 3 s, 500 N vs 1000 N; holds if smaller",
        json!({ "1000N": num(e1000), "500N": num(e500) }),
        Verdict::judge(e1000.zip(e500), |(a, b)| b < a),
        "runs astw_1000N and astw_500N".into(),
    ));
    let p1000 = peak("astw_1000N");
    claims.push(claim(
        "input_far_from_saturation",
        "the control input stays far from the ±10 V saturation",
        "§4, Fig. 8",
        "peak |u| over the metric window (t ≥ 1 s) with 1000 N; holds if ≤ 5 V",
        num(p1000),
        Verdict::judge(p1000, |p| *p <= 5.0),
        format!(
            "run astw_1000N; read with accurate_tracking_1000N: a small input while the error is {} m \
             (the piston pushed to its end stop when the error exceeds 5 cm) is not the paper's situation",
            num(e_max("astw_1000N", from))
        ),
    ));
    let pc = peak("constant_4000_1000N");
    claims.push(claim(
        "constant_gain_larger_input",
        "with the constant gain α = 4000 the control input is larger",
        "§4, Figs. 8 and 12",
        "peak |u| (t ≥ 1 s), constant vs adaptive, 1000 N; holds if larger",
        json!({ "adaptive": num(p1000), "constant_4000": num(pc) }),
        Verdict::judge(p1000.zip(pc), |(a, c)| c > a),
        "runs astw_1000N and constant_4000_1000N (|u| is clipped at 10 V by the actuator)".into(),
    ));
    let (ta, tc) = (tv("astw_1000N"), tv("constant_4000_1000N"));
    claims.push(claim(
        "constant_gain_more_chattering",
        "the constant gain chatters more than the adaptive gain",
        "§4, Fig. 12, §1",
        "total variation of u per second (t ≥ 1 s), constant vs adaptive; holds if larger",
        json!({ "adaptive": num(ta), "constant_4000": num(tc), "ratio": num(ta.zip(tc).map(|(a, c)| c / a)) }),
        Verdict::judge(ta.zip(tc), |(a, c)| c > a),
        "runs astw_1000N and constant_4000_1000N".into(),
    ));
    let ec = e_max("constant_4000_1000N", from);
    let ea = e_max("astw_1000N", from);
    claims.push(claim(
        "beyond_constant_gain_tracks",
        "beyond the paper: the over-estimated constant gain tracks within 3 mm under 1000 N",
        "beyond the paper (§4's comparison, tracking not reported)",
        "max |y − yd| over t ≥ 1 s; holds if ≤ 3 mm",
        json!({ "constant_4000": num(ec), "adaptive": num(ea) }),
        Verdict::judge(ec, |v| *v <= 3e-3),
        "run constant_4000_1000N".into(),
    ));
    for (run, label) in [
        ("astw_1000N_mass_plus30", "+30 %"),
        ("astw_1000N_mass_minus30", "−30 %"),
    ] {
        let e = e_max(run, from);
        claims.push(claim(
            &format!("beyond_mass_{}", if label.starts_with('+') { "plus30" } else { "minus30" }),
            &format!("beyond the paper: the 1000 N result does not depend on the substitute mass ({label} plant mass, model unchanged)"),
            "beyond the paper (sensitivity to the [S] mass)",
            "max |y − yd| over t ≥ 1 s against the nominal run; holds if within a factor 1.5 either way",
            json!({ "perturbed": num(e), "nominal": num(ea) }),
            Verdict::judge(e.zip(ea), |(p, n)| *p <= 1.5 * n && *n <= 1.5 * p),
            format!("runs {run} and astw_1000N"),
        ).extending("accurate_tracking_1000N"));
    }
    let em = e_max("astw_1000N_model_acceleration", from);
    claims.push(claim(
        "beyond_model_acceleration",
        "beyond the paper: the 1000 N tracking is as accurate when the acceleration comes from the control model's force balance",
        "beyond the paper (measurement path reading)",
        "max |y − yd| over t ≥ 1 s, model acceleration vs differenced velocity; holds if ≤ 3 mm",
        json!({ "model_acceleration": num(em), "velocity_difference": num(ea) }),
        Verdict::judge(em, |v| *v <= 3e-3),
        "runs astw_1000N_model_acceleration and astw_1000N".into(),
    ).extending("accurate_tracking_1000N"));
    // The claims whose numbers share one unit.
    crate::claims::set_units(
        &mut claims,
        &[
            ("accurate_tracking", "m"),
            ("error_smaller_at_500N", "m"),
            ("input_far_from_saturation", "V"),
            ("constant_gain_larger_input", "V"),
            ("beyond_constant_gain_tracks", "m"),
            ("beyond_mass", "m"),
            ("beyond_model_acceleration", "m"),
        ],
    );
    claims
}

fn figures(runs: &[Run]) -> Vec<(String, slidemode_plot::Figure)> {
    let (Some(a), Some(h)) = (series(runs, "astw_1000N"), series(runs, "astw_500N")) else {
        return Vec::new();
    };
    let c = series(runs, "constant_4000_1000N");
    let two = |col: &str, unit: &str| {
        panel(
            unit,
            [
                line(a, col, "1000 N", false, 0, 0.0),
                line(h, col, "500 N", false, 1, 0.0),
            ],
        )
    };
    let mut input = vec![line(a, INPUT, "adaptive, 1000 N", false, 0, 0.0)];
    if let Some(c) = c {
        input.push(line(
            c,
            INPUT,
            "constant alpha = 4000, 1000 N",
            false,
            2,
            0.0,
        ));
    }
    let panels = vec![
        panel(
            "position [m]",
            [
                line(a, "output.position", "y (1000 N)", false, 0, 0.0),
                line(a, "reference.position", "yd", true, 5, 0.0),
            ],
        ),
        two(ERROR, "y - yd [m]"),
        two(ALPHA, "alpha(t)"),
        panel("input [V]", input),
        two("disturbance.force", "force [N]"),
    ];
    let mut fig = figure("shtessel2012: position, error, gain, input, force", panels);
    // The input panel zoomed on the run's last 0.1 s: the constant gain's chattering.
    fig.zoom = metrics(runs, "astw_1000N").map(|m| zoom_on_last(m.window[1], 0.1, Some(3)));
    vec![("figs5_12".into(), fig)]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn constants_match_the_scenarios() {
        for (name, text) in SCENARIOS {
            assert!(text.contains("start = 3.0 }"), "{name}: load onset");
            if name.starts_with("astw") {
                assert!(text.contains("alpha_min = 0.01\n"), "{name}: alpha_min");
            }
        }
    }
}
