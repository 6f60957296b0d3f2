//! The viewer's worker threads: one owns the graph, one owns the GPU renderer.

pub mod graph_thread;
pub mod render_thread;

pub use render_thread::Waker;
