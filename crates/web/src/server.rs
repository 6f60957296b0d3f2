//! The HTTP and WebSocket server: the client page, `/api/*`, and `/ws` where each connection
//! gets the scene and then every update, and sends camera moves, parameter edits, picks and
//! Lua back as queued requests to the session.

use crate::session::{Request, SessionHandle};
use crate::WebError;
use axum::extract::ws::{Message as WsMessage, WebSocket, WebSocketUpgrade};
use axum::extract::{Query, State};
use axum::http::{header, HeaderMap, StatusCode};
use axum::response::{Html, IntoResponse, Response};
use axum::routing::get;
use axum::Router;
use ferromol_protocol::{decode, encode, Message};
use std::collections::HashMap;
use std::net::SocketAddr;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Arc;
use tokio::sync::{broadcast, oneshot};

/// How the server listens and whom it lets in.
#[derive(Clone, Debug)]
pub struct ServeConfig {
    /// Address to bind; loopback unless a token is set.
    pub bind: SocketAddr,
    /// Shared secret every connection must present (`?token=` or `Authorization: Bearer`).
    pub token: Option<String>,
    /// Largest message a client may send, in bytes.
    pub max_client_message: usize,
    /// Folder of the browser client's build (`ferromol_webclient.js`, `.wasm`), served
    /// under `/pkg/`.
    pub assets: Option<std::path::PathBuf>,
}

impl Default for ServeConfig {
    fn default() -> Self {
        ServeConfig {
            bind: ([127, 0, 0, 1], 8080).into(),
            token: None,
            max_client_message: 1 << 20,
            assets: None,
        }
    }
}

struct AppState {
    session: SessionHandle,
    assets: Option<std::path::PathBuf>,
    token: Option<String>,
    max_client_message: usize,
    clients: AtomicUsize,
}

/// Refuses configurations that would expose the graph without authentication.
pub fn check_config(cfg: &ServeConfig) -> Result<(), WebError> {
    if !cfg.bind.ip().is_loopback() && cfg.token.as_deref().is_none_or(str::is_empty) {
        return Err(WebError::TokenRequired(cfg.bind));
    }
    Ok(())
}

/// Compares without an early exit, so response time does not reveal the matching prefix.
fn same_secret(a: &str, b: &str) -> bool {
    a.len() == b.len()
        && a.bytes()
            .zip(b.bytes())
            .fold(0u8, |acc, (x, y)| acc | (x ^ y))
            == 0
}

fn authorized(state: &AppState, query: &HashMap<String, String>, headers: &HeaderMap) -> bool {
    let Some(want) = &state.token else {
        return true;
    };
    let bearer = headers
        .get(header::AUTHORIZATION)
        .and_then(|v| v.to_str().ok())
        .and_then(|v| v.strip_prefix("Bearer "));
    query
        .get("token")
        .map(String::as_str)
        .into_iter()
        .chain(bearer)
        .any(|t| same_secret(t, want))
}

/// Binds and serves until the process ends; `on_bound` learns the real address (port 0).
pub async fn serve(
    session: SessionHandle,
    cfg: ServeConfig,
    on_bound: impl FnOnce(SocketAddr),
) -> Result<(), WebError> {
    check_config(&cfg)?;
    let state = Arc::new(AppState {
        session,
        assets: cfg.assets.clone(),
        token: cfg.token.clone(),
        max_client_message: cfg.max_client_message,
        clients: AtomicUsize::new(0),
    });
    let app = Router::new()
        .route("/", get(page))
        .route("/app.js", get(page_script))
        .route("/ws", get(ws_upgrade))
        .route("/api/params", get(api_params))
        .route("/api/project", get(api_project))
        .route("/pkg/{file}", get(asset))
        .with_state(state);
    let listener = tokio::net::TcpListener::bind(cfg.bind)
        .await
        .map_err(|e| WebError::Bind(cfg.bind, e))?;
    let addr = listener
        .local_addr()
        .map_err(|e| WebError::Bind(cfg.bind, e))?;
    on_bound(addr);
    axum::serve(listener, app)
        .await
        .map_err(|e| WebError::Bind(addr, e))
}

async fn page() -> Html<&'static str> {
    Html(include_str!("../page/index.html"))
}

/// The page's script (it loads the wasm client from `/pkg/`).
async fn page_script() -> Response {
    (
        [(header::CONTENT_TYPE, "text/javascript")],
        include_str!("../page/app.js"),
    )
        .into_response()
}

/// One file of the client build; only plain names inside the assets folder are served.
async fn asset(
    State(state): State<Arc<AppState>>,
    axum::extract::Path(file): axum::extract::Path<String>,
) -> Response {
    let Some(dir) = &state.assets else {
        return (
            StatusCode::NOT_FOUND,
            "this server has no client assets (--assets)\n",
        )
            .into_response();
    };
    let plain = !file.is_empty()
        && file
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || matches!(c, '_' | '-' | '.'))
        && !file.starts_with('.');
    if !plain {
        return (StatusCode::BAD_REQUEST, "bad asset name\n").into_response();
    }
    let mime = match file.rsplit('.').next() {
        Some("js") => "text/javascript",
        Some("wasm") => "application/wasm",
        Some("html") => "text/html",
        Some("css") => "text/css",
        Some("json") => "application/json",
        _ => "application/octet-stream",
    };
    match std::fs::read(dir.join(&file)) {
        Ok(bytes) => ([(header::CONTENT_TYPE, mime)], bytes).into_response(),
        Err(_) => (StatusCode::NOT_FOUND, format!("no asset {file}\n")).into_response(),
    }
}

fn refused() -> Response {
    (StatusCode::UNAUTHORIZED, "missing or wrong token\n").into_response()
}

async fn api_params(
    State(state): State<Arc<AppState>>,
    Query(q): Query<HashMap<String, String>>,
    headers: HeaderMap,
) -> Response {
    if !authorized(&state, &q, &headers) {
        return refused();
    }
    let text = state
        .session
        .shared
        .params_text
        .read()
        .unwrap_or_else(|p| p.into_inner())
        .clone();
    ([(header::CONTENT_TYPE, "application/json")], text).into_response()
}

async fn api_project(
    State(state): State<Arc<AppState>>,
    Query(q): Query<HashMap<String, String>>,
    headers: HeaderMap,
) -> Response {
    if !authorized(&state, &q, &headers) {
        return refused();
    }
    state
        .session
        .shared
        .project
        .read()
        .unwrap_or_else(|p| p.into_inner())
        .clone()
        .into_response()
}

async fn ws_upgrade(
    ws: WebSocketUpgrade,
    State(state): State<Arc<AppState>>,
    Query(q): Query<HashMap<String, String>>,
    headers: HeaderMap,
) -> Response {
    if !authorized(&state, &q, &headers) {
        tracing::warn!("WebSocket refused: missing or wrong token");
        return refused();
    }
    let limit = state.max_client_message;
    // Consoles ask for no scene: they only send Lua and read the reply.
    let scene = q.get("scene").map(String::as_str) != Some("0");
    ws.max_message_size(limit)
        .max_frame_size(limit)
        .on_upgrade(move |socket| client(socket, state, scene))
}

fn binary(bytes: &Arc<Vec<u8>>) -> WsMessage {
    WsMessage::Binary(bytes.as_slice().to_vec().into())
}

/// Sends `Error(reason)` and closes; the server and other clients are unaffected.
async fn close_with(socket: &mut WebSocket, state: &AppState, reason: String) {
    tracing::warn!(%reason, "closing a client");
    let frame = encode(&Message::Error(reason), state.session.options);
    let _ = socket.send(WsMessage::Binary(frame.into())).await;
    let _ = socket.send(WsMessage::Close(None)).await;
}

async fn client(mut socket: WebSocket, state: Arc<AppState>, with_scene: bool) {
    let n = state.clients.fetch_add(1, Ordering::AcqRel) + 1;
    tracing::info!(clients = n, "client connected");
    let shared = &state.session.shared;
    // Subscribe before reading the snapshot so no update falls between the two.
    let mut updates = state.session.updates.subscribe();
    let hello = encode(
        &Message::Hello {
            server: format!("ferromol {}", env!("CARGO_PKG_VERSION")),
            session: std::process::id() as u64,
        },
        state.session.options,
    );
    let params = shared
        .params
        .read()
        .unwrap_or_else(|p| p.into_inner())
        .clone();
    let snapshot = shared
        .snapshot
        .read()
        .unwrap_or_else(|p| p.into_inner())
        .clone();
    let marks = shared
        .marks
        .read()
        .unwrap_or_else(|p| p.into_inner())
        .clone();
    let greeting = [
        Some(WsMessage::Binary(hello.into())),
        Some(binary(&params)),
        Some(binary(&snapshot)),
        marks.map(|m| binary(&m)),
    ];
    for m in greeting.into_iter().flatten() {
        if socket.send(m).await.is_err() {
            state.clients.fetch_sub(1, Ordering::AcqRel);
            return;
        }
    }
    loop {
        tokio::select! {
            update = updates.recv(), if with_scene => match update {
                Ok(frame) => {
                    if socket.send(binary(&frame)).await.is_err() {
                        break;
                    }
                }
                Err(broadcast::error::RecvError::Lagged(_)) => {
                    // Too slow for the update stream: start it over from the full scene.
                    let snap = shared.snapshot.read().unwrap_or_else(|p| p.into_inner()).clone();
                    // The selection too: a `Marks` it missed may have cleared or changed it.
                    let marks = shared.marks.read().unwrap_or_else(|p| p.into_inner()).clone();
                    let marks = marks.unwrap_or_else(|| {
                        Arc::new(encode(&Message::Marks { selected: Vec::new() }, state.session.options))
                    });
                    if socket.send(binary(&snap)).await.is_err()
                        || socket.send(binary(&marks)).await.is_err()
                    {
                        break;
                    }
                }
                Err(broadcast::error::RecvError::Closed) => break,
            },
            incoming = socket.recv() => match incoming {
                None => break,
                Some(Err(e)) => {
                    tracing::warn!(error = %e, "client connection failed");
                    break;
                }
                Some(Ok(WsMessage::Binary(bytes))) => {
                    match decode(&bytes, state.max_client_message) {
                        Err(e) => {
                            close_with(&mut socket, &state, format!("bad message: {e}")).await;
                            break;
                        }
                        Ok(msg) => {
                            if let Err(reason) = handle(&mut socket, &state, msg).await {
                                close_with(&mut socket, &state, reason).await;
                                break;
                            }
                        }
                    }
                }
                Some(Ok(WsMessage::Text(_))) => {
                    close_with(&mut socket, &state, "text frames are not part of the protocol".into()).await;
                    break;
                }
                Some(Ok(WsMessage::Close(_))) => break,
                Some(Ok(_)) => {}
            },
        }
    }
    let n = state.clients.fetch_sub(1, Ordering::AcqRel) - 1;
    tracing::info!(clients = n, "client left");
}

/// Forwards one client message to the session; `Err` closes the connection.
async fn handle(socket: &mut WebSocket, state: &AppState, msg: Message) -> Result<(), String> {
    let session = &state.session;
    let send = |r: Request| {
        session
            .requests
            .send(r)
            .map_err(|_| "the session has ended".to_string())
    };
    let (request, rx) = match msg {
        Message::Camera(c) => {
            send(Request::Camera(c))?;
            return Ok(());
        }
        Message::Pick {
            object,
            instance,
            group,
        } => {
            let (tx, rx) = oneshot::channel();
            send(Request::Pick {
                object,
                instance,
                group,
                reply: tx,
            })?;
            let info = rx.await.map_err(|_| "the session has ended".to_string())?;
            let answer = encode(
                &Message::Picked {
                    object,
                    group,
                    info,
                },
                session.options,
            );
            return socket
                .send(WsMessage::Binary(answer.into()))
                .await
                .map_err(|e| e.to_string());
        }
        Message::Select {
            object,
            instance,
            group,
            mode,
        } => {
            send(Request::Select {
                object,
                instance,
                group,
                mode,
            })?;
            return Ok(());
        }
        Message::SetParam { path, value } => {
            let (tx, rx) = oneshot::channel();
            send(Request::SetParam {
                path,
                value,
                reply: tx,
            })?;
            (0, rx)
        }
        Message::Lua { request, code } => {
            let (tx, rx) = oneshot::channel();
            send(Request::Lua { code, reply: tx })?;
            (request, rx)
        }
        Message::Error(e) => return Err(format!("client reported: {e}")),
        other => {
            return Err(format!(
                "message kind {} is not one a client may send",
                other.kind()
            ))
        }
    };
    let outcome = rx.await.map_err(|_| "the session has ended".to_string())?;
    let (ok, text) = match outcome {
        Ok(t) => (true, t),
        Err(t) => (false, t),
    };
    let reply = encode(&Message::Reply { request, ok, text }, session.options);
    socket
        .send(WsMessage::Binary(reply.into()))
        .await
        .map_err(|e| e.to_string())
}
