//! P12, the surface-mounted PMSM in the rotor dq frame (`plants-m2.md` P12).
//!
//! ```text
//! L_d i_d' = v_d − R_s i_d + ω_e L_q i_q
//! L_q i_q' = v_q − R_s i_q − ω_e L_d i_d − ω_e ψ_f
//! J ω_m'   = T_e − B ω_m − T_L,      T_e = (3/2) p (ψ_f i_q + (L_d − L_q) i_d i_q),  ω_e = p ω_m
//! θ_m'     = ω_m                      (optional state)
//! ```
//!
//! Amplitude-invariant Clarke/Park transform (hence the 3/2); both inductances are parameters,
//! so an interior PMSM runs too. The load torque `T_L` is unmatched in this voltage-input model
//! (it is matched to `i_q` in a cascade design).
//!
//! | symbol | field | unit | default | source |
//! |---|---|---|---|---|
//! | `p` | `pole_pairs` | - | 4 | MathWorks Motor Control Blockset, `mcb.getPMSMParameters("BLY171D")` |
//! | `R_s` | `resistance` | \[Ω\] | 0.75 | idem |
//! | `L_d`, `L_q` | `inductance_d`, `inductance_q` | \[H\] | 1.0e-3 | idem |
//! | `ψ_f` | `flux` | \[Wb\] | 0.0052 | idem |
//! | `J` | `inertia` | [kg m^2] | 2.4019e-6 | idem |
//! | `B` | `friction` | \[N m s\] | 1.1604e-5 | idem |
//!
//! References: R. Krishnan, *Permanent Magnet Synchronous and Brushless DC Motor Drives*, CRC
//! Press 2010, doi:10.1201/9781420014235. Reference solution: with `R_s = B = 0` and no voltage
//! or load, [`Pmsm::energy`] `(3/2)(½ L_d i_d² + ½ L_q i_q²) + ½ J ω_m²` is conserved.

use slidemode_core::error::{ensure_non_negative, ensure_positive, ParamError};
use slidemode_core::Real;

use crate::plant::{Plant, SignalInfo};

/// What the drive measures.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PmsmOutput {
    /// `y = (i_d, i_q, ω_m)`.
    CurrentsAndSpeed,
    /// `y = (i_d, ω_m)`: one output per voltage, for per-channel laws.
    DCurrentAndSpeed,
}

/// Parameters of [`Pmsm`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PmsmParams<T: Real> {
    /// `p`, ≥ 1.
    pub pole_pairs: T,
    /// `R_s` \[Ω\], ≥ 0.
    pub resistance: T,
    /// `L_d` \[H\], > 0.
    pub inductance_d: T,
    /// `L_q` \[H\], > 0.
    pub inductance_q: T,
    /// `ψ_f` \[Wb\], ≥ 0.
    pub flux: T,
    /// `J` [kg m^2], > 0.
    pub inertia: T,
    /// `B` \[N m s\], ≥ 0.
    pub friction: T,
    /// Adds the rotor angle `θ_m` as a fourth state.
    pub with_angle: bool,
    /// The measured outputs.
    pub output: PmsmOutput,
}

impl<T: Real> PmsmParams<T> {
    /// The BLY171D motor of `plants-m2.md`.
    pub fn bly171d() -> Self {
        PmsmParams {
            pole_pairs: T::lit(4.0),
            resistance: T::lit(0.75),
            inductance_d: T::lit(1.0e-3),
            inductance_q: T::lit(1.0e-3),
            flux: T::lit(0.0052),
            inertia: T::lit(2.4019e-6),
            friction: T::lit(1.1604e-5),
            with_angle: false,
            output: PmsmOutput::CurrentsAndSpeed,
        }
    }
}

/// P12.
#[derive(Debug, Clone)]
pub struct Pmsm<T: Real> {
    params: PmsmParams<T>,
}

const STATES: &[SignalInfo] = &[
    SignalInfo::new("current_d", "A"),
    SignalInfo::new("current_q", "A"),
    SignalInfo::new("speed", "rad/s"),
    SignalInfo::new("angle", "rad"),
];
const INPUTS: &[SignalInfo] = &[
    SignalInfo::new("voltage_d", "V"),
    SignalInfo::new("voltage_q", "V"),
];
const FULL: &[SignalInfo] = &[
    SignalInfo::new("current_d", "A"),
    SignalInfo::new("current_q", "A"),
    SignalInfo::new("speed", "rad/s"),
];
const D_SPEED: &[SignalInfo] = &[
    SignalInfo::new("current_d", "A"),
    SignalInfo::new("speed", "rad/s"),
];
const DISTURBANCES: &[SignalInfo] = &[SignalInfo::new("load_torque", "N m")];

impl<T: Real> Pmsm<T> {
    /// Refuses non-physical parameters.
    pub fn new(params: PmsmParams<T>) -> Result<Self, ParamError> {
        slidemode_core::error::ensure_in_range("pole_pairs", params.pole_pairs, 1.0, 1e3)?;
        ensure_non_negative("resistance", params.resistance)?;
        ensure_positive("inductance_d", params.inductance_d)?;
        ensure_positive("inductance_q", params.inductance_q)?;
        ensure_non_negative("flux", params.flux)?;
        ensure_positive("inertia", params.inertia)?;
        ensure_non_negative("friction", params.friction)?;
        Ok(Pmsm { params })
    }

    /// The parameters.
    pub fn params(&self) -> &PmsmParams<T> {
        &self.params
    }

    /// `(3/2)(½ L_d i_d² + ½ L_q i_q²) + ½ J ω_m²` \[J\].
    pub fn energy(&self, x: &[T]) -> T {
        let p = &self.params;
        let half = T::lit(0.5);
        T::lit(1.5) * (half * p.inductance_d * x[0] * x[0] + half * p.inductance_q * x[1] * x[1])
            + half * p.inertia * x[2] * x[2]
    }

    /// The electromagnetic torque `T_e` \[N m\].
    pub fn torque(&self, i_d: T, i_q: T) -> T {
        let p = &self.params;
        T::lit(1.5) * p.pole_pairs * (p.flux * i_q + (p.inductance_d - p.inductance_q) * i_d * i_q)
    }
}

impl<T: Real> Plant<T> for Pmsm<T> {
    fn states(&self) -> &'static [SignalInfo] {
        if self.params.with_angle {
            STATES
        } else {
            &STATES[..3]
        }
    }
    fn inputs(&self) -> &'static [SignalInfo] {
        INPUTS
    }
    fn outputs(&self) -> &'static [SignalInfo] {
        match self.params.output {
            PmsmOutput::CurrentsAndSpeed => FULL,
            PmsmOutput::DCurrentAndSpeed => D_SPEED,
        }
    }
    fn disturbances(&self) -> &'static [SignalInfo] {
        DISTURBANCES
    }
    fn rhs(&self, _t: T, x: &[T], u: &[T], w: &[T], dx: &mut [T]) {
        let p = &self.params;
        let (i_d, i_q, omega) = (x[0], x[1], x[2]);
        let omega_e = p.pole_pairs * omega;
        dx[0] = (u[0] - p.resistance * i_d + omega_e * p.inductance_q * i_q) / p.inductance_d;
        dx[1] = (u[1] - p.resistance * i_q - omega_e * p.inductance_d * i_d - omega_e * p.flux)
            / p.inductance_q;
        dx[2] = (self.torque(i_d, i_q) - p.friction * omega - w[0]) / p.inertia;
        if p.with_angle {
            dx[3] = omega;
        }
    }
    fn output(&self, _t: T, x: &[T], _u: &[T], y: &mut [T]) {
        match self.params.output {
            PmsmOutput::CurrentsAndSpeed => y.copy_from_slice(&x[..3]),
            PmsmOutput::DCurrentAndSpeed => {
                y[0] = x[0];
                y[1] = x[2];
            }
        }
    }
    /// The load-free rates (a speed sensor's derivative would include `−T_L/J`).
    fn output_rate(&self, t: T, x: &[T], u: &[T], dy: &mut [T]) {
        let mut dx = [T::zero(); 4];
        let n = if self.params.with_angle { 4 } else { 3 };
        self.rhs(t, x, u, &[T::zero()], &mut dx[..n]);
        match self.params.output {
            PmsmOutput::CurrentsAndSpeed => dy.copy_from_slice(&dx[..3]),
            PmsmOutput::DCurrentAndSpeed => {
                dy[0] = dx[0];
                dy[1] = dx[2];
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_support::integrate_held;

    fn rk4(p: &Pmsm<f64>, x0: [f64; 3], v: [f64; 2], duration: f64, h: f64) -> [f64; 3] {
        integrate_held(p, &x0, &v, &[0.0], duration, h)
            .try_into()
            .unwrap()
    }

    fn motor() -> Pmsm<f64> {
        Pmsm::new(PmsmParams::bly171d()).unwrap()
    }

    #[test]
    fn the_equilibrium_at_3000_rpm() {
        let p = motor();
        let (w, we): (f64, f64) = (314.159_265, 4.0 * 314.159_265);
        let iq = 1.1604e-5 * w / (1.5 * 4.0 * 0.0052);
        assert!((iq - 0.116_843_1).abs() < 1e-7);
        let (vd, vq) = (-we * 1e-3 * iq, 0.75 * iq + we * 0.0052);
        assert!((vd + 0.146_829_3).abs() < 1e-7 && (vq - 6.622_145_0).abs() < 1e-7);
        let mut dx = [1.0; 3];
        p.rhs(0.0, &[0.0, iq, w], &[vd, vq], &[0.0], &mut dx);
        for d in dx {
            assert!(d.abs() < 1e-6, "{dx:?}");
        }
    }

    #[test]
    fn reference_test_1_the_linearization_at_3000_rpm() {
        let p = motor();
        let (w, iq) = (314.159_265, 0.116_843_1);
        let x0 = [0.0, iq, w];
        let eps = 1e-6;
        let expected = [
            [-750.0, 1256.637, 0.467_372],
            [-1256.637, -750.0, -20.8],
            [0.0, 12_989.716, -4.831_175],
        ];
        for j in 0..3 {
            let (mut xp, mut xm) = (x0, x0);
            xp[j] += eps;
            xm[j] -= eps;
            let (mut fp, mut fm) = ([0.0; 3], [0.0; 3]);
            p.rhs(0.0, &xp, &[0.0, 0.0], &[0.0], &mut fp);
            p.rhs(0.0, &xm, &[0.0, 0.0], &[0.0], &mut fm);
            for i in 0..3 {
                let a = (fp[i] - fm[i]) / (2.0 * eps);
                assert!(
                    (a - expected[i][j]).abs() < 1e-3 * (1.0 + expected[i][j].abs()),
                    "A[{i}][{j}] = {a}"
                );
            }
        }
    }

    #[test]
    fn reference_test_2_energy_is_conserved_without_losses() {
        let lossless: Pmsm<f64> = Pmsm::new(PmsmParams {
            resistance: 0.0,
            friction: 0.0,
            ..PmsmParams::bly171d()
        })
        .unwrap();
        let x0: [f64; 3] = [0.5, 1.0, 100.0];
        assert!((lossless.energy(&x0) - 0.012_947).abs() < 1e-6);
        let x = rk4(&lossless, x0, [0.0, 0.0], 0.01, 1e-7);
        assert!((lossless.energy(&x) - lossless.energy(&x0)).abs() < 1e-13);
        for (a, b) in x.iter().zip([-0.866_680_6, 3.835_667_2, 33.520_194]) {
            assert!((a - b).abs() < 1e-6 * (1.0 + b.abs()), "{x:?}");
        }
    }

    #[test]
    fn reference_test_3_a_voltage_step_from_rest() {
        let x = rk4(&motor(), [0.0; 3], [0.0, 6.0], 0.02, 1e-6);
        for (a, b) in x.iter().zip([0.289_331_2, 0.186_867_7, 267.361_32]) {
            assert!((a - b).abs() < 1e-6 * (1.0 + b.abs()), "{x:?}");
        }
    }
}
