//! The module graph: instances, the calls between them, validation and evaluation entry points.

use crate::background::Notifier;
use crate::call::Intent;
use crate::context::Context;
use crate::error::{GraphError, ModuleError};
use crate::module::{Module, ModuleInfo};
use crate::param::{ParamSpec, ParamStore, ParamValue};
use crate::registry::Registry;
use std::any::{Any, TypeId};
use std::sync::{Arc, Mutex, RwLock};

/// Stable identity of a module instance within one graph (survives renames).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct ModuleId(pub(crate) u32);

pub(crate) struct Instance {
    pub(crate) name: String,
    pub(crate) info: Arc<ModuleInfo>,
    pub(crate) params: RwLock<ParamStore>,
    pub(crate) module: Mutex<Box<dyn Module>>,
    /// For each caller slot, the callee it is connected to.
    pub(crate) inputs: Vec<Option<(ModuleId, usize)>>,
    /// The graph name given by `mmCreateView`, for views.
    pub(crate) view_of: Option<String>,
}

/// A call between a caller slot and a callee slot.
#[derive(Debug, Clone, PartialEq)]
pub struct CallRecord {
    /// Call type name.
    pub call: &'static str,
    /// Caller module and slot index.
    pub caller: (ModuleId, usize),
    /// Callee module and slot index.
    pub callee: (ModuleId, usize),
}

/// A graph of module instances joined by typed calls.
pub struct Graph {
    registry: Arc<Registry>,
    slots: Vec<Option<Instance>>,
    calls: Vec<CallRecord>,
    notifier: Notifier,
}

/// Splits `::module::rest` (leading `::` optional) into module name and rest.
pub(crate) fn split_path(path: &str) -> Option<(&str, &str)> {
    let p = path.strip_prefix("::").unwrap_or(path);
    let (m, rest) = p.split_once("::")?;
    (!m.is_empty() && !rest.is_empty()).then_some((m, rest))
}

fn check_name(name: &str) -> Result<&str, GraphError> {
    let n = name.strip_prefix("::").unwrap_or(name);
    let ok = !n.is_empty()
        && n.chars()
            .next()
            .is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
        && n.chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-');
    if ok {
        Ok(n)
    } else {
        Err(GraphError::InvalidName(name.to_string()))
    }
}

impl Graph {
    /// An empty graph over the module and call types of `registry`.
    pub fn new(registry: Arc<Registry>) -> Self {
        Graph {
            registry,
            slots: Vec::new(),
            calls: Vec::new(),
            notifier: Notifier::default(),
        }
    }

    /// The registry this graph instantiates from.
    pub fn registry(&self) -> &Arc<Registry> {
        &self.registry
    }

    /// Told whenever background work finishes; frontends wait on it to redraw.
    pub fn notifier(&self) -> &Notifier {
        &self.notifier
    }

    pub(crate) fn instance(&self, id: ModuleId) -> &Instance {
        self.slots[id.0 as usize]
            .as_ref()
            .expect("module ids stay valid while in use")
    }

    fn instance_mut(&mut self, id: ModuleId) -> &mut Instance {
        self.slots[id.0 as usize]
            .as_mut()
            .expect("module ids stay valid while in use")
    }

    /// Module instances in creation order.
    pub fn module_ids(&self) -> impl Iterator<Item = ModuleId> + '_ {
        self.slots
            .iter()
            .enumerate()
            .filter(|(_, s)| s.is_some())
            .map(|(i, _)| ModuleId(i as u32))
    }

    /// Looks a module up by name (`::name` or `name`).
    pub fn find(&self, name: &str) -> Option<ModuleId> {
        let n = name.strip_prefix("::").unwrap_or(name);
        self.module_ids()
            .find(|id| self.instance(*id).name.eq_ignore_ascii_case(n))
    }

    fn require(&self, name: &str) -> Result<ModuleId, GraphError> {
        self.find(name).ok_or_else(|| {
            GraphError::NoSuchModule(name.strip_prefix("::").unwrap_or(name).to_string())
        })
    }

    /// Name of a module instance.
    pub fn name(&self, id: ModuleId) -> &str {
        &self.instance(id).name
    }

    /// Type information of a module instance.
    pub fn info(&self, id: ModuleId) -> &Arc<ModuleInfo> {
        &self.instance(id).info
    }

    /// The graph name a view was created under (`mmCreateView`), `None` for other modules.
    pub fn view_graph(&self, id: ModuleId) -> Option<&str> {
        self.instance(id).view_of.as_deref()
    }

    /// Creates a module of a registered type.
    pub fn create_module(&mut self, type_name: &str, name: &str) -> Result<ModuleId, GraphError> {
        self.create(type_name, name, None)
    }

    /// Creates a view module (a graph entry point) under a graph name, as `mmCreateView` does.
    pub fn create_view(
        &mut self,
        graph_name: &str,
        type_name: &str,
        name: &str,
    ) -> Result<ModuleId, GraphError> {
        let info = self.registry.require_module(type_name)?;
        if !info.is_view {
            return Err(GraphError::NotAView(info.name.to_string()));
        }
        self.create(type_name, name, Some(graph_name.to_string()))
    }

    fn create(
        &mut self,
        type_name: &str,
        name: &str,
        view_of: Option<String>,
    ) -> Result<ModuleId, GraphError> {
        let info = Arc::clone(self.registry.require_module(type_name)?);
        let name = check_name(name)?.to_string();
        if self.find(&name).is_some() {
            return Err(GraphError::DuplicateModule(name));
        }
        let module = (info.create)();
        let inst = Instance {
            name,
            params: RwLock::new(ParamStore::new(Arc::clone(&info.params))),
            module: Mutex::new(module),
            inputs: vec![None; info.callers.len()],
            info,
            view_of,
        };
        self.slots.push(Some(inst));
        tracing::debug!(module = %self.slots.last().and_then(|s| s.as_ref()).map(|i| i.name.as_str()).unwrap_or(""), "created module");
        Ok(ModuleId(self.slots.len() as u32 - 1))
    }

    /// Deletes a module and every call to or from it.
    pub fn delete_module(&mut self, name: &str) -> Result<(), GraphError> {
        let id = self.require(name)?;
        let doomed: Vec<CallRecord> = self
            .calls
            .iter()
            .filter(|c| c.caller.0 == id || c.callee.0 == id)
            .cloned()
            .collect();
        for c in doomed {
            self.remove_call(&c);
        }
        self.slots[id.0 as usize] = None;
        Ok(())
    }

    /// Renames a module; its calls and parameters follow.
    pub fn rename_module(&mut self, from: &str, to: &str) -> Result<(), GraphError> {
        let id = self.require(from)?;
        let to = check_name(to)?.to_string();
        if let Some(other) = self.find(&to) {
            if other != id {
                return Err(GraphError::DuplicateModule(to));
            }
        }
        self.instance_mut(id).name = to;
        Ok(())
    }

    fn resolve_slot(&self, path: &str, caller: bool) -> Result<(ModuleId, usize), GraphError> {
        let (m, slot) =
            split_path(path).ok_or_else(|| GraphError::BadSlotPath(path.to_string()))?;
        let id = self.require(m)?;
        let info = self.info(id);
        let idx = if caller {
            info.caller_index(slot)
        } else {
            info.callee_index(slot)
        };
        idx.map(|i| (id, i)).ok_or_else(|| {
            let names: Vec<&str> = if caller {
                info.callers.iter().map(|c| c.name).collect()
            } else {
                info.callees.iter().map(|c| c.name).collect()
            };
            GraphError::NoSuchSlot {
                module: self.name(id).to_string(),
                module_type: info.name.to_string(),
                direction: if caller { "caller" } else { "callee" },
                slot: slot.to_string(),
                available: if names.is_empty() {
                    "none".into()
                } else {
                    names.join(", ")
                },
            }
        })
    }

    /// The `::module::slot` path of a caller slot.
    pub fn caller_path(&self, (id, slot): (ModuleId, usize)) -> String {
        format!("::{}::{}", self.name(id), self.info(id).callers[slot].name)
    }

    /// The `::module::slot` path of a callee slot.
    pub fn callee_path(&self, (id, slot): (ModuleId, usize)) -> String {
        format!("::{}::{}", self.name(id), self.info(id).callees[slot].name)
    }

    /// Joins a caller slot to a callee slot with a call of type `call` (`mmCreateCall`).
    pub fn connect(&mut self, call: &str, caller: &str, callee: &str) -> Result<(), GraphError> {
        let call_info = self
            .registry
            .call(call)
            .ok_or_else(|| GraphError::UnknownCallType(call.to_string()))?;
        let call_id = call_info.type_id;
        let call_name = call_info.name;
        let from = self.resolve_slot(caller, true)?;
        let to = self.resolve_slot(callee, false)?;
        let from_spec = &self.info(from.0).callers[from.1];
        let to_spec = &self.info(to.0).callees[to.1];
        if from_spec.call_id != call_id || to_spec.call_id != call_id {
            return Err(GraphError::CallMismatch {
                call: call_name.to_string(),
                caller: self.caller_path(from),
                caller_type: from_spec.call.to_string(),
                callee: self.callee_path(to),
                callee_type: to_spec.call.to_string(),
            });
        }
        if self.instance(from.0).inputs[from.1].is_some() {
            return Err(GraphError::AlreadyConnected(self.caller_path(from)));
        }
        if from.0 == to.0 || self.depends_on(to.0, from.0) {
            return Err(GraphError::Cycle {
                caller: self.caller_path(from),
                callee: self.callee_path(to),
            });
        }
        self.instance_mut(from.0).inputs[from.1] = Some(to);
        self.calls.push(CallRecord {
            call: call_name,
            caller: from,
            callee: to,
        });
        Ok(())
    }

    /// Whether `a` pulls (directly or transitively) from `b`.
    fn depends_on(&self, a: ModuleId, b: ModuleId) -> bool {
        let mut stack = vec![a];
        let mut seen = vec![false; self.slots.len()];
        while let Some(m) = stack.pop() {
            if m == b {
                return true;
            }
            if std::mem::replace(&mut seen[m.0 as usize], true) {
                continue;
            }
            stack.extend(self.instance(m).inputs.iter().flatten().map(|(id, _)| *id));
        }
        false
    }

    /// Removes the call between two slots (`mmDeleteCall`).
    pub fn disconnect(&mut self, caller: &str, callee: &str) -> Result<(), GraphError> {
        let from = self.resolve_slot(caller, true)?;
        let to = self.resolve_slot(callee, false)?;
        let record = self
            .calls
            .iter()
            .find(|c| c.caller == from && c.callee == to)
            .cloned()
            .ok_or_else(|| GraphError::NoSuchCall {
                caller: caller.to_string(),
                callee: callee.to_string(),
            })?;
        self.remove_call(&record);
        Ok(())
    }

    fn remove_call(&mut self, record: &CallRecord) {
        self.calls.retain(|c| c != record);
        self.instance_mut(record.caller.0).inputs[record.caller.1] = None;
    }

    /// Every call, in creation order.
    pub fn calls(&self) -> &[CallRecord] {
        &self.calls
    }

    fn resolve_param(&self, path: &str) -> Result<(ModuleId, usize), GraphError> {
        let (m, p) = split_path(path).ok_or_else(|| GraphError::NoSuchParam(path.to_string()))?;
        let id = self
            .find(m)
            .ok_or_else(|| GraphError::NoSuchParam(path.to_string()))?;
        let idx = self
            .instance(id)
            .params
            .read()
            .unwrap_or_else(|p| p.into_inner())
            .index_of(p)
            .ok_or_else(|| GraphError::NoSuchParam(path.to_string()))?;
        Ok((id, idx))
    }

    /// Sets a parameter from its string form (`mmSetParamValue`); returns whether it changed.
    pub fn set_param(&mut self, path: &str, text: &str) -> Result<bool, GraphError> {
        let (id, idx) = self.resolve_param(path)?;
        let mut store = self
            .instance(id)
            .params
            .write()
            .unwrap_or_else(|p| p.into_inner());
        store
            .set_from_str(idx, text)
            .map_err(|source| GraphError::Param {
                path: path.to_string(),
                source,
            })
    }

    /// Sets a parameter to a typed value; returns whether it changed.
    pub fn set_param_value(&mut self, path: &str, value: ParamValue) -> Result<bool, GraphError> {
        let (id, idx) = self.resolve_param(path)?;
        let mut store = self
            .instance(id)
            .params
            .write()
            .unwrap_or_else(|p| p.into_inner());
        store.set(idx, value).map_err(|source| GraphError::Param {
            path: path.to_string(),
            source,
        })
    }

    /// A parameter's value in string form (`mmGetParamValue`).
    pub fn param(&self, path: &str) -> Result<String, GraphError> {
        let (id, idx) = self.resolve_param(path)?;
        let store = self
            .instance(id)
            .params
            .read()
            .unwrap_or_else(|p| p.into_inner());
        Ok(store.value(idx).to_string_form())
    }

    /// A module's parameters: spec, current value and whether it is the default.
    pub fn params(&self, id: ModuleId) -> Vec<(ParamSpec, ParamValue, bool)> {
        let store = self
            .instance(id)
            .params
            .read()
            .unwrap_or_else(|p| p.into_inner());
        store
            .specs()
            .iter()
            .enumerate()
            .map(|(i, s)| (s.clone(), store.value(i).clone(), store.is_default(i)))
            .collect()
    }

    /// Reports every required caller slot left unconnected.
    pub fn validate(&self) -> Result<(), GraphError> {
        let mut problems = Vec::new();
        for id in self.module_ids() {
            let inst = self.instance(id);
            for (i, spec) in inst.info.callers.iter().enumerate() {
                if spec.required && inst.inputs[i].is_none() {
                    problems.push(format!(
                        "required caller slot `{}` ({}) is not connected",
                        self.caller_path((id, i)),
                        spec.call
                    ));
                }
            }
        }
        if problems.is_empty() {
            Ok(())
        } else {
            Err(GraphError::Invalid(problems))
        }
    }

    /// Asks callee slot `callee` of module `target` for intent `I`, holding that module's lock.
    pub(crate) fn invoke<I: Intent>(
        &self,
        target: ModuleId,
        callee: usize,
        request: I::Request,
    ) -> Result<I::Response, ModuleError> {
        let inst = self.instance(target);
        let spec = &inst.info.callees[callee];
        let handler = spec.handler(TypeId::of::<I>()).ok_or_else(|| {
            ModuleError::new(
                &inst.name,
                format!(
                    "slot `{}` ({}) does not answer `{}`",
                    spec.name,
                    spec.call,
                    I::NAME
                ),
            )
        })?;
        let mut guard = inst.module.lock().unwrap_or_else(|p| p.into_inner());
        let ctx = Context::new(self, target);
        let module: &mut dyn Any = guard.as_mut();
        let outcome = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
            (handler.f)(module, &ctx, Box::new(request))
        }));
        match outcome {
            Ok(Ok(response)) => Ok(*response
                .downcast::<I::Response>()
                .expect("response type fixed by the intent")),
            Ok(Err(e)) => Err(e),
            Err(panic) => {
                let msg = panic
                    .downcast_ref::<String>()
                    .cloned()
                    .or_else(|| panic.downcast_ref::<&str>().map(|s| s.to_string()))
                    .unwrap_or_else(|| "unknown panic".into());
                Err(ModuleError::new(
                    &inst.name,
                    format!("internal error (panic): {msg}"),
                ))
            }
        }
    }

    /// Pulls intent `I` from a callee slot by path, as a sink outside the graph (tests, tools).
    pub fn pull<I: Intent>(
        &self,
        callee: &str,
        request: I::Request,
    ) -> Result<I::Response, GraphError> {
        let (id, slot) = self.resolve_slot(callee, false)?;
        let spec = &self.info(id).callees[slot];
        if spec.call_id != TypeId::of::<I::Call>() {
            return Err(GraphError::CallMismatch {
                call: <I::Call as crate::CallType>::NAME.to_string(),
                caller: "(external sink)".into(),
                caller_type: <I::Call as crate::CallType>::NAME.to_string(),
                callee: self.callee_path((id, slot)),
                callee_type: spec.call.to_string(),
            });
        }
        Ok(self.invoke::<I>(id, slot, request)?)
    }

    /// Pulls a data call's payload for a script and returns its JSON summary (`mmPull`).
    pub fn pull_summary(&self, callee: &str, frame: u32) -> Result<serde_json::Value, GraphError> {
        let (id, slot) = self.resolve_slot(callee, false)?;
        let spec = &self.info(id).callees[slot];
        let call = self
            .registry
            .call_by_id(spec.call_id)
            .expect("slot call types are registered");
        let pull = call.script_pull.ok_or_else(|| GraphError::NotPullable {
            slot: self.callee_path((id, slot)),
            call: call.name.to_string(),
        })?;
        Ok(pull(self, id, slot, frame)?)
    }
}
