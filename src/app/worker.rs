//! Planning off the UI thread. Each request plans a clone of the scene on its own thread, so
//! edits made meanwhile cannot touch it, and the result carries the revision it was made for.
//!
//! The search publishes its counters to a [`Progress`] the window polls each frame.
//!
//! Cancelling (or a new request) forgets the running request and asks its search to stop; its
//! thread ends soon after (shortening and smoothing are not interrupted), and its result is
//! dropped; the window returns at once. Live requests (an obstacle being dragged) queue behind
//! a running live request, the latest replacing any queued one, so at most one live plan runs
//! at a time.

use std::sync::Arc;
use std::sync::mpsc::{Receiver, Sender, channel};
use std::time::{Duration, Instant};

use super::state::PlanView;
use crate::plan::{Progress, ProgressSnapshot};
use crate::scene::Scene;

pub struct Job {
    pub scene: Scene,
    /// The request's number (see `PlanView::number`).
    pub number: u64,
    pub revision: u64,
    pub live: bool,
}

struct Running {
    id: u64,
    started: Instant,
    live: bool,
    progress: Arc<Progress>,
}

pub struct Worker {
    ctx: egui::Context,
    tx: Sender<(u64, PlanView)>,
    rx: Receiver<(u64, PlanView)>,
    next_id: u64,
    running: Option<Running>,
    queued: Option<Job>,
}

impl Worker {
    /// `ctx` is woken when a result arrives.
    pub fn new(ctx: egui::Context) -> Self {
        let (tx, rx) = channel();
        Self {
            ctx,
            tx,
            rx,
            next_id: 0,
            running: None,
            queued: None,
        }
    }

    /// Starts `job`; a live job waits for a running live one (latest wins), anything else
    /// abandons what is running.
    pub fn request(&mut self, job: Job) -> Result<(), String> {
        match &self.running {
            Some(running) if running.live && job.live => {
                self.queued = Some(job);
                Ok(())
            }
            _ => {
                self.queued = None;
                self.spawn(job)
            }
        }
    }

    /// Forgets the running and queued requests (see the module comment).
    pub fn cancel(&mut self) {
        self.forget_running();
        self.queued = None;
    }

    fn forget_running(&mut self) {
        if let Some(running) = self.running.take() {
            running.progress.cancel();
        }
    }

    /// How long the current request has been running, and whether it is live.
    pub fn busy(&self) -> Option<(Duration, bool)> {
        self.running.as_ref().map(|r| (r.started.elapsed(), r.live))
    }

    /// The running request's search counters so far.
    pub fn progress(&self) -> Option<ProgressSnapshot> {
        self.running.as_ref().map(|r| r.progress.snapshot())
    }

    /// The result of the current request once it is done; stale results are dropped.
    pub fn poll(&mut self) -> Option<PlanView> {
        let mut done = None;
        while let Ok((id, view)) = self.rx.try_recv() {
            if self.running.as_ref().is_some_and(|r| r.id == id) {
                self.running = None;
                done = Some(view);
            }
        }
        if done.is_some()
            && let Some(next) = self.queued.take()
        {
            // A failed spawn only loses an intermediate live plan; the next drag retries.
            let _ = self.spawn(next);
        }
        done
    }

    fn spawn(&mut self, job: Job) -> Result<(), String> {
        let id = self.next_id;
        self.next_id += 1;
        self.forget_running();
        let progress = Arc::new(Progress::default());
        self.running = Some(Running {
            id,
            started: Instant::now(),
            live: job.live,
            progress: progress.clone(),
        });
        let tx = self.tx.clone();
        let ctx = self.ctx.clone();
        let spawned = std::thread::Builder::new()
            .name("armviz planner".into())
            .spawn(move || {
                let view =
                    PlanView::compute(job.scene, job.number, job.revision, job.live, &progress);
                // The window may have closed meanwhile; then nobody wants the result.
                if tx.send((id, view)).is_ok() {
                    ctx.request_repaint();
                }
            });
        if let Err(e) = spawned {
            self.running = None;
            return Err(format!("cannot start the planner thread: {e}"));
        }
        Ok(())
    }
}
