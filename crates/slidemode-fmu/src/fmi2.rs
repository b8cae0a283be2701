//! The FMI 2.0 co-simulation functions (`fmi2Instantiate`, `fmi2DoStep`, ...) over a
//! [`Model`]. Every function catches panics (`fmi2Fatal`) and reports failures through the
//! importer's logger; the optional features (FMU state, directional derivatives, input
//! derivatives, asynchronous steps) answer `fmi2Error`, as the modelDescription declares.

use std::ffi::{c_char, c_int, c_uint, c_void, CStr, CString};
use std::panic::{catch_unwind, AssertUnwindSafe};

use crate::model::{Description, Model};
use crate::model_description::guid;

type Status = c_int;
const OK: Status = 0;
const ERROR: Status = 3;
const FATAL: Status = 4;

type Logger = unsafe extern "C" fn(
    env: *mut c_void,
    instance: *const c_char,
    status: Status,
    category: *const c_char,
    message: *const c_char,
    ...
);

/// `fmi2CallbackFunctions`.
#[repr(C)]
pub struct CallbackFunctions {
    logger: Option<Logger>,
    allocate_memory: *const c_void,
    free_memory: *const c_void,
    step_finished: *const c_void,
    component_environment: *mut c_void,
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Phase {
    Instantiated,
    Initialization,
    Stepping,
    Terminated,
    Failed,
}

struct Instance {
    name: CString,
    logger: Option<Logger>,
    env: *mut c_void,
    model: Model,
    phase: Phase,
    start_time: f64,
}

impl Instance {
    fn log(&self, status: Status, message: &str) {
        if let Some(logger) = self.logger {
            let text = CString::new(message.replace('\0', " ")).unwrap_or_default();
            // SAFETY: the importer's logger, called as FMI 2.0 specifies ("%s": the message
            // is never read as a format).
            unsafe {
                logger(
                    self.env,
                    self.name.as_ptr(),
                    status,
                    c"slidemode".as_ptr(),
                    c"%s".as_ptr(),
                    text.as_ptr(),
                )
            };
        }
    }

    fn fail(&mut self, message: &str) -> Status {
        self.log(ERROR, message);
        ERROR
    }
}

/// Runs `f` on the instance `c`; a panic is `fmi2Fatal`.
fn with(c: *mut c_void, f: impl FnOnce(&mut Instance) -> Status) -> Status {
    if c.is_null() {
        return ERROR;
    }
    // SAFETY: `c` is an instance made by `fmi2Instantiate` (the importer's contract).
    let instance = unsafe { &mut *c.cast::<Instance>() };
    match catch_unwind(AssertUnwindSafe(|| f(&mut *instance))) {
        Ok(s) => s,
        Err(_) => {
            instance.phase = Phase::Failed;
            instance.log(
                FATAL,
                "internal error (a panic inside slidemode; please report it)",
            );
            FATAL
        }
    }
}

/// A `file:` URI's path (`file:///a/b`, `file:/a/b`, `%20` escapes).
fn uri_path(uri: &str) -> Option<String> {
    let rest = uri
        .strip_prefix("file://localhost")
        .or_else(|| uri.strip_prefix("file://"))
        .or_else(|| uri.strip_prefix("file:"))?;
    let bytes = rest.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' {
            let hex = std::str::from_utf8(bytes.get(i + 1..i + 3)?).ok()?;
            out.push(u8::from_str_radix(hex, 16).ok()?);
            i += 3;
        } else {
            out.push(bytes[i]);
            i += 1;
        }
    }
    String::from_utf8(out).ok()
}

/// # Safety
/// `s` is NULL or a NUL-terminated string.
unsafe fn text<'a>(s: *const c_char) -> Option<&'a str> {
    if s.is_null() {
        return None;
    }
    // SAFETY: the caller's contract.
    unsafe { CStr::from_ptr(s) }.to_str().ok()
}

fn instantiate(
    name: Option<&str>,
    fmu_type: c_int,
    guid_given: Option<&str>,
    resources: Option<&str>,
) -> Result<Model, String> {
    let _ = name;
    if fmu_type != 1 {
        return Err("this FMU is for co-simulation only (fmuType = fmi2CoSimulation)".into());
    }
    let resources = resources.ok_or("fmuResourceLocation is NULL")?;
    let folder = uri_path(resources)
        .ok_or_else(|| format!("fmuResourceLocation `{resources}` is not a file: URI"))?;
    let path = std::path::Path::new(&folder).join("law.toml");
    let text = std::fs::read_to_string(&path)
        .map_err(|e| format!("cannot read {}: {e}", path.display()))?;
    let expected = guid(&text);
    if guid_given != Some(expected.as_str()) {
        return Err(format!(
            "fmuGUID {:?} does not match this FMU's {expected} (a modelDescription of another FMU?)",
            guid_given.unwrap_or("")
        ));
    }
    let description: Description =
        toml::from_str(&text).map_err(|e| format!("{}: {e}", path.display()))?;
    Model::new(description)
}

/// `fmi2Instantiate`: NULL on failure (logged).
///
/// # Safety
/// The arguments as FMI 2.0 specifies them.
#[no_mangle]
pub unsafe extern "C" fn fmi2Instantiate(
    instance_name: *const c_char,
    fmu_type: c_int,
    fmu_guid: *const c_char,
    resource_location: *const c_char,
    functions: *const CallbackFunctions,
    _visible: c_int,
    _logging_on: c_int,
) -> *mut c_void {
    let result = catch_unwind(|| {
        // SAFETY: the importer's strings and callbacks.
        let (name, guid_given, resources) =
            unsafe { (text(instance_name), text(fmu_guid), text(resource_location)) };
        let (logger, env) = if functions.is_null() {
            (None, std::ptr::null_mut())
        } else {
            let f = unsafe { &*functions };
            (f.logger, f.component_environment)
        };
        let name_c = CString::new(name.unwrap_or("slidemode_law")).unwrap_or_default();
        match instantiate(name, fmu_type, guid_given, resources) {
            Ok(model) => Box::into_raw(Box::new(Instance {
                name: name_c,
                logger,
                env,
                model,
                phase: Phase::Instantiated,
                start_time: 0.0,
            }))
            .cast::<c_void>(),
            Err(message) => {
                if let Some(logger) = logger {
                    let m = CString::new(message.replace('\0', " ")).unwrap_or_default();
                    // SAFETY: as in `Instance::log`.
                    unsafe {
                        logger(
                            env,
                            name_c.as_ptr(),
                            ERROR,
                            c"slidemode".as_ptr(),
                            c"%s".as_ptr(),
                            m.as_ptr(),
                        )
                    };
                }
                std::ptr::null_mut()
            }
        }
    });
    result.unwrap_or(std::ptr::null_mut())
}

/// `fmi2FreeInstance`.
///
/// # Safety
/// `c` is NULL or an instance, not used afterwards.
#[no_mangle]
pub unsafe extern "C" fn fmi2FreeInstance(c: *mut c_void) {
    if !c.is_null() {
        // SAFETY: made by `fmi2Instantiate`.
        let _ = catch_unwind(AssertUnwindSafe(|| {
            drop(unsafe { Box::from_raw(c.cast::<Instance>()) })
        }));
    }
}

#[no_mangle]
pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
    c"default".as_ptr()
}

#[no_mangle]
pub extern "C" fn fmi2GetVersion() -> *const c_char {
    c"2.0".as_ptr()
}

/// `fmi2SetDebugLogging`: the FMU logs errors only; accepted.
#[no_mangle]
pub extern "C" fn fmi2SetDebugLogging(
    c: *mut c_void,
    _on: c_int,
    _n: usize,
    _categories: *const *const c_char,
) -> Status {
    with(c, |_| OK)
}

/// `fmi2SetupExperiment`: the start time.
#[no_mangle]
pub extern "C" fn fmi2SetupExperiment(
    c: *mut c_void,
    _tolerance_defined: c_int,
    _tolerance: f64,
    start_time: f64,
    _stop_time_defined: c_int,
    _stop_time: f64,
) -> Status {
    with(c, |i| {
        if !start_time.is_finite() {
            return i.fail(&format!("startTime must be finite, got {start_time}"));
        }
        i.start_time = start_time;
        OK
    })
}

#[no_mangle]
pub extern "C" fn fmi2EnterInitializationMode(c: *mut c_void) -> Status {
    with(c, |i| {
        if i.phase != Phase::Instantiated {
            return i.fail("fmi2EnterInitializationMode: not after fmi2Instantiate or fmi2Reset");
        }
        i.phase = Phase::Initialization;
        OK
    })
}

/// Builds the blocks with the parameters set so far.
#[no_mangle]
pub extern "C" fn fmi2ExitInitializationMode(c: *mut c_void) -> Status {
    with(c, |i| {
        if i.phase != Phase::Initialization {
            return i.fail("fmi2ExitInitializationMode: not in initialization mode");
        }
        let t0 = i.start_time;
        match i.model.start(t0) {
            Ok(()) => {
                i.phase = Phase::Stepping;
                OK
            }
            Err(m) => {
                i.phase = Phase::Failed;
                i.fail(&m)
            }
        }
    })
}

#[no_mangle]
pub extern "C" fn fmi2Terminate(c: *mut c_void) -> Status {
    with(c, |i| {
        i.phase = Phase::Terminated;
        OK
    })
}

/// Back to the state after instantiation (the variables keep their values).
#[no_mangle]
pub extern "C" fn fmi2Reset(c: *mut c_void) -> Status {
    with(c, |i| match Model::new(i.model.description().clone()) {
        Ok(m) => {
            i.model = m;
            i.phase = Phase::Instantiated;
            OK
        }
        Err(e) => i.fail(&e),
    })
}

/// # Safety
/// `vr` has `n` entries.
unsafe fn refs<'a>(vr: *const c_uint, n: usize) -> &'a [c_uint] {
    if n == 0 || vr.is_null() {
        &[]
    } else {
        // SAFETY: the caller's contract.
        unsafe { std::slice::from_raw_parts(vr, n) }
    }
}

/// # Safety
/// `vr` and `value` have `n` entries.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetReal(
    c: *mut c_void,
    vr: *const c_uint,
    n: usize,
    value: *mut f64,
) -> Status {
    with(c, |i| {
        if i.phase == Phase::Failed {
            return i.fail("the FMU failed earlier; fmi2Reset or free it");
        }
        // SAFETY: the importer's arrays.
        let refs = unsafe { refs(vr, n) };
        for (k, r) in refs.iter().enumerate() {
            match i.model.get(*r as usize) {
                Ok(v) => unsafe { *value.add(k) = v },
                Err(m) => {
                    if i.model.diverged() {
                        i.phase = Phase::Failed;
                    }
                    return i.fail(&m);
                }
            }
        }
        OK
    })
}

/// # Safety
/// `vr` and `value` have `n` entries.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetReal(
    c: *mut c_void,
    vr: *const c_uint,
    n: usize,
    value: *const f64,
) -> Status {
    with(c, |i| {
        // SAFETY: the importer's arrays.
        let refs = unsafe { refs(vr, n) };
        for (k, r) in refs.iter().enumerate() {
            let v = unsafe { *value.add(k) };
            let is_parameter = i
                .model
                .variables
                .get(*r as usize)
                .is_some_and(|x| x.causality == crate::model::Causality::Parameter);
            if is_parameter && !matches!(i.phase, Phase::Instantiated | Phase::Initialization) {
                let name = i.model.variables[*r as usize].name.clone();
                return i.fail(&format!(
                    "`{name}` is a fixed parameter: set it before fmi2ExitInitializationMode"
                ));
            }
            if let Err(m) = i.model.set(*r as usize, v) {
                return i.fail(&m);
            }
        }
        OK
    })
}

fn no_variables_of(c: *mut c_void, kind: &str, n: usize) -> Status {
    with(c, |i| {
        if n == 0 {
            OK
        } else {
            i.fail(&format!("this FMU has no {kind} variables"))
        }
    })
}

#[no_mangle]
pub extern "C" fn fmi2GetInteger(
    c: *mut c_void,
    _vr: *const c_uint,
    n: usize,
    _v: *mut c_int,
) -> Status {
    no_variables_of(c, "Integer", n)
}
#[no_mangle]
pub extern "C" fn fmi2GetBoolean(
    c: *mut c_void,
    _vr: *const c_uint,
    n: usize,
    _v: *mut c_int,
) -> Status {
    no_variables_of(c, "Boolean", n)
}
#[no_mangle]
pub extern "C" fn fmi2GetString(
    c: *mut c_void,
    _vr: *const c_uint,
    n: usize,
    _v: *mut *const c_char,
) -> Status {
    no_variables_of(c, "String", n)
}
#[no_mangle]
pub extern "C" fn fmi2SetInteger(
    c: *mut c_void,
    _vr: *const c_uint,
    n: usize,
    _v: *const c_int,
) -> Status {
    no_variables_of(c, "Integer", n)
}
#[no_mangle]
pub extern "C" fn fmi2SetBoolean(
    c: *mut c_void,
    _vr: *const c_uint,
    n: usize,
    _v: *const c_int,
) -> Status {
    no_variables_of(c, "Boolean", n)
}
#[no_mangle]
pub extern "C" fn fmi2SetString(
    c: *mut c_void,
    _vr: *const c_uint,
    n: usize,
    _v: *const *const c_char,
) -> Status {
    no_variables_of(c, "String", n)
}

fn unsupported(c: *mut c_void, what: &str) -> Status {
    with(c, |i| {
        i.fail(&format!(
            "{what} is not supported by this FMU (see its modelDescription)"
        ))
    })
}

#[no_mangle]
pub extern "C" fn fmi2GetFMUstate(c: *mut c_void, _s: *mut *mut c_void) -> Status {
    unsupported(c, "fmi2GetFMUstate")
}
#[no_mangle]
pub extern "C" fn fmi2SetFMUstate(c: *mut c_void, _s: *mut c_void) -> Status {
    unsupported(c, "fmi2SetFMUstate")
}
#[no_mangle]
pub extern "C" fn fmi2FreeFMUstate(c: *mut c_void, _s: *mut *mut c_void) -> Status {
    unsupported(c, "fmi2FreeFMUstate")
}
#[no_mangle]
pub extern "C" fn fmi2SerializedFMUstateSize(
    c: *mut c_void,
    _s: *mut c_void,
    _n: *mut usize,
) -> Status {
    unsupported(c, "fmi2SerializedFMUstateSize")
}
#[no_mangle]
pub extern "C" fn fmi2SerializeFMUstate(
    c: *mut c_void,
    _s: *mut c_void,
    _b: *mut u8,
    _n: usize,
) -> Status {
    unsupported(c, "fmi2SerializeFMUstate")
}
#[no_mangle]
pub extern "C" fn fmi2DeSerializeFMUstate(
    c: *mut c_void,
    _b: *const u8,
    _n: usize,
    _s: *mut *mut c_void,
) -> Status {
    unsupported(c, "fmi2DeSerializeFMUstate")
}
#[no_mangle]
pub extern "C" fn fmi2GetDirectionalDerivative(
    c: *mut c_void,
    _u: *const c_uint,
    _nu: usize,
    _k: *const c_uint,
    _nk: usize,
    _dk: *const f64,
    _du: *mut f64,
) -> Status {
    unsupported(c, "fmi2GetDirectionalDerivative")
}
#[no_mangle]
pub extern "C" fn fmi2SetRealInputDerivatives(
    c: *mut c_void,
    _vr: *const c_uint,
    _n: usize,
    _order: *const c_int,
    _v: *const f64,
) -> Status {
    unsupported(c, "fmi2SetRealInputDerivatives")
}
#[no_mangle]
pub extern "C" fn fmi2GetRealOutputDerivatives(
    c: *mut c_void,
    _vr: *const c_uint,
    _n: usize,
    _order: *const c_int,
    _v: *mut f64,
) -> Status {
    unsupported(c, "fmi2GetRealOutputDerivatives")
}

/// One communication step (module doc of [`crate::model`] for the sampling).
#[no_mangle]
pub extern "C" fn fmi2DoStep(c: *mut c_void, t: f64, h: f64, _no_set_prior: c_int) -> Status {
    with(c, |i| {
        if i.phase != Phase::Stepping {
            return i.fail("fmi2DoStep: not in step mode (after fmi2ExitInitializationMode)");
        }
        match i.model.do_step(t, h) {
            Ok(()) => OK,
            Err(m) => {
                if i.model.diverged() {
                    i.phase = Phase::Failed;
                }
                i.fail(&m)
            }
        }
    })
}

#[no_mangle]
pub extern "C" fn fmi2CancelStep(c: *mut c_void) -> Status {
    unsupported(c, "fmi2CancelStep (steps are never asynchronous)")
}
#[no_mangle]
pub extern "C" fn fmi2GetStatus(c: *mut c_void, _kind: c_int, _v: *mut Status) -> Status {
    unsupported(c, "fmi2GetStatus")
}
#[no_mangle]
pub extern "C" fn fmi2GetRealStatus(c: *mut c_void, _kind: c_int, _v: *mut f64) -> Status {
    unsupported(c, "fmi2GetRealStatus")
}
#[no_mangle]
pub extern "C" fn fmi2GetIntegerStatus(c: *mut c_void, _kind: c_int, _v: *mut c_int) -> Status {
    unsupported(c, "fmi2GetIntegerStatus")
}
#[no_mangle]
pub extern "C" fn fmi2GetBooleanStatus(c: *mut c_void, _kind: c_int, _v: *mut c_int) -> Status {
    unsupported(c, "fmi2GetBooleanStatus")
}
#[no_mangle]
pub extern "C" fn fmi2GetStringStatus(
    c: *mut c_void,
    _kind: c_int,
    _v: *mut *const c_char,
) -> Status {
    unsupported(c, "fmi2GetStringStatus")
}

#[cfg(test)]
mod tests {
    use super::uri_path;

    #[test]
    fn file_uris_become_paths() {
        assert_eq!(
            uri_path("file:///tmp/a%20b/resources").as_deref(),
            Some("/tmp/a b/resources")
        );
        assert_eq!(uri_path("file:/tmp/x").as_deref(), Some("/tmp/x"));
        assert_eq!(
            uri_path("file://localhost/tmp/x").as_deref(),
            Some("/tmp/x")
        );
        assert_eq!(uri_path("http://x"), None);
        assert_eq!(uri_path("file:///bad%zz"), None);
    }
}
