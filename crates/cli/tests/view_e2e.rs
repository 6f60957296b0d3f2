//! `ferromol view` end to end in a real X11 window under Xvfb: open a structure from the
//! shared data set, rotate and pick with real input events, press F2, and check that the
//! screenshot shows the molecule, the window capture shows the panels, and the PNG's
//! embedded project renders the scene again.
//!
//! Xvfb is started when `DISPLAY` is unset; without Xvfb or xdotool the test fails in CI
//! (`CI` set) and says loudly that it did not run elsewhere.

#[path = "support/display.rs"]
mod display;

use display::{display, have, Reaper};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .canonicalize()
        .unwrap()
}

fn xdotool(display: &str, args: &[&str]) -> String {
    let out = Command::new("xdotool")
        .args(args)
        .env("DISPLAY", display)
        .output()
        .expect("xdotool runs");
    String::from_utf8_lossy(&out.stdout).trim().to_string()
}

/// Waits for `path` to exist and stop growing (a PNG being written).
fn wait_file(path: &Path, timeout: Duration) -> bool {
    let start = Instant::now();
    let mut last = None;
    while start.elapsed() < timeout {
        let len = std::fs::metadata(path).map(|m| m.len()).ok();
        if len.is_some() && len == last {
            return true;
        }
        last = len;
        std::thread::sleep(Duration::from_millis(500));
    }
    false
}

/// Fraction of pixels differing from `bg` by more than a small tolerance.
fn coverage(img: &ferromol_render::RgbaImage, rect: (u32, u32, u32, u32), bg: [u8; 3]) -> f64 {
    let (x0, y0, x1, y1) = rect;
    let mut hit = 0usize;
    let mut all = 0usize;
    for y in y0..y1.min(img.height) {
        for x in x0..x1.min(img.width) {
            let i = ((y * img.width + x) * 4) as usize;
            let d: i32 = (0..3)
                .map(|k| (img.pixels[i + k] as i32 - bg[k] as i32).abs())
                .sum();
            hit += (d > 24) as usize;
            all += 1;
        }
    }
    hit as f64 / all.max(1) as f64
}

#[test]
fn view_opens_a_structure_takes_input_and_writes_a_screenshot() {
    let ci = std::env::var_os("CI").is_some();
    let tools = have("xdotool");
    let Some((display, _xvfb)) = display().filter(|_| tools) else {
        assert!(
            !ci,
            "CI needs Xvfb and xdotool for the viewer test (apt-get install xvfb xdotool)"
        );
        eprintln!("\n*** NOT RUN: no DISPLAY/Xvfb or no xdotool; install xvfb and xdotool ***\n");
        return;
    };
    let dir = std::env::temp_dir().join(format!("ferromol-view-e2e-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let input = repo().join("../shared/data/structures/adk_open.pdb");
    assert!(input.exists(), "{} is missing", input.display());
    let log = std::fs::File::create(dir.join("viewer.log")).unwrap();
    let viewer = Command::new(env!("CARGO_BIN_EXE_ferromol"))
        .arg("view")
        .arg(&input)
        .arg("--screenshot-dir")
        .arg(&dir)
        .env("DISPLAY", &display)
        .env_remove("WAYLAND_DISPLAY")
        .env("FERROMOL_RECENT", dir.join("recent.txt"))
        .env("FERROMOL_LOG", "info")
        .stdout(Stdio::null())
        .stderr(log)
        .spawn()
        .expect("ferromol view starts");
    let mut viewer = Reaper(viewer);
    let viewer_log = || std::fs::read_to_string(dir.join("viewer.log")).unwrap_or_default();
    // The window appears.
    let start = Instant::now();
    let window = loop {
        if let Ok(Some(status)) = viewer.0.try_wait() {
            panic!("ferromol view exited ({status}):\n{}", viewer_log());
        }
        let w = xdotool(&display, &["search", "--name", "^ferromol$"]);
        if let Some(id) = w.lines().next().filter(|l| !l.is_empty()) {
            break id.to_string();
        }
        assert!(
            start.elapsed() < Duration::from_secs(90),
            "no window:\n{}",
            viewer_log()
        );
        std::thread::sleep(Duration::from_millis(250));
    };
    xdotool(&display, &["windowfocus", "--sync", &window]);
    // Wait for the structure to load and the first frame to be drawn (lavapipe is slow on
    // loaded machines): the recent list is written at open, the frame takes longer.
    std::thread::sleep(Duration::from_secs(8));
    // Rotate with a left drag over the 3D view, then click (pick) the middle of the molecule.
    let geometry = xdotool(&display, &["getwindowgeometry", "--shell", &window]);
    let get = |k: &str| -> i32 {
        geometry
            .lines()
            .find_map(|l| l.strip_prefix(&format!("{k}=")))
            .and_then(|v| v.parse().ok())
            .unwrap_or(0)
    };
    let (w, h) = (get("WIDTH"), get("HEIGHT"));
    assert!(w > 600 && h > 400, "window geometry: {geometry}");
    let (cx, cy) = (w * 3 / 5, h / 2);
    let s = |v: i32| v.to_string();
    xdotool(
        &display,
        &["mousemove", "--window", &window, &s(cx), &s(cy)],
    );
    xdotool(&display, &["mousedown", "1"]);
    for k in 1..=10 {
        xdotool(
            &display,
            &[
                "mousemove",
                "--window",
                &window,
                &s(cx + 8 * k),
                &s(cy + 3 * k),
            ],
        );
        std::thread::sleep(Duration::from_millis(30));
    }
    xdotool(&display, &["mouseup", "1"]);
    std::thread::sleep(Duration::from_millis(500));
    xdotool(
        &display,
        &["mousemove", "--window", &window, &s(cx), &s(cy)],
    );
    std::thread::sleep(Duration::from_millis(300));
    xdotool(&display, &["click", "1"]);
    std::thread::sleep(Duration::from_secs(2));
    // F2 until a screenshot with the molecule arrives (the first frame may still be coming).
    let shots = |prefix: &str| -> Vec<PathBuf> {
        let mut v: Vec<PathBuf> = std::fs::read_dir(&dir)
            .unwrap()
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| {
                p.file_name()
                    .is_some_and(|n| n.to_string_lossy().starts_with(prefix))
            })
            .collect();
        v.sort();
        v
    };
    let mut shot = None;
    for _ in 0..6 {
        let before = shots("ferromol-screenshot-").len();
        xdotool(&display, &["key", "F2"]);
        let start = Instant::now();
        while shots("ferromol-screenshot-").len() == before
            && start.elapsed() < Duration::from_secs(40)
        {
            std::thread::sleep(Duration::from_millis(250));
        }
        let Some(p) = shots("ferromol-screenshot-").into_iter().nth(before) else {
            continue;
        };
        assert!(wait_file(&p, Duration::from_secs(20)));
        let img = ferromol_render::read_png(&p).unwrap();
        let c = coverage(&img, (0, 0, img.width, img.height), [255, 255, 255]);
        eprintln!(
            "{}: {}×{}, {:.1} % molecule",
            p.display(),
            img.width,
            img.height,
            c * 100.0
        );
        if c > 0.03 {
            let n: String = p
                .file_stem()
                .unwrap()
                .to_string_lossy()
                .trim_start_matches("ferromol-screenshot-")
                .to_string();
            shot = Some((n, p, img));
            break;
        }
        std::thread::sleep(Duration::from_secs(3));
    }
    let Some((n, shot, img)) = shot else {
        panic!("no screenshot showed the molecule:\n{}", viewer_log());
    };
    assert!(img.width > 300 && img.height > 200);
    // The project is embedded, with the camera the user left.
    let project = ferromol_render::read_png_project(&shot).expect("embedded project");
    assert!(project.contains("mmCreateView"), "{project}");
    assert!(project.contains("adk_open.pdb"), "{project}");
    assert!(
        project.contains("camera::auto_fit\", \"false\""),
        "{project}"
    );
    // The window capture shows the panels beside the molecule.
    let window_png = dir.join(format!("ferromol-window-{n}.png"));
    assert!(
        wait_file(&window_png, Duration::from_secs(20)),
        "no window capture:\n{}",
        viewer_log()
    );
    let win = ferromol_render::read_png(&window_png).unwrap();
    assert!(win.width >= img.width && win.height >= img.height);
    // The parameter panel (egui's dark theme) on the left is not the white 3D background,
    // and it has text on it.
    let panel = (4, win.height / 4, 200, win.height * 3 / 4);
    assert!(
        coverage(&win, panel, [255, 255, 255]) > 0.9,
        "no panel on the left"
    );
    let dark = {
        let i = ((win.height / 2 * win.width + 100) * 4) as usize;
        [win.pixels[i], win.pixels[i + 1], win.pixels[i + 2]]
    };
    assert!(
        coverage(&win, panel, dark) > 0.01,
        "the left panel holds no text"
    );
    let view = (
        win.width / 3,
        win.height / 4,
        win.width * 9 / 10,
        win.height * 3 / 4,
    );
    assert!(
        coverage(&win, view, [255, 255, 255]) > 0.03,
        "no molecule in the window"
    );
    // Clicking a pixel that shows the molecule selects its residue (picking on the GPU, the
    // atom found from the pick depth).
    let (x0, y0, x1, y1) = view;
    let target = (y0..y1)
        .step_by(4)
        .flat_map(|y| (x0..x1).step_by(4).map(move |x| (x, y)))
        .find(|&(x, y)| {
            let i = ((y * win.width + x) * 4) as usize;
            // The cartoon's blue, well inside a ribbon (its neighbours are blue too).
            let blue = |i: usize| win.pixels[i + 2] > 120 && win.pixels[i] < 90;
            blue(i) && blue(i + 8) && blue(i + 8 * win.width as usize)
        })
        .expect("a molecule pixel in the window capture");
    xdotool(
        &display,
        &[
            "mousemove",
            "--window",
            &window,
            &s(target.0 as i32 + 1),
            &s(target.1 as i32 + 1),
        ],
    );
    std::thread::sleep(Duration::from_millis(500));
    xdotool(&display, &["click", "1"]);
    let start = Instant::now();
    while !viewer_log().contains("viewer: selected") && start.elapsed() < Duration::from_secs(20) {
        std::thread::sleep(Duration::from_millis(250));
    }
    let log = viewer_log();
    drop(viewer);
    assert!(
        log.contains("viewer: selected"),
        "the click selected nothing:\n{log}"
    );
    // Opening the PNG restores the scene: render it again from its embedded project.
    let again = dir.join("again.png");
    let out = Command::new(env!("CARGO_BIN_EXE_ferromol"))
        .args(["render"])
        .arg(&shot)
        .arg("-o")
        .arg(&again)
        .args(["--width", "320", "--height", "240"])
        .current_dir(repo())
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let re = ferromol_render::read_png(&again).unwrap();
    assert!(coverage(&re, (0, 0, re.width, re.height), [255, 255, 255]) > 0.03);
}
