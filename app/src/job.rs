//! Background work: one [`Job`] type for every piece of work that runs off the UI thread
//! (solving, band import and fit, rig import, the subdivisions' workspace check).
//!
//! The work runs on its own thread and reports progress through an atomic the UI polls each
//! frame; it may check a cancel flag. A job knows the document revision it was started on (a
//! result for an edited document can be told apart), a label for the status bar, and when it
//! started. Cancelling a job that does not check the flag abandons it: its result is dropped.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::mpsc;
use std::time::Instant;

/// What the work sees: where to report progress and whether it was cancelled.
#[derive(Debug, Clone)]
pub struct JobContext {
    progress: Arc<AtomicUsize>,
    cancel: Arc<AtomicBool>,
}

impl JobContext {
    /// Reports `done` units of the job's total.
    pub fn set_progress(&self, done: usize) {
        self.progress.store(done, Ordering::Relaxed);
    }

    /// The progress counter itself, for core functions that take one.
    pub fn progress_counter(&self) -> Arc<AtomicUsize> {
        self.progress.clone()
    }

    /// The cancel flag itself, for core functions that take one.
    pub fn cancel_flag(&self) -> Arc<AtomicBool> {
        self.cancel.clone()
    }

    pub fn is_cancelled(&self) -> bool {
        self.cancel.load(Ordering::Relaxed)
    }
}

/// A piece of work on a worker thread, with its result of type `T` or an error message.
#[derive(Debug)]
pub struct Job<T> {
    label: String,
    revision: u64,
    started: Instant,
    total: usize,
    ctx: JobContext,
    rx: mpsc::Receiver<Result<T, String>>,
}

/// A job's state as the UI shows it.
#[derive(Debug, Clone, PartialEq)]
pub struct JobStatus {
    pub label: String,
    /// Units done and in all (total 0: not counted).
    pub done: usize,
    pub total: usize,
    pub elapsed_s: f64,
}

impl<T: Send + 'static> Job<T> {
    /// Starts `work` on a new thread. `total` is the number of progress units (0 when the work
    /// does not count), `revision` the document revision the work was started on.
    pub fn spawn(
        label: impl Into<String>,
        revision: u64,
        total: usize,
        work: impl FnOnce(&JobContext) -> Result<T, String> + Send + 'static,
    ) -> Job<T> {
        let ctx = JobContext { progress: Arc::new(AtomicUsize::new(0)), cancel: Arc::new(AtomicBool::new(false)) };
        let (tx, rx) = mpsc::channel();
        let worker = ctx.clone();
        // The one place a thread is started (clippy.toml disallows it everywhere else).
        #[allow(clippy::disallowed_methods)]
        std::thread::spawn(move || {
            let _ = tx.send(work(&worker));
        });
        Job { label: label.into(), revision, started: Instant::now(), total, ctx, rx }
    }
}

impl<T> Job<T> {
    /// The finished result, once: `None` while the work runs. A worker that died answers with
    /// an error naming the job.
    pub fn poll(&self) -> Option<Result<T, String>> {
        match self.rx.try_recv() {
            Ok(r) => Some(r),
            Err(mpsc::TryRecvError::Empty) => None,
            Err(mpsc::TryRecvError::Disconnected) => Some(Err(format!("{} stopped unexpectedly", self.label))),
        }
    }

    /// Blocks until the result is there (scripts, tests, headless rendering).
    pub fn wait(self) -> Result<T, String> {
        self.rx.recv().unwrap_or_else(|_| Err(format!("{} stopped unexpectedly", self.label)))
    }

    /// Asks the work to stop (work that checks [`JobContext::is_cancelled`] stops early).
    pub fn cancel(&self) {
        self.ctx.cancel.store(true, Ordering::Relaxed);
    }

    pub fn revision(&self) -> u64 {
        self.revision
    }

    pub fn label(&self) -> &str {
        &self.label
    }

    /// Units done (at most the total) and in all.
    pub fn progress(&self) -> (usize, usize) {
        let done = self.ctx.progress.load(Ordering::Relaxed);
        (if self.total > 0 { done.min(self.total) } else { done }, self.total)
    }

    pub fn status(&self) -> JobStatus {
        let (done, total) = self.progress();
        JobStatus { label: self.label.clone(), done, total, elapsed_s: self.started.elapsed().as_secs_f64() }
    }
}

impl<T> Drop for Job<T> {
    /// A job nobody waits for any more is told to stop.
    fn drop(&mut self) {
        self.cancel();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_job_reports_progress_its_result_and_cancellation() {
        let job = Job::spawn("counting", 7, 10, |ctx| {
            for i in 1..=10 {
                ctx.set_progress(i);
            }
            Ok(42)
        });
        assert_eq!(job.revision(), 7);
        assert_eq!(job.label(), "counting");
        let r = loop {
            if let Some(r) = job.poll() {
                break r;
            }
            std::thread::yield_now();
        };
        assert_eq!(r, Ok(42));
        assert_eq!(job.progress(), (10, 10));

        // Work that checks the flag stops when cancelled.
        let (tx, rx) = mpsc::channel::<()>();
        let job: Job<usize> = Job::spawn("waiting", 0, 0, move |ctx| {
            rx.recv().ok();
            if ctx.is_cancelled() { Err("cancelled".into()) } else { Ok(1) }
        });
        job.cancel();
        tx.send(()).unwrap();
        assert_eq!(job.wait(), Err("cancelled".to_string()));

        // A worker that panics is reported, not waited for forever.
        let job: Job<()> = Job::spawn("the doomed job", 0, 0, |_| panic!("boom"));
        let e = job.wait().unwrap_err();
        assert!(e.contains("the doomed job stopped unexpectedly"), "{e}");
    }
}
