//! Time functions from the TOML of a scenario's `[[reference]]` or `[[disturbance]]` table
//! (`kind = "sine"`, `"sum"`, `"chirp"`, ...), evaluated as the loop evaluates them: a test
//! bench in C drives its plant with the scenario's own disturbance, bit for bit.

use std::ffi::c_char;

use slidemode_sim::engine::signal::Signal;

use crate::error::{guard, slidemode_error, Failure};
use crate::law::utf8;

/// A time function (opaque).
pub struct slidemode_signal {
    signal: Signal,
}

/// The signal of a `[[reference]]`/`[[disturbance]]` table; NULL on failure (`err` names the
/// key). A stateful one (the third-order filter) is refused.
///
/// # Safety
/// `toml` is a NUL-terminated string; `err` is NULL or valid.
#[no_mangle]
pub unsafe extern "C" fn slidemode_signal_new(
    toml: *const c_char,
    err: *mut slidemode_error,
) -> *mut slidemode_signal {
    guard(err, std::ptr::null_mut(), || {
        // SAFETY: the caller's contract.
        let text = unsafe { utf8(toml, "toml") }?;
        slidemode_sim::input::check_size(text, "the signal's TOML").map_err(Failure::refused)?;
        let signal = slidemode_sim::standalone::signal_from_toml(text)?;
        Ok(Box::into_raw(Box::new(slidemode_signal { signal })))
    })
}

/// Its value at `t` \[s\] (NaN for a NULL signal).
///
/// # Safety
/// `s` is NULL or a live signal.
#[no_mangle]
pub unsafe extern "C" fn slidemode_signal_value(s: *const slidemode_signal, t: f64) -> f64 {
    guard(std::ptr::null_mut(), f64::NAN, || {
        if s.is_null() {
            return Err(Failure::argument("`signal` is NULL"));
        }
        // SAFETY: the caller's contract.
        Ok(unsafe { &*s }.signal.value(t))
    })
}

/// Frees it (NULL is allowed).
///
/// # Safety
/// `s` is NULL or a live signal, not used afterwards.
#[no_mangle]
pub unsafe extern "C" fn slidemode_signal_free(s: *mut slidemode_signal) {
    guard(std::ptr::null_mut(), (), || {
        if !s.is_null() {
            // SAFETY: made by `slidemode_signal_new`.
            drop(unsafe { Box::from_raw(s) });
        }
        Ok(())
    })
}
