//! ferromol's framework: a graph of modules joined by typed calls, pulled by its sinks.
//!
//! After MegaMol's module/call/parameter triad, with typed ports:
//! - a [`Module`] declares caller slots (what it consumes), callee slots (what it offers,
//!   one handler per [`Intent`] of the slot's [`CallType`]) and typed parameters;
//! - a [`Graph`] holds module instances and the calls between them, validates them, and lets a
//!   sink pull data through a [`Context`]; payloads travel as `Arc` with a [`Version`];
//! - every edit is a [`Command`], queued by scripts, GUIs and remote clients and applied
//!   between frames, so nothing races evaluation;
//! - a graph serialises to a Lua project ([`project`]).

pub mod background;
pub mod call;
pub mod command;
pub mod error;
pub mod graph;
pub mod module;
pub mod param;
pub mod project;
pub mod registry;
pub mod version;

mod context;

pub use background::{Background, BackgroundStatus, Notifier};
pub use call::{Aabb, CallType, DataCall, Extent, FrameRequest, GetData, GetExtent, Intent};
pub use command::{Command, CommandOutput, CommandQueue};
pub use context::Context;
pub use error::{GraphError, ModuleError};
pub use graph::{CallRecord, Graph, ModuleId};
pub use module::{
    CalleeSpec, CallerSlot, CallerSpec, Module, ModuleBuilder, ModuleInfo, ModuleType, Param,
};
pub use param::{
    Color, ParamError, ParamKind, ParamSpec, ParamValue, PathExistence, PathKind, TransferFunction,
};
pub use registry::{CallInfo, Registry};
pub use version::{key_of, Memo, Version, Versioned};
