//! The module graph: registry, connections, validation, laziness, frames, parallelism.

use ferromol_core::*;
use ferromol_testkit::*;
use std::time::Duration;

fn get(g: &Graph, slot: &str, frame: u32) -> Versioned<i64> {
    g.pull::<GetData<IntCall>>(slot, FrameRequest { frame })
        .unwrap()
}

#[test]
fn registry_lists_types_slots_and_params() {
    let r = registry();
    let scale = r.module("scale").unwrap();
    assert_eq!(scale.callers[0].name, "in");
    assert_eq!(scale.callers[0].call, "IntCall");
    assert_eq!(scale.callees[0].intents, &["extent", "data"]);
    assert_eq!(scale.params[0].name, "factor");
    assert_eq!(r.call("IntCall").unwrap().intents, &["extent", "data"]);
    let json = r.to_json();
    assert_eq!(json["modules"][1]["name"], "Scale");
    assert_eq!(json["modules"][1]["params"][0]["kind"]["type"], "int");
    assert!(r.to_text().contains("in  in (IntCall) — value to scale"));
}

#[test]
fn mismatched_call_names_both_slots_and_types() {
    let mut g = Graph::new(registry());
    g.create_module("FloatSource", "::f").unwrap();
    g.create_module("Scale", "::s").unwrap();
    let err = g.connect("IntCall", "::s::in", "::f::out").unwrap_err();
    let msg = err.to_string();
    assert!(msg.contains("::s::in") && msg.contains("::f::out"), "{msg}");
    assert!(
        msg.contains("IntCall") && msg.contains("FloatCall"),
        "{msg}"
    );
    assert!(matches!(
        g.connect("Nope", "::s::in", "::f::out"),
        Err(GraphError::UnknownCallType(_))
    ));
    let err = g
        .connect("IntCall", "::s::nope", "::f::out")
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("has no caller slot `nope`; it has: in"),
        "{err}"
    );
}

#[test]
fn validation_reports_unconnected_required_slots() {
    let mut g = Graph::new(registry());
    g.create_module("Scale", "lonely").unwrap();
    g.create_module("Everything", "opt").unwrap();
    let err = g.validate().unwrap_err().to_string();
    assert!(
        err.contains("`::lonely::in` (IntCall) is not connected"),
        "{err}"
    );
    assert!(
        !err.contains("::opt::in"),
        "optional slots are not reported: {err}"
    );
    g.create_module("Counter", "c").unwrap();
    g.connect("IntCall", "::lonely::in", "::c::out").unwrap();
    g.validate().unwrap();
    // Pulling an unconnected slot is an error, not a panic.
    g.disconnect("::lonely::in", "::c::out").unwrap();
    let err = g
        .pull::<GetData<IntCall>>("::lonely::out", FrameRequest::default())
        .unwrap_err();
    assert!(err.to_string().contains("not connected"));
}

#[test]
fn recomputes_only_when_versions_change() {
    let mut g = Graph::new(registry());
    g.create_module("Counter", "lz_src").unwrap();
    g.create_module("Scale", "lz_scale").unwrap();
    g.connect("IntCall", "::lz_scale::in", "::lz_src::out")
        .unwrap();
    g.set_param("::lz_src::base", "5").unwrap();

    let a = get(&g, "::lz_scale::out", 0);
    let b = get(&g, "::lz_scale::out", 0);
    assert_eq!(*a.data, 10);
    assert_eq!(a.version, b.version, "repeated pull, same version");
    assert!(
        std::sync::Arc::ptr_eq(&a.data, &b.data),
        "zero copy: the same Arc"
    );
    assert_eq!((runs("lz_src"), runs("lz_scale")), (1, 1));

    // Setting a parameter to its current value changes nothing.
    assert!(!g.set_param("::lz_scale::factor", "2").unwrap());
    get(&g, "::lz_scale::out", 0);
    assert_eq!((runs("lz_src"), runs("lz_scale")), (1, 1));

    // A parameter that does not affect the payload causes no recomputation.
    g.set_param("::lz_scale::label", "y").unwrap();
    get(&g, "::lz_scale::out", 0);
    assert_eq!((runs("lz_src"), runs("lz_scale")), (1, 1));

    // The transform's parameter: only the transform recomputes.
    g.set_param("::lz_scale::factor", "3").unwrap();
    let c = get(&g, "::lz_scale::out", 0);
    assert_eq!(*c.data, 15);
    assert_ne!(c.version, a.version);
    assert_eq!((runs("lz_src"), runs("lz_scale")), (1, 2));

    // The source's parameter: both recompute, once.
    g.set_param("::lz_src::base", "7").unwrap();
    assert_eq!(*get(&g, "::lz_scale::out", 0).data, 21);
    get(&g, "::lz_scale::out", 0);
    assert_eq!((runs("lz_src"), runs("lz_scale")), (2, 3));
}

#[test]
fn sources_may_answer_another_frame() {
    let mut g = Graph::new(registry());
    g.create_module("Counter", "fr_src").unwrap();
    g.create_module("Scale", "fr_scale").unwrap();
    g.connect("IntCall", "::fr_scale::in", "::fr_src::out")
        .unwrap();
    g.set_param("::fr_src::frames", "3").unwrap();
    let ext = g
        .pull::<GetExtent<IntCall>>("::fr_scale::out", FrameRequest { frame: 0 })
        .unwrap();
    assert_eq!(ext.frame_count, 3);
    let v = get(&g, "::fr_scale::out", 1);
    assert_eq!((v.version.frame, *v.data), (1, 2));
    let v = get(&g, "::fr_scale::out", 7);
    assert_eq!(v.version.frame, 2, "the consumer sees which frame it got");
    assert_eq!(*v.data, 4);
}

#[test]
fn independent_branches_compute_concurrently() {
    let mut g = Graph::new(registry());
    g.create_module("Rendezvous", "left").unwrap();
    g.create_module("Rendezvous", "right").unwrap();
    g.create_module("Sum", "sum").unwrap();
    g.connect("IntCall", "::sum::a", "::left::out").unwrap();
    g.connect("IntCall", "::sum::b", "::right::out").unwrap();
    // Each branch only returns once the other is running too: a sequential pull would time out.
    let v = g
        .pull::<GetData<IntCall>>("::sum::out", FrameRequest::default())
        .unwrap();
    assert_eq!(*v.data, 2);
}

#[test]
fn diamonds_share_one_upstream_computation() {
    let mut g = Graph::new(registry());
    g.create_module("Counter", "dm_src").unwrap();
    g.create_module("Scale", "dm_a").unwrap();
    g.create_module("Scale", "dm_b").unwrap();
    g.create_module("Sum", "dm_sum").unwrap();
    g.connect("IntCall", "::dm_a::in", "::dm_src::out").unwrap();
    g.connect("IntCall", "::dm_b::in", "::dm_src::out").unwrap();
    g.connect("IntCall", "::dm_sum::a", "::dm_a::out").unwrap();
    g.connect("IntCall", "::dm_sum::b", "::dm_b::out").unwrap();
    g.set_param("::dm_src::base", "1").unwrap();
    assert_eq!(*get(&g, "::dm_sum::out", 0).data, 4);
    assert_eq!(runs("dm_src"), 1);
}

#[test]
fn long_computations_run_off_the_pulling_thread() {
    let (tx, rx) = std::sync::mpsc::channel();
    *GATE.lock().unwrap() = Some(rx);
    let mut g = Graph::new(registry());
    g.create_module("Counter", "bg_src").unwrap();
    g.create_module("Slow", "bg_slow").unwrap();
    g.connect("IntCall", "::bg_slow::in", "::bg_src::out")
        .unwrap();
    g.set_param("::bg_src::base", "3").unwrap();

    // Nothing computed yet: the pull returns at once with "computing".
    let err = g
        .pull::<GetData<IntCall>>("::bg_slow::out", FrameRequest::default())
        .unwrap_err();
    assert!(err.to_string().contains("computing"));
    let seen = g.notifier().count();
    tx.send(()).unwrap();
    g.notifier().wait_past(seen, Duration::from_secs(10));
    assert_eq!(*get(&g, "::bg_slow::out", 0).data, 9);

    // A change starts a new job; the last good value is served meanwhile.
    g.set_param("::bg_src::base", "4").unwrap();
    assert_eq!(
        *get(&g, "::bg_slow::out", 0).data,
        9,
        "last good version while computing"
    );
    let seen = g.notifier().count();
    tx.send(()).unwrap();
    g.notifier().wait_past(seen, Duration::from_secs(10));
    assert_eq!(*get(&g, "::bg_slow::out", 0).data, 16);
}

#[test]
fn cycles_and_double_connections_are_refused() {
    let mut g = Graph::new(registry());
    g.create_module("Scale", "p").unwrap();
    g.create_module("Scale", "q").unwrap();
    g.connect("IntCall", "::p::in", "::q::out").unwrap();
    assert!(matches!(
        g.connect("IntCall", "::q::in", "::p::out"),
        Err(GraphError::Cycle { .. })
    ));
    assert!(matches!(
        g.connect("IntCall", "::p::in", "::p::out"),
        Err(GraphError::AlreadyConnected(_))
    ));
    g.disconnect("::p::in", "::q::out").unwrap();
    assert!(matches!(
        g.connect("IntCall", "::p::in", "::p::out"),
        Err(GraphError::Cycle { .. })
    ));
}

#[test]
fn delete_and_rename_keep_the_graph_consistent() {
    let mut g = Graph::new(registry());
    g.create_module("Counter", "src").unwrap();
    g.create_module("Scale", "s").unwrap();
    g.connect("IntCall", "::s::in", "::src::out").unwrap();
    assert!(matches!(
        g.create_module("Counter", "src"),
        Err(GraphError::DuplicateModule(_))
    ));
    assert!(matches!(
        g.create_module("Counter", "bad name"),
        Err(GraphError::InvalidName(_))
    ));
    assert!(matches!(
        g.create_module("Nope", "x"),
        Err(GraphError::UnknownModuleType(_))
    ));
    g.rename_module("::src", "source").unwrap();
    assert_eq!(g.caller_path(g.calls()[0].caller), "::s::in");
    assert_eq!(g.callee_path(g.calls()[0].callee), "::source::out");
    g.set_param("::source::base", "2").unwrap();
    assert_eq!(g.param("::SOURCE::base").unwrap(), "2");
    g.delete_module("source").unwrap();
    assert!(g.calls().is_empty());
    assert!(g.validate().is_err());
    assert!(matches!(
        g.param("::source::base"),
        Err(GraphError::NoSuchParam(_))
    ));
}

#[test]
fn commands_from_other_threads_apply_between_frames() {
    let mut g = Graph::new(registry());
    let q = CommandQueue::new();
    let q2 = q.clone();
    let (reply_ok, reply_bad) = std::thread::spawn(move || {
        let ok = q2.push_with_reply(Command::CreateModule {
            type_name: "Counter".into(),
            name: "c".into(),
        });
        q2.push(Command::SetParam {
            path: "::c::base".into(),
            value: "9".into(),
        });
        let bad = q2.push_with_reply(Command::SetParam {
            path: "::c::base".into(),
            value: "nine".into(),
        });
        (ok, bad)
    })
    .join()
    .unwrap();
    assert!(
        g.find("c").is_none(),
        "nothing happens until the owner applies the queue"
    );
    assert_eq!(g.apply_queued(&q), 3);
    assert_eq!(reply_ok.recv().unwrap(), Ok(CommandOutput::Done));
    let err = reply_bad.recv().unwrap().unwrap_err().to_string();
    assert!(
        err.contains("::c::base") && err.contains("an integer in -1000..=1000"),
        "{err}"
    );
    assert_eq!(g.param("::c::base").unwrap(), "9");
}

#[test]
fn script_pulls_summaries_of_data_calls() {
    let mut g = Graph::new(registry());
    g.create_module("Counter", "sp").unwrap();
    g.set_param("::sp::base", "41").unwrap();
    let v = g.pull_summary("::sp::out", 0).unwrap();
    assert_eq!(v["value"], 41);
    assert_eq!(v["frame"], 0);
}
