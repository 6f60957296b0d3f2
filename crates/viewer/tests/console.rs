//! The viewer's remote console endpoint: `ferromol console`'s client code talks to a headless
//! viewer over the same authenticated WebSocket protocol as `ferromol serve`; the Lua runs on
//! the viewer's graph thread in the sandbox and its answer (or error) comes back.

mod common;

use common::{app_with, harness, hvr, options, scratch, settle};
use ferromol_core::ParamValue;
use ferromol_web::{run_console, ConsoleError, ServeConfig};

const TOKEN: &str = "s3cret-token";

#[test]
fn console_lua_edits_the_viewers_graph_and_wrong_tokens_are_refused() {
    let dir = scratch("console");
    let mut o = options(&dir, Some(hvr()));
    o.console = Some(ServeConfig {
        bind: ([127, 0, 0, 1], 0).into(),
        token: Some(TOKEN.into()),
        ..ServeConfig::default()
    });
    let mut h = harness(app_with(o));
    settle(&mut h, "the graph", |a| a.snapshot.modules.len() == 3);
    let addr = h.state().console_addr().expect("the console listens");
    assert!(addr.ip().is_loopback() && addr.port() != 0);
    let url = format!("ws://{addr}/ws");
    let rt = tokio::runtime::Builder::new_current_thread()
        .enable_all()
        .build()
        .unwrap();
    let run = |token: Option<&str>, code: &str| rt.block_on(run_console(&url, token, code));

    for token in [None, Some("wrong")] {
        match run(token, "mmSetParamValue('::view::fog', 'false')") {
            Err(ConsoleError::Connection(_, why)) => {
                assert!(why.contains("401"), "refusal: {why}")
            }
            other => panic!("token {token:?} let in: {other:?}"),
        }
    }
    assert_eq!(h.state().graph_param("::view::fog").unwrap(), "true");

    // `ferromol console -e` with the right token: runs between frames, answers with the result.
    let out = run(
        Some(TOKEN),
        "mmSetParamValue('::view::fog', 'false') return mmGetParamValue('::view::fog')",
    )
    .expect("the console answers");
    assert_eq!(out, "false");
    assert_eq!(h.state().graph_param("::view::fog").unwrap(), "false");
    settle(&mut h, "the panel showing the console's edit", |a| {
        a.snapshot
            .param("::view::fog")
            .is_some_and(|p| p.value == ParamValue::Bool(false) && !p.is_default)
    });
    // Graph edits too: the editor and the panel see the new module.
    run(Some(TOKEN), "mmCreateModule('AtomSelection', '::sel')").unwrap();
    settle(&mut h, "the console's module", |a| {
        a.snapshot.module("sel").is_some()
    });
    // The host lives on between requests, as in `ferromol serve`.
    run(Some(TOKEN), "answer = 41").unwrap();
    assert_eq!(run(Some(TOKEN), "return answer + 1").unwrap(), "42");

    // Errors come back as errors, and the sandbox holds.
    match run(Some(TOKEN), "error('no such thing')") {
        Err(ConsoleError::Remote(text)) => assert!(text.contains("no such thing"), "{text}"),
        other => panic!("a Lua error was answered with {other:?}"),
    }
    match run(Some(TOKEN), "return os.execute('true')") {
        Err(ConsoleError::Remote(_)) => {}
        other => panic!("the sandbox let os.execute through: {other:?}"),
    }
    // The log panel lists what the console ran.
    settle(&mut h, "the console's chunks in the log", |a| {
        a.log
            .entries()
            .any(|e| e.text.contains("console: answer = 41"))
    });
}

#[test]
fn a_public_console_without_a_token_is_refused() {
    let dir = scratch("console-public");
    let mut o = options(&dir, None);
    o.console = Some(ServeConfig {
        bind: ([0, 0, 0, 0], 0).into(),
        token: None,
        ..ServeConfig::default()
    });
    let h = harness(app_with(o));
    assert!(h.state().console_addr().is_none());
    let why = h
        .state()
        .log
        .last_error()
        .map(|e| e.text.clone())
        .unwrap_or_default();
    assert!(why.contains("--token"), "{why}");
}
