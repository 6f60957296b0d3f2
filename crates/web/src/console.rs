//! The remote console: sends Lua to a running `ferromol serve` and returns its answer.

use ferromol_protocol::{decode, encode, EncodeOptions, Message, DEFAULT_MAX_MESSAGE};
use futures_util::{SinkExt, StreamExt};
use tokio_tungstenite::tungstenite::client::IntoClientRequest;
use tokio_tungstenite::tungstenite::Message as WsMessage;

/// Why a console request failed.
#[derive(Debug, thiserror::Error)]
pub enum ConsoleError {
    /// The URL is not a WebSocket URL.
    #[error("bad server URL {0}: {1}")]
    Url(String, String),
    /// Connecting or talking failed (refused, wrong token…).
    #[error("cannot talk to {0}: {1}")]
    Connection(String, String),
    /// The server answered with an error (the Lua error text).
    #[error("{0}")]
    Remote(String),
}

/// Runs `code` on the server at `url` (`ws://host:port/ws`) and returns what it returned.
pub async fn run_console(
    url: &str,
    token: Option<&str>,
    code: &str,
) -> Result<String, ConsoleError> {
    let conn = |e: &dyn std::fmt::Display| ConsoleError::Connection(url.to_string(), e.to_string());
    let sep = if url.contains('?') { '&' } else { '?' };
    let mut request = format!("{url}{sep}scene=0")
        .into_client_request()
        .map_err(|e| ConsoleError::Url(url.to_string(), e.to_string()))?;
    if let Some(t) = token {
        let value = format!("Bearer {t}").parse().map_err(|_| {
            ConsoleError::Url(url.to_string(), "token is not a valid header".into())
        })?;
        request.headers_mut().insert("Authorization", value);
    }
    let (mut ws, _) = tokio_tungstenite::connect_async(request)
        .await
        .map_err(|e| conn(&e))?;
    let request_id = 1;
    let frame = encode(
        &Message::Lua {
            request: request_id,
            code: code.to_string(),
        },
        EncodeOptions::default(),
    );
    ws.send(WsMessage::Binary(frame.into()))
        .await
        .map_err(|e| conn(&e))?;
    while let Some(msg) = ws.next().await {
        let msg = msg.map_err(|e| conn(&e))?;
        let WsMessage::Binary(bytes) = msg else {
            continue;
        };
        match decode(&bytes, DEFAULT_MAX_MESSAGE).map_err(|e| conn(&e))? {
            Message::Reply { request, ok, text } if request == request_id => {
                let _ = ws.close(None).await;
                return if ok {
                    Ok(text)
                } else {
                    Err(ConsoleError::Remote(text))
                };
            }
            Message::Error(e) => return Err(ConsoleError::Remote(e)),
            _ => {}
        }
    }
    Err(conn(&"the server closed the connection before answering"))
}
