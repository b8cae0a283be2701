//! One FMU instance, the same calls for FMI 2.0 and 3.0.
//!
//! The calling sequences are the standard's (FMI 2.0.4 §3.2.3 and §4.2.4, FMI 3.0 §3.2 and
//! §4.2): instantiate, set parameters, enter and exit initialization mode, then for model
//! exchange the event iteration (`fmi2NewDiscreteStates` / `fmi3UpdateDiscreteStates` until no
//! further update is needed) and continuous-time mode; for co-simulation one `DoStep` per
//! communication step. Status `Warning` passes, anything worse is an error naming the function
//! and the FMU's last log lines.

use std::collections::BTreeSet;
use std::ffi::{c_char, c_int, c_void, CStr, CString};
use std::sync::{Arc, Mutex};

use crate::description::{Interface, Version};
use crate::{fmi2, fmi3, Fmu, FmuError};

/// The loaded functions of one version.
pub(crate) enum Api {
    V2(fmi2::Api),
    V3(fmi3::Api),
}

impl Api {
    pub(crate) fn load(
        lib: &libloading::Library,
        version: Version,
        interface: Interface,
    ) -> Result<Api, FmuError> {
        let me = interface == Interface::ModelExchange;
        Ok(match version {
            Version::Fmi2 => Api::V2(fmi2::Api::load(lib, me)?),
            Version::Fmi3 => Api::V3(fmi3::Api::load(lib, me)?),
        })
    }
}

/// What an event update found.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct EventUpdate {
    /// The continuous states were reset: read them again.
    pub values_changed: bool,
    /// The FMU asks to end the simulation.
    pub terminate: bool,
    /// The next time event, if any.
    pub next_time: Option<f64>,
}

/// The log lines an instance's FMU wrote (its environment pointer).
#[derive(Default)]
struct Log {
    lines: Mutex<Vec<String>>,
}

/// At most this many recent lines are kept (they go into error messages).
const LOG_LINES: usize = 8;

fn status_name(status: c_int) -> &'static str {
    match status {
        0 => "OK",
        1 => "Warning",
        2 => "Discard",
        3 => "Error",
        4 => "Fatal",
        5 => "Pending",
        _ => "an unknown status",
    }
}

impl Log {
    fn push(&self, status: c_int, category: *const c_char, text: *const c_char) {
        let read = |p: *const c_char| {
            if p.is_null() {
                String::new()
            } else {
                // SAFETY: the FMU passes NUL-terminated strings valid for the call.
                unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
            }
        };
        let line = format!(
            "[{} {}] {}",
            status_name(status),
            read(category),
            read(text)
        );
        let mut lines = self.lines.lock().unwrap_or_else(|e| e.into_inner());
        if lines.len() == LOG_LINES {
            lines.remove(0);
        }
        lines.push(line);
    }

    fn recent(&self) -> String {
        let lines = self.lines.lock().unwrap_or_else(|e| e.into_inner());
        if lines.is_empty() {
            return String::new();
        }
        format!("; the FMU logged: {}", lines.join(" | "))
    }
}

/// Called by logger.c with the formatted FMI 2.0 message.
#[no_mangle]
extern "C" fn slidemode_fmu_log(
    environment: *mut c_void,
    status: c_int,
    category: *const c_char,
    text: *const c_char,
) {
    if !environment.is_null() {
        // SAFETY: the environment is the instance's boxed `Log`, alive until after
        // `FreeInstance`.
        unsafe { &*(environment as *const Log) }.push(status, category, text);
    }
}

/// FMI 3.0's log callback (not variadic).
extern "C" fn log3(
    environment: *mut c_void,
    status: c_int,
    category: *const c_char,
    message: *const c_char,
) {
    slidemode_fmu_log(environment, status, category, message);
}

extern "C" {
    fn slidemode_fmu_logger(
        environment: *mut c_void,
        instance: *const c_char,
        status: c_int,
        category: *const c_char,
        message: *const c_char,
        ...
    );
    fn calloc(count: usize, size: usize) -> *mut c_void;
    fn free(p: *mut c_void);
}

extern "C" fn allocate(count: usize, size: usize) -> *mut c_void {
    // SAFETY: C's calloc, as FMI 2.0 asks of `allocateMemory`.
    unsafe { calloc(count, size) }
}

extern "C" fn release(p: *mut c_void) {
    // SAFETY: `p` came from `allocate` (or is null).
    unsafe { free(p) }
}

/// The model identifiers with `canBeInstantiatedOnlyOncePerProcess` that have a live instance.
static ONLY_ONCE: Mutex<BTreeSet<String>> = Mutex::new(BTreeSet::new());

/// One instance of an [`Fmu`].
pub struct Instance {
    // Freed by hand (`Drop`): the handle before the log and callbacks it points to, which are
    // raw boxes so that the pointers the FMU keeps stay valid however `Instance` moves.
    handle: *mut c_void,
    log: *mut Log,
    callbacks: *mut fmi2::Callbacks,
    /// Past ExitInitializationMode: Terminate is allowed (not in initialization mode).
    initialized: bool,
    /// A call returned Error or Fatal: the standard then allows only freeing the instance.
    failed: std::cell::Cell<bool>,
    only_once: Option<String>,
    fmu: Arc<Fmu>,
}

// SAFETY: an FMU instance may be used from any one thread at a time (the standard asks only
// that calls on one instance are not concurrent); `Instance` is not `Sync` and takes `&mut
// self` for every call.
unsafe impl Send for Instance {}

impl std::fmt::Debug for Instance {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Instance")
            .field("fmu", &self.fmu)
            .finish_non_exhaustive()
    }
}

impl Instance {
    /// Instantiates `fmu` for its loaded interface.
    pub fn new(fmu: Arc<Fmu>, name: &str) -> Result<Instance, FmuError> {
        let offer = fmu
            .description
            .offer(fmu.interface)
            .expect("checked when the FMU was opened")
            .clone();
        let only_once = if offer.only_once_per_process {
            let mut live = ONLY_ONCE.lock().unwrap_or_else(|e| e.into_inner());
            if !live.insert(offer.model_identifier.clone()) {
                return Err(FmuError::Call(format!(
                    "{}: the FMU can be instantiated only once per process \
                     (canBeInstantiatedOnlyOncePerProcess) and an instance is live; run \
                     sweeps of it on one thread (slidemode sweep --jobs 1, Python threads=1)",
                    fmu.source.display()
                )));
            }
            Some(offer.model_identifier.clone())
        } else {
            None
        };
        let c = |s: &str| CString::new(s).unwrap_or_default();
        let name = c(name);
        let token = c(&fmu.description.token);
        let log = Box::into_raw(Box::new(Log::default()));
        let environment = log.cast::<c_void>();
        let mut callbacks: *mut fmi2::Callbacks = std::ptr::null_mut();
        let handle = match &fmu.api {
            Api::V2(api) => {
                let resources = fmu.resources();
                let uri = c(&file_uri(&resources));
                let boxed = Box::into_raw(Box::new(fmi2::Callbacks {
                    logger: slidemode_fmu_logger,
                    allocate,
                    free: release,
                    step_finished: None,
                    environment,
                }));
                let kind = match fmu.interface {
                    Interface::ModelExchange => fmi2::MODEL_EXCHANGE,
                    Interface::CoSimulation => fmi2::CO_SIMULATION,
                };
                // SAFETY: every pointer is valid for the call; `callbacks` is kept alive with
                // the instance, as FMI 2.0 requires.
                let h = unsafe {
                    (api.instantiate)(
                        name.as_ptr(),
                        kind,
                        token.as_ptr(),
                        uri.as_ptr(),
                        boxed,
                        0,
                        0,
                    )
                };
                callbacks = boxed;
                h
            }
            Api::V3(api) => {
                let mut path = fmu.resources().to_string_lossy().into_owned();
                path.push('/');
                let path = c(&path);
                // SAFETY: every pointer is valid for the call; `log` outlives the instance.
                unsafe {
                    match fmu.interface {
                        Interface::ModelExchange => {
                            (api.instantiate_model_exchange.expect("loaded"))(
                                name.as_ptr(),
                                token.as_ptr(),
                                path.as_ptr(),
                                false,
                                false,
                                environment,
                                log3,
                            )
                        }
                        Interface::CoSimulation => {
                            (api.instantiate_co_simulation.expect("loaded"))(
                                name.as_ptr(),
                                token.as_ptr(),
                                path.as_ptr(),
                                false,
                                false,
                                false,
                                false,
                                std::ptr::null(),
                                0,
                                environment,
                                log3,
                                std::ptr::null(),
                            )
                        }
                    }
                }
            }
        };
        let instance = Instance {
            handle,
            log,
            callbacks,
            initialized: false,
            failed: std::cell::Cell::new(false),
            only_once,
            fmu,
        };
        if handle.is_null() {
            let tool = if offer.needs_execution_tool {
                " (the FMU declares needsExecutionTool: the tool it was exported from must be \
                 installed where it runs)"
            } else {
                ""
            };
            return Err(FmuError::Call(format!(
                "{}: instantiation failed{tool}{}",
                instance.fmu.source.display(),
                instance.log().recent()
            )));
        }
        Ok(instance)
    }

    /// The FMU it was made from.
    pub fn fmu(&self) -> &Arc<Fmu> {
        &self.fmu
    }

    fn log(&self) -> &Log {
        // SAFETY: `log` is a live box until `Drop`.
        unsafe { &*self.log }
    }

    fn check(&self, function: &str, status: c_int) -> Result<(), FmuError> {
        if status <= 1 {
            return Ok(());
        }
        if status >= 3 {
            self.failed.set(true);
        }
        Err(FmuError::Call(format!(
            "{function} returned {}{}",
            status_name(status),
            self.log().recent()
        )))
    }

    /// Sets real variables by value reference.
    pub fn set_reals(&mut self, vr: &[u32], values: &[f64]) -> Result<(), FmuError> {
        debug_assert_eq!(vr.len(), values.len());
        if vr.is_empty() {
            return Ok(());
        }
        // SAFETY: both arrays hold `vr.len()` elements.
        let (name, status) = unsafe {
            match &self.fmu.api {
                Api::V2(a) => (
                    "fmi2SetReal",
                    (a.set_real)(self.handle, vr.as_ptr(), vr.len(), values.as_ptr()),
                ),
                Api::V3(a) => (
                    "fmi3SetFloat64",
                    (a.set_float64)(
                        self.handle,
                        vr.as_ptr(),
                        vr.len(),
                        values.as_ptr(),
                        values.len(),
                    ),
                ),
            }
        };
        self.check(name, status)
    }

    /// Reads real variables by value reference.
    pub fn get_reals(&mut self, vr: &[u32], out: &mut [f64]) -> Result<(), FmuError> {
        debug_assert_eq!(vr.len(), out.len());
        if vr.is_empty() {
            return Ok(());
        }
        // SAFETY: both arrays hold `vr.len()` elements.
        let (name, status) = unsafe {
            match &self.fmu.api {
                Api::V2(a) => (
                    "fmi2GetReal",
                    (a.get_real)(self.handle, vr.as_ptr(), vr.len(), out.as_mut_ptr()),
                ),
                Api::V3(a) => (
                    "fmi3GetFloat64",
                    (a.get_float64)(
                        self.handle,
                        vr.as_ptr(),
                        vr.len(),
                        out.as_mut_ptr(),
                        out.len(),
                    ),
                ),
            }
        };
        self.check(name, status)
    }

    /// Enters initialization mode at `start` (no tolerance, no stop time).
    pub fn enter_initialization(&mut self, start: f64) -> Result<(), FmuError> {
        // SAFETY: a live instance.
        unsafe {
            match &self.fmu.api {
                Api::V2(a) => {
                    self.check(
                        "fmi2SetupExperiment",
                        (a.setup_experiment)(self.handle, 0, 0.0, start, 0, 0.0),
                    )?;
                    self.check(
                        "fmi2EnterInitializationMode",
                        (a.enter_initialization_mode)(self.handle),
                    )?;
                }
                Api::V3(a) => self.check(
                    "fmi3EnterInitializationMode",
                    (a.enter_initialization_mode)(self.handle, false, 0.0, start, false, 0.0),
                )?,
            }
        }
        Ok(())
    }

    /// Exits initialization mode; for model exchange, runs the event iteration and enters
    /// continuous-time mode.
    pub fn exit_initialization(&mut self) -> Result<EventUpdate, FmuError> {
        // SAFETY: a live instance.
        let (name, status) = unsafe {
            match &self.fmu.api {
                Api::V2(a) => (
                    "fmi2ExitInitializationMode",
                    (a.exit_initialization_mode)(self.handle),
                ),
                Api::V3(a) => (
                    "fmi3ExitInitializationMode",
                    (a.exit_initialization_mode)(self.handle),
                ),
            }
        };
        self.check(name, status)?;
        self.initialized = true;
        if self.fmu.interface == Interface::CoSimulation {
            return Ok(EventUpdate::default());
        }
        self.iterate_events()
    }

    /// An event at the current time: event mode, the event iteration, continuous-time mode.
    pub fn handle_event(&mut self) -> Result<EventUpdate, FmuError> {
        // SAFETY: a live model-exchange instance.
        let (name, status) = unsafe {
            match &self.fmu.api {
                Api::V2(a) => ("fmi2EnterEventMode", (me2(a).enter_event_mode)(self.handle)),
                Api::V3(a) => ("fmi3EnterEventMode", (me3(a).enter_event_mode)(self.handle)),
            }
        };
        self.check(name, status)?;
        self.iterate_events()
    }

    fn iterate_events(&mut self) -> Result<EventUpdate, FmuError> {
        let mut update = EventUpdate::default();
        // A model whose iteration never settles is refused rather than looping forever.
        for _ in 0..1000 {
            let (again, terminate, changed, next) = match &self.fmu.api {
                Api::V2(a) => {
                    let mut info = fmi2::EventInfo::default();
                    // SAFETY: a live instance; `info` is a valid fmi2EventInfo.
                    let status = unsafe { (me2(a).new_discrete_states)(self.handle, &mut info) };
                    self.check("fmi2NewDiscreteStates", status)?;
                    (
                        info.new_discrete_states_needed != 0,
                        info.terminate_simulation != 0,
                        info.values_changed != 0,
                        (info.next_event_time_defined != 0).then_some(info.next_event_time),
                    )
                }
                Api::V3(a) => {
                    let (mut again, mut terminate, mut nominals, mut changed, mut defined) =
                        (false, false, false, false, false);
                    let mut next = 0.0;
                    // SAFETY: a live instance; every out-pointer is valid.
                    let status = unsafe {
                        (me3(a).update_discrete_states)(
                            self.handle,
                            &mut again,
                            &mut terminate,
                            &mut nominals,
                            &mut changed,
                            &mut defined,
                            &mut next,
                        )
                    };
                    self.check("fmi3UpdateDiscreteStates", status)?;
                    (again, terminate, changed, defined.then_some(next))
                }
            };
            update.values_changed |= changed;
            update.terminate |= terminate;
            update.next_time = next;
            if terminate {
                return Ok(update); // the caller ends the run: Terminate, not continuous time
            }
            if !again {
                // SAFETY: a live instance in event mode.
                let (name, status) = unsafe {
                    match &self.fmu.api {
                        Api::V2(a) => (
                            "fmi2EnterContinuousTimeMode",
                            (me2(a).enter_continuous_time_mode)(self.handle),
                        ),
                        Api::V3(a) => (
                            "fmi3EnterContinuousTimeMode",
                            (me3(a).enter_continuous_time_mode)(self.handle),
                        ),
                    }
                };
                self.check(name, status)?;
                return Ok(update);
            }
        }
        Err(FmuError::Call(format!(
            "the event iteration did not settle in 1000 updates{}",
            self.log().recent()
        )))
    }

    /// Model exchange: `SetTime`.
    pub fn set_time(&mut self, t: f64) -> Result<(), FmuError> {
        // SAFETY: a live model-exchange instance.
        let (name, status) = unsafe {
            match &self.fmu.api {
                Api::V2(a) => ("fmi2SetTime", (me2(a).set_time)(self.handle, t)),
                Api::V3(a) => ("fmi3SetTime", (me3(a).set_time)(self.handle, t)),
            }
        };
        self.check(name, status)
    }

    /// Model exchange: `SetContinuousStates`.
    pub fn set_states(&mut self, x: &[f64]) -> Result<(), FmuError> {
        if x.is_empty() {
            return Ok(());
        }
        // SAFETY: `x` holds `x.len()` values.
        let (name, status) = unsafe {
            match &self.fmu.api {
                Api::V2(a) => (
                    "fmi2SetContinuousStates",
                    (me2(a).set_continuous_states)(self.handle, x.as_ptr(), x.len()),
                ),
                Api::V3(a) => (
                    "fmi3SetContinuousStates",
                    (me3(a).set_continuous_states)(self.handle, x.as_ptr(), x.len()),
                ),
            }
        };
        self.check(name, status)
    }

    /// Model exchange: `GetContinuousStates`.
    pub fn get_states(&mut self, x: &mut [f64]) -> Result<(), FmuError> {
        self.read_vector(
            x,
            |a, h, p, n| unsafe { (me2(a).get_continuous_states)(h, p, n) },
            |a, h, p, n| unsafe { (me3(a).get_continuous_states)(h, p, n) },
            ["fmi2GetContinuousStates", "fmi3GetContinuousStates"],
        )
    }

    /// Model exchange: `GetDerivatives` (2.0) / `GetContinuousStateDerivatives` (3.0).
    pub fn get_derivatives(&mut self, dx: &mut [f64]) -> Result<(), FmuError> {
        self.read_vector(
            dx,
            |a, h, p, n| unsafe { (me2(a).get_derivatives)(h, p, n) },
            |a, h, p, n| unsafe { (me3(a).get_derivatives)(h, p, n) },
            ["fmi2GetDerivatives", "fmi3GetContinuousStateDerivatives"],
        )
    }

    /// Model exchange: `GetEventIndicators`.
    pub fn get_event_indicators(&mut self, z: &mut [f64]) -> Result<(), FmuError> {
        self.read_vector(
            z,
            |a, h, p, n| unsafe { (me2(a).get_event_indicators)(h, p, n) },
            |a, h, p, n| unsafe { (me3(a).get_event_indicators)(h, p, n) },
            ["fmi2GetEventIndicators", "fmi3GetEventIndicators"],
        )
    }

    /// One vector getter of either version (the closures make the unsafe call on `out`).
    fn read_vector(
        &mut self,
        out: &mut [f64],
        v2: impl Fn(&fmi2::Api, *mut c_void, *mut f64, usize) -> c_int,
        v3: impl Fn(&fmi3::Api, *mut c_void, *mut f64, usize) -> c_int,
        names: [&str; 2],
    ) -> Result<(), FmuError> {
        if out.is_empty() {
            return Ok(());
        }
        let (name, status) = match &self.fmu.api {
            Api::V2(a) => (names[0], v2(a, self.handle, out.as_mut_ptr(), out.len())),
            Api::V3(a) => (names[1], v3(a, self.handle, out.as_mut_ptr(), out.len())),
        };
        self.check(name, status)
    }

    /// Model exchange: `CompletedIntegratorStep`; returns (enter event mode, terminate).
    pub fn completed_integrator_step(&mut self) -> Result<(bool, bool), FmuError> {
        match &self.fmu.api {
            Api::V2(a) => {
                let (mut event, mut terminate) = (0, 0);
                // SAFETY: a live instance; valid out-pointers.
                let s = unsafe {
                    (me2(a).completed_integrator_step)(self.handle, 1, &mut event, &mut terminate)
                };
                self.check("fmi2CompletedIntegratorStep", s)?;
                Ok((event != 0, terminate != 0))
            }
            Api::V3(a) => {
                let (mut event, mut terminate) = (false, false);
                // SAFETY: a live instance; valid out-pointers.
                let s = unsafe {
                    (me3(a).completed_integrator_step)(
                        self.handle,
                        true,
                        &mut event,
                        &mut terminate,
                    )
                };
                self.check("fmi3CompletedIntegratorStep", s)?;
                Ok((event, terminate))
            }
        }
    }

    /// Co-simulation: one communication step from `t` of length `h`; returns whether the FMU
    /// asks to terminate.
    pub fn do_step(&mut self, t: f64, h: f64) -> Result<bool, FmuError> {
        match &self.fmu.api {
            Api::V2(a) => {
                // SAFETY: a live co-simulation instance.
                let s = unsafe { (a.do_step.expect("loaded"))(self.handle, t, h, 1) };
                self.check("fmi2DoStep", s)?;
                Ok(false)
            }
            Api::V3(a) => {
                let (mut event, mut terminate, mut early) = (false, false, false);
                let mut last = 0.0;
                // SAFETY: a live co-simulation instance; valid out-pointers.
                let s = unsafe {
                    (a.do_step.expect("loaded"))(
                        self.handle,
                        t,
                        h,
                        true,
                        &mut event,
                        &mut terminate,
                        &mut early,
                        &mut last,
                    )
                };
                self.check("fmi3DoStep", s)?;
                Ok(terminate)
            }
        }
    }
}

/// An RFC 8089 `file:` URI of an absolute path, every byte outside the unreserved set and `/`
/// percent-encoded.
fn file_uri(path: &std::path::Path) -> String {
    let mut uri = String::from("file://");
    for b in path.to_string_lossy().bytes() {
        if b.is_ascii_alphanumeric() || b"-._~/".contains(&b) {
            uri.push(b as char);
        } else {
            uri.push_str(&format!("%{b:02X}"));
        }
    }
    uri
}

fn me2(a: &fmi2::Api) -> &fmi2::ModelExchangeApi {
    a.me.as_ref().expect("a model-exchange instance")
}

fn me3(a: &fmi3::Api) -> &fmi3::ModelExchangeApi {
    a.me.as_ref().expect("a model-exchange instance")
}

impl Drop for Instance {
    fn drop(&mut self) {
        if !self.handle.is_null() {
            // SAFETY: the handle is live; terminate (ignoring its status) before freeing, as
            // the state machines of both versions allow after initialization unless a call
            // failed (then only freeing is allowed).
            unsafe {
                match &self.fmu.api {
                    Api::V2(a) => {
                        if self.initialized && !self.failed.get() {
                            (a.terminate)(self.handle);
                        }
                        (a.free_instance)(self.handle);
                    }
                    Api::V3(a) => {
                        if self.initialized && !self.failed.get() {
                            (a.terminate)(self.handle);
                        }
                        (a.free_instance)(self.handle);
                    }
                }
            }
            self.handle = std::ptr::null_mut();
        }
        // SAFETY: made by `Box::into_raw` in `new`; the instance that used them is freed.
        unsafe {
            drop(Box::from_raw(self.log));
            if !self.callbacks.is_null() {
                drop(Box::from_raw(self.callbacks));
            }
        }
        if let Some(id) = self.only_once.take() {
            ONLY_ONCE
                .lock()
                .unwrap_or_else(|e| e.into_inner())
                .remove(&id);
        }
    }
}
