//! `kind = "backstepping_super_twisting"`, the C9 stage: seed 004's backstepping super-twisting
//! law acting on the whole hydraulic
//! manipulator at once (it couples the joints through `M(q)`), sampled, reading the measured
//! joint angles, the bench's pressure sensors and the reference's derivatives.

use slidemode_core::controllers::backstepping_super_twisting::{
    BacksteppingInput, BacksteppingJointParams, BacksteppingOutput, BacksteppingParams,
    BacksteppingSuperTwisting as CoreLaw, Compensation, DegenerateGain, HydraulicModel, PftoGains,
};
use slidemode_core::diagnostics::{Diagnostics, Field};
use slidemode_core::discretization::Discretization;
use slidemode_core::DiscreteBlock;
use slidemode_plants::HydraulicManipulator;

use serde::Deserialize;
use slidemode_core::analysis::conditions::{backstepping_conditions, pfto_exponent_condition};
use slidemode_core::analysis::gains::super_twisting_differentiator_conditions;

use super::{BuiltLaw, CheckContext, LawContext, LawKind, MeasuredStateLaw};
use crate::kinds::conditions::{missing, row, CheckRow};
use crate::kinds::discretization::DiscretizationSpec;
use crate::language::error::ScenarioError;
use crate::language::keys::KeyDoc;
use crate::kinds::plants::PlantSpec;
use crate::engine::signal::Derivatives;

/// `[controller.law] kind = "backstepping_super_twisting"`: C9 (seed 004) for the hydraulic
/// manipulator; one entry per joint unless stated; sampled only.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BacksteppingSuperTwisting {
    /// `pfto` (C1), `eso` (C2) or `none` (C3).
    pub compensation: CompensationSpec,
    /// `k1` \[1/s\].
    pub k1: Vec<f64>,
    /// `a1` \[1/s\].
    pub a1: Vec<f64>,
    /// `k11` \[1/s\].
    pub k11: Vec<f64>,
    /// `k12`.
    pub k12: Vec<f64>,
    /// `k13`.
    pub k13: Vec<f64>,
    /// `ℑ1` \[1/s\].
    pub aux_decay1: Vec<f64>,
    /// `a2` \[1/s\].
    pub a2: Vec<f64>,
    /// `k21` \[1/s\].
    pub k21: Vec<f64>,
    /// `k22`.
    pub k22: Vec<f64>,
    /// `k23`.
    pub k23: Vec<f64>,
    /// `ℑ2` \[1/s\].
    pub aux_decay2: Vec<f64>,
    /// `Γ`, seed 004's order: θ1 per joint, then θ2 per joint, then θ3 per joint.
    pub gamma: Vec<f64>,
    /// `ψ`, same order as `gamma`.
    pub psi: Vec<f64>,
    /// `θ̂(0)` / nominal θ, for (θ1, θ2, θ3) (every joint).
    pub theta_initial_factor: [f64; 3],
    /// `θ_min` / nominal θ.
    pub theta_min_factor: [f64; 3],
    /// `θ_max` / nominal θ.
    pub theta_max_factor: [f64; 3],
    /// A1's `ℓ1`.
    pub differentiator_l1: Vec<f64>,
    /// A1's `ℓ2`.
    pub differentiator_l2: Vec<f64>,
    /// A1's scheme: `explicit_euler` or `implicit_euler`.
    pub differentiator_discretization: DiscretizationSpec,
    /// The sliding terms' scheme: `explicit_euler` (the law evaluated at the sampled s) or
    /// `implicit_euler` (at the s⁺ its correction reaches after one sample).
    pub sliding_discretization: DiscretizationSpec,
    /// PFTO `kf1`, seed 004's order: the x2 observer per joint, then the x3 observer per joint.
    #[serde(default)]
    pub pfto_kf1: Option<Vec<f64>>,
    /// PFTO `kf2`, same order.
    #[serde(default)]
    pub pfto_kf2: Option<Vec<f64>>,
    /// PFTO `r`, same order.
    #[serde(default)]
    pub pfto_r: Option<Vec<f64>>,
    /// PFTO `ω1`, same order.
    #[serde(default)]
    pub pfto_omega1: Option<Vec<f64>>,
    /// PFTO `ω2`, same order.
    #[serde(default)]
    pub pfto_omega2: Option<Vec<f64>>,
    /// ESO `ωe1` on x2 per joint \[rad/s\].
    #[serde(default)]
    pub eso_bandwidth1: Option<Vec<f64>>,
    /// ESO `ωe2` on x3 per joint \[rad/s\].
    #[serde(default)]
    pub eso_bandwidth2: Option<Vec<f64>>,
    /// Symmetric limit of u (the valve's range); absent: none.
    #[serde(default)]
    pub input_limit: Option<f64>,
    /// u where the gain θ̂3 φ5 vanishes: `zero` (default) or `limit` (±input_limit).
    #[serde(default)]
    pub degenerate_gain: Option<DegenerateGainSpec>,
}

/// `degenerate_gain`: see [`DegenerateGain`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DegenerateGainSpec {
    /// u = 0.
    Zero,
    /// The printed law's limit, ±input_limit in the demanded direction.
    Limit,
}

/// C9's disturbance compensation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CompensationSpec {
    /// C1 PFTO-ABSTC (needs the `pfto_*` keys).
    Pfto,
    /// C2 ESO-ABSTC (needs the `eso_bandwidth*` keys).
    Eso,
    /// C3 ABSTC.
    None,
}

/// Joints of the P5 plant.
pub const JOINTS: usize = 2;

/// The law with its nominal model.
pub type HydraulicLaw = CoreLaw<f64, HydraulicManipulator<f64>, JOINTS>;

/// The stage.
#[derive(Debug, Clone)]
pub struct HydraulicBackstepping {
    /// The law with its nominal model.
    pub law: HydraulicLaw,
}

/// Seed 004's case 1 (the manipulator tracking 0.35 sin 0.6t on both joints), for `slidemode new`.
const HYDRAULIC_SETUP: &str = r#"[simulation]
integrator = "rk4"
dt = 1e-4
duration = 20.0
divergence_bound = 1e9   # pressures are in Pa (up to Ps = 1.3e7)

[plant]
kind = "hydraulic_manipulator"   # the law is written for this plant (seed 004)
link_mass = [15.0, 10.0]
link_length = [0.5, 0.4]
added_inertia_fraction = 0.2
drag_coefficient = 2.0
gravity = 9.81
coulomb_friction = 5.0
viscous_friction = 2.0
piston_area = 9.42e-4
chamber_volume = 1.2e-4
lever_arm = 0.05
half_stroke = 0.1
supply_pressure = 13e6
return_pressure = 0.3e6
bulk_modulus = 700e6
flow_gain = 1.8e-9
valve_range = 10.0
valve_frequency = 628.3185307179587
valve_damping = 0.7
initial_state = [0.0, 0.0, 0.0, 0.0, 6.65e6, 6858280.0, 6.65e6, 6441720.0, 0.0, 0.0, 0.0, 0.0]

[[disturbance]]
kind = "sine"
amplitude = 2.0
angular_frequency = 0.5

[[disturbance]]
kind = "sine"
amplitude = 2.0
angular_frequency = 0.5

[[reference]]
kind = "sine"
amplitude = 0.35
angular_frequency = 0.6

[[reference]]
kind = "sine"
amplitude = -0.35
angular_frequency = 0.6

[derivative]
kind = "measured"   # for the recorded error rate only; C9 estimates the velocity itself (A1)

[actuator]
saturation = 10.0   # the servo valve's command range

[controller]
sample_time = 5e-3   # C9 is sampled only (the paper's 5 ms)
"#;

const fn list(
    name: &'static str,
    unit: &'static str,
    doc: &'static str,
    example: &'static str,
) -> KeyDoc {
    KeyDoc::required(name, "list", unit, "> 0", doc, example)
}

impl LawKind for BacksteppingSuperTwisting {
    const NAME: &'static str = "backstepping_super_twisting";
    const SUMMARY: &'static str = "C9 adaptive backstepping super-twisting (seed 004) for the hydraulic manipulator: PFTO, ESO or no compensation; sampled";
    const KEYS: &'static [KeyDoc] = &[
        KeyDoc::required("compensation", "string", "-", "pfto | eso | none", "disturbance compensation: PFTO-ABSTC (C1), ESO-ABSTC (C2) or ABSTC (C3)", "\"none\""),
        list("k1", "1/s", "k1 of the position error layer, per joint", "[50.0, 45.0]"),
        list("a1", "1/s", "a1 of the first auxiliary system, per joint", "[10.0, 10.0]"),
        list("k11", "1/s", "k11, per joint", "[1500.0, 2000.0]"),
        list("k12", "-", "k12 (super-twisting sig^1/2 gain), per joint", "[500.0, 430.0]"),
        list("k13", "-", "k13 (super-twisting integral gain), per joint", "[100.0, 100.0]"),
        list("aux_decay1", "1/s", "the first auxiliary system's decay, per joint", "[30.0, 20.0]"),
        list("a2", "1/s", "a2 of the second auxiliary system, per joint", "[10.0, 10.0]"),
        list("k21", "1/s", "k21, per joint", "[11000.0, 9800.0]"),
        list("k22", "-", "k22, per joint", "[1000.0, 1120.0]"),
        list("k23", "-", "k23, per joint", "[1000.0, 600.0]"),
        list("aux_decay2", "1/s", "the second auxiliary system's decay, per joint", "[50.0, 45.0]"),
        list("gamma", "-", "adaptation gains Gamma: theta1 per joint, then theta2, then theta3 (6 entries)", "[0.0005, 0.00042, 0.08, 0.05, 20.0, 35.0]"),
        list("psi", "-", "leakage psi, same order as gamma", "[0.001, 0.001, 0.001, 0.001, 0.001, 0.001]"),
        KeyDoc::required("theta_initial_factor", "[number; 3]", "-", "> 0", "theta(0) / nominal theta for (theta1, theta2, theta3)", "[0.8, 0.8, 0.8]"),
        KeyDoc::required("theta_min_factor", "[number; 3]", "-", "> 0, <= theta_initial_factor", "projection box floor / nominal theta", "[0.5, 0.5, 0.5]"),
        KeyDoc::required("theta_max_factor", "[number; 3]", "-", ">= theta_initial_factor", "projection box ceiling / nominal theta", "[1.5, 1.5, 1.5]"),
        list("differentiator_l1", "-", "l1 of the law's A1 differentiator, per joint", "[4.74, 4.74]"),
        list("differentiator_l2", "-", "l2 of the law's A1 differentiator, per joint", "[11.0, 11.0]"),
        KeyDoc::required("differentiator_discretization", "string", "-", "explicit_euler | implicit_euler", "the A1 differentiator's scheme", "\"implicit_euler\""),
        KeyDoc::required("sliding_discretization", "string", "-", "explicit_euler | implicit_euler", "the sliding terms at the sampled s (as printed) or at the implicit-Euler s+", "\"explicit_euler\""),
        KeyDoc::optional("pfto_kf1", "list", "-", "needed with compensation = pfto", "> 0", "PFTO kf1: the x2 observer per joint, then the x3 observer per joint", "[10.0, 10.0, 10.0, 10.0]"),
        KeyDoc::optional("pfto_kf2", "list", "-", "needed with compensation = pfto", "> 0", "PFTO kf2, same order", "[10.0, 10.0, 10.0, 10.0]"),
        KeyDoc::optional("pfto_r", "list", "-", "needed with compensation = pfto", "(0, 1)", "PFTO exponent r, same order", "[0.5, 0.5, 0.5, 0.5]"),
        KeyDoc::optional("pfto_omega1", "list", "-", "needed with compensation = pfto", "> 0", "PFTO omega1, same order", "[1.0, 1.0, 1.0, 1.0]"),
        KeyDoc::optional("pfto_omega2", "list", "-", "needed with compensation = pfto", "> 0", "PFTO omega2, same order", "[1.0, 1.0, 1.0, 1.0]"),
        KeyDoc::optional("eso_bandwidth1", "list", "rad/s", "needed with compensation = eso", "> 0", "ESO bandwidth on x2, per joint", "[100.0, 100.0]"),
        KeyDoc::optional("eso_bandwidth2", "list", "rad/s", "needed with compensation = eso", "> 0", "ESO bandwidth on x3, per joint", "[100.0, 100.0]"),
        KeyDoc::optional("input_limit", "number", "valve command", "none", "> 0", "symmetric limit of u (the valve's range)", "10.0"),
        KeyDoc::optional("degenerate_gain", "string", "-", "\"zero\"", "zero | limit (limit needs input_limit)", "u where theta3-hat phi5 = 0 (both chambers at their bounds in the demanded direction; the printed law divides by 0): 0, or the printed law's limit +-input_limit", "\"zero\""),
    ];

    const TEMPLATE_SETUP: &'static str = HYDRAULIC_SETUP;

    fn build(&self, ctx: &LawContext) -> Result<BuiltLaw, ScenarioError> {
        let sample_time = ctx.sampled.then_some(ctx.sample_time);
        let Some(plant) = ctx.plant else {
            return Err(ScenarioError::new(
                "controller.law.kind",
                "backstepping_super_twisting is seed 004's law for the whole hydraulic manipulator: it needs that plant",
            ));
        };
        Ok(BuiltLaw::MeasuredState(Box::new(build(
            self,
            plant,
            sample_time,
        )?)))
    }

    fn conditions(&self, ctx: &CheckContext, out: &mut Vec<CheckRow>) {
        let block = "controller.law";
        let c9 = self;
        let explicit = c9.sliding_discretization == DiscretizationSpec::ExplicitEuler;
        for i in 0..c9
            .k1
            .len()
            .min(c9.a1.len())
            .min(c9.k11.len())
            .min(c9.k21.len())
        {
            let b = format!("{block}[{i}]");
            let h = ctx.sample_time.unwrap_or(f64::NAN);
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
            match (l1, l2, ctx.assumptions.lipschitz) {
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
}

impl MeasuredStateLaw for HydraulicBackstepping {
    /// The per-joint diagnostics.
    fn fields(&self) -> &'static [Field] {
        BacksteppingOutput::<f64>::FIELDS
    }

    /// One sample: `y_m` the measured angles, `pressures` `(P1_1, P1_2, P2_1, P2_2)`, `r` the
    /// reference per joint; writes the valve commands into `u` and the diagnostics (joint-major,
    /// [`Self::fields`] each) into `diag`.
    fn step(
        &mut self,
        y_m: &[f64],
        pressures: &[f64],
        r: &[Derivatives],
        u: &mut [f64],
        diag: &mut [f64],
    ) {
        let input = BacksteppingInput {
            position: [y_m[0], y_m[1]],
            chamber1: [pressures[0], pressures[1]],
            chamber2: [pressures[2], pressures[3]],
            reference: [[r[0][0], r[0][1], r[0][2]], [r[1][0], r[1][1], r[1][2]]],
        };
        let out = self.law.step(input);
        let w = BacksteppingOutput::<f64>::FIELDS.len();
        for (i, o) in out.iter().enumerate() {
            u[i] = o.u;
            o.write(&mut diag[i * w..(i + 1) * w]);
        }
    }

    fn clone_box(&self) -> Box<dyn MeasuredStateLaw> {
        Box::new(self.clone())
    }
}

/// An optional vector key of the law and its scenario name.
type Keyed<'a> = (&'a str, &'a Option<Vec<f64>>);

/// Builds the stage from `[controller.law] kind = "backstepping_super_twisting"`, with the
/// nominal model taken from the plant's parameters (the adaptation starts from
/// `theta_initial_factor` × the nominal θ).
fn build(
    law: &BacksteppingSuperTwisting,
    plant: &PlantSpec,
    sample_time: Option<f64>,
) -> Result<HydraulicBackstepping, ScenarioError> {
    let base = "controller.law";
    let BacksteppingSuperTwisting {
        compensation,
        k1,
        a1,
        k11,
        k12,
        k13,
        aux_decay1,
        a2,
        k21,
        k22,
        k23,
        aux_decay2,
        gamma,
        psi,
        theta_initial_factor,
        theta_min_factor,
        theta_max_factor,
        differentiator_l1,
        differentiator_l2,
        differentiator_discretization,
        sliding_discretization,
        pfto_kf1,
        pfto_kf2,
        pfto_r,
        pfto_omega1,
        pfto_omega2,
        eso_bandwidth1,
        eso_bandwidth2,
        input_limit,
        degenerate_gain,
    } = law;
    let Some(plant) =
        plant.get::<crate::kinds::plants::hydraulic_manipulator::HydraulicManipulatorSpec>()
    else {
        return Err(ScenarioError::new(
            format!("{base}.kind"),
            "backstepping_super_twisting is seed 004's law for plant.kind = \"hydraulic_manipulator\"",
        ));
    };
    let Some(h) = sample_time else {
        return Err(ScenarioError::new(
            "controller.sample_time",
            "backstepping_super_twisting is discrete by design (seed 004's platform samples at \
             5 ms): set controller.sample_time",
        ));
    };
    let n = JOINTS;
    let vector =
        |key: &str, v: &[f64], len: usize, positive: bool| -> Result<Vec<f64>, ScenarioError> {
            if v.len() != len {
                return Err(ScenarioError::new(
                    format!("{base}.{key}"),
                    format!("must have {len} entries, got {}", v.len()),
                ));
            }
            for (i, x) in v.iter().enumerate() {
                let ok = x.is_finite() && if positive { *x > 0.0 } else { *x >= 0.0 };
                if !ok {
                    let want = if positive {
                        "positive (> 0)"
                    } else {
                        "non-negative (>= 0)"
                    };
                    return Err(ScenarioError::new(
                        format!("{base}.{key}[{i}]"),
                        format!("must be a finite {want} number, got {x}"),
                    ));
                }
            }
            Ok(v.to_vec())
        };
    let joint = |key: &str, v: &[f64]| vector(key, v, n, true);
    let (k1, a1, k11, k12, aux1) = (
        joint("k1", k1)?,
        joint("a1", a1)?,
        joint("k11", k11)?,
        joint("k12", k12)?,
        joint("aux_decay1", aux_decay1)?,
    );
    let k13 = vector("k13", k13, n, false)?;
    let (a2, k21, k22, aux2) = (
        joint("a2", a2)?,
        joint("k21", k21)?,
        joint("k22", k22)?,
        joint("aux_decay2", aux_decay2)?,
    );
    let k23 = vector("k23", k23, n, false)?;
    let gamma = vector("gamma", gamma, 3 * n, false)?;
    let psi = vector("psi", psi, 3 * n, false)?;
    let (l1, l2) = (
        joint("differentiator_l1", differentiator_l1)?,
        joint("differentiator_l2", differentiator_l2)?,
    );
    let factors = |key: &str, v: &[f64; 3]| vector(key, v, 3, true);
    let (f_init, f_min, f_max) = (
        factors("theta_initial_factor", theta_initial_factor)?,
        factors("theta_min_factor", theta_min_factor)?,
        factors("theta_max_factor", theta_max_factor)?,
    );
    for k in 0..3 {
        if !(f_min[k] <= f_init[k] && f_init[k] <= f_max[k]) {
            return Err(ScenarioError::new(
                format!("{base}.theta_initial_factor[{k}]"),
                format!(
                    "{} lies outside the projection box [{}, {}] (theta_min_factor[{k}], theta_max_factor[{k}])",
                    f_init[k], f_min[k], f_max[k]
                ),
            ));
        }
    }
    if let Some(l) = input_limit {
        if !(l.is_finite() && *l > 0.0) {
            return Err(ScenarioError::new(
                format!("{base}.input_limit"),
                format!("must be a finite positive number, got {l}"),
            ));
        }
    }
    if *degenerate_gain == Some(DegenerateGainSpec::Limit) && input_limit.is_none() {
        return Err(ScenarioError::new(
            format!("{base}.degenerate_gain"),
            "`limit` commands the printed law's limit, the full valve range: give input_limit",
        ));
    }
    // The observer keys belong to one compensation each: refuse the others' keys.
    let pfto_keys = [
        ("pfto_kf1", pfto_kf1),
        ("pfto_kf2", pfto_kf2),
        ("pfto_r", pfto_r),
        ("pfto_omega1", pfto_omega1),
        ("pfto_omega2", pfto_omega2),
    ];
    let eso_keys = [
        ("eso_bandwidth1", eso_bandwidth1),
        ("eso_bandwidth2", eso_bandwidth2),
    ];
    let (needed, unused): (Vec<Keyed>, Vec<Keyed>) = match compensation {
        CompensationSpec::Pfto => (pfto_keys.to_vec(), eso_keys.to_vec()),
        CompensationSpec::Eso => (eso_keys.to_vec(), pfto_keys.to_vec()),
        CompensationSpec::None => (Vec::new(), [pfto_keys.to_vec(), eso_keys.to_vec()].concat()),
    };
    for (key, v) in &unused {
        if v.is_some() {
            return Err(ScenarioError::new(
                format!("{base}.{key}"),
                format!(
                    "does not apply with compensation = \"{}\"",
                    compensation_name(*compensation)
                ),
            ));
        }
    }
    let mut given = std::collections::HashMap::new();
    for (key, v) in &needed {
        let Some(v) = v else {
            return Err(ScenarioError::new(
                format!("{base}.{key}"),
                format!(
                    "needed with compensation = \"{}\"",
                    compensation_name(*compensation)
                ),
            ));
        };
        let len = if key.starts_with("pfto") { 2 * n } else { n };
        given.insert(*key, vector(key, v, len, true)?);
    }
    if let Some(r) = given.get("pfto_r") {
        if let Some((i, x)) = r.iter().enumerate().find(|(_, x)| **x < 2.0) {
            return Err(ScenarioError::new(
                format!("{base}.pfto_r[{i}]"),
                format!("must be at least 2 (the fractional power (r−1)/r ≥ 1/2), got {x}"),
            ));
        }
    }
    let model = HydraulicManipulator::new(plant.params()?)
        .map_err(|e| ScenarioError::from_param("plant", e))?;
    let nominal = model.nominal_parameters();
    // `given` holds exactly the keys of the chosen compensation (checked above).
    let compensation = match compensation {
        CompensationSpec::None => Compensation::None,
        CompensationSpec::Eso => {
            let w = |key: &str, j: usize| given[key][j];
            Compensation::Eso(core::array::from_fn(|j| {
                [w("eso_bandwidth1", j), w("eso_bandwidth2", j)]
            }))
        }
        CompensationSpec::Pfto => {
            // Seed 004's order: the x2 observer per joint, then the x3 observer per joint.
            let at = |key: &str, c: usize, j: usize| given[key][c * n + j];
            Compensation::Pfto(core::array::from_fn(|j| {
                core::array::from_fn(|c| PftoGains {
                    kf1: at("pfto_kf1", c, j),
                    kf2: at("pfto_kf2", c, j),
                    r: at("pfto_r", c, j),
                    omega1: at("pfto_omega1", c, j),
                    omega2: at("pfto_omega2", c, j),
                })
            }))
        }
    };
    let joints = core::array::from_fn(|j| {
        let th = nominal[j];
        BacksteppingJointParams {
            k1: k1[j],
            a1: a1[j],
            k11: k11[j],
            k12: k12[j],
            k13: k13[j],
            aux1: aux1[j],
            a2: a2[j],
            k21: k21[j],
            k22: k22[j],
            k23: k23[j],
            aux2: aux2[j],
            gamma: core::array::from_fn(|k| gamma[k * n + j]),
            psi: core::array::from_fn(|k| psi[k * n + j]),
            theta_initial: core::array::from_fn(|k| f_init[k] * th[k]),
            theta_min: core::array::from_fn(|k| f_min[k] * th[k]),
            theta_max: core::array::from_fn(|k| f_max[k] * th[k]),
            differentiator: [l1[j], l2[j]],
        }
    });
    let law = HydraulicLaw::new(
        model,
        BacksteppingParams {
            joints,
            compensation,
            sample_time: h,
            differentiator_discretization: Discretization::from(*differentiator_discretization),
            sliding_discretization: Discretization::from(*sliding_discretization),
            input_limit: *input_limit,
            degenerate_gain: match degenerate_gain {
                None | Some(DegenerateGainSpec::Zero) => DegenerateGain::Zero,
                Some(DegenerateGainSpec::Limit) => DegenerateGain::Limit,
            },
        },
    )
    .map_err(|e| ScenarioError::from_param(base, e))?;
    Ok(HydraulicBackstepping { law })
}

fn compensation_name(c: CompensationSpec) -> &'static str {
    match c {
        CompensationSpec::Pfto => "pfto",
        CompensationSpec::Eso => "eso",
        CompensationSpec::None => "none",
    }
}
