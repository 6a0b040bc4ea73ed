//! What a sweep shows on the terminal: one progress line (points done, running, ETA).
//!
//! Each point runs through `commands::execute`, which draws its own progress bar and prints
//! its summary. With several points running at once those would fight over the terminal, so
//! while a sweep runs on a terminal (stderr is a TTY, Unix) the process's stdout and stderr
//! are pointed at `DIR/sweep.log` and the sweep draws its single line on the terminal it
//! kept; both are put back when the sweep ends. Off a terminal nothing is redirected: each
//! point's output goes where it always goes and the sweep prints one line per finished point.

use std::fs::File;
use std::io::{IsTerminal, Write};
use std::path::Path;
use std::sync::Mutex;

/// The sweep's view of the terminal.
pub struct Console {
    term: Mutex<Option<File>>,
    #[cfg(unix)]
    saved: Option<(i32, i32)>,
    status_shown: Mutex<bool>,
}

impl Console {
    /// A console that never redirects (lines go to stderr).
    pub fn plain() -> Console {
        Console {
            term: Mutex::new(None),
            #[cfg(unix)]
            saved: None,
            status_shown: Mutex::new(false),
        }
    }

    /// On a terminal, redirect stdout and stderr to `log` (appending) and keep the terminal
    /// for the progress line; otherwise [`Console::plain`].
    pub fn start(log: &Path) -> Console {
        if !std::io::stderr().is_terminal() {
            return Console::plain();
        }
        #[cfg(unix)]
        {
            use std::os::fd::{AsRawFd, FromRawFd};
            let Ok(logf) = std::fs::OpenOptions::new()
                .create(true)
                .append(true)
                .open(log)
            else {
                return Console::plain();
            };
            let _ = std::io::stdout().flush();
            let _ = std::io::stderr().flush();
            // SAFETY: plain descriptor calls on descriptors this process owns; every result
            // is checked and the originals are restored in Drop.
            unsafe {
                let out = libc::dup(1);
                let err = libc::dup(2);
                let term = libc::dup(2);
                if out < 0 || err < 0 || term < 0 {
                    for fd in [out, err, term] {
                        if fd >= 0 {
                            libc::close(fd);
                        }
                    }
                    return Console::plain();
                }
                if libc::dup2(logf.as_raw_fd(), 1) < 0 || libc::dup2(logf.as_raw_fd(), 2) < 0 {
                    libc::dup2(out, 1);
                    libc::dup2(err, 2);
                    libc::close(out);
                    libc::close(err);
                    libc::close(term);
                    return Console::plain();
                }
                Console {
                    term: Mutex::new(Some(File::from_raw_fd(term))),
                    saved: Some((out, err)),
                    status_shown: Mutex::new(false),
                }
            }
        }
        #[cfg(not(unix))]
        {
            let _ = log;
            Console::plain()
        }
    }

    /// True when the progress line is drawn on a terminal.
    pub fn is_terminal(&self) -> bool {
        self.term.lock().map(|t| t.is_some()).unwrap_or(false)
    }

    /// A permanent line (on the terminal above the progress line, else on stderr).
    pub fn line(&self, text: &str) {
        let mut g = match self.term.lock() {
            Ok(g) => g,
            Err(p) => p.into_inner(),
        };
        match g.as_mut() {
            Some(t) => {
                let _ = write!(t, "\r\x1b[K{text}\n");
                let _ = t.flush();
                if let Ok(mut s) = self.status_shown.lock() {
                    *s = false;
                }
            }
            None => eprintln!("{text}"),
        }
    }

    /// Replace the progress line (terminal only).
    pub fn status(&self, text: &str) {
        let mut g = match self.term.lock() {
            Ok(g) => g,
            Err(p) => p.into_inner(),
        };
        if let Some(t) = g.as_mut() {
            let _ = write!(t, "\r\x1b[K{text}");
            let _ = t.flush();
            if let Ok(mut s) = self.status_shown.lock() {
                *s = true;
            }
        }
    }

    /// Clear the progress line.
    pub fn clear(&self) {
        let shown = self.status_shown.lock().map(|s| *s).unwrap_or(false);
        if shown {
            if let Ok(mut g) = self.term.lock() {
                if let Some(t) = g.as_mut() {
                    let _ = write!(t, "\r\x1b[K");
                    let _ = t.flush();
                }
            }
        }
    }
}

impl Drop for Console {
    fn drop(&mut self) {
        self.clear();
        #[cfg(unix)]
        if let Some((out, err)) = self.saved.take() {
            let _ = std::io::stdout().flush();
            let _ = std::io::stderr().flush();
            // SAFETY: restoring the descriptors duplicated in `start`.
            unsafe {
                libc::dup2(out, 1);
                libc::dup2(err, 2);
                libc::close(out);
                libc::close(err);
            }
        }
    }
}

/// `h:mm:ss`.
pub fn hms(secs: f64) -> String {
    if !secs.is_finite() || secs < 0.0 {
        return "?".into();
    }
    let s = secs.round() as u64;
    format!("{}:{:02}:{:02}", s / 3600, s / 60 % 60, s % 60)
}
