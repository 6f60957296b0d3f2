//! What a module sees while it answers a request: its inputs, its parameters, helpers.

use crate::background::Notifier;
use crate::call::{DataCall, Extent, FrameRequest, GetData, GetExtent, Intent};
use crate::error::ModuleError;
use crate::graph::{Graph, ModuleId};
use crate::module::{CallerSlot, Param, ParamType};
use crate::param::ParamValue;
use crate::version::Versioned;

/// A module's view of the graph during one request. Cheap to copy and shareable across threads.
#[derive(Clone, Copy)]
pub struct Context<'g> {
    graph: &'g Graph,
    module: ModuleId,
}

impl<'g> Context<'g> {
    pub(crate) fn new(graph: &'g Graph, module: ModuleId) -> Self {
        Context { graph, module }
    }

    /// Name of the module being asked.
    pub fn module_name(&self) -> &str {
        self.graph.name(self.module)
    }

    /// An error attributed to this module.
    pub fn error(&self, message: impl ToString) -> ModuleError {
        ModuleError::new(self.module_name(), message)
    }

    /// Whether a caller slot is connected.
    pub fn is_connected<C>(&self, slot: &CallerSlot<C>) -> bool {
        self.graph.instance(self.module).inputs[slot.index].is_some()
    }

    /// Asks the module connected to `slot` for intent `I`. Fails when the slot is unconnected.
    pub fn pull<I: Intent>(
        &self,
        slot: &CallerSlot<I::Call>,
        request: I::Request,
    ) -> Result<I::Response, ModuleError> {
        let inst = self.graph.instance(self.module);
        let (target, callee) = inst.inputs[slot.index].ok_or_else(|| {
            self.error(format!(
                "caller slot `{}` is not connected",
                inst.info.callers[slot.index].name
            ))
        })?;
        self.graph.invoke::<I>(target, callee, request)
    }

    /// The payload of a data call for a frame.
    pub fn data<C: DataCall>(
        &self,
        slot: &CallerSlot<C>,
        frame: u32,
    ) -> Result<Versioned<C::Data>, ModuleError> {
        self.pull::<GetData<C>>(slot, FrameRequest { frame })
    }

    /// The extent (frame count, bounds) of a data call for a frame.
    pub fn extent<C: DataCall>(
        &self,
        slot: &CallerSlot<C>,
        frame: u32,
    ) -> Result<Extent, ModuleError> {
        self.pull::<GetExtent<C>>(slot, FrameRequest { frame })
    }

    /// Runs two computations (typically pulls of independent inputs) concurrently.
    pub fn join<A: Send, B: Send>(
        &self,
        a: impl FnOnce(Context<'g>) -> A + Send,
        b: impl FnOnce(Context<'g>) -> B + Send,
    ) -> (A, B) {
        let ctx = *self;
        // Plain OS threads, not a work-stealing pool: a stolen task must never wait on a module
        // lock held further up its own thread's stack.
        std::thread::scope(|s| {
            let hb = s.spawn(move || b(ctx));
            let ra = a(ctx);
            let rb = hb.join().unwrap_or_else(|p| std::panic::resume_unwind(p));
            (ra, rb)
        })
    }

    /// Runs several computations concurrently, one thread each, returning results in order.
    pub fn join_all<R: Send>(
        &self,
        jobs: Vec<Box<dyn FnOnce(Context<'g>) -> R + Send + 'g>>,
    ) -> Vec<R> {
        let ctx = *self;
        std::thread::scope(|s| {
            let handles: Vec<_> = jobs
                .into_iter()
                .map(|job| s.spawn(move || job(ctx)))
                .collect();
            handles
                .into_iter()
                .map(|h| h.join().unwrap_or_else(|p| std::panic::resume_unwind(p)))
                .collect()
        })
    }

    fn with_params<R>(&self, f: impl FnOnce(&crate::param::ParamStore) -> R) -> R {
        let store = self
            .graph
            .instance(self.module)
            .params
            .read()
            .unwrap_or_else(|p| p.into_inner());
        f(&store)
    }

    /// The current value of one of this module's parameters.
    pub fn param<T: ParamType>(&self, p: &Param<T>) -> T {
        self.with_params(|s| T::from_value(s.value(p.index)))
    }

    /// Generation of the newest change to any of this module's parameters.
    pub fn params_generation(&self) -> u64 {
        self.with_params(|s| s.generation())
    }

    /// Generation of the newest change to this module's parameters outside the groups
    /// `skip` (name prefixes such as `marking::`): what a module keys its output on when some
    /// of its parameters are read by frontends, not by its own computation.
    pub fn params_generation_except(&self, skip: &[&str]) -> u64 {
        self.with_params(|s| {
            (0..s.specs().len())
                .filter(|&i| !skip.iter().any(|g| s.specs()[i].name.starts_with(g)))
                .map(|i| s.changed_at(i))
                .max()
                .unwrap_or(0)
        })
    }

    /// Generation at which one parameter last changed (0 = never).
    pub fn changed_at<T>(&self, p: &Param<T>) -> u64 {
        self.with_params(|s| s.changed_at(p.index))
    }

    /// Sets one of this module's own parameters (e.g. a loader reporting what it found).
    pub fn set_param(
        &self,
        p: &Param<impl ParamType>,
        value: ParamValue,
    ) -> Result<bool, ModuleError> {
        let mut store = self
            .graph
            .instance(self.module)
            .params
            .write()
            .unwrap_or_else(|p| p.into_inner());
        store.set(p.index, value).map_err(|e| self.error(e))
    }

    /// The graph's notifier, for background jobs to announce results.
    pub fn notifier(&self) -> &Notifier {
        self.graph.notifier()
    }
}
