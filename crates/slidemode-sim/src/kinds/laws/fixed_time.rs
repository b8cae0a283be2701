//! `kind = "fixed_time"`: H3 on `σ = error_gain e + rate_gain ė`: Polyakov's fixed-time law or
//! the uniform super-twisting ([`slidemode_core::controllers::fixed_time`]).

use serde::Deserialize;
use slidemode_core::analysis::Condition;
use slidemode_core::controllers::fixed_time::{
    fixed_time_bounds, FixedTime as Block, FixedTimeParams,
};
use slidemode_core::controllers::smc::Reaching;

use super::super_twisting::{lane_surface, surface, SURFACE_KEYS};
use super::{
    discretization, on_channel, per_channel, BuiltLaw, Channels, CheckContext, LawContext, LawKind,
};
use crate::kinds::conditions::{missing, row, value_row, CheckRow};
use crate::kinds::discretization::DiscretizationSpec;
use crate::language::error::ScenarioError;
use crate::language::keys::KeyDoc;
use crate::engine::lane_blocks::{gather, same, LaneChannel, LaneLaw};

/// `[controller.law] kind = "fixed_time"`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FixedTime {
    /// `polyakov` (default) or `uniform_super_twisting`.
    #[serde(default)]
    pub variant: Option<Variant>,
    /// `k1` per channel.
    pub k1: Vec<f64>,
    /// `k2` per channel.
    pub k2: Vec<f64>,
    /// `p` per channel (polyakov).
    #[serde(default)]
    pub p: Option<Vec<f64>>,
    /// `q` per channel (polyakov).
    #[serde(default)]
    pub q: Option<Vec<f64>>,
    /// `ε` per channel (polyakov; default 0).
    #[serde(default)]
    pub gain: Option<Vec<f64>>,
    /// `μ` per channel (uniform_super_twisting).
    #[serde(default)]
    pub mu: Option<Vec<f64>>,
    /// Weight of e in σ.
    pub error_gain: Vec<f64>,
    /// Weight of ė in σ.
    pub rate_gain: Vec<f64>,
    /// Needed with `controller.sample_time`.
    #[serde(default)]
    pub discretization: Option<DiscretizationSpec>,
}

/// The two fixed-time laws.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Variant {
    /// `−k1 sig^p − k2 sig^q − ε sign`.
    Polyakov,
    /// `−k1 φ1 + v`, `v' = −k2 φ2`.
    UniformSuperTwisting,
}

fn needed(name: &str, v: &Option<Vec<f64>>, variant: &str) -> Result<Vec<f64>, ScenarioError> {
    v.clone().ok_or_else(|| {
        ScenarioError::new(
            format!("controller.law.{name}"),
            format!("needed with variant = \"{variant}\""),
        )
    })
}

fn refused(name: &str, v: &Option<Vec<f64>>, variant: &str) -> Result<(), ScenarioError> {
    match v {
        Some(_) => Err(ScenarioError::new(
            format!("controller.law.{name}"),
            format!("does not apply to variant = \"{variant}\""),
        )),
        None => Ok(()),
    }
}

impl FixedTime {
    fn laws(&self, n: usize) -> Result<Vec<Reaching<f64>>, ScenarioError> {
        let k1 = per_channel("k1", &self.k1, n)?;
        let k2 = per_channel("k2", &self.k2, n)?;
        match self.variant.unwrap_or(Variant::Polyakov) {
            Variant::Polyakov => {
                refused("mu", &self.mu, "polyakov")?;
                let p = needed("p", &self.p, "polyakov")?;
                let q = needed("q", &self.q, "polyakov")?;
                let p = per_channel("p", &p, n)?;
                let q = per_channel("q", &q, n)?;
                let gain = match &self.gain {
                    Some(g) => per_channel("gain", g, n)?.to_vec(),
                    None => vec![0.0; n],
                };
                Ok((0..n)
                    .map(|i| Reaching::FixedTime {
                        k1: k1[i],
                        k2: k2[i],
                        p: p[i],
                        q: q[i],
                        gain: gain[i],
                    })
                    .collect())
            }
            Variant::UniformSuperTwisting => {
                for key in ["p", "q", "gain"] {
                    let v = match key {
                        "p" => &self.p,
                        "q" => &self.q,
                        _ => &self.gain,
                    };
                    refused(key, v, "uniform_super_twisting")?;
                }
                let mu = needed("mu", &self.mu, "uniform_super_twisting")?;
                let mu = per_channel("mu", &mu, n)?;
                Ok((0..n)
                    .map(|i| Reaching::UniformSuperTwisting {
                        k1: k1[i],
                        k2: k2[i],
                        mu: mu[i],
                    })
                    .collect())
            }
        }
    }
}

impl LawKind for FixedTime {
    const NAME: &'static str = "fixed_time";
    const SUMMARY: &'static str = "H3 fixed-time u = -k1 sig(s)^p - k2 sig(s)^q - eps sign(s) (Polyakov 2012; settling bound in slidemode check) or the uniform super-twisting (Cruz-Zavala-Moreno-Fridman 2011)";
    const KEYS: &'static [KeyDoc] = &[
        KeyDoc::optional(
            "variant",
            "string",
            "-",
            "\"polyakov\"",
            "polyakov | uniform_super_twisting",
            "which fixed-time law",
            "\"polyakov\"",
        ),
        KeyDoc::required(
            "k1",
            "list",
            "sigma unit^(1-p)/s",
            "> 0",
            "k1 (of sig^p, or of phi1)",
            "[2.0]",
        ),
        KeyDoc::required(
            "k2",
            "list",
            "sigma unit^(1-q)/s",
            "> 0",
            "k2 (of sig^q, or of phi2)",
            "[2.0]",
        ),
        KeyDoc::required(
            "p",
            "list",
            "-",
            "(0, 1); polyakov only",
            "p, the finite-time exponent",
            "[0.5]",
        ),
        KeyDoc::required(
            "q",
            "list",
            "-",
            "> 1; polyakov only",
            "q, the fixed-time exponent",
            "[1.5]",
        ),
        KeyDoc::optional(
            "gain",
            "list",
            "sigma unit/s",
            "[0.0]",
            ">= 0, > sup |delta|; polyakov only",
            "eps, the robust relay part",
            "[4.0]",
        ),
        KeyDoc::optional(
            "mu",
            "list",
            "1/sigma unit",
            "needed with uniform_super_twisting",
            ">= 0",
            "mu of phi1 = sig^1/2 + mu sig^3/2 (0: C4 with k2/2)",
            "[1.0]",
        ),
        SURFACE_KEYS[0],
        SURFACE_KEYS[1],
        KeyDoc::optional(
            "discretization",
            "string",
            "-",
            "required with controller.sample_time",
            "explicit_euler | implicit_euler (polyakov: the split-exact step)",
            "the sampled form",
            "\"implicit_euler\"",
        ),
    ];

    fn build(&self, ctx: &LawContext) -> Result<BuiltLaw, ScenarioError> {
        let n = ctx.channels;
        let laws = self.laws(n)?;
        let discretization =
            discretization(ctx, self.discretization, "explicit_euler, implicit_euler")?;
        let blocks = (0..n)
            .map(|i| {
                Block::new(FixedTimeParams {
                    law: laws[i],
                    surface: surface(&self.error_gain, &self.rate_gain, n, i)?,
                    sample_time: ctx.sample_time,
                    discretization,
                })
                .map_err(|e| {
                    if e.name() == "discretization" {
                        ScenarioError::new(
                            "controller.law.discretization",
                            e.describe().to_string(),
                        )
                    } else {
                        on_channel(i)(e)
                    }
                })
            })
            .collect::<Result<Vec<_>, _>>()?;
        Ok(BuiltLaw::Channels(Box::new(
            Channels::new(blocks).with_lanes(lanes),
        )))
    }

    fn conditions(&self, ctx: &CheckContext, out: &mut Vec<CheckRow>) {
        let block = "controller.law";
        let Ok(laws) = self.laws(self.k1.len()) else {
            return;
        };
        for (i, law) in laws.iter().enumerate() {
            let b = format!("{block}[{i}]");
            match *law {
                Reaching::FixedTime { k1, k2, p, q, gain } => {
                    let (polyakov, least) = fixed_time_bounds(k1, k2, p, q);
                    out.push(value_row(&b, "fixed_time_bound", "settling time of sigma' = -k1 sig^p - k2 sig^q <= 1/(k1(1-p)) + 1/(k2(q-1)) for every sigma0 (Polyakov 2012, Lemma 1) [s]", polyakov, format!("T_max = {polyakov:.6} s")));
                    out.push(value_row(&b, "fixed_time_least_bound", "least uniform bound Gamma(m_p) Gamma(m_q) / (k1 (q - p)) (k1/k2)^m_p (Aldana-Lopez et al. 2019) [s]", least, format!("T* = {least:.6} s")));
                    match ctx.assumptions.disturbance_bound {
                        Some(d) => out.push(row(
                            &b,
                            &Condition::greater(
                                "fixed_time_gain",
                                "eps > sup |delta| keeps the bound under sigma' = u + delta",
                                gain,
                                d,
                            ),
                            format!("|delta| <= {d}"),
                        )),
                        None => out.push(missing(
                            &b,
                            "fixed_time_gain",
                            "eps > sup |delta|",
                            "disturbance_bound",
                        )),
                    }
                }
                _ => out.push(CheckRow {
                    block: b,
                    id: "uniform_sta_gains".into(),
                    inequality:
                        "the gain set and settling bound of Cruz-Zavala, Moreno & Fridman 2011"
                            .into(),
                    verdict: "not_checkable".into(),
                    lhs: None,
                    rhs: None,
                    margin: None,
                    note: "not verified against the paper here (spec H3 [unverified]); not checked"
                        .into(),
                    kind: "sufficient".into(),
                }),
            }
        }
    }
}

/// The law of every run of a lockstep group: the reaching law's numbers and the surface in
/// lanes, its variant and the discretization shared.
fn lanes(each: &[&Block<f64>], from_sample: bool) -> Option<Box<dyn LaneLaw>> {
    let laws: Vec<&Reaching<f64>> = each.iter().map(|b| &b.params().law).collect();
    let law = super::smc::lane_reaching(&laws)?;
    let p = |f: fn(&FixedTimeParams<f64>) -> f64| gather(each, |b| f(b.params()));
    let block = Block::new(FixedTimeParams {
        law,
        surface: lane_surface(each, |b| &b.params().surface),
        sample_time: p(|q| q.sample_time),
        discretization: same(each, |b| b.params().discretization)?,
    })
    .ok()?;
    Some(Box::new(LaneChannel::new(block, from_sample)))
}
