//! taleb2013: M. Taleb, A. Levant, F. Plestan, "Pneumatic actuator control: solution based on
//! adaptive twisting and experimentation", Control Engineering Practice 21 (2013) 727–736.

use serde_json::json;
use slidemode_sim::recorder::TimeSeries;

use crate::claims::{Claim, Verdict};
use crate::measure::{column, full, max_abs_after, mean_after, metrics, num, series};
use crate::plots::{figure, line, panel, zoom_on_last};
use crate::registry::StudyDef;
use crate::runner::{Options, Run};

macro_rules! scenario {
    ($name:literal) => {
        (
            $name,
            include_str!(concat!(
                "../../../scenarios/studies/taleb2013/",
                $name,
                ".toml"
            )),
        )
    };
}

const SCENARIOS: &[(&str, &str)] = &[
    scenario!("adaptive_square_3cm"),
    scenario!("adaptive_square_6cm"),
    scenario!("adaptive_sine_3cm"),
    scenario!("constant_square_3cm"),
    scenario!("constant_sine_3cm"),
    scenario!("adaptive_square_3cm_unloaded"),
    scenario!("adaptive_sine_3cm_mass_plus30"),
    scenario!("adaptive_sine_3cm_mass_minus30"),
    scenario!("adaptive_square_3cm_model_acceleration"),
];

/// The study.
pub const STUDY: StudyDef = StudyDef {
    name: "taleb2013",
    title: "Adaptive twisting control of an electropneumatic actuator (Taleb, Levant, Plestan 2013)",
    citation: "M. Taleb, A. Levant, F. Plestan, Control Engineering Practice 21 (2013) 727–736, doi:10.1016/j.conengprac.2013.01.005",
    source: "the paper",
    introduction: "The electropneumatic actuator P4 (simulation model: ISO 6358 valve flows, second-order servodistributor, \
stiction and Stribeck friction, ±10 V command) tracks filtered square waves and a sinusoid with the adaptive twisting law C6 \
on s = ė + r e (22), r = 30 1/s, through the pre-feedback u = F_nom⁻¹(−C_nom + w) (26) of the control model; detector (6), \
gain law (10) and leap (11) with the tuning (36): τ = 1 ms, N_T = 10, μ = 50, λ = λm = 20, q = 8, Km = 50, Kmm = 1, β = 2/3. \
The comparison is the same twisting law with the constant gain K = 4000. The paper's results are experimental; this is a \
simulation replica.",
    substitutes: "- **Plant.** The bench's numbers are the spec's **[S]** values (`spec/plants.md` P4: area, stroke, dead volume, \
conductance, friction levels, valve bandwidth, mass 17 kg); the control model shares them except in the sensitivity runs.\n\
- **Tuning.** The minus signs of (10) and the condition (9) on q were lost in the paper's text and are reconstructed \
(`spec/algorithms.md` C6); K(0) = Km.\n\
- **References.** Square waves of ±3 cm and ±6 cm, period 4 s, through a third-order filter with triple pole 10 1/s (so that \
ẏd, ÿd and yd⁽³⁾ exist), and a 3 cm sinusoid at 0.5 Hz; the paper's profiles are only drawn.\n\
- **Perturbation.** `F = 1000 sin(t)` N (the paper: \"about ±1000 N\" from a second actuator, drawn only).\n\
- **Measurement path.** Pressures, velocity and position are read from the plant state (no noise, no differentiator lag: an \
idealization); the acceleration in ṡ and in C_nom is the backward difference of the velocity at τ, as the bench provides \
ẏ and ÿ by differentiation (§3.1). The other reading, the control model's force balance (blind to the load), is run once \
(`adaptive_square_3cm_model_acceleration`).\n\
- **Constant gain.** `K = 4000` is the same law with K frozen: `r1 = K`, `r2 = βK`, sampled at τ.\n\
- **Theorem 1's bound.** `c` of `s'' = c + φ w` is estimated from the runs as `Δṡ/τ − (F_nom u + C_nom)` with the applied \
(saturated) u and φ = 1 (no model mismatch in that run); the bound is evaluated against the largest |c| of the run, not \
pointwise.\n\
- **Thresholds.** Transient error: max |e| over t ≥ 1 s; accuracy: RMS of e over the metric window; control magnitude: \
∫u² dt; chattering: total variation of u per second; \"tracks\" (rows beyond the paper): RMS e ≤ 3 mm.\n\
- **Sensitivity.** The plant mass is changed by ±30 % with the model at 17 kg (rows `beyond_mass_*`); the acceleration path \
is the second sensitivity (`beyond_model_acceleration`). With the [S] valve a full command gives `10 V · F_nom` of jerk \
(F_nom is recorded as `pre_feedback.b0` in every run), so K(1+β) above that value saturates the ±10 V input and the twisting degenerates into a relay: whether the leaps (11) \
drive K there decides the adaptive runs, and a stronger valve than the substitute moves that limit.",
    scenarios: SCENARIOS,
    evaluate,
    figures,
    full_resolution: &["error.position", "controller.position.gain"],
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

/// `(id, claim text, metric, (adaptive, constant))`.
type Comparison<'a> = (&'a str, &'a str, &'a str, (Option<f64>, Option<f64>));

const ERROR: &str = "error.position";
const GAIN: &str = "controller.position.gain";
const INPUT: &str = "input.voltage";

/// `(largest local maximum of K, largest |c|)` over `t ≥ from`, with `c` estimated from the
/// recorded samples (one per τ) as `Δṡ/τ − (F_nom u + C_nom)`.
fn theorem1(ts: &TimeSeries, from: f64) -> Option<(f64, f64, usize)> {
    let (t, k) = column(ts, GAIN)?;
    let (_, ds) = column(ts, "pre_feedback.sliding_rate")?;
    let (_, c_nom) = column(ts, "pre_feedback.a0")?;
    let (_, f_nom) = column(ts, "pre_feedback.b0")?;
    let (_, u) = column(ts, INPUT)?;
    let (mut k_max, mut c_max, mut maxima) = (0.0_f64, 0.0_f64, 0usize);
    for i in 1..t.len().saturating_sub(1) {
        if t[i] < from {
            continue;
        }
        let tau = t[i + 1] - t[i];
        let c = (ds[i + 1] - ds[i]) / tau - (f_nom[i] * u[i] + c_nom[i]);
        c_max = c_max.max(c.abs());
        if k[i] > k[i - 1] && k[i] >= k[i + 1] {
            maxima += 1;
            k_max = k_max.max(k[i]);
        }
    }
    Some((k_max, c_max, maxima))
}

fn evaluate(runs: &[Run], options: &Options) -> Vec<Claim> {
    let mut claims = Vec::new();
    let from = options.fast_duration.map_or(1.0, |d| 1.0_f64.min(0.25 * d));
    let claim = Claim::new;
    let e_max = |run: &str| full(runs, run).and_then(|ts| max_abs_after(ts, ERROR, from));
    let e_rms = |run: &str| {
        metrics(runs, run)
            .and_then(|m| m.errors.get("position"))
            .map(|e| e.rms)
    };
    let input = |run: &str| metrics(runs, run).and_then(|m| m.inputs.get("voltage"));
    let energy = |run: &str| input(run).map(|c| c.energy);
    let tv = |run: &str| input(run).map(|c| c.total_variation_per_second);

    let (k_loaded, k_free) = (
        full(runs, "adaptive_square_3cm").and_then(|ts| mean_after(ts, GAIN, from)),
        full(runs, "adaptive_square_3cm_unloaded").and_then(|ts| mean_after(ts, GAIN, from)),
    );
    claims.push(claim(
        "gain_adapts_to_perturbation",
        "K(t) adapts to the perturbation: it is larger under the ±1000 N load than without it",
        "§4, Figs. (gain K(t))",
        "mean K over t ≥ 1 s, loaded vs unloaded, 3 cm square; holds if larger when loaded",
        json!({ "loaded": num(k_loaded), "unloaded": num(k_free) }),
        Verdict::judge(k_loaded.zip(k_free), |(l, f)| l > f),
        "runs adaptive_square_3cm and adaptive_square_3cm_unloaded".into(),
    ));

    for (reference, adaptive, constant) in [
        ("square_3cm", "adaptive_square_3cm", "constant_square_3cm"),
        ("sine_3cm", "adaptive_sine_3cm", "constant_sine_3cm"),
    ] {
        let pair = |f: &dyn Fn(&str) -> Option<f64>| (f(adaptive), f(constant));
        let runs_text = format!("runs {adaptive} and {constant}");
        let rows: [Comparison; 4] = [
            (
                "smaller_transient_error",
                "a smaller transient error than the constant gain K = 4000",
                "max |y − yd| over t ≥ 1 s; holds if adaptive < constant",
                pair(&e_max),
            ),
            (
                "better_accuracy",
                "better accuracy than the constant gain K = 4000",
                "RMS of y − yd over the metric window; holds if adaptive < constant",
                pair(&e_rms),
            ),
            (
                "lower_control_magnitude",
                "a lower control magnitude than the constant gain K = 4000",
                "∫u² dt over the metric window; holds if adaptive < constant",
                pair(&energy),
            ),
            (
                "less_chattering",
                "less chattering than the constant gain K = 4000",
                "total variation of u per second over the metric window; holds if adaptive < constant",
                pair(&tv),
            ),
        ];
        for (id, text, metric, (a, c)) in rows {
            claims.push(claim(
                &format!("{id}_{reference}"),
                &format!("the adaptive gain gives {text} ({reference})"),
                "§4, comparison with K = 4000",
                metric,
                json!({ "adaptive": num(a), "constant_4000": num(c) }),
                Verdict::judge(a.zip(c), |(a, c)| a < c),
                runs_text.clone(),
            ));
        }
    }

    let bound = series(runs, "adaptive_square_3cm").and_then(|ts| theorem1(ts, from));
    // q of the tuning (36), as in every adaptive scenario of this study.
    let q = 8.0;
    claims.push(claim(
        "theorem1_gain_maxima_bound",
        "the local maxima of K stay below q·|c|/φ",
        "Theorem 1",
        "largest local maximum of K over t ≥ 1 s against q·max|c| (c estimated from the run, φ = 1); holds if below",
        json!({
            "largest_local_maximum": num(bound.map(|b| b.0)),
            "q_max_abs_c": num(bound.map(|b| q * b.1)),
            "local_maxima": bound.map(|b| b.2),
        }),
        Verdict::judge(bound, |(k, c, _)| *k <= q * c),
        "run adaptive_square_3cm; c from the recorded ṡ, C_nom, F_nom and the applied input".into(),
    ));

    for (reference, run) in [
        ("square_3cm", "adaptive_square_3cm"),
        ("square_6cm", "adaptive_square_6cm"),
        ("sine_3cm", "adaptive_sine_3cm"),
    ] {
        let e = e_rms(run);
        claims.push(claim(
            &format!("beyond_adaptive_tracks_{reference}"),
            &format!("beyond the paper: the adaptive twisting tracks the {reference} reference within 3 mm RMS under ±1000 N"),
            "beyond the paper (the paper shows the error plots, no number)",
            "RMS of y − yd over the metric window; holds if ≤ 3 mm",
            json!({ "rms": num(e), "max_after_1s": num(e_max(run)) }),
            Verdict::judge(e, |v| *v <= 3e-3),
            format!("run {run}"),
        ));
    }
    let nominal = e_rms("adaptive_sine_3cm");
    for (run, id, label) in [
        (
            "adaptive_sine_3cm_mass_plus30",
            "beyond_mass_plus30",
            "+30 %",
        ),
        (
            "adaptive_sine_3cm_mass_minus30",
            "beyond_mass_minus30",
            "−30 %",
        ),
    ] {
        let e = e_rms(run);
        claims.push(claim(
            id,
            &format!("beyond the paper: the sinusoid result does not depend on the substitute mass ({label} plant mass, model unchanged)"),
            "beyond the paper (sensitivity to the [S] mass)",
            "RMS of y − yd against the nominal run; holds if within a factor 1.5 either way",
            json!({ "perturbed": num(e), "nominal": num(nominal) }),
            Verdict::judge(e.zip(nominal), |(p, n)| *p <= 1.5 * n && *n <= 1.5 * p),
            format!("runs {run} and adaptive_sine_3cm"),
        ));
    }
    let (em, ev) = (
        e_rms("adaptive_square_3cm_model_acceleration"),
        e_rms("adaptive_square_3cm"),
    );
    claims.push(claim(
        "beyond_model_acceleration",
        "beyond the paper: the result does not depend on the acceleration path (control model's force balance instead of the differenced velocity)",
        "beyond the paper (measurement path reading)",
        "RMS of y − yd, model acceleration vs differenced velocity; holds if within a factor 1.5 either way",
        json!({ "model_acceleration": num(em), "velocity_difference": num(ev) }),
        Verdict::judge(em.zip(ev), |(m, v)| *m <= 1.5 * v && *v <= 1.5 * m),
        "runs adaptive_square_3cm_model_acceleration and adaptive_square_3cm".into(),
    ));
    // The claims whose numbers share one unit.
    crate::claims::set_units(
        &mut claims,
        &[
            ("smaller_transient_error", "m"),
            ("better_accuracy", "m"),
            ("lower_control_magnitude", "V^2 s"),
            ("less_chattering", "V/s"),
            ("beyond_adaptive_tracks", "m"),
            ("beyond_mass", "m"),
            ("beyond_model_acceleration", "m"),
        ],
    );
    claims
}

fn figures(runs: &[Run]) -> Vec<(String, slidemode_plot::Figure)> {
    let (Some(a), Some(c)) = (
        series(runs, "adaptive_square_3cm"),
        series(runs, "constant_square_3cm"),
    ) else {
        return Vec::new();
    };
    let pair = |col: &str, unit: &str| {
        panel(
            unit,
            [
                line(c, col, "constant K = 4000", false, 2, 0.0),
                line(a, col, "adaptive", false, 0, 0.0),
            ],
        )
    };
    let mut gain = vec![line(a, GAIN, "adaptive, loaded", false, 0, 0.0)];
    if let Some(u) = series(runs, "adaptive_square_3cm_unloaded") {
        gain.push(line(u, GAIN, "adaptive, unloaded", false, 1, 0.0));
    }
    let panels = vec![
        panel(
            "position [m]",
            [
                line(a, "output.position", "y (adaptive)", false, 0, 0.0),
                line(c, "output.position", "y (constant K)", false, 2, 0.0),
                line(a, "reference.position", "yd", true, 5, 0.0),
            ],
        ),
        pair(ERROR, "y - yd [m]"),
        panel("K(t)", gain),
        pair(INPUT, "input [V]"),
        panel(
            "force [N]",
            [line(a, "disturbance.force", "F", false, 3, 0.0)],
        ),
    ];
    let mut fig = figure("taleb2013: 3 cm square, adaptive vs constant K", panels);
    // The input panel zoomed on the run's last 0.1 s: the constant gain's chattering.
    fig.zoom =
        metrics(runs, "adaptive_square_3cm").map(|m| zoom_on_last(m.window[1], 0.1, Some(3)));
    vec![("square_3cm".into(), fig)]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn constants_match_the_adaptive_scenarios() {
        for (name, text) in SCENARIOS.iter().filter(|(n, _)| n.starts_with("adaptive")) {
            assert!(text.contains("\nq = 8.0\n"), "{name}: q");
            // theorem1 differences the record: one row per τ = 1 ms (dt 1e-5 s × 100).
            assert!(text.contains("dt = 1e-5\n"), "{name}: dt");
            assert!(text.contains("decimation = 100\n"), "{name}: decimation");
        }
    }
}
