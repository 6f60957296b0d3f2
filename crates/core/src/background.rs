//! Long computations off the pulling thread, with the last good payload served meanwhile.

use crate::version::Versioned;
use std::sync::{Arc, Condvar, Mutex};
use std::time::{Duration, Instant};

/// Tells frontends that something finished in the background and a new frame is worth drawing.
#[derive(Debug, Clone, Default)]
pub struct Notifier {
    inner: Arc<(Mutex<u64>, Condvar)>,
}

impl Notifier {
    /// Records a change and wakes waiters.
    pub fn notify(&self) {
        let (count, cv) = &*self.inner;
        *count.lock().unwrap_or_else(|p| p.into_inner()) += 1;
        cv.notify_all();
    }

    /// The number of changes so far.
    pub fn count(&self) -> u64 {
        *self.inner.0.lock().unwrap_or_else(|p| p.into_inner())
    }

    /// Waits until the count exceeds `seen` or `timeout` passes; returns the count.
    pub fn wait_past(&self, seen: u64, timeout: Duration) -> u64 {
        let (count, cv) = &*self.inner;
        let deadline = Instant::now() + timeout;
        let mut c = count.lock().unwrap_or_else(|p| p.into_inner());
        while *c <= seen {
            let left = deadline.saturating_duration_since(Instant::now());
            if left.is_zero() {
                break;
            }
            c = cv
                .wait_timeout(c, left)
                .unwrap_or_else(|p| p.into_inner())
                .0;
        }
        *c
    }
}

/// What [`Background::poll`] found.
#[derive(Debug)]
pub enum BackgroundStatus<T> {
    /// The payload for the asked key is ready.
    Ready(Versioned<T>),
    /// A job for the asked key is running; the last good payload (if any) is given meanwhile.
    Pending(Option<Versioned<T>>),
    /// The job for the asked key failed; the last good payload (if any) is given meanwhile.
    Failed(String, Option<Versioned<T>>),
}

struct State<T> {
    good: Option<(u64, Versioned<T>)>,
    running: Option<u64>,
    failed: Option<(u64, String)>,
}

/// A module's handle on one background computation keyed like a [`crate::Memo`].
pub struct Background<T> {
    state: Arc<Mutex<State<T>>>,
}

impl<T> Default for Background<T> {
    fn default() -> Self {
        Background {
            state: Arc::new(Mutex::new(State {
                good: None,
                running: None,
                failed: None,
            })),
        }
    }
}

impl<T: Send + Sync + 'static> Background<T> {
    /// Returns the payload for `key` if it is ready; otherwise makes sure a job computing it runs
    /// on its own thread (started from `job` unless one for `key` is running) and returns the
    /// last good payload. `notifier` is told when the job ends, so a frontend can pull again.
    pub fn poll(
        &self,
        key: u64,
        frame: u32,
        notifier: &Notifier,
        job: impl FnOnce() -> Result<T, String> + Send + 'static,
    ) -> BackgroundStatus<T> {
        let mut s = self.state.lock().unwrap_or_else(|p| p.into_inner());
        let last = s.good.as_ref().map(|(_, v)| v.clone());
        if let Some((k, v)) = &s.good {
            if *k == key {
                return BackgroundStatus::Ready(v.clone());
            }
        }
        if let Some((k, msg)) = &s.failed {
            if *k == key {
                return BackgroundStatus::Failed(msg.clone(), last);
            }
        }
        if s.running != Some(key) {
            s.running = Some(key);
            let state = Arc::clone(&self.state);
            let notifier = notifier.clone();
            std::thread::Builder::new()
                .name("ferromol-background".into())
                .spawn(move || {
                    let result = std::panic::catch_unwind(std::panic::AssertUnwindSafe(job))
                        .unwrap_or_else(|_| Err("the computation panicked".into()));
                    let mut s = state.lock().unwrap_or_else(|p| p.into_inner());
                    // A newer request may have superseded this job; keep its result only if not.
                    if s.running == Some(key) {
                        s.running = None;
                        match result {
                            Ok(v) => s.good = Some((key, Versioned::fresh(v, frame))),
                            Err(e) => s.failed = Some((key, e)),
                        }
                    }
                    drop(s);
                    notifier.notify();
                })
                .expect("spawning a background thread");
        }
        BackgroundStatus::Pending(last)
    }

    /// Whether a job is running.
    pub fn is_running(&self) -> bool {
        self.state
            .lock()
            .unwrap_or_else(|p| p.into_inner())
            .running
            .is_some()
    }
}
