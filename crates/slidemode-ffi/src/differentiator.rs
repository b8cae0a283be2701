//! Differentiators from the TOML of a scenario's `[derivative]` table, sampled at its
//! `sample_time`: `backward_difference`, `filtered_derivative` (Tustin), `super_twisting`,
//! `levant` (order ≤ 5, explicit, implicit or Taylor-augmented). The observers read the plant's
//! model and input, so they have no form alone.

use std::ffi::c_char;

use slidemode_sim::standalone::SampledDifferentiator;

use crate::error::{guard, slidemode_error, Failure};
use crate::law::utf8;

/// A differentiator (opaque).
pub struct slidemode_differentiator {
    block: SampledDifferentiator,
}

/// The differentiator of a `[derivative]` table (`kind = "levant"`, `order = 2`,
/// `lipschitz = 5.0`, `sample_time = 1e-3`, ...); NULL on failure (`err` names the key).
///
/// # Safety
/// `toml` is a NUL-terminated string; `err` is NULL or valid.
#[no_mangle]
pub unsafe extern "C" fn slidemode_differentiator_new(
    toml: *const c_char,
    err: *mut slidemode_error,
) -> *mut slidemode_differentiator {
    guard(err, std::ptr::null_mut(), || {
        // SAFETY: the caller's contract.
        let text = unsafe { utf8(toml, "toml") }?;
        slidemode_sim::input::check_size(text, "the differentiator's TOML")
            .map_err(Failure::refused)?;
        let block = SampledDifferentiator::from_toml(text)?;
        Ok(Box::into_raw(Box::new(slidemode_differentiator { block })))
    })
}

/// # Safety
/// `d` is NULL or a live differentiator.
unsafe fn live<'a>(
    d: *mut slidemode_differentiator,
) -> Result<&'a mut slidemode_differentiator, Failure> {
    if d.is_null() {
        return Err(Failure::argument("`differentiator` is NULL"));
    }
    // SAFETY: the caller's contract.
    Ok(unsafe { &mut *d })
}

/// The highest derivative order it estimates (`z_0 … z_order`).
///
/// # Safety
/// `d` is NULL (0) or a live differentiator.
#[no_mangle]
pub unsafe extern "C" fn slidemode_differentiator_order(
    d: *const slidemode_differentiator,
) -> usize {
    guard(std::ptr::null_mut(), 0, || {
        // SAFETY: the caller's contract.
        let d = unsafe { live(d.cast_mut()) }?;
        Ok(d.block
            .estimates()
            .iter()
            .map(|(o, _)| *o)
            .max()
            .unwrap_or(0))
    })
}

/// One sample of the signal; writes the estimates of orders `0..len` into `estimates[order]`
/// (an order the block does not estimate, e.g. 0 of a backward difference, is the sample
/// itself). Returns `SLIDEMODE_OK` or the error's code: a non-finite sample is refused with the
/// state unchanged, a non-finite estimate needs a reset.
///
/// # Safety
/// `d` is a live differentiator; `estimates` NULL or `len` writable values; `err` NULL or valid.
#[no_mangle]
pub unsafe extern "C" fn slidemode_differentiator_step(
    d: *mut slidemode_differentiator,
    sample: f64,
    estimates: *mut f64,
    len: usize,
    err: *mut slidemode_error,
) -> i32 {
    crate::error::code(err, || {
        // SAFETY: the caller's contract.
        let d = unsafe { live(d) }?;
        if !sample.is_finite() {
            return Err(Failure::non_finite(format!(
                "the sample {sample} is not finite; the differentiator's state is unchanged"
            )));
        }
        if estimates.is_null() && len > 0 {
            return Err(Failure::argument("`estimates` is NULL"));
        }
        let fields = d.block.fields();
        let map: Vec<(usize, usize)> = d.block.estimates().to_vec();
        let out = d.block.step(sample);
        if let Some(j) = out.iter().position(|v| !v.is_finite()) {
            return Err(Failure::non_finite(format!(
                "output `{}` = {} is not finite after this sample; reset the differentiator",
                fields[j].name, out[j]
            )));
        }
        for order in 0..len {
            let v = map
                .iter()
                .find(|(o, _)| *o == order)
                .map_or(if order == 0 { sample } else { f64::NAN }, |(_, j)| out[*j]);
            if v.is_nan() {
                return Err(Failure::argument(format!(
                    "`len` = {len}: the block estimates orders up to {}",
                    map.iter().map(|(o, _)| *o).max().unwrap_or(0)
                )));
            }
            // SAFETY: `len` writable values.
            unsafe { *estimates.add(order) = v };
        }
        Ok(())
    })
}

/// Back to its state before the first sample.
///
/// # Safety
/// `d` is NULL (nothing happens) or a live differentiator.
#[no_mangle]
pub unsafe extern "C" fn slidemode_differentiator_reset(d: *mut slidemode_differentiator) {
    guard(std::ptr::null_mut(), (), || {
        // SAFETY: the caller's contract.
        if let Ok(d) = unsafe { live(d) } {
            d.block.reset();
        }
        Ok(())
    })
}

/// Frees it (NULL is allowed).
///
/// # Safety
/// `d` is NULL or a live differentiator, not used afterwards.
#[no_mangle]
pub unsafe extern "C" fn slidemode_differentiator_free(d: *mut slidemode_differentiator) {
    guard(std::ptr::null_mut(), (), || {
        if !d.is_null() {
            // SAFETY: made by `slidemode_differentiator_new`.
            drop(unsafe { Box::from_raw(d) });
        }
        Ok(())
    })
}
