//! Applying server messages to a client's copy of the scene (what the browser does; the
//! server's tests use it to check that diffs reproduce the scene).

use crate::message::ObjectEntry;
use crate::Message;
use ferromol_data::scene::{Primitive, Scene};

/// The primary positions of a primitive, in the order `Message::Positions` documents.
pub fn primary_positions(p: &Primitive) -> Vec<[f32; 3]> {
    match p {
        Primitive::Spheres { centers, .. } => centers.clone(),
        Primitive::Cylinders { starts, ends, .. } | Primitive::Lines { starts, ends, .. } => {
            starts.iter().chain(ends).copied().collect()
        }
        Primitive::Mesh { positions, .. } | Primitive::Points { positions, .. } => {
            positions.clone()
        }
        Primitive::Text { labels, .. } => labels.iter().map(|l| l.position).collect(),
    }
}

/// A client's copy of the server's scene: the objects in drawing order with their ids and
/// content hashes.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SceneCopy {
    /// The scene (objects in drawing order).
    pub scene: Scene,
    /// The id of each object of `scene.objects`.
    pub ids: Vec<u32>,
    /// The content hash of each object, as the server last stated it.
    pub hashes: Vec<u64>,
}

/// What applying a message changed in a [`SceneCopy`].
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Change {
    /// No scene state (greeting, parameters, replies…).
    None,
    /// The object list changed: for each object now, the index it had before if its
    /// geometry is unchanged (its GPU buffers can stay), `None` if it must be uploaded.
    Objects(Vec<Option<usize>>),
    /// Only the styling and flags of the object at this index changed.
    Style(usize),
    /// Only the camera moved.
    Camera,
    /// Lights, background or fog changed.
    Environment,
}

impl SceneCopy {
    /// The index of object `id`.
    pub fn index_of(&self, id: u32) -> Option<usize> {
        self.ids.iter().position(|&i| i == id)
    }

    fn index(&self, id: u32) -> Result<usize, String> {
        self.index_of(id).ok_or(format!("no object {id}"))
    }

    /// Every object kept where it is, except `changed` (uploaded anew).
    fn keep_all_but(&self, changed: Option<usize>) -> Change {
        Change::Objects(
            (0..self.ids.len())
                .map(|i| (Some(i) != changed).then_some(i))
                .collect(),
        )
    }

    /// Applies one server message.
    pub fn apply(&mut self, msg: &Message) -> Result<Change, String> {
        Ok(match msg {
            Message::Scene(s) => {
                self.scene.objects = s.objects.iter().map(|e| e.object.clone()).collect();
                self.scene.camera = s.camera.clone();
                self.scene.lights = s.lights.clone();
                self.scene.background = s.background;
                self.scene.fog = s.fog;
                self.ids = s.objects.iter().map(|e| e.id).collect();
                self.hashes = s.objects.iter().map(|e| e.hash).collect();
                Change::Objects(vec![None; self.ids.len()])
            }
            Message::Object(ObjectEntry { id, hash, object }) => match self.index_of(*id) {
                Some(i) => {
                    self.scene.objects[i] = object.clone();
                    self.hashes[i] = *hash;
                    self.keep_all_but(Some(i))
                }
                None => {
                    self.scene.objects.push(object.clone());
                    self.ids.push(*id);
                    self.hashes.push(*hash);
                    self.keep_all_but(Some(self.ids.len() - 1))
                }
            },
            Message::Style {
                id,
                hash,
                style,
                flags,
            } => {
                let i = self.index(*id)?;
                self.hashes[i] = *hash;
                let o = &mut self.scene.objects[i];
                // Flags choose pipelines (transparency): a flag change rebuilds the object.
                let flags_changed = o.flags != *flags;
                o.style = style.clone();
                o.flags = *flags;
                if flags_changed {
                    self.keep_all_but(Some(i))
                } else {
                    Change::Style(i)
                }
            }
            Message::Positions {
                id,
                hash,
                positions,
                ..
            } => {
                let i = self.index(*id)?;
                self.hashes[i] = *hash;
                set_positions(&mut self.scene.objects[i].primitive, positions)?;
                self.keep_all_but(Some(i))
            }
            Message::Remove { id } => {
                let i = self.index(*id)?;
                self.scene.objects.remove(i);
                self.ids.remove(i);
                self.hashes.remove(i);
                Change::Objects(
                    (0..self.ids.len())
                        .map(|j| Some(if j < i { j } else { j + 1 }))
                        .collect(),
                )
            }
            Message::Order(ids) => {
                let mut seen = vec![false; self.ids.len()];
                let mut from = Vec::with_capacity(ids.len());
                for id in ids {
                    let i = self.index(*id)?;
                    if std::mem::replace(&mut seen[i], true) {
                        return Err(format!("object {id} twice in the order"));
                    }
                    from.push(i);
                }
                if from.len() != self.ids.len() {
                    return Err(format!(
                        "the order names {} of {} objects",
                        from.len(),
                        self.ids.len()
                    ));
                }
                let objects = std::mem::take(&mut self.scene.objects);
                let mut objects: Vec<_> = objects.into_iter().map(Some).collect();
                self.scene.objects = from
                    .iter()
                    .map(|&i| objects[i].take().expect("once"))
                    .collect();
                self.hashes = from.iter().map(|&i| self.hashes[i]).collect();
                self.ids = ids.clone();
                Change::Objects(from.into_iter().map(Some).collect())
            }
            Message::Camera(c) => {
                self.scene.camera = c.clone();
                Change::Camera
            }
            Message::Environment {
                lights,
                background,
                fog,
            } => {
                self.scene.lights = lights.clone();
                self.scene.background = *background;
                self.scene.fog = *fog;
                Change::Environment
            }
            _ => Change::None,
        })
    }
}

fn set_positions(p: &mut Primitive, v: &[[f32; 3]]) -> Result<(), String> {
    let want = primary_positions(p).len();
    if v.len() != want {
        return Err(format!("{} positions for an object of {want}", v.len()));
    }
    match p {
        Primitive::Spheres { centers, .. } => centers.copy_from_slice(v),
        Primitive::Cylinders { starts, ends, .. } | Primitive::Lines { starts, ends, .. } => {
            let n = starts.len();
            starts.copy_from_slice(&v[..n]);
            ends.copy_from_slice(&v[n..]);
        }
        Primitive::Mesh { positions, .. } | Primitive::Points { positions, .. } => {
            positions.copy_from_slice(v)
        }
        Primitive::Text { labels, .. } => {
            labels.iter_mut().zip(v).for_each(|(l, p)| l.position = *p);
        }
    }
    Ok(())
}
