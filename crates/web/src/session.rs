//! The session: one thread owning the module graph (and its Lua host, which is not `Send`),
//! applying clients' requests between frames and broadcasting what changed.

use crate::diff::{scene_diff, Tracked};
use crate::params::params_json;
use ferromol_core::{FrameRequest, GetData};
use ferromol_data::scene::{Camera, Scene};
use ferromol_modules::ViewCall;
use ferromol_protocol::{encode, EncodeOptions, Message, PickInfo, SceneSnapshot, SelectMode};
use ferromol_script::ScriptHost;
use std::ops::Range;
use std::sync::mpsc;
use std::sync::{Arc, RwLock};
use std::time::Duration;
use tokio::sync::{broadcast, oneshot};

/// What a client asks the graph thread to do.
pub enum Request {
    /// Set a parameter (`::module::param`, string form).
    SetParam {
        /// Path.
        path: String,
        /// Value.
        value: String,
        /// Where the outcome goes.
        reply: oneshot::Sender<Result<String, String>>,
    },
    /// Move the shared camera.
    Camera(Camera),
    /// Run Lua in the session's (sandboxed) host.
    Lua {
        /// Source.
        code: String,
        /// Where the outcome goes.
        reply: oneshot::Sender<Result<String, String>>,
    },
    /// Someone picked an element: the session says which atom it is.
    Pick {
        /// Object id.
        object: u32,
        /// Instance index.
        instance: u32,
        /// Group id.
        group: u32,
        /// Where the description goes (`None`: not drawn from a structure).
        reply: oneshot::Sender<Option<PickInfo>>,
    },
    /// Someone clicked: change the shared selection (the view's `marking::selection`).
    Select {
        /// Object id.
        object: u32,
        /// Instance index.
        instance: u32,
        /// Group id.
        group: u32,
        /// How the picked residue changes the selection.
        mode: SelectMode,
    },
}

/// The state every connection reads: the latest full scene frame and the parameter list.
pub struct Shared {
    /// Encoded `Scene` message of the latest scene (what a new client gets first).
    pub snapshot: RwLock<Arc<Vec<u8>>>,
    /// Encoded `Params` message.
    pub params: RwLock<Arc<Vec<u8>>>,
    /// The parameters as JSON text (for `/api/params`).
    pub params_text: RwLock<String>,
    /// The graph as a Lua project (for `/api/project`).
    pub project: RwLock<String>,
    /// Scene revision.
    pub revision: std::sync::atomic::AtomicU64,
    /// Encoded `Marks` message of the current selection (`None` while nothing is selected).
    pub marks: RwLock<Option<Arc<Vec<u8>>>>,
}

/// Handles the server side uses to talk to the graph thread.
#[derive(Clone)]
pub struct SessionHandle {
    /// Requests into the graph thread.
    pub requests: mpsc::Sender<Request>,
    /// Encoded update frames out of it.
    pub updates: broadcast::Sender<Arc<Vec<u8>>>,
    /// Latest state.
    pub shared: Arc<Shared>,
    /// Encoding choices.
    pub options: EncodeOptions,
}

struct Graph {
    host: ScriptHost,
    view: String,
    scene: Arc<Scene>,
    /// Ids and content hashes of `scene`'s objects.
    tracked: Tracked,
    version: Option<ferromol_core::Version>,
    revision: u64,
    frame: u32,
    /// The `marking::selection` text and frame `selected` was evaluated for.
    selection_source: Option<(String, u32)>,
    /// The selection as the clients have it.
    selected: Vec<Range<u32>>,
}

fn view_name(host: &ScriptHost) -> Result<String, String> {
    host.with_graph(|g| {
        g.module_ids()
            .find(|id| g.info(*id).is_view)
            .map(|id| g.name(id).to_string())
            .ok_or_else(|| "the project has no view module".to_string())
    })
}

impl Graph {
    fn pull(&mut self) -> Result<Option<Arc<Scene>>, String> {
        let path = format!("::{}::view", self.view);
        let got = self.host.with_graph(|g| {
            g.pull::<GetData<ViewCall>>(&path, FrameRequest::default())
                .map_err(|e| e.to_string())
        })?;
        self.frame = self
            .host
            .with_graph(|g| g.param(&format!("::{}::frame", self.view)))
            .ok()
            .and_then(|f| f.parse().ok())
            .unwrap_or(0);
        if self.version == Some(got.version) {
            return Ok(None);
        }
        self.version = Some(got.version);
        Ok(Some(got.data))
    }

    fn snapshot(&self) -> Message {
        let s = &self.scene;
        Message::Scene(SceneSnapshot {
            revision: self.revision,
            frame: self.frame,
            objects: self.tracked.entries(s),
            camera: s.camera.clone(),
            lights: s.lights.clone(),
            background: s.background,
            fog: s.fog,
        })
    }

    fn describe_pick(&self, object: u32, instance: u32, group: u32) -> Option<PickInfo> {
        let i = self.tracked.ids.iter().position(|&id| id == object)?;
        let o = self.scene.objects.get(i)?;
        self.host
            .with_graph(|g| crate::pick::describe(g, o, instance, group, self.frame))
    }

    fn selection_path(&self) -> String {
        format!("::{}::marking::selection", self.view)
    }

    /// Re-evaluates `marking::selection` when its text or the frame changed; returns the
    /// `Marks` message to send when the selected atoms changed.
    fn refresh_selection(&mut self) -> Option<Message> {
        let text = self
            .host
            .with_graph(|g| g.param(&self.selection_path()))
            .unwrap_or_default();
        let source = (text, self.frame);
        if self.selection_source.as_ref() == Some(&source) {
            return None;
        }
        let ranges = self
            .host
            .with_graph(|g| crate::pick::selection_ranges(g, &source.0, source.1))
            .unwrap_or_else(|e| {
                tracing::warn!(error = %e, "marking::selection");
                Vec::new()
            });
        self.selection_source = Some(source);
        if ranges == self.selected {
            return None;
        }
        self.selected = ranges.clone();
        Some(Message::Marks { selected: ranges })
    }

    /// Applies a click to the selection by rewriting `marking::selection` (so it is graph
    /// state every frontend, script and saved project sees).
    fn select(
        &mut self,
        object: u32,
        instance: u32,
        group: u32,
        mode: SelectMode,
    ) -> Result<(), String> {
        let _ = self.refresh_selection();
        let residue = match mode {
            SelectMode::Clear => 0..0,
            _ => {
                let Some(i) = self.tracked.ids.iter().position(|&id| id == object) else {
                    return Err(format!("no object {object} to select in"));
                };
                let o = &self.scene.objects[i];
                let found = self
                    .host
                    .with_graph(|g| crate::pick::locate(g, o, instance, group, self.frame));
                match found {
                    Some((_, r)) => r,
                    // Not drawn from a structure: nothing to select.
                    None => return Ok(()),
                }
            }
        };
        let cur = &self.selected;
        let overlaps = cur
            .iter()
            .any(|r| r.start < residue.end && residue.start < r.end);
        let ids: Vec<u32> = match mode {
            SelectMode::Clear => Vec::new(),
            SelectMode::Replace => residue.collect(),
            SelectMode::Toggle if overlaps => cur
                .iter()
                .flat_map(|r| r.clone())
                .filter(|i| !residue.contains(i))
                .collect(),
            SelectMode::Extend | SelectMode::Toggle => {
                let mut v: Vec<u32> = cur.iter().flat_map(|r| r.clone()).chain(residue).collect();
                v.sort_unstable();
                v
            }
        };
        let text = ferromol_data::select::index_expression(ids);
        let path = self.selection_path();
        self.host
            .with_graph(|g| g.set_param(&path, &text))
            .map(|_| ())
            .map_err(|e| e.to_string())
    }

    fn set_camera(&mut self, c: &Camera) -> Result<(), String> {
        let v = |a: [f32; 3]| format!("{};{};{}", a[0], a[1], a[2]);
        let view = self.view.clone();
        self.host.with_graph(|g| {
            for (p, val) in [
                ("camera::auto_fit", "false".to_string()),
                ("camera::position", v(c.position)),
                ("camera::target", v(c.target)),
                ("camera::up", v(c.up)),
                ("camera::fov", c.fov_y_deg.to_string()),
            ] {
                g.set_param(&format!("::{view}::{p}"), &val)
                    .map_err(|e| e.to_string())?;
            }
            Ok(())
        })
    }
}

/// Starts the graph thread over the host `make_host` builds (on that thread, since Lua
/// states stay on the thread that made them). Returns once the first scene is composed.
pub fn start(
    make_host: Box<dyn FnOnce() -> Result<ScriptHost, String> + Send>,
    options: EncodeOptions,
) -> Result<SessionHandle, String> {
    let (req_tx, req_rx) = mpsc::channel::<Request>();
    let (upd_tx, _) = broadcast::channel::<Arc<Vec<u8>>>(256);
    let (ready_tx, ready_rx) = mpsc::channel::<Result<Arc<Shared>, String>>();
    let updates = upd_tx.clone();
    std::thread::Builder::new()
        .name("ferromol-session".into())
        .spawn(move || {
            let init = (|| {
                let host = make_host()?;
                let view = view_name(&host)?;
                let mut g = Graph {
                    host,
                    view,
                    scene: Arc::new(Scene::default()),
                    tracked: Tracked::default(),
                    version: None,
                    revision: 1,
                    frame: 0,
                    selection_source: None,
                    selected: Vec::new(),
                };
                g.scene = g.pull()?.unwrap_or_default();
                g.tracked = Tracked::new(&g.scene);
                let shared = Arc::new(Shared {
                    snapshot: RwLock::new(Arc::new(encode(&g.snapshot(), options))),
                    params: RwLock::new(Arc::new(Vec::new())),
                    params_text: RwLock::new(String::new()),
                    project: RwLock::new(String::new()),
                    revision: 1.into(),
                    marks: RwLock::new(None),
                });
                publish_params(&g, &shared, options);
                Ok::<_, String>((g, shared))
            })();
            match init {
                Err(e) => {
                    let _ = ready_tx.send(Err(e));
                }
                Ok((g, shared)) => {
                    let _ = ready_tx.send(Ok(shared.clone()));
                    run(g, shared, req_rx, upd_tx, options);
                }
            }
        })
        .map_err(|e| format!("cannot start the session thread: {e}"))?;
    let shared = ready_rx
        .recv()
        .map_err(|_| "the session thread died while starting".to_string())??;
    Ok(SessionHandle {
        requests: req_tx,
        updates,
        shared,
        options,
    })
}

fn publish_params(g: &Graph, shared: &Shared, options: EncodeOptions) {
    let text = g.host.with_graph(|graph| params_json(graph).to_string());
    *shared.params.write().unwrap_or_else(|p| p.into_inner()) =
        Arc::new(encode(&Message::Params(text.clone()), options));
    *shared
        .params_text
        .write()
        .unwrap_or_else(|p| p.into_inner()) = text;
    *shared.project.write().unwrap_or_else(|p| p.into_inner()) = g.host.project_text();
}

fn run(
    mut g: Graph,
    shared: Arc<Shared>,
    requests: mpsc::Receiver<Request>,
    updates: broadcast::Sender<Arc<Vec<u8>>>,
    options: EncodeOptions,
) {
    loop {
        let first = match requests.recv_timeout(Duration::from_millis(250)) {
            Ok(r) => Some(r),
            Err(mpsc::RecvTimeoutError::Timeout) => None,
            Err(mpsc::RecvTimeoutError::Disconnected) => return,
        };
        // Drain what queued up meanwhile, so a burst of camera moves costs one recompose.
        let mut params_changed = false;
        for req in first.into_iter().chain(requests.try_iter()) {
            match req {
                Request::SetParam { path, value, reply } => {
                    let r = g
                        .host
                        .with_graph(|graph| graph.set_param(&path, &value))
                        .map(|changed| if changed { "changed" } else { "unchanged" }.to_string())
                        .map_err(|e| e.to_string());
                    params_changed |= r.is_ok();
                    let _ = reply.send(r);
                }
                Request::Camera(c) => {
                    if let Err(e) = g.set_camera(&c) {
                        tracing::warn!(error = %e, "camera from a client refused");
                    }
                }
                Request::Lua { code, reply } => {
                    let r = g.host.run_code(&code, "console").map_err(|e| e.to_string());
                    params_changed = true;
                    let _ = reply.send(r);
                }
                Request::Pick {
                    object,
                    instance,
                    group,
                    reply,
                } => {
                    let info = g.describe_pick(object, instance, group);
                    tracing::info!(object, group, atom = ?info.as_ref().map(|i| i.label()), "pick");
                    let _ = reply.send(info);
                }
                Request::Select {
                    object,
                    instance,
                    group,
                    mode,
                } => match g.select(object, instance, group, mode) {
                    Ok(()) => params_changed = true,
                    Err(e) => tracing::warn!(error = %e, "selection from a client refused"),
                },
            }
        }
        if params_changed {
            publish_params(&g, &shared, options);
            let frame = shared
                .params
                .read()
                .unwrap_or_else(|p| p.into_inner())
                .clone();
            let _ = updates.send(frame);
        }
        match g.pull() {
            Err(e) => tracing::warn!(error = %e, "scene update failed"),
            Ok(None) => {}
            Ok(Some(scene)) => {
                g.revision += 1;
                let (msgs, tracked) = scene_diff(&g.scene, &g.tracked, &scene, g.frame);
                g.scene = scene;
                g.tracked = tracked;
                let full = Arc::new(encode(&g.snapshot(), options));
                *shared.snapshot.write().unwrap_or_else(|p| p.into_inner()) = full;
                shared
                    .revision
                    .store(g.revision, std::sync::atomic::Ordering::Release);
                for m in msgs {
                    let _ = updates.send(Arc::new(encode(&m, options)));
                }
            }
        }
        if let Some(m) = g.refresh_selection() {
            let frame = Arc::new(encode(&m, options));
            let keep = (!g.selected.is_empty()).then(|| frame.clone());
            *shared.marks.write().unwrap_or_else(|p| p.into_inner()) = keep;
            let _ = updates.send(frame);
        }
    }
}
