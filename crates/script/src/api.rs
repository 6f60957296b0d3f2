//! The `mm*` functions (MegaMol's names over ferromol's graph).

use crate::error::{lua_message, ScriptError};
use crate::{sandbox, HostState};
use ferromol_core::{Command, CommandOutput, Graph};
use mlua::{IntoLua, Lua, LuaSerdeExt, MultiValue, Table, Value};
use std::cell::RefCell;
use std::path::{Path, PathBuf};
use std::rc::Rc;

/// Raised by `mmQuit` to stop the script; recognised and swallowed by the runner.
const QUIT: &str = "\u{1}ferromol-quit\u{1}";

/// One line per API function, for `mmHelp`.
const API: &[(&str, &str)] = &[
    ("mmCreateModule(type, name)", "create a module instance"),
    (
        "mmCreateView(graph, type, name)",
        "create a view (a graph entry point that renders)",
    ),
    ("mmDeleteModule(name)", "delete a module and its calls"),
    ("mmRenameModule(old, new)", "rename a module"),
    (
        "mmCreateCall(call, from, to)",
        "connect caller slot `from` to callee slot `to`",
    ),
    ("mmDeleteCall(from, to)", "remove a call"),
    (
        "mmSetParamValue(path, value)",
        "set a parameter from its string form",
    ),
    (
        "mmGetParamValue(path)",
        "a parameter's value in string form",
    ),
    (
        "mmGetModuleParams(name)",
        "a module's parameters: name, type, value, default, description",
    ),
    ("mmListModules()", "module instances: name, type"),
    ("mmListCalls()", "calls: call, from, to"),
    (
        "mmPull(slot[, frame])",
        "pull a data call's payload and return a summary table",
    ),
    (
        "mmValidate()",
        "fail when a required caller slot is unconnected",
    ),
    (
        "mmLoadProject(path)",
        "run another project file into this graph",
    ),
    ("mmGetProject()", "the graph as Lua project text"),
    (
        "mmSaveProject(path)",
        "write the graph as a Lua project file",
    ),
    ("mmRenderNextFrame()", "render the next frame of every view"),
    (
        "mmScreenshot(path)",
        "render and write a PNG that embeds the project",
    ),
    ("mmSetFramebufferSize(w, h)", "set the size views render at"),
    ("mmQuit()", "stop the script and end the program"),
    ("mmHelp()", "this text plus every module and call type"),
];

type Reply = (bool, Value);

fn reply<T: IntoLua>(lua: &Lua, r: Result<T, String>) -> mlua::Result<Reply> {
    match r {
        Ok(v) => Ok((true, v.into_lua(lua)?)),
        Err(e) => Ok((false, Value::String(lua.create_string(&e)?))),
    }
}

fn apply(state: &Rc<RefCell<HostState>>, cmd: Command) -> Result<CommandOutput, String> {
    state
        .borrow_mut()
        .graph
        .apply(cmd)
        .map_err(|e| e.to_string())
}

/// A Lua value in parameter string form.
fn param_text(v: &Value) -> Result<String, String> {
    match v {
        Value::String(s) => Ok(s.to_str().map_err(|e| e.to_string())?.to_string()),
        Value::Integer(i) => Ok(i.to_string()),
        Value::Number(n) => Ok(n.to_string()),
        Value::Boolean(b) => Ok(b.to_string()),
        other => Err(format!(
            "a parameter value must be a string, number or boolean, not a {}",
            other.type_name()
        )),
    }
}

fn module_params(lua: &Lua, graph: &Graph, name: &str) -> Result<Table, String> {
    let id = graph
        .find(name)
        .ok_or_else(|| format!("no module named `{name}`"))?;
    let build = || -> mlua::Result<Table> {
        let list = lua.create_table()?;
        for (spec, value, _) in graph.params(id) {
            let t = lua.create_table()?;
            t.set("name", format!("::{}::{}", graph.name(id), spec.name))?;
            t.set("type", spec.kind.type_name())?;
            t.set("value", value.to_string_form())?;
            t.set("default", spec.default.to_string_form())?;
            t.set("description", spec.description.as_str())?;
            list.push(t)?;
        }
        Ok(list)
    };
    build().map_err(|e| e.to_string())
}

fn list_modules(lua: &Lua, graph: &Graph) -> mlua::Result<Table> {
    let list = lua.create_table()?;
    for id in graph.module_ids() {
        let t = lua.create_table()?;
        t.set("name", format!("::{}", graph.name(id)))?;
        t.set("type", graph.info(id).name)?;
        list.push(t)?;
    }
    Ok(list)
}

fn list_calls(lua: &Lua, graph: &Graph) -> mlua::Result<Table> {
    let list = lua.create_table()?;
    for c in graph.calls() {
        let t = lua.create_table()?;
        t.set("call", c.call)?;
        t.set("from", graph.caller_path(c.caller))?;
        t.set("to", graph.callee_path(c.callee))?;
        list.push(t)?;
    }
    Ok(list)
}

fn help(graph: &Graph) -> String {
    let mut out = String::from("ferromol Lua API:\n");
    for (sig, what) in API {
        out.push_str(&format!("  {sig:<36} {what}\n"));
    }
    out.push_str(&graph.registry().to_text());
    out
}

pub(crate) fn install(lua: &Lua, state: &Rc<RefCell<HostState>>) -> mlua::Result<()> {
    let raw = lua.create_table()?;
    macro_rules! raw_fn {
        ($name:literal, |$lua:ident, $st:ident, $args:pat_param, $ty:ty| $body:expr) => {{
            let $st = Rc::clone(state);
            raw.set(
                $name,
                lua.create_function(move |$lua, $args: $ty| {
                    let r: Result<_, String> = $body;
                    reply($lua, r)
                })?,
            )?;
        }};
    }
    raw_fn!("createModule", |lua, st, (ty, name), (String, String)| {
        apply(
            &st,
            Command::CreateModule {
                type_name: ty,
                name,
            },
        )
        .map(|_| true)
    });
    raw_fn!(
        "createView",
        |lua, st, (graph, ty, name), (String, String, String)| {
            apply(
                &st,
                Command::CreateView {
                    graph,
                    type_name: ty,
                    name,
                },
            )
            .map(|_| true)
        }
    );
    raw_fn!("deleteModule", |lua, st, name, String| apply(
        &st,
        Command::DeleteModule { name }
    )
    .map(|_| true));
    raw_fn!("renameModule", |lua, st, (from, to), (String, String)| {
        apply(&st, Command::RenameModule { from, to }).map(|_| true)
    });
    raw_fn!(
        "createCall",
        |lua, st, (call, caller, callee), (String, String, String)| {
            apply(
                &st,
                Command::Connect {
                    call,
                    caller,
                    callee,
                },
            )
            .map(|_| true)
        }
    );
    raw_fn!("deleteCall", |lua,
                           st,
                           (caller, callee),
                           (String, String)| {
        apply(&st, Command::Disconnect { caller, callee }).map(|_| true)
    });
    raw_fn!(
        "setParamValue",
        |lua, st, (path, value), (String, Value)| {
            param_text(&value)
                .map_err(|e| format!("`{path}`: {e}"))
                .and_then(|value| apply(&st, Command::SetParam { path, value }))
                .map(|out| matches!(out, CommandOutput::ParamSet { changed: true }))
        }
    );
    raw_fn!("getParamValue", |lua, st, path, String| st
        .borrow()
        .graph
        .param(&path)
        .map_err(|e| e.to_string()));
    raw_fn!("getModuleParams", |lua, st, name, String| module_params(
        lua,
        &st.borrow().graph,
        &name
    ));
    raw_fn!("listModules", |lua, st, (), ()| list_modules(
        lua,
        &st.borrow().graph
    )
    .map_err(|e| e.to_string()));
    raw_fn!("listCalls", |lua, st, (), ()| list_calls(
        lua,
        &st.borrow().graph
    )
    .map_err(|e| e.to_string()));
    raw_fn!("pull", |lua, st, (slot, frame), (String, Option<u32>)| {
        let json = st.borrow().graph.pull_summary(&slot, frame.unwrap_or(0)).map_err(|e| e.to_string());
        json.and_then(|j| lua.to_value(&j).map_err(|e| e.to_string()))
    });
    raw_fn!("validate", |lua, st, (), ()| st
        .borrow()
        .graph
        .validate()
        .map(|_| true)
        .map_err(|e| e.to_string()));
    raw_fn!("help", |lua, st, (), ()| Ok(help(&st.borrow().graph)));
    raw_fn!("getProject", |lua, st, (), ()| Ok(st
        .borrow()
        .graph
        .to_lua()));
    raw_fn!("saveProject", |lua, st, path, String| save_project(
        &st, &path
    ));
    raw_fn!("quit", |lua, st, (), ()| {
        st.borrow_mut().quit = true;
        Ok(true)
    });
    raw_fn!("renderNextFrame", |lua, st, (), ()| {
        let mut s = st.borrow_mut();
        let HostState {
            graph, frontend, ..
        } = &mut *s;
        frontend.render_next_frame(graph).map(|_| true)
    });
    raw_fn!("screenshot", |lua, st, path, String| {
        let mut s = st.borrow_mut();
        let project = s.graph.to_lua();
        let HostState {
            graph, frontend, ..
        } = &mut *s;
        frontend
            .screenshot(graph, Path::new(&path), &project)
            .map(|_| true)
    });
    raw_fn!("setFramebufferSize", |lua, st, (w, h), (u32, u32)| {
        st.borrow_mut()
            .frontend
            .set_framebuffer_size(w, h)
            .map(|_| true)
    });
    {
        let st = Rc::clone(state);
        raw.set(
            "loadProject",
            lua.create_function(move |lua, path: String| {
                let r = sandbox::confined(&st, &path)
                    .and_then(|p| run_file(lua, &st, &p).map_err(|e| e.message));
                reply(lua, r.map(|_| true))
            })?,
        )?;
    }

    // Errors are raised from Lua one level up, so messages carry the script's file and line.
    let prelude = r#"
local raw, QUIT = ...
local function wrap(f)
  return function(...)
    local ok, r = f(...)
    if not ok then error(r, 2) end
    return r
  end
end
mmCreateModule = wrap(raw.createModule)
mmCreateView = wrap(raw.createView)
mmDeleteModule = wrap(raw.deleteModule)
mmRenameModule = wrap(raw.renameModule)
mmCreateCall = wrap(raw.createCall)
mmDeleteCall = wrap(raw.deleteCall)
mmSetParamValue = wrap(raw.setParamValue)
mmGetParamValue = wrap(raw.getParamValue)
mmGetModuleParams = wrap(raw.getModuleParams)
mmListModules = wrap(raw.listModules)
mmListCalls = wrap(raw.listCalls)
mmPull = wrap(raw.pull)
mmValidate = wrap(raw.validate)
mmHelp = wrap(raw.help)
mmGetProject = wrap(raw.getProject)
mmSaveProject = wrap(raw.saveProject)
mmLoadProject = wrap(raw.loadProject)
mmRenderNextFrame = wrap(raw.renderNextFrame)
mmScreenshot = wrap(raw.screenshot)
mmSetFramebufferSize = wrap(raw.setFramebufferSize)
function mmQuit() raw.quit() error(QUIT, 0) end
"#;
    lua.load(prelude)
        .set_name("=ferromol prelude")
        .call::<()>((raw, QUIT))?;
    Ok(())
}

fn save_project(state: &Rc<RefCell<HostState>>, path: &str) -> Result<bool, String> {
    if !path.ends_with(".lua") {
        return Err(format!("`{path}`: project files end in .lua"));
    }
    let st = state.borrow();
    let dir = st
        .dirs
        .last()
        .cloned()
        .unwrap_or_else(|| PathBuf::from("."));
    let target = dir.join(path);
    if !st.allow_unsafe {
        let root = st
            .dirs
            .first()
            .cloned()
            .unwrap_or_else(|| PathBuf::from("."));
        let parent = target.parent().unwrap_or(Path::new("."));
        let (root, parent) = (
            root.canonicalize().map_err(|e| e.to_string())?,
            parent
                .canonicalize()
                .map_err(|e| format!("{}: {e}", parent.display()))?,
        );
        if !parent.starts_with(&root) {
            return Err(format!(
                "`{path}` lies outside the project folder; the sandbox refuses it"
            ));
        }
    }
    std::fs::write(&target, st.graph.to_lua()).map_err(|e| format!("{}: {e}", target.display()))?;
    Ok(true)
}

fn is_quit(e: &mlua::Error) -> bool {
    lua_message(e).contains(QUIT)
}

pub(crate) fn run_file(
    lua: &Lua,
    state: &Rc<RefCell<HostState>>,
    path: &Path,
) -> Result<(), ScriptError> {
    let text = std::fs::read_to_string(path).map_err(|e| ScriptError {
        message: format!("{}: {e}", path.display()),
    })?;
    run_source(lua, state, &text, path)
}

/// Runs project text as if it were the file `path` (errors name it; relative files resolve
/// against its folder) — for projects embedded in PNG files.
pub(crate) fn run_source(
    lua: &Lua,
    state: &Rc<RefCell<HostState>>,
    text: &str,
    path: &Path,
) -> Result<(), ScriptError> {
    let dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
    let dir = if dir.as_os_str().is_empty() {
        PathBuf::from(".")
    } else {
        dir
    };
    let sandboxed = !state.borrow().allow_unsafe;
    if sandboxed && state.borrow().dirs.is_empty() {
        sandbox::set_require_path(lua, &dir).map_err(ScriptError::setup)?;
    }
    state.borrow_mut().dirs.push(dir);
    let result = lua
        .load(text)
        .set_name(format!("@{}", path.display()))
        .exec();
    state.borrow_mut().dirs.pop();
    match result {
        Err(e) if !is_quit(&e) => Err(ScriptError::from_lua(&e)),
        _ => Ok(()),
    }
}

pub(crate) fn run_code(
    lua: &Lua,
    state: &Rc<RefCell<HostState>>,
    code: &str,
    chunk_name: &str,
) -> Result<String, ScriptError> {
    let _ = state;
    let result = lua
        .load(code)
        .set_name(format!("={chunk_name}"))
        .eval::<MultiValue>();
    match result {
        Ok(values) => Ok(values
            .iter()
            .map(|v| display(lua, v))
            .collect::<Vec<_>>()
            .join("\t")),
        Err(e) if is_quit(&e) => Ok(String::new()),
        Err(e) => Err(ScriptError::from_lua(&e)),
    }
}

/// Renders a Lua value for a console: tables as JSON where possible.
fn display(lua: &Lua, v: &Value) -> String {
    match v {
        Value::Nil => "nil".into(),
        Value::String(s) => s.to_string_lossy(),
        Value::Table(_) => {
            let json: Result<serde_json::Value, _> = lua.from_value(v.clone());
            json.map(|j| j.to_string())
                .unwrap_or_else(|_| "<table>".into())
        }
        other => other
            .to_string()
            .unwrap_or_else(|_| format!("<{}>", other.type_name())),
    }
}
