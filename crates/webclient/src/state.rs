//! The client's copy of the server's scene and what each message changes on the GPU.

use ferromol_data::scene::Scene;
use ferromol_protocol::apply::{Change, SceneCopy};
use ferromol_protocol::{Message, PickInfo};

/// What a message requires of the renderer.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Update {
    /// Nothing to draw differently (greeting, replies).
    Nothing,
    /// The object list changed: for each object, the GPU object it keeps (its previous
    /// index) or `None` to upload it (see [`ferromol_render::Renderer::sync_scene`]).
    Objects(Vec<Option<usize>>),
    /// Only the styling of the object at this index changed.
    Style(usize),
    /// Only the camera moved.
    Camera,
    /// Lights, background or fog changed.
    Environment,
    /// New module parameters (the page rebuilds its panel).
    Params,
    /// The server answered a request or reported an error (the page shows it).
    Notice,
    /// The server described a picked element.
    Picked,
    /// The session's selection changed (only mark buffers change).
    Marks,
}

/// The scene as the server last described it, plus the session's metadata.
#[derive(Clone, Debug, Default)]
pub struct ClientState {
    /// The scene with the ids and hashes of its objects.
    pub copy: SceneCopy,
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
    /// The last pick answer: object id, group, and what the server knows of it.
    pub picked: Option<(u32, u32, Option<PickInfo>)>,
    /// The session's selection: sorted ranges of group ids every object marks.
    pub selected: Vec<std::ops::Range<u32>>,
}

impl ClientState {
    /// The scene.
    pub fn scene(&self) -> &Scene {
        &self.copy.scene
    }

    /// The mark bits of an object with `count` groups: `bit` on every selected group.
    pub fn object_marks(&self, count: u32, bit: u8) -> Vec<u8> {
        let mut m = vec![0u8; count as usize];
        for r in &self.selected {
            let end = r.end.min(count);
            if r.start < end {
                m[r.start as usize..end as usize].fill(bit);
            }
        }
        m
    }

    /// Applies one server message and says what must be redrawn.
    pub fn handle(&mut self, msg: &Message) -> Result<Update, String> {
        match msg {
            Message::Hello { server, .. } => {
                self.server = Some(server.clone());
                return Ok(Update::Nothing);
            }
            Message::Params(p) => {
                self.params = Some(p.clone());
                return Ok(Update::Params);
            }
            Message::Reply { ok, text, .. } => {
                self.notice = Some((*ok, text.clone()));
                return Ok(Update::Notice);
            }
            Message::Error(text) => {
                self.notice = Some((false, text.clone()));
                return Ok(Update::Notice);
            }
            Message::Picked {
                object,
                group,
                info,
            } => {
                self.picked = Some((*object, *group, info.clone()));
                return Ok(Update::Picked);
            }
            Message::Marks { selected } => {
                self.selected = selected.clone();
                return Ok(Update::Marks);
            }
            Message::Scene(s) => {
                self.revision = s.revision;
                self.frame = s.frame;
            }
            Message::Positions { frame, .. } => self.frame = *frame,
            Message::SetParam { .. }
            | Message::Pick { .. }
            | Message::Select { .. }
            | Message::Lua { .. } => {
                return Err(format!(
                    "the server sent a client-only message (kind {})",
                    msg.kind()
                ))
            }
            _ => {}
        }
        Ok(match self.copy.apply(msg)? {
            Change::None => Update::Nothing,
            Change::Objects(reuse) => Update::Objects(reuse),
            Change::Style(i) => Update::Style(i),
            Change::Camera => Update::Camera,
            Change::Environment => Update::Environment,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use ferromol_data::scene::{Camera, Primitive, RenderObject};
    use ferromol_protocol::{content_hash, ObjectEntry, SceneSnapshot};

    #[test]
    fn marks_cover_the_selected_groups_each_object_has() {
        let mut st = ClientState::default();
        let u = st
            .handle(&Message::Marks {
                selected: vec![1..3, 5..9],
            })
            .unwrap();
        assert_eq!(u, Update::Marks);
        assert_eq!(st.object_marks(7, 2), vec![0, 2, 2, 0, 0, 2, 2]);
        assert_eq!(st.object_marks(2, 2), vec![0, 2]);
        assert!(st.object_marks(0, 2).is_empty());
    }

    fn spheres(n: usize, r: f32) -> RenderObject {
        RenderObject::new(Primitive::Spheres {
            centers: (0..n).map(|i| [i as f32, 0.0, 0.0]).collect(),
            radii: vec![r; n],
            groups: None,
        })
    }

    fn entry(id: u32, object: RenderObject) -> ObjectEntry {
        ObjectEntry {
            id,
            hash: content_hash(&object),
            object,
        }
    }

    #[test]
    fn camera_and_params_classified() {
        let mut s = ClientState::default();
        let cam = Camera {
            position: [1.0, 2.0, 3.0],
            ..Camera::default()
        };
        assert_eq!(s.handle(&Message::Camera(cam.clone())), Ok(Update::Camera));
        assert_eq!(s.scene().camera, cam);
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

    /// A rebuilt object replaces only itself; a removal and a reorder keep every other GPU
    /// object (the reuse maps name their previous indices).
    #[test]
    fn object_updates_keep_the_other_gpu_objects() {
        let mut s = ClientState::default();
        let snap = SceneSnapshot {
            revision: 1,
            frame: 0,
            objects: vec![
                entry(10, spheres(3, 1.0)),
                entry(11, spheres(4, 1.0)),
                entry(12, spheres(5, 1.0)),
            ],
            camera: Camera::default(),
            lights: Default::default(),
            background: [0.0, 0.0, 0.0, 1.0],
            fog: None,
        };
        assert_eq!(
            s.handle(&Message::Scene(snap)),
            Ok(Update::Objects(vec![None, None, None]))
        );
        let rebuilt = entry(11, spheres(7, 2.0));
        let hash = rebuilt.hash;
        assert_eq!(
            s.handle(&Message::Object(rebuilt)),
            Ok(Update::Objects(vec![Some(0), None, Some(2)]))
        );
        assert_eq!(s.copy.hashes[1], hash);
        assert_eq!(s.scene().objects[1].primitive.element_count(), 7);
        assert_eq!(
            s.handle(&Message::Remove { id: 10 }),
            Ok(Update::Objects(vec![Some(1), Some(2)]))
        );
        assert_eq!(s.copy.ids, vec![11, 12]);
        assert_eq!(
            s.handle(&Message::Object(entry(13, spheres(1, 1.0)))),
            Ok(Update::Objects(vec![Some(0), Some(1), None]))
        );
        assert_eq!(
            s.handle(&Message::Order(vec![13, 11, 12])),
            Ok(Update::Objects(vec![Some(2), Some(0), Some(1)]))
        );
        assert_eq!(s.copy.ids, vec![13, 11, 12]);
        assert_eq!(s.scene().objects[0].primitive.element_count(), 1);
        assert!(s.handle(&Message::Order(vec![13, 11])).is_err());
        assert!(s.handle(&Message::Remove { id: 99 }).is_err());
    }
}
