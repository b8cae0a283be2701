//! `kind = "nested"`: H2, Levant's nested r-sliding controller on `σ = e`
//! ([`slidemode_core::controllers::hosm::Nested`]); shares its keys and checks with
//! `quasi_continuous`.

use serde::Deserialize;
use slidemode_core::analysis::Condition;
use slidemode_core::controllers::hosm::{
    default_betas, default_q, Nested as Block, NestedParams, MAX_HOSM_ORDER,
};

use super::{
    on_channel, on_law, per_channel, BuiltLaw, Channels, CheckContext, LawContext, LawKind,
};
use crate::kinds::conditions::{missing, row, CheckRow};
use crate::language::error::ScenarioError;
use crate::language::keys::KeyDoc;
use crate::engine::lane_blocks::{gather, same, LaneChannel, LaneLaw};

/// `[controller.law] kind = "nested"`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Nested {
    /// r (default 2).
    #[serde(default)]
    pub order: Option<usize>,
    /// α per channel.
    pub alpha: Vec<f64>,
    /// β1 … β_{r−1} (default Levant's).
    #[serde(default)]
    pub betas: Option<Vec<f64>>,
    /// q (default the lcm of 1 … r).
    #[serde(default)]
    pub q: Option<f64>,
}

/// The keys both HOSM laws share.
pub(crate) const HOSM_KEYS: [KeyDoc; 3] = [
    KeyDoc::optional(
        "order",
        "integer",
        "-",
        "2",
        "1 | 2 | 3 (3 reads e'' from a Levant derivative source of order >= 2)",
        "r, the relative degree of sigma = e",
        "2",
    ),
    KeyDoc::required(
        "alpha",
        "list",
        "input",
        "> 0, alpha K_m > C (slidemode check)",
        "alpha, the control magnitude, per channel",
        "[4.0]",
    ),
    KeyDoc::optional(
        "betas",
        "list",
        "-",
        "Levant's: r=2 [1], r=3 [1, 2], r=4 [0.5, 1, 3]",
        "> 0, r - 1 entries",
        "beta_1 .. beta_{r-1}, shared by every channel",
        "[1.0]",
    ),
];

/// The order (refusing what the loop cannot feed) and the β.
pub(crate) fn hosm_order(
    order: Option<usize>,
    betas: &Option<Vec<f64>>,
    ctx: &LawContext,
) -> Result<(usize, [f64; MAX_HOSM_ORDER - 1]), ScenarioError> {
    let r = order.unwrap_or(2);
    let highest = if ctx.second_derivative { 3 } else { 2 };
    if !(1..=highest).contains(&r) {
        return Err(ScenarioError::new(
            "controller.law.order",
            format!(
                "must be 1 ..= {highest} with this derivative source, got {r}: order r reads sigma = e and \
                 its first r - 1 derivatives; the loop gives de from every source and e'' from a Levant \
                 differentiator of order >= 2 (derivative.kind = \"levant\"); the core block takes r up to {MAX_HOSM_ORDER}"
            ),
        ));
    }
    let mut b = default_betas(r);
    if let Some(v) = betas {
        if v.len() != r - 1 {
            return Err(ScenarioError::new(
                "controller.law.betas",
                format!(
                    "must have r - 1 = {} entries for order {r}, got {}",
                    r - 1,
                    v.len()
                ),
            ));
        }
        b[..v.len()].copy_from_slice(v);
    }
    Ok((r, b))
}

/// `α K_m > C` per channel (necessary, Levant) and the law's extra condition, if any.
pub(crate) fn hosm_rows(
    alpha: &[f64],
    ctx: &CheckContext,
    out: &mut Vec<CheckRow>,
    extra: impl Fn(f64, f64, f64) -> Option<Condition>,
) {
    let block = "controller.law";
    let a = ctx.assumptions;
    let km = a.input_gain_min.unwrap_or(1.0);
    match a.disturbance_bound {
        Some(c) => {
            for (i, al) in alpha.iter().enumerate() {
                let b = format!("{block}[{i}]");
                let cond = Condition::greater(
                    "hosm_alpha",
                    "alpha K_m > C, necessary (Levant 2003/2005; |h| <= C, g >= K_m)",
                    al * km,
                    c,
                );
                out.push(row(&b, &cond, format!("C = {c}, K_m = {km}")));
                if let Some(cond) = extra(*al, km, c) {
                    out.push(row(&b, &cond, format!("C = {c}, K_m = {km}")));
                }
            }
        }
        None => out.push(missing(
            block,
            "hosm_alpha",
            "alpha K_m > C on sigma^(r) = h + g u, |h| <= C",
            "disturbance_bound (C) and input_gain_min (K_m)",
        )),
    }
}

impl LawKind for Nested {
    const NAME: &'static str = "nested";
    const SUMMARY: &'static str = "H2 nested r-sliding u = -alpha sign(psi_{r-1,r}) on sigma = e (Levant 2003); discontinuous";
    const KEYS: &'static [KeyDoc] = &[
        HOSM_KEYS[0],
        HOSM_KEYS[1],
        HOSM_KEYS[2],
        KeyDoc::optional(
            "q",
            "number",
            "-",
            "the lcm of 1..r (2, 6, 12)",
            "> 0",
            "q of the nested terms N_i",
            "2.0",
        ),
    ];

    fn build(&self, ctx: &LawContext) -> Result<BuiltLaw, ScenarioError> {
        let n = ctx.channels;
        let (order, betas) = hosm_order(self.order, &self.betas, ctx)?;
        let alpha = per_channel("alpha", &self.alpha, n)?;
        let q = self.q.unwrap_or(default_q(order));
        let blocks = (0..n)
            .map(|i| {
                Block::new(NestedParams {
                    order,
                    alpha: alpha[i],
                    betas,
                    q,
                    sample_time: ctx.sample_time,
                })
                .map_err(|e| {
                    if e.name() == "alpha" {
                        on_channel(i)(e)
                    } else {
                        on_law(e)
                    }
                })
            })
            .collect::<Result<Vec<_>, _>>()?;
        Ok(BuiltLaw::Channels(Box::new(
            Channels::new(blocks).with_lanes(lanes),
        )))
    }

    fn conditions(&self, ctx: &CheckContext, out: &mut Vec<CheckRow>) {
        let r = self.order.unwrap_or(2);
        let beta = self
            .betas
            .as_ref()
            .and_then(|b| b.first().copied())
            .unwrap_or(1.0);
        hosm_rows(&self.alpha, ctx, out, |al, km, c| {
            (r == 2).then(|| {
                Condition::greater(
                    "nested_r2",
                    "alpha K_m - C > beta^2 / 2, sufficient for r = 2 (the curve de = -beta sig(e)^1/2; derived)",
                    al * km - c,
                    beta * beta / 2.0,
                )
            })
        });
    }
}

/// The law of every run of a lockstep group: `α`, the `β`s and `q` in lanes, the order shared.
fn lanes(each: &[&Block<f64>], from_sample: bool) -> Option<Box<dyn LaneLaw>> {
    let p = |f: &dyn Fn(&NestedParams<f64>) -> f64| gather(each, |b| f(b.params()));
    let block = Block::new(NestedParams {
        order: same(each, |b| b.params().order)?,
        alpha: p(&|q| q.alpha),
        betas: core::array::from_fn(|i| p(&|q| q.betas[i])),
        q: p(&|q| q.q),
        sample_time: p(&|q| q.sample_time),
    })
    .ok()?;
    Some(Box::new(LaneChannel::new(block, from_sample)))
}
