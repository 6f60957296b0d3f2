//! Exit codes: 1 for what the user can fix, 2 for ferromol's own faults.

/// Why a command failed.
pub enum Failure {
    /// Bad input, a failing script, a missing file: exit code 1.
    User(anyhow::Error),
    /// A bug or an environment fault ferromol cannot explain: exit code 2.
    #[allow(dead_code)]
    Internal(anyhow::Error),
}

impl<E: Into<anyhow::Error>> From<E> for Failure {
    fn from(e: E) -> Self {
        Failure::User(e.into())
    }
}

/// Result of a subcommand.
pub type CmdResult = Result<(), Failure>;
