//! NUL-terminated copies of the `'static` names the blocks use, made once per name.

use std::collections::HashMap;
use std::ffi::{c_char, CString};
use std::sync::{Mutex, OnceLock};

/// `name` as a static C string.
pub fn c_name(name: &'static str) -> *const c_char {
    static NAMES: OnceLock<Mutex<HashMap<&'static str, CString>>> = OnceLock::new();
    let mut names = NAMES
        .get_or_init(Default::default)
        .lock()
        .unwrap_or_else(|poisoned| poisoned.into_inner());
    names
        .entry(name)
        .or_insert_with(|| CString::new(name).expect("block names hold no NUL"))
        .as_ptr()
}
