//! SIGINT / SIGTERM during a run: the first signal asks the run to stop after the current step
//! (the run writes that step's row and `summary.json` with `"status": "interrupted"`), a second
//! one ends the process at once (the exit code of the signal, as a shell reports it).

use signal_hook::consts::{SIGINT, SIGTERM};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::Arc;

/// The handlers of one run, removed again when dropped (so `run_cli` called from a host
/// process, e.g. Python, leaves the host's handlers as they were).
pub(crate) struct StopSignals {
    requested: Arc<AtomicBool>,
    code: Arc<AtomicUsize>,
    ids: Vec<signal_hook::SigId>,
}

impl StopSignals {
    /// Install the handlers. If the platform refuses one, that signal keeps its default action
    /// (the run then ends as before, without a summary) and the run goes on.
    pub(crate) fn install() -> Self {
        let requested = Arc::new(AtomicBool::new(false));
        let code = Arc::new(AtomicUsize::new(0));
        let mut ids = Vec::new();
        for (sig, exit) in [(SIGINT, 130), (SIGTERM, 143)] {
            // order matters: the shutdown handler runs first and sees whether an earlier
            // signal already asked to stop
            let steps = [
                signal_hook::flag::register_conditional_shutdown(sig, exit, requested.clone()),
                signal_hook::flag::register_usize(sig, code.clone(), exit as usize),
                signal_hook::flag::register(sig, requested.clone()),
            ];
            ids.extend(steps.into_iter().flatten());
        }
        StopSignals {
            requested,
            code,
            ids,
        }
    }

    /// Whether a signal asked the run to stop.
    pub(crate) fn requested(&self) -> bool {
        self.requested.load(Ordering::SeqCst)
    }

    /// The exit code for the signal received (130 for SIGINT, 143 for SIGTERM).
    pub(crate) fn exit_code(&self) -> i32 {
        match self.code.load(Ordering::SeqCst) {
            0 => 130,
            c => c as i32,
        }
    }
}

impl StopSignals {
    /// For a stage that cannot stop between steps (a static solve): a watcher thread that, on
    /// the first signal, runs `on_signal(exit code)` (writes the summary) and ends the process
    /// with the signal's exit code. The watcher ends when the returned guard is dropped.
    pub(crate) fn exit_on_signal(
        &self,
        on_signal: impl FnOnce(i32) + Send + 'static,
    ) -> WatcherGuard {
        let (requested, code) = (self.requested.clone(), self.code.clone());
        let done = Arc::new(AtomicBool::new(false));
        let finished = done.clone();
        std::thread::spawn(move || {
            while !finished.load(Ordering::SeqCst) {
                if requested.load(Ordering::SeqCst) {
                    let c = match code.load(Ordering::SeqCst) {
                        0 => 130,
                        c => c as i32,
                    };
                    on_signal(c);
                    std::process::exit(c);
                }
                std::thread::sleep(std::time::Duration::from_millis(20));
            }
        });
        WatcherGuard(done)
    }
}

/// Stops the watcher of [`StopSignals::exit_on_signal`] when dropped.
pub(crate) struct WatcherGuard(Arc<AtomicBool>);

impl Drop for WatcherGuard {
    fn drop(&mut self) {
        self.0.store(true, Ordering::SeqCst);
    }
}

impl Drop for StopSignals {
    fn drop(&mut self) {
        for id in self.ids.drain(..) {
            signal_hook::low_level::unregister(id);
        }
    }
}
