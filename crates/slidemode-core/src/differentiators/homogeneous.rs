//! The generalized homogeneous differentiator of arbitrary order, with a homogeneity degree
//! `d ∈ [−1, 0]` and an optional filtering order: one family that holds Levant's robust exact
//! differentiator (`d = −1`), the linear high-gain differentiator (`d = 0`), the homogeneous
//! ones between, and Levant & Livne's filtering differentiators (`n_f ≥ 1`).
//!
//! ## Equations
//! States `ξ = (w_1, …, w_{n_f}, z_0, …, z_n)`, `N = n + n_f` (so `N + 1` states), `z_i ≈ f^(i)`,
//! `w_1` the `n_f`-fold integral of `z_0 − f`. With the injected error `σ = z_0 − f` (`n_f = 0`)
//! or `σ = w_1` (`n_f ≥ 1`), for `j = 0 … N` (`ξ_{N+1} := 0`):
//!
//! ```text
//! ξ_j' = −k_j ⌈σ⌋^{p_j} + ξ_{j+1} − [j = n_f − 1] f,     p_j = (1 − (N − j − 1) d) / (1 − N d)
//! ```
//!
//! `⌈σ⌋^p = |σ|^p sign σ`. The exponents are those of the weights `r_j = 1 − (N − j) d` of a
//! chain homogeneous of degree `d` (`p_j = r_{j+1}/r_0`): `d = −1` gives Levant's
//! `(N − j)/(N + 1)` and a sign in the last row, `d = 0` the linear observer. The filtering
//! form is the differentiator of order `N` applied to the `n_f`-fold integral of the error
//! (Levant & Livne 2020), so it uses the gains of order `N`.
//!
//! ## Gains
//! * [`HomogeneousGains::Levant`]: `k_j = λ̃_{N−j} L^{(j+1)/(N+1)}`, Levant's non-recursive
//!   `λ̃` of order `N` ([`levant_lambdas`]: 1.1, 1.5 · 1.1, 2.12, 2 · … up to `N = 7`), or
//!   given. Published for `d = −1` (Levant 2003, Levant & Livne 2020), where the
//!   differentiator is exact for `|f^(n+1)| ≤ L`. The rows for `N = 6, 7` (1.1, 9.91, 43.65,
//!   101.96, 110.08, 47.69, 10 · 1.1, 14.13, 88.78, 295.74, 455.40, 281.37, 84.14, 12) are
//!   the recursive sequence 1.1, 1.5, 2, 3, 5, 7, 10, 12 converted by
//!   `κ_0 = λ_N, κ_j = λ_{N−j} κ_{j−1}^{(N−j)/(N−j+1)}`; they were read from a public
//!   implementation of the filtering differentiator and checked against that conversion, not
//!   from the paper's table, which this project could not retrieve **[unverified]**.
//! * [`HomogeneousGains::Eigenvalue`]: `k_j = C(N+1, j+1) r^{j+1}`, the robust exact
//!   differentiator toolbox's rule (Andritsch et al. 2021): every eigenvalue of the
//!   linear-like error system at `s(σ) = −r |σ|^{d/(1 − N d)}`. At `d = 0` it is the linear
//!   high-gain observer with all `N + 1` poles at `−r` (Khalil's binomial placement).
//! * [`HomogeneousGains::Uniform`] (`d = −1`): the same with `s(σ) = −r |σ|^{−1/(N+1)}
//!   (1 + μ|σ|)`, the toolbox's uniform robust exact differentiator: row `j`'s correction
//!   gains the factor `(1 + μ|σ|)^{j+1}`, a term of positive degree that dominates far from
//!   the origin, so the convergence time stops growing with the initial error. For `n = 1` it
//!   is the structure of Cruz-Zavala, Moreno & Fridman's URED (`φ_1 = ⌈σ⌋^{1/2} + μ⌈σ⌋^{3/2}`,
//!   `φ_2 = sign σ + 2μσ + μ²⌈σ⌋²` here against their `φ_2 = φ_1' φ_1`, doi:10.1109/TAC.2011.2160030
//!   **[DOI and their gain conditions unverified]**); for `n ≥ 2` no published proof was
//!   found: `slidemode study differentiators` measures the convergence time against the
//!   initial error instead.
//!
//! Which `d` the gains stabilize: Levant's `λ̃` are proven for `d = −1`; at `d = 0` the
//! polynomial `s^{N+1} + λ̃_N s^N + … + λ̃_0` is Hurwitz for every `N ≤ 7` (largest real part
//! −0.75, −0.51, −0.53, −0.36, −0.24, −0.17, −0.12 for `N = 1 … 7`, checked by the tests);
//! by homogeneous approximation (Andrieu, Praly & Astolfi 2008) the same gains then stabilize
//! `d` near 0. No published table covers all of `[−1, 0]`: `tests/homogeneous_family.rs`
//! checks convergence of the unperturbed error system from points on the unit sphere for
//! `d = −1, −0.75, −0.5, −0.25, 0` and `N = 1 … 7` with both gain rules — a numerical check,
//! not a proof. For `d > −1` the differentiator is exact only on polynomials of degree ≤ n;
//! a bounded `f^(n+1) ≠ 0` leaves a residual error (the price of the linear-like transient).
//!
//! ## Discretizations (`step` consumes `f_k`)
//! * explicit Euler: `ξ⁺ = ξ + h ξ'`; outputs `z_k` (the state before `f_k`).
//! * Taylor-augmented (Livne & Levant 2014): the `z` chain by its Taylor terms
//!   `z_i⁺ = z_i + Σ_{m=1}^{n−i} h^m/m! z_{i+m} − h k ⌈σ⌋^p`, the filter chain by Euler (as in
//!   Levant & Livne's discrete filtering differentiator); outputs `z_k`. With `n_f = 0, d = −1`
//!   it is [`LevantDifferentiator`](super::LevantDifferentiator)'s step bit for bit.
//! * implicit Euler: `ξ⁺ = ξ + h ξ'(ξ⁺, f_k)` with the set-valued sign at `d = −1`. The chain
//!   is linear, so `ξ⁺` follows from `σ⁺`, which solves the scalar inclusion
//!   `σ⁺ + Σ_j h^{j+1} k_j ⌈σ⁺⌋^{p_j} ∋ ρ = Σ_j h^j ξ_j − h^{n_f} f_k`: `σ⁺ = 0` when
//!   `|ρ| ≤ h^{N+1} k_N` (`d = −1`), else the root of a strictly increasing function, found by
//!   safeguarded Newton (bracketed, at most 64 iterations, deterministic). Outputs `z_{k+1}`
//!   (the state that has taken `f_k`). **Known failure** (Seeber 2024, arXiv:2404.02770): the
//!   existing implicit discretizations of Levant's differentiator have either an unbounded
//!   bias or discretization chattering. This one, which integrates the chain by backward Euler,
//!   is of the biased kind: on a polynomial `f` of degree `k ≤ n` it converges to `σ = 0`
//!   exactly, but `z_i` then carries the backward-Euler bias `O(h)` (for `f = t²`, `z_1 = f'
//!   − h`, independent of the gains), where the Taylor and exact forms are exact; for `k > n`
//!   the bias grows with `|f^(n+1)|` — measured in `tests/homogeneous_family.rs`. It does not
//!   chatter at 50 ms. Seeber's proper implicit form (outputs as designed combinations of the
//!   states) is not built here.
//! * exact (Koch, Reichhartinger, Horn & Fridman 2020; with [`HomogeneousGains::Eigenvalue`]
//!   only): `ξ⁺ = Φ ξ + b_D f_k − λ(z) σ_k`, `Φ = e^{Ah}` (the chain's exact transition,
//!   `Φ_ij = h^{j−i}/(j−i)!`), `b_D = ∫_0^h e^{Aτ} dτ b` (the filter chain's input), and
//!   `λ(z) = (Φ − zI)^{N+1} O⁻¹ e_{N+1}` (Ackermann, `O` the observability matrix of
//!   `(Φ, e_0ᵀ)`) placing every eigenvalue of the sampled error system at `z = exp(h s(σ_k))`
//!   (`z = 0`, deadbeat, at `σ_k = 0` for `d < 0`). On polynomials of degree ≤ N the sampled
//!   error obeys `e⁺ = (Φ − λ e_0ᵀ) e` exactly: no discretization chattering and no bias.
//!   Outputs `z_k`.
//!
//! | symbol | field | unit | constraint |
//! |---|---|---|---|
//! | `n` | `order` | - | ≥ 1, `n + n_f ≤ 7` |
//! | `n_f` | `filter_order` | - | ≥ 0 |
//! | `d` | `degree` | - | `[−1, 0]` |
//! | `L` | `Levant { lipschitz }` | [f/s^(n+1)] | > 0 (`≥ |f^(n+1)|` for exactness at `d = −1`) |
//! | `λ̃` | `Levant { lambdas }` | - | > 0; `None` = published |
//! | `r` | `Eigenvalue { r }` | [1/s] at `d = 0` | > 0 |
//! | `h` | `sample_time` | \[s\] | > 0 |
//! | `ξ(0)` | `initial_state` | | finite, `w_1 … w_{n_f}, z_0 … z_n` |
//!
//! Accuracy (`d = −1`, Levant 2003): with noise of size ε, `|z_i − f^(i)| ≤ μ_i L^{i/(n+1)}
//! ε^{(n+1−i)/(n+1)}`; sampled at `h` without noise, `≤ μ_i L h^{n+1−i}` (kept by the Taylor
//! and exact forms, lost by explicit Euler for `n ≥ 2`). No published `μ_i`.
//!
//! References: A. Levant, Int. J. Control 76(9–10), 2003, doi:10.1080/0020717031000099029;
//! A. Levant, M. Livne, "Robust exact filtering differentiators", Eur. J. Control 55, 2020,
//! doi:10.1016/j.ejcon.2019.08.006; M. Livne, A. Levant, Automatica 50(8), 2014,
//! doi:10.1016/j.automatica.2014.06.012; S. Koch, M. Reichhartinger, M. Horn, L. Fridman,
//! "Discrete-time implementation of homogeneous differentiators", IEEE TAC 65(2), 2020,
//! doi:10.1109/TAC.2019.2919237 **[DOI unverified]**; B. Andritsch, M. Horn, S. Koch,
//! H. Niederwieser, M. Wetzlinger, M. Reichhartinger, "The robust exact differentiator toolbox
//! revisited: filtering and discretization features", IEEE ICM 2021; V. Andrieu, L. Praly,
//! A. Astolfi, SIAM J. Control Optim. 47(4), 2008, doi:10.1137/060675861; R. Seeber, "Proper
//! implicit discretization of arbitrary-order robust exact differentiators", 2024,
//! arXiv:2404.02770.
//!
//! ```
//! use slidemode_core::differentiators::{
//!     HomogeneousDifferentiator, HomogeneousDifferentiatorParams, HomogeneousGains,
//! };
//! use slidemode_core::discretization::Discretization;
//! use slidemode_core::DiscreteBlock;
//! // Order 2, degree −1/2, exact discretization, on f = t²: z2 → 2.
//! let mut d = HomogeneousDifferentiator::new(HomogeneousDifferentiatorParams {
//!     order: 2, filter_order: 0, degree: -0.5_f64, gains: HomogeneousGains::Eigenvalue { r: 5.0 },
//!     sample_time: 1e-2, discretization: Discretization::Exact, initial_state: [0.0; 8],
//! }).unwrap();
//! let mut z2 = 0.0;
//! for k in 0..2000 { let t = k as f64 * 1e-2; z2 = d.step(t * t).z[2]; }
//! assert!((z2 - 2.0).abs() < 1e-6);
//! ```

use super::estimates::ERROR_AND_ESTIMATE_FIELDS;
use crate::analysis::powers::{powi, taylor_term};
use crate::analysis::real_solve;
use crate::diagnostics::{Diagnostics, Field};
use crate::discretization::Discretization;
use crate::error::{ensure_finite, ensure_in_range, ensure_positive, ParamError};
use crate::functions::{sig, sign};
use crate::math;
use crate::{ContinuousBlock, DiscreteBlock, Real};

/// The largest `N = n + n_f`.
pub const MAX_TOTAL_ORDER: usize = 7;
/// States: `N + 1`.
const S: usize = MAX_TOTAL_ORDER + 1;

/// Levant's non-recursive `λ̃_0 … λ̃_N` of order `N` (`λ̃_0 = 1.1` the sign term's; entries
/// above N zero); `None` outside 1 … 7.
pub fn levant_lambdas(total_order: usize) -> Option<[f64; S]> {
    Some(match total_order {
        1 => [1.1, 1.5, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        2 => [1.1, 2.12, 2.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        3 => [1.1, 3.06, 4.16, 3.0, 0.0, 0.0, 0.0, 0.0],
        4 => [1.1, 4.57, 9.30, 10.03, 5.0, 0.0, 0.0, 0.0],
        5 => [1.1, 6.75, 20.26, 32.24, 23.72, 7.0, 0.0, 0.0],
        6 => [1.1, 9.91, 43.65, 101.96, 110.08, 47.69, 10.0, 0.0],
        7 => [1.1, 14.13, 88.78, 295.74, 455.40, 281.37, 84.14, 12.0],
        _ => return None,
    })
}

/// How the gains `k_0 … k_N` are set.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum HomogeneousGains<T: Real> {
    /// `k_j = λ̃_{N−j} L^{(j+1)/(N+1)}`: Levant's scaling by the bound `L ≥ |f^(n+1)|`.
    Levant {
        /// `L` [f/s^(n+1)], > 0.
        lipschitz: T,
        /// `λ̃_0 … λ̃_N` (> 0); `None`: [`levant_lambdas`].
        lambdas: Option<[T; S]>,
    },
    /// `k_j = C(N+1, j+1) r^{j+1}`: every eigenvalue at `−r |σ|^{d/(1−Nd)}`.
    Eigenvalue {
        /// `r`, > 0.
        r: T,
    },
    /// The uniform form (`d = −1` only): every eigenvalue at `−r |σ|^{−1/(N+1)} (1 + μ|σ|)`,
    /// so row `j`'s correction is `C(N+1, j+1) r^{j+1} ⌈σ⌋^{p_j} (1 + μ|σ|)^{j+1}`.
    Uniform {
        /// `r`, > 0.
        r: T,
        /// `μ` [1/f], ≥ 0 (0: [`HomogeneousGains::Eigenvalue`]).
        mu: T,
    },
}

/// Parameters of [`HomogeneousDifferentiator`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HomogeneousDifferentiatorParams<T: Real> {
    /// `n`, the highest derivative estimated, ≥ 1.
    pub order: usize,
    /// `n_f`, the filtering order, ≥ 0 (`n + n_f ≤ 7`).
    pub filter_order: usize,
    /// `d ∈ [−1, 0]`.
    pub degree: T,
    /// The gain rule.
    pub gains: HomogeneousGains<T>,
    /// Period `h` \[s\] of `step`, > 0.
    pub sample_time: T,
    /// Explicit Euler, Taylor-augmented, implicit Euler or exact.
    pub discretization: Discretization,
    /// `w_1 … w_{n_f}, z_0 … z_n` at the start (entries above `N` ignored).
    pub initial_state: [T; S],
}

/// The states `ξ`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct HomogeneousDifferentiatorState<T: Real> {
    /// `w_1 … w_{n_f}, z_0 … z_n` (entries above `N` zero).
    pub xi: [T; S],
}

/// The estimates and the error.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HomogeneousDifferentiatorOutput<T: Real> {
    /// `z_i ≈ f^(i)`, `i = 0 … n` (entries above n zero).
    pub z: [T; S],
    /// `z_0 − f` \[f\].
    pub error: T,
}

impl<T: Real> Diagnostics for HomogeneousDifferentiatorOutput<T> {
    /// `error` first, then `z0 … z7`; order n records the first `n + 2`.
    const FIELDS: &'static [Field] = &ERROR_AND_ESTIMATE_FIELDS;
    fn write(&self, out: &mut [f64]) {
        out[0] = self.error.as_f64();
        for (o, z) in out[1..].iter_mut().zip(self.z.iter()) {
            *o = z.as_f64();
        }
    }
}

/// The exact discretization's constants.
#[derive(Debug, Clone, Copy)]
struct ExactForm<T: Real> {
    /// `h^k / k!`, `k = 0 … N`: the first row of `Φ` (Toeplitz).
    taylor: [T; S],
    /// `O⁻¹ e_{N+1}`.
    v: [T; S],
    /// `b_D` (nonzero in the filter chain only).
    b: [T; S],
}

/// The generalized homogeneous (and filtering) differentiator.
#[derive(Debug, Clone)]
pub struct HomogeneousDifferentiator<T: Real> {
    params: HomogeneousDifferentiatorParams<T>,
    /// `N`.
    total: usize,
    gains: [T; S],
    exponents: [T; S],
    /// The eigenvalue rule's `r` (exact form), `d/(1 − N d)` and the uniform term's `μ`.
    r: T,
    eigen_exponent: T,
    mu: T,
    exact: Option<ExactForm<T>>,
    state: HomogeneousDifferentiatorState<T>,
}

fn binomial(n: usize, k: usize) -> f64 {
    (0..k).fold(1.0, |a, i| a * (n - i) as f64 / (i + 1) as f64)
}

/// `⌈σ⌋^p` with the linear case exact.
#[inline(always)]
fn inject<T: Real>(sigma: T, p: T) -> T {
    if p == T::one() {
        sigma
    } else {
        sig(sigma, p)
    }
}

impl<T: Real> HomogeneousDifferentiator<T> {
    /// Validates the parameters and precomputes the gains.
    pub fn new(params: HomogeneousDifferentiatorParams<T>) -> Result<Self, ParamError> {
        let (n, nf) = (params.order, params.filter_order);
        if !(1..=MAX_TOTAL_ORDER).contains(&n) {
            return Err(ParamError::OutOfRange {
                name: "order",
                min: 1.0,
                max: MAX_TOTAL_ORDER as f64,
                value: n as f64,
            });
        }
        if n + nf > MAX_TOTAL_ORDER {
            return Err(ParamError::OutOfRange {
                name: "filter_order",
                min: 0.0,
                max: (MAX_TOTAL_ORDER - n) as f64,
                value: nf as f64,
            });
        }
        let total = n + nf;
        let d = ensure_in_range("degree", params.degree, -1.0, 0.0)?;
        ensure_positive("sample_time", params.sample_time)?;
        params.discretization.ensure_one_of(
            "discretization",
            &[
                Discretization::ExplicitEuler,
                Discretization::TaylorAugmented,
                Discretization::ImplicitEuler,
                Discretization::Exact,
            ],
            "explicit_euler, taylor_augmented, implicit_euler, exact",
        )?;
        let np1 = T::lit((total + 1) as f64);
        let mut gains = [T::zero(); S];
        let mut r = T::zero();
        match params.gains {
            HomogeneousGains::Levant { lipschitz, lambdas } => {
                if params.discretization == Discretization::Exact {
                    return Err(ParamError::Unsupported {
                        name: "discretization",
                        value: "exact",
                        valid: "explicit_euler, taylor_augmented, implicit_euler (exact places equal eigenvalues: give r)",
                    });
                }
                ensure_positive("lipschitz", lipschitz)?;
                let lambdas = match lambdas {
                    Some(l) => l,
                    None => {
                        let p = levant_lambdas(total).expect("total order checked above");
                        core::array::from_fn(|i| T::lit(p[i]))
                    }
                };
                for l in &lambdas[..=total] {
                    ensure_positive("lambdas", *l)?;
                }
                for j in 0..=total {
                    gains[j] =
                        lambdas[total - j] * math::powf(lipschitz, T::lit((j + 1) as f64) / np1);
                }
            }
            HomogeneousGains::Eigenvalue { r: given }
            | HomogeneousGains::Uniform { r: given, .. } => {
                r = ensure_positive("r", given)?;
                let mut power = T::one();
                for j in 0..=total {
                    power = power * r;
                    gains[j] = T::lit(binomial(total + 1, j + 1)) * power;
                }
            }
        }
        for g in &gains[..=total] {
            ensure_finite("gains", *g)?;
        }
        let mut mu = T::zero();
        if let HomogeneousGains::Uniform { mu: given, .. } = params.gains {
            mu = crate::error::ensure_non_negative("mu", given)?;
            if d != -T::one() {
                return Err(ParamError::OutOfRange {
                    name: "degree",
                    min: -1.0,
                    max: -1.0,
                    value: d.as_f64(),
                });
            }
            if params.discretization == Discretization::ImplicitEuler {
                return Err(ParamError::Unsupported {
                    name: "discretization",
                    value: "implicit_euler",
                    valid: "explicit_euler, taylor_augmented, exact (the uniform term has no implicit form here)",
                });
            }
        }
        let mut exponents = [T::zero(); S];
        let big_n = T::lit(total as f64);
        let denominator = T::one() - big_n * d;
        for j in 0..=total {
            exponents[j] = (T::one() - T::lit((total - j) as f64 - 1.0) * d) / denominator;
        }
        let mut state = HomogeneousDifferentiatorState::default();
        for j in 0..=total {
            state.xi[j] = ensure_finite("initial_state", params.initial_state[j])?;
        }
        let exact = (params.discretization == Discretization::Exact)
            .then(|| exact_form(total, nf, params.sample_time.as_f64()));
        Ok(HomogeneousDifferentiator {
            params,
            total,
            gains,
            exponents,
            r,
            eigen_exponent: d / denominator,
            mu,
            exact,
            state,
        })
    }

    /// The parameters.
    pub fn params(&self) -> &HomogeneousDifferentiatorParams<T> {
        &self.params
    }

    /// The order n.
    pub fn order(&self) -> usize {
        self.params.order
    }

    /// `k_0 … k_N` (entries above N zero).
    pub fn gains(&self) -> &[T; S] {
        &self.gains
    }

    /// `p_0 … p_N`.
    pub fn exponents(&self) -> &[T; S] {
        &self.exponents
    }

    /// How many of the output's fields are meaningful: `error` and `z_0 … z_n`.
    pub fn field_count(&self) -> usize {
        self.params.order + 2
    }

    /// Index of `z_0` among the states (`n_f`).
    pub fn signal_state(&self) -> usize {
        self.params.filter_order
    }

    /// The injected error at state `xi` and sample `f`.
    #[inline(always)]
    fn sigma(&self, xi: &[T], f: T) -> T {
        if self.params.filter_order == 0 {
            xi[0] - f
        } else {
            xi[0]
        }
    }

    /// Row `j`'s correction `k_j ⌈σ⌋^{p_j}` (a sign in the relay row), times
    /// `(1 + μ|σ|)^{j+1}` with the uniform term.
    #[inline(always)]
    fn correction(&self, j: usize, sigma: T) -> T {
        let base = if j == self.total && self.exponents[j] == T::zero() {
            self.gains[j] * sign(sigma)
        } else {
            self.gains[j] * inject(sigma, self.exponents[j])
        };
        if self.mu == T::zero() {
            return base;
        }
        let factor = T::one() + self.mu * sigma.abs();
        let mut scaled = base;
        for _ in 0..=j {
            scaled = scaled * factor;
        }
        scaled
    }

    /// `ξ'` at `(ξ, f)`.
    fn rates(&self, xi: &[T], f: T, dxi: &mut [T]) {
        let (big_n, nf) = (self.total, self.params.filter_order);
        let sigma = self.sigma(xi, f);
        for j in 0..=big_n {
            let chain = if j < big_n { xi[j + 1] } else { T::zero() };
            let input = if nf > 0 && j == nf - 1 { f } else { T::zero() };
            dxi[j] = -self.correction(j, sigma) + chain - input;
        }
    }

    fn output_of(&self, xi: &[T; S], f: T) -> HomogeneousDifferentiatorOutput<T> {
        let (n, nf) = (self.params.order, self.params.filter_order);
        let mut z = [T::zero(); S];
        z[..=n].copy_from_slice(&xi[nf..=nf + n]);
        HomogeneousDifferentiatorOutput {
            z,
            error: xi[nf] - f,
        }
    }

    fn step_taylor(&self, xi: &[T; S], f: T) -> [T; S] {
        let (big_n, nf) = (self.total, self.params.filter_order);
        let h = self.params.sample_time;
        let sigma = self.sigma(xi, f);
        let mut next = [T::zero(); S];
        // The filter chain by Euler.
        for j in 0..nf {
            let input = if j == nf - 1 { f } else { T::zero() };
            next[j] = xi[j] + h * (-self.correction(j, sigma) + xi[j + 1] - input);
        }
        // The z chain by its Taylor terms (the order of operations of Levant's block).
        for j in nf..=big_n {
            let mut acc = xi[j];
            let mut coeff = T::one();
            for m in 1..=(big_n - j) {
                coeff = coeff * h / T::lit(m as f64);
                acc = acc + coeff * xi[j + m];
            }
            next[j] = acc - h * self.correction(j, sigma);
        }
        next
    }

    /// Backward Euler: `σ⁺` from the scalar inclusion, then the chain from the top.
    fn step_implicit(&self, xi: &[T; S], f: T) -> [T; S] {
        let (big_n, nf) = (self.total, self.params.filter_order);
        let h = self.params.sample_time;
        // c_j = h^{j+1} k_j and ρ = Σ h^j ξ_j − h^{n_f} f.
        let mut c = [T::zero(); S];
        let mut rho = T::zero();
        let mut hj = T::one();
        let mut h_nf = T::one();
        for j in 0..=big_n {
            if j == nf {
                h_nf = hj;
            }
            rho = rho + hj * xi[j];
            hj = hj * h;
            c[j] = hj * self.gains[j];
        }
        rho = rho - h_nf * f;
        let relay = self.exponents[big_n] == T::zero();
        let threshold = if relay { c[big_n] } else { T::zero() };
        let (sigma, s) = if relay && rho.abs() <= threshold {
            (T::zero(), rho / threshold)
        } else {
            let target = rho.abs() - threshold;
            let top = if relay { big_n } else { big_n + 1 };
            let u = solve_increasing(target, &c[..top], &self.exponents[..top]);
            (sign(rho) * u, sign(rho))
        };
        let mut next = [T::zero(); S];
        for j in (0..=big_n).rev() {
            let correction = if j == big_n && relay {
                self.gains[j] * s
            } else {
                self.gains[j] * inject(sigma, self.exponents[j])
            };
            let chain = if j < big_n { next[j + 1] } else { T::zero() };
            let input = if nf > 0 && j == nf - 1 { f } else { T::zero() };
            next[j] = xi[j] + h * (chain - correction - input);
        }
        next
    }

    /// Eigenvalue matching: `ξ⁺ = Φ ξ + b_D f − λ(z) σ`.
    fn step_exact(&self, form: &ExactForm<T>, xi: &[T; S], f: T) -> [T; S] {
        let big_n = self.total;
        let m = big_n + 1;
        let h = self.params.sample_time;
        let sigma = self.sigma(xi, f);
        let z = if sigma == T::zero() && self.eigen_exponent < T::zero() {
            T::zero()
        } else {
            let s = -self.r
                * math::powf(sigma.abs(), self.eigen_exponent)
                * (T::one() + self.mu * sigma.abs());
            math::exp(h * s)
        };
        // (Φ − zI)^{N+1} as the truncated power series (1 − z) + Σ_k h^k/k! x^k, raised.
        let mut base = form.taylor;
        base[0] = base[0] - z;
        let mut power = [T::zero(); S];
        power[0] = T::one();
        for _ in 0..m {
            let mut product = [T::zero(); S];
            for a in 0..m {
                for b in 0..(m - a) {
                    product[a + b] = product[a + b] + power[a] * base[b];
                }
            }
            power = product;
        }
        let mut next = [T::zero(); S];
        for i in 0..m {
            // (Φ ξ)_i and λ_i = Σ_{j ≥ i} power_{j−i} v_j.
            let mut phi_xi = T::zero();
            let mut lambda = T::zero();
            for j in i..m {
                phi_xi = phi_xi + form.taylor[j - i] * xi[j];
                lambda = lambda + power[j - i] * form.v[j];
            }
            next[i] = phi_xi + form.b[i] * f - lambda * sigma;
        }
        next
    }
}

/// `u ≥ 0` with `u + Σ_j c_j u^{p_j} = target` (`c_j > 0`, `0 < p_j ≤ 1`: strictly increasing
/// and concave), by Newton's method kept inside a shrinking bracket `[0, target]`.
fn solve_increasing<T: Real>(target: T, c: &[T], p: &[T]) -> T {
    // 0 for target ≤ 0; NaN stays NaN (a non-finite sample poisons the state visibly).
    if target.is_nan() || target <= T::zero() {
        return if target.is_nan() { target } else { T::zero() };
    }
    let (mut lo, mut hi) = (T::zero(), target);
    let mut u = target;
    for _ in 0..64 {
        let mut value = u - target;
        let mut slope = T::one();
        for (cj, pj) in c.iter().zip(p) {
            if *pj == T::one() {
                value = value + *cj * u;
                slope = slope + *cj;
            } else {
                let up = math::powf(u, *pj);
                value = value + *cj * up;
                slope = slope + *cj * *pj * up / u;
            }
        }
        if value == T::zero() {
            return u;
        }
        if value > T::zero() {
            hi = u;
        } else {
            lo = u;
        }
        let newton = u - value / slope;
        let next = if newton > lo && newton < hi {
            newton
        } else {
            (lo + hi) * T::lit(0.5)
        };
        if next == u || hi - lo <= T::epsilon() * hi {
            return next;
        }
        u = next;
    }
    u
}

/// `Φ`'s first row, `O⁻¹ e_{N+1}` and `b_D` for step `h` (in f64).
fn exact_form<T: Real>(total: usize, nf: usize, h: f64) -> ExactForm<T> {
    let m = total + 1;
    let mut taylor = [T::zero(); S];
    for k in 0..m {
        taylor[k] = T::lit(taylor_term(h, k));
    }
    // O = U V, U_ij = i^j / j!, V = diag(h^j): solve U y = e_{N+1}, then v_j = y_j / h^j.
    let mut u = [0.0; S * S];
    for i in 0..m {
        for j in 0..m {
            u[i * m + j] = taylor_term(i as f64, j);
        }
    }
    let mut y = [0.0; S];
    y[m - 1] = 1.0;
    // U is the (invertible) Vandermonde matrix of 0 … N scaled by 1/j! per column.
    let solved = real_solve(&mut u[..m * m], &mut y[..m], m);
    debug_assert!(solved, "U is invertible for N <= 7");
    let mut v = [T::zero(); S];
    for j in 0..m {
        v[j] = T::lit(y[j] / powi(h, j));
    }
    // b = −e_{n_f−1}: b_D[i] = −h^{n_f−i}/(n_f−i)! for i < n_f.
    let mut b = [T::zero(); S];
    for i in 0..nf {
        b[i] = T::lit(-taylor_term(h, nf - i));
    }
    ExactForm { taylor, v, b }
}

impl<T: Real> DiscreteBlock<T> for HomogeneousDifferentiator<T> {
    type Input = T;
    type Output = HomogeneousDifferentiatorOutput<T>;
    type State = HomogeneousDifferentiatorState<T>;

    fn step(&mut self, f: T) -> HomogeneousDifferentiatorOutput<T> {
        let xi = self.state.xi;
        match self.params.discretization {
            Discretization::ImplicitEuler => {
                let next = self.step_implicit(&xi, f);
                self.state.xi = next;
                self.output_of(&next, f)
            }
            Discretization::TaylorAugmented => {
                let out = self.output_of(&xi, f);
                self.state.xi = self.step_taylor(&xi, f);
                out
            }
            Discretization::Exact => {
                let out = self.output_of(&xi, f);
                let form = self.exact.expect("built with the exact discretization");
                self.state.xi = self.step_exact(&form, &xi, f);
                out
            }
            Discretization::ExplicitEuler => {
                let out = self.output_of(&xi, f);
                let mut dxi = [T::zero(); S];
                self.rates(&xi, f, &mut dxi);
                let h = self.params.sample_time;
                let mut next = [T::zero(); S];
                for j in 0..=self.total {
                    next[j] = xi[j] + h * dxi[j];
                }
                self.state.xi = next;
                out
            }
        }
    }
    fn reset(&mut self) {
        self.state = HomogeneousDifferentiatorState::default();
        self.state.xi[..=self.total].copy_from_slice(&self.params.initial_state[..=self.total]);
    }
    fn sample_time(&self) -> T {
        self.params.sample_time
    }
    fn state(&self) -> HomogeneousDifferentiatorState<T> {
        self.state
    }
    fn set_state(&mut self, state: HomogeneousDifferentiatorState<T>) {
        self.state = state;
    }
}

impl<T: Real> ContinuousBlock<T> for HomogeneousDifferentiator<T> {
    /// The measured signal `f(t)`.
    type Input = T;
    type Output = HomogeneousDifferentiatorOutput<T>;

    fn state_dim(&self) -> usize {
        self.total + 1
    }
    fn initial_state(&self, x: &mut [T]) {
        x[..=self.total].copy_from_slice(&self.params.initial_state[..=self.total]);
    }
    fn derivative(&self, _t: T, x: &[T], f: &T, dx: &mut [T]) {
        self.rates(x, *f, dx);
    }
    fn output(&self, _t: T, x: &[T], f: &T) -> HomogeneousDifferentiatorOutput<T> {
        let mut xi = [T::zero(); S];
        xi[..=self.total].copy_from_slice(&x[..=self.total]);
        self.output_of(&xi, *f)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn params(
        order: usize,
        filter_order: usize,
        degree: f64,
    ) -> HomogeneousDifferentiatorParams<f64> {
        HomogeneousDifferentiatorParams {
            order,
            filter_order,
            degree,
            gains: HomogeneousGains::Levant {
                lipschitz: 1.0,
                lambdas: None,
            },
            sample_time: 1e-3,
            discretization: Discretization::TaylorAugmented,
            initial_state: [0.0; S],
        }
    }

    #[test]
    fn refuses_bad_parameters() {
        let err = |p| HomogeneousDifferentiator::new(p).unwrap_err().name();
        assert_eq!(err(params(0, 0, -1.0)), "order");
        assert_eq!(err(params(8, 0, -1.0)), "order");
        assert_eq!(err(params(5, 3, -1.0)), "filter_order");
        assert_eq!(err(params(2, 0, -1.5)), "degree");
        assert_eq!(err(params(2, 0, 0.1)), "degree");
        assert_eq!(err(params(2, 0, f64::NAN)), "degree");
        let mut p = params(2, 0, -1.0);
        p.gains = HomogeneousGains::Levant {
            lipschitz: 0.0,
            lambdas: None,
        };
        assert_eq!(err(p), "lipschitz");
        p.gains = HomogeneousGains::Eigenvalue { r: -1.0 };
        assert_eq!(err(p), "r");
        // The exact form needs equal eigenvalues.
        let mut p = params(2, 0, -1.0);
        p.discretization = Discretization::Exact;
        assert!(matches!(
            HomogeneousDifferentiator::new(p),
            Err(ParamError::Unsupported {
                name: "discretization",
                ..
            })
        ));
        let mut p = params(2, 0, -1.0);
        p.initial_state[2] = f64::INFINITY;
        assert_eq!(err(p), "initial_state");
    }

    #[test]
    fn exponents_and_gains_by_hand() {
        // N = 2, d = −1: exponents 2/3, 1/3, 0; gains 2 L^(1/3), 2.12 L^(2/3), 1.1 L.
        let d = HomogeneousDifferentiator::new(HomogeneousDifferentiatorParams {
            gains: HomogeneousGains::Levant {
                lipschitz: 8.0,
                lambdas: None,
            },
            ..params(2, 0, -1.0)
        })
        .unwrap();
        assert_eq!(d.exponents[..3], [2.0 / 3.0, 1.0 / 3.0, 0.0]);
        assert!((d.gains[0] - 4.0).abs() < 1e-14);
        assert!((d.gains[1] - 2.12 * 4.0).abs() < 1e-13);
        assert!((d.gains[2] - 8.8).abs() < 1e-13);
        // d = −1/2, N = 2: p_j = (1 + (1 − j)/2)/2 = 3/4, 1/2, 1/4.
        let d = HomogeneousDifferentiator::new(params(2, 0, -0.5)).unwrap();
        assert_eq!(d.exponents[..3], [0.75, 0.5, 0.25]);
        // d = 0: linear.
        let d = HomogeneousDifferentiator::new(params(3, 0, 0.0)).unwrap();
        assert_eq!(d.exponents[..4], [1.0; 4]);
        // Binomial gains, N = 3: 4r, 6r², 4r³, r⁴.
        let d = HomogeneousDifferentiator::new(HomogeneousDifferentiatorParams {
            gains: HomogeneousGains::Eigenvalue { r: 2.0 },
            ..params(3, 0, 0.0)
        })
        .unwrap();
        assert_eq!(d.gains[..4], [8.0, 24.0, 32.0, 16.0]);
    }

    #[test]
    fn the_exact_gain_for_two_states_is_the_toolboxs_closed_form() {
        // N = 1: λ = (2 − 2z, (z − 1)²/h) (Andritsch et al. 2021); with σ = 1, r = 3, d = 0:
        // z = e^{−3h}, so one step from ξ = (1, 0) with f = 0 gives ξ⁺ = Φξ − λ.
        let h = 0.1;
        let mut d = HomogeneousDifferentiator::new(HomogeneousDifferentiatorParams {
            gains: HomogeneousGains::Eigenvalue { r: 3.0 },
            discretization: Discretization::Exact,
            sample_time: h,
            initial_state: [1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
            ..params(1, 0, 0.0)
        })
        .unwrap();
        d.step(0.0);
        let z = (-3.0 * h).exp();
        let xi = d.state().xi;
        assert!((xi[0] - (1.0 - (2.0 - 2.0 * z))).abs() < 1e-14);
        assert!((xi[1] - (-(z - 1.0) * (z - 1.0) / h)).abs() < 1e-13);
    }

    #[test]
    fn the_implicit_step_satisfies_its_equations() {
        // Order 2, d = −1, from a far state: ξ⁺ = ξ + h ξ'(ξ⁺, f) holds row by row with the
        // set-valued sign's value s = sign(σ⁺) (σ⁺ ≠ 0 here).
        let mut d = HomogeneousDifferentiator::new(HomogeneousDifferentiatorParams {
            discretization: Discretization::ImplicitEuler,
            sample_time: 0.05,
            initial_state: [3.0, -1.0, 0.5, 0.0, 0.0, 0.0, 0.0, 0.0],
            ..params(2, 0, -1.0)
        })
        .unwrap();
        let xi = d.state().xi;
        let f = 0.2;
        d.step(f);
        let next = d.state().xi;
        let sigma = next[0] - f;
        assert!(sigma.abs() > 1e-3);
        let h = 0.05;
        let k = d.gains;
        let p = d.exponents;
        assert!((next[2] - (xi[2] - h * k[2] * sigma.signum())).abs() < 1e-12);
        assert!((next[1] - (xi[1] + h * (next[2] - k[1] * sig(sigma, p[1])))).abs() < 1e-12);
        assert!((next[0] - (xi[0] + h * (next[1] - k[0] * sig(sigma, p[0])))).abs() < 1e-12);
    }
}
