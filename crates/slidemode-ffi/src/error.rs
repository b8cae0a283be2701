//! Errors as codes with a message, and the guard every exported function runs in: no panic
//! crosses the boundary (one becomes `SLIDEMODE_ERROR_INTERNAL` with its message).

use std::ffi::c_char;
use std::panic::{catch_unwind, AssertUnwindSafe};

/// Success.
pub const SLIDEMODE_OK: i32 = 0;
/// An argument the function cannot use: a null pointer, text that is not UTF-8, a buffer too
/// small or misaligned, an unknown name.
pub const SLIDEMODE_ERROR_ARGUMENT: i32 = 1;
/// A block's TOML or parameters refused (the message names the key, why, and what is valid).
pub const SLIDEMODE_ERROR_REFUSED: i32 = 2;
/// A non-finite input (the block's state unchanged) or output (reset the block before reuse).
pub const SLIDEMODE_ERROR_NON_FINITE: i32 = 3;
/// A bug inside slidemode caught at the boundary (a panic); the block must not be used again.
pub const SLIDEMODE_ERROR_INTERNAL: i32 = 4;

/// Bytes of `slidemode_error.message`, its terminating NUL included.
pub const SLIDEMODE_ERROR_MESSAGE_BYTES: usize = 256;

/// Why a call failed: `code` (`SLIDEMODE_OK` when it did not) and a NUL-terminated message in
/// English, cut at a character boundary to fit. Every function that can fail takes a pointer to
/// one, which may be NULL.
#[repr(C)]
pub struct slidemode_error {
    /// One of the `SLIDEMODE_OK`, `SLIDEMODE_ERROR_*` codes.
    pub code: i32,
    /// The message (empty on success).
    pub message: [c_char; SLIDEMODE_ERROR_MESSAGE_BYTES],
}

/// A failure inside the crate: its code and message.
#[derive(Debug, Clone, PartialEq)]
pub struct Failure {
    pub code: i32,
    pub message: String,
}

impl Failure {
    pub fn argument(message: impl Into<String>) -> Failure {
        Failure {
            code: SLIDEMODE_ERROR_ARGUMENT,
            message: message.into(),
        }
    }
    pub fn refused(message: impl Into<String>) -> Failure {
        Failure {
            code: SLIDEMODE_ERROR_REFUSED,
            message: message.into(),
        }
    }
    pub fn non_finite(message: impl Into<String>) -> Failure {
        Failure {
            code: SLIDEMODE_ERROR_NON_FINITE,
            message: message.into(),
        }
    }
}

impl From<slidemode_sim::ScenarioError> for Failure {
    fn from(e: slidemode_sim::ScenarioError) -> Failure {
        Failure::refused(e.to_string())
    }
}

impl From<slidemode_core::ParamError> for Failure {
    fn from(e: slidemode_core::ParamError) -> Failure {
        Failure::refused(format!("`{}`: {}", e.name(), e.describe()))
    }
}

/// Writes `code` and `message` into `err` (when not NULL).
fn write(err: *mut slidemode_error, code: i32, message: &str) {
    if err.is_null() {
        return;
    }
    // SAFETY: the caller passes NULL or a valid `slidemode_error`.
    let err = unsafe { &mut *err };
    err.code = code;
    let mut end = message.len().min(SLIDEMODE_ERROR_MESSAGE_BYTES - 1);
    while !message.is_char_boundary(end) {
        end -= 1;
    }
    for (dst, src) in err.message.iter_mut().zip(&message.as_bytes()[..end]) {
        *dst = *src as c_char;
    }
    err.message[end] = 0;
}

/// Runs `f`, writing its outcome into `err`; a failure or a panic comes back as its code.
fn outcome<T>(err: *mut slidemode_error, f: impl FnOnce() -> Result<T, Failure>) -> Result<T, i32> {
    match catch_unwind(AssertUnwindSafe(f)) {
        Ok(Ok(v)) => {
            write(err, SLIDEMODE_OK, "");
            Ok(v)
        }
        Ok(Err(e)) => {
            write(err, e.code, &e.message);
            Err(e.code)
        }
        Err(payload) => {
            let what = payload
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| payload.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "a panic".into());
            write(
                err,
                SLIDEMODE_ERROR_INTERNAL,
                &format!("internal error (please report it): {what}"),
            );
            Err(SLIDEMODE_ERROR_INTERNAL)
        }
    }
}

/// Runs `f`, writing its outcome into `err`: `fallback` when it fails or panics.
pub fn guard<T>(
    err: *mut slidemode_error,
    fallback: T,
    f: impl FnOnce() -> Result<T, Failure>,
) -> T {
    outcome(err, f).unwrap_or(fallback)
}

/// Runs `f`, writing its outcome into `err`; returns `SLIDEMODE_OK` or the failure's code.
pub fn code(err: *mut slidemode_error, f: impl FnOnce() -> Result<(), Failure>) -> i32 {
    outcome(err, f).err().unwrap_or(SLIDEMODE_OK)
}

/// The message of `err` as a NUL-terminated string ("" when `err` is NULL).
///
/// # Safety
/// `err` is NULL or points to a `slidemode_error`; the result lives as long as it does.
#[no_mangle]
pub unsafe extern "C" fn slidemode_error_message(err: *const slidemode_error) -> *const c_char {
    if err.is_null() {
        return c"".as_ptr();
    }
    // SAFETY: the caller's contract.
    unsafe { (*err).message.as_ptr() }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::ffi::CStr;

    fn blank() -> slidemode_error {
        slidemode_error {
            code: -1,
            message: [1; SLIDEMODE_ERROR_MESSAGE_BYTES],
        }
    }

    fn text(e: &slidemode_error) -> String {
        // SAFETY: `write` always terminates the message.
        unsafe { CStr::from_ptr(slidemode_error_message(e)) }
            .to_str()
            .unwrap()
            .to_string()
    }

    #[test]
    fn a_panic_inside_becomes_an_internal_error_and_the_fallback() {
        let mut e = blank();
        let v = guard(&mut e, -7, || -> Result<i32, Failure> {
            panic!("forced at the boundary")
        });
        assert_eq!((v, e.code), (-7, SLIDEMODE_ERROR_INTERNAL));
        assert!(text(&e).contains("forced at the boundary"), "{}", text(&e));
    }

    #[test]
    fn long_messages_are_cut_at_a_character_boundary_and_terminated() {
        let mut e = blank();
        let long = "é".repeat(400);
        guard(&mut e, (), || Err(Failure::refused(long.clone())));
        let t = text(&e);
        assert!(t.len() < SLIDEMODE_ERROR_MESSAGE_BYTES && t.chars().all(|c| c == 'é'));
        guard(&mut e, (), || Ok(()));
        assert_eq!((e.code, text(&e).as_str()), (SLIDEMODE_OK, ""));
        // A NULL error pointer is allowed.
        assert_eq!(
            guard(std::ptr::null_mut(), 1, || Err(Failure::argument("x"))),
            1
        );
        assert_eq!(
            code(&mut e, || Err(Failure::non_finite("x"))),
            SLIDEMODE_ERROR_NON_FINITE
        );
        assert_eq!(code(&mut e, || panic!("again")), SLIDEMODE_ERROR_INTERNAL);
    }
}
