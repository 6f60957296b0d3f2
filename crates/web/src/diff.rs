//! What changed between two scenes, as the fewest protocol messages that bring a client up
//! to date. Objects keep stable ids: one whose content hash is unchanged is not sent at all
//! (even when a rebuild of another representation moved it in the list), a restyle sends no
//! geometry, a trajectory frame sends positions only, and only new or rebuilt objects travel
//! whole.

use ferromol_data::scene::{Primitive, RenderObject, Scene};
pub use ferromol_protocol::apply::{primary_positions, Change, SceneCopy};
use ferromol_protocol::{content_hash, Message, ObjectEntry};
use std::collections::HashMap;

/// The ids and content hashes the server gave the objects of the scene it last sent.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Tracked {
    /// Id of each object, in drawing order.
    pub ids: Vec<u32>,
    /// Content hash of each object.
    pub hashes: Vec<u64>,
    /// The id the next new object gets.
    pub next_id: u32,
}

impl Tracked {
    /// Fresh ids and hashes for a first scene.
    pub fn new(scene: &Scene) -> Tracked {
        let n = scene.objects.len() as u32;
        Tracked {
            ids: (0..n).collect(),
            hashes: scene.objects.iter().map(content_hash).collect(),
            next_id: n,
        }
    }

    /// The scene's objects with their ids and hashes (what a `Scene` message carries).
    pub fn entries(&self, scene: &Scene) -> Vec<ObjectEntry> {
        scene
            .objects
            .iter()
            .zip(self.ids.iter().zip(&self.hashes))
            .map(|(o, (&id, &hash))| ObjectEntry {
                id,
                hash,
                object: o.clone(),
            })
            .collect()
    }
}

/// `p` with its primary positions cleared, to compare everything but them.
fn without_positions(p: &Primitive) -> Primitive {
    let mut q = p.clone();
    match &mut q {
        Primitive::Spheres { centers, .. } => centers.clear(),
        Primitive::Cylinders { starts, ends, .. } | Primitive::Lines { starts, ends, .. } => {
            starts.clear();
            ends.clear();
        }
        Primitive::Mesh { positions, .. } | Primitive::Points { positions, .. } => {
            positions.clear()
        }
        Primitive::Text { labels, .. } => labels.iter_mut().for_each(|l| l.position = [0.0; 3]),
    }
    q
}

/// Whether only the positions differ (same kind, same element count, same everything else).
fn positions_only(a: &Primitive, b: &Primitive) -> bool {
    std::mem::discriminant(a) == std::mem::discriminant(b)
        && a.element_count() == b.element_count()
        && primary_positions(a).len() == primary_positions(b).len()
        && without_positions(a) == without_positions(b)
}

/// For each new object, the old one it continues: the same content first (wherever it
/// was), else the one in the same place.
fn match_objects(old: &Tracked, new_hashes: &[u64]) -> Vec<Option<usize>> {
    let mut claimed = vec![false; old.ids.len()];
    let mut from = vec![None; new_hashes.len()];
    let mut by_hash: HashMap<u64, Vec<usize>> = HashMap::new();
    for (j, h) in old.hashes.iter().enumerate().rev() {
        by_hash.entry(*h).or_default().push(j);
    }
    for (i, h) in new_hashes.iter().enumerate() {
        // Prefer the same place, so identical objects keep their order.
        let j = if old.hashes.get(i) == Some(h) && !claimed[i] {
            Some(i)
        } else {
            by_hash.get_mut(h).and_then(|js| {
                while let Some(j) = js.pop() {
                    if !claimed[j] {
                        return Some(j);
                    }
                }
                None
            })
        };
        if let Some(j) = j {
            claimed[j] = true;
            from[i] = Some(j);
        }
    }
    for i in 0..new_hashes.len() {
        if from[i].is_none() && i < claimed.len() && !claimed[i] {
            claimed[i] = true;
            from[i] = Some(i);
        }
    }
    from
}

/// Messages turning `old` (ids and hashes in `tracked`) into `new` for a client that holds
/// `old`, and the ids and hashes of `new`.
pub fn scene_diff(
    old: &Scene,
    tracked: &Tracked,
    new: &Scene,
    frame: u32,
) -> (Vec<Message>, Tracked) {
    let hashes: Vec<u64> = new.objects.iter().map(content_hash).collect();
    let from = match_objects(tracked, &hashes);
    let mut next_id = tracked.next_id;
    let ids: Vec<u32> = from
        .iter()
        .map(|f| match f {
            Some(j) => tracked.ids[*j],
            None => {
                next_id += 1;
                next_id - 1
            }
        })
        .collect();
    let mut out = Vec::new();
    let mut kept = vec![false; tracked.ids.len()];
    from.iter().flatten().for_each(|&j| kept[j] = true);
    for (j, _) in kept.iter().enumerate().filter(|(_, k)| !**k) {
        out.push(Message::Remove { id: tracked.ids[j] });
    }
    for (i, n) in new.objects.iter().enumerate() {
        let entry = || ObjectEntry {
            id: ids[i],
            hash: hashes[i],
            object: n.clone(),
        };
        match from[i] {
            Some(j) if tracked.hashes[j] == hashes[i] => {}
            Some(j) => out.extend(object_diff(entry(), &old.objects[j], frame)),
            None => out.push(Message::Object(entry())),
        }
    }
    // Where the client puts things: kept objects in their old order, new ones appended.
    let mut client: Vec<u32> = (0..tracked.ids.len())
        .filter(|&j| kept[j])
        .map(|j| tracked.ids[j])
        .collect();
    client.extend(
        from.iter()
            .zip(&ids)
            .filter(|(f, _)| f.is_none())
            .map(|(_, id)| *id),
    );
    if client != ids {
        out.push(Message::Order(ids.clone()));
    }
    if old.camera != new.camera {
        out.push(Message::Camera(new.camera.clone()));
    }
    if old.lights != new.lights || old.background != new.background || old.fog != new.fog {
        out.push(Message::Environment {
            lights: new.lights.clone(),
            background: new.background,
            fog: new.fog,
        });
    }
    (
        out,
        Tracked {
            ids,
            hashes,
            next_id,
        },
    )
}

/// The messages that turn `old` into `new.object` under the same id.
fn object_diff(new: ObjectEntry, old: &RenderObject, frame: u32) -> Vec<Message> {
    let n = &new.object;
    if old.instances != n.instances {
        return vec![Message::Object(new)];
    }
    let mut out = Vec::new();
    if old.primitive != n.primitive {
        if positions_only(&old.primitive, &n.primitive) {
            out.push(Message::Positions {
                id: new.id,
                hash: new.hash,
                frame,
                positions: primary_positions(&n.primitive),
            });
        } else {
            return vec![Message::Object(new)];
        }
    }
    if old.style != n.style || old.flags != n.flags {
        out.push(Message::Style {
            id: new.id,
            hash: new.hash,
            style: n.style.clone(),
            flags: n.flags,
        });
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use ferromol_protocol::SceneSnapshot;

    fn spheres(n: usize, x: f32) -> RenderObject {
        RenderObject::new(Primitive::Spheres {
            centers: (0..n).map(|i| [x + i as f32, 0.0, 0.0]).collect(),
            radii: vec![1.0; n],
            groups: None,
        })
    }

    fn scene(objects: Vec<RenderObject>) -> Scene {
        Scene {
            objects,
            ..Scene::default()
        }
    }

    /// A client that got `old` and then the diff holds `new` with the server's ids.
    fn client_after(old: &Scene, new: &Scene) -> (SceneCopy, Vec<Message>, Tracked) {
        let t0 = Tracked::new(old);
        let mut copy = SceneCopy::default();
        copy.apply(&Message::Scene(SceneSnapshot {
            revision: 1,
            frame: 0,
            objects: t0.entries(old),
            camera: old.camera.clone(),
            lights: old.lights.clone(),
            background: old.background,
            fog: old.fog,
        }))
        .unwrap();
        let (msgs, t1) = scene_diff(old, &t0, new, 0);
        for m in &msgs {
            copy.apply(m).unwrap();
        }
        assert_eq!(copy.scene.objects, new.objects);
        assert_eq!(copy.ids, t1.ids);
        assert_eq!(copy.hashes, t1.hashes);
        (copy, msgs, t1)
    }

    #[test]
    fn rebuilding_one_object_sends_only_that_object() {
        let old = scene(vec![spheres(3, 0.0), spheres(4, 10.0), spheres(5, 20.0)]);
        let new = scene(vec![spheres(3, 0.0), spheres(9, 10.0), spheres(5, 20.0)]);
        let (_, msgs, t) = client_after(&old, &new);
        assert_eq!(msgs.len(), 1, "{msgs:?}");
        assert!(matches!(&msgs[0], Message::Object(e) if e.id == 1));
        assert_eq!(t.ids, vec![0, 1, 2]);
    }

    #[test]
    fn an_object_moved_by_another_ones_removal_is_not_resent() {
        // The first representation emptied out: the others slide down a place.
        let old = scene(vec![spheres(3, 0.0), spheres(4, 10.0), spheres(5, 20.0)]);
        let new = scene(vec![spheres(4, 10.0), spheres(5, 20.0)]);
        let (_, msgs, t) = client_after(&old, &new);
        assert_eq!(msgs, vec![Message::Remove { id: 0 }]);
        assert_eq!(t.ids, vec![1, 2]);
        // A new object gets a fresh id, and a swap is an Order, never a resend.
        let newer = scene(vec![spheres(5, 20.0), spheres(4, 10.0), spheres(2, 40.0)]);
        let (_, msgs, t2) = client_after(&new, &newer);
        let t_new = Tracked::new(&new);
        assert_eq!(msgs.len(), 2, "{msgs:?}");
        assert!(matches!(&msgs[0], Message::Object(e) if e.id == t_new.next_id));
        assert!(matches!(&msgs[1], Message::Order(ids) if ids == &t2.ids));
    }

    #[test]
    fn restyles_and_frames_keep_ids_and_send_no_geometry() {
        let old = scene(vec![spheres(3, 0.0), spheres(4, 10.0)]);
        let mut new = old.clone();
        new.objects[0].style.alpha = 0.5;
        new.objects[1] = spheres(4, 11.0);
        let (_, msgs, t) = client_after(&old, &new);
        assert_eq!(t.ids, vec![0, 1]);
        assert_eq!(msgs.len(), 2, "{msgs:?}");
        assert!(matches!(&msgs[0], Message::Style { id: 0, .. }));
        assert!(matches!(&msgs[1], Message::Positions { id: 1, .. }));
    }
}
