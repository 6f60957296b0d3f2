//! Errors of graph edits and of module computations.

use crate::param::ParamError;

/// An error a module reports while answering a request.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("module `::{module}`: {message}")]
pub struct ModuleError {
    /// Name of the module instance that failed.
    pub module: String,
    /// What went wrong.
    pub message: String,
}

impl ModuleError {
    /// An error of module `module`.
    pub fn new(module: impl Into<String>, message: impl ToString) -> Self {
        ModuleError {
            module: module.into(),
            message: message.to_string(),
        }
    }
}

/// An error of a graph edit, lookup or validation.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum GraphError {
    /// No module type of that name is registered.
    #[error("unknown module type `{0}` (`ferromol modules` lists them)")]
    UnknownModuleType(String),
    /// No call type of that name is registered.
    #[error("unknown call type `{0}` (`ferromol modules` lists them)")]
    UnknownCallType(String),
    /// A module of that name exists already.
    #[error("a module named `::{0}` exists already")]
    DuplicateModule(String),
    /// A module name that is not a plain identifier.
    #[error("invalid module name `{0}`: use letters, digits, `_` and `-`, optionally after `::`")]
    InvalidName(String),
    /// No module of that name.
    #[error("no module named `::{0}`")]
    NoSuchModule(String),
    /// No slot of that name on the module.
    #[error(
        "module `::{module}` ({module_type}) has no {direction} slot `{slot}`; it has: {available}"
    )]
    NoSuchSlot {
        /// Module name.
        module: String,
        /// Module type.
        module_type: String,
        /// `caller` or `callee`.
        direction: &'static str,
        /// The slot asked for.
        slot: String,
        /// The slots it has.
        available: String,
    },
    /// A slot path that is not `::module::slot`.
    #[error("`{0}` is not a slot path of the form `::module::slot`")]
    BadSlotPath(String),
    /// Slots of different call types (or not of the named call).
    #[error(
        "cannot connect `{caller}` ({caller_type}) to `{callee}` ({callee_type}) with a {call}: the call types differ"
    )]
    CallMismatch {
        /// Call type named in the request.
        call: String,
        /// Caller slot path.
        caller: String,
        /// Its call type.
        caller_type: String,
        /// Callee slot path.
        callee: String,
        /// Its call type.
        callee_type: String,
    },
    /// The caller slot already has a call.
    #[error("caller slot `{0}` is connected already; delete that call first")]
    AlreadyConnected(String),
    /// The connection would make the graph cyclic.
    #[error("connecting `{caller}` to `{callee}` would make a cycle")]
    Cycle {
        /// Caller slot path.
        caller: String,
        /// Callee slot path.
        callee: String,
    },
    /// No call between those slots.
    #[error("no call from `{caller}` to `{callee}`")]
    NoSuchCall {
        /// Caller slot path.
        caller: String,
        /// Callee slot path.
        callee: String,
    },
    /// No parameter of that name.
    #[error("no parameter `{0}`")]
    NoSuchParam(String),
    /// A parameter value was rejected.
    #[error("`{path}`: {source}")]
    Param {
        /// Full parameter path.
        path: String,
        /// Why.
        source: ParamError,
    },
    /// Validation found problems (each line names one).
    #[error("the graph is not complete:\n  {}", .0.join("\n  "))]
    Invalid(Vec<String>),
    /// A module failed while being evaluated.
    #[error(transparent)]
    Module(#[from] ModuleError),
    /// The module type is no view.
    #[error("`{0}` is not a view module type")]
    NotAView(String),
    /// A slot's call type cannot be pulled from a script.
    #[error("`{slot}` is a {call}, which scripts cannot pull (only data calls)")]
    NotPullable {
        /// Slot path.
        slot: String,
        /// Its call type.
        call: String,
    },
}
