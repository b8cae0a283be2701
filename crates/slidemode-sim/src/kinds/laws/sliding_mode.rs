//! `kind = "sliding_mode"`: C2, `u = −K sign(ė + c e)` or with a boundary layer
//! ([`slidemode_core::controllers::SlidingModeController`]).

use serde::Deserialize;
use slidemode_core::controllers::{BoundaryLayer, SlidingModeController, SlidingModeParams};
use slidemode_core::ParamError;

use super::{on_channel, per_channel, BuiltLaw, Channels, LawContext, LawKind};
use crate::language::error::ScenarioError;
use crate::language::keys::KeyDoc;
use crate::engine::lane_blocks::{gather, same, LaneChannel, LaneLaw};

/// `[controller.law] kind = "sliding_mode"`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SlidingMode {
    /// `K`.
    pub gain: Vec<f64>,
    /// `c` \[1/s\].
    pub surface_slope: Vec<f64>,
    /// Absent: ideal relay.
    #[serde(default)]
    pub boundary_layer: Option<BoundaryLayerSpec>,
}

/// Boundary layer of the first-order SMC.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum BoundaryLayerSpec {
    /// `sat(s/width)`.
    Saturation {
        /// One width per channel.
        width: Vec<f64>,
    },
    /// `tanh(s/width)`.
    Tanh {
        /// One width per channel.
        width: Vec<f64>,
    },
}

impl LawKind for SlidingMode {
    const NAME: &'static str = "sliding_mode";
    const SUMMARY: &'static str =
        "C2 first-order SMC u = -K sign(de + c e), optional sat/tanh boundary layer";
    const KEYS: &'static [KeyDoc] = &[
        KeyDoc::required("gain", "list", "input", "> 0", "switching gain K, per channel", "[5.0]"),
        KeyDoc::required("surface_slope", "list", "1/s", "> 0", "c of s = de + c e, per channel", "[2.0]"),
        KeyDoc::optional("boundary_layer", "table", "-", "ideal relay", "{ kind = \"saturation\" | \"tanh\", width = [..] }", "sign(s) replaced by sat(s/width) or tanh(s/width); width > 0 per channel [output unit/s]", "{ kind = \"saturation\", width = [0.05] }"),
    ];

    fn build(&self, ctx: &LawContext) -> Result<BuiltLaw, ScenarioError> {
        let n = ctx.channels;
        let gain = per_channel("gain", &self.gain, n)?;
        let slope = per_channel("surface_slope", &self.surface_slope, n)?;
        let width = match &self.boundary_layer {
            None => None,
            Some(BoundaryLayerSpec::Saturation { width } | BoundaryLayerSpec::Tanh { width }) => {
                Some(per_channel("boundary_layer.width", width, n)?)
            }
        };
        let blocks = (0..n)
            .map(|i| {
                let layer = match (&self.boundary_layer, width) {
                    (Some(BoundaryLayerSpec::Saturation { .. }), Some(w)) => {
                        BoundaryLayer::Saturation { width: w[i] }
                    }
                    (Some(BoundaryLayerSpec::Tanh { .. }), Some(w)) => {
                        BoundaryLayer::Tanh { width: w[i] }
                    }
                    _ => BoundaryLayer::None,
                };
                SlidingModeController::new(SlidingModeParams {
                    gain: gain[i],
                    surface_slope: slope[i],
                    boundary_layer: layer,
                    sample_time: ctx.sample_time,
                })
                .map_err(|e: ParamError| {
                    if e.name() == "width" {
                        ScenarioError::new(
                            format!("controller.law.boundary_layer.width[{i}]"),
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
}

/// The law of every run of a lockstep group: the gains and the layer's width in lanes, the
/// layer's kind shared.
fn lanes(each: &[&SlidingModeController<f64>], from_sample: bool) -> Option<Box<dyn LaneLaw>> {
    let p = |f: fn(&SlidingModeParams<f64>) -> f64| gather(each, |b| f(b.params()));
    let width = |q: &SlidingModeParams<f64>| match q.boundary_layer {
        BoundaryLayer::None => f64::NAN,
        BoundaryLayer::Saturation { width } | BoundaryLayer::Tanh { width } => width,
    };
    let boundary_layer = match same(each, |b| std::mem::discriminant(&b.params().boundary_layer))
        .map(|_| &each[0].params().boundary_layer)?
    {
        BoundaryLayer::None => BoundaryLayer::None,
        BoundaryLayer::Saturation { .. } => BoundaryLayer::Saturation { width: p(width) },
        BoundaryLayer::Tanh { .. } => BoundaryLayer::Tanh { width: p(width) },
    };
    let block = SlidingModeController::new(SlidingModeParams {
        gain: p(|q| q.gain),
        surface_slope: p(|q| q.surface_slope),
        boundary_layer,
        sample_time: p(|q| q.sample_time),
    })
    .ok()?;
    Some(Box::new(LaneChannel::new(block, from_sample)))
}
