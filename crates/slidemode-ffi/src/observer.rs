//! Observers from a plain struct: the super-twisting observer (B1, on the viscous model
//! `ẍ = −d ẋ + b u + w`), the linear extended-state observer (B2), the practical finite-time
//! observer (B3), the nonlinear disturbance observer (O1, on the same viscous model) and the
//! high-gain observer (O2, Tustin), each at its `sample_time`. A scenario's observer tables read
//! the plant's model from the scenario, so here the model's numbers are fields.
//!
//! Inputs: B1 and O2 `(measured position, applied input u)`; O1 `(measured velocity, applied
//! input u)`; B2 and B3 `(measured, known part of its derivative)`. Outputs: the block's
//! diagnostics in order, as the simulator records them.

use slidemode_core::diagnostics::{Diagnostics, Field};
use slidemode_core::discretization::Discretization;
use slidemode_core::observers::{
    DisturbanceEstimator, DisturbanceEstimatorParams, DisturbanceObserverInput,
    ExtendedStateObserver, ExtendedStateObserverParams, HighGainObserver, HighGainObserverParams,
    ObserverInput, PracticalFiniteTimeObserver, PracticalFiniteTimeObserverParams,
    SuperTwistingObserver, SuperTwistingObserverParams, ViscousModel,
};
use slidemode_core::DiscreteBlock;

use crate::error::{guard, slidemode_error, Failure};

/// B1, the super-twisting observer.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct slidemode_super_twisting_observer_params {
    pub a1: f64,
    pub a2: f64,
    /// The model's viscous damping `d` \[1/s\].
    pub damping: f64,
    /// The model's input gain `b`.
    pub input_gain: f64,
    /// Period \[s\].
    pub sample_time: f64,
    /// `(x̂1, x̂2)` at the start.
    pub initial_state: [f64; 2],
    /// Not 0: `x̂1` takes the first measurement before the first step (`start = "first_sample"`).
    pub first_sample: i32,
}

/// B2, the linear extended-state observer of bandwidth `ω0`.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct slidemode_extended_state_observer_params {
    /// `ω0` \[rad/s\].
    pub bandwidth: f64,
    /// Period \[s\].
    pub sample_time: f64,
    pub initial_state: [f64; 2],
}

/// B3, the practical finite-time observer.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct slidemode_practical_finite_time_observer_params {
    pub kf1: f64,
    pub kf2: f64,
    pub r: f64,
    pub omega1: f64,
    pub omega2: f64,
    /// Period \[s\].
    pub sample_time: f64,
    pub initial_state: [f64; 2],
}

/// O1, the nonlinear disturbance observer on the viscous model `ẍ = −d ẋ + b u + w`.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct slidemode_disturbance_observer_params {
    /// `l` \[1/s\].
    pub bandwidth: f64,
    /// The model's damping `d` \[1/s\].
    pub damping: f64,
    /// The model's input gain `b`.
    pub input_gain: f64,
    /// Period \[s\].
    pub sample_time: f64,
    /// `d̂(0)`.
    pub initial_state: f64,
}

/// O2, the high-gain observer (Tustin), with the peaking remedy `M sat(x̂2/M)`.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct slidemode_high_gain_observer_params {
    /// `ε` \[s\].
    pub epsilon: f64,
    /// `(α1, α2)`, `s² + α1 s + α2` Hurwitz (e.g. 2, 1).
    pub alpha: [f64; 2],
    /// The model's input gain `b` (0: no model).
    pub input_gain: f64,
    /// `M` (`INFINITY`: no saturation).
    pub estimate_limit: f64,
    /// Period \[s\].
    pub sample_time: f64,
    pub initial_state: [f64; 2],
}

enum Block {
    Disturbance {
        block: DisturbanceEstimator<f64, ViscousModel<f64>>,
        samples: u64,
        h: f64,
    },
    HighGain {
        block: HighGainObserver<f64>,
        samples: u64,
        h: f64,
    },
    SuperTwisting {
        block: SuperTwistingObserver<f64, ViscousModel<f64>>,
        first_sample: bool,
        samples: u64,
        h: f64,
    },
    ExtendedState(ExtendedStateObserver<f64>),
    PracticalFiniteTime(PracticalFiniteTimeObserver<f64>),
}

/// An observer (opaque).
pub struct slidemode_observer {
    block: Block,
    fields: &'static [Field],
}

impl slidemode_observer {
    fn step(&mut self, a: f64, b: f64, out: &mut [f64]) {
        match &mut self.block {
            Block::SuperTwisting {
                block,
                first_sample,
                samples,
                h,
            } => {
                if *samples == 0 && *first_sample {
                    let mut st = block.state();
                    st.x1_hat = a;
                    block.set_state(st);
                }
                let o = block.step(ObserverInput {
                    time: *samples as f64 * *h,
                    measured: a,
                    input: b,
                });
                *samples += 1;
                o.write(out);
            }
            Block::Disturbance { block, samples, h } => {
                let o = block.step(ObserverInput {
                    time: *samples as f64 * *h,
                    measured: a,
                    input: b,
                });
                *samples += 1;
                o.write(out);
            }
            Block::HighGain { block, samples, h } => {
                let o = block.step(ObserverInput {
                    time: *samples as f64 * *h,
                    measured: a,
                    input: b,
                });
                *samples += 1;
                o.write(out);
            }
            Block::ExtendedState(block) => block
                .step(DisturbanceObserverInput {
                    measured: a,
                    known: b,
                })
                .write(out),
            Block::PracticalFiniteTime(block) => block
                .step(DisturbanceObserverInput {
                    measured: a,
                    known: b,
                })
                .write(out),
        }
    }

    fn reset(&mut self) {
        match &mut self.block {
            Block::SuperTwisting { block, samples, .. } => {
                block.reset();
                *samples = 0;
            }
            Block::Disturbance { block, samples, .. } => {
                block.reset();
                *samples = 0;
            }
            Block::HighGain { block, samples, .. } => {
                block.reset();
                *samples = 0;
            }
            Block::ExtendedState(block) => block.reset(),
            Block::PracticalFiniteTime(block) => block.reset(),
        }
    }
}

fn finite(name: &str, v: f64) -> Result<f64, Failure> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(Failure::refused(format!(
            "`{name}`: must be finite, got {v}"
        )))
    }
}

fn boxed(block: Block) -> *mut slidemode_observer {
    let fields = match &block {
        Block::SuperTwisting { .. } => {
            <SuperTwistingObserver<f64, ViscousModel<f64>> as DiscreteBlock<f64>>::Output::FIELDS
        }
        Block::Disturbance { .. } => {
            <DisturbanceEstimator<f64, ViscousModel<f64>> as DiscreteBlock<f64>>::Output::FIELDS
        }
        Block::HighGain { .. } => <HighGainObserver<f64> as DiscreteBlock<f64>>::Output::FIELDS,
        Block::ExtendedState(_) => {
            <ExtendedStateObserver<f64> as DiscreteBlock<f64>>::Output::FIELDS
        }
        Block::PracticalFiniteTime(_) => {
            <PracticalFiniteTimeObserver<f64> as DiscreteBlock<f64>>::Output::FIELDS
        }
    };
    Box::into_raw(Box::new(slidemode_observer { block, fields }))
}

/// # Safety
/// `params` is NULL or valid.
unsafe fn read<'a, P>(params: *const P) -> Result<&'a P, Failure> {
    if params.is_null() {
        return Err(Failure::argument("`params` is NULL"));
    }
    // SAFETY: the caller's contract.
    Ok(unsafe { &*params })
}

/// The super-twisting observer (B1); NULL on failure. Free it with `slidemode_observer_free`.
///
/// # Safety
/// `params` and `err` are NULL or valid.
#[no_mangle]
pub unsafe extern "C" fn slidemode_observer_from_super_twisting(
    params: *const slidemode_super_twisting_observer_params,
    err: *mut slidemode_error,
) -> *mut slidemode_observer {
    guard(err, std::ptr::null_mut(), || {
        // SAFETY: the caller's contract.
        let p = unsafe { read(params) }?;
        let block = SuperTwistingObserver::new(
            SuperTwistingObserverParams {
                a1: p.a1,
                a2: p.a2,
                sample_time: p.sample_time,
                discretization: Discretization::ExplicitEuler,
                initial_state: p.initial_state,
            },
            ViscousModel {
                damping: finite("damping", p.damping)?,
                input_gain: finite("input_gain", p.input_gain)?,
            },
        )?;
        Ok(boxed(Block::SuperTwisting {
            block,
            first_sample: p.first_sample != 0,
            samples: 0,
            h: p.sample_time,
        }))
    })
}

/// The linear extended-state observer (B2); NULL on failure.
///
/// # Safety
/// `params` and `err` are NULL or valid.
#[no_mangle]
pub unsafe extern "C" fn slidemode_observer_from_extended_state(
    params: *const slidemode_extended_state_observer_params,
    err: *mut slidemode_error,
) -> *mut slidemode_observer {
    guard(err, std::ptr::null_mut(), || {
        // SAFETY: the caller's contract.
        let p = unsafe { read(params) }?;
        Ok(boxed(Block::ExtendedState(ExtendedStateObserver::new(
            ExtendedStateObserverParams {
                bandwidth: p.bandwidth,
                sample_time: p.sample_time,
                initial_state: p.initial_state,
            },
        )?)))
    })
}

/// The practical finite-time observer (B3); NULL on failure.
///
/// # Safety
/// `params` and `err` are NULL or valid.
#[no_mangle]
pub unsafe extern "C" fn slidemode_observer_from_practical_finite_time(
    params: *const slidemode_practical_finite_time_observer_params,
    err: *mut slidemode_error,
) -> *mut slidemode_observer {
    guard(err, std::ptr::null_mut(), || {
        // SAFETY: the caller's contract.
        let p = unsafe { read(params) }?;
        Ok(boxed(Block::PracticalFiniteTime(
            PracticalFiniteTimeObserver::new(PracticalFiniteTimeObserverParams {
                kf1: p.kf1,
                kf2: p.kf2,
                r: p.r,
                omega1: p.omega1,
                omega2: p.omega2,
                sample_time: p.sample_time,
                initial_state: p.initial_state,
            })?,
        )))
    })
}

/// The nonlinear disturbance observer (O1); NULL on failure.
///
/// # Safety
/// `params` and `err` are NULL or valid.
#[no_mangle]
pub unsafe extern "C" fn slidemode_observer_from_disturbance(
    params: *const slidemode_disturbance_observer_params,
    err: *mut slidemode_error,
) -> *mut slidemode_observer {
    guard(err, std::ptr::null_mut(), || {
        // SAFETY: the caller's contract.
        let p = unsafe { read(params) }?;
        let block = DisturbanceEstimator::new(
            DisturbanceEstimatorParams {
                bandwidth: p.bandwidth,
                sample_time: p.sample_time,
                initial_state: p.initial_state,
            },
            ViscousModel {
                damping: finite("damping", p.damping)?,
                input_gain: finite("input_gain", p.input_gain)?,
            },
        )?;
        Ok(boxed(Block::Disturbance {
            block,
            samples: 0,
            h: p.sample_time,
        }))
    })
}

/// The high-gain observer (O2); NULL on failure.
///
/// # Safety
/// `params` and `err` are NULL or valid.
#[no_mangle]
pub unsafe extern "C" fn slidemode_observer_from_high_gain(
    params: *const slidemode_high_gain_observer_params,
    err: *mut slidemode_error,
) -> *mut slidemode_observer {
    guard(err, std::ptr::null_mut(), || {
        // SAFETY: the caller's contract.
        let p = unsafe { read(params) }?;
        let block = HighGainObserver::new(HighGainObserverParams {
            epsilon: p.epsilon,
            alpha: p.alpha,
            input_gain: p.input_gain,
            estimate_limit: p.estimate_limit,
            sample_time: p.sample_time,
            initial_state: p.initial_state,
        })?;
        Ok(boxed(Block::HighGain {
            block,
            samples: 0,
            h: p.sample_time,
        }))
    })
}

/// # Safety
/// `o` is NULL or a live observer.
unsafe fn live<'a>(o: *mut slidemode_observer) -> Result<&'a mut slidemode_observer, Failure> {
    if o.is_null() {
        return Err(Failure::argument("`observer` is NULL"));
    }
    // SAFETY: the caller's contract.
    Ok(unsafe { &mut *o })
}

/// One sample of its two inputs (see the module doc); writes its first `len` outputs into
/// `outputs`. Returns `SLIDEMODE_OK` or the error's code (non-finite inputs are refused with
/// the state unchanged; a non-finite output needs a reset).
///
/// # Safety
/// `o` is a live observer; `outputs` NULL or `len` writable values; `err` NULL or valid.
#[no_mangle]
pub unsafe extern "C" fn slidemode_observer_step(
    o: *mut slidemode_observer,
    first: f64,
    second: f64,
    outputs: *mut f64,
    len: usize,
    err: *mut slidemode_error,
) -> i32 {
    crate::error::code(err, || {
        // SAFETY: the caller's contract.
        let o = unsafe { live(o) }?;
        if !first.is_finite() || !second.is_finite() {
            return Err(Failure::non_finite(format!(
                "the inputs ({first}, {second}) are not finite; the observer's state is unchanged"
            )));
        }
        let n = o.fields.len();
        if len > n {
            return Err(Failure::argument(format!(
                "`len` = {len}: the observer has {n} outputs"
            )));
        }
        if outputs.is_null() && len > 0 {
            return Err(Failure::argument("`outputs` is NULL"));
        }
        let mut out = [0.0; 16];
        o.step(first, second, &mut out[..n]);
        if let Some(j) = out[..n].iter().position(|v| !v.is_finite()) {
            return Err(Failure::non_finite(format!(
                "output `{}` = {} is not finite after this sample; reset the observer",
                o.fields[j].name, out[j]
            )));
        }
        for (i, v) in out[..len].iter().enumerate() {
            // SAFETY: `len` writable values.
            unsafe { *outputs.add(i) = *v };
        }
        Ok(())
    })
}

/// The number of outputs.
///
/// # Safety
/// `o` is NULL (0) or a live observer.
#[no_mangle]
pub unsafe extern "C" fn slidemode_observer_output_count(o: *const slidemode_observer) -> usize {
    // SAFETY: the caller's contract.
    guard(std::ptr::null_mut(), 0, || {
        Ok(unsafe { live(o.cast_mut()) }?.fields.len())
    })
}

/// The name of output `index` (a static NUL-terminated string), NULL when out of range.
///
/// # Safety
/// `o` is NULL or a live observer.
#[no_mangle]
pub unsafe extern "C" fn slidemode_observer_output_name(
    o: *const slidemode_observer,
    index: usize,
) -> *const std::ffi::c_char {
    guard(std::ptr::null_mut(), std::ptr::null(), || {
        // SAFETY: the caller's contract.
        let o = unsafe { live(o.cast_mut()) }?;
        Ok(o.fields
            .get(index)
            .map_or(std::ptr::null(), |f| crate::names::c_name(f.name)))
    })
}

/// Back to its state at creation.
///
/// # Safety
/// `o` is NULL (nothing happens) or a live observer.
#[no_mangle]
pub unsafe extern "C" fn slidemode_observer_reset(o: *mut slidemode_observer) {
    guard(std::ptr::null_mut(), (), || {
        // SAFETY: the caller's contract.
        if let Ok(o) = unsafe { live(o) } {
            o.reset();
        }
        Ok(())
    })
}

/// Frees it (NULL is allowed).
///
/// # Safety
/// `o` is NULL or a live observer, not used afterwards.
#[no_mangle]
pub unsafe extern "C" fn slidemode_observer_free(o: *mut slidemode_observer) {
    guard(std::ptr::null_mut(), (), || {
        if !o.is_null() {
            // SAFETY: made by a `slidemode_observer_from_*`.
            drop(unsafe { Box::from_raw(o) });
        }
        Ok(())
    })
}
