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
    states: &'static [SignalInfo],
    inputs: &'static [SignalInfo],
    outputs: &'static [SignalInfo],
    disturbances: &'static [SignalInfo],
    output_index: Vec<usize>,
    input_matrix: Option<Vec<f64>>,
    parameters: Vec<f64>,
}

/// The most states whose output rate is computed on the stack (more: on the heap).
const STACK_STATES: usize = 32;

impl NativePlant {
    /// The plant declared by `spec`, with its parameters in the function's `order`.
    pub fn new(rhs: NativeRhs, spec: &ExternalPlantSpec, order: &[String]) -> Result<Self, String> {
        let mut parameters = Vec::with_capacity(order.len());
        for name in order {
            match spec.parameters.get(name) {
                Some(v) => parameters.push(*v),
                None => return Err(format!("parameters: `{name}` is missing")),
            }
        }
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
        let declared = crate::plant::Declared::new(spec)?;
        Ok(NativePlant {
            rhs,
            states: declared.states,
            inputs: declared.inputs,
            outputs: declared.outputs,
            disturbances: declared.disturbances,
            output_index: spec.outputs.clone(),
            input_matrix: spec.input_matrix.clone(),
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
        self.states
    }
    fn inputs(&self) -> &'static [SignalInfo] {
        self.inputs
    }
    fn outputs(&self) -> &'static [SignalInfo] {
        self.outputs
    }
    fn disturbances(&self) -> &'static [SignalInfo] {
        self.disturbances
    }
    fn rhs(&self, t: f64, x: &[f64], u: &[f64], w: &[f64], dx: &mut [f64]) {
        self.call(t, x, u, w, dx);
    }
    fn output(&self, _t: f64, x: &[f64], _u: &[f64], y: &mut [f64]) {
        for (y, i) in y.iter_mut().zip(&self.output_index) {
            *y = x[*i];
        }
    }
    fn input_matrix(&self, _y: &[f64], b: &mut [f64]) -> bool {
        match &self.input_matrix {
            Some(m) => {
                b.copy_from_slice(m);
                true
            }
            None => false,
        }
    }
    /// The measured states' rates with the disturbances at zero.
    fn output_rate(&self, t: f64, x: &[f64], u: &[f64], dy: &mut [f64]) {
        let w = [0.0; STACK_STATES];
        let w_heap;
        let w = if self.disturbances.len() <= STACK_STATES {
            &w[..self.disturbances.len()]
        } else {
            w_heap = vec![0.0; self.disturbances.len()];
            &w_heap[..]
        };
        let mut dx = [0.0; STACK_STATES];
        let mut dx_heap;
        let dx = if x.len() <= STACK_STATES {
            &mut dx[..x.len()]
        } else {
            dx_heap = vec![0.0; x.len()];
            &mut dx_heap[..]
        };
        self.call(t, x, u, w, dx);
        for (d, i) in dy.iter_mut().zip(&self.output_index) {
            *d = dx[*i];
        }
    }
}
