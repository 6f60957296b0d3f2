//! Particle lists as spheres: one render object per list, radii and colours as stored.

use ferromol_data::scene::{ColorSource, Primitive, RenderObject, Style};
use ferromol_data::{Colours, ParticleFrame, Radii};

/// Intensity-coloured particles use the colour-blind-safe viridis ramp.
fn ramp(t: f32) -> [f32; 4] {
    super::palette::viridis(t)
}

/// One sphere object per particle list; `radius_scale` multiplies every radius.
pub fn particle_spheres(frame: &ParticleFrame, radius_scale: f32) -> Vec<RenderObject> {
    frame
        .lists
        .iter()
        .filter(|l| !l.is_empty())
        .map(|l| {
            let radii = match &l.radii {
                Radii::Global(r) => vec![r * radius_scale],
                Radii::PerParticle(v) => v.iter().map(|r| r * radius_scale).collect(),
            };
            let color = match &l.colours {
                Colours::Global(c) => ColorSource::Uniform(c.map(|v| v as f32 / 255.0)),
                Colours::Rgba8(v) => {
                    ColorSource::PerGroup(v.iter().map(|c| c.map(|x| x as f32 / 255.0)).collect())
                }
                Colours::Rgba16(v) => {
                    ColorSource::PerGroup(v.iter().map(|c| c.map(|x| x as f32 / 65535.0)).collect())
                }
                Colours::RgbaF32(v) => ColorSource::PerGroup(v.clone()),
                Colours::Intensity { values, range } => {
                    let span = range.1 - range.0;
                    ColorSource::PerGroup(
                        values
                            .iter()
                            .map(|v| {
                                ramp(if span != 0.0 {
                                    (v - range.0) / span
                                } else {
                                    0.5
                                })
                            })
                            .collect(),
                    )
                }
            };
            RenderObject::new(Primitive::Spheres {
                centers: l.positions.clone(),
                radii,
                groups: None,
            })
            .with_style(Style {
                color,
                ..Style::default()
            })
        })
        .collect()
}
