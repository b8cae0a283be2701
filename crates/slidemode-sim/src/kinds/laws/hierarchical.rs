//! `kind = "hierarchical"`: S10, aggregated hierarchical SMC for a plant of two second-order
//! subsystems on one input ([`slidemode_core::controllers::hierarchical`]): the overhead crane
//! (trolley, swing) or the cart-pole (cart, pole) with `output = "both"`.
//!
//! The law reads the errors `e = (e_A, e_B)` of the two outputs and their rates from the
//! derivative source, and takes `f`, `b` from the plant's own model at the state rebuilt from
//! the measurement (`x = (y_A, ẏ_A, y_B, ẏ_B)`, `ẏ = ė + ṙ`): `f = rhs(x, u = 0, w = 0)`,
//! `b = rhs(x, u = 1, w = 0) − f` (the plants are affine in u), the reference accelerations
//! subtracted from `f`. So the equivalent control is the nominal model's; the disturbances
//! are what the switching term `η` covers.

use serde::Deserialize;
use slidemode_core::controllers::hierarchical::{
    Hierarchical as Block, HierarchicalInput, HierarchicalParams, HierarchicalVariant,
};
use slidemode_core::diagnostics::{Field, Quantity};
use slidemode_plants::Plant;

use super::{on_law, BuiltLaw, LawContext, LawKind, WholePlantLaw};
use crate::language::error::ScenarioError;
use crate::language::keys::KeyDoc;
use crate::engine::signal::Derivatives;

/// `[controller.law] kind = "hierarchical"`: one law for the whole plant (scalars).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Hierarchical {
    /// `aggregated` (default), `incremental` or `combining`.
    #[serde(default)]
    pub variant: Option<VariantSpec>,
    /// `c1` of `s1 = c1 e_A + ė_A`.
    pub c1: f64,
    /// `c2` of `s2 = c2 e_B + ė_B`.
    pub c2: f64,
    /// `α` of `S = α s1 + s2`.
    pub alpha: f64,
    /// `κ`.
    pub kappa: f64,
    /// `η`.
    pub eta: f64,
    /// `|α b1 + b2|` floor (default 1e-9).
    #[serde(default)]
    pub denominator_floor: Option<f64>,
}

/// The layer structure.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum VariantSpec {
    /// `S = α s1 + s2`.
    Aggregated,
    /// `z3 = α ė_A + c2 e_A + c1 e_B + ė_B`.
    Incremental,
    /// `s = c2 (e_B + c1 e_A) + ė_B + c1 ė_A`.
    Combining,
}

/// The overhead crane positioned with its swing damped: the canonical use (Qian, Yi & Zhao).
const CRANE_SETUP: &str = r#"[simulation]
integrator = "rk4"
dt = 1e-4
duration = 10.0

[plant]
kind = "crane"       # trolley (subsystem A) and payload swing (subsystem B) on one force
output = "both"      # the law needs both outputs
initial_state = [0.0, 0.0, 0.0, 0.0]

[[reference]]
kind = "step"        # the trolley to 1 m
time = 0.5
initial = 0.0
final = 1.0

[[reference]]
kind = "constant"    # no swing
value = 0.0

[derivative]
kind = "measured"

[controller]
# sample_time = 1e-3   # sampled-data controller with ZOH
"#;

impl LawKind for Hierarchical {
    const NAME: &'static str = "hierarchical";
    const SUMMARY: &'static str = "S10 hierarchical SMC for two subsystems on one input: aggregated S = alpha (c1 e_A + de_A) + (c2 e_B + de_B) (Wang-Yi-Zhao-Liu 2004), incremental or combining; crane, cart-pole with output = both";
    const KEYS: &'static [KeyDoc] = &[
        KeyDoc::optional(
            "variant",
            "string",
            "-",
            "\"aggregated\"",
            "aggregated | incremental | combining (the last two derived, not read from the paper)",
            "the layer structure; c1, c2, alpha follow it (core hierarchical module doc)",
            "\"aggregated\"",
        ),
        KeyDoc::required(
            "c1",
            "number",
            "1/s",
            "> 0",
            "c1 of s1 = c1 e_A + de_A (the first output)",
            "1.0",
        ),
        KeyDoc::required(
            "c2",
            "number",
            "1/s",
            "> 0",
            "c2 of s2 = c2 e_B + de_B (the second output)",
            "12.0",
        ),
        KeyDoc::required(
            "alpha",
            "number",
            "-",
            "!= 0, sign keeping alpha b1 + b2 away from 0",
            "alpha of S = alpha s1 + s2",
            "-3.0",
        ),
        KeyDoc::required(
            "kappa",
            "number",
            "1/s",
            ">= 0",
            "kappa of S' = -kappa S - eta sign S",
            "2.0",
        ),
        KeyDoc::required(
            "eta",
            "number",
            "output B unit/s^2",
            "> 0",
            "eta, the switching gain on S",
            "0.5",
        ),
        KeyDoc::optional(
            "denominator_floor",
            "number",
            "-",
            "1e-9",
            "> 0",
            "|alpha b1 + b2| below which u = 0 (the singularity, flagged)",
            "1e-9",
        ),
    ];
    const TEMPLATE_SETUP: &'static str = CRANE_SETUP;

    fn build(&self, ctx: &LawContext) -> Result<BuiltLaw, ScenarioError> {
        let variant = match self.variant.unwrap_or(VariantSpec::Aggregated) {
            VariantSpec::Aggregated => HierarchicalVariant::Aggregated,
            VariantSpec::Incremental => HierarchicalVariant::Incremental,
            VariantSpec::Combining => HierarchicalVariant::Combining,
        };
        let block = Block::new(HierarchicalParams {
            variant,
            c1: self.c1,
            c2: self.c2,
            alpha: self.alpha,
            kappa: self.kappa,
            eta: self.eta,
            denominator_floor: self.denominator_floor.unwrap_or(1e-9),
            sample_time: ctx.sample_time,
        })
        .map_err(on_law)?;
        Ok(BuiltLaw::Whole(Box::new(Stage { block })))
    }
}

/// The law with its model evaluation.
#[derive(Debug, Clone)]
struct Stage {
    block: Block<f64>,
}

/// Per output channel: `u` (the same on both), the channel's own layer `s_i`, `S`, `α b1 + b2`
/// and the singularity flag.
const FIELDS: &[Field] = &[
    Field::new("u", Quantity::Unit("input")),
    Field::new("sliding_variable", Quantity::OutputRate),
    Field::new("aggregate", Quantity::Dimensionless),
    Field::new("denominator", Quantity::Dimensionless),
    Field::new("singular", Quantity::Dimensionless),
];

/// Disturbance channels a plant may have, for the zero `w` of the model evaluation.
const MAX_DISTURBANCES: usize = 8;

impl WholePlantLaw for Stage {
    fn fields(&self) -> &'static [Field] {
        FIELDS
    }

    fn check_plant(&self, plant: &dyn Plant<f64>) -> Result<(), ScenarioError> {
        let (states, outputs) = (plant.states(), plant.outputs());
        let layout = states.len() == 4
            && outputs.len() == 2
            && plant.inputs().len() == 1
            && plant.disturbances().len() <= MAX_DISTURBANCES
            && outputs[0].name == states[0].name
            && outputs[1].name == states[2].name;
        if layout {
            Ok(())
        } else {
            Err(ScenarioError::new(
                "controller.law.kind",
                format!(
                    "hierarchical needs a plant of two second-order subsystems on one input with both \
                     positions measured (state (y_A, y_A', y_B, y_B'), outputs (y_A, y_B)): the crane or \
                     the cart-pole with output = \"both\"; this plant has {} states, {} outputs, {} inputs",
                    states.len(),
                    outputs.len(),
                    plant.inputs().len()
                ),
            ))
        }
    }

    fn evaluate(
        &self,
        t: f64,
        e: &[f64],
        d: &[f64],
        r: &[Derivatives],
        y_m: &[f64],
        plant: &dyn Plant<f64>,
        u: &mut [f64],
        diag: &mut [f64],
    ) {
        let x = [y_m[0], d[0] + r[0][1], y_m[1], d[1] + r[1][1]];
        let w = [0.0; MAX_DISTURBANCES];
        let w = &w[..plant.disturbances().len()];
        let (mut free, mut forced) = ([0.0; 4], [0.0; 4]);
        plant.rhs(t, &x, &[0.0], w, &mut free);
        plant.rhs(t, &x, &[1.0], w, &mut forced);
        let input = HierarchicalInput {
            x: [e[0], d[0], e[1], d[1]],
            f: [free[1] - r[0][2], free[3] - r[1][2]],
            b: [forced[1] - free[1], forced[3] - free[3]],
        };
        let out = self.block.evaluate(&input);
        u[0] = out.u;
        for (channel, s) in [out.s1, out.s2].into_iter().enumerate() {
            let row = &mut diag[channel * FIELDS.len()..(channel + 1) * FIELDS.len()];
            row.copy_from_slice(&[out.u, s, out.aggregate, out.denominator, out.singular]);
        }
    }

    fn clone_box(&self) -> Box<dyn WholePlantLaw> {
        Box::new(self.clone())
    }
}
