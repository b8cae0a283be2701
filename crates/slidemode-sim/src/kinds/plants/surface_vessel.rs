//! `kind = "surface_vessel"`: P13 (plants-m2.md), the 3-DOF surface vessel (Fossen), CyberShip II
//! coefficients by default ([`slidemode_plants::SurfaceVessel`]).

use serde::Deserialize;
use slidemode_core::Real;

use super::{BoxedPlant, GenericPlant, Lift, PlantKind};
use crate::language::error::ScenarioError;
use crate::language::keys::KeyDoc;
use crate::kinds::registry::generated_keys;
use slidemode_plants::{SurfaceVessel, VesselParams};

/// `kind = "surface_vessel"`: every coefficient defaults to CyberShip II (Fossen's SNAME
/// names: `x_udot` is `X_u̇`, `y_rv` multiplies `|r| v`, `y_vr` multiplies `|v| r`, ...).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SurfaceVesselSpec {
    /// `m` \\[kg\\] (> 0).
    pub mass: f64,
    /// `I_z` \[kg m^2\] (> 0).
    pub yaw_inertia: f64,
    /// `x_g` \\[m\\].
    pub cg_x: f64,
    /// `x_udot`.
    pub x_udot: f64,
    /// `y_vdot`.
    pub y_vdot: f64,
    /// `y_rdot`.
    pub y_rdot: f64,
    /// `n_vdot`.
    pub n_vdot: f64,
    /// `n_rdot`.
    pub n_rdot: f64,
    /// `x_u`.
    pub x_u: f64,
    /// `x_uu`.
    pub x_uu: f64,
    /// `x_uuu`.
    pub x_uuu: f64,
    /// `y_v`.
    pub y_v: f64,
    /// `y_vv`.
    pub y_vv: f64,
    /// `y_rv`.
    pub y_rv: f64,
    /// `y_r`.
    pub y_r: f64,
    /// `y_vr`.
    pub y_vr: f64,
    /// `y_rr`.
    pub y_rr: f64,
    /// `n_v`.
    pub n_v: f64,
    /// `n_vv`.
    pub n_vv: f64,
    /// `n_rv`.
    pub n_rv: f64,
    /// `n_r`.
    pub n_r: f64,
    /// `n_vr`.
    pub n_vr: f64,
    /// `n_rr`.
    pub n_rr: f64,
    /// `(x_n, y_n, ψ, u, v, r)` at t = 0 (default at rest at the origin).
    pub initial_state: Vec<f64>,
}

impl Default for SurfaceVesselSpec {
    fn default() -> Self {
        let p = slidemode_plants::VesselParams::<f64>::cybership2();
        SurfaceVesselSpec {
            mass: p.mass,
            yaw_inertia: p.yaw_inertia,
            cg_x: p.cg_x,
            x_udot: p.x_udot,
            y_vdot: p.y_vdot,
            y_rdot: p.y_rdot,
            n_vdot: p.n_vdot,
            n_rdot: p.n_rdot,
            x_u: p.x_u,
            x_uu: p.x_uu,
            x_uuu: p.x_uuu,
            y_v: p.y_v,
            y_vv: p.y_vv,
            y_rv: p.y_rv,
            y_r: p.y_r,
            y_vr: p.y_vr,
            y_rr: p.y_rr,
            n_v: p.n_v,
            n_vv: p.n_vv,
            n_rv: p.n_rv,
            n_r: p.n_r,
            n_vr: p.n_vr,
            n_rr: p.n_rr,
            initial_state: vec![0.0; 6],
        }
    }
}

impl SurfaceVesselSpec {
    /// The model's parameters (the lockstep reads them too).
    pub fn params(&self) -> VesselParams<f64> {
        VesselParams {
            mass: self.mass,
            yaw_inertia: self.yaw_inertia,
            cg_x: self.cg_x,
            x_udot: self.x_udot,
            y_vdot: self.y_vdot,
            y_rdot: self.y_rdot,
            n_vdot: self.n_vdot,
            n_rdot: self.n_rdot,
            x_u: self.x_u,
            x_uu: self.x_uu,
            x_uuu: self.x_uuu,
            y_v: self.y_v,
            y_vv: self.y_vv,
            y_rv: self.y_rv,
            y_r: self.y_r,
            y_vr: self.y_vr,
            y_rr: self.y_rr,
            n_v: self.n_v,
            n_vv: self.n_vv,
            n_rv: self.n_rv,
            n_r: self.n_r,
            n_vr: self.n_vr,
            n_rr: self.n_rr,
        }
    }
}

impl PlantKind for SurfaceVesselSpec {
    const NAME: &'static str = "surface_vessel";
    const SUMMARY: &'static str = "P13 3-DOF surface vessel (Fossen), CyberShip II coefficients by default; body-frame forces [N, N, N m], outputs north, east, heading; input matrix M R(psi)^T";
    const KEYS: &'static [KeyDoc] = generated_keys!(SurfaceVesselSpec);

    fn build(&self) -> Result<BoxedPlant, ScenarioError> {
        Ok(Box::new(
            SurfaceVessel::new(self.params()).map_err(super::on_plant)?,
        ))
    }

    fn initial_state(&self) -> &[f64] {
        &self.initial_state
    }

    fn generic<T: Real>(each: &[&Self], lift: &Lift<T>) -> Option<GenericPlant<T>> {
        let ps: Vec<_> = each.iter().map(|s| s.params()).collect();
        let p: Vec<_> = ps.iter().collect();
        let g = |f: fn(&VesselParams<f64>) -> f64| lift.gather(&p, f);
        Some(Box::new(
            SurfaceVessel::new(VesselParams {
                mass: g(|q| q.mass),
                yaw_inertia: g(|q| q.yaw_inertia),
                cg_x: g(|q| q.cg_x),
                x_udot: g(|q| q.x_udot),
                y_vdot: g(|q| q.y_vdot),
                y_rdot: g(|q| q.y_rdot),
                n_vdot: g(|q| q.n_vdot),
                n_rdot: g(|q| q.n_rdot),
                x_u: g(|q| q.x_u),
                x_uu: g(|q| q.x_uu),
                x_uuu: g(|q| q.x_uuu),
                y_v: g(|q| q.y_v),
                y_vv: g(|q| q.y_vv),
                y_rv: g(|q| q.y_rv),
                y_r: g(|q| q.y_r),
                y_vr: g(|q| q.y_vr),
                y_rr: g(|q| q.y_rr),
                n_v: g(|q| q.n_v),
                n_vv: g(|q| q.n_vv),
                n_rv: g(|q| q.n_rv),
                n_r: g(|q| q.n_r),
                n_vr: g(|q| q.n_vr),
                n_rr: g(|q| q.n_rr),
            })
            .ok()?,
        ))
    }
}
