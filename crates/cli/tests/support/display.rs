//! A display for window tests: `DISPLAY`, or a fresh Xvfb server, and a guard that kills
//! spawned processes even when an assertion fails.
#![allow(dead_code)]

use std::process::{Child, Command, Stdio};
use std::time::Duration;

/// Whether `tool` is on the `PATH`.
pub fn have(tool: &str) -> bool {
    Command::new("sh")
        .args(["-c", &format!("command -v {tool}")])
        .stdout(Stdio::null())
        .status()
        .is_ok_and(|s| s.success())
}

/// Kills the process when dropped (the viewer, Xvfb), even when an assertion fails.
pub struct Reaper(pub Child);

impl Drop for Reaper {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

/// A display to use: `DISPLAY`, or a fresh Xvfb server that has accepted an X client.
pub fn display() -> Option<(String, Option<Reaper>)> {
    if let Some(d) = std::env::var("DISPLAY").ok().filter(|d| !d.is_empty()) {
        return Some((d, None));
    }
    if !have("Xvfb") {
        return None;
    }
    // Each server must complete an X connection set-up before it is handed out (a server
    // that does not within 10 s is replaced), so no test talks to one still starting.
    for attempt in 1..=3 {
        let (n, reaper) = start_xvfb()?;
        let deadline = std::time::Instant::now() + Duration::from_secs(10);
        let mut last = String::new();
        while std::time::Instant::now() < deadline {
            match accepts_clients(n) {
                Ok(()) => return Some((format!(":{n}"), Some(reaper))),
                Err(e) => last = e,
            }
            std::thread::sleep(Duration::from_millis(100));
        }
        eprintln!("Xvfb :{n} (attempt {attempt}) refused X clients for 10 s: {last}");
    }
    panic!("no Xvfb server accepted an X client in 3 attempts");
}

/// Starts Xvfb on a display it picks itself; its number and the process guard.
fn start_xvfb() -> Option<(u32, Reaper)> {
    // `-displayfd` lets Xvfb pick a free display itself and print its number once it
    // listens: tests starting servers side by side cannot race for one number. `-noreset`:
    // by default the server resets when its last client leaves, and a client connecting
    // during that reset is refused; the viewer tests' first `xdotool` call (or the set-up
    // check below) could be that last client while the viewer was still starting, which
    // failed the viewer test on fresh CI machines about 1 run in 7.
    let mut child = Command::new("Xvfb")
        .args([
            "-displayfd",
            "1",
            "-screen",
            "0",
            "1280x800x24",
            "-nolisten",
            "tcp",
            "-noreset",
        ])
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn()
        .ok()?;
    let stdout = child.stdout.take()?;
    let reaper = Reaper(child);
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        let mut line = String::new();
        let _ = std::io::BufRead::read_line(&mut std::io::BufReader::new(stdout), &mut line);
        let _ = tx.send(line);
    });
    let line = rx
        .recv_timeout(Duration::from_secs(20))
        .expect("Xvfb did not report a display within 20 s");
    let n: u32 = line
        .trim()
        .parse()
        .unwrap_or_else(|_| panic!("Xvfb reported no display number: {line:?}"));
    Some((n, reaper))
}

/// Whether display `:n` completes an X11 connection set-up the way Xlib starts one: the
/// abstract socket first, then the socket file; no authorisation (Xvfb needs none here).
fn accepts_clients(n: u32) -> Result<(), String> {
    use std::io::{Read, Write};
    use std::os::linux::net::SocketAddrExt;
    use std::os::unix::net::{SocketAddr, UnixStream};
    let path = format!("/tmp/.X11-unix/X{n}");
    let mut stream = SocketAddr::from_abstract_name(path.as_bytes())
        .and_then(|a| UnixStream::connect_addr(&a))
        .or_else(|_| UnixStream::connect(&path))
        .map_err(|e| format!("connect {path}: {e}"))?;
    stream
        .set_read_timeout(Some(Duration::from_secs(2)))
        .map_err(|e| e.to_string())?;
    // Little-endian, protocol 11.0, empty authorisation name and data.
    let request = [b'l', 0, 11, 0, 0, 0, 0, 0, 0, 0, 0, 0];
    stream
        .write_all(&request)
        .map_err(|e| format!("send: {e}"))?;
    let mut reply = [0u8; 8];
    stream
        .read_exact(&mut reply)
        .map_err(|e| format!("reply: {e}"))?;
    match reply[0] {
        1 => Ok(()),
        status => Err(format!("set-up status {status} (0 failed, 2 authenticate)")),
    }
}
