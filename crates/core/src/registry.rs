//! The registry of module and call types, queryable at run time by GUIs, scripts and `mmHelp`.

use crate::call::{CallType, DataCall, FrameRequest, GetData};
use crate::error::{GraphError, ModuleError};
use crate::graph::{Graph, ModuleId};
use crate::module::{ModuleInfo, ModuleType};
use std::any::TypeId;
use std::sync::Arc;

/// Pulls a data call's payload for a script and summarises it as JSON.
pub(crate) type ScriptPull =
    fn(&Graph, ModuleId, usize, u32) -> Result<serde_json::Value, ModuleError>;

/// Everything the registry knows about a call type.
#[derive(Debug, Clone, serde::Serialize)]
pub struct CallInfo {
    /// Call type name.
    pub name: &'static str,
    /// One-line description.
    pub description: &'static str,
    /// Intents every callee answers.
    pub intents: &'static [&'static str],
    #[serde(skip)]
    pub(crate) type_id: TypeId,
    #[serde(skip)]
    pub(crate) script_pull: Option<ScriptPull>,
}

/// Module and call types known to a graph.
#[derive(Debug, Default)]
pub struct Registry {
    modules: Vec<Arc<ModuleInfo>>,
    calls: Vec<CallInfo>,
}

fn pull_for_script<C: DataCall>(
    graph: &Graph,
    module: ModuleId,
    callee: usize,
    frame: u32,
) -> Result<serde_json::Value, ModuleError> {
    let v = graph.invoke::<GetData<C>>(module, callee, FrameRequest { frame })?;
    let mut summary = C::summarize(&v.data);
    if let serde_json::Value::Object(map) = &mut summary {
        map.insert("frame".into(), v.version.frame.into());
        map.insert("hash".into(), v.version.hash.into());
    }
    Ok(summary)
}

impl Registry {
    /// An empty registry.
    pub fn new() -> Self {
        Self::default()
    }

    /// Registers a call type (idempotent).
    pub fn register_call<C: CallType>(&mut self) {
        self.add_call::<C>(None);
    }

    /// Registers a data call type; scripts can pull its payloads (`mmPull`).
    pub fn register_data_call<C: DataCall>(&mut self) {
        self.add_call::<C>(Some(pull_for_script::<C>));
    }

    fn add_call<C: CallType>(&mut self, script_pull: Option<ScriptPull>) {
        let id = TypeId::of::<C>();
        if let Some(existing) = self.calls.iter_mut().find(|c| c.type_id == id) {
            existing.script_pull = existing.script_pull.or(script_pull);
            return;
        }
        assert!(
            self.calls.iter().all(|c| c.name != C::NAME),
            "two call types are named {}",
            C::NAME
        );
        self.calls.push(CallInfo {
            name: C::NAME,
            description: C::DESCRIPTION,
            intents: C::INTENTS,
            type_id: id,
            script_pull,
        });
    }

    /// Registers a module type. Its slots' call types must be registered first.
    pub fn register_module<M: ModuleType>(&mut self) {
        let info = ModuleInfo::of::<M>();
        assert!(
            self.module(info.name).is_none(),
            "two module types are named {}",
            info.name
        );
        for (name, id) in info
            .callers
            .iter()
            .map(|c| (c.call, c.call_id))
            .chain(info.callees.iter().map(|c| (c.call, c.call_id)))
        {
            assert!(
                self.calls.iter().any(|c| c.type_id == id),
                "module {} uses call type {name}, which is not registered",
                info.name
            );
        }
        self.modules.push(Arc::new(info));
    }

    /// A module type by name (case-insensitive).
    pub fn module(&self, name: &str) -> Option<&Arc<ModuleInfo>> {
        self.modules
            .iter()
            .find(|m| m.name.eq_ignore_ascii_case(name))
    }

    /// A call type by name (case-insensitive).
    pub fn call(&self, name: &str) -> Option<&CallInfo> {
        self.calls
            .iter()
            .find(|c| c.name.eq_ignore_ascii_case(name))
    }

    pub(crate) fn call_by_id(&self, id: TypeId) -> Option<&CallInfo> {
        self.calls.iter().find(|c| c.type_id == id)
    }

    /// Every module type, in registration order.
    pub fn modules(&self) -> &[Arc<ModuleInfo>] {
        &self.modules
    }

    /// Every call type, in registration order.
    pub fn calls(&self) -> &[CallInfo] {
        &self.calls
    }

    /// Looks a module type up or says which exist.
    pub fn require_module(&self, name: &str) -> Result<&Arc<ModuleInfo>, GraphError> {
        self.module(name)
            .ok_or_else(|| GraphError::UnknownModuleType(name.to_string()))
    }

    /// The whole registry as JSON (`ferromol modules --json`).
    pub fn to_json(&self) -> serde_json::Value {
        serde_json::json!({
            "modules": self.modules.iter().map(|m| serde_json::to_value(&**m).expect("module info serialises")).collect::<Vec<_>>(),
            "calls": self.calls,
        })
    }

    /// The whole registry as readable text (`ferromol modules`, `mmHelp`).
    pub fn to_text(&self) -> String {
        let mut out = String::from("Module types:\n");
        for m in &self.modules {
            out.push_str(&format!(
                "  {}{} — {}\n",
                m.name,
                if m.is_view { " (view)" } else { "" },
                m.description
            ));
            for c in &m.callers {
                let req = if c.required { "" } else { ", optional" };
                out.push_str(&format!(
                    "      in  {} ({}{req}) — {}\n",
                    c.name, c.call, c.description
                ));
            }
            for c in &m.callees {
                out.push_str(&format!(
                    "      out {} ({}) — {}\n",
                    c.name, c.call, c.description
                ));
            }
            for p in m.params.iter() {
                out.push_str(&format!(
                    "      param {} : {} = {} — {}\n",
                    p.name,
                    p.kind.type_name(),
                    p.default.to_string_form(),
                    p.description
                ));
            }
        }
        out.push_str("Call types:\n");
        for c in &self.calls {
            out.push_str(&format!(
                "  {} [{}] — {}\n",
                c.name,
                c.intents.join(", "),
                c.description
            ));
        }
        out
    }
}
