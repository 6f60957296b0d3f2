//! The default Lua sandbox: no processes, no raw file I/O, no native code, files only from the
//! project's folder.

use crate::error::lua_message;
use crate::HostState;
use mlua::{Function, Lua, Table, Value};
use std::cell::RefCell;
use std::path::{Path, PathBuf};
use std::rc::Rc;

/// What `os` keeps: time only.
const OS_KEEP: &[&str] = &["clock", "date", "time", "difftime"];

pub(crate) fn apply(lua: &Lua, state: &Rc<RefCell<HostState>>) -> mlua::Result<()> {
    let g = lua.globals();
    g.set("io", Value::Nil)?;
    let os: Table = g.get("os")?;
    let kept = lua.create_table()?;
    for name in OS_KEEP {
        kept.set(*name, os.get::<Value>(*name)?)?;
    }
    g.set("os", kept)?;

    let package: Table = g.get("package")?;
    package.set("loadlib", Value::Nil)?;
    package.set("cpath", "")?;
    // Keep the preload and Lua-file searchers; drop the two that load native libraries.
    let searchers: Table = package.get("searchers")?;
    let lua_only = lua.create_table()?;
    lua_only.push(searchers.get::<Function>(1)?)?;
    lua_only.push(searchers.get::<Function>(2)?)?;
    package.set("searchers", lua_only)?;
    package.set("path", "")?;

    // Text chunks only: precompiled bytecode can break out of any sandbox.
    let load: Function = g.get("load")?;
    g.set(
        "load",
        lua.create_function(
            move |_, (chunk, name, _mode, env): (Value, Value, Value, Value)| {
                load.call::<mlua::MultiValue>((chunk, name, "t", env))
            },
        )?,
    )?;

    // Like Lua's own: `loadfile` answers nil plus a message, `dofile` raises it.
    let st = Rc::clone(state);
    g.set(
        "loadfile",
        lua.create_function(move |lua, path: String| {
            let loaded =
                confined(&st, &path).and_then(|f| load_file(lua, &f).map_err(|e| lua_message(&e)));
            Ok(match loaded {
                Ok(f) => (Value::Function(f), Value::Nil),
                Err(e) => (Value::Nil, Value::String(lua.create_string(&e)?)),
            })
        })?,
    )?;
    lua.load(
        "local loadfile = loadfile\n\
         function dofile(p) local f, e = loadfile(p) if not f then error(e, 2) end return f() end",
    )
    .set_name("=ferromol sandbox")
    .exec()?;
    Ok(())
}

fn load_file(lua: &Lua, path: &Path) -> mlua::Result<Function> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| mlua::Error::runtime(format!("{}: {e}", path.display())))?;
    lua.load(text)
        .set_name(format!("@{}", path.display()))
        .into_function()
}

/// Resolves `path` against the running project's folder and refuses anything outside the
/// outermost project's folder (the working directory when no project file runs).
pub(crate) fn confined(state: &Rc<RefCell<HostState>>, path: &str) -> Result<PathBuf, String> {
    let st = state.borrow();
    let here = st
        .dirs
        .last()
        .cloned()
        .unwrap_or_else(|| PathBuf::from("."));
    let root = st
        .dirs
        .first()
        .cloned()
        .unwrap_or_else(|| PathBuf::from("."));
    let candidate = here.join(path);
    if st.allow_unsafe {
        return Ok(candidate);
    }
    let root = root
        .canonicalize()
        .map_err(|e| format!("{}: {e}", root.display()))?;
    let full = candidate
        .canonicalize()
        .map_err(|e| format!("{}: {e}", candidate.display()))?;
    if full.starts_with(&root) {
        Ok(full)
    } else {
        Err(format!(
            "`{path}` lies outside the project folder {}; the sandbox refuses it (run with --allow-unsafe-lua to allow)",
            root.display()
        ))
    }
}

/// Points Lua's `require` at the project's folder.
pub(crate) fn set_require_path(lua: &Lua, dir: &Path) -> mlua::Result<()> {
    let package: Table = lua.globals().get("package")?;
    package.set("path", format!("{}/?.lua", dir.display()))
}
