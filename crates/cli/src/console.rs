//! The terminal console of `sandslug sweep` and `sandslug paper`: one progress line (points
//! done, running, ETA).
//!
//! Each point prints its summary. With several points running at once those would fight over
//! the terminal, so while a sweep runs on a terminal (stderr is a TTY, Unix) the process's
//! stdout and stderr are pointed at `DIR/sweep.log` and the sweep draws its single line on the
//! terminal it kept; both are put back when the sweep ends. Off a terminal nothing is
//! redirected: each point's output goes where it always goes and the sweep prints one line per
//! finished point ([`study::sweep::console::Plain`]).

use std::fs::File;
use std::io::{IsTerminal, Write};
use std::path::Path;
use std::sync::Mutex;
use study::sweep::console::Console;

/// The sweep's view of the terminal.
pub struct Terminal {
    term: Mutex<Option<File>>,
    #[cfg(unix)]
    saved: Option<(i32, i32)>,
    status_shown: Mutex<bool>,
}

impl Terminal {
    /// A console that never redirects (lines go to stderr).
    pub fn plain() -> Terminal {
        Terminal {
            term: Mutex::new(None),
            #[cfg(unix)]
            saved: None,
            status_shown: Mutex::new(false),
        }
    }

    /// On a terminal, redirect stdout and stderr to `log` (appending) and keep the terminal
    /// for the progress line; otherwise [`Terminal::plain`].
    pub fn start(log: &Path) -> Terminal {
        if !std::io::stderr().is_terminal() {
            return Terminal::plain();
        }
        #[cfg(unix)]
        {
            use std::os::fd::{AsRawFd, FromRawFd};
            let Ok(logf) = std::fs::OpenOptions::new()
                .create(true)
                .append(true)
                .open(log)
            else {
                return Terminal::plain();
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
                    return Terminal::plain();
                }
                if libc::dup2(logf.as_raw_fd(), 1) < 0 || libc::dup2(logf.as_raw_fd(), 2) < 0 {
                    libc::dup2(out, 1);
                    libc::dup2(err, 2);
                    libc::close(out);
                    libc::close(err);
                    libc::close(term);
                    return Terminal::plain();
                }
                Terminal {
                    term: Mutex::new(Some(File::from_raw_fd(term))),
                    saved: Some((out, err)),
                    status_shown: Mutex::new(false),
                }
            }
        }
        #[cfg(not(unix))]
        {
            let _ = log;
            Terminal::plain()
        }
    }
}

impl Console for Terminal {
    /// True when the progress line is drawn on a terminal.
    fn is_terminal(&self) -> bool {
        self.term.lock().map(|t| t.is_some()).unwrap_or(false)
    }

    /// A permanent line (on the terminal above the progress line, else on stderr).
    fn line(&self, text: &str) {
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
    fn status(&self, text: &str) {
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
    fn clear(&self) {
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

impl Drop for Terminal {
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

/// The console of a sweep or paper run whose output may go to `log`.
pub fn start(log: &Path) -> Box<dyn Console> {
    Box::new(Terminal::start(log))
}
