//! Lua projects: the MegaMol API, error locations, round trips and the sandbox.

use ferromol_core::Graph;
use ferromol_script::{ScriptHost, ScriptOptions};
use std::path::PathBuf;

fn host() -> ScriptHost {
    ScriptHost::new(
        Graph::new(ferromol_testkit::registry()),
        ScriptOptions::default(),
    )
    .unwrap()
}

/// A fresh folder under the system temp dir for one test.
fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("ferromol-script-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

const PROJECT: &str = r#"
mmCreateModule("Counter", "::src")
mmCreateModule("Scale", "::scale")
mmCreateModule("Everything", "::all")
mmCreateCall("IntCall", "::scale::in", "::src::out")
mmSetParamValue("::src::base", 20)
mmSetParamValue("::src::frames", "4")
mmSetParamValue("::scale::factor", 3)
mmSetParamValue("::all::view::scale", 2.5)
mmSetParamValue("::all::flag", false)
mmSetParamValue("::all::title", "quote \" and ; semicolon\nnewline")
mmSetParamValue("::all::background", "orange")
result = mmPull("::scale::out", 2)
"#;

#[test]
fn projects_build_graphs_and_pull_results() {
    let dir = scratch("pull");
    let file = dir.join("graph.lua");
    std::fs::write(&file, PROJECT).unwrap();
    let h = host();
    h.run_file(&file).unwrap();
    assert_eq!(
        h.run_code("return result.value, result.frame", "test")
            .unwrap(),
        "66\t2"
    );
    assert_eq!(
        h.run_code("return mmGetParamValue('::all::background')", "t")
            .unwrap(),
        "#ffa500ff"
    );
    assert_eq!(
        h.run_code("return #mmListModules(), #mmListCalls()", "t")
            .unwrap(),
        "3\t1"
    );
    assert_eq!(
        h.run_code("return mmListCalls()[1].from", "t").unwrap(),
        "::scale::in"
    );
    let p = h.run_code(
        "local p = mmGetModuleParams('::scale') return p[1].name, p[1].value, p[1].type",
        "t",
    );
    assert_eq!(p.unwrap(), "::scale::factor\t3\tint");
    let help = h.run_code("return mmHelp()", "t").unwrap();
    assert!(
        help.contains("mmCreateCall(call, from, to)") && help.contains("Scale"),
        "{help}"
    );
    h.run_code("mmValidate()", "t").unwrap();
}

#[test]
fn project_round_trip_is_identical() {
    let dir = scratch("roundtrip");
    let first = dir.join("first.lua");
    std::fs::write(&first, PROJECT).unwrap();
    let a = host();
    a.run_file(&first).unwrap();
    let text_a = a.project_text();
    assert!(
        text_a.contains(r#"mmCreateCall("IntCall", "::scale::in", "::src::out")"#),
        "{text_a}"
    );

    let second = dir.join("second.lua");
    std::fs::write(&second, &text_a).unwrap();
    let b = host();
    b.run_file(&second).unwrap();
    assert_eq!(
        b.project_text(),
        text_a,
        "load → save → load gives the same text"
    );
    // The same values, not just the same text.
    for path in [
        "::all::title",
        "::all::view::scale",
        "::all::tf",
        "::src::base",
    ] {
        let get = |h: &ScriptHost| h.with_graph(|g| g.param(path).unwrap());
        assert_eq!(get(&a), get(&b), "{path}");
    }
    // mmSaveProject writes the same text.
    a.run_code(
        &format!(
            "mmSaveProject({:?})",
            dir.join("saved.lua").to_str().unwrap()
        ),
        "t",
    )
    .unwrap_err(); // absolute path outside any running project's folder: refused
    let c = host();
    let saver = dir.join("saver.lua");
    std::fs::write(&saver, format!("{PROJECT}\nmmSaveProject('saved.lua')\n")).unwrap();
    c.run_file(&saver).unwrap();
    assert_eq!(
        std::fs::read_to_string(dir.join("saved.lua")).unwrap(),
        text_a
    );
}

#[test]
fn mismatched_calls_name_file_line_slots_and_types() {
    let dir = scratch("mismatch");
    let file = dir.join("bad_call.lua");
    std::fs::write(
        &file,
        "mmCreateModule('FloatSource', '::f')\nmmCreateModule('Scale', '::s')\nmmCreateCall('IntCall', '::s::in', '::f::out')\n",
    )
    .unwrap();
    let err = host().run_file(&file).unwrap_err().message;
    assert!(err.contains("bad_call.lua:3:"), "{err}");
    assert!(
        err.contains("::s::in (IntCall)") || err.contains("`::s::in` (IntCall)"),
        "{err}"
    );
    assert!(err.contains("`::f::out` (FloatCall)"), "{err}");
}

#[test]
fn syntax_and_runtime_errors_name_file_and_line() {
    let dir = scratch("syntax");
    let file = dir.join("broken.lua");
    std::fs::write(&file, "mmCreateModule('Counter', '::c')\n\nlocal x = = 3\n").unwrap();
    let err = host().run_file(&file).unwrap_err().message;
    assert!(err.contains("broken.lua:3:"), "{err}");

    std::fs::write(
        &file,
        "mmCreateModule('Counter', '::c')\nmmSetParamValue('::c::base', 'lots')\n",
    )
    .unwrap();
    let err = host().run_file(&file).unwrap_err().message;
    assert!(
        err.contains("broken.lua:2:") && err.contains("::c::base") && err.contains("an integer"),
        "{err}"
    );

    std::fs::write(&file, "mmCreateModule('NoSuchThing', '::c')\n").unwrap();
    let err = host().run_file(&file).unwrap_err().message;
    assert!(
        err.contains("broken.lua:1:") && err.contains("unknown module type `NoSuchThing`"),
        "{err}"
    );
}

#[test]
fn nested_projects_load_relative_to_their_folder() {
    let dir = scratch("nested");
    std::fs::create_dir_all(dir.join("parts")).unwrap();
    std::fs::write(
        dir.join("parts/source.lua"),
        "mmCreateModule('Counter', '::src')\n",
    )
    .unwrap();
    std::fs::write(
        dir.join("main.lua"),
        "mmLoadProject('parts/source.lua')\nmmSetParamValue('::src::base', 4)\n",
    )
    .unwrap();
    let h = host();
    h.run_file(&dir.join("main.lua")).unwrap();
    assert_eq!(h.with_graph(|g| g.param("::src::base").unwrap()), "4");
}

#[test]
fn quit_stops_the_script_without_error() {
    let h = host();
    h.run_code(
        "mmCreateModule('Counter', '::a') mmQuit() mmCreateModule('Counter', '::b')",
        "t",
    )
    .unwrap();
    assert!(h.quit_requested());
    assert!(h.with_graph(|g| g.find("b").is_none()));
}

#[test]
fn frame_functions_say_no_view_can_render_yet() {
    let h = host();
    for code in [
        "mmRenderNextFrame()",
        "mmScreenshot('x.png')",
        "mmSetFramebufferSize(64, 64)",
    ] {
        let err = h.run_code(code, "console").unwrap_err().message;
        assert!(err.contains("no view can render yet"), "{code}: {err}");
    }
}

#[test]
fn sandbox_blocks_processes_files_and_native_code() {
    let dir = scratch("sandbox");
    std::fs::write(dir.join("inside.lua"), "return 42").unwrap();
    let outside = scratch("sandbox-outside");
    std::fs::write(outside.join("outside.lua"), "return 666").unwrap();
    let main = dir.join("main.lua");
    let rel_outside = format!(
        "../{}/outside.lua",
        outside.file_name().unwrap().to_str().unwrap()
    );
    std::fs::write(
        &main,
        format!(
            r#"
assert(os.execute == nil, "os.execute is gone")
assert(os.exit == nil and os.remove == nil and os.getenv == nil)
assert(io == nil, "io is gone")
assert(package.loadlib == nil and package.cpath == "")
assert(type(os.clock()) == "number")
assert(dofile("inside.lua") == 42)
local ok, err = pcall(dofile, "{rel_outside}")
assert(not ok and err:find("outside the project folder"), err)
local f, e = loadfile("{abs}")
assert(f == nil and e:find("outside the project folder"), "absolute paths outside are refused too")
local bytecode = string.dump(function() return 1 end)
assert(load(bytecode) == nil, "binary chunks are refused")
assert(load("return 7")() == 7)
ok, err = pcall(require, "socket.core")
assert(not ok)
"#,
            abs = outside.join("outside.lua").display()
        ),
    )
    .unwrap();
    host().run_file(&main).unwrap();
    let err = host()
        .run_code("os.execute('true')", "console")
        .unwrap_err()
        .message;
    assert!(err.contains("os.execute") || err.contains("nil"), "{err}");
}

#[test]
fn unsafe_mode_lifts_the_sandbox() {
    let h = ScriptHost::new(
        Graph::new(ferromol_testkit::registry()),
        ScriptOptions { allow_unsafe: true },
    )
    .unwrap();
    assert_eq!(
        h.run_code("return type(os.execute), type(io.open)", "t")
            .unwrap(),
        "function\tfunction"
    );
}
