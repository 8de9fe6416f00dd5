//! Calling Python from inside a Rust computation that runs without the GIL:
//! the first error of a Python callable is kept in an [`ErrorSlot`] and the
//! computation is stopped at the next progress check by unwinding with
//! [`Abort`], which [`guarded`] catches; and the single-threaded rayon pool
//! that runs computations with Python callables one cell at a time.

use std::panic::{catch_unwind, resume_unwind, AssertUnwindSafe};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Mutex;

use pyo3::prelude::*;

/// The first error raised by a Python callable during a computation.
#[derive(Debug, Default)]
pub struct ErrorSlot {
    set: AtomicBool,
    error: Mutex<Option<PyErr>>,
}

impl ErrorSlot {
    /// Keeps `e` unless an earlier error is already kept.
    pub fn set(&self, e: PyErr) {
        let mut slot = self.error.lock().unwrap_or_else(|p| p.into_inner());
        if slot.is_none() {
            *slot = Some(e);
            self.set.store(true, Ordering::Release);
        }
    }

    /// Whether an error is kept (cheap: one atomic load).
    pub fn is_set(&self) -> bool {
        self.set.load(Ordering::Acquire)
    }

    /// Takes the kept error, if any.
    pub fn take(&self) -> Option<PyErr> {
        self.set.store(false, Ordering::Release);
        self.error.lock().unwrap_or_else(|p| p.into_inner()).take()
    }
}

/// The unwinding payload that stops a run early (an error in a callable,
/// Ctrl-C, or an exception from the progress callback). Raised with
/// [`resume_unwind`], which does not run the panic hook: nothing is printed.
pub struct Abort;

/// Stops the enclosing [`guarded`] computation.
pub fn abort() -> ! {
    resume_unwind(Box::new(Abort))
}

/// Runs `f`, returning `None` when it was stopped by [`abort`]; any other
/// panic propagates (PyO3 turns it into a `PanicException`).
pub fn guarded<T>(f: impl FnOnce() -> T) -> Option<T> {
    match catch_unwind(AssertUnwindSafe(f)) {
        Ok(v) => Some(v),
        Err(payload) if payload.is::<Abort>() => None,
        Err(payload) => resume_unwind(payload),
    }
}

thread_local! {
    /// A one-thread rayon pool whose only thread is this one (built once per
    /// thread; rayon keeps such a pool's registry for the thread's lifetime).
    static SEQUENTIAL: Option<rayon::ThreadPool> = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .use_current_thread()
        .build()
        .ok();
}

/// Runs `f` with the core's parallel loops on the calling thread alone when
/// `sequential` (Python callables take the GIL for every call, so more
/// threads would only queue for it), else on the global pool. The calling
/// thread stays the one running `f`, so `Python::check_signals` still sees
/// Ctrl-C on the main thread. Results are the same either way: the core's
/// parallel loops do not depend on the number of threads.
pub fn with_threads<T: Send>(sequential: bool, f: impl FnOnce() -> T + Send) -> T {
    if !sequential {
        return f();
    }
    SEQUENTIAL.with(|pool| match pool {
        Some(pool) => pool.install(f),
        None => f(),
    })
}
