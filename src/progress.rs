//! Progress of a long headless command on stderr. On a terminal one line is rewritten in place
//! at every update; otherwise (a script, a CI log, a pipe) a line is printed every few seconds
//! (`TAMSHY_PROGRESS_SECONDS`, default 5), so that a run which is slow or stuck is visible there.

use std::io::{IsTerminal, Write};
use std::time::{Duration, Instant};

/// Seconds between progress lines when stderr is not a terminal, unless
/// `TAMSHY_PROGRESS_SECONDS` sets another interval.
pub const LOG_INTERVAL: Duration = Duration::from_secs(5);

/// The interval between progress lines off a terminal: `TAMSHY_PROGRESS_SECONDS` when it is a
/// number of seconds in [0, 1e6] (anything else is said once and the default used).
fn log_interval() -> Duration {
    let Ok(text) = std::env::var("TAMSHY_PROGRESS_SECONDS") else { return LOG_INTERVAL };
    match text.trim().parse::<f64>() {
        Ok(seconds) if (0.0..=1e6).contains(&seconds) => Duration::from_secs_f64(seconds),
        _ => {
            eprintln!(
                "tamshy: warning: TAMSHY_PROGRESS_SECONDS = `{text}` is not a number of seconds in [0, 1e6]; \
                 progress lines come every {} s",
                LOG_INTERVAL.as_secs()
            );
            LOG_INTERVAL
        }
    }
}

pub struct Progress {
    terminal: bool,
    interval: Duration,
    /// When the last line was printed (off a terminal).
    last_line: Instant,
    /// Whether the terminal's line holds progress text that a plain print must clear first.
    line_shown: bool,
}

impl Progress {
    pub fn new() -> Self {
        Self {
            terminal: std::io::stderr().is_terminal(),
            interval: log_interval(),
            last_line: Instant::now(),
            line_shown: false,
        }
    }

    /// Shows `text()`: always on a terminal, at most once an interval elsewhere.
    pub fn update(&mut self, text: impl FnOnce() -> String) {
        if self.terminal {
            eprint!("\r\x1b[K{}", text());
            let _ = std::io::stderr().flush();
            self.line_shown = true;
        } else if self.last_line.elapsed() >= self.interval {
            eprintln!("progress: {}", text());
            self.last_line = Instant::now();
        }
    }

    /// Clears the terminal's progress line, before printing something else.
    pub fn clear(&mut self) {
        if self.line_shown {
            eprint!("\r\x1b[K");
            self.line_shown = false;
        }
    }

    /// Ends the terminal's progress line, leaving it on screen.
    pub fn finish(&mut self) {
        if self.line_shown {
            eprintln!();
            self.line_shown = false;
        }
    }
}

impl Default for Progress {
    fn default() -> Self {
        Self::new()
    }
}
