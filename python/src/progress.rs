//! A [`Progress`] that calls a Python callable: `progress(message, done, total)`.
//!
//! The pipeline runs with the GIL released; each report re-attaches briefly to call the
//! callable. `total` is 0 while a stage has not said how many steps it has. An exception
//! raised by the callable is reported as unraisable (printed) and does not stop the work.

use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Mutex;

use gnathos_pipeline::{NoProgress, Progress};
use pyo3::prelude::*;

/// Forwards progress to a Python callable.
pub struct PyProgress {
    callback: Py<PyAny>,
    message: Mutex<String>,
    total: AtomicU64,
    done: AtomicU64,
}

impl PyProgress {
    fn call(&self) {
        let message = self.message.lock().map(|m| m.clone()).unwrap_or_default();
        let (done, total) = (
            self.done.load(Ordering::Relaxed),
            self.total.load(Ordering::Relaxed),
        );
        Python::attach(|py| {
            if let Err(e) = self.callback.bind(py).call1((message, done, total)) {
                e.write_unraisable(py, Some(self.callback.bind(py)));
            }
        });
    }
}

impl Progress for PyProgress {
    fn stage(&self, index: usize, count: usize, message: &str) {
        if let Ok(mut m) = self.message.lock() {
            *m = if count > 1 {
                format!("[{index}/{count}] {message}")
            } else {
                message.to_string()
            };
        }
        self.total.store(0, Ordering::Relaxed);
        self.done.store(0, Ordering::Relaxed);
        self.call();
    }
    fn set_len(&self, steps: u64) {
        self.total.store(steps, Ordering::Relaxed);
        self.done.store(0, Ordering::Relaxed);
        self.call();
    }
    fn inc(&self, steps: u64) {
        self.done.fetch_add(steps, Ordering::Relaxed);
        self.call();
    }
    fn finish(&self) {
        let total = self.total.load(Ordering::Relaxed);
        self.done.store(total, Ordering::Relaxed);
        self.call();
    }
}

/// The progress for an optional callable.
pub enum Reporter {
    /// No callable given.
    Silent(NoProgress),
    /// Calls the callable.
    Python(PyProgress),
}

impl Reporter {
    /// `None` → silent.
    pub fn new(callback: Option<Py<PyAny>>) -> Self {
        match callback {
            None => Reporter::Silent(NoProgress),
            Some(callback) => Reporter::Python(PyProgress {
                callback,
                message: Mutex::new(String::new()),
                total: AtomicU64::new(0),
                done: AtomicU64::new(0),
            }),
        }
    }

    /// As a `&dyn Progress`.
    pub fn as_dyn(&self) -> &dyn Progress {
        match self {
            Reporter::Silent(p) => p,
            Reporter::Python(p) => p,
        }
    }
}
