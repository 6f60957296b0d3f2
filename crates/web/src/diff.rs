//! What changed between two scenes, as the fewest protocol messages that bring a client up
//! to date: restyles send no geometry, trajectory frames send positions only.

use ferromol_data::scene::{Primitive, RenderObject, Scene};
pub use ferromol_protocol::apply::{apply, primary_positions};
use ferromol_protocol::Message;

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

/// Messages turning `old` into `new` for a client that holds `old`.
pub fn scene_diff(old: &Scene, new: &Scene, frame: u32) -> Vec<Message> {
    let mut out = Vec::new();
    for (i, n) in new.objects.iter().enumerate() {
        let id = i as u32;
        match old.objects.get(i) {
            None => out.push(object(id, n)),
            Some(o) => out.extend(object_diff(id, o, n, frame)),
        }
    }
    for id in new.objects.len()..old.objects.len() {
        out.push(Message::Remove { id: id as u32 });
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
    out
}

fn object(id: u32, o: &RenderObject) -> Message {
    Message::Object {
        id,
        object: o.clone(),
    }
}

fn object_diff(id: u32, old: &RenderObject, new: &RenderObject, frame: u32) -> Vec<Message> {
    if old == new {
        return Vec::new();
    }
    if old.instances != new.instances {
        return vec![object(id, new)];
    }
    let mut out = Vec::new();
    if old.primitive != new.primitive {
        if positions_only(&old.primitive, &new.primitive) {
            out.push(Message::Positions {
                id,
                frame,
                positions: primary_positions(&new.primitive),
            });
        } else {
            return vec![object(id, new)];
        }
    }
    if old.style != new.style || old.flags != new.flags {
        out.push(Message::Style {
            id,
            style: new.style.clone(),
            flags: new.flags,
        });
    }
    out
}
