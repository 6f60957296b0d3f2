//! Particle lists as spheres: one render object per list, radii and colours as stored.

use ferromol_data::scene::{ColorSource, Primitive, RenderObject, Style};
use ferromol_data::{Colours, ParticleFrame, Radii};

/// Maps a 0..1 value to a perceptually ordered, colour-blind-safe ramp (viridis' end points
/// and three stops between), for intensity-coloured particles.
fn ramp(t: f32) -> [f32; 4] {
    const STOPS: [[f32; 3]; 5] = [
        [0.267, 0.005, 0.329],
        [0.229, 0.322, 0.546],
        [0.128, 0.567, 0.551],
        [0.369, 0.789, 0.383],
        [0.993, 0.906, 0.144],
    ];
    let t = if t.is_finite() {
        t.clamp(0.0, 1.0)
    } else {
        0.0
    } * 4.0;
    let i = (t.floor() as usize).min(3);
    let f = t - i as f32;
    let (a, b) = (STOPS[i], STOPS[i + 1]);
    [
        a[0] + (b[0] - a[0]) * f,
        a[1] + (b[1] - a[1]) * f,
        a[2] + (b[2] - a[2]) * f,
        1.0,
    ]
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
