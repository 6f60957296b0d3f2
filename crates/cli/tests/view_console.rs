//! `ferromol view --console` as a process in a real window (Xvfb): `ferromol console` sends
//! Lua to the running viewer, which answers between frames; wrong tokens and public binds
//! without a token are refused.

#[path = "support/display.rs"]
mod display;

use display::{display, Reaper};
use std::io::{BufRead, BufReader};
use std::process::{Command, Stdio};
use std::time::Duration;

const TOKEN: &str = "view-console-token";

fn ferromol() -> Command {
    Command::new(env!("CARGO_BIN_EXE_ferromol"))
}

fn input() -> &'static str {
    concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../testdata/structures/1hvr.pdb"
    )
}

#[test]
fn a_public_console_needs_a_token() {
    let out = ferromol()
        .args(["view", input(), "--console", "0.0.0.0:0"])
        .env_remove("FERROMOL_TOKEN")
        .env_remove("DISPLAY")
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("--token"), "{err}");
}

#[test]
fn console_lua_reaches_a_running_viewer() {
    let ci = std::env::var_os("CI").is_some();
    let Some((display, _xvfb)) = display() else {
        assert!(!ci, "CI needs Xvfb for the viewer console test");
        eprintln!("\n*** NOT RUN: no DISPLAY and no Xvfb ***\n");
        return;
    };
    let dir = std::env::temp_dir().join(format!("ferromol-view-console-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let mut child = ferromol()
        .args([
            "view",
            input(),
            "--console",
            "127.0.0.1:0",
            "--token",
            TOKEN,
        ])
        .arg("--screenshot-dir")
        .arg(&dir)
        .env("DISPLAY", &display)
        .env_remove("WAYLAND_DISPLAY")
        .env("FERROMOL_RECENT", dir.join("recent.txt"))
        .env("FERROMOL_LOG", "info")
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("ferromol view starts");
    let stderr = child.stderr.take().unwrap();
    let _viewer = Reaper(child);
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        let mut tx = Some(tx);
        for line in BufReader::new(stderr).lines().map_while(Result::ok) {
            let url = line.find("ws://").and_then(|i| {
                line[i..]
                    .split(|c: char| c.is_whitespace() || c == '"' || c == '\x1b')
                    .next()
            });
            if let Some(url) = url {
                if let Some(t) = tx.take() {
                    let _ = t.send(url.to_string());
                }
            }
        }
    });
    let url = rx
        .recv_timeout(Duration::from_secs(120))
        .expect("the viewer announces its console");
    assert!(url.starts_with("ws://127.0.0.1:"), "{url}");
    let console = |token: &str, code: &str| {
        ferromol()
            .args(["console", "--connect", &url, "--token", token, "-e", code])
            .output()
            .unwrap()
    };
    let refused = console("wrong", "return 1");
    assert_eq!(refused.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&refused.stderr).contains("401"));
    // The file may still be loading: the console answers from whatever graph is there, so
    // wait for the loader.
    let mut answer = String::new();
    for _ in 0..240 {
        let out = console(TOKEN, "return mmGetParamValue('::view::fog')");
        if out.status.success() {
            answer = String::from_utf8_lossy(&out.stdout).trim().to_string();
            break;
        }
        std::thread::sleep(Duration::from_millis(500));
    }
    assert_eq!(answer, "true", "the viewer's graph never answered");
    let out = console(
        TOKEN,
        "mmSetParamValue('::view::fog', 'false') return mmGetParamValue('::view::fog')",
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_eq!(String::from_utf8_lossy(&out.stdout).trim(), "false");
    let bad = console(TOKEN, "error('nope')");
    assert_eq!(bad.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&bad.stderr).contains("nope"));
}
