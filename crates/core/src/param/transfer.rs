//! Transfer functions: colour and opacity as a function of a scalar, for volumes and colour maps.

use super::Color;
use serde::{Deserialize, Serialize};

/// How colours between control points are found.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum Interpolation {
    /// Linear blend between neighbouring points.
    #[default]
    Linear,
    /// The colour of the nearest point at or below the value.
    Step,
}

/// One control point: a position in 0..=1 of the value range and its RGBA colour.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ControlPoint {
    /// Position in 0..=1 of the range.
    pub x: f32,
    /// Colour at that position, `#RRGGBBAA` in JSON.
    #[serde(with = "color_hex")]
    pub color: Color,
}

/// A transfer function over a value range.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TransferFunction {
    /// Control points sorted by `x`; at least two.
    pub points: Vec<ControlPoint>,
    /// Interpolation between points.
    #[serde(default)]
    pub interpolation: Interpolation,
    /// Data values mapped to x = 0 and x = 1.
    #[serde(default = "unit_range")]
    pub range: [f32; 2],
}

fn unit_range() -> [f32; 2] {
    [0.0, 1.0]
}

impl Default for TransferFunction {
    fn default() -> Self {
        TransferFunction {
            points: vec![
                ControlPoint {
                    x: 0.0,
                    color: Color([0.0, 0.0, 0.0, 0.0]),
                },
                ControlPoint {
                    x: 1.0,
                    color: Color([1.0, 1.0, 1.0, 1.0]),
                },
            ],
            interpolation: Interpolation::Linear,
            range: unit_range(),
        }
    }
}

impl TransferFunction {
    /// Parses the JSON form and checks it (≥ 2 points, x in 0..=1 ascending, finite range).
    pub fn from_json(text: &str) -> Result<Self, String> {
        let tf: TransferFunction = serde_json::from_str(text).map_err(|e| e.to_string())?;
        if tf.points.len() < 2 {
            return Err("a transfer function needs at least two points".into());
        }
        if tf.points.windows(2).any(|w| w[1].x < w[0].x)
            || tf.points.iter().any(|p| !(0.0..=1.0).contains(&p.x))
        {
            return Err("control points must have x in 0..1, ascending".into());
        }
        if !(tf.range[0].is_finite() && tf.range[1].is_finite()) {
            return Err("range must be finite".into());
        }
        Ok(tf)
    }

    /// The canonical JSON form.
    pub fn to_json(&self) -> String {
        serde_json::to_string(self).expect("transfer functions always serialise")
    }

    /// Colour for a data value.
    pub fn sample(&self, value: f32) -> Color {
        let span = self.range[1] - self.range[0];
        let x = if span != 0.0 {
            ((value - self.range[0]) / span).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let i = self.points.partition_point(|p| p.x <= x);
        if i == 0 {
            return self.points[0].color;
        }
        if i >= self.points.len() {
            return self.points[self.points.len() - 1].color;
        }
        let (a, b) = (&self.points[i - 1], &self.points[i]);
        match self.interpolation {
            Interpolation::Step => a.color,
            Interpolation::Linear => {
                let t = if b.x > a.x {
                    (x - a.x) / (b.x - a.x)
                } else {
                    0.0
                };
                let mut c = [0.0; 4];
                for (k, v) in c.iter_mut().enumerate() {
                    *v = a.color.0[k] + (b.color.0[k] - a.color.0[k]) * t;
                }
                Color(c)
            }
        }
    }
}

mod color_hex {
    use super::Color;
    use serde::{Deserialize, Deserializer, Serializer};

    pub fn serialize<S: Serializer>(c: &Color, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(&c.to_hex())
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Color, D::Error> {
        let text = String::deserialize(d)?;
        Color::parse(&text).ok_or_else(|| serde::de::Error::custom(format!("not a colour: {text}")))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn json_round_trip_and_sampling() {
        let tf = TransferFunction::from_json(
            r##"{"points":[{"x":0,"color":"#000000ff"},{"x":1,"color":"#ffffffff"}],"range":[10,20]}"##,
        )
        .unwrap();
        assert_eq!(TransferFunction::from_json(&tf.to_json()).unwrap(), tf);
        let mid = tf.sample(15.0).to_rgba8();
        assert_eq!(mid, [128, 128, 128, 255]);
        assert_eq!(tf.sample(0.0).to_rgba8(), [0, 0, 0, 255]);
        assert!(TransferFunction::from_json(r#"{"points":[]}"#).is_err());
    }
}
