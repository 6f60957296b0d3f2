//! The protocol's messages and their payload layouts (see `docs/protocol.md`).

use crate::error::{ProtocolError, Result};
use crate::object::{
    read_camera, read_flags, read_fog, read_lights, read_object, read_style, write_camera,
    write_flags, write_fog, write_lights, write_object, write_style,
};
use crate::quant::{read_vecs, write_vecs, Quantization};
use crate::wire::{Reader, Writer};
use ferromol_data::scene::{Camera, Fog, Lights, ObjectFlags, RenderObject, Style};

/// A full scene as the server sends it on connect and after structural graph changes.
#[derive(Clone, Debug, PartialEq)]
pub struct SceneSnapshot {
    /// Increases with every scene the server composes, so clients drop stale updates.
    pub revision: u64,
    /// Trajectory frame the scene shows.
    pub frame: u32,
    /// Objects with their stable ids (ids survive restyling and frame updates).
    pub objects: Vec<(u32, RenderObject)>,
    /// Camera.
    pub camera: Camera,
    /// Lights.
    pub lights: Lights,
    /// Background RGBA.
    pub background: [f32; 4],
    /// Optional depth fog.
    pub fog: Option<Fog>,
}

/// One protocol message, in either direction.
#[derive(Clone, Debug, PartialEq)]
pub enum Message {
    /// Server → client on connect: who is talking, and the session's id.
    Hello {
        /// Server name and version.
        server: String,
        /// Session id, shared by every client of the same scene.
        session: u64,
    },
    /// Server → client: replace everything.
    Scene(SceneSnapshot),
    /// Server → client: add or replace one object.
    Object {
        /// Object id.
        id: u32,
        /// The object.
        object: RenderObject,
    },
    /// Server → client: restyle one object without touching its geometry.
    Style {
        /// Object id.
        id: u32,
        /// New style.
        style: Style,
        /// New flags.
        flags: ObjectFlags,
    },
    /// Server → client: new positions of one object (a trajectory frame). The array is the
    /// object's primary positions: sphere centres, point or mesh positions, or for
    /// cylinders and lines the starts followed by the ends.
    Positions {
        /// Object id.
        id: u32,
        /// Trajectory frame.
        frame: u32,
        /// Positions.
        positions: Vec<[f32; 3]>,
    },
    /// Server → client: drop one object.
    Remove {
        /// Object id.
        id: u32,
    },
    /// Either way: the shared camera moved.
    Camera(Camera),
    /// Server → client: lights, background or fog changed (fog follows the camera).
    Environment {
        /// Lights.
        lights: Lights,
        /// Background RGBA.
        background: [f32; 4],
        /// Optional depth fog.
        fog: Option<Fog>,
    },
    /// Server → client: the graph's modules and parameters as JSON (schema in the docs).
    Params(String),
    /// Client → server: set a module parameter (`::module::param`, MegaMol's string form).
    SetParam {
        /// Parameter path.
        path: String,
        /// Value in its string form.
        value: String,
    },
    /// Client → server: the user picked an element.
    Pick {
        /// Object id.
        object: u32,
        /// Instance index.
        instance: u32,
        /// Group id (atom, residue… as the representation assigned).
        group: u32,
    },
    /// Client → server: run Lua (the remote console).
    Lua {
        /// Request id echoed in the reply.
        request: u32,
        /// Lua source.
        code: String,
    },
    /// Server → client: the answer to a request (`Lua`, `SetParam`).
    Reply {
        /// Request id (0 for requests without one).
        request: u32,
        /// Whether it succeeded.
        ok: bool,
        /// The result or the error text.
        text: String,
    },
    /// Either way: the connection is being closed for this reason.
    Error(String),
}

impl Message {
    /// The kind byte of the envelope.
    pub fn kind(&self) -> u8 {
        match self {
            Message::Hello { .. } => 1,
            Message::Scene(_) => 2,
            Message::Object { .. } => 3,
            Message::Style { .. } => 4,
            Message::Positions { .. } => 5,
            Message::Remove { .. } => 6,
            Message::Camera(_) => 7,
            Message::Params(_) => 8,
            Message::Reply { .. } => 9,
            Message::Error(_) => 10,
            Message::Environment { .. } => 11,
            Message::SetParam { .. } => 20,
            Message::Pick { .. } => 21,
            Message::Lua { .. } => 22,
        }
    }

    /// Writes the payload (everything after the envelope header).
    pub fn write_payload(&self, w: &mut Writer, q: Quantization) {
        match self {
            Message::Hello { server, session } => {
                w.str(server);
                w.u64(*session);
            }
            Message::Scene(s) => {
                w.u64(s.revision);
                w.u32(s.frame);
                write_camera(w, &s.camera);
                write_lights(w, &s.lights);
                w.vec4(s.background);
                write_fog(w, &s.fog);
                w.len(s.objects.len());
                for (id, o) in &s.objects {
                    w.u32(*id);
                    write_object(w, o, q);
                }
            }
            Message::Object { id, object } => {
                w.u32(*id);
                write_object(w, object, q);
            }
            Message::Style { id, style, flags } => {
                w.u32(*id);
                write_style(w, style);
                write_flags(w, flags);
            }
            Message::Positions {
                id,
                frame,
                positions,
            } => {
                w.u32(*id);
                w.u32(*frame);
                write_vecs(w, positions, q);
            }
            Message::Remove { id } => w.u32(*id),
            Message::Camera(c) => write_camera(w, c),
            Message::Params(json) => w.str(json),
            Message::SetParam { path, value } => {
                w.str(path);
                w.str(value);
            }
            Message::Pick {
                object,
                instance,
                group,
            } => {
                w.u32(*object);
                w.u32(*instance);
                w.u32(*group);
            }
            Message::Lua { request, code } => {
                w.u32(*request);
                w.str(code);
            }
            Message::Reply { request, ok, text } => {
                w.u32(*request);
                w.u8(*ok as u8);
                w.str(text);
            }
            Message::Error(text) => w.str(text),
            Message::Environment {
                lights,
                background,
                fog,
            } => {
                write_lights(w, lights);
                w.vec4(*background);
                write_fog(w, fog);
            }
        }
    }

    /// Reads a payload of envelope kind `kind`; every byte must be consumed.
    pub fn read_payload(kind: u8, bytes: &[u8]) -> Result<Message> {
        let mut r = Reader::new(bytes);
        let m = match kind {
            1 => Message::Hello {
                server: r.str("server name")?,
                session: r.u64("session")?,
            },
            2 => {
                let revision = r.u64("revision")?;
                let frame = r.u32("frame")?;
                let camera = read_camera(&mut r)?;
                let lights = read_lights(&mut r)?;
                let background = r.vec4("background")?;
                let fog = read_fog(&mut r)?;
                // The smallest object (an empty point set) takes well over 8 bytes.
                let n = r.count(8, "objects")?;
                let mut objects = Vec::with_capacity(n);
                for _ in 0..n {
                    let id = r.u32("object id")?;
                    objects.push((id, read_object(&mut r)?));
                }
                Message::Scene(SceneSnapshot {
                    revision,
                    frame,
                    objects,
                    camera,
                    lights,
                    background,
                    fog,
                })
            }
            3 => Message::Object {
                id: r.u32("object id")?,
                object: read_object(&mut r)?,
            },
            4 => Message::Style {
                id: r.u32("object id")?,
                style: read_style(&mut r)?,
                flags: read_flags(&mut r)?,
            },
            5 => Message::Positions {
                id: r.u32("object id")?,
                frame: r.u32("frame")?,
                positions: read_vecs(&mut r, "positions")?,
            },
            6 => Message::Remove {
                id: r.u32("object id")?,
            },
            7 => Message::Camera(read_camera(&mut r)?),
            8 => Message::Params(r.str("parameters")?),
            9 => {
                let request = r.u32("request")?;
                let at = r.pos();
                let ok = match r.u8("ok")? {
                    0 => false,
                    1 => true,
                    b => return Err(ProtocolError::invalid(at, format!("ok flag {b}"))),
                };
                Message::Reply {
                    request,
                    ok,
                    text: r.str("reply text")?,
                }
            }
            10 => Message::Error(r.str("error text")?),
            11 => Message::Environment {
                lights: read_lights(&mut r)?,
                background: r.vec4("background")?,
                fog: read_fog(&mut r)?,
            },
            20 => Message::SetParam {
                path: r.str("parameter path")?,
                value: r.str("parameter value")?,
            },
            21 => Message::Pick {
                object: r.u32("object")?,
                instance: r.u32("instance")?,
                group: r.u32("group")?,
            },
            22 => Message::Lua {
                request: r.u32("request")?,
                code: r.str("lua code")?,
            },
            k => {
                return Err(ProtocolError::invalid(
                    0,
                    format!("unknown message kind {k}"),
                ))
            }
        };
        r.finish()?;
        Ok(m)
    }
}
