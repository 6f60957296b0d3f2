//! RGBA colours and their string forms.

/// An RGBA colour, components in 0..=1.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Color(pub [f32; 4]);

const NAMED: &[(&str, [u8; 3])] = &[
    ("black", [0, 0, 0]),
    ("white", [255, 255, 255]),
    ("red", [255, 0, 0]),
    ("green", [0, 128, 0]),
    ("lime", [0, 255, 0]),
    ("blue", [0, 0, 255]),
    ("yellow", [255, 255, 0]),
    ("cyan", [0, 255, 255]),
    ("magenta", [255, 0, 255]),
    ("orange", [255, 165, 0]),
    ("purple", [128, 0, 128]),
    ("grey", [128, 128, 128]),
    ("gray", [128, 128, 128]),
    ("lightgrey", [211, 211, 211]),
    ("lightgray", [211, 211, 211]),
    ("darkgrey", [169, 169, 169]),
    ("darkgray", [169, 169, 169]),
    ("brown", [165, 42, 42]),
    ("pink", [255, 192, 203]),
    ("navy", [0, 0, 128]),
    ("teal", [0, 128, 128]),
    ("olive", [128, 128, 0]),
    ("maroon", [128, 0, 0]),
    ("silver", [192, 192, 192]),
];

impl Color {
    /// A colour from 8-bit components.
    pub fn from_rgba8(c: [u8; 4]) -> Self {
        Color(c.map(|v| v as f32 / 255.0))
    }

    /// The colour as 8-bit components, rounded.
    pub fn to_rgba8(self) -> [u8; 4] {
        self.0.map(|v| (v.clamp(0.0, 1.0) * 255.0).round() as u8)
    }

    /// Parses `#RRGGBBAA`, `#RRGGBB`, `#RGB`, `r;g;b[;a]` with components in 0..=1, or a name.
    pub fn parse(text: &str) -> Option<Color> {
        let t = text.trim();
        if let Some(hex) = t.strip_prefix('#') {
            let digits: Option<Vec<u8>> = hex
                .chars()
                .map(|c| c.to_digit(16).map(|d| d as u8))
                .collect();
            let d = digits?;
            let rgba = match d.len() {
                3 => [d[0] * 17, d[1] * 17, d[2] * 17, 255],
                6 => [d[0] << 4 | d[1], d[2] << 4 | d[3], d[4] << 4 | d[5], 255],
                8 => [
                    d[0] << 4 | d[1],
                    d[2] << 4 | d[3],
                    d[4] << 4 | d[5],
                    d[6] << 4 | d[7],
                ],
                _ => return None,
            };
            return Some(Color::from_rgba8(rgba));
        }
        if t.contains(';') {
            let parts: Option<Vec<f32>> =
                t.split(';').map(|p| p.trim().parse::<f32>().ok()).collect();
            let p = parts?;
            if !(p.len() == 3 || p.len() == 4) || p.iter().any(|v| !(0.0..=1.0).contains(v)) {
                return None;
            }
            return Some(Color([p[0], p[1], p[2], p.get(3).copied().unwrap_or(1.0)]));
        }
        NAMED
            .iter()
            .find(|(n, _)| n.eq_ignore_ascii_case(t))
            .map(|(_, c)| Color::from_rgba8([c[0], c[1], c[2], 255]))
    }

    /// The canonical string form `#RRGGBBAA`.
    pub fn to_hex(self) -> String {
        let [r, g, b, a] = self.to_rgba8();
        format!("#{r:02x}{g:02x}{b:02x}{a:02x}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn forms() {
        assert_eq!(
            Color::parse("#ff000080").unwrap().to_rgba8(),
            [255, 0, 0, 128]
        );
        assert_eq!(
            Color::parse("#00FF00").unwrap().to_rgba8(),
            [0, 255, 0, 255]
        );
        assert_eq!(Color::parse("#fff").unwrap().to_rgba8(), [255; 4]);
        assert_eq!(Color::parse("0;0;1").unwrap().to_rgba8(), [0, 0, 255, 255]);
        assert_eq!(Color::parse("Orange").unwrap().to_hex(), "#ffa500ff");
        assert!(Color::parse("#12345").is_none());
        assert!(Color::parse("2;0;0").is_none());
        assert!(Color::parse("nocolour").is_none());
        let c = Color::parse("#12345678").unwrap();
        assert_eq!(Color::parse(&c.to_hex()), Some(c));
    }
}
