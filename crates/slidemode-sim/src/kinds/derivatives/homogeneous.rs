//! `kind = "homogeneous"`: the generalized homogeneous differentiator of order n with degree
//! `d ∈ [−1, 0]` and filtering order `n_f` ([`slidemode_core::differentiators::HomogeneousDifferentiator`]):
//! Levant's (`d = −1`), Levant & Livne's filtering (`filter_order ≥ 1`), the homogeneous
//! family between, the linear high-gain differentiator (`d = 0`, `r`: all poles at −r).

use serde::Deserialize;
use slidemode_core::analysis::hurwitz::routh_hurwitz;
use slidemode_core::analysis::Condition;
use slidemode_core::differentiators::{
    HomogeneousDifferentiator as HomogeneousBlock, HomogeneousDifferentiatorParams,
    HomogeneousGains, MAX_TOTAL_ORDER,
};
use slidemode_core::discretization::Discretization;

use super::{BuiltDerivative, DerivativeContext, DerivativeKind, SAMPLE_TIME, START};
use super::{DerivativeStart, InitialStateSpec};
use crate::engine::derivative::DerivativeBlock;
use crate::kinds::conditions::{kind_of, row, AssumptionsSpec, CheckRow};
use crate::kinds::discretization::DiscretizationSpec;
use crate::language::error::ScenarioError;
use crate::language::keys::KeyDoc;
use crate::language::values::finite;

/// The homogeneous family; `z1` is the rate.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Homogeneous {
    /// `n ≥ 1`.
    pub order: usize,
    /// `n_f ≥ 0` (default 0), `n + n_f ≤ 7`.
    #[serde(default)]
    pub filter_order: Option<usize>,
    /// `d ∈ [−1, 0]` (default −1).
    #[serde(default)]
    pub degree: Option<f64>,
    /// `L` for Levant's gains (or `r`).
    #[serde(default)]
    pub lipschitz: Option<f64>,
    /// `λ̃_0 … λ̃_N` with `lipschitz` (default: Levant's table).
    #[serde(default)]
    pub lambdas: Option<Vec<f64>>,
    /// `r` of the equal-eigenvalue gains (or `lipschitz`).
    #[serde(default)]
    pub r: Option<f64>,
    /// `μ` of the uniform term, with `r` at `d = −1`.
    #[serde(default)]
    pub mu: Option<f64>,
    /// \[s\]; absent: continuous.
    #[serde(default)]
    pub sample_time: Option<f64>,
    /// Needed with `sample_time`.
    #[serde(default)]
    pub discretization: Option<DiscretizationSpec>,
    /// How the state starts (default: on the first sample).
    #[serde(default)]
    pub start: Option<DerivativeStart>,
    /// `w_1 … w_{n_f}, z_0 … z_n` at t = 0 (instead of `start`).
    #[serde(default)]
    pub initial_state: Option<InitialStateSpec>,
}

const DISCRETIZATIONS: &str = "explicit_euler, taylor_augmented, implicit_euler, exact";

impl DerivativeKind for Homogeneous {
    const NAME: &'static str = "homogeneous";
    const SUMMARY: &'static str = "homogeneous differentiator of order n <= 7, degree d in [-1, 0] (d = -1 Levant, 0 linear), filtering order n_f; lipschitz (Levant's gains) or r (equal eigenvalues)";
    const KEYS: &'static [KeyDoc] = &[
        KeyDoc::required(
            "order",
            "integer",
            "-",
            "1..=7, order + filter_order <= 7",
            "n, the highest derivative estimated; z1 is the rate",
            "2",
        ),
        KeyDoc::optional(
            "filter_order",
            "integer",
            "-",
            "0",
            "0..=7 - order",
            "n_f, Levant & Livne's filtering order: the differentiator of order n + n_f on the n_f-fold integral of the error (rejects large noise of small mean)",
            "2",
        ),
        KeyDoc::optional(
            "degree",
            "number",
            "-",
            "-1.0",
            "[-1, 0]",
            "d, the homogeneity degree: -1 Levant's exact differentiator, 0 the linear high-gain differentiator; exponents (1 - (N-j-1) d)/(1 - N d)",
            "-0.5",
        ),
        KeyDoc::optional(
            "lipschitz",
            "number",
            "signal unit/s^(n+1)",
            "give r instead",
            "> 0",
            "L: Levant's gains k_j = lambda_(N-j) L^((j+1)/(N+1)); exact at d = -1 for |f^(n+1)| <= L",
            "10.0",
        ),
        KeyDoc::optional(
            "lambdas",
            "list of numbers",
            "-",
            "Levant's table of order N = n + n_f",
            "N + 1 entries > 0, with lipschitz",
            "lambda_0 .. lambda_N (lambda_0 the sign term's, 1.1 in Levant's table)",
            "[1.1, 2.12, 2.0]",
        ),
        KeyDoc::optional(
            "r",
            "number",
            "1/s at d = 0",
            "give lipschitz instead",
            "> 0",
            "equal-eigenvalue gains k_j = C(N+1, j+1) r^(j+1) (the RED toolbox's rule; at d = 0 all poles at -r); required by the exact discretization",
            "20.0",
        ),
        KeyDoc::optional(
            "mu",
            "number",
            "1/signal unit",
            "none",
            ">= 0, with r, degree = -1",
            "the uniform term: every eigenvalue at -r |sigma|^(-1/(N+1)) (1 + mu |sigma|), so the convergence time stops growing with the initial error (the RED toolbox's uniform differentiator)",
            "1.0",
        ),
        SAMPLE_TIME,
        KeyDoc::optional(
            "discretization",
            "string",
            "-",
            "required with sample_time",
            "explicit_euler | taylor_augmented | implicit_euler | exact",
            "the sampled form: taylor_augmented (Livne-Levant), implicit_euler (biased: Seeber 2024), exact (eigenvalue matching, with r)",
            "\"exact\"",
        ),
        START,
        KeyDoc::optional(
            "initial_state",
            "list or one per channel",
            "signal unit, /s, ...",
            "from start",
            "n + n_f + 1 finite entries (not with start)",
            "w_1 .. w_nf, z_0 .. z_n at t = 0: one list for every channel, or one per channel",
            "[0.0, 0.0, 0.0]",
        ),
    ];
    const TEMPLATE_KEYS: &'static str = "lipschitz = 10.0";

    fn sample_time(&self) -> Option<f64> {
        self.sample_time
    }

    fn build(&self, ctx: &DerivativeContext) -> Result<Option<BuiltDerivative>, ScenarioError> {
        let (mode, ts) = ctx.timing(self.sample_time)?;
        let disc = ctx.discretization(self.sample_time, self.discretization, DISCRETIZATIONS)?;
        let filter_order = self.filter_order.unwrap_or(0);
        // An order outside the block's range is refused by the block below (with the valid
        // range); size the start within it.
        let total = (self.order.clamp(1, MAX_TOTAL_ORDER))
            .saturating_add(filter_order)
            .min(MAX_TOTAL_ORDER);
        if let Some(given) = &self.lambdas {
            for (i, v) in given.iter().enumerate() {
                finite(&format!("{}[{i}]", ctx.at("lambdas")), *v)?;
            }
        }
        let gains = self.gain_rule(total).map_err(|(key, message)| {
            ScenarioError::new(key.map_or(ctx.path.to_string(), |k| ctx.at(k)), message)
        })?;
        let len = total + 1;
        let names = format!(
            "order + filter_order + 1: w_1 … w_{filter_order}, z0 … z{}",
            self.order
        );
        let (given, first_sample) =
            ctx.start(self.start, self.initial_state.as_ref(), len, &names)?;
        let mut x0 = [0.0; MAX_TOTAL_ORDER + 1];
        x0[..len].copy_from_slice(&given);
        let block = HomogeneousBlock::new(HomogeneousDifferentiatorParams {
            order: self.order,
            filter_order,
            degree: self.degree.unwrap_or(-1.0),
            gains,
            sample_time: ts,
            discretization: disc,
            initial_state: x0,
        })
        .map_err(|e| ctx.in_section(e))?;
        Ok(Some(
            BuiltDerivative::new(DerivativeBlock::Homogeneous(Box::new(block)), mode)
                .first_sample(first_sample),
        ))
    }

    /// Levant's gains at `d = −1` assume `|f^(n+1)| ≤ L` (`slidemode check` compares it with a
    /// study's signal); the other members assume no bound.
    fn signal_bound(&self) -> Option<(usize, f64)> {
        let levant = self.degree.unwrap_or(-1.0) == -1.0;
        self.lipschitz
            .filter(|_| levant)
            .map(|l| (self.order + 1, l))
    }

    /// Levant's accuracy law, for the unfiltered `d = −1` member with Levant's gains (the
    /// filtering form's asymptotics are stated for the noise's integral magnitude, which the
    /// check does not compute).
    fn accuracy_law(&self) -> Option<(usize, f64)> {
        if self.filter_order.unwrap_or(0) > 0 {
            return None;
        }
        self.signal_bound().map(|(n1, l)| (n1 - 1, l))
    }

    /// The gain conditions of the family: Levant's published table at `d = −1` (sufficient for
    /// `|f^(n+1)| ≤ L`), Routh–Hurwitz of the linear error system at `d = 0` (necessary and
    /// sufficient), and no published condition between.
    fn conditions(&self, block: &str, _a: &AssumptionsSpec, out: &mut Vec<CheckRow>) {
        let filter_order = self.filter_order.unwrap_or(0);
        let total = self.order.saturating_add(filter_order);
        let degree = self.degree.unwrap_or(-1.0);
        if total > MAX_TOTAL_ORDER {
            return;
        }
        // k_0 … k_N from the block itself (the discretization does not change them).
        let Ok(rule) = self.gain_rule(total) else {
            return;
        };
        let Ok(built) = HomogeneousBlock::new(HomogeneousDifferentiatorParams {
            order: self.order,
            filter_order,
            degree,
            gains: rule,
            sample_time: 1.0,
            discretization: Discretization::ExplicitEuler,
            initial_state: [0.0; MAX_TOTAL_ORDER + 1],
        }) else {
            return;
        };
        let gains = built.gains()[..=total].to_vec();
        if let (HomogeneousGains::Levant { lipschitz: l, .. }, true) = (rule, degree == -1.0) {
            let published = self.lambdas.is_none();
            out.push(CheckRow {
                block: block.to_string(),
                id: "levant_table".into(),
                inequality: "lambda_0 .. lambda_N are Levant's published set of order N = n + n_f (Levant 2003; Levant & Livne 2020): with L >= |f^(n+1)| the differentiator is exact".into(),
                verdict: if published { "holds" } else { "not_checkable" }.into(),
                lhs: None,
                rhs: None,
                margin: None,
                note: if published {
                    format!("the table of order {total}; L = {l} (the signal_bound row compares it with a study's signal)")
                } else {
                    "given lambdas: no published condition certifies them".into()
                },
                kind: kind_of("levant_table").to_string(),
            });
        }
        if degree == 0.0 {
            let (hurwitz, smallest) = routh_hurwitz(&gains);
            let c = Condition {
                id: "linear_hurwitz",
                inequality: "s^(N+1) + k_0 s^N + ... + k_N Hurwitz (Routh-Hurwitz: every entry of the array's first column > 0; necessary and sufficient for the linear error system)",
                lhs: smallest,
                rhs: 0.0,
                holds: hurwitz,
                margin: smallest,
            };
            out.push(row(block, &c, format!("k = {gains:?}")));
        } else if degree > -1.0 {
            out.push(CheckRow {
                block: block.to_string(),
                id: "homogeneous_degree".into(),
                inequality: format!("finite-time stability of the error system at d = {degree}"),
                verdict: "not_checkable".into(),
                lhs: None,
                rhs: None,
                margin: None,
                note: "no published gain condition covers -1 < d < 0; Levant's table and the equal-eigenvalue gains are checked numerically for d = -1, -0.75, -0.5, -0.25, 0 and N <= 7 (crates/slidemode-core/tests/homogeneous_family.rs), and by homogeneous approximation gains Hurwitz at d = 0 stabilize d near 0".into(),
                kind: kind_of("homogeneous_degree").to_string(),
            });
        }
    }
}

impl Homogeneous {
    /// The gain rule the keys give, for orders `total = n + n_f`; an error names its key
    /// (`None`: the section) and says what would be valid.
    fn gain_rule(
        &self,
        total: usize,
    ) -> Result<HomogeneousGains<f64>, (Option<&'static str>, String)> {
        if self.mu.is_some() && self.r.is_none() {
            return Err((
                Some("mu"),
                "needs `r`: the uniform term scales the equal eigenvalues -r |sigma|^(-1/(N+1))"
                    .into(),
            ));
        }
        match (self.lipschitz, self.r) {
            (Some(lipschitz), None) => {
                let lambdas = match &self.lambdas {
                    None => None,
                    Some(given) if given.len() != total + 1 => {
                        return Err((
                            Some("lambdas"),
                            format!(
                                "must have order + filter_order + 1 = {} entries \
                                 (lambda_0 .. lambda_{total}), got {}",
                                total + 1,
                                given.len()
                            ),
                        ))
                    }
                    Some(given) => {
                        let mut l = [0.0; MAX_TOTAL_ORDER + 1];
                        for (slot, v) in l.iter_mut().zip(given) {
                            *slot = *v;
                        }
                        Some(l)
                    }
                };
                Ok(HomogeneousGains::Levant { lipschitz, lambdas })
            }
            (None, Some(r)) => {
                if self.lambdas.is_some() {
                    return Err((
                        Some("lambdas"),
                        "applies to Levant's gains (with `lipschitz`); `r` sets every gain".into(),
                    ));
                }
                Ok(match self.mu {
                    None => HomogeneousGains::Eigenvalue { r },
                    Some(mu) => HomogeneousGains::Uniform { r, mu },
                })
            }
            _ => Err((
                None,
                "give either `lipschitz` (Levant's gains, k_j = lambda_(N-j) L^((j+1)/(N+1))) \
                 or `r` (equal eigenvalues, k_j = C(N+1, j+1) r^(j+1)), not both"
                    .into(),
            )),
        }
    }
}
