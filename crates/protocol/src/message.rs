//! The protocol's messages and their payload layouts (see `docs/protocol.md`).

use crate::error::{ProtocolError, Result};
use crate::object::{
    read_camera, read_flags, read_fog, read_lights, read_object, read_style, write_camera,
    write_flags, write_fog, write_lights, write_object, write_style,
};
use crate::quant::{read_vecs, write_vecs, Quantization};
use crate::wire::{Reader, Writer};
use ferromol_data::scene::{Camera, Fog, Lights, ObjectFlags, RenderObject, Style};

/// One object of a scene with its stable id and content hash.
#[derive(Clone, Debug, PartialEq)]
pub struct ObjectEntry {
    /// Stable id: survives restyling, trajectory frames and the rebuild of other objects.
    pub id: u32,
    /// Content hash of the object as the server holds it ([`crate::content_hash`]).
    pub hash: u64,
    /// The object.
    pub object: RenderObject,
}

/// What a server knows about a picked element (atom, residue, chain).
#[derive(Clone, Debug, PartialEq)]
pub struct PickInfo {
    /// Atom index in its structure.
    pub atom: u32,
    /// Atom name (`CA`).
    pub atom_name: String,
    /// Element symbol.
    pub element: String,
    /// Residue index.
    pub residue: u32,
    /// Residue name (`ASP`).
    pub residue_name: String,
    /// Residue sequence number.
    pub seq_id: i32,
    /// Chain index.
    pub chain: u32,
    /// Chain name (author id, else label or segment).
    pub chain_name: String,
    /// Atom position in Å.
    pub position: [f32; 3],
}

impl PickInfo {
    /// One line as Mol* shows it: `ASP 25 CA (C) · chain A`.
    pub fn label(&self) -> String {
        format!(
            "{} {} {} ({}) · chain {}",
            self.residue_name, self.seq_id, self.atom_name, self.element, self.chain_name
        )
    }
}

/// How a client's click changes the session's shared selection.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SelectMode {
    /// Select the picked residue instead of what was selected (a plain click).
    Replace,
    /// Add the picked residue (shift-click).
    Extend,
    /// Remove the picked residue when any of it is selected, else add it (ctrl-click).
    Toggle,
    /// Select nothing (a click on the background); the picked element is ignored.
    Clear,
}

impl SelectMode {
    fn byte(self) -> u8 {
        match self {
            SelectMode::Replace => 0,
            SelectMode::Extend => 1,
            SelectMode::Toggle => 2,
            SelectMode::Clear => 3,
        }
    }

    fn from_byte(b: u8) -> Option<SelectMode> {
        Some(match b {
            0 => SelectMode::Replace,
            1 => SelectMode::Extend,
            2 => SelectMode::Toggle,
            3 => SelectMode::Clear,
            _ => return None,
        })
    }
}

/// A full scene as the server sends it on connect and after structural graph changes.
#[derive(Clone, Debug, PartialEq)]
pub struct SceneSnapshot {
    /// Increases with every scene the server composes, so clients drop stale updates.
    pub revision: u64,
    /// Trajectory frame the scene shows.
    pub frame: u32,
    /// Objects in drawing order, with their stable ids and content hashes.
    pub objects: Vec<ObjectEntry>,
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
    /// Server → client: replace the object with this id in place, or append a new one.
    Object(ObjectEntry),
    /// Server → client: restyle one object without touching its geometry.
    Style {
        /// Object id.
        id: u32,
        /// The object's content hash after the change.
        hash: u64,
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
        /// The object's content hash after the change.
        hash: u64,
        /// Trajectory frame.
        frame: u32,
        /// Positions.
        positions: Vec<[f32; 3]>,
    },
    /// Server → client: drop the object with this id (the others keep their places).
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
    /// Server → client: the object ids in drawing order, after objects were added, removed
    /// or moved (every id the client holds appears exactly once).
    Order(Vec<u32>),
    /// Server → client: the answer to a `Pick`: what the element is, if the server knows.
    Picked {
        /// Object id.
        object: u32,
        /// Group id.
        group: u32,
        /// Atom, residue and chain, when the object was drawn from a structure.
        info: Option<PickInfo>,
    },
    /// Server → client: the session's selection as sorted, disjoint half-open ranges of group
    /// ids (atom indices); every object marks the groups it has that fall in them.
    Marks {
        /// The selected groups.
        selected: Vec<std::ops::Range<u32>>,
    },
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
    /// Client → server: a click that changes the shared selection (answered to every client
    /// with `Marks`).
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
            Message::Order(_) => 12,
            Message::Picked { .. } => 13,
            Message::Marks { .. } => 14,
            Message::SetParam { .. } => 20,
            Message::Pick { .. } => 21,
            Message::Lua { .. } => 22,
            Message::Select { .. } => 23,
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
                for e in &s.objects {
                    write_entry(w, e, q);
                }
            }
            Message::Object(e) => write_entry(w, e, q),
            Message::Style {
                id,
                hash,
                style,
                flags,
            } => {
                w.u32(*id);
                w.u64(*hash);
                write_style(w, style);
                write_flags(w, flags);
            }
            Message::Positions {
                id,
                hash,
                frame,
                positions,
            } => {
                w.u32(*id);
                w.u64(*hash);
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
            Message::Select {
                object,
                instance,
                group,
                mode,
            } => {
                w.u32(*object);
                w.u32(*instance);
                w.u32(*group);
                w.u8(mode.byte());
            }
            Message::Marks { selected } => {
                w.len(selected.len());
                for r in selected {
                    w.u32(r.start);
                    w.u32(r.end);
                }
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
            Message::Order(ids) => {
                w.len(ids.len());
                ids.iter().for_each(|id| w.u32(*id));
            }
            Message::Picked {
                object,
                group,
                info,
            } => {
                w.u32(*object);
                w.u32(*group);
                match info {
                    None => w.u8(0),
                    Some(i) => {
                        w.u8(1);
                        write_pick_info(w, i);
                    }
                }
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
                    objects.push(read_entry(&mut r)?);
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
            3 => Message::Object(read_entry(&mut r)?),
            4 => Message::Style {
                id: r.u32("object id")?,
                hash: r.u64("object hash")?,
                style: read_style(&mut r)?,
                flags: read_flags(&mut r)?,
            },
            5 => Message::Positions {
                id: r.u32("object id")?,
                hash: r.u64("object hash")?,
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
            12 => {
                let n = r.count(4, "object ids")?;
                let ids = (0..n)
                    .map(|_| r.u32("object id"))
                    .collect::<Result<Vec<u32>>>()?;
                Message::Order(ids)
            }
            13 => {
                let object = r.u32("object")?;
                let group = r.u32("group")?;
                let at = r.pos();
                let info = match r.u8("pick info tag")? {
                    0 => None,
                    1 => Some(read_pick_info(&mut r)?),
                    t => return Err(ProtocolError::invalid(at, format!("pick info tag {t}"))),
                };
                Message::Picked {
                    object,
                    group,
                    info,
                }
            }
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
            23 => {
                let object = r.u32("object")?;
                let instance = r.u32("instance")?;
                let group = r.u32("group")?;
                let at = r.pos();
                let b = r.u8("selection mode")?;
                let mode = SelectMode::from_byte(b)
                    .ok_or_else(|| ProtocolError::invalid(at, format!("selection mode {b}")))?;
                Message::Select {
                    object,
                    instance,
                    group,
                    mode,
                }
            }
            14 => Message::Marks {
                selected: read_ranges(&mut r)?,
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

fn write_entry(w: &mut Writer, e: &ObjectEntry, q: Quantization) {
    w.u32(e.id);
    w.u64(e.hash);
    write_object(w, &e.object, q);
}

fn read_entry(r: &mut Reader) -> Result<ObjectEntry> {
    Ok(ObjectEntry {
        id: r.u32("object id")?,
        hash: r.u64("object hash")?,
        object: read_object(r)?,
    })
}

/// Reads `count` × (start, end) ranges, refusing empty, unsorted or overlapping ones (a
/// client sizes per-object marks from them, so they must be a clean set).
fn read_ranges(r: &mut Reader) -> Result<Vec<std::ops::Range<u32>>> {
    let n = r.count(8, "selection ranges")?;
    let mut out: Vec<std::ops::Range<u32>> = Vec::with_capacity(n);
    for _ in 0..n {
        let at = r.pos();
        let start = r.u32("range start")?;
        let end = r.u32("range end")?;
        let after_previous = out.last().is_none_or(|p| start > p.end);
        if start >= end || !after_previous {
            return Err(ProtocolError::invalid(
                at,
                format!(
                    "selection range {start}..{end} is empty, unsorted or touches the previous one"
                ),
            ));
        }
        out.push(start..end);
    }
    Ok(out)
}

fn write_pick_info(w: &mut Writer, i: &PickInfo) {
    w.u32(i.atom);
    w.str(&i.atom_name);
    w.str(&i.element);
    w.u32(i.residue);
    w.str(&i.residue_name);
    w.u32(i.seq_id as u32);
    w.u32(i.chain);
    w.str(&i.chain_name);
    w.vec3(i.position);
}

fn read_pick_info(r: &mut Reader) -> Result<PickInfo> {
    Ok(PickInfo {
        atom: r.u32("atom")?,
        atom_name: r.str("atom name")?,
        element: r.str("element")?,
        residue: r.u32("residue")?,
        residue_name: r.str("residue name")?,
        seq_id: r.u32("sequence number")? as i32,
        chain: r.u32("chain")?,
        chain_name: r.str("chain name")?,
        position: r.vec3("atom position")?,
    })
}
