//! differentiators: every differentiator of the library under standard conditions (two signals,
//! 1 ms and 50 ms, white noise at 40, 30 and 20 dB, quantization), ranked per criterion, and the
//! field's claims computed from runs made for them (`scripts/gen-differentiators` writes the
//! scenarios).

use serde_json::json;
use slidemode_plot::{Figure, Panel, Series};
use slidemode_sim::differentiation::{DifferentiationMetrics, EstimateError};
use slidemode_sim::JobOutput;

use crate::claims::{Claim, Verdict};
use crate::measure::{num, run};
use crate::registry::StudyDef;
use crate::runner::{Options, Run};

/// The study.
pub const STUDY: StudyDef = StudyDef {
    name: "differentiators",
    title: "Differentiators: the library under standard conditions, and the field's claims computed",
    citation: "slidemode's differentiation benchmark; claims from A. Levant, Int. J. Control 76 (2003), \
doi:10.1080/0020717031000099029; M. Livne, A. Levant, Automatica 50 (2014), doi:10.1016/j.automatica.2014.06.012; \
A. Levant, M. Livne, Eur. J. Control 55 (2020), doi:10.1016/j.ejcon.2019.08.006; S. Koch, M. Reichhartinger, M. Horn, \
L. Fridman, IEEE TAC 65 (2020), doi:10.1109/TAC.2019.2919237; R. Seeber, arXiv:2404.02770 (2024)",
    source: "the literature",
    introduction: "Every differentiator that differentiates a signal alone (the observers need a plant) runs on the same \
measurements: the backward difference, the Tustin filtered derivative (20 ms; 100 ms at 50 ms), the super-twisting \
differentiator explicit and implicit, Levant's second-order differentiator continuous, explicit and Taylor-augmented, \
the homogeneous family by its exact (eigenvalue-matching) discretization at d = -1, -1/2 and 0 (the linear high-gain \
differentiator), Levant's implicit Euler form, Levant & Livne's filtering differentiator (n_f = 2), a Savitzky-Golay \
fit (51 samples; 7 at 50 ms) and a Kalman filter on a chain of three integrators (tuned to the noise's variance). \
Standard conditions: f = sin t + 0.5 sin 3t (|f'''| <= 14.5, L = 15; L = 6 for the first-order ones) and C2 \
polynomial pieces (|f'''| <= 0.2, L = 1), sampled at 1 ms and 50 ms, without noise, with Gaussian white noise at \
SNR 40, 30 and 20 dB (the sines) and with a 1e-3 quantization. Errors are judged at each block's own sample \
instants over [2, 10] s. The claims come from runs made for them: uniform noise of 1e-5 .. 1e-2 for Levant's noise \
law, steps of 1 .. 20 ms without noise for the sampling law, alternating noise of 0.01 .. 10 (zero mean over every \
two samples) for the filtering differentiator, sin(pi t) at 50 ms for the discretizations, and polynomial pieces for \
the linear differentiator's floor.",
    substitutes: "- **Gains.** One tuning per signal (L from the signal's bound, r = 10 or 3 for the equal-eigenvalue \
gains), not each block's optimum: the ranking compares designs at comparable settings, and a reader can retune \
through `--scenarios`.\n\
- **The uniform differentiator** is the RED toolbox's uniform eigenvalue rule (every eigenvalue at \
-r |sigma|^(-1/(N+1)) (1 + mu |sigma|)) by the exact discretization: for n = 1 the structure of Cruz-Zavala, Moreno & \
Fridman's URED, for n = 2 an extension without a published proof, so its claim is a measurement.\n\
- **mu_i.** Levant's accuracy constants are unpublished; the claims fit the exponents, not the constants \
(`slidemode check` prints each run's mu_i).",
    scenarios: crate::differentiators_scenarios::SCENARIOS,
    evaluate,
    figures,
    full_resolution: &[],
    conventions: &[],
    tables,
};

/// The study metrics of run `name`.
fn study<'a>(runs: &'a [Run], name: &str) -> Option<&'a DifferentiationMetrics> {
    match &run(runs, name)?.outcome {
        Ok(JobOutput::Differentiation(r)) => Some(&r.metrics),
        _ => None,
    }
}

/// The error metrics of `label`'s estimate of order `order` in run `name`.
fn error<'a>(runs: &'a [Run], name: &str, label: &str, order: usize) -> Option<&'a EstimateError> {
    study(runs, name)?
        .differentiators
        .iter()
        .find(|d| d.label == label)?
        .orders
        .get(&format!("d{order}"))
}

/// The steady error `3 max|f'''| / r²` of the linear (`degree = 0`, `order = 2`) differentiator
/// `label` of the scenario `text`, with f''' the constant third derivative of each cubic
/// `signal.pieces` entry that overlaps `window`. `None` when the scenario is not of that form.
fn linear_floor_predicted(text: &str, label: &str, window: [f64; 2]) -> Option<f64> {
    let table: toml::Table = text.parse().ok()?;
    let number = |v: &toml::Value| v.as_float().or_else(|| v.as_integer().map(|i| i as f64));
    let block = table.get("differentiator")?.as_array()?.iter().find(|d| {
        d.get("label").and_then(toml::Value::as_str) == Some(label)
            && d.get("order").and_then(toml::Value::as_integer) == Some(2)
    })?;
    let r = number(block.get("r")?)?;
    let pieces = table.get("signal")?.get("pieces")?.as_array()?;
    let starts: Vec<f64> = pieces
        .iter()
        .map(|p| p.get("start").and_then(number))
        .collect::<Option<_>>()?;
    let mut worst = 0.0_f64;
    for (i, piece) in pieces.iter().enumerate() {
        let end = starts.get(i + 1).copied().unwrap_or(f64::INFINITY);
        let coefficients = piece.get("coefficients")?.as_array()?;
        if coefficients.len() > 4 {
            return None; // f''' would not be constant
        }
        if starts[i] < window[1] && end > window[0] {
            let third = coefficients.get(3).map_or(Some(0.0), number)? * 6.0;
            worst = worst.max(third.abs());
        }
    }
    (r > 0.0).then(|| 3.0 * worst / (r * r))
}

/// Least-squares slope of `log10 y` over `log10 x` (`None` with fewer than two positive pairs).
fn log_slope(points: &[(f64, f64)]) -> Option<f64> {
    let logs: Vec<(f64, f64)> = points
        .iter()
        .filter(|(x, y)| *x > 0.0 && *y > 0.0)
        .map(|(x, y)| (x.log10(), y.log10()))
        .collect();
    if logs.len() < 2 {
        return None;
    }
    let n = logs.len() as f64;
    let (mx, my) = logs
        .iter()
        .fold((0.0, 0.0), |(a, b), (x, y)| (a + x / n, b + y / n));
    let sxx: f64 = logs.iter().map(|(x, _)| (x - mx).powi(2)).sum();
    let sxy: f64 = logs.iter().map(|(x, y)| (x - mx) * (y - my)).sum();
    (sxx > 0.0).then(|| sxy / sxx)
}

/// The noise amplitudes of `noise_0 … noise_3`.
const NOISE: [f64; 4] = [1e-5, 1e-4, 1e-3, 1e-2];
/// The steps of `steps` \[ms\].
const STEPS_MS: [u32; 5] = [1, 2, 5, 10, 20];
/// The alternating noise of `filtering_0 … filtering_3`.
const ALTERNATING: [f64; 4] = [1e-2, 1e-1, 1.0, 10.0];
/// The initial errors of `uniform_0 … uniform_3`.
const UNIFORM_STARTS: [f64; 4] = [1.0, 1e2, 1e4, 1e6];
/// Tolerances of the fitted exponents: three decades of noise, 1.3 of steps.
const NOISE_TOLERANCE: f64 = 0.1;
const STEP_TOLERANCE: f64 = 0.5;

/// `(x, max error)` of `label`'s order `order` over a family of runs.
fn family(runs: &[Run], points: &[(String, f64, String)], order: usize) -> Option<Vec<(f64, f64)>> {
    points
        .iter()
        .map(|(name, x, label)| error(runs, name, label, order).map(|e| (*x, e.max_abs_error)))
        .collect()
}

fn noise_points() -> Vec<(String, f64, String)> {
    NOISE
        .iter()
        .enumerate()
        .map(|(k, eps)| (format!("noise_{k}"), *eps, "levant_taylor".to_string()))
        .collect()
}

fn step_points(form: &str) -> Vec<(String, f64, String)> {
    STEPS_MS
        .iter()
        .map(|ms| {
            (
                "steps".to_string(),
                *ms as f64 * 1e-3,
                format!("{form}_{ms}ms"),
            )
        })
        .collect()
}

/// A fitted-exponent claim: `|fit − theory| ≤ tolerance`.
#[allow(clippy::too_many_arguments)]
fn exponent_claim(
    id: &str,
    claim: &str,
    source: &str,
    metric: &str,
    points: Option<Vec<(f64, f64)>>,
    theory: f64,
    tolerance: f64,
    x_name: &str,
) -> Claim {
    let fit = points.as_deref().and_then(log_slope);
    let verdict = Verdict::judge(fit, |s| (s - theory).abs() <= tolerance);
    let value = match (&points, fit) {
        (Some(p), Some(s)) => json!({
            "fitted": num(Some(s)),
            "theory": num(Some(theory)),
            x_name: p.iter().map(|(x, _)| num(Some(*x))).collect::<Vec<_>>(),
            "max_abs_error": p.iter().map(|(_, y)| num(Some(*y))).collect::<Vec<_>>(),
        }),
        _ => serde_json::Value::Null,
    };
    let details = match fit {
        Some(s) => format!(
            "fitted exponent {s:.3} against {theory:.3} (tolerance {tolerance}); errors at each block's sample instants over the window"
        ),
        None => "a run did not finish".into(),
    };
    Claim::new(id, claim, source, metric, value, verdict, details)
}

fn evaluate(runs: &[Run], _options: &Options) -> Vec<Claim> {
    let mut claims = Vec::new();
    // Levant's noise law, per order.
    for i in 0..=2 {
        let theory = (3 - i) as f64 / 3.0;
        claims.push(exponent_claim(
            &format!("noise_law_d{i}"),
            &format!(
                "With noise of size eps, the error of Levant's differentiator in f^({i}) scales as eps^((n+1-i)/(n+1)) = eps^{theory:.3} (n = 2)"
            ),
            "Levant 2003 (the accuracy under noise); Livne & Levant 2014 (sampled, Taylor-augmented)",
            "max |z_i - f^(i)| over [2, 10] s against the uniform noise's amplitude 1e-5 .. 1e-2 (three decades), least-squares slope in log-log",
            family(runs, &noise_points(), i),
            theory,
            NOISE_TOLERANCE,
            "noise",
        ));
    }
    // Levant's sampling law, per order (Taylor-augmented).
    for i in 0..=2 {
        let theory = (3 - i) as f64;
        claims.push(exponent_claim(
            &format!("sampling_law_taylor_d{i}"),
            &format!(
                "Without noise, the error of the Taylor-augmented differentiator in f^({i}) scales as tau^(n+1-i) = tau^{theory} with the step tau (n = 2)"
            ),
            "Livne & Levant 2014 (the proper discretization keeps the sampled accuracy L tau^(n+1-i))",
            "max |z_i - f^(i)| over [2, 10] s for tau = 1, 2, 5, 10, 20 ms, least-squares slope in log-log",
            family(runs, &step_points("taylor"), i),
            theory,
            STEP_TOLERANCE,
            "step_s",
        ));
    }
    // Explicit Euler loses it for n ≥ 2 (the rate's exponent well below 2).
    {
        let points = family(runs, &step_points("explicit"), 1);
        let fit = points.as_deref().and_then(log_slope);
        let verdict = Verdict::judge(fit, |s| *s < 2.0 - STEP_TOLERANCE);
        claims.push(Claim::new(
            "sampling_law_explicit_loses_order",
            "The explicit Euler discretization of Levant's differentiator of order n >= 2 does not keep the sampled accuracy: the rate's error exponent falls below n = 2",
            "Livne & Levant 2014 (the naive discretization loses the accuracy)",
            "fitted log-log slope of max |z_1 - f'| over tau = 1 .. 20 ms, below 2 - 0.5",
            fit.map_or(serde_json::Value::Null, |s| json!({ "fitted": num(Some(s)), "theory_taylor": 2.0 })),
            verdict,
            fit.map_or("a run did not finish".into(), |s| format!("explicit Euler's exponent {s:.3}")),
        ));
    }
    // The filtering differentiator under alternating noise of growing amplitude.
    {
        let per = |label: &str| -> Option<Vec<f64>> {
            (0..ALTERNATING.len())
                .map(|k| error(runs, &format!("filtering_{k}"), label, 1).map(|e| e.max_abs_error))
                .collect()
        };
        let (filtered, plain) = (per("filtering_taylor"), per("levant_taylor"));
        let both = filtered.clone().zip(plain.clone());
        // A tenth of max |f'| = 1.
        let verdict = Verdict::judge(both.as_ref(), |(f, p)| {
            f.iter().all(|v| *v < 0.1) && p.iter().all(|v| *v > 0.1)
        });
        let growth = |v: &Vec<f64>| {
            log_slope(
                &ALTERNATING
                    .iter()
                    .copied()
                    .zip(v.iter().copied())
                    .collect::<Vec<_>>(),
            )
        };
        claims.push(Claim::new(
            "filtering_rejects_zero_mean_noise",
            "Levant & Livne's filtering differentiator keeps its error small under noise of small local average whatever its amplitude, where the unfiltered differentiator's error grows with it",
            "Levant & Livne 2020, abstract (noises of small local average, even unbounded)",
            "max |z_1 - f'| over [10, 20] s on sin t with alternating noise of +-0.01 .. +-10 at 1 ms (mean 0 over every two samples), n = 2, L = 2: filtered below 0.1 (a tenth of max |f'|) at every amplitude, unfiltered above",
            both.as_ref().map_or(serde_json::Value::Null, |(f, p)| json!({
                "amplitude": ALTERNATING.to_vec(),
                "filtered": f.iter().map(|v| num(Some(*v))).collect::<Vec<_>>(),
                "unfiltered": p.iter().map(|v| num(Some(*v))).collect::<Vec<_>>(),
                "filtered_growth_exponent": num(growth(f)),
                "unfiltered_growth_exponent": num(growth(p)),
            })),
            verdict,
            match &both {
                Some((f, p)) => format!(
                    "n_f = 2: {:.3e} .. {:.3e}; n_f = 0: {:.3e} .. {:.3e} (the unfiltered one saturates near max |f'| once it stops tracking)",
                    f[0], f[f.len() - 1], p[0], p[p.len() - 1]
                ),
                None => "a run did not finish".into(),
            },
        ));
    }
    // The uniform term: the convergence time against the initial error.
    {
        let times = |label: &str| -> Option<Vec<Option<f64>>> {
            (0..UNIFORM_STARTS.len())
                .map(|k| {
                    error(runs, &format!("uniform_{k}"), label, 1)
                        .map(|e| e.convergence_time.flatten())
                })
                .collect()
        };
        let (uniform, plain) = (times("uniform_exact"), times("red_exact"));
        let values = uniform.clone().zip(plain.clone());
        // Bounded: every start converges and the last two decades add at most 20 %; the
        // plain differentiator's time grows (three times or more over two decades, or it does
        // not converge within the window at all).
        let verdict = Verdict::judge(values.as_ref(), |(u, p)| {
            let bounded = match (u[u.len() - 2], u[u.len() - 1]) {
                (Some(a), Some(b)) => u.iter().all(Option::is_some) && b <= 1.2 * a.max(1e-3),
                _ => false,
            };
            let grows = match (p[1], p[2]) {
                (Some(a), Some(b)) => b > 3.0 * a,
                (Some(_), None) => true,
                _ => false,
            };
            bounded && grows
        });
        let show = |v: &[Option<f64>]| v.iter().map(|t| num(*t)).collect::<Vec<_>>();
        claims.push(Claim::new(
            "uniform_convergence_time",
            "With the uniform term, the robust exact differentiator's convergence time is bounded independently of the initial error; without it, it grows with the error",
            "Cruz-Zavala, Moreno & Fridman, IEEE TAC 56(11), 2011 (n = 1); the RED toolbox's uniform eigenvalue rule (Andritsch et al. 2021) for n = 2",
            "convergence_time of z_1 (|z_0 - f| < 1e-3 and |z_1 - f'| < 2e-2 kept from then to the window's end; null: not before the window [10, 20] s) on sin t from z_0(0) - f(0) = 1, 1e2, 1e4, 1e6, n = 2, exact form at 1 ms, r = 5, mu = 1",
            values.as_ref().map_or(serde_json::Value::Null, |(u, p)| json!({
                "initial_error": UNIFORM_STARTS.to_vec(),
                "uniform": show(u),
                "plain": show(p),
            })),
            verdict,
            "null: the error is still outside its band at the window's start".into(),
        ));
    }
    // The discretizations at 50 ms: THD + N of the second-derivative estimate.
    {
        let thd_n = |label: &str| -> Option<f64> {
            error(runs, "chattering_50ms", label, 2).and_then(|e| e.thd_n.flatten())
        };
        let values = thd_n("explicit")
            .zip(thd_n("implicit"))
            .zip(thd_n("exact"))
            .map(|((a, b), c)| (a, b, c));
        let verdict = Verdict::judge(values, |(ex, im, exact)| {
            *im < 0.2 * ex && *exact < 0.2 * ex
        });
        claims.push(Claim::new(
            "implicit_and_exact_remove_chattering_50ms",
            "Sampled at 50 ms, the implicit and the exact (eigenvalue-matching) discretizations remove the discretization chattering of the explicit one",
            "Koch, Reichhartinger, Horn & Fridman 2020; Carvajal-Rubio et al. 2021; Mojallizadeh, Brogliato & Acary 2021",
            "THD + N of z_2 (residual of a fit by a constant and the fundamental, over the fit) on sin(pi t) at 50 ms, over whole periods of [10, 30] s: implicit and exact below a fifth of explicit's",
            values.map_or(serde_json::Value::Null, |(a, b, c)| json!({
                "explicit": num(Some(a)), "implicit": num(Some(b)), "exact": num(Some(c)),
                "taylor": num(thd_n("taylor")),
            })),
            verdict,
            "the implicit form's smooth estimate carries the backward-Euler bias instead (Seeber 2024): see its max error in the tables".into(),
        ));
    }
    // The linear differentiator's floor under a bounded f'''.
    {
        let linear = error(runs, "linear_floor", "linear_exact", 1).map(|e| e.max_abs_error);
        let levant = error(runs, "linear_floor", "levant_taylor", 1).map(|e| e.max_abs_error);
        // Steady state of the linear error system with poles at −r under f''' = c:
        // z_1 − f' = −3c/r² (n = 2), at the window's worst piece; c and r are the run's own.
        let window = study(runs, "linear_floor").map(|m| m.window);
        let floor = run(runs, "linear_floor")
            .zip(window)
            .and_then(|(r, w)| linear_floor_predicted(&r.text, "linear_exact", w));
        let values = linear.zip(levant).zip(floor).map(|((l, s), f)| (l, s, f));
        let verdict = Verdict::judge(values, |(l, s, f)| *l >= 0.5 * f && *s <= 0.01 * l);
        claims.push(Claim::new(
            "linear_not_exact_under_bounded_derivative",
            "Under a bounded but nonzero f^(n+1) the linear high-gain differentiator cannot be exact (its error keeps a floor), while the robust exact differentiator's error vanishes to its discretization level",
            "Levant 1998/2003 (exactness for |f^(n+1)| <= L); Khalil & Praly 2014 (high-gain observers' steady error)",
            "max |z_1 - f'| over the window on C2 polynomial pieces (f''' = -0.2, 0.1, -0.05), 1 ms, no noise: linear (poles at -5) at least half its predicted floor 3 max|f'''|/r^2, Levant's below 1 % of the linear one's",
            values.map_or(serde_json::Value::Null, |(l, s, f)| json!({
                "linear": num(Some(l)), "levant": num(Some(s)), "linear_floor_predicted": num(Some(f)),
            })),
            verdict,
            values.map_or("a run did not finish".into(), |(l, s, f)| format!(
                "linear {l:.4e} against the floor {f:.4e}; Levant {s:.3e}"
            )),
        ));
    }
    // From the standard conditions: at 30 dB every sliding-mode differentiator beats the
    // backward difference on the rate (the reason the field exists).
    {
        let name = "std_sines_1ms_snr30";
        let sliding = [
            "sta_explicit",
            "sta_implicit",
            "levant_continuous",
            "levant_explicit",
            "levant_taylor",
            "levant_implicit",
            "red_exact",
            "filtering_taylor",
        ];
        let bd = error(runs, name, "backward_difference", 1).map(|e| e.l2_error);
        let worst = sliding
            .iter()
            .map(|l| error(runs, name, l, 1).map(|e| e.l2_error))
            .collect::<Option<Vec<f64>>>()
            .map(|v| v.into_iter().fold(0.0, f64::max));
        let values = bd.zip(worst);
        claims.push(Claim::new(
            "sliding_beats_backward_difference_30db",
            "With measurement noise, the sliding-mode differentiators estimate the rate far better than the backward difference, which amplifies the noise by 2/h",
            "Levant 1998; Salgado et al. 2014 (seed 000.s comparison)",
            "L2 error of z_1 over [2, 10] s on the sines at 1 ms with Gaussian noise at SNR 30 dB: the worst sliding-mode differentiator's below a tenth of the backward difference's",
            values.map_or(serde_json::Value::Null, |(b, w)| json!({ "backward_difference": num(Some(b)), "worst_sliding": num(Some(w)) })),
            Verdict::judge(values, |(b, w)| *w < 0.1 * b),
            String::new(),
        ));
    }
    claims
}

/// The blocks of the standard conditions, in table order.
const LABELS: [&str; 14] = [
    "backward_difference",
    "filtered_derivative",
    "sta_explicit",
    "sta_implicit",
    "levant_continuous",
    "levant_explicit",
    "levant_taylor",
    "levant_implicit",
    "red_exact",
    "homogeneous_half_exact",
    "linear_exact",
    "filtering_taylor",
    "savitzky_golay",
    "kalman",
];

/// The standard conditions' runs, in column order.
fn conditions(runs: &[Run]) -> Vec<&str> {
    runs.iter()
        .map(|r| r.name.as_str())
        .filter(|n| n.starts_with("std_"))
        .collect()
}

/// One ranking table: per block and condition, its rank by `criterion` (1: best) and value.
fn ranking(
    runs: &[Run],
    title: &str,
    order: usize,
    criterion: fn(&EstimateError) -> f64,
) -> String {
    let columns = conditions(runs);
    let mut s = format!(
        "### {title}\n\nRank among the blocks that estimate f^({order}) (1 is best), with the value. \
Columns: signal, sample time, condition.\n\n| block | {} | mean rank |\n|---|{}---|\n",
        columns
            .iter()
            .map(|c| c.trim_start_matches("std_").replace('_', " "))
            .collect::<Vec<_>>()
            .join(" | "),
        "---|".repeat(columns.len())
    );
    // Per condition, the values of every block that has the order.
    let table: Vec<Vec<Option<f64>>> = columns
        .iter()
        .map(|c| {
            LABELS
                .iter()
                .map(|l| {
                    error(runs, c, l, order)
                        .map(criterion)
                        .filter(|v| v.is_finite())
                })
                .collect()
        })
        .collect();
    for (b, label) in LABELS.iter().enumerate() {
        if table.iter().all(|col| col[b].is_none()) {
            continue;
        }
        let mut ranks = Vec::new();
        let cells: Vec<String> = table
            .iter()
            .map(|col| match col[b] {
                Some(v) => {
                    let rank = 1 + col.iter().flatten().filter(|w| **w < v).count();
                    ranks.push(rank as f64);
                    format!("{rank} ({})", crate::values::number(v))
                }
                None => "—".into(),
            })
            .collect();
        let mean = ranks.iter().sum::<f64>() / ranks.len().max(1) as f64;
        s.push_str(&format!(
            "| {label} | {} | {mean:.1} |\n",
            cells.join(" | ")
        ));
    }
    s.push('\n');
    s
}

fn tables(runs: &[Run]) -> String {
    let mut s = String::from("## Rankings under the standard conditions\n\n");
    s.push_str(&ranking(runs, "L2 error of the rate (z_1)", 1, |e| {
        e.l2_error
    }));
    s.push_str(&ranking(
        runs,
        "L-infinity error of the rate (z_1)",
        1,
        |e| e.max_abs_error,
    ));
    s.push_str(&ranking(
        runs,
        "Variance of the rate's error (z_1)",
        1,
        |e| e.error_variance,
    ));
    s.push_str(&ranking(
        runs,
        "L2 error of the second derivative (z_2)",
        2,
        |e| e.l2_error,
    ));
    s
}

/// The scaling laws in log-log (one panel each, a line per order) and the estimates and
/// errors of the 30 dB condition.
fn figures(runs: &[Run]) -> Vec<(String, Figure)> {
    let mut out = Vec::new();
    let law = |points: &dyn Fn(usize) -> Option<Vec<(f64, f64)>>| -> Vec<Series> {
        (0..=2)
            .filter_map(|i| {
                let p = points(i)?;
                let (x, y) = p.iter().map(|(x, y)| (x.log10(), y.log10())).unzip();
                Some(Series {
                    label: format!("z{i}"),
                    x,
                    y,
                    dashed: false,
                    colour: Some(i),
                    markers: false,
                })
            })
            .collect()
    };
    let log_log = |title: &str, x_label: &str, panels: Vec<Panel>| Figure {
        title: title.into(),
        x_label: x_label.into(),
        height: 110 + 230 * panels.len() as u32,
        panels,
        width: 1000,
        shade: None,
        zoom: None,
    };
    out.push((
        "noise_law".to_string(),
        log_log(
            "Levant's differentiator n = 2 (Taylor, 1 ms): error against the noise (slopes 1, 2/3, 1/3 in theory)",
            "log10 of the uniform noise's amplitude",
            vec![Panel {
                y_label: "log10 max error".into(),
                series: law(&|i| family(runs, &noise_points(), i)),
            }],
        ),
    ));
    out.push((
        "sampling_law".to_string(),
        log_log(
            "Levant's differentiator n = 2 without noise: error against the step (slopes 3, 2, 1 in theory)",
            "log10 of the step [s]",
            vec![
                Panel {
                    y_label: "log10 max error, Taylor".into(),
                    series: law(&|i| family(runs, &step_points("taylor"), i)),
                },
                Panel {
                    y_label: "log10 max error, explicit".into(),
                    series: law(&|i| family(runs, &step_points("explicit"), i)),
                },
            ],
        ),
    ));
    if let Some(Ok(output)) = run(runs, "std_sines_1ms_snr30").map(|r| &r.outcome) {
        let shown = subset(output.series(), &FIGURE_LABELS);
        for (name, figure) in slidemode_plot::differentiation_figures(&shown, "std_sines_1ms_snr30")
        {
            out.push((format!("snr30_{name}"), figure));
        }
    }
    out
}

/// The blocks the 30 dB figures show: one of each family, so each keeps its own colour and
/// the backward difference's ±100 m/s does not set the scale (the tables rank all of them).
const FIGURE_LABELS: [&str; 6] = [
    "levant_taylor",
    "filtering_taylor",
    "homogeneous_half_exact",
    "linear_exact",
    "savitzky_golay",
    "kalman",
];

/// The record's time, signal and measurement columns and the estimates and errors of `labels`.
fn subset(
    ts: &slidemode_sim::recorder::TimeSeries,
    labels: &[&str],
) -> slidemode_sim::recorder::TimeSeries {
    let keep: Vec<usize> = ts
        .columns
        .iter()
        .enumerate()
        .filter(|(_, c)| {
            let n = c.name.as_str();
            n == "time"
                || n.starts_with("signal.")
                || n.starts_with("measured.")
                || labels.iter().any(|l| {
                    n.starts_with(&format!("estimate.{l}."))
                        || n.starts_with(&format!("error.{l}."))
                })
        })
        .map(|(j, _)| j)
        .collect();
    let w = ts.columns.len();
    let mut out = slidemode_sim::recorder::TimeSeries::new(
        keep.iter().map(|j| ts.columns[*j].clone()).collect(),
    );
    for i in 0..ts.rows() {
        out.data.extend(keep.iter().map(|j| ts.data[i * w + j]));
    }
    out
}
