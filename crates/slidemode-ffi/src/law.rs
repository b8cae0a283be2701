//! Controller laws: from the TOML of a scenario's `[controller.law]` table (every law a
//! scenario can name, heap-allocated), or from a small struct per common law (super-twisting,
//! twisting, PID, `smc` with a linear surface), either on the heap or in memory the caller
//! gives (`slidemode_law_init_*`: nothing is allocated, for firmware without a heap).
//!
//! One channel; inputs `error = y − r`, its rate, and the reference's rate and acceleration
//! (read by laws with an equivalent control); outputs `u` (`ν`, before any input gain) and the
//! law's diagnostics, readable by name after each step.

use std::ffi::{c_char, c_void, CStr};
use std::mem::{align_of, size_of};

use slidemode_core::controllers::smc::{Reaching, Smc, SmcParams, Surface};
use slidemode_core::controllers::{
    Pid, PidParams, ReferenceTrackingInput, SlidingSurface, SuperTwistingController,
    SuperTwistingControllerParams, TrackingInput, Twisting, TwistingParams,
};
use slidemode_core::diagnostics::{Diagnostics, Field};
use slidemode_core::discretization::Discretization;
use slidemode_core::DiscreteBlock;
use slidemode_sim::laws::LawStage;

use crate::error::{guard, slidemode_error, Failure};

/// The most outputs a law has (`u` and its diagnostics).
const MAX_FIELDS: usize = 16;

/// Bytes a caller's buffer for `slidemode_law_init_*` needs (at least `slidemode_law_size()`),
/// aligned to `SLIDEMODE_LAW_ALIGN`.
pub const SLIDEMODE_LAW_BYTES: usize = 768;
/// The alignment such a buffer needs.
pub const SLIDEMODE_LAW_ALIGN: usize = 16;

/// Explicit (forward) Euler, the papers' discretization.
pub const SLIDEMODE_EXPLICIT: i32 = 0;
/// Implicit (backward) Euler: no numerical chattering on the surface.
pub const SLIDEMODE_IMPLICIT: i32 = 1;

/// `smc` reaching law R1 `−ε sign σ` (`parameter` unused).
pub const SLIDEMODE_REACHING_CONSTANT_RATE: i32 = 0;
/// R2 `−ε sign σ − k σ` (`parameter` = `k` \[1/s\]).
pub const SLIDEMODE_REACHING_EXPONENTIAL: i32 = 1;
/// R3 `−k sig(σ)^a` (`gain` = `k`, `parameter` = `a` in (0, 1)).
pub const SLIDEMODE_REACHING_POWER_RATE: i32 = 2;
/// R4 `−ε sat(σ/φ)` (`parameter` = `φ`).
pub const SLIDEMODE_REACHING_SATURATION: i32 = 3;

/// One sample of a law's inputs.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct slidemode_law_input {
    /// `e = y − r`.
    pub error: f64,
    /// `ė`.
    pub error_rate: f64,
    /// `ṙ` (laws with an equivalent control).
    pub reference_rate: f64,
    /// `r̈` (laws with an equivalent control).
    pub reference_acceleration: f64,
}

/// The super-twisting law `ν = −k1 sig(σ)^½ + v`, `v⁺ = v − h k2 sign σ`, `σ = error_gain e +
/// rate_gain ė` (scenario kind `super_twisting`).
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct slidemode_super_twisting_params {
    pub k1: f64,
    pub k2: f64,
    pub error_gain: f64,
    pub rate_gain: f64,
    /// The integral's initial value.
    pub initial_integral: f64,
    /// `SLIDEMODE_EXPLICIT` or `SLIDEMODE_IMPLICIT`.
    pub discretization: i32,
    /// Period `h` \[s\].
    pub sample_time: f64,
}

/// The twisting law `ν = −(r1 sign e + r2 sign ė)` (scenario kind `twisting`).
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct slidemode_twisting_params {
    pub r1: f64,
    pub r2: f64,
    /// Period \[s\].
    pub sample_time: f64,
}

/// PID `ν = −(kp e + ki ∫e + kd ė)` (scenario kind `pid`).
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct slidemode_pid_params {
    pub kp: f64,
    pub ki: f64,
    pub kd: f64,
    /// `|ν|` limit with anti-windup when `has_output_limit` is not 0.
    pub output_limit: f64,
    pub has_output_limit: i32,
    /// Period \[s\].
    pub sample_time: f64,
}

/// `smc` on the linear surface `σ = ė + λ e` with a reaching law (`SLIDEMODE_REACHING_*`).
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct slidemode_smc_params {
    /// `λ` \[1/s\].
    pub lambda: f64,
    /// `SLIDEMODE_REACHING_*`.
    pub reaching: i32,
    /// `ε` (or `k` of the power rate).
    pub gain: f64,
    /// The reaching law's second parameter (see `SLIDEMODE_REACHING_*`).
    pub parameter: f64,
    /// Not 0: include the equivalent control `r̈ − λ ė`.
    pub equivalent_control: i32,
    /// `SLIDEMODE_EXPLICIT` or `SLIDEMODE_IMPLICIT`.
    pub discretization: i32,
    /// Period `h` \[s\].
    pub sample_time: f64,
}

/// The law behind a handle.
enum Block {
    /// From TOML: any law a scenario names (and its state at creation, for `reset`).
    Stage {
        stage: Box<dyn LawStage>,
        fresh: Box<dyn LawStage>,
    },
    SuperTwisting(SuperTwistingController<f64>),
    Twisting(Twisting<f64>),
    Pid(Pid<f64>),
    Smc(Smc<f64>),
}

/// A controller law (opaque).
pub struct slidemode_law {
    block: Block,
    fields: &'static [Field],
    outputs: [f64; MAX_FIELDS],
    /// Made by `slidemode_law_new`/`slidemode_law_from_*` (freed by `free`), not in the
    /// caller's memory.
    owned: bool,
}

const _: () = assert!(size_of::<slidemode_law>() <= SLIDEMODE_LAW_BYTES);
const _: () = assert!(align_of::<slidemode_law>() <= SLIDEMODE_LAW_ALIGN);

fn discretization(code: i32) -> Result<Discretization, Failure> {
    match code {
        SLIDEMODE_EXPLICIT => Ok(Discretization::ExplicitEuler),
        SLIDEMODE_IMPLICIT => Ok(Discretization::ImplicitEuler),
        other => Err(Failure::refused(format!(
            "`discretization`: {other}; valid: SLIDEMODE_EXPLICIT (0), SLIDEMODE_IMPLICIT (1)"
        ))),
    }
}

impl slidemode_law {
    fn new(block: Block, owned: bool) -> Result<slidemode_law, Failure> {
        let fields = match &block {
            Block::Stage { stage, .. } => stage.fields(),
            Block::SuperTwisting(_) => {
                <SuperTwistingController<f64> as DiscreteBlock<f64>>::Output::FIELDS
            }
            Block::Twisting(_) => <Twisting<f64> as DiscreteBlock<f64>>::Output::FIELDS,
            Block::Pid(_) => <Pid<f64> as DiscreteBlock<f64>>::Output::FIELDS,
            Block::Smc(_) => <Smc<f64> as DiscreteBlock<f64>>::Output::FIELDS,
        };
        if fields.len() > MAX_FIELDS {
            return Err(Failure::refused(format!(
                "the law has {} outputs; the C ABI holds at most {MAX_FIELDS}",
                fields.len()
            )));
        }
        Ok(slidemode_law {
            block,
            fields,
            outputs: [0.0; MAX_FIELDS],
            owned,
        })
    }

    fn step(&mut self, i: &slidemode_law_input) -> Result<f64, Failure> {
        for (name, v) in [
            ("error", i.error),
            ("error_rate", i.error_rate),
            ("reference_rate", i.reference_rate),
            ("reference_acceleration", i.reference_acceleration),
        ] {
            if !v.is_finite() {
                return Err(Failure::non_finite(format!(
                    "input `{name}` = {v} is not finite; the law's state is unchanged"
                )));
            }
        }
        let n = self.fields.len();
        let out = &mut self.outputs[..n];
        let tracking = TrackingInput {
            error: i.error,
            error_rate: i.error_rate,
        };
        match &mut self.block {
            Block::Stage { stage, .. } => {
                let r = [
                    0.0,
                    i.reference_rate,
                    i.reference_acceleration,
                    0.0,
                    0.0,
                    0.0,
                ];
                stage.step(&[i.error], &[i.error_rate], &[0.0], &[r], out);
            }
            Block::SuperTwisting(b) => b.step(tracking).write(out),
            Block::Twisting(b) => b.step(tracking).write(out),
            Block::Pid(b) => b.step(tracking).write(out),
            Block::Smc(b) => b
                .step(ReferenceTrackingInput {
                    error: i.error,
                    error_rate: i.error_rate,
                    reference_rate: i.reference_rate,
                    reference_acceleration: i.reference_acceleration,
                })
                .write(out),
        }
        if let Some(j) = out.iter().position(|v| !v.is_finite()) {
            return Err(Failure::non_finite(format!(
                "output `{}` = {} is not finite after this sample; reset the law before reusing it",
                self.fields[j].name, out[j]
            )));
        }
        Ok(out[0])
    }

    fn reset(&mut self) {
        match &mut self.block {
            Block::Stage { stage, fresh } => *stage = fresh.clone(),
            Block::SuperTwisting(b) => b.reset(),
            Block::Twisting(b) => b.reset(),
            Block::Pid(b) => b.reset(),
            Block::Smc(b) => b.reset(),
        }
        self.outputs = [0.0; MAX_FIELDS];
    }
}

/// `text` as UTF-8, or why not.
///
/// # Safety
/// `text` is NULL or a NUL-terminated string.
pub(crate) unsafe fn utf8<'a>(text: *const c_char, what: &str) -> Result<&'a str, Failure> {
    if text.is_null() {
        return Err(Failure::argument(format!("`{what}` is NULL")));
    }
    // SAFETY: the caller's contract.
    unsafe { CStr::from_ptr(text) }
        .to_str()
        .map_err(|e| Failure::argument(format!("`{what}` is not UTF-8 ({e})")))
}

fn boxed(law: Result<slidemode_law, Failure>) -> Result<*mut slidemode_law, Failure> {
    Ok(Box::into_raw(Box::new(law?)))
}

/// Writes `law` into the caller's `buf` of `len` bytes.
fn placed(
    buf: *mut c_void,
    len: usize,
    law: impl FnOnce() -> Result<slidemode_law, Failure>,
) -> Result<*mut slidemode_law, Failure> {
    if buf.is_null() {
        return Err(Failure::argument("`buf` is NULL"));
    }
    if len < size_of::<slidemode_law>() {
        return Err(Failure::argument(format!(
            "`len`: {len} bytes; a law needs {} (slidemode_law_size())",
            size_of::<slidemode_law>()
        )));
    }
    if (buf as usize) % align_of::<slidemode_law>() != 0 {
        return Err(Failure::argument(format!(
            "`buf` is not aligned to {} bytes (SLIDEMODE_LAW_ALIGN)",
            align_of::<slidemode_law>()
        )));
    }
    let law = law()?;
    let p = buf.cast::<slidemode_law>();
    // SAFETY: checked non-null, large enough and aligned; the caller owns the memory.
    unsafe { p.write(law) };
    Ok(p)
}

/// The law of a scenario's `[controller.law]` table (`kind = "super_twisting"`, its keys; a
/// plain number where a key takes a per-channel list), sampled every `sample_time` seconds.
/// NULL on failure (`err` says why, naming the key). Free it with `slidemode_law_free`.
///
/// # Safety
/// `toml` is a NUL-terminated string; `err` is NULL or valid.
#[no_mangle]
pub unsafe extern "C" fn slidemode_law_new(
    toml: *const c_char,
    sample_time: f64,
    err: *mut slidemode_error,
) -> *mut slidemode_law {
    guard(err, std::ptr::null_mut(), || {
        // SAFETY: the caller's contract.
        let text = unsafe { utf8(toml, "toml") }?;
        slidemode_sim::input::check_size(text, "the law's TOML").map_err(Failure::refused)?;
        let stage = slidemode_sim::laws::single_channel(text, sample_time)?;
        boxed(slidemode_law::new(
            Block::Stage {
                fresh: stage.clone(),
                stage,
            },
            true,
        ))
    })
}

fn super_twisting(p: &slidemode_super_twisting_params) -> Result<Block, Failure> {
    Ok(Block::SuperTwisting(SuperTwistingController::new(
        SuperTwistingControllerParams {
            k1: p.k1,
            k2: p.k2,
            surface: SlidingSurface {
                error_gain: p.error_gain,
                rate_gain: p.rate_gain,
            },
            sample_time: p.sample_time,
            discretization: discretization(p.discretization)?,
            initial_integral: p.initial_integral,
        },
    )?))
}

fn twisting(p: &slidemode_twisting_params) -> Result<Block, Failure> {
    Ok(Block::Twisting(Twisting::new(TwistingParams {
        r1: p.r1,
        r2: p.r2,
        sample_time: p.sample_time,
    })?))
}

fn pid(p: &slidemode_pid_params) -> Result<Block, Failure> {
    Ok(Block::Pid(Pid::new(PidParams {
        kp: p.kp,
        ki: p.ki,
        kd: p.kd,
        output_limit: (p.has_output_limit != 0).then_some(p.output_limit),
        sample_time: p.sample_time,
    })?))
}

fn smc(p: &slidemode_smc_params) -> Result<Block, Failure> {
    let reaching = match p.reaching {
        SLIDEMODE_REACHING_CONSTANT_RATE => Reaching::ConstantRate { gain: p.gain },
        SLIDEMODE_REACHING_EXPONENTIAL => Reaching::Exponential {
            gain: p.gain,
            rate: p.parameter,
        },
        SLIDEMODE_REACHING_POWER_RATE => Reaching::PowerRate {
            gain: p.gain,
            exponent: p.parameter,
        },
        SLIDEMODE_REACHING_SATURATION => Reaching::Saturation {
            gain: p.gain,
            width: p.parameter,
        },
        other => {
            return Err(Failure::refused(format!(
            "`reaching`: {other}; valid: SLIDEMODE_REACHING_CONSTANT_RATE (0), _EXPONENTIAL (1), \
                 _POWER_RATE (2), _SATURATION (3)"
        )))
        }
    };
    Ok(Block::Smc(Smc::new(SmcParams {
        surface: Surface::Linear { lambda: p.lambda },
        reaching,
        equivalent_control: p.equivalent_control != 0,
        sample_time: p.sample_time,
        discretization: discretization(p.discretization)?,
    })?))
}

/// `*params` or the error of a NULL pointer.
///
/// # Safety
/// `params` is NULL or valid.
unsafe fn read<'a, P>(params: *const P) -> Result<&'a P, Failure> {
    if params.is_null() {
        return Err(Failure::argument("`params` is NULL"));
    }
    // SAFETY: the caller's contract.
    Ok(unsafe { &*params })
}

/// A law from its parameters on the heap.
///
/// # Safety
/// `params` is NULL or valid.
unsafe fn from_params<P>(
    params: *const P,
    make: fn(&P) -> Result<Block, Failure>,
) -> Result<*mut slidemode_law, Failure> {
    // SAFETY: the caller's contract.
    let p = unsafe { read(params) }?;
    boxed(slidemode_law::new(make(p)?, true))
}

/// A law from its parameters in the caller's memory.
///
/// # Safety
/// `params` is NULL or valid; `buf` NULL or `len` writable bytes.
unsafe fn in_place<P>(
    buf: *mut c_void,
    len: usize,
    params: *const P,
    make: fn(&P) -> Result<Block, Failure>,
) -> Result<*mut slidemode_law, Failure> {
    // SAFETY: the caller's contract.
    let p = unsafe { read(params) }?;
    placed(buf, len, || slidemode_law::new(make(p)?, false))
}

// Written out one by one: cbindgen does not expand macros.

/// The super-twisting law from its parameters, on the heap (free it with `slidemode_law_free`);
/// NULL on failure.
///
/// # Safety
/// `params` and `err` are NULL or valid.
#[no_mangle]
pub unsafe extern "C" fn slidemode_law_from_super_twisting(
    params: *const slidemode_super_twisting_params,
    err: *mut slidemode_error,
) -> *mut slidemode_law {
    // SAFETY: the caller's contract.
    guard(err, std::ptr::null_mut(), || unsafe {
        from_params(params, super_twisting)
    })
}

/// The super-twisting law in the caller's `buf` of `len` bytes (at least `slidemode_law_size()`,
/// aligned to `SLIDEMODE_LAW_ALIGN`): nothing is allocated, now or later. Returns `buf` as the
/// law, or NULL on failure; `slidemode_law_free` ends it (the memory stays the caller's).
///
/// # Safety
/// `buf` is NULL or `len` writable bytes the law uses until it is freed; `params` and `err`
/// are NULL or valid.
#[no_mangle]
pub unsafe extern "C" fn slidemode_law_init_super_twisting(
    buf: *mut c_void,
    len: usize,
    params: *const slidemode_super_twisting_params,
    err: *mut slidemode_error,
) -> *mut slidemode_law {
    // SAFETY: the caller's contract.
    guard(err, std::ptr::null_mut(), || unsafe {
        in_place(buf, len, params, super_twisting)
    })
}

/// The twisting law from its parameters, on the heap (free it with `slidemode_law_free`);
/// NULL on failure.
///
/// # Safety
/// `params` and `err` are NULL or valid.
#[no_mangle]
pub unsafe extern "C" fn slidemode_law_from_twisting(
    params: *const slidemode_twisting_params,
    err: *mut slidemode_error,
) -> *mut slidemode_law {
    // SAFETY: the caller's contract.
    guard(err, std::ptr::null_mut(), || unsafe {
        from_params(params, twisting)
    })
}

/// The twisting law in the caller's `buf` of `len` bytes (at least `slidemode_law_size()`,
/// aligned to `SLIDEMODE_LAW_ALIGN`): nothing is allocated, now or later. Returns `buf` as the
/// law, or NULL on failure; `slidemode_law_free` ends it (the memory stays the caller's).
///
/// # Safety
/// `buf` is NULL or `len` writable bytes the law uses until it is freed; `params` and `err`
/// are NULL or valid.
#[no_mangle]
pub unsafe extern "C" fn slidemode_law_init_twisting(
    buf: *mut c_void,
    len: usize,
    params: *const slidemode_twisting_params,
    err: *mut slidemode_error,
) -> *mut slidemode_law {
    // SAFETY: the caller's contract.
    guard(err, std::ptr::null_mut(), || unsafe {
        in_place(buf, len, params, twisting)
    })
}

/// The PID law from its parameters, on the heap (free it with `slidemode_law_free`);
/// NULL on failure.
///
/// # Safety
/// `params` and `err` are NULL or valid.
#[no_mangle]
pub unsafe extern "C" fn slidemode_law_from_pid(
    params: *const slidemode_pid_params,
    err: *mut slidemode_error,
) -> *mut slidemode_law {
    // SAFETY: the caller's contract.
    guard(err, std::ptr::null_mut(), || unsafe {
        from_params(params, pid)
    })
}

/// The PID law in the caller's `buf` of `len` bytes (at least `slidemode_law_size()`,
/// aligned to `SLIDEMODE_LAW_ALIGN`): nothing is allocated, now or later. Returns `buf` as the
/// law, or NULL on failure; `slidemode_law_free` ends it (the memory stays the caller's).
///
/// # Safety
/// `buf` is NULL or `len` writable bytes the law uses until it is freed; `params` and `err`
/// are NULL or valid.
#[no_mangle]
pub unsafe extern "C" fn slidemode_law_init_pid(
    buf: *mut c_void,
    len: usize,
    params: *const slidemode_pid_params,
    err: *mut slidemode_error,
) -> *mut slidemode_law {
    // SAFETY: the caller's contract.
    guard(err, std::ptr::null_mut(), || unsafe {
        in_place(buf, len, params, pid)
    })
}

/// The `smc` (linear surface) law from its parameters, on the heap (free it with `slidemode_law_free`);
/// NULL on failure.
///
/// # Safety
/// `params` and `err` are NULL or valid.
#[no_mangle]
pub unsafe extern "C" fn slidemode_law_from_smc(
    params: *const slidemode_smc_params,
    err: *mut slidemode_error,
) -> *mut slidemode_law {
    // SAFETY: the caller's contract.
    guard(err, std::ptr::null_mut(), || unsafe {
        from_params(params, smc)
    })
}

/// The `smc` (linear surface) law in the caller's `buf` of `len` bytes (at least `slidemode_law_size()`,
/// aligned to `SLIDEMODE_LAW_ALIGN`): nothing is allocated, now or later. Returns `buf` as the
/// law, or NULL on failure; `slidemode_law_free` ends it (the memory stays the caller's).
///
/// # Safety
/// `buf` is NULL or `len` writable bytes the law uses until it is freed; `params` and `err`
/// are NULL or valid.
#[no_mangle]
pub unsafe extern "C" fn slidemode_law_init_smc(
    buf: *mut c_void,
    len: usize,
    params: *const slidemode_smc_params,
    err: *mut slidemode_error,
) -> *mut slidemode_law {
    // SAFETY: the caller's contract.
    guard(err, std::ptr::null_mut(), || unsafe {
        in_place(buf, len, params, smc)
    })
}

/// Bytes of a law made in caller memory (at most `SLIDEMODE_LAW_BYTES`).
#[no_mangle]
pub extern "C" fn slidemode_law_size() -> usize {
    size_of::<slidemode_law>()
}

/// `*law` or the error of a NULL handle.
///
/// # Safety
/// `law` is NULL or a live law.
unsafe fn live<'a>(law: *mut slidemode_law) -> Result<&'a mut slidemode_law, Failure> {
    if law.is_null() {
        return Err(Failure::argument("`law` is NULL"));
    }
    // SAFETY: the caller's contract.
    Ok(unsafe { &mut *law })
}

/// One sample: writes `ν` into `*u` (when not NULL) and keeps every output for
/// `slidemode_law_output`. Returns `SLIDEMODE_OK` or the error's code: a non-finite input is
/// refused with the state unchanged; a non-finite output needs a reset.
///
/// # Safety
/// `law` is a live law; `input`, `u` and `err` are NULL or valid.
#[no_mangle]
pub unsafe extern "C" fn slidemode_law_step(
    law: *mut slidemode_law,
    input: *const slidemode_law_input,
    u: *mut f64,
    err: *mut slidemode_error,
) -> i32 {
    crate::error::code(err, || {
        // SAFETY: the caller's contract.
        let law = unsafe { live(law) }?;
        let input = unsafe { read(input) }?;
        let nu = law.step(input)?;
        if !u.is_null() {
            unsafe { *u = nu };
        }
        Ok(())
    })
}

/// Back to the state at creation.
///
/// # Safety
/// `law` is NULL (nothing happens) or a live law.
#[no_mangle]
pub unsafe extern "C" fn slidemode_law_reset(law: *mut slidemode_law) {
    guard(std::ptr::null_mut(), (), || {
        // SAFETY: the caller's contract.
        if let Ok(law) = unsafe { live(law) } {
            law.reset();
        }
        Ok(())
    })
}

/// Ends a law: frees one made on the heap, drops one in caller memory (the memory stays the
/// caller's). NULL is allowed.
///
/// # Safety
/// `law` is NULL or a live law, not used afterwards.
#[no_mangle]
pub unsafe extern "C" fn slidemode_law_free(law: *mut slidemode_law) {
    guard(std::ptr::null_mut(), (), || {
        if law.is_null() {
            return Ok(());
        }
        // SAFETY: the caller's contract: `owned` says which allocation it is.
        unsafe {
            if (*law).owned {
                drop(Box::from_raw(law));
            } else {
                std::ptr::drop_in_place(law);
            }
        }
        Ok(())
    })
}

/// The number of outputs (`u` first, then the diagnostics).
///
/// # Safety
/// `law` is NULL (0) or a live law.
#[no_mangle]
pub unsafe extern "C" fn slidemode_law_output_count(law: *const slidemode_law) -> usize {
    // SAFETY: the caller's contract.
    guard(std::ptr::null_mut(), 0, || {
        Ok(unsafe { live(law.cast_mut()) }?.fields.len())
    })
}

/// The name of output `index` (a static NUL-terminated string), NULL when out of range.
///
/// # Safety
/// `law` is NULL or a live law.
#[no_mangle]
pub unsafe extern "C" fn slidemode_law_output_name(
    law: *const slidemode_law,
    index: usize,
) -> *const c_char {
    guard(std::ptr::null_mut(), std::ptr::null(), || {
        // SAFETY: the caller's contract.
        let law = unsafe { live(law.cast_mut()) }?;
        Ok(law
            .fields
            .get(index)
            .map_or(std::ptr::null(), |f| crate::names::c_name(f.name)))
    })
}

/// The output `name` of the last step (`u`, `sliding_variable`, ...) into `*value`.
///
/// # Safety
/// `law` is a live law; `name` a NUL-terminated string; `value` and `err` NULL or valid.
#[no_mangle]
pub unsafe extern "C" fn slidemode_law_output(
    law: *const slidemode_law,
    name: *const c_char,
    value: *mut f64,
    err: *mut slidemode_error,
) -> i32 {
    crate::error::code(err, || {
        // SAFETY: the caller's contract.
        let law = unsafe { live(law.cast_mut()) }?;
        let name = unsafe { utf8(name, "name") }?;
        let Some(j) = law.fields.iter().position(|f| f.name == name) else {
            let valid: Vec<&str> = law.fields.iter().map(|f| f.name).collect();
            return Err(Failure::argument(format!(
                "no output `{name}`; valid: {}",
                valid.join(", ")
            )));
        };
        if !value.is_null() {
            unsafe { *value = law.outputs[j] };
        }
        Ok(())
    })
}
