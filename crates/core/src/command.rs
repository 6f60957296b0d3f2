//! Graph edits as commands, queued by any thread and applied between frames.

use crate::error::GraphError;
use crate::graph::Graph;
use std::collections::VecDeque;
use std::sync::mpsc;
use std::sync::{Arc, Mutex};

/// One edit of a graph.
#[derive(Debug, Clone, PartialEq)]
pub enum Command {
    /// Create a module (`mmCreateModule`).
    CreateModule {
        /// Module type name.
        type_name: String,
        /// Instance name.
        name: String,
    },
    /// Create a view module (`mmCreateView`).
    CreateView {
        /// Graph name.
        graph: String,
        /// Module type name.
        type_name: String,
        /// Instance name.
        name: String,
    },
    /// Delete a module and its calls (`mmDeleteModule`).
    DeleteModule {
        /// Instance name.
        name: String,
    },
    /// Rename a module (`mmRenameModule`).
    RenameModule {
        /// Current name.
        from: String,
        /// New name.
        to: String,
    },
    /// Connect a caller slot to a callee slot (`mmCreateCall`).
    Connect {
        /// Call type name.
        call: String,
        /// Caller slot path.
        caller: String,
        /// Callee slot path.
        callee: String,
    },
    /// Remove a call (`mmDeleteCall`).
    Disconnect {
        /// Caller slot path.
        caller: String,
        /// Callee slot path.
        callee: String,
    },
    /// Set a parameter from its string form (`mmSetParamValue`).
    SetParam {
        /// Full parameter path `::module::param`.
        path: String,
        /// Value in string form.
        value: String,
    },
}

/// What an applied command reports.
#[derive(Debug, Clone, PartialEq)]
pub enum CommandOutput {
    /// Done.
    Done,
    /// A parameter was set; whether its value changed.
    ParamSet {
        /// Whether the value differs from before.
        changed: bool,
    },
}

impl Graph {
    /// Applies one command now. Callers must hold the graph exclusively (between frames).
    pub fn apply(&mut self, command: Command) -> Result<CommandOutput, GraphError> {
        match command {
            Command::CreateModule { type_name, name } => self
                .create_module(&type_name, &name)
                .map(|_| CommandOutput::Done),
            Command::CreateView {
                graph,
                type_name,
                name,
            } => self
                .create_view(&graph, &type_name, &name)
                .map(|_| CommandOutput::Done),
            Command::DeleteModule { name } => {
                self.delete_module(&name).map(|_| CommandOutput::Done)
            }
            Command::RenameModule { from, to } => {
                self.rename_module(&from, &to).map(|_| CommandOutput::Done)
            }
            Command::Connect {
                call,
                caller,
                callee,
            } => self
                .connect(&call, &caller, &callee)
                .map(|_| CommandOutput::Done),
            Command::Disconnect { caller, callee } => self
                .disconnect(&caller, &callee)
                .map(|_| CommandOutput::Done),
            Command::SetParam { path, value } => self
                .set_param(&path, &value)
                .map(|changed| CommandOutput::ParamSet { changed }),
        }
    }

    /// Applies every queued command in order, answering each sender that asked for a reply.
    /// Returns how many commands were applied.
    pub fn apply_queued(&mut self, queue: &CommandQueue) -> usize {
        let pending: Vec<Queued> = queue.drain();
        let n = pending.len();
        for (command, reply) in pending {
            let result = self.apply(command);
            if let Err(e) = &result {
                tracing::warn!("queued graph command failed: {e}");
            }
            if let Some(tx) = reply {
                // The asker may have gone away; nothing to do then.
                let _ = tx.send(result);
            }
        }
        n
    }
}

type Reply = mpsc::Sender<Result<CommandOutput, GraphError>>;
type Queued = (Command, Option<Reply>);

/// A thread-safe queue of graph commands; clone it to hand to GUIs, scripts, network clients.
#[derive(Clone, Default)]
pub struct CommandQueue {
    inner: Arc<Mutex<VecDeque<Queued>>>,
}

impl CommandQueue {
    /// An empty queue.
    pub fn new() -> Self {
        Self::default()
    }

    /// Queues a command without waiting for its outcome.
    pub fn push(&self, command: Command) {
        self.lock().push_back((command, None));
    }

    /// Queues a command; the receiver gets its outcome once the graph owner applies it.
    pub fn push_with_reply(
        &self,
        command: Command,
    ) -> mpsc::Receiver<Result<CommandOutput, GraphError>> {
        let (tx, rx) = mpsc::channel();
        self.lock().push_back((command, Some(tx)));
        rx
    }

    /// Number of commands waiting.
    pub fn len(&self) -> usize {
        self.lock().len()
    }

    /// Whether no command is waiting.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    fn drain(&self) -> Vec<Queued> {
        self.lock().drain(..).collect()
    }

    fn lock(&self) -> std::sync::MutexGuard<'_, VecDeque<Queued>> {
        self.inner.lock().unwrap_or_else(|p| p.into_inner())
    }
}
