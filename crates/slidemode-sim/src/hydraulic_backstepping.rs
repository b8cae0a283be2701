//! The C9 stage: seed 004's backstepping super-twisting law acting on the whole hydraulic
//! manipulator at once (it couples the joints through `M(q)`), sampled, reading the measured
//! joint angles, the bench's pressure sensors and the reference's derivatives.

use slidemode_core::controllers::backstepping_super_twisting::{
    BacksteppingInput, BacksteppingJointParams, BacksteppingOutput, BacksteppingParams,
    BacksteppingSuperTwisting, Compensation, HydraulicModel, PftoGains,
};
use slidemode_core::diagnostics::{Diagnostics, Field};
use slidemode_core::discretization::Discretization;
use slidemode_core::DiscreteBlock;
use slidemode_plants::HydraulicManipulator;

use crate::error::ScenarioError;
use crate::scenario::{BacksteppingSpec, CompensationSpec, PlantSpec};
use crate::signal::Derivatives;

/// Joints of the P5 plant.
pub(crate) const JOINTS: usize = 2;

/// The law with its nominal model.
pub(crate) type HydraulicLaw = BacksteppingSuperTwisting<f64, HydraulicManipulator<f64>, JOINTS>;

/// The stage.
#[derive(Debug, Clone)]
pub(crate) struct HydraulicBackstepping {
    pub law: HydraulicLaw,
}

impl HydraulicBackstepping {
    /// The per-joint diagnostics.
    pub fn fields() -> &'static [Field] {
        BacksteppingOutput::<f64>::FIELDS
    }

    /// One sample: `y_m` the measured angles, `pressures` `(P1_1, P1_2, P2_1, P2_2)`, `r` the
    /// reference per joint; writes the valve commands into `u` and the diagnostics (joint-major,
    /// [`Self::fields`] each) into `diag`.
    pub fn step(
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
        let w = Self::fields().len();
        for (i, o) in out.iter().enumerate() {
            u[i] = o.u;
            o.write(&mut diag[i * w..(i + 1) * w]);
        }
    }
}

/// An optional vector key of the law and its scenario name.
type Keyed<'a> = (&'a str, &'a Option<Vec<f64>>);

/// Builds the stage from `[controller.law] kind = "backstepping_super_twisting"`, with the
/// nominal model taken from the plant's parameters (the adaptation starts from
/// `theta_initial_factor` × the nominal θ).
pub(crate) fn build(
    law: &BacksteppingSpec,
    plant: &PlantSpec,
    sample_time: Option<f64>,
) -> Result<HydraulicBackstepping, ScenarioError> {
    let base = "controller.law";
    let BacksteppingSpec {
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
    } = law;
    let PlantSpec::HydraulicManipulator(plant) = plant else {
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
