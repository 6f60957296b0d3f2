//! The client's copy of the server's scene and what each message changes on the GPU.

use ferromol_data::scene::Scene;
use ferromol_protocol::{apply::apply, Message};

/// What a message requires of the renderer.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Update {
    /// Nothing to draw differently (greeting, replies).
    Nothing,
    /// Geometry changed: re-upload the scene.
    Geometry,
    /// Only the styling of this object changed.
    Style(u32),
    /// Only the camera moved.
    Camera,
    /// Lights, background or fog changed.
    Environment,
    /// New module parameters (the page rebuilds its panel).
    Params,
    /// The server answered a request or reported an error (the page shows it).
    Notice,
}

/// The scene as the server last described it, plus the session's metadata.
#[derive(Clone, Debug, Default)]
pub struct ClientState {
    /// The scene (objects indexed by their protocol id).
    pub scene: Scene,
    /// Revision of the last full scene.
    pub revision: u64,
    /// Trajectory frame shown.
    pub frame: u32,
    /// The last Params JSON.
    pub params: Option<String>,
    /// Server name from Hello.
    pub server: Option<String>,
    /// The last Reply or Error text (`ok`, text).
    pub notice: Option<(bool, String)>,
}

impl ClientState {
    /// Applies one server message and says what must be redrawn.
    pub fn handle(&mut self, msg: &Message) -> Result<Update, String> {
        let update = match msg {
            Message::Hello { server, .. } => {
                self.server = Some(server.clone());
                Update::Nothing
            }
            Message::Params(p) => {
                self.params = Some(p.clone());
                Update::Params
            }
            Message::Reply { ok, text, .. } => {
                self.notice = Some((*ok, text.clone()));
                Update::Notice
            }
            Message::Error(text) => {
                self.notice = Some((false, text.clone()));
                Update::Notice
            }
            Message::Scene(s) => {
                self.revision = s.revision;
                self.frame = s.frame;
                Update::Geometry
            }
            Message::Positions { frame, .. } => {
                self.frame = *frame;
                Update::Geometry
            }
            Message::Object { .. } | Message::Remove { .. } => Update::Geometry,
            Message::Style { id, .. } => Update::Style(*id),
            Message::Camera(_) => Update::Camera,
            Message::Environment { .. } => Update::Environment,
            Message::SetParam { .. } | Message::Pick { .. } | Message::Lua { .. } => {
                return Err(format!(
                    "the server sent a client-only message (kind {})",
                    msg.kind()
                ))
            }
        };
        apply(&mut self.scene, msg)?;
        Ok(update)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use ferromol_data::scene::Camera;

    #[test]
    fn camera_and_params_classified() {
        let mut s = ClientState::default();
        let cam = Camera {
            position: [1.0, 2.0, 3.0],
            ..Camera::default()
        };
        assert_eq!(s.handle(&Message::Camera(cam.clone())), Ok(Update::Camera));
        assert_eq!(s.scene.camera, cam);
        assert_eq!(
            s.handle(&Message::Params("{\"modules\":[]}".into())),
            Ok(Update::Params)
        );
        assert_eq!(s.params.as_deref(), Some("{\"modules\":[]}"));
        assert!(s
            .handle(&Message::SetParam {
                path: "::a::b".into(),
                value: "1".into()
            })
            .is_err());
    }
}
