//! Ctrl-C during a long native call: the work runs on a helper thread without the GIL while
//! the calling thread waits for it and checks for Python signals every [`SIGNAL_POLL`].
//!
//! Why a helper thread rather than a check inside the work: CPython runs signal handlers only
//! on its main thread (`check_signals` is a no-op elsewhere, e.g. on a sweep's rayon workers),
//! and a check from inside the work would have to re-acquire the GIL every few thousand
//! steps, which stalls the run for up to a switch interval (5 ms) whenever another Python
//! thread is busy. A flag set by a Python-level signal handler would not work either: that
//! handler only runs when the main thread runs bytecode, i.e. after the native call returns.
//! So the waiting thread takes the GIL briefly every 50 ms, lets `check_signals` run the
//! handlers (Python's default SIGINT handler raises `KeyboardInterrupt`; a handler that returns
//! normally lets the work go on), and on an exception sets an atomic flag that the work polls
//! every [`STOP_POLL_STEPS`] steps (a relaxed load: no cost, no change to any number), waits
//! for it to stop, and raises the exception. The work's result is then dropped.
//!
//! Work of fewer than [`INLINE_STEPS`] steps runs on the calling thread without a check: it
//! ends within milliseconds, about as soon as a check would come, and the helper thread's
//! start and hand-over (0.05–0.2 ms) would be a sizeable part of it.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{sync_channel, RecvTimeoutError};
use std::time::Duration;

use pyo3::exceptions::PyRuntimeError;
use pyo3::prelude::*;

use slidemode_sim::batch::RunHook;
use slidemode_sim::recorder::{RowSink, TimeSeries};

pub use slidemode_sim::recorder::STOP_POLL_STEPS;

/// How often the waiting thread checks for Python signals.
const SIGNAL_POLL: Duration = Duration::from_millis(50);

/// The helper thread's stack: the size of a main thread's (the work ran there before).
const WORK_STACK: usize = 8 << 20;

/// Steps (samples) from which work runs on a helper thread with the signal check: about
/// 10–30 ms of a typical loop.
pub const INLINE_STEPS: u64 = 1 << 16;

/// Runs `work` (which polls the flag it is given) without the GIL, on a helper thread when it
/// is `long` (at least [`INLINE_STEPS`] steps), raising the exception of a Python signal
/// handler (`KeyboardInterrupt` for Ctrl-C) as soon as one raises, once the work has stopped.
pub fn interruptible<T, F>(py: Python<'_>, long: bool, work: F) -> PyResult<T>
where
    T: Send,
    F: FnOnce(&AtomicBool) -> T + Send,
{
    let stop = AtomicBool::new(false);
    if !long {
        return Ok(py.detach(move || work(&stop)));
    }
    let stop = &stop;
    py.detach(move || {
        std::thread::scope(|scope| {
            let (done, finished) = sync_channel::<()>(1);
            let worker = std::thread::Builder::new()
                .name("slidemode-native".into())
                .stack_size(WORK_STACK)
                .spawn_scoped(scope, move || {
                    let out = work(stop);
                    // The receiver outlives the join below: this neither fails nor blocks.
                    let _ = done.send(());
                    out
                })
                .map_err(|e| PyRuntimeError::new_err(format!("cannot start a thread: {e}")))?;
            loop {
                match finished.recv_timeout(SIGNAL_POLL) {
                    // Done, or the work panicked (the join below re-raises the panic).
                    Ok(()) | Err(RecvTimeoutError::Disconnected) => break,
                    Err(RecvTimeoutError::Timeout) => {
                        if let Err(e) = Python::attach(|py| py.check_signals()) {
                            stop.store(true, Ordering::Relaxed);
                            // It stops within STOP_POLL_STEPS steps; its result is dropped.
                            let _ = worker.join();
                            return Err(e);
                        }
                    }
                }
            }
            match worker.join() {
                Ok(out) => Ok(out),
                Err(panic) => std::panic::resume_unwind(panic),
            }
        })
    })
}

/// A closed loop's record (`None`: metrics only) that stops the run when `stop` is set.
pub struct StopSink<'a> {
    pub series: Option<TimeSeries>,
    pub stop: &'a AtomicBool,
}

impl RowSink for StopSink<'_> {
    fn row(&mut self, row: &[f64]) {
        if let Some(s) = self.series.as_mut() {
            s.row(row);
        }
    }
    fn stop_requested(&self) -> bool {
        self.stop.load(Ordering::Relaxed)
    }
}

/// A sweep's hook that stops the batch when `stop` is set.
pub struct StopHook<'a>(pub &'a AtomicBool);

impl RunHook for StopHook<'_> {
    fn stop_requested(&self) -> bool {
        self.0.load(Ordering::Relaxed)
    }
}
