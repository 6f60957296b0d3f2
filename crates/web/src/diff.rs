//! What changed between two scenes, as the fewest protocol messages that bring a client up
//! to date: restyles send no geometry, trajectory frames send positions only.

use ferromol_data::scene::{Primitive, RenderObject, Scene};
use ferromol_protocol::Message;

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

/// Applies a message to a client-side scene copy (what the browser does), so tests can check
/// that diffs reproduce the server's scene.
pub fn apply(scene: &mut Scene, msg: &Message) -> Result<(), String> {
    match msg {
        Message::Scene(s) => {
            scene.objects = s.objects.iter().map(|(_, o)| o.clone()).collect();
            scene.camera = s.camera.clone();
            scene.lights = s.lights.clone();
            scene.background = s.background;
            scene.fog = s.fog;
        }
        Message::Object { id, object } => {
            let i = *id as usize;
            if i < scene.objects.len() {
                scene.objects[i] = object.clone();
            } else if i == scene.objects.len() {
                scene.objects.push(object.clone());
            } else {
                return Err(format!("object {id} skips ids"));
            }
        }
        Message::Style { id, style, flags } => {
            let o = scene
                .objects
                .get_mut(*id as usize)
                .ok_or(format!("no object {id}"))?;
            o.style = style.clone();
            o.flags = *flags;
        }
        Message::Positions { id, positions, .. } => {
            let o = scene
                .objects
                .get_mut(*id as usize)
                .ok_or(format!("no object {id}"))?;
            set_positions(&mut o.primitive, positions)?;
        }
        Message::Remove { id } => {
            scene.objects.truncate(*id as usize);
        }
        Message::Camera(c) => scene.camera = c.clone(),
        Message::Environment {
            lights,
            background,
            fog,
        } => {
            scene.lights = lights.clone();
            scene.background = *background;
            scene.fog = *fog;
        }
        _ => {}
    }
    Ok(())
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
