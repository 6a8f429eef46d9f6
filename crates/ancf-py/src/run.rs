//! What the long calls share: the GIL released for the run, Ctrl-C seen every step, the
//! Python callback that watches (and may stop) a run, and the end of a run as a result or an
//! error carrying the partial result.
//!
//! A run executes with the GIL released (`Python::detach`); its observer re-acquires the GIL
//! for a moment every step to run the pending signal handlers (`Python::check_signals`, so
//! Ctrl-C raises `KeyboardInterrupt` there) and to call the callback. Either one stops the run
//! by returning `AncfError::Interrupted` to the core, which ends the integration at once; the
//! [`Stop`] recorded here says why, so the binding can tell a requested stop (a normal result)
//! from Ctrl-C (`ancf.RunInterrupted` with `.partial`) and from a failing callback (its own
//! exception, also with `.partial`). The static Newton has no observer: it runs on a worker
//! thread with a cancel token (model.rs `cancellable_static`).

use ancf_core::AncfError;
use pyo3::exceptions::PyKeyboardInterrupt;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::cell::RefCell;
use std::sync::mpsc;
use std::sync::Mutex;
use std::time::Duration;

use crate::error;

thread_local! {
    /// This thread's one-thread rayon pool (see [`inline_rayon`]); kept for the thread's life.
    static INLINE_POOL: RefCell<Option<rayon::ThreadPool>> = const { RefCell::new(None) };
}

/// With one rayon thread (`RAYON_NUM_THREADS=1`, as a study's workers and its sequence run),
/// make the calling thread the worker of a pool of its own, so the core's parallel loops run
/// inline on it (issue 22 point 5). Without this a thread that is not a rayon worker hands
/// every parallel loop to the global pool's one thread and sleeps until it is done: a
/// futex wake-up and wait per loop (several per Newton iteration: each colour of the
/// assembly, the energies), which cost most when the machine is otherwise idle (the woken
/// thread's core has to be woken, on a VM a halted vCPU) and under load (the pool thread waits
/// for a time slice). With more threads nothing changes (the global pool does the work).
/// Once per thread; a no-op on a thread that is already a worker of some pool, and with
/// `ANCF_INLINE_RAYON=0` in the environment (the hand-off kept, for `scripts/bench_study.py
/// --ab`).
pub fn inline_rayon() {
    if rayon::current_thread_index().is_some()
        || std::env::var_os("ANCF_INLINE_RAYON").is_some_and(|v| v == "0")
        || rayon::current_num_threads() != 1
    {
        return;
    }
    INLINE_POOL.with(|p| {
        let mut p = p.borrow_mut();
        if p.is_none() {
            // fails only if the thread is already in a pool (checked above): then leave it
            *p = rayon::ThreadPoolBuilder::new()
                .num_threads(1)
                .use_current_thread()
                .build()
                .ok();
        }
    });
}

/// Whether rayon's parallel loops run on this thread itself ([`inline_rayon`] took effect, or
/// the thread is a pool worker of one thread): `ancf._ancf._rayon_inline()`, for the test
/// that the study's runs do not hand their loops to another thread.
#[pyfunction]
pub fn _rayon_inline() -> bool {
    rayon::current_thread_index().is_some() && rayon::current_num_threads() == 1
}

/// Why a run stopped before its end.
pub enum Stop {
    /// The callback returned a true value: the result so far is returned normally.
    Callback,
    /// Ctrl-C (a `KeyboardInterrupt` from the signal handlers).
    Interrupt,
    /// The callback raised (the exception is re-raised with the partial result).
    Raised(PyErr),
}

/// The per-step watch of a run: signal checks and the optional callback. Shared by the run's
/// observer and its stop hook (hence `&self` and a mutex: the run executes without the GIL, so
/// what it holds must be `Send`).
pub struct Watch {
    callback: Option<Py<PyAny>>,
    /// Why the run stopped early, once it did.
    stop: Mutex<Option<Stop>>,
}

impl Watch {
    pub fn new(callback: Option<Py<PyAny>>) -> Self {
        Self {
            callback,
            stop: Mutex::new(None),
        }
    }

    /// Whether a callback was given (the step information is built only then).
    pub fn has_callback(&self) -> bool {
        self.callback.is_some()
    }

    /// Why the run stopped early (None: it did not, or the core failed on its own).
    pub fn into_stop(self) -> Option<Stop> {
        self.stop.into_inner().unwrap_or_else(|p| p.into_inner())
    }

    fn record(&self, stop: Stop) {
        let mut s = self.stop.lock().unwrap_or_else(|p| p.into_inner());
        if s.is_none() {
            *s = Some(stop);
        }
    }

    fn classify(e: PyErr) -> Stop {
        if Python::attach(|py| e.is_instance_of::<PyKeyboardInterrupt>(py)) {
            Stop::Interrupt
        } else {
            Stop::Raised(e)
        }
    }

    /// Run the pending signal handlers (a stop hook for runs that ask after every step):
    /// true when Ctrl-C (or a handler's exception) asks the run to stop.
    pub fn signalled(&self) -> bool {
        match Python::attach(|py| py.check_signals()) {
            Ok(()) => false,
            Err(e) => {
                self.record(Self::classify(e));
                true
            }
        }
    }

    /// One step, called from the run's observer without the GIL: check the signals, then call
    /// the callback with the dict `info(py)` builds. `Err(Interrupted)` stops the core's run.
    pub fn step(
        &self,
        info: impl FnOnce(Python<'_>) -> PyResult<Bound<'_, PyDict>>,
    ) -> ancf_core::Result<()> {
        let callback = self.callback.as_ref();
        let outcome = Python::attach(|py| -> PyResult<bool> {
            py.check_signals()?;
            let Some(cb) = callback else {
                return Ok(false);
            };
            let ret = cb.bind(py).call1((info(py)?,))?;
            ret.is_truthy()
        });
        let stop = match outcome {
            Ok(false) => return Ok(()),
            Ok(true) => Stop::Callback,
            Err(e) => Self::classify(e),
        };
        self.record(stop);
        Err(AncfError::Interrupted("the run was stopped".into()))
    }
}

/// The end of a run that did not finish: `Ok(status)` ("stopped") when the callback asked for
/// it, else the Python error carrying `partial` (status "interrupted" or "failed" set on it):
/// `ancf.RunInterrupted` on Ctrl-C, the callback's own exception, or the core's error.
pub fn unfinished<'py>(
    py: Python<'py>,
    stop: Option<Stop>,
    core_error: AncfError,
    partial: &Bound<'py, PyDict>,
    at: &str,
) -> PyResult<&'static str> {
    let (err, status) = match stop {
        Some(Stop::Callback) => return Ok("stopped"),
        Some(Stop::Interrupt) => (
            error::to_py(
                py,
                AncfError::Interrupted(format!(
                    "run interrupted (Ctrl-C) {at}; the result up to there is on .partial"
                )),
            ),
            "interrupted",
        ),
        Some(Stop::Raised(e)) => (e, "failed"),
        None => (error::to_py(py, core_error), "failed"),
    };
    set_status(partial, status)?;
    // best effort: some exception types do not take attributes
    let _ = err.value(py).setattr("partial", partial);
    Err(err)
}

/// `status` into the result's summary (and the result itself), as an `ancf.Status` (a `str`
/// equal to its aliases: "ok" and "completed" for "finished").
pub fn set_status(out: &Bound<'_, PyDict>, status: &str) -> PyResult<()> {
    let word = out
        .py()
        .import("ancf._status")?
        .getattr("Status")?
        .call1((status,))?;
    out.set_item("status", &word)?;
    if let Some(s) = out.get_item("summary")? {
        s.set_item("status", &word)?;
    }
    Ok(())
}

/// Run `f` on a worker thread with the GIL released, checking the signals every 50 ms: Ctrl-C
/// returns `ancf.RunInterrupted` at once. For calls without an observer or cancel token (a
/// scene's static run): the abandoned worker runs to its end in the background and its
/// result is dropped.
pub fn interruptible<T: Send + 'static>(
    py: Python<'_>,
    what: &str,
    f: impl FnOnce() -> T + Send + 'static,
) -> PyResult<T> {
    let (tx, rx) = mpsc::channel();
    std::thread::Builder::new()
        .name(format!("ancf {what}"))
        .spawn(move || {
            // the receiver is gone after an interrupt: nobody wants the result then
            let _ = tx.send(f());
        })
        .map_err(|e| error::input_error(py, format!("cannot start the {what} thread: {e}")))?;
    py.detach(move || loop {
        match rx.recv_timeout(Duration::from_millis(50)) {
            Ok(v) => return Ok(v),
            Err(mpsc::RecvTimeoutError::Timeout) => Python::attach(|py| py.check_signals())
                .map_err(|e| {
                    Python::attach(|py| {
                        if e.is_instance_of::<PyKeyboardInterrupt>(py) {
                            error::to_py(
                                py,
                                AncfError::Interrupted(format!("{what} interrupted (Ctrl-C)")),
                            )
                        } else {
                            e
                        }
                    })
                })?,
            Err(mpsc::RecvTimeoutError::Disconnected) => {
                return Err(Python::attach(|py| {
                    error::to_py(
                        py,
                        AncfError::Convergence(format!(
                            "the {what} thread stopped without a result (an internal error)"
                        )),
                    )
                }))
            }
        }
    })
}
