//! `kind = "disturbance_observer"`: O1, the nonlinear disturbance observer of Chen et al.
//! (2000) on the plant's output rate ([`slidemode_core::observers::DisturbanceEstimator`]).

use serde::Deserialize;
use slidemode_core::observers::{DisturbanceEstimator, DisturbanceEstimatorParams, ViscousModel};

use super::{BuiltDerivative, DerivativeContext, DerivativeKind};
use crate::engine::derivative::DerivativeBlock;
use crate::language::error::ScenarioError;
use crate::language::keys::KeyDoc;
use crate::language::values::{finite, nonneg};

/// O1 nonlinear disturbance observer (Chen et al. 2000) on the plant's output rate, model
/// `ẍ = −damping ẋ + input_gain u`; `ė` is the rate it reads (an ideal velocity sensor).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DisturbanceObserver {
    /// `l` \[1/s\].
    pub bandwidth: f64,
    /// The nominal model's viscous term \[1/s\] (default 0).
    #[serde(default)]
    pub damping: Option<f64>,
    /// `b̂`: output acceleration per unit of plant input.
    pub input_gain: f64,
    /// \[s\]; absent: continuous. Sampled: the exact-exponential form.
    #[serde(default)]
    pub sample_time: Option<f64>,
}

impl DerivativeKind for DisturbanceObserver {
    const NAME: &'static str = "disturbance_observer";
    const SUMMARY: &'static str = "O1 nonlinear disturbance observer (Chen et al. 2000) on the output rate, model x'' = -damping x' + input_gain u: bandwidth; the rate passes through, d-hat feeds controller.disturbance_compensation";
    const KEYS: &'static [KeyDoc] = &[
        KeyDoc::required(
            "bandwidth",
            "number",
            "1/s",
            "> 0",
            "l: |d - d-hat| <= sup|d'|/l after the start (O1, Chen et al. 2000)",
            "50.0",
        ),
        KeyDoc::optional(
            "damping",
            "number",
            "1/s",
            "0.0",
            ">= 0",
            "the nominal model's viscous term",
            "0.0",
        ),
        KeyDoc::required(
            "input_gain",
            "number",
            "output unit/s^2 per input unit",
            "finite",
            "b-hat of the nominal model x'' = -damping x' + b u",
            "1.0",
        ),
        KeyDoc::optional(
            "sample_time",
            "number",
            "s",
            "continuous",
            "> 0",
            "the observer's period (exact-exponential form)",
            "1e-3",
        ),
    ];
    const NEEDS_PLANT: bool = true;
    const ESTIMATES_DISTURBANCE: bool = true;

    fn sample_time(&self) -> Option<f64> {
        self.sample_time
    }

    fn build(&self, ctx: &DerivativeContext) -> Result<Option<BuiltDerivative>, ScenarioError> {
        let (mode, ts) = ctx.timing(self.sample_time)?;
        let model = ViscousModel {
            damping: nonneg(&ctx.at("damping"), self.damping.unwrap_or(0.0))?,
            input_gain: finite(&ctx.at("input_gain"), self.input_gain)?,
        };
        let block = DisturbanceEstimator::new(
            DisturbanceEstimatorParams {
                bandwidth: self.bandwidth,
                sample_time: ts,
                initial_state: 0.0,
            },
            model,
        )
        .map_err(|e| ctx.in_section(e))?;
        Ok(Some(BuiltDerivative::new(
            DerivativeBlock::Disturbance(block),
            mode,
        )))
    }
}
