//! The browser end to end: `ferromol serve`'s server in-process on a real structure, the
//! built wasm client, and headless Debian chromium driven by playwright-core
//! (`e2e/browser.mjs`). Needs `crates/webclient/build.sh`, `apt-get install chromium` and
//! `npm install` in `crates/webclient/e2e` (`.ci/run` does all three). Without them the
//! tests fail in CI (`CI` set), saying which; elsewhere they say so loudly and pass, like the
//! GPU tests without an adapter.

use ferromol_core::Graph;
use ferromol_protocol::EncodeOptions;
use ferromol_script::{ScriptHost, ScriptOptions};
use ferromol_web::{serve, start, ServeConfig};
use std::net::SocketAddr;
use std::path::PathBuf;
use std::sync::Arc;

fn root() -> PathBuf {
    PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."))
}

/// `path` if it exists; otherwise a failure in CI, a loud notice and `None` elsewhere.
fn require(path: PathBuf, how: &str) -> Option<PathBuf> {
    if path.exists() {
        return Some(path);
    }
    let msg = format!("{} is missing: {how}", path.display());
    assert!(std::env::var_os("CI").is_none(), "{msg}");
    eprintln!("SKIPPED (not in CI): the browser test needs {msg}");
    None
}

/// Structure → spacefill → view, as `ferromol serve FILE` builds it.
fn project() -> String {
    let pdb = root().join("testdata/structures/1hvr.pdb");
    format!(
        "mmCreateView('main', 'View3D', '::view')
         mmCreateModule('StructureLoader', '::loader')
         mmSetParamValue('::loader::filename', {:?})
         mmCreateModule('SpacefillRenderer', '::repr')
         mmCreateCall('StructureCall', '::repr::input', '::loader::output')
         mmCreateCall('SceneCall', '::view::objects', '::repr::objects')",
        pdb.display().to_string()
    )
}

async fn start_server(assets: PathBuf) -> SocketAddr {
    let project = project();
    let session = start(
        Box::new(move || {
            let g = Graph::new(Arc::new(ferromol_modules::registry()));
            let host = ScriptHost::new(g, ScriptOptions::default()).map_err(|e| e.to_string())?;
            host.run_code(&project, "browser test project")
                .map_err(|e| e.to_string())?;
            Ok(host)
        }),
        EncodeOptions::default(),
    )
    .expect("session starts");
    let cfg = ServeConfig {
        bind: ([127, 0, 0, 1], 0).into(),
        token: None,
        max_client_message: 64 << 10,
        assets: Some(assets),
    };
    let (tx, rx) = tokio::sync::oneshot::channel();
    tokio::spawn(async move {
        serve(session, cfg, move |a| {
            let _ = tx.send(a);
        })
        .await
        .expect("serves")
    });
    rx.await.expect("bound")
}

/// Runs the playwright script for `backend` and returns its result object (`None`: the
/// prerequisites are missing outside CI).
async fn run_browser(backend: &str) -> Option<serde_json::Value> {
    let root = root();
    let pkg = require(
        root.join("target/webclient/pkg/ferromol_webclient_bg.wasm"),
        "build the client with crates/webclient/build.sh",
    )?;
    let chromium = PathBuf::from(std::env::var("CHROMIUM").unwrap_or("/usr/bin/chromium".into()));
    let chromium = require(chromium, "apt-get install chromium (or set CHROMIUM)")?;
    let e2e = root.join("crates/webclient/e2e");
    require(
        e2e.join("node_modules/playwright-core"),
        "run `npm install` in crates/webclient/e2e",
    )?;
    let addr = start_server(pkg.parent().expect("pkg folder").to_path_buf()).await;
    let out = root.join("target/e2e");
    let backend = backend.to_string();
    let output = tokio::task::spawn_blocking(move || {
        std::process::Command::new("node")
            .arg(e2e.join("browser.mjs"))
            .env("FERROMOL_URL", format!("http://{addr}/"))
            .env("FERROMOL_BACKEND", &backend)
            .env("FERROMOL_OUT", &out)
            .env("FERROMOL_PARAM", "::repr::size_factor")
            .env("FERROMOL_PARAM_VALUE", "0.5")
            .env("CHROMIUM", &chromium)
            .output()
            .expect("node runs (apt-get install nodejs)")
    })
    .await
    .expect("joins");
    let stdout = String::from_utf8_lossy(&output.stdout);
    let line = stdout
        .lines()
        .find_map(|l| l.strip_prefix("FERROMOL_RESULT "))
        .unwrap_or_else(|| {
            panic!(
                "the browser script printed no result\nstdout:\n{stdout}\nstderr:\n{}",
                String::from_utf8_lossy(&output.stderr)
            )
        });
    let result: serde_json::Value = serde_json::from_str(line).expect("result is JSON");
    eprintln!("{}", serde_json::to_string_pretty(&result).unwrap());
    assert_eq!(result["ok"], true, "browser run failed: {result:#}");
    Some(result)
}

/// Checks what every backend must show: molecule pixels, the edit reaching the graph, the
/// smaller spheres in the new frame, and a PNG from the screenshot button.
fn check(result: &serde_json::Value) {
    assert_eq!(
        result["spheres"].as_u64(),
        Some(1890),
        "1hvr's atoms as spheres"
    );
    let before = result["before"]["fraction"].as_f64().expect("coverage");
    assert!(
        before > 0.3,
        "the molecule covers {before:.3} of the canvas middle"
    );
    // The default post chain's ambient occlusion darkens the molecule's contacts.
    let with = result["before"]["luminance"].as_f64().expect("luminance");
    let without = result["no_ssao"]["luminance"]
        .as_f64()
        .expect("luminance without");
    assert!(
        with < without - 2.0,
        "ambient occlusion darkens the molecule (mean {with:.1} with, {without:.1} without)"
    );
    assert_eq!(result["param_applied"], true);
    let full = result["before"]["whole"].as_f64().expect("coverage");
    let after = result["after"]["whole"].as_f64().expect("coverage after");
    assert!(
        after < full * 0.9,
        "halving the radii shrinks the covered area ({full:.3} → {after:.3})"
    );
    assert!(result["screenshot_bytes"].as_u64().unwrap_or(0) > 1000);
    // The click on a molecule pixel named one of 1hvr's atoms (HIV protease: chains A, B).
    let pick = &result["pick"];
    let info = &pick["info"];
    let atom = info["atom"].as_u64().expect("the server named an atom");
    assert!(atom < 1890, "atom {atom}");
    assert_eq!(
        pick["hit"][2].as_u64(),
        Some(atom),
        "spacefill groups are atoms"
    );
    let chain = info["chain_name"].as_str().unwrap_or_default();
    assert!(chain == "A" || chain == "B", "chain {chain:?}");
    assert_eq!(
        info["residue_name"].as_str().map(str::len),
        Some(3),
        "{info}"
    );
    assert!(!info["atom_name"].as_str().unwrap_or_default().is_empty());
    assert_eq!(pick["shown"], info["label"], "the page shows the atom");
    // The click selected the atom's residue in the server's graph and the page marks it.
    let sel = &result["selection"];
    let param = sel["param"].as_str().unwrap_or_default();
    assert!(
        param.starts_with("index "),
        "marking::selection = {param:?}"
    );
    let count = sel["count"].as_u64().unwrap_or(0);
    assert!(
        (1..=30).contains(&count),
        "one residue's atoms are selected: {count} ({param})"
    );
    let green = |k: &str| result[k]["green"].as_u64().expect("green pixels");
    assert!(
        green("selected") > green("before") + 20,
        "the selected residue is drawn in the select colour ({} → {} green pixels)",
        green("before"),
        green("selected")
    );
}

/// WebGPU in headless chromium: Dawn on SwiftShader's Vulkan, the page composited through
/// ANGLE on SwiftShader (the flags are in `e2e/browser.mjs`; without them the swap chain has
/// no shared-image backing and the device is lost at the first present).
#[tokio::test(flavor = "multi_thread")]
async fn webgpu_page_shows_molecule() {
    let Some(result) = run_browser("webgpu").await else {
        return;
    };
    assert_eq!(result["backend"], "webgpu");
    assert!(
        !result["console"].to_string().contains("GPU error"),
        "no WebGPU validation errors: {:#}",
        result["console"]
    );
    check(&result);
}

#[tokio::test(flavor = "multi_thread")]
async fn webgl2_page_shows_molecule_and_edits_graph() {
    let Some(result) = run_browser("webgl2").await else {
        return;
    };
    assert_eq!(result["backend"], "webgl2");
    // The post passes compile on WebGL2 (depth read through float bindings there).
    let console = result["console"].to_string();
    for bad in ["GPU error", "Shader", "shader", "panic"] {
        assert!(
            !console.contains(bad),
            "no shader or GPU errors on WebGL2 ({bad}): {:#}",
            result["console"]
        );
    }
    check(&result);
}
