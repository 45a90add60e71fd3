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

/// One tool's background work and its last answer: the running job (at most one), the result,
/// and the document revision the result was computed for. Every tool keeps its work in one, so
/// starting, polling, waiting, cancelling and telling a stale answer work the same everywhere.
#[derive(Debug)]
pub struct JobSlot<T> {
    job: Option<Job<T>>,
    result: Option<Result<T, String>>,
    revision: u64,
    /// The running work checks the cancel flag and answers with what it has (else a cancel
    /// abandons it).
    stoppable: bool,
}

/// A copy holds the last answer and its revision, never the running work: an offscreen copy of
/// the workbench draws what the window shows and starts nothing.
impl<T: Clone> Clone for JobSlot<T> {
    fn clone(&self) -> Self {
        JobSlot { job: None, result: self.result.clone(), revision: self.revision, stoppable: self.stoppable }
    }
}

impl<T> Default for JobSlot<T> {
    fn default() -> Self {
        JobSlot { job: None, result: None, revision: 0, stoppable: false }
    }
}

impl<T: Send + 'static> JobSlot<T> {
    /// Starts `work` that does not look at the cancel flag (see [`Job::spawn`]): a cancel
    /// abandons it. A job still running is dropped; the last result stays until the new one.
    pub fn start(
        &mut self,
        label: impl Into<String>,
        revision: u64,
        total: usize,
        work: impl FnOnce(&JobContext) -> Result<T, String> + Send + 'static,
    ) {
        self.job = Some(Job::spawn(label, revision, total, work));
        self.stoppable = false;
    }

    /// Starts `work` that checks [`JobContext::is_cancelled`] and then answers with what it has
    /// (the best so far, or an error saying it was cancelled): a cancel waits for that answer.
    pub fn start_stoppable(
        &mut self,
        label: impl Into<String>,
        revision: u64,
        total: usize,
        work: impl FnOnce(&JobContext) -> Result<T, String> + Send + 'static,
    ) {
        self.start(label, revision, total, work);
        self.stoppable = true;
    }
}

impl<T> JobSlot<T> {
    /// Takes the finished job's answer in: `true` once, when a new result has arrived.
    pub fn poll(&mut self) -> bool {
        let Some(r) = self.job.as_ref().and_then(Job::poll) else { return false };
        if let Some(j) = self.job.take() {
            self.revision = j.revision();
        }
        self.result = Some(r);
        true
    }

    /// Blocks until the running job (if any) has answered, and takes its answer in.
    pub fn wait(&mut self) -> bool {
        if let Some(j) = self.job.take() {
            self.revision = j.revision();
            self.result = Some(j.wait());
            return true;
        }
        false
    }

    /// Stops the running job, the one way for every tool: work that checks the flag is told to
    /// stop and answers with what it has; other work is abandoned (its answer dropped, the last
    /// result kept).
    pub fn cancel(&mut self) {
        match &self.job {
            Some(j) if self.stoppable => j.cancel(),
            _ => self.job = None,
        }
    }

    /// The answer holds for `revision` too (it was applied, and that is the new revision).
    pub fn renew(&mut self, revision: u64) {
        if self.result.is_some() {
            self.revision = revision;
        }
    }

    /// Drops the job and the result (a new document).
    pub fn clear(&mut self) {
        self.job = None;
        self.result = None;
        self.revision = 0;
    }

    pub fn is_running(&self) -> bool {
        self.job.is_some()
    }

    pub fn job(&self) -> Option<&Job<T>> {
        self.job.as_ref()
    }

    /// The last answer, with the revision it is for.
    pub fn result(&self) -> Option<&Result<T, String>> {
        self.result.as_ref()
    }

    /// The last answer where it succeeded.
    pub fn ok(&self) -> Option<&T> {
        self.result.as_ref().and_then(|r| r.as_ref().ok())
    }

    /// Takes the answer out (it is then gone).
    pub fn take_result(&mut self) -> Option<Result<T, String>> {
        self.result.take()
    }

    /// Sets an answer computed elsewhere, for `revision`.
    pub fn set_result(&mut self, result: Result<T, String>, revision: u64) {
        self.result = Some(result);
        self.revision = revision;
    }

    /// The document revision the result is for.
    pub fn revision(&self) -> u64 {
        self.revision
    }

    /// Whether there is a result and it is for another revision than `current`.
    pub fn is_stale(&self, current: u64) -> bool {
        self.result.is_some() && self.revision != current
    }

    /// (done, total, seconds) of the running job.
    pub fn progress(&self) -> Option<(usize, usize, f64)> {
        self.job.as_ref().map(|j| {
            let s = j.status();
            (s.done, s.total, s.elapsed_s)
        })
    }

    pub fn status(&self) -> Option<JobStatus> {
        self.job.as_ref().map(Job::status)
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

    #[test]
    fn a_slot_keeps_the_answer_and_its_revision_and_cancels_one_way() {
        let mut slot: JobSlot<u32> = JobSlot::default();
        assert!(!slot.poll() && !slot.is_running() && slot.result().is_none());
        slot.start("first", 3, 0, |_| Ok(1));
        assert!(slot.is_running());
        assert!(slot.wait());
        assert_eq!(slot.ok(), Some(&1));
        assert_eq!(slot.revision(), 3);
        assert!(slot.is_stale(4) && !slot.is_stale(3));
        // A cancelled job leaves the last answer; its own is dropped.
        slot.start("second", 5, 0, |ctx| {
            while !ctx.is_cancelled() {
                std::thread::sleep(std::time::Duration::from_millis(1));
            }
            Ok(2)
        });
        slot.cancel();
        assert!(!slot.is_running() && !slot.wait());
        assert_eq!(slot.ok(), Some(&1));
        // Stoppable work answers with what it has.
        slot.start_stoppable("third", 6, 0, |ctx| {
            while !ctx.is_cancelled() {
                std::thread::sleep(std::time::Duration::from_millis(1));
            }
            Ok(3)
        });
        slot.cancel();
        assert!(slot.is_running() && slot.wait());
        assert_eq!((slot.ok(), slot.revision()), (Some(&3), 6));
        slot.clear();
        assert!(slot.result().is_none() && !slot.is_stale(0));
    }
}
