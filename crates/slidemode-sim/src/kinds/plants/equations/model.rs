//! The plant an equations table builds: `ẋ = f(t, x, u, w)`, `y = h(t, x, u)`, the nominal
//! input matrix `B(y)`, each a compiled [`Program`] with the constants of one run (or one pool
//! per lane for the lockstep).

use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Arc;

use slidemode_core::Real;
use slidemode_plants::{Plant, SignalInfo};

use super::program::Program;

/// What every run of a plant shares: the signal tables and the compiled programs.
#[derive(Debug)]
pub struct Model {
    /// `x`'s names and units.
    pub states: &'static [SignalInfo],
    /// `u`'s.
    pub inputs: &'static [SignalInfo],
    /// `y`'s.
    pub outputs: &'static [SignalInfo],
    /// `w`'s.
    pub disturbances: &'static [SignalInfo],
    /// `f`, one result per state (over `t, x, u, w`).
    pub rhs: Program,
    /// `h`, one result per output (over `t, x, u`).
    pub output: Program,
    /// `B(y)` row-major, inputs × outputs, over the states the outputs are (`x_k = y_i`).
    pub input_matrix: Option<Program>,
    /// For each output that is a bare state, that state (what `B(y)` reads).
    pub output_state: Vec<Option<usize>>,
    /// Whether every output is a bare state (its rate is then that state's `f`).
    pub outputs_are_states: bool,
    /// `plant.rhs[i]`, for divergence messages.
    pub rhs_labels: Vec<&'static str>,
}

/// An equations plant over `T`: the shared model and this run's (lanes') constants.
#[derive(Debug)]
pub struct EquationsPlant<T> {
    model: Arc<Model>,
    /// The constants of `rhs`, `output`, `input_matrix`.
    pools: [Vec<T>; 3],
    /// `B` when it reads no output (the common case: computed once).
    constant_matrix: Option<Vec<T>>,
    /// The first non-finite value's (expression + 1) << 32 | column; 0: none yet.
    non_finite: AtomicU64,
}

impl<T: Real> EquationsPlant<T> {
    /// The plant of `model` with the constants `pools`.
    pub fn new(model: Arc<Model>, pools: [Vec<T>; 3]) -> Self {
        let constant_matrix = model
            .input_matrix
            .as_ref()
            .and_then(|p| p.constant_results(&pools[2]));
        EquationsPlant {
            model,
            pools,
            constant_matrix,
            non_finite: AtomicU64::new(0),
        }
    }
}

impl<T: Real> EquationsPlant<T> {
    /// Records where the first non-finite value of `f` at this point arose (once).
    #[cold]
    fn note_non_finite(&self, t: T, x: &[T], u: &[T], w: &[T]) {
        if let Some((e, column)) = self.model.rhs.first_non_finite(&self.pools[0], t, x, u, w) {
            let packed = ((e as u64 + 1) << 32) | column as u64;
            let _ = self.non_finite.compare_exchange(0, packed, Ordering::Relaxed, Ordering::Relaxed);
        }
    }
}

/// Up to this many channels a scratch vector lives on the stack.
const SMALL: usize = 16;

/// Runs `f` on `len` zeros (stack up to [`SMALL`]).
fn with_zeros<T: Real, R>(len: usize, f: impl FnOnce(&mut [T]) -> R) -> R {
    if len <= SMALL {
        f(&mut [T::zero(); SMALL][..len])
    } else {
        f(&mut vec![T::zero(); len])
    }
}

impl<T: Real> Plant<T> for EquationsPlant<T> {
    fn states(&self) -> &'static [SignalInfo] {
        self.model.states
    }
    fn inputs(&self) -> &'static [SignalInfo] {
        self.model.inputs
    }
    fn outputs(&self) -> &'static [SignalInfo] {
        self.model.outputs
    }
    fn disturbances(&self) -> &'static [SignalInfo] {
        self.model.disturbances
    }

    #[inline]
    fn rhs(&self, t: T, x: &[T], u: &[T], w: &[T], dx: &mut [T]) {
        self.model.rhs.eval(&self.pools[0], t, x, u, w, dx);
        if !dx.iter().all(|v| v.is_finite()) {
            self.note_non_finite(t, x, u, w);
        }
    }

    fn non_finite_origin(&self) -> Option<(&'static str, usize)> {
        match self.non_finite.load(Ordering::Relaxed) {
            0 => None,
            v => Some((self.model.rhs_labels[(v >> 32) as usize - 1], (v & 0xffff_ffff) as usize)),
        }
    }

    #[inline]
    fn output(&self, t: T, x: &[T], u: &[T], y: &mut [T]) {
        let m = &self.model;
        if m.outputs_are_states {
            for (yi, k) in y.iter_mut().zip(&m.output_state) {
                *yi = x[k.expect("every output is a state")];
            }
        } else {
            m.output.eval(&self.pools[1], t, x, u, &[], y);
        }
    }

    /// `dy/dt = ∂h/∂t + ∂h/∂x · f(t, x, u, 0)`: exact where the outputs read neither `u`
    /// nor, through the states they read, `w` (the kind refuses `derivative.kind =
    /// "measured"` otherwise).
    fn output_rate(&self, t: T, x: &[T], u: &[T], dy: &mut [T]) {
        let m = &self.model;
        with_zeros(m.disturbances.len(), |w| {
            with_zeros(m.states.len(), |f| {
                self.rhs(t, x, u, w, f);
                if m.outputs_are_states {
                    for (d, k) in dy.iter_mut().zip(&m.output_state) {
                        *d = f[k.expect("every output is a state")];
                    }
                } else {
                    with_zeros(u.len(), |du| {
                        let tangent = (T::one(), &*f, &*du, &[][..]);
                        m.output.eval_tangent(&self.pools[1], (t, x, u, &[]), tangent, dy);
                    });
                }
            })
        });
    }

    fn input_matrix(&self, y: &[T], b: &mut [T]) -> bool {
        let Some(program) = &self.model.input_matrix else {
            return false;
        };
        if let Some(constant) = &self.constant_matrix {
            for (bi, v) in b.iter_mut().zip(constant) {
                *bi = *v;
            }
            return true;
        }
        let m = &self.model;
        with_zeros(m.states.len(), |x| {
            for (yi, k) in y.iter().zip(&m.output_state) {
                if let Some(k) = k {
                    x[*k] = *yi;
                }
            }
            with_zeros(m.inputs.len(), |u| program.eval(&self.pools[2], T::zero(), x, u, &[], b));
        });
        true
    }
}
