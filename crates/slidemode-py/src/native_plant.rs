//! A plant whose right-hand side is a compiled C function, called through its address with no
//! interpreter in the loop: a numba `cfunc` (or an `@njit` function slidemode wraps in one), or
//! a function of a C library loaded with ctypes. Python passes the address; runs and sweeps
//! call it from any worker thread without the GIL.
//!
//! The C signature (all `double`; arrays of `len(states)`, `len(inputs)`, `len(disturbances)`
//! and `len(parameters)` values, `dx` written by the function):
//!
//! ```c
//! void rhs(double t, const double *x, const double *u, const double *w, double *dx);
//! void rhs(double t, const double *x, const double *u, const double *w, const double *p, double *dx);
//! ```
//!
//! the second when the plant declares parameters (`p` in the declared order). An empty array
//! is a valid pointer to no values. The function must be thread-safe (a nopython numba function
//! is) and must not keep the pointers.

use slidemode_plants::{Plant, SignalInfo};

use crate::plant::Declared;
use slidemode_sim::scenario::ExternalPlantSpec;

type Rhs5 = unsafe extern "C" fn(f64, *const f64, *const f64, *const f64, *mut f64);
type Rhs6 = unsafe extern "C" fn(f64, *const f64, *const f64, *const f64, *const f64, *mut f64);

/// The function, by its arity.
#[derive(Clone, Copy)]
pub enum NativeRhs {
    Five(Rhs5),
    Six(Rhs6),
}

impl NativeRhs {
    /// The function at `address` taking `arguments` (5 or 6) arguments.
    ///
    /// # Safety
    /// `address` must be a function of that C signature that stays loaded while any plant made
    /// from it runs (the Python side keeps its owner alive for the call).
    pub unsafe fn from_address(address: usize, arguments: usize) -> Result<NativeRhs, String> {
        if address == 0 {
            return Err("the function's address is 0 (a null pointer)".into());
        }
        // SAFETY: the caller vouches for the signature; a function pointer is an address.
        match arguments {
            5 => Ok(NativeRhs::Five(unsafe {
                std::mem::transmute::<usize, Rhs5>(address)
            })),
            6 => Ok(NativeRhs::Six(unsafe {
                std::mem::transmute::<usize, Rhs6>(address)
            })),
            n => Err(format!(
                "a native rhs takes 5 arguments (t, x, u, w, dx) or 6 (t, x, u, w, p, dx), not {n}"
            )),
        }
    }
}

pub struct NativePlant {
    rhs: NativeRhs,
    declared: Declared,
    parameters: Vec<f64>,
}

/// The most states whose output rate is computed on the stack (more: on the heap).
const STACK_STATES: usize = 32;

impl NativePlant {
    /// The plant declared by `spec`, with its parameters in the function's `order`.
    pub fn new(rhs: NativeRhs, spec: &ExternalPlantSpec, order: &[String]) -> Result<Self, String> {
        let parameters = Declared::parameters(spec, order)?;
        if let Some(extra) = spec.parameters.keys().find(|k| !order.contains(k)) {
            return Err(format!(
                "parameters.{extra}: not a parameter of the plant's function (it reads: {})",
                order.join(", ")
            ));
        }
        match (rhs, order.is_empty()) {
            (NativeRhs::Six(_), true) => {
                return Err(
                    "the function takes parameters (6 arguments) but none are declared".into(),
                )
            }
            (NativeRhs::Five(_), false) => {
                return Err(
                    "parameters are declared but the function takes none (5 arguments)".into(),
                )
            }
            _ => {}
        }
        Ok(NativePlant {
            rhs,
            declared: Declared::new(spec)?,
            parameters,
        })
    }

    fn call(&self, t: f64, x: &[f64], u: &[f64], w: &[f64], dx: &mut [f64]) {
        debug_assert_eq!(x.len(), dx.len());
        // SAFETY: `from_address`'s contract; the slices hold the declared numbers of values.
        unsafe {
            match self.rhs {
                NativeRhs::Five(f) => f(t, x.as_ptr(), u.as_ptr(), w.as_ptr(), dx.as_mut_ptr()),
                NativeRhs::Six(f) => f(
                    t,
                    x.as_ptr(),
                    u.as_ptr(),
                    w.as_ptr(),
                    self.parameters.as_ptr(),
                    dx.as_mut_ptr(),
                ),
            }
        }
    }
}

impl Plant<f64> for NativePlant {
    fn states(&self) -> &'static [SignalInfo] {
        self.declared.states
    }
    fn inputs(&self) -> &'static [SignalInfo] {
        self.declared.inputs
    }
    fn outputs(&self) -> &'static [SignalInfo] {
        self.declared.outputs
    }
    fn disturbances(&self) -> &'static [SignalInfo] {
        self.declared.disturbances
    }
    fn rhs(&self, t: f64, x: &[f64], u: &[f64], w: &[f64], dx: &mut [f64]) {
        self.call(t, x, u, w, dx);
    }
    fn output(&self, _t: f64, x: &[f64], _u: &[f64], y: &mut [f64]) {
        self.declared.output(x, y);
    }
    fn input_matrix(&self, _y: &[f64], b: &mut [f64]) -> bool {
        self.declared.input_matrix(b)
    }
    /// The measured states' rates with the disturbances at zero (on the stack up to
    /// [`STACK_STATES`] states).
    fn output_rate(&self, t: f64, x: &[f64], u: &[f64], dy: &mut [f64]) {
        let nw = self.declared.disturbances.len();
        let (w_stack, dx_stack) = ([0.0; STACK_STATES], [0.0; STACK_STATES]);
        let (mut w_heap, mut dx_heap) = (Vec::new(), Vec::new());
        let w: &[f64] = if nw <= STACK_STATES {
            &w_stack[..nw]
        } else {
            w_heap.resize(nw, 0.0);
            &w_heap
        };
        let mut dx_small = dx_stack;
        let dx: &mut [f64] = if x.len() <= STACK_STATES {
            &mut dx_small[..x.len()]
        } else {
            dx_heap.resize(x.len(), 0.0);
            &mut dx_heap
        };
        self.call(t, x, u, w, dx);
        self.declared.output_rate(dx, dy);
    }
}
