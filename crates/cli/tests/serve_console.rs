//! `ferromol serve` and `ferromol console` as processes: a real structure served on
//! loopback, Lua sent to it and answered, and the refusals users must see.

use std::io::{BufRead, BufReader};
use std::process::{Command, Stdio};

fn ferromol() -> Command {
    Command::new(env!("CARGO_BIN_EXE_ferromol"))
}

/// Kills the server even when an assertion fails.
struct Server(std::process::Child);

impl Drop for Server {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

fn start(extra: &[&str]) -> (Server, String) {
    let input = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../testdata/structures/1hvr.pdb"
    );
    let mut child = ferromol()
        .args(["serve", input, "--bind", "127.0.0.1:0"])
        .args(extra)
        .stderr(Stdio::piped())
        .stdout(Stdio::null())
        .spawn()
        .expect("ferromol runs");
    let stderr = child.stderr.take().unwrap();
    let mut lines = BufReader::new(stderr).lines();
    let server = Server(child);
    let line = lines
        .by_ref()
        .map_while(Result::ok)
        .find(|l| l.contains("serving"))
        .expect("the server announces its address");
    // Keep draining stderr so the server never blocks on a full pipe.
    std::thread::spawn(move || lines.for_each(drop));
    let url = line
        .split("http://")
        .nth(1)
        .expect("an http URL")
        .to_string();
    let host = url.split('/').next().unwrap().to_string();
    (server, host)
}

#[test]
fn console_runs_lua_in_a_served_graph() {
    let (_server, host) = start(&[]);
    let out = ferromol()
        .args(["console", "--connect", &format!("ws://{host}/ws")])
        .args([
            "-e",
            "return mmGetParamValue('::loader::filename')",
            "-e",
            "return 6 * 7",
        ])
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let lines: Vec<&str> = stdout.lines().collect();
    assert!(lines[0].ends_with("1hvr.pdb"), "{stdout}");
    assert_eq!(lines[1], "42");
    let bad = ferromol()
        .args([
            "console",
            "--connect",
            &format!("ws://{host}/ws"),
            "-e",
            "error('nope')",
        ])
        .output()
        .unwrap();
    assert_eq!(bad.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&bad.stderr).contains("nope"));
}

#[test]
fn tokens_guard_the_server() {
    let (_server, host) = start(&["--token", "letmein"]);
    let url = format!("ws://{host}/ws");
    let refused = ferromol()
        .args(["console", "--connect", &url, "-e", "return 1"])
        .output()
        .unwrap();
    assert_eq!(refused.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&refused.stderr).contains("401"));
    let ok = ferromol()
        .args([
            "console",
            "--connect",
            &url,
            "--token",
            "letmein",
            "-e",
            "return 1",
        ])
        .output()
        .unwrap();
    assert!(ok.status.success());
    assert_eq!(String::from_utf8_lossy(&ok.stdout).trim(), "1");
    let public = ferromol()
        .args(["serve", "whatever.pdb", "--bind", "0.0.0.0:0"])
        .env_remove("FERROMOL_TOKEN")
        .output()
        .unwrap();
    assert_eq!(public.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&public.stderr).contains("--token"));
}
