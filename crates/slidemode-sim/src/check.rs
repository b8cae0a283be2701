//! `slidemode check`: every gain condition that applies to a scenario's blocks, evaluated
//! against the bounds its `[assumptions]` state.
//!
//! A condition whose bound is not stated is listed as not checkable, with the key to add.

use serde::Serialize;
use slidemode_core::analysis::conditions::{
    adaptive_twisting_q_condition, backstepping_conditions, pd_estimator_bound,
    pd_estimator_conditions, pfto_exponent_condition, super_twisting_conditions,
    twisting_conditions,
};
use slidemode_core::analysis::gains::{
    super_twisting_differentiator_conditions, super_twisting_differentiator_gains,
    super_twisting_observer_conditions,
};
use slidemode_core::analysis::Condition;

use crate::scenario::{AssumptionsSpec, DerivativeSpec, LawSpec, Scenario, ScenarioFile};

/// One row of the report.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CheckRow {
    /// The scenario key of the block, e.g. `controller.law`, `derivative`.
    pub block: String,
    /// The condition's identifier.
    pub id: String,
    /// The inequality in words, with its source.
    pub inequality: String,
    /// `holds`, `violated`, `not_checkable` or `value` (a computed quantity, such as a bound).
    pub verdict: String,
    /// Left-hand side.
    pub lhs: Option<f64>,
    /// Right-hand side.
    pub rhs: Option<f64>,
    /// `lhs − rhs`.
    pub margin: Option<f64>,
    /// What is missing, or what a value means.
    pub note: String,
}

fn row(block: &str, c: &Condition, note: impl Into<String>) -> CheckRow {
    let mut note = note.into();
    if !c.rhs.is_finite() {
        note.push_str("; the bound is undefined here (the square root of a negative number), so it cannot hold");
    }
    CheckRow {
        block: block.to_string(),
        id: c.id.to_string(),
        inequality: c.inequality.to_string(),
        verdict: if c.holds { "holds" } else { "violated" }.to_string(),
        lhs: Some(c.lhs).filter(|v| v.is_finite()),
        rhs: Some(c.rhs).filter(|v| v.is_finite()),
        margin: Some(c.margin).filter(|v| v.is_finite()),
        note,
    }
}

fn missing(block: &str, id: &str, inequality: &str, keys: &str) -> CheckRow {
    CheckRow {
        block: block.to_string(),
        id: id.to_string(),
        inequality: inequality.to_string(),
        verdict: "not_checkable".to_string(),
        lhs: None,
        rhs: None,
        margin: None,
        note: format!("state {keys} in [assumptions]"),
    }
}

fn derivative_rows(
    block: &str,
    spec: &DerivativeSpec,
    a: &AssumptionsSpec,
    out: &mut Vec<CheckRow>,
) {
    match spec {
        DerivativeSpec::SuperTwisting {
            k1, k2, lipschitz, ..
        } => {
            let (k1, k2, bound) = match (k1, k2, lipschitz) {
                (_, _, Some(l)) => {
                    let (k1, k2) = super_twisting_differentiator_gains(*l);
                    (k1, k2, a.lipschitz.or(Some(*l)))
                }
                (Some(k1), Some(k2), None) => (*k1, *k2, a.lipschitz),
                _ => return,
            };
            match bound {
                Some(l) => {
                    for c in super_twisting_differentiator_conditions(k1, k2, l) {
                        out.push(row(block, &c, format!("k1 = {k1}, k2 = {k2}, L = {l}")));
                    }
                }
                None => out.push(missing(
                    block,
                    "levant1998",
                    "A1 gains against |f''| <= L (Levant 1998)",
                    "lipschitz",
                )),
            }
        }
        DerivativeSpec::SuperTwistingObserver { a1, a2, .. } => {
            match (a.disturbance_bound, a.observer_p) {
                (Some(d0), Some(p)) => {
                    for c in super_twisting_observer_conditions(*a1, *a2, d0, p) {
                        out.push(row(
                            block,
                            &c,
                            format!("a1 = {a1}, a2 = {a2}, d0 = {d0}, p = {p}"),
                        ));
                    }
                }
                _ => out.push(missing(
                    block,
                    "dfl2005",
                    "B1 gains against |w| <= d0 (Davila-Fridman-Levant 2005, seed 001 Lemma 2)",
                    "disturbance_bound and observer_p",
                )),
            }
        }
        _ => {}
    }
}

fn law_rows(
    spec: &LawSpec,
    sample_time: Option<f64>,
    a: &AssumptionsSpec,
    out: &mut Vec<CheckRow>,
) {
    let block = "controller.law";
    let (phi_m, phi_max) = (
        a.input_gain_min.unwrap_or(1.0),
        a.input_gain_max.unwrap_or(1.0),
    );
    match spec {
        LawSpec::Twisting { r1, r2 } => match a.disturbance_bound {
            Some(c) => {
                for (i, (r1, r2)) in r1.iter().zip(r2).enumerate() {
                    for cond in twisting_conditions(*r1, *r2, c, phi_m, phi_max) {
                        out.push(row(
                            &format!("{block}[{i}]"),
                            &cond,
                            format!("C = {c}, phi in [{phi_m}, {phi_max}]"),
                        ));
                    }
                }
            }
            None => out.push(missing(
                block,
                "twisting",
                "C3 on s'' = c + phi u, |c| <= C",
                "disturbance_bound",
            )),
        },
        LawSpec::SuperTwisting { k1, k2, .. } => match a.disturbance_rate_bound {
            Some(c) => {
                for (i, (k1, k2)) in k1.iter().zip(k2).enumerate() {
                    for cond in super_twisting_conditions(*k1, *k2, c) {
                        out.push(row(&format!("{block}[{i}]"), &cond, format!("C = {c}")));
                    }
                }
            }
            None => out.push(missing(
                block,
                "super_twisting",
                "C4 on s' = u + delta, |delta'| <= C",
                "disturbance_rate_bound",
            )),
        },
        LawSpec::BacksteppingSuperTwisting(c9) => {
            let explicit =
                c9.sliding_discretization == crate::scenario::DiscretizationSpec::ExplicitEuler;
            for i in 0..c9
                .k1
                .len()
                .min(c9.a1.len())
                .min(c9.k11.len())
                .min(c9.k21.len())
            {
                let b = format!("{block}[{i}]");
                let h = sample_time.unwrap_or(f64::NAN);
                let [lambda, outer, inner] =
                    backstepping_conditions(c9.k1[i], c9.a1[i], c9.k11[i], c9.k21[i], h);
                out.push(row(
                    &b,
                    &lambda,
                    format!("k1 = {}, a1 = {}", c9.k1[i], c9.a1[i]),
                ));
                if explicit {
                    for c in [outer, inner] {
                        out.push(row(&b, &c, format!("h = {h} s (controller.sample_time)")));
                    }
                }
                let l1 = c9.differentiator_l1.get(i).copied();
                let l2 = c9.differentiator_l2.get(i).copied();
                match (l1, l2, a.lipschitz) {
                    (Some(k1), Some(k2), Some(l)) => {
                        for c in super_twisting_differentiator_conditions(k1, k2, l) {
                            out.push(row(
                                &b,
                                &c,
                                format!("the law's A1: l1 = {k1}, l2 = {k2}, L = {l}"),
                            ));
                        }
                    }
                    _ => out.push(missing(
                        &b,
                        "levant1998",
                        "the law's A1 gains against |q''| <= L (Levant 1998)",
                        "lipschitz",
                    )),
                }
            }
            for (i, r) in c9.pfto_r.iter().flatten().enumerate() {
                out.push(row(
                    &format!("{block}.pfto_r[{i}]"),
                    &pfto_exponent_condition(*r),
                    format!("r = {r}"),
                ));
            }
        }
        LawSpec::AdaptiveTwisting { q, beta, .. } => {
            out.push(row(
                block,
                &adaptive_twisting_q_condition(*q, *beta),
                format!("q = {q}, beta = {beta}"),
            ));
        }
        LawSpec::PdUncertaintyEstimator {
            kp,
            kd,
            f0,
            tanh_slope,
            km,
            k,
            ..
        } => {
            for i in 0..kp.len() {
                let b = format!("{block}[{i}]");
                let (kp, kd, f0, l, km, k) = (kp[i], kd[i], f0[i], tanh_slope[i], km[i], k[i]);
                match a.uncertainty_bound.or(a.disturbance_bound) {
                    Some(r) => {
                        let bb = k / r;
                        for c in pd_estimator_conditions(kp, kd, f0, bb, r, l, km) {
                            out.push(row(&b, &c, format!("r = {r}, b = k/r = {bb}")));
                        }
                        let disc = (kd + f0) * (kd + f0) - 4.0 * kp;
                        if disc > 0.0 {
                            let ki = 0.5 * (kd + f0) + 0.5 * disc.sqrt();
                            if let Some(m) = pd_estimator_bound(ki, bb, r, l, km) {
                                out.push(CheckRow {
                                    block: b.clone(),
                                    id: "c8_bound_25".into(),
                                    inequality: "|s| <= m, m the root of ki|x| + b r tanh(L|x|) - r - L b r^2/KM (seed 001 (25))"
                                        .into(),
                                    verdict: "value".into(),
                                    lhs: None,
                                    rhs: Some(m),
                                    margin: None,
                                    note: format!("m = {m:.6e}; |x1 - xr| <= m / l with l = {:.6}", 0.5 * (kd + f0) - 0.5 * disc.sqrt()),
                                });
                            }
                        }
                    }
                    None => {
                        let c = pd_estimator_conditions(kp, kd, f0, 2.0, 1.0, l, km)[0];
                        out.push(row(&b, &c, ""));
                        out.push(missing(
                            &b,
                            "c8_km",
                            "KM > L b r^2 and the bound (25)",
                            "disturbance_bound (r)",
                        ));
                    }
                }
            }
        }
        _ => {}
    }
}

/// The report for any scenario file.
pub fn check(file: &ScenarioFile) -> Vec<CheckRow> {
    let mut out = Vec::new();
    match file {
        ScenarioFile::ClosedLoop(s) => check_closed_loop(s, &mut out),
        ScenarioFile::Differentiation(s) => {
            let none = AssumptionsSpec::default();
            for (i, d) in s.differentiator.iter().enumerate() {
                derivative_rows(
                    &format!("differentiator[{i}] ({})", d.label),
                    &d.spec,
                    &none,
                    &mut out,
                );
            }
        }
    }
    out
}

fn check_closed_loop(s: &Scenario, out: &mut Vec<CheckRow>) {
    derivative_rows("derivative", &s.derivative, &s.assumptions, out);
    law_rows(
        &s.controller.law,
        s.controller.sample_time,
        &s.assumptions,
        out,
    );
}
