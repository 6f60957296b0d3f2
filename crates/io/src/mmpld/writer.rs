//! MMPLD writing in any vertex × colour layout and version 1.0–1.3.

use super::{Aabb, ColourType, ListLayout, VertexType};
use crate::{IoError, Result};
use ferromol_data::{Colours, ParticleFrame, ParticleList, Radii};

/// Picks a natural file layout for a list: f32 positions (with radius when per-particle) and
/// the colour storage the list already has.
pub fn natural_layout(list: &ParticleList) -> ListLayout {
    let vertex = match list.radii {
        Radii::PerParticle(_) => VertexType::FloatXyzr,
        Radii::Global(_) => VertexType::FloatXyz,
    };
    let colour = match list.colours {
        Colours::Global(_) => ColourType::None,
        Colours::Rgba8(_) => ColourType::Rgba8,
        Colours::Rgba16(_) => ColourType::Rgba16,
        Colours::RgbaF32(_) => ColourType::RgbaF32,
        Colours::Intensity { .. } => ColourType::Intensity,
    };
    ListLayout { vertex, colour }
}

fn colour_f32(c: &Colours, i: usize) -> [f32; 4] {
    let white = [1.0; 4];
    match c {
        Colours::Global(g) => g.map(|x| f32::from(x) / 255.0),
        Colours::Rgba8(v) => v.get(i).map_or(white, |c| c.map(|x| f32::from(x) / 255.0)),
        Colours::Rgba16(v) => v
            .get(i)
            .map_or(white, |c| c.map(|x| f32::from(x) / 65535.0)),
        Colours::RgbaF32(v) => v.get(i).copied().unwrap_or(white),
        Colours::Intensity { values, .. } => [values.get(i).copied().unwrap_or(0.0); 4],
    }
}

/// Number of per-particle entries a list's radii and colours carry (None when global).
fn per_particle_lengths(l: &ParticleList) -> [Option<usize>; 2] {
    let r = match &l.radii {
        Radii::PerParticle(v) => Some(v.len()),
        Radii::Global(_) => None,
    };
    let c = match &l.colours {
        Colours::Global(_) => None,
        Colours::Rgba8(v) => Some(v.len()),
        Colours::Rgba16(v) => Some(v.len()),
        Colours::RgbaF32(v) => Some(v.len()),
        Colours::Intensity { values, .. } => Some(values.len()),
    };
    [r, c]
}

fn global_radius(r: &Radii) -> f32 {
    match r {
        Radii::Global(r) => *r,
        Radii::PerParticle(v) => v.first().copied().unwrap_or(0.5),
    }
}

fn bounds(lists: &[ParticleList]) -> (Aabb, Aabb) {
    let mut lo = [f32::INFINITY; 3];
    let mut hi = [f32::NEG_INFINITY; 3];
    let mut rmax = 0f32;
    for l in lists {
        for (i, p) in l.positions.iter().enumerate() {
            for k in 0..3 {
                lo[k] = lo[k].min(p[k]);
                hi[k] = hi[k].max(p[k]);
            }
            let r = match &l.radii {
                Radii::Global(r) => *r,
                Radii::PerParticle(v) => v.get(i).copied().unwrap_or(0.0),
            };
            rmax = rmax.max(r);
        }
    }
    if lo[0] > hi[0] {
        return (([0.0; 3], [0.0; 3]), ([0.0; 3], [0.0; 3]));
    }
    ((lo, hi), (lo.map(|x| x - rmax), hi.map(|x| x + rmax)))
}

/// Writes frames as MMPLD `version` (100–103) with the given layout per list index (lists
/// beyond `layouts` use [`natural_layout`]); colours are converted between storages, but an
/// intensity layout needs intensity data.
pub fn write(frames: &[ParticleFrame], version: u16, layouts: &[ListLayout]) -> Result<Vec<u8>> {
    let werr = |m: String| IoError::whole("<mmpld writer>", m);
    if !(100..=103).contains(&version) {
        return Err(werr(format!("cannot write MMPLD version {version}")));
    }
    let all: Vec<ParticleList> = frames
        .iter()
        .flat_map(|f| f.lists.iter().cloned())
        .collect();
    let (bbox, clip) = bounds(&all);
    let mut out = b"MMPLD\0".to_vec();
    out.extend_from_slice(&version.to_le_bytes());
    out.extend_from_slice(&(frames.len() as u32).to_le_bytes());
    for v in [bbox.0, bbox.1, clip.0, clip.1].iter().flatten() {
        out.extend_from_slice(&v.to_le_bytes());
    }
    let table_at = out.len();
    out.resize(table_at + 8 * (frames.len() + 1), 0);
    let mut offsets = Vec::with_capacity(frames.len() + 1);
    for (fi, f) in frames.iter().enumerate() {
        offsets.push(out.len() as u64);
        if version >= 102 {
            out.extend_from_slice(&f.time.unwrap_or(fi as f32).to_le_bytes());
        }
        out.extend_from_slice(&(f.lists.len() as u32).to_le_bytes());
        for (li, l) in f.lists.iter().enumerate() {
            let lay = layouts
                .get(li)
                .copied()
                .unwrap_or_else(|| natural_layout(l));
            let (v, c) = (lay.vertex, lay.colour);
            if per_particle_lengths(l)
                .iter()
                .flatten()
                .any(|&k| k != l.positions.len())
            {
                return Err(werr(format!("frame {fi} list {li}: per-particle radii or colours do not match the particle count")));
            }
            let intensity = matches!(c, ColourType::Intensity | ColourType::IntensityF64);
            let (values, range) = match &l.colours {
                Colours::Intensity { values, range } => (Some(values), *range),
                _ if intensity => {
                    return Err(werr(format!(
                        "list {li}: intensity layout needs intensity colours"
                    )))
                }
                _ => (None, (0.0, 1.0)),
            };
            out.push(v as u8);
            out.push(c as u8);
            if v.has_global_radius() {
                out.extend_from_slice(&global_radius(&l.radii).to_le_bytes());
            }
            if c == ColourType::None {
                let g = match l.colours {
                    Colours::Global(g) => g,
                    _ => {
                        colour_f32(&l.colours, 0).map(|x| (x.clamp(0.0, 1.0) * 255.0).round() as u8)
                    }
                };
                out.extend_from_slice(&g);
            }
            if intensity {
                out.extend_from_slice(&range.0.to_le_bytes());
                out.extend_from_slice(&range.1.to_le_bytes());
            }
            let n = if v == VertexType::None {
                0
            } else {
                l.positions.len()
            };
            out.extend_from_slice(&(n as u64).to_le_bytes());
            if version >= 103 {
                let (b, _) = l
                    .bbox
                    .map_or_else(|| bounds(std::slice::from_ref(l)), |b| (b, b));
                for x in [b.0, b.1].iter().flatten() {
                    out.extend_from_slice(&x.to_le_bytes());
                }
            }
            for (i, p) in l.positions.iter().enumerate().take(n) {
                match v {
                    VertexType::FloatXyz | VertexType::FloatXyzr => p
                        .iter()
                        .for_each(|x| out.extend_from_slice(&x.to_le_bytes())),
                    VertexType::ShortXyz => p.iter().for_each(|x| {
                        out.extend_from_slice(&(x.clamp(0.0, 65535.0).round() as u16).to_le_bytes())
                    }),
                    VertexType::DoubleXyz => p
                        .iter()
                        .for_each(|x| out.extend_from_slice(&f64::from(*x).to_le_bytes())),
                    VertexType::None => {}
                }
                if v == VertexType::FloatXyzr {
                    out.extend_from_slice(&l.radius(i).to_le_bytes());
                }
                let rgba = colour_f32(&l.colours, i);
                let u8s = || rgba.map(|x| (x.clamp(0.0, 1.0) * 255.0).round() as u8);
                match c {
                    ColourType::None => {}
                    ColourType::Rgb8 => out.extend_from_slice(&u8s()[..3]),
                    ColourType::Rgba8 => out.extend_from_slice(&match &l.colours {
                        Colours::Rgba8(v) => v[i],
                        _ => u8s(),
                    }),
                    ColourType::Intensity => {
                        out.extend_from_slice(&values.map_or(0.0, |v| v[i]).to_le_bytes())
                    }
                    ColourType::IntensityF64 => out
                        .extend_from_slice(&f64::from(values.map_or(0.0, |v| v[i])).to_le_bytes()),
                    ColourType::RgbF32 => rgba[..3]
                        .iter()
                        .for_each(|x| out.extend_from_slice(&x.to_le_bytes())),
                    ColourType::RgbaF32 => rgba
                        .iter()
                        .for_each(|x| out.extend_from_slice(&x.to_le_bytes())),
                    ColourType::Rgba16 => {
                        let q = match &l.colours {
                            Colours::Rgba16(v) => v[i],
                            _ => rgba.map(|x| (x.clamp(0.0, 1.0) * 65535.0).round() as u16),
                        };
                        q.iter()
                            .for_each(|x| out.extend_from_slice(&x.to_le_bytes()));
                    }
                }
            }
            if version == 101 {
                out.extend_from_slice(&0u32.to_le_bytes());
                out.extend_from_slice(&0u64.to_le_bytes());
            }
        }
    }
    offsets.push(out.len() as u64);
    for (k, o) in offsets.iter().enumerate() {
        out[table_at + 8 * k..table_at + 8 * k + 8].copy_from_slice(&o.to_le_bytes());
    }
    Ok(out)
}
