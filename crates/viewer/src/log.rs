//! The log panel's messages and the frame statistics.

use std::collections::VecDeque;

/// One message of the log panel.
#[derive(Debug, Clone, PartialEq)]
pub struct LogEntry {
    /// Seconds since the viewer started.
    pub time: f64,
    /// Whether it reports a failure.
    pub error: bool,
    /// The text.
    pub text: String,
}

/// The newest messages (older ones fall off).
#[derive(Debug, Default)]
pub struct Log {
    entries: VecDeque<LogEntry>,
}

const KEEP: usize = 500;

impl Log {
    /// Adds a message (also sent to `tracing`, where `-v` or `FERROMOL_LOG` shows it).
    pub fn push(&mut self, time: f64, error: bool, text: impl Into<String>) {
        let text = text.into();
        if error {
            tracing::warn!("viewer: {text}");
        } else {
            tracing::info!("viewer: {text}");
        }
        if self.entries.len() == KEEP {
            self.entries.pop_front();
        }
        self.entries.push_back(LogEntry { time, error, text });
    }

    /// Messages, oldest first.
    pub fn entries(&self) -> impl Iterator<Item = &LogEntry> {
        self.entries.iter()
    }

    /// The newest error, if any.
    pub fn last_error(&self) -> Option<&LogEntry> {
        self.entries.iter().rev().find(|e| e.error)
    }
}

/// Moving averages of frame times.
#[derive(Debug, Default, Clone, Copy)]
pub struct FrameStats {
    /// UI frame time on the CPU, ms.
    pub ui_ms: f64,
    /// 3D view frame wall time on the render thread (CPU side, GPU wait included), ms.
    pub render_ms: f64,
    /// GPU time of the whole 3D frame, ms (where the device takes timestamps).
    pub gpu_ms: Option<f64>,
}

impl FrameStats {
    /// The status-bar line: CPU times of the UI and the 3D frame, and the GPU frame time
    /// (`n/a` without timestamp queries).
    pub fn label(&self) -> String {
        let gpu = self
            .gpu_ms
            .map_or_else(|| "n/a".to_string(), |g| format!("{g:.1} ms"));
        format!(
            "CPU: UI {:.1} ms · view {:.1} ms · GPU frame {gpu}",
            self.ui_ms, self.render_ms
        )
    }

    /// Folds a new UI frame time in (exponential average).
    pub fn add_ui(&mut self, ms: f64) {
        self.ui_ms = if self.ui_ms == 0.0 {
            ms
        } else {
            0.9 * self.ui_ms + 0.1 * ms
        };
    }
}
