//! Scene pieces on the wire: render objects (geometry, style, flags, instances), camera, lights.

use crate::error::{ProtocolError, Result};
use crate::quant::{
    read_ids, read_normals, read_reals, read_vecs, write_ids, write_normals, write_reals,
    write_vecs, Quantization,
};
use crate::wire::{Reader, Writer};
use ferromol_data::scene::{
    Backfaces, Camera, ColorSource, CylinderCaps, DirectionalLight, Fog, Label, Lights, Mat4,
    Material, ObjectFlags, Primitive, Projection, RenderObject, Style, TextSize, Xray,
};

const SPHERES: u8 = 1;
const CYLINDERS: u8 = 2;
const MESH: u8 = 3;
const POINTS: u8 = 4;
const LINES: u8 = 5;
const TEXT: u8 = 6;

fn write_groups(w: &mut Writer, groups: Option<&[u32]>) {
    match groups {
        None => w.u8(0),
        Some(g) => {
            w.u8(1);
            write_ids(w, g);
        }
    }
}

fn read_groups(r: &mut Reader) -> Result<Option<Vec<u32>>> {
    let at = r.pos();
    match r.u8("groups tag")? {
        0 => Ok(None),
        1 => Ok(Some(read_ids(r, "groups")?)),
        t => Err(ProtocolError::invalid(
            at,
            format!("unknown groups tag {t}"),
        )),
    }
}

/// Writes a primitive with positions quantized by `q`.
pub fn write_primitive(w: &mut Writer, p: &Primitive, q: Quantization) {
    match p {
        Primitive::Spheres {
            centers,
            radii,
            groups,
        } => {
            w.u8(SPHERES);
            write_vecs(w, centers, q);
            write_reals(w, radii, q);
            write_groups(w, groups.as_deref());
        }
        Primitive::Cylinders {
            starts,
            ends,
            radii,
            caps,
            groups,
        } => {
            w.u8(CYLINDERS);
            write_vecs(w, starts, q);
            write_vecs(w, ends, q);
            write_reals(w, radii, q);
            w.u8(match caps {
                CylinderCaps::None => 0,
                CylinderCaps::Flat => 1,
                CylinderCaps::Round => 2,
            });
            let flat: Option<Vec<u32>> = groups
                .as_ref()
                .map(|g| g.iter().flatten().copied().collect());
            write_groups(w, flat.as_deref());
        }
        Primitive::Mesh {
            positions,
            normals,
            indices,
            groups,
        } => {
            w.u8(MESH);
            write_vecs(w, positions, q);
            match normals {
                None => w.u8(0),
                Some(n) => {
                    w.u8(1);
                    write_normals(w, n, q);
                }
            }
            write_ids(w, indices);
            write_groups(w, groups.as_deref());
        }
        Primitive::Points {
            positions,
            size_px,
            groups,
        } => {
            w.u8(POINTS);
            write_vecs(w, positions, q);
            w.f32(*size_px);
            write_groups(w, groups.as_deref());
        }
        Primitive::Lines {
            starts,
            ends,
            width_px,
            groups,
        } => {
            w.u8(LINES);
            write_vecs(w, starts, q);
            write_vecs(w, ends, q);
            w.f32(*width_px);
            write_groups(w, groups.as_deref());
        }
        Primitive::Text {
            labels,
            size,
            offset,
            background,
            padding,
            groups,
        } => {
            w.u8(TEXT);
            let anchors: Vec<[f32; 3]> = labels.iter().map(|l| l.position).collect();
            write_vecs(w, &anchors, q);
            labels.iter().for_each(|l| w.str(&l.text));
            match size {
                TextSize::World(v) => {
                    w.u8(0);
                    w.f32(*v);
                }
                TextSize::Pixels(v) => {
                    w.u8(1);
                    w.f32(*v);
                }
            }
            w.vec3(*offset);
            match background {
                None => w.u8(0),
                Some(c) => {
                    w.u8(1);
                    w.vec4(*c);
                }
            }
            w.f32(*padding);
            write_groups(w, groups.as_deref());
        }
    }
}

/// Reads a primitive written by [`write_primitive`] and validates its array lengths.
pub fn read_primitive(r: &mut Reader) -> Result<Primitive> {
    let at = r.pos();
    let p = match r.u8("primitive kind")? {
        SPHERES => Primitive::Spheres {
            centers: read_vecs(r, "sphere centres")?,
            radii: read_reals(r, "sphere radii")?,
            groups: read_groups(r)?,
        },
        CYLINDERS => {
            let starts = read_vecs(r, "cylinder starts")?;
            let ends = read_vecs(r, "cylinder ends")?;
            let radii = read_reals(r, "cylinder radii")?;
            let cat = r.pos();
            let caps = match r.u8("cylinder caps")? {
                0 => CylinderCaps::None,
                1 => CylinderCaps::Flat,
                2 => CylinderCaps::Round,
                c => return Err(ProtocolError::invalid(cat, format!("unknown caps {c}"))),
            };
            let gat = r.pos();
            let groups = match read_groups(r)? {
                None => None,
                Some(g) if g.len() % 2 == 0 => Some(g.chunks(2).map(|c| [c[0], c[1]]).collect()),
                Some(g) => {
                    return Err(ProtocolError::invalid(
                        gat,
                        format!("cylinder groups hold {} ids, not pairs", g.len()),
                    ))
                }
            };
            Primitive::Cylinders {
                starts,
                ends,
                radii,
                caps,
                groups,
            }
        }
        MESH => {
            let positions = read_vecs(r, "mesh positions")?;
            let nat = r.pos();
            let normals = match r.u8("normals tag")? {
                0 => None,
                1 => Some(read_normals(r, "mesh normals")?),
                t => {
                    return Err(ProtocolError::invalid(
                        nat,
                        format!("unknown normals tag {t}"),
                    ))
                }
            };
            Primitive::Mesh {
                positions,
                normals,
                indices: read_ids(r, "mesh indices")?,
                groups: read_groups(r)?,
            }
        }
        POINTS => Primitive::Points {
            positions: read_vecs(r, "point positions")?,
            size_px: r.f32("point size")?,
            groups: read_groups(r)?,
        },
        LINES => Primitive::Lines {
            starts: read_vecs(r, "line starts")?,
            ends: read_vecs(r, "line ends")?,
            width_px: r.f32("line width")?,
            groups: read_groups(r)?,
        },
        TEXT => read_text(r)?,
        k => {
            return Err(ProtocolError::invalid(
                at,
                format!("unknown primitive kind {k}"),
            ))
        }
    };
    p.validate().map_err(|m| ProtocolError::invalid(at, m))?;
    Ok(p)
}

fn read_text(r: &mut Reader) -> Result<Primitive> {
    let anchors: Vec<[f32; 3]> = read_vecs(r, "label anchors")?;
    let labels = anchors
        .into_iter()
        .map(|position| {
            Ok(Label {
                position,
                text: r.str("label text")?,
            })
        })
        .collect::<Result<Vec<_>>>()?;
    let sat = r.pos();
    let size = match r.u8("text size unit")? {
        0 => TextSize::World(r.f32("text size")?),
        1 => TextSize::Pixels(r.f32("text size")?),
        u => {
            return Err(ProtocolError::invalid(
                sat,
                format!("unknown text unit {u}"),
            ))
        }
    };
    let offset = r.vec3("label offset")?;
    let bat = r.pos();
    let background = match r.u8("label background tag")? {
        0 => None,
        1 => Some(r.vec4("label background")?),
        t => {
            return Err(ProtocolError::invalid(
                bat,
                format!("unknown background tag {t}"),
            ))
        }
    };
    Ok(Primitive::Text {
        labels,
        size,
        offset,
        background,
        padding: r.f32("label padding")?,
        groups: read_groups(r)?,
    })
}

fn rgba8(c: [f32; 4]) -> [u8; 4] {
    c.map(|x| (x.clamp(0.0, 1.0) * 255.0).round() as u8)
}

fn write_colors8(w: &mut Writer, colors: &[[f32; 4]]) {
    w.len(colors.len());
    colors.iter().for_each(|&c| w.bytes(&rgba8(c)));
}

fn read_colors8(r: &mut Reader) -> Result<Vec<[f32; 4]>> {
    let n = r.count(4, "colours")?;
    let b = r.take(4 * n, "colours")?;
    Ok(b.chunks(4)
        .map(|c| [0, 1, 2, 3].map(|k| c[k] as f32 / 255.0))
        .collect())
}

/// Writes a style; all but a uniform colour go as RGBA8.
pub fn write_style(w: &mut Writer, s: &Style) {
    match &s.color {
        ColorSource::Uniform(c) => {
            w.u8(0);
            w.vec4(*c);
        }
        ColorSource::PerGroup(c) => {
            w.u8(1);
            write_colors8(w, c);
        }
        ColorSource::PerInstance(c) => {
            w.u8(2);
            write_colors8(w, c);
        }
        ColorSource::PerInstanceGroup { groups, colors } => {
            w.u8(3);
            w.u32(*groups);
            write_colors8(w, colors);
        }
    }
    w.f32(s.size_factor);
    w.f32(s.alpha);
    w.f32(s.emissive);
    let m = &s.material;
    [m.ambient, m.diffuse, m.specular, m.metalness, m.roughness]
        .iter()
        .for_each(|&x| w.f32(x));
}

/// Reads a style written by [`write_style`].
pub fn read_style(r: &mut Reader) -> Result<Style> {
    let at = r.pos();
    let color = match r.u8("colour tag")? {
        0 => ColorSource::Uniform(r.vec4("uniform colour")?),
        1 => ColorSource::PerGroup(read_colors8(r)?),
        2 => ColorSource::PerInstance(read_colors8(r)?),
        3 => {
            let groups = r.u32("colours per instance")?;
            let colors = read_colors8(r)?;
            if groups == 0 || colors.len() % groups as usize != 0 {
                return Err(ProtocolError::invalid(
                    at,
                    format!(
                        "{} per-instance-group colours are not whole instances of {groups}",
                        colors.len()
                    ),
                ));
            }
            ColorSource::PerInstanceGroup { groups, colors }
        }
        t => {
            return Err(ProtocolError::invalid(
                at,
                format!("unknown colour tag {t}"),
            ))
        }
    };
    Ok(Style {
        color,
        size_factor: r.f32("size factor")?,
        alpha: r.f32("alpha")?,
        emissive: r.f32("emissive")?,
        material: Material {
            ambient: r.f32("material")?,
            diffuse: r.f32("material")?,
            specular: r.f32("material")?,
            metalness: r.f32("material")?,
            roughness: r.f32("material")?,
        },
    })
}

/// Writes object flags: a bit field, then the back-face and x-ray modes.
pub fn write_flags(w: &mut Writer, f: &ObjectFlags) {
    let bits = [
        f.visible,
        f.pickable,
        f.double_sided,
        f.flat_shaded,
        f.unlit,
    ]
    .iter()
    .enumerate()
    .fold(0u8, |acc, (i, &b)| acc | (b as u8) << i);
    w.u8(bits);
    w.u8(match f.backfaces {
        Backfaces::Off => 0,
        Backfaces::On => 1,
        Backfaces::Opaque => 2,
    });
    w.u8(match f.xray {
        Xray::Off => 0,
        Xray::On => 1,
        Xray::Inverted => 2,
    });
}

/// Reads flags written by [`write_flags`].
pub fn read_flags(r: &mut Reader) -> Result<ObjectFlags> {
    let at = r.pos();
    let b = r.u8("flags")?;
    if b >> 5 != 0 {
        return Err(ProtocolError::invalid(
            at,
            format!("unknown flag bits {b:#x}"),
        ));
    }
    let bit = |i: u32| b & (1 << i) != 0;
    let bat = r.pos();
    let backfaces = match r.u8("backfaces")? {
        0 => Backfaces::Off,
        1 => Backfaces::On,
        2 => Backfaces::Opaque,
        m => {
            return Err(ProtocolError::invalid(
                bat,
                format!("unknown backface mode {m}"),
            ))
        }
    };
    let xat = r.pos();
    let xray = match r.u8("xray")? {
        0 => Xray::Off,
        1 => Xray::On,
        2 => Xray::Inverted,
        m => {
            return Err(ProtocolError::invalid(
                xat,
                format!("unknown x-ray mode {m}"),
            ))
        }
    };
    Ok(ObjectFlags {
        visible: bit(0),
        pickable: bit(1),
        double_sided: bit(2),
        flat_shaded: bit(3),
        unlit: bit(4),
        backfaces,
        xray,
    })
}

fn write_mat4(w: &mut Writer, m: &Mat4) {
    m.iter().flatten().for_each(|&x| w.f32(x));
}

fn read_mat4(r: &mut Reader) -> Result<Mat4> {
    let mut m = [[0.0; 4]; 4];
    for x in m.iter_mut().flatten() {
        *x = r.f32("instance transform")?;
    }
    Ok(m)
}

/// Writes a whole render object.
pub fn write_object(w: &mut Writer, o: &RenderObject, q: Quantization) {
    write_primitive(w, &o.primitive, q);
    w.len(o.instances.len());
    o.instances.iter().for_each(|m| write_mat4(w, m));
    write_style(w, &o.style);
    write_flags(w, &o.flags);
}

/// Reads a render object written by [`write_object`].
pub fn read_object(r: &mut Reader) -> Result<RenderObject> {
    let primitive = read_primitive(r)?;
    let n = r.count(64, "instances")?;
    let instances = (0..n).map(|_| read_mat4(r)).collect::<Result<_>>()?;
    Ok(RenderObject {
        primitive,
        instances,
        style: read_style(r)?,
        flags: read_flags(r)?,
    })
}

/// Writes a camera.
pub fn write_camera(w: &mut Writer, c: &Camera) {
    w.vec3(c.position);
    w.vec3(c.target);
    w.vec3(c.up);
    w.f32(c.fov_y_deg);
    w.u8(match c.projection {
        Projection::Perspective => 0,
        Projection::Orthographic => 1,
    });
    w.f32(c.near);
    w.f32(c.far);
}

/// Reads a camera written by [`write_camera`], refusing degenerate ones.
pub fn read_camera(r: &mut Reader) -> Result<Camera> {
    let at = r.pos();
    let position = r.vec3("camera position")?;
    let target = r.vec3("camera target")?;
    let up = r.vec3("camera up")?;
    let fov_y_deg = r.f32("camera fov")?;
    let pat = r.pos();
    let projection = match r.u8("projection")? {
        0 => Projection::Perspective,
        1 => Projection::Orthographic,
        p => {
            return Err(ProtocolError::invalid(
                pat,
                format!("unknown projection {p}"),
            ))
        }
    };
    let (near, far) = (r.f32("camera near")?, r.f32("camera far")?);
    if !(near > 0.0 && far > near && fov_y_deg > 0.0 && fov_y_deg < 180.0) {
        return Err(ProtocolError::invalid(
            at,
            format!("degenerate camera: near {near}, far {far}, fov {fov_y_deg}"),
        ));
    }
    Ok(Camera {
        position,
        target,
        up,
        fov_y_deg,
        projection,
        near,
        far,
    })
}

/// Writes lights.
pub fn write_lights(w: &mut Writer, l: &Lights) {
    w.f32(l.ambient);
    w.len(l.directional.len());
    for d in &l.directional {
        w.vec3(d.direction);
        w.vec3(d.color);
        w.f32(d.intensity);
    }
}

/// Reads lights written by [`write_lights`].
pub fn read_lights(r: &mut Reader) -> Result<Lights> {
    let ambient = r.f32("ambient")?;
    let n = r.count(28, "lights")?;
    let directional = (0..n)
        .map(|_| {
            Ok(DirectionalLight {
                direction: r.vec3("light direction")?,
                color: r.vec3("light colour")?,
                intensity: r.f32("light intensity")?,
            })
        })
        .collect::<Result<_>>()?;
    Ok(Lights {
        ambient,
        directional,
    })
}

/// Writes optional fog.
pub fn write_fog(w: &mut Writer, f: &Option<Fog>) {
    match f {
        None => w.u8(0),
        Some(f) => {
            w.u8(if f.color.is_some() { 2 } else { 1 });
            w.f32(f.start);
            w.f32(f.end);
            if let Some(c) = f.color {
                w.vec3(c);
            }
        }
    }
}

/// Reads fog written by [`write_fog`].
pub fn read_fog(r: &mut Reader) -> Result<Option<Fog>> {
    let at = r.pos();
    let tag = r.u8("fog tag")?;
    if tag == 0 {
        return Ok(None);
    }
    if tag > 2 {
        return Err(ProtocolError::invalid(at, format!("unknown fog tag {tag}")));
    }
    let (start, end) = (r.f32("fog start")?, r.f32("fog end")?);
    let color = if tag == 2 {
        Some(r.vec3("fog colour")?)
    } else {
        None
    };
    Ok(Some(Fog { start, end, color }))
}
