//! Applying server messages to a client's copy of the scene (what the browser does; the
//! server's tests use it to check that diffs reproduce the scene).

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

/// Applies a server message to a client-side scene copy; messages that carry no scene
/// state (Hello, Params, Reply…) leave it unchanged.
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
