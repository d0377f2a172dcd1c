//! Standard output that survives its reader going away.
//!
//! `smasim simulate --json | head -c 10` closes the pipe while smasim still writes, and `println!`
//! panics on the error (exit 101). Every command therefore prints through [`out!`] and
//! [`outln!`], which write to the locked stdout and keep the first error instead of panicking:
//! after it nothing more is written, the command carries on (its output set is still committed),
//! and `main` asks [`finish`] at the end: a closed pipe ends the run quietly with the command's own
//! status, any other error (a full disk behind `> file`) is reported with exit status 1.
//!
//! A `println!` left elsewhere is caught by [`install_panic_hook`]: its "failed printing to
//! stdout" panic on a closed pipe prints nothing, and `main` turns it into exit status 0.

use std::io::{self, Write};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Mutex;

/// The first error writing to stdout; once set, nothing more is written.
static ERROR: Mutex<Option<io::Error>> = Mutex::new(None);
/// A `println!` elsewhere panicked on a closed pipe.
static PANICKED_ON_PIPE: AtomicBool = AtomicBool::new(false);

/// `print!` that keeps a write error for [`finish`] instead of panicking.
macro_rules! out {
    ($($arg:tt)*) => {
        $crate::stdout::write_fmt(format_args!($($arg)*))
    };
}

/// `println!` that keeps a write error for [`finish`] instead of panicking.
macro_rules! outln {
    () => {
        $crate::stdout::write_fmt(format_args!("\n"))
    };
    ($($arg:tt)*) => {
        $crate::stdout::write_fmt(format_args!("{}\n", format_args!($($arg)*)))
    };
}

/// Writes to the locked stdout unless an earlier write failed; keeps the first error.
pub fn write_fmt(args: std::fmt::Arguments) {
    write_with(|w| w.write_fmt(args));
}

/// Writes bytes to the locked stdout unless an earlier write failed; keeps the first error.
pub fn write_bytes(bytes: &[u8]) {
    write_with(|w| w.write_all(bytes));
}

fn write_with(f: impl FnOnce(&mut io::StdoutLock<'static>) -> io::Result<()>) {
    let mut error = ERROR.lock().unwrap_or_else(|e| e.into_inner());
    if error.is_some() {
        return;
    }
    let mut lock = io::stdout().lock();
    if let Err(e) = f(&mut lock) {
        *error = Some(e);
    }
}

/// What became of stdout once the command is done (flushing what is buffered first): `Ok` when
/// everything was written or the reader closed the pipe, the error otherwise.
pub fn finish() -> io::Result<()> {
    write_with(|w| w.flush());
    match ERROR.lock().unwrap_or_else(|e| e.into_inner()).take() {
        Some(e) if e.kind() != io::ErrorKind::BrokenPipe => Err(e),
        _ => Ok(()),
    }
}

/// Whether a panic was a `println!` on a closed pipe (silenced by the hook).
pub fn panicked_on_closed_pipe() -> bool {
    PANICKED_ON_PIPE.load(Ordering::SeqCst)
}

/// Silences the panic of a `println!` into a closed pipe ("failed printing to stdout: Broken
/// pipe …"); every other panic goes to the default hook.
pub fn install_panic_hook() {
    let default = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        let payload = info.payload();
        let text = payload
            .downcast_ref::<String>()
            .map(String::as_str)
            .or_else(|| payload.downcast_ref::<&str>().copied())
            .unwrap_or("");
        if is_closed_pipe_panic(text) {
            PANICKED_ON_PIPE.store(true, Ordering::SeqCst);
        } else {
            default(info);
        }
    }));
}

/// Whether a panic message is the standard library's for a print to stdout whose pipe is closed:
/// "failed printing to stdout: " and the operating system's text of an error of kind BrokenPipe
/// (EPIPE on unix; ERROR_BROKEN_PIPE or ERROR_NO_DATA on Windows).
fn is_closed_pipe_panic(text: &str) -> bool {
    let Some(rest) = text.strip_prefix("failed printing to stdout: ") else {
        return false;
    };
    [32, 109, 232]
        .into_iter()
        .map(io::Error::from_raw_os_error)
        .filter(|e| e.kind() == io::ErrorKind::BrokenPipe)
        .any(|e| rest == e.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[cfg(unix)]
    #[test]
    fn the_closed_pipe_panic_is_recognised_and_nothing_else() {
        let pipe = io::Error::from_raw_os_error(32); // EPIPE
        assert!(is_closed_pipe_panic(&format!(
            "failed printing to stdout: {pipe}"
        )));
        let full = io::Error::from_raw_os_error(28); // ENOSPC on unix
        assert!(!is_closed_pipe_panic(&format!(
            "failed printing to stdout: {full}"
        )));
        assert!(!is_closed_pipe_panic(&format!(
            "failed printing to stderr: {pipe}"
        )));
        assert!(!is_closed_pipe_panic("index out of bounds"));
    }
}
