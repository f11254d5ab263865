//! The top-level error of lvwind's commands, and the exit codes the binary maps it to.

use thiserror::Error;

/// An error of a command: bad input (exit code 2) or a failure during the run (exit code 1).
#[derive(Debug, Error)]
pub enum Error {
    /// A wind profile file is unreadable or malformed.
    #[error(transparent)]
    Profile(#[from] ProfileError),
    /// Any other bad input: a vehicle file, an option value, a missing path.
    #[error("{0}")]
    Input(String),
    /// A failure during the run: divergence, an altitude outside the atmosphere, a failed write.
    #[error("{0}")]
    Run(String),
}

impl Error {
    /// The process exit code: 2 for bad input, 1 for a failure during the run.
    pub fn exit_code(&self) -> i32 {
        match self {
            Error::Profile(_) | Error::Input(_) => 2,
            Error::Run(_) => 1,
        }
    }
}

/// The result type of lvwind's commands.
pub type Result<T> = std::result::Result<T, Error>;

/// An error in a profile file, naming the file and (where there is one) the line.
#[derive(Debug, Clone, PartialEq)]
pub struct ProfileError {
    /// The file, as given by the user.
    pub path: String,
    /// The 1-based line number of the problem, if it is on a line.
    pub line: Option<u64>,
    /// What is wrong, in words.
    pub message: String,
}

impl std::fmt::Display for ProfileError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.line {
            Some(l) => write!(f, "{}:{}: {}", self.path, l, self.message),
            None => write!(f, "{}: {}", self.path, self.message),
        }
    }
}

impl std::error::Error for ProfileError {}
