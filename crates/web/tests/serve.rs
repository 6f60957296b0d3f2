//! `ferromol serve` end to end over loopback: real structures, real WebSocket clients.

use ferromol_core::Graph;
use ferromol_data::scene::{Primitive, Scene};
use ferromol_protocol::{decode, encode, EncodeOptions, Message, SelectMode, DEFAULT_MAX_MESSAGE};
use ferromol_script::{ScriptHost, ScriptOptions};
use ferromol_web::diff::{self, SceneCopy};
use ferromol_web::{run_console, serve, start, ServeConfig};
use futures_util::{SinkExt, StreamExt};
use std::net::SocketAddr;
use std::sync::Arc;
use std::time::Duration;
use tokio::net::TcpStream;
use tokio_tungstenite::tungstenite::Message as WsMessage;
use tokio_tungstenite::{MaybeTlsStream, WebSocketStream};

type Ws = WebSocketStream<MaybeTlsStream<TcpStream>>;

fn testdata(p: &str) -> String {
    format!("{}/../../testdata/{p}", env!("CARGO_MANIFEST_DIR"))
}

fn shared(p: &str) -> String {
    let path = format!("{}/../../../shared/data/{p}", env!("CARGO_MANIFEST_DIR"));
    assert!(
        std::path::Path::new(&path).exists(),
        "{path} is missing (../shared/data)"
    );
    path
}

/// Structure → spacefill → view, as `ferromol serve FILE` builds it.
fn spacefill_project(loader: &str) -> String {
    format!(
        "mmCreateView('main', 'View3D', '::view')
         {loader}
         mmCreateModule('SpacefillRenderer', '::repr')
         mmCreateCall('StructureCall', '::repr::input', '::loader::output')
         mmCreateCall('SceneCall', '::view::objects', '::repr::objects')"
    )
}

async fn start_server(project: String, token: Option<&str>) -> SocketAddr {
    let session = start(
        Box::new(move || {
            let g = Graph::new(Arc::new(ferromol_modules::registry()));
            let host = ScriptHost::new(g, ScriptOptions::default()).map_err(|e| e.to_string())?;
            host.run_code(&project, "test project")
                .map_err(|e| e.to_string())?;
            Ok(host)
        }),
        EncodeOptions::default(),
    )
    .expect("session starts");
    let cfg = ServeConfig {
        bind: ([127, 0, 0, 1], 0).into(),
        token: token.map(str::to_string),
        max_client_message: 64 << 10,
        assets: None,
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

fn pdb_loader() -> String {
    format!(
        "mmCreateModule('StructureLoader', '::loader') mmSetParamValue('::loader::filename', {:?})",
        testdata("structures/1hvr.pdb")
    )
}

async fn connect(addr: SocketAddr, query: &str) -> Ws {
    let (ws, _) = tokio_tungstenite::connect_async(format!("ws://{addr}/ws{query}"))
        .await
        .expect("connects");
    ws
}

async fn next(ws: &mut Ws) -> Message {
    loop {
        let m = tokio::time::timeout(Duration::from_secs(60), ws.next())
            .await
            .expect("a message within 60 s")
            .expect("stream open")
            .expect("no error");
        if let WsMessage::Binary(b) = m {
            return decode(&b, DEFAULT_MAX_MESSAGE).expect("server frames decode");
        }
    }
}

/// Reads the greeting (Hello, Params, Scene) and returns the client's copy of the scene.
async fn greeting(ws: &mut Ws) -> SceneCopy {
    assert!(matches!(next(ws).await, Message::Hello { .. }));
    assert!(matches!(next(ws).await, Message::Params(_)));
    let mut copy = SceneCopy::default();
    let m = next(ws).await;
    assert!(matches!(m, Message::Scene(_)), "{m:?}");
    copy.apply(&m).unwrap();
    copy
}

async fn send(ws: &mut Ws, m: &Message) {
    ws.send(WsMessage::Binary(
        encode(m, EncodeOptions::default()).into(),
    ))
    .await
    .unwrap();
}

fn sphere_count(s: &Scene) -> usize {
    s.objects
        .iter()
        .filter(|o| matches!(o.primitive, Primitive::Spheres { .. }))
        .map(|o| o.primitive.element_count())
        .sum()
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn scene_reaches_the_client_and_a_theme_change_sends_style_only() {
    let addr = start_server(spacefill_project(&pdb_loader()), None).await;
    let mut ws = connect(addr, "").await;
    let copy = greeting(&mut ws).await;
    assert_eq!(
        sphere_count(&copy.scene),
        1890,
        "1hvr's atoms arrive as spheres"
    );
    let id = copy.ids[0];
    send(
        &mut ws,
        &Message::SetParam {
            path: "::repr::color::theme".into(),
            value: "uniform".into(),
        },
    )
    .await;
    let mut saw_style = false;
    let mut saw_reply = false;
    while !(saw_style && saw_reply) {
        match next(&mut ws).await {
            Message::Reply { ok, text, .. } => {
                assert!(ok, "{text}");
                saw_reply = true;
            }
            Message::Style { id: i, .. } if i == id => saw_style = true,
            Message::Params(json) => assert!(json.contains("\"value\":\"uniform\"")),
            Message::Object { .. } | Message::Scene(_) | Message::Positions { .. } => {
                panic!("a recolour must not resend geometry")
            }
            _ => {}
        }
    }
    // A bad value is refused with the graph's message, and the connection stays up.
    send(
        &mut ws,
        &Message::SetParam {
            path: "::repr::color::theme".into(),
            value: "tartan".into(),
        },
    )
    .await;
    loop {
        if let Message::Reply { ok, text, .. } = next(&mut ws).await {
            assert!(!ok && text.contains("tartan"), "{text}");
            break;
        }
    }
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn trajectory_frames_travel_as_positions_within_the_16_bit_bound() {
    let loader = format!(
        "mmCreateModule('TrajectoryLoader', '::loader')
         mmSetParamValue('::loader::topology', {:?})
         mmSetParamValue('::loader::trajectory', {:?})",
        shared("md/charmm_namd/adk.psf"),
        shared("md/charmm_namd/adk_dims.dcd")
    );
    let addr = start_server(spacefill_project(&loader), None).await;
    let mut ws = connect(addr, "").await;
    let mut copy = greeting(&mut ws).await;
    assert_eq!(sphere_count(&copy.scene), 3341);
    send(
        &mut ws,
        &Message::SetParam {
            path: "::view::frame".into(),
            value: "5".into(),
        },
    )
    .await;
    let positions = loop {
        match next(&mut ws).await {
            m @ Message::Positions { .. } => break m,
            Message::Object { .. } | Message::Scene(_) => {
                panic!("a frame step must send positions only")
            }
            _ => {}
        }
    };
    let Message::Positions { frame, .. } = &positions else {
        unreachable!()
    };
    assert_eq!(*frame, 5);
    let before = diff::primary_positions(&copy.scene.objects[0].primitive);
    copy.apply(&positions).unwrap();
    let after = diff::primary_positions(&copy.scene.objects[0].primitive);
    assert_ne!(before, after, "atoms moved");
    // Compare with the trajectory's frame 5 read directly.
    let (_, mut traj) = ferromol_io::open::open_trajectory(std::path::Path::new(&shared(
        "md/charmm_namd/adk_dims.dcd",
    )))
    .unwrap();
    let f5 = traj.read_frame(5).unwrap();
    let extent = (0..3)
        .map(|k| {
            let (lo, hi) = f5
                .positions
                .iter()
                .fold((f32::MAX, f32::MIN), |(l, h), p| (l.min(p[k]), h.max(p[k])));
            hi - lo
        })
        .fold(0.0, f32::max);
    let bound = ferromol_protocol::Quantization::Bits16.max_error(extent) * 1.01 + 1e-5;
    let worst = after
        .iter()
        .zip(&f5.positions)
        .flat_map(|(a, b)| (0..3).map(move |k| (a[k] - b[k]).abs()))
        .fold(0.0, f32::max);
    assert!(worst <= bound, "error {worst} > {bound}");
}

/// The messages after setting `path` to `value`, until a geometry message arrives and
/// then a quiet second passes.
async fn updates_after(ws: &mut Ws, path: &str, value: &str) -> Vec<Message> {
    send(
        ws,
        &Message::SetParam {
            path: path.into(),
            value: value.into(),
        },
    )
    .await;
    let mut got = Vec::new();
    loop {
        let m = next(ws).await;
        let geometry = matches!(m, Message::Object(_) | Message::Remove { .. });
        got.push(m);
        if geometry {
            break;
        }
    }
    while let Ok(m) = tokio::time::timeout(Duration::from_secs(1), next(ws)).await {
        got.push(m);
    }
    got
}

/// Spacefill chained with ball-and-stick: rebuilding the spacefill sends only its object,
/// and emptying it removes it without resending the ball-and-stick objects that moved up;
/// the client's copy then equals what a newly connecting client gets.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn rebuilding_one_representation_sends_only_its_objects() {
    let project = format!(
        "mmCreateView('main', 'View3D', '::view')
         {}
         mmCreateModule('BallAndStickRenderer', '::bs')
         mmCreateCall('StructureCall', '::bs::input', '::loader::output')
         mmCreateModule('SpacefillRenderer', '::repr')
         mmCreateCall('StructureCall', '::repr::input', '::loader::output')
         mmCreateCall('SceneCall', '::repr::chain', '::bs::objects')
         mmCreateCall('SceneCall', '::view::objects', '::repr::objects')",
        pdb_loader()
    );
    let addr = start_server(project, None).await;
    let mut ws = connect(addr, "").await;
    let mut copy = greeting(&mut ws).await;
    assert!(
        copy.ids.len() >= 3,
        "spacefill + ball-and-stick spheres and bonds"
    );
    let spacefill = copy.ids[0];
    let others: Vec<(u32, u64)> = copy.ids[1..]
        .iter()
        .copied()
        .zip(copy.hashes[1..].iter().copied())
        .collect();
    for (step, value) in ["chain A", "resname NOSUCH"].into_iter().enumerate() {
        let msgs = updates_after(&mut ws, "::repr::selection", value).await;
        for m in &msgs {
            match m {
                Message::Object(e) => {
                    assert_eq!(e.id, spacefill, "step {step}: only it is rebuilt")
                }
                Message::Remove { id } => assert_eq!((step, *id), (1, spacefill)),
                Message::Positions { .. }
                | Message::Style { .. }
                | Message::Scene(_)
                | Message::Order(_) => {
                    panic!("step {step}: unexpected {m:?}")
                }
                _ => {}
            }
            copy.apply(m).unwrap();
        }
        let kept: Vec<(u32, u64)> = copy
            .ids
            .iter()
            .copied()
            .zip(copy.hashes.iter().copied())
            .filter(|(id, _)| *id != spacefill)
            .collect();
        assert_eq!(
            kept, others,
            "step {step}: the ball-and-stick objects are untouched"
        );
        let mut fresh_ws = connect(addr, "").await;
        let fresh = greeting(&mut fresh_ws).await;
        assert_eq!(fresh, copy, "step {step}: incremental = fresh scene");
    }
    assert_eq!(copy.ids.len(), others.len(), "the empty spacefill is gone");
    let half = sphere_count(&copy.scene);
    assert!(half > 0);
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_hundred_clients_all_receive_the_scene_and_share_the_camera() {
    let addr = start_server(spacefill_project(&pdb_loader()), None).await;
    let tasks: Vec<_> = (0..100)
        .map(|_| {
            tokio::spawn(async move {
                let mut ws = connect(addr, "").await;
                let s = greeting(&mut ws).await;
                (ws, sphere_count(&s.scene))
            })
        })
        .collect();
    let mut sockets = Vec::new();
    for t in tasks {
        let (ws, n) = t.await.unwrap();
        assert_eq!(n, 1890);
        sockets.push(ws);
    }
    let cam = ferromol_data::scene::Camera {
        position: [10.0, 20.0, 30.0],
        ..Default::default()
    };
    send(&mut sockets[0], &Message::Camera(cam.clone())).await;
    for ws in sockets.iter_mut().skip(95) {
        loop {
            if let Message::Camera(c) = next(ws).await {
                assert_eq!(c.position, cam.position);
                break;
            }
        }
    }
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn wrong_or_missing_tokens_are_refused() {
    let addr = start_server(spacefill_project(&pdb_loader()), Some("s3cret")).await;
    for q in ["", "?token=nope", "?token=s3cre", "?token=s3cret2"] {
        let err = tokio_tungstenite::connect_async(format!("ws://{addr}/ws{q}"))
            .await
            .err();
        let text = format!("{err:?}");
        assert!(text.contains("401"), "query {q:?}: {text}");
    }
    let mut ws = connect(addr, "?token=s3cret").await;
    greeting(&mut ws).await;
    let url = format!("ws://{addr}/ws");
    assert!(run_console(&url, None, "return 1").await.is_err());
    assert_eq!(
        run_console(&url, Some("s3cret"), "return 1 + 1")
            .await
            .unwrap(),
        "2"
    );
    let open = ServeConfig {
        bind: ([0, 0, 0, 0], 0).into(),
        ..ServeConfig::default()
    };
    let err = ferromol_web::server::check_config(&open)
        .unwrap_err()
        .to_string();
    assert!(err.contains("token"), "{err}");
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn malformed_and_oversized_frames_close_only_that_connection() {
    let addr = start_server(spacefill_project(&pdb_loader()), None).await;
    let mut bystander = connect(addr, "").await;
    greeting(&mut bystander).await;

    let mut garbage = connect(addr, "").await;
    greeting(&mut garbage).await;
    garbage
        .send(WsMessage::Binary(
            b"FMWPnot a message at all".to_vec().into(),
        ))
        .await
        .unwrap();
    match next(&mut garbage).await {
        Message::Error(e) => assert!(e.contains("bad message"), "{e}"),
        m => panic!("expected an error, got {m:?}"),
    }

    let mut big = connect(addr, "").await;
    greeting(&mut big).await;
    let huge = Message::Lua {
        request: 1,
        code: "x".repeat(200 << 10),
    };
    let frame = encode(
        &huge,
        EncodeOptions {
            compression: ferromol_protocol::Compression::None,
            ..Default::default()
        },
    );
    let _ = big.send(WsMessage::Binary(frame.into())).await;
    let closed = tokio::time::timeout(Duration::from_secs(30), async {
        loop {
            match big.next().await {
                None | Some(Err(_)) | Some(Ok(WsMessage::Close(_))) => break,
                Some(Ok(_)) => {}
            }
        }
    })
    .await;
    assert!(closed.is_ok(), "an oversized frame closes the connection");

    // The server and the other client carry on.
    let url = format!("ws://{addr}/ws");
    let theme = run_console(&url, None, "return mmGetParamValue('::repr::color::theme')")
        .await
        .unwrap();
    assert!(!theme.is_empty());
    send(
        &mut bystander,
        &Message::Lua {
            request: 9,
            code: "return 6 * 7".into(),
        },
    )
    .await;
    loop {
        if let Message::Reply {
            request: 9,
            ok,
            text,
        } = next(&mut bystander).await
        {
            assert!(ok);
            assert_eq!(text, "42");
            break;
        }
    }
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn the_console_reports_lua_errors_and_the_sandbox_holds() {
    let addr = start_server(spacefill_project(&pdb_loader()), None).await;
    let url = format!("ws://{addr}/ws");
    let file = run_console(&url, None, "return mmGetParamValue('::loader::filename')")
        .await
        .unwrap();
    assert!(file.ends_with("1hvr.pdb"), "{file}");
    let err = run_console(&url, None, "error('boom')")
        .await
        .unwrap_err()
        .to_string();
    assert!(err.contains("boom"), "{err}");
    let err = run_console(&url, None, "return os.execute('true')")
        .await
        .unwrap_err()
        .to_string();
    assert!(err.contains("execute"), "the sandbox applies: {err}");
}

/// The next `Marks` message on `ws` (other messages are skipped).
async fn next_marks(ws: &mut Ws) -> Vec<std::ops::Range<u32>> {
    loop {
        if let Message::Marks { selected } = next(ws).await {
            return selected;
        }
    }
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn clicks_select_residues_for_every_client_through_the_view_parameter() {
    let s = ferromol_modules::load_structure(
        std::path::Path::new(&testdata("structures/1hvr.pdb")),
        ferromol_modules::BondMode::None,
    )
    .expect("1hvr loads")
    .0;
    let residue_of = |atom: usize| {
        let r = s.atoms.residue[atom] as usize;
        s.residues.atoms[r].clone()
    };
    let addr = start_server(spacefill_project(&pdb_loader()), None).await;
    let url = format!("ws://{addr}/ws");
    let mut a = connect(addr, "").await;
    let mut b = connect(addr, "").await;
    let copy = greeting(&mut a).await;
    greeting(&mut b).await;
    let id = copy.ids[0];
    let click = |group: u32, mode: SelectMode| Message::Select {
        object: id,
        instance: 0,
        group,
        mode,
    };
    // Spacefill groups spheres by atom: clicking atom 100 selects its whole residue, and the
    // other client is told too.
    let first = residue_of(100);
    let builds = ferromol_modules::geometry_builds("repr");
    send(&mut a, &click(100, SelectMode::Replace)).await;
    assert_eq!(next_marks(&mut b).await, vec![first.clone()]);
    assert_eq!(next_marks(&mut a).await, vec![first.clone()]);
    let text = run_console(
        &url,
        None,
        "return mmGetParamValue('::view::marking::selection')",
    )
    .await
    .unwrap();
    assert_eq!(text, format!("index {}:{}", first.start, first.end - 1));
    assert_eq!(
        ferromol_modules::geometry_builds("repr"),
        builds,
        "a selection rebuilds no representation"
    );
    // Shift-click adds a residue far away; ctrl-click on the first removes it again.
    let second = residue_of(1000);
    send(&mut a, &click(1000, SelectMode::Extend)).await;
    let both = vec![first.clone(), second.clone()];
    assert_eq!(next_marks(&mut b).await, both);
    assert_eq!(next_marks(&mut a).await, both);
    send(&mut a, &click(first.start + 1, SelectMode::Toggle)).await;
    assert_eq!(next_marks(&mut b).await, vec![second.clone()]);
    assert_eq!(next_marks(&mut a).await, vec![second.clone()]);
    // The parameter is the selection: any expression set there reaches every client.
    send(
        &mut a,
        &Message::SetParam {
            path: "::view::marking::selection".into(),
            value: "resname XK2".into(),
        },
    )
    .await;
    let ligand: Vec<u32> = (0..s.atoms.position.len() as u32)
        .filter(|&i| s.residues.name[s.atoms.residue[i as usize] as usize] == "XK2")
        .collect();
    assert!(!ligand.is_empty());
    let got = next_marks(&mut b).await;
    assert_eq!(got, ferromol_protocol::id_ranges(ligand.iter().copied()));
    assert_eq!(next_marks(&mut a).await, got);
    // A client that connects now gets the selection right after the scene.
    let mut c = connect(addr, "").await;
    greeting(&mut c).await;
    assert_eq!(next(&mut c).await, Message::Marks { selected: got });
    // A click on the background clears it.
    send(&mut c, &click(0, SelectMode::Clear)).await;
    assert!(next_marks(&mut a).await.is_empty());
    assert!(next_marks(&mut b).await.is_empty());
}
