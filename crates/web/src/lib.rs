//! `ferromol serve` and `ferromol console`: a WebSocket server that runs the module graph and
//! streams its scene to browsers in the protocol of `ferromol-protocol`, and the remote
//! console that sends Lua to a running server.

pub mod console;
pub mod diff;
pub mod params;
pub mod pick;
pub mod server;
pub mod session;

pub use console::{run_console, ConsoleError};
pub use server::{serve, ServeConfig};
pub use session::{start, SessionHandle};

use std::net::SocketAddr;

/// Why the server could not run.
#[derive(Debug, thiserror::Error)]
pub enum WebError {
    /// Binding or serving the address failed.
    #[error("cannot serve on {0}: {1}")]
    Bind(SocketAddr, #[source] std::io::Error),
    /// A non-loopback address without a token.
    #[error("binding {0} exposes the graph beyond this machine: give a --token")]
    TokenRequired(SocketAddr),
    /// The session (graph thread) could not start.
    #[error("{0}")]
    Session(String),
}
