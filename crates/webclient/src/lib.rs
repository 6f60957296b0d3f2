//! ferromol's browser client. The same [`ferromol_render::Renderer`] as the desktop, on a
//! `<canvas>` through WebGPU where the browser offers it and WebGL2 otherwise, fed by the
//! scene protocol of `ferromol-protocol` over the page's WebSocket.
//!
//! The browser-independent parts (the client's scene copy and what each message changes,
//! the orbit camera) are plain Rust and tested natively; `web` holds the wasm-bindgen
//! surface that the page's JavaScript drives.

pub mod orbit;
pub mod state;

#[cfg(target_arch = "wasm32")]
pub mod web;

pub use orbit::Orbit;
pub use state::{ClientState, Update};
