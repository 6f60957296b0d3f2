//! Script errors, with the file and line where Lua knows them.

/// A failed script: the message reads `file:line: what went wrong` where the place is known.
#[derive(Debug, thiserror::Error)]
#[error("{message}")]
pub struct ScriptError {
    /// The message, starting with `file:line:` when the error comes from a script.
    pub message: String,
}

impl ScriptError {
    pub(crate) fn setup(e: mlua::Error) -> Self {
        ScriptError {
            message: format!("setting up Lua failed: {e}"),
        }
    }

    /// Turns a Lua error into a one-line message without Lua's decorations and tracebacks.
    pub(crate) fn from_lua(e: &mlua::Error) -> Self {
        ScriptError {
            message: lua_message(e),
        }
    }
}

pub(crate) fn lua_message(e: &mlua::Error) -> String {
    let strip = |m: &str| {
        m.split("\nstack traceback:")
            .next()
            .unwrap_or(m)
            .to_string()
    };
    match e {
        mlua::Error::SyntaxError { message, .. } => strip(message),
        mlua::Error::RuntimeError(m) => strip(m),
        mlua::Error::CallbackError { cause, .. } => lua_message(cause),
        mlua::Error::WithContext { context, cause } => format!("{context}: {}", lua_message(cause)),
        other => other.to_string(),
    }
}
