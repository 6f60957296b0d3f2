//! The `ferromol` binary end to end: exit codes, messages, projects, the registry listing.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .canonicalize()
        .unwrap()
}

fn ferromol(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_ferromol"))
        .args(args)
        .current_dir(repo())
        .output()
        .expect("the ferromol binary runs")
}

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

/// A fresh folder for one test's files.
fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("ferromol-cli-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn example_project_runs_and_prints_a_pulled_result() {
    let out = ferromol(&["run", "examples/graph.lua"]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let stdout = text(&out.stdout);
    assert!(stdout.contains("1890 atoms"), "{stdout}");
    assert!(
        stdout.contains("selection 'protein and name CA': 198 atoms"),
        "{stdout}"
    );
}

#[test]
fn mismatched_call_exits_1_naming_both_slots_and_types() {
    let dir = scratch("mismatch");
    let project = dir.join("mismatch.lua");
    std::fs::write(
        &project,
        "mmCreateModule('VolumeLoader', '::map')\nmmCreateModule('AtomSelection', '::sel')\n\
         mmCreateCall('StructureCall', '::sel::input', '::map::output')\n",
    )
    .unwrap();
    let out = ferromol(&["run", project.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(1));
    let err = text(&out.stderr);
    assert_eq!(err.trim().lines().count(), 1, "one line: {err}");
    assert!(err.contains("mismatch.lua:3:"), "{err}");
    assert!(
        err.contains("`::sel::input` (StructureCall)")
            && err.contains("`::map::output` (VolumeCall)"),
        "{err}"
    );
}

#[test]
fn lua_syntax_error_exits_1_naming_file_and_line() {
    let dir = scratch("syntax");
    let project = dir.join("broken.lua");
    std::fs::write(
        &project,
        "mmCreateModule('StructureLoader', '::l')\nmmSetParamValue('::l::bonds' 'auto')\n",
    )
    .unwrap();
    let out = ferromol(&["run", project.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(1));
    let err = text(&out.stderr);
    assert!(err.contains("broken.lua:2:"), "{err}");
}

#[test]
fn missing_project_and_bad_parameter_are_user_errors() {
    let out = ferromol(&["run", "no/such/project.lua"]);
    assert_eq!(out.status.code(), Some(1));
    assert!(text(&out.stderr).contains("no/such/project.lua"));
    let dir = scratch("badparam");
    let project = dir.join("p.lua");
    std::fs::write(
        &project,
        "mmCreateModule('StructureLoader', '::l')\nmmSetParamValue('::l::filename', 'nope.pdb')\n",
    )
    .unwrap();
    let out = ferromol(&["run", project.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(1));
    let err = text(&out.stderr);
    assert!(
        err.contains("p.lua:2:") && err.contains("::l::filename") && err.contains("exists"),
        "{err}"
    );
}

#[test]
fn sandbox_blocks_os_execute_unless_allowed() {
    let dir = scratch("sandbox");
    let project = dir.join("escape.lua");
    std::fs::write(
        &project,
        "os.execute('touch /tmp/ferromol-should-not-exist')\n",
    )
    .unwrap();
    let out = ferromol(&["run", project.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(1));
    assert!(text(&out.stderr).contains("escape.lua:1:"));
    std::fs::write(
        &project,
        "assert(type(os.execute) == 'function' and type(io.open) == 'function')\n",
    )
    .unwrap();
    let out = ferromol(&["run", "--allow-unsafe-lua", project.to_str().unwrap()]);
    assert!(out.status.success(), "{}", text(&out.stderr));
}

#[test]
fn saved_projects_round_trip_identically() {
    let dir = scratch("roundtrip");
    let a = dir.join("a.lua");
    let b = dir.join("b.lua");
    let out = ferromol(&[
        "run",
        "examples/graph.lua",
        "--save-project",
        a.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let out = ferromol(&[
        "run",
        a.to_str().unwrap(),
        "--save-project",
        b.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let (ta, tb) = (
        std::fs::read_to_string(&a).unwrap(),
        std::fs::read_to_string(&b).unwrap(),
    );
    assert_eq!(ta, tb);
    assert!(
        ta.contains(r#"mmSetParamValue("::calpha::selection", "protein and name CA")"#),
        "{ta}"
    );
}

#[test]
fn execute_snippets_print_results() {
    let out = ferromol(&[
        "run",
        "examples/graph.lua",
        "-e",
        "return mmPull('::calpha::output').chains",
    ]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    assert_eq!(text(&out.stdout).lines().last(), Some("2"));
}

#[test]
fn modules_lists_types_as_text_and_json() {
    let out = ferromol(&["modules"]);
    assert!(out.status.success());
    let t = text(&out.stdout);
    assert!(
        t.contains("StructureLoader") && t.contains("param filename : file_path"),
        "{t}"
    );
    let out = ferromol(&["modules", "--json"]);
    assert!(out.status.success());
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let loader = json["modules"]
        .as_array()
        .unwrap()
        .iter()
        .find(|m| m["name"] == "StructureLoader")
        .unwrap();
    assert_eq!(loader["callees"][0]["call"], "StructureCall");
    assert_eq!(loader["params"][1]["kind"]["options"][0], "auto");
    assert!(json["calls"]
        .as_array()
        .unwrap()
        .iter()
        .any(|c| c["name"] == "VolumeCall"));
}

#[test]
fn version_and_help() {
    let out = ferromol(&["--version"]);
    assert!(out.status.success());
    assert!(text(&out.stdout).starts_with("ferromol "));
    let out = ferromol(&["--help"]);
    assert!(text(&out.stdout).contains("run") && text(&out.stdout).contains("modules"));
    let out = ferromol(&["frobnicate"]);
    assert_eq!(out.status.code(), Some(1), "usage errors are user errors");
}
