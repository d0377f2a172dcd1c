//! Library-wide error type. The command line maps `Input` to exit status 2 and everything else to 1.

use thiserror::Error;

/// What went wrong, by who is to blame.
#[derive(Debug, Error)]
pub enum Error {
    /// Bad usage or bad input: a malformed file, an impossible value (exit status 2).
    #[error("{0}")]
    Input(String),
    /// The run itself failed: no equilibrium, no convergence, no feasible design (exit status 1).
    #[error("{0}")]
    Run(String),
    /// Reading or writing a file failed (exit status 1).
    #[error("{path}: {source}")]
    Io {
        path: String,
        #[source]
        source: std::io::Error,
    },
}

impl Error {
    /// Exit status of the command line for this error: 2 for bad input, 1 otherwise.
    pub fn exit_code(&self) -> u8 {
        match self {
            Error::Input(_) => 2,
            _ => 1,
        }
    }
}

/// Result with the library's error.
pub type Result<T> = std::result::Result<T, Error>;
