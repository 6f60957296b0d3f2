//! The viewer's remote console endpoint: `ferromol serve`'s WebSocket server and protocol
//! (`ferromol-web`, token check included) in front of the viewer's graph thread. `Lua`
//! messages run on the graph thread between pulls, in the viewer's sandbox, and are answered
//! with what the code returned or its error; `SetParam` goes through the same command queue
//! as the panel. The scene is not streamed: the window shows it.

use crate::engine::graph_thread::GraphRequest;
use ferromol_core::{Command, CommandQueue};
use ferromol_protocol::{encode, EncodeOptions, Message, SceneSnapshot};
use ferromol_web::session::{Request, SessionHandle, Shared};
use ferromol_web::ServeConfig;
use std::net::SocketAddr;
use std::sync::{mpsc, Arc, RwLock};
use std::thread::JoinHandle;
use std::time::Duration;

/// A running console endpoint; dropping it stops the server.
pub struct ConsoleServer {
    addr: SocketAddr,
    shutdown: Option<tokio::sync::oneshot::Sender<()>>,
    server: Option<JoinHandle<()>>,
    bridge: Option<JoinHandle<()>>,
}

/// How long binding may take before the endpoint is given up.
const BIND_TIMEOUT: Duration = Duration::from_secs(10);

impl ConsoleServer {
    /// Binds `cfg` (refusing a non-loopback address without a token) and starts answering
    /// console requests with the graph thread behind `graph` and `queue`.
    pub fn start(
        cfg: ServeConfig,
        graph: mpsc::Sender<GraphRequest>,
        queue: CommandQueue,
    ) -> Result<ConsoleServer, String> {
        ferromol_web::server::check_config(&cfg).map_err(|e| e.to_string())?;
        let options = EncodeOptions::default();
        let (req_tx, req_rx) = mpsc::channel::<Request>();
        let (updates, _) = tokio::sync::broadcast::channel(4);
        let session = SessionHandle {
            requests: req_tx,
            updates,
            shared: Arc::new(greeting(options)),
            options,
        };
        let bridge = std::thread::Builder::new()
            .name("ferromol-console".into())
            .spawn(move || bridge(req_rx, graph, queue))
            .map_err(|e| format!("cannot start the console thread: {e}"))?;
        let (bound_tx, bound_rx) = mpsc::channel::<Result<SocketAddr, String>>();
        let (shutdown_tx, shutdown_rx) = tokio::sync::oneshot::channel::<()>();
        let runtime = tokio::runtime::Builder::new_current_thread()
            .enable_all()
            .build()
            .map_err(|e| format!("cannot start the console's async runtime: {e}"))?;
        let server = std::thread::Builder::new()
            .name("ferromol-console-server".into())
            .spawn(move || {
                let failed = bound_tx.clone();
                runtime.block_on(async move {
                    let serve = ferromol_web::serve(session, cfg, move |addr| {
                        let _ = bound_tx.send(Ok(addr));
                    });
                    tokio::select! {
                        r = serve => {
                            if let Err(e) = r {
                                let _ = failed.send(Err(e.to_string()));
                            }
                        }
                        _ = shutdown_rx => {}
                    }
                });
            })
            .map_err(|e| format!("cannot start the console server thread: {e}"))?;
        let mut me = ConsoleServer {
            addr: SocketAddr::from(([127, 0, 0, 1], 0)),
            shutdown: Some(shutdown_tx),
            server: Some(server),
            bridge: Some(bridge),
        };
        match bound_rx.recv_timeout(BIND_TIMEOUT) {
            Ok(Ok(addr)) => {
                me.addr = addr;
                Ok(me)
            }
            Ok(Err(e)) => Err(e),
            Err(_) => Err("the console server did not start".into()),
        }
    }

    /// The address it listens on (the real port when 0 was asked for).
    pub fn addr(&self) -> SocketAddr {
        self.addr
    }

    /// The URL `ferromol console --connect` takes.
    pub fn url(&self) -> String {
        format!("ws://{}/ws", self.addr)
    }
}

impl Drop for ConsoleServer {
    fn drop(&mut self) {
        if let Some(tx) = self.shutdown.take() {
            let _ = tx.send(());
        }
        // The server's end of the request channel goes with it, which ends the bridge and
        // with it the bridge's sender to the graph thread.
        for h in [self.server.take(), self.bridge.take()]
            .into_iter()
            .flatten()
        {
            let _ = h.join();
        }
    }
}

/// What a new connection is greeted with: no parameters, an empty scene.
fn greeting(options: EncodeOptions) -> Shared {
    let scene = Message::Scene(SceneSnapshot {
        revision: 0,
        frame: 0,
        objects: Vec::new(),
        camera: Default::default(),
        lights: Default::default(),
        background: [1.0; 4],
        fog: None,
    });
    Shared {
        snapshot: RwLock::new(Arc::new(encode(&scene, options))),
        params: RwLock::new(Arc::new(encode(&Message::Params("[]".into()), options))),
        params_text: RwLock::new("[]".into()),
        project: RwLock::new(String::new()),
        revision: 0.into(),
        marks: RwLock::new(None),
    }
}

/// Hands the server's requests to the graph thread, one at a time, until the server stops.
fn bridge(
    requests: mpsc::Receiver<Request>,
    graph: mpsc::Sender<GraphRequest>,
    queue: CommandQueue,
) {
    let gone = || "the viewer's graph thread has stopped".to_string();
    for r in requests {
        match r {
            Request::Lua { code, reply } => {
                let (tx, rx) = mpsc::channel();
                let answer = graph
                    .send(GraphRequest::Lua { code, reply: tx })
                    .map_err(|_| gone())
                    .and_then(|_| rx.recv().map_err(|_| gone())?);
                let _ = reply.send(answer);
            }
            Request::SetParam { path, value, reply } => {
                let done = queue.push_with_reply(Command::SetParam { path, value });
                let answer = graph
                    .send(GraphRequest::Apply)
                    .map_err(|_| gone())
                    .and_then(|_| done.recv().map_err(|_| gone()))
                    .and_then(|r| r.map(|_| "changed".to_string()).map_err(|e| e.to_string()));
                let _ = reply.send(answer);
            }
            // The window's camera is the user's; remote clients do not steer it.
            Request::Camera(_) => tracing::debug!("console: camera message ignored"),
            // The console endpoint carries no scene, so a pick has nothing to describe.
            Request::Pick {
                object,
                group,
                reply,
                ..
            } => {
                tracing::debug!(object, group, "console pick");
                let _ = reply.send(None);
            }
            // Nor a click; the viewer's selection is `marking::selection`, which the
            // console can set directly.
            Request::Select { object, group, .. } => {
                tracing::debug!(object, group, "console select ignored")
            }
        }
    }
}
