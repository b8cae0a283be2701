//! slidemode's own elementary functions (`slidemode_core::math`, ≤ 1 ulp, the same bits on
//! every platform): a plant written in C that calls these, in the loop's operation order,
//! reproduces the simulator's numbers bit for bit, where the platform's libm would not.

// Written out one by one: cbindgen does not expand macros.

/// `sin(x)`, as slidemode computes it.
#[no_mangle]
pub extern "C" fn slidemode_sin(x: f64) -> f64 {
    slidemode_core::math::sin(x)
}

/// `cos(x)`, as slidemode computes it.
#[no_mangle]
pub extern "C" fn slidemode_cos(x: f64) -> f64 {
    slidemode_core::math::cos(x)
}

/// `tan(x)`, as slidemode computes it.
#[no_mangle]
pub extern "C" fn slidemode_tan(x: f64) -> f64 {
    slidemode_core::math::tan(x)
}

/// `atan(x)`, as slidemode computes it.
#[no_mangle]
pub extern "C" fn slidemode_atan(x: f64) -> f64 {
    slidemode_core::math::atan(x)
}

/// `acos(x)`, as slidemode computes it.
#[no_mangle]
pub extern "C" fn slidemode_acos(x: f64) -> f64 {
    slidemode_core::math::acos(x)
}

/// `exp(x)`, as slidemode computes it.
#[no_mangle]
pub extern "C" fn slidemode_exp(x: f64) -> f64 {
    slidemode_core::math::exp(x)
}

/// `ln(x)`, as slidemode computes it.
#[no_mangle]
pub extern "C" fn slidemode_ln(x: f64) -> f64 {
    slidemode_core::math::ln(x)
}

/// `tanh(x)`, as slidemode computes it.
#[no_mangle]
pub extern "C" fn slidemode_tanh(x: f64) -> f64 {
    slidemode_core::math::tanh(x)
}

/// `atan2(y, x)`, as slidemode computes it.
#[no_mangle]
pub extern "C" fn slidemode_atan2(y: f64, x: f64) -> f64 {
    slidemode_core::math::atan2(y, x)
}

/// `x^y`, as slidemode computes it.
#[no_mangle]
pub extern "C" fn slidemode_pow(x: f64, y: f64) -> f64 {
    slidemode_core::math::powf(x, y)
}
