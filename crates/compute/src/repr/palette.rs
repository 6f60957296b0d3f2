//! Colour palettes: a colour-blind-safe qualitative set for categories and perceptually
//! ordered ramps (sequential and diverging) for numbers.

/// A colour-blind-safe qualitative palette (Okabe–Ito, then Paul Tol's muted set) for chains,
/// entities, models and other categories.
pub const CATEGORY_PALETTE: [[u8; 3]; 16] = [
    [0, 114, 178],
    [230, 159, 0],
    [0, 158, 115],
    [204, 121, 167],
    [86, 180, 233],
    [213, 94, 0],
    [240, 228, 66],
    [136, 34, 85],
    [68, 170, 153],
    [153, 153, 51],
    [51, 34, 136],
    [221, 204, 119],
    [17, 119, 51],
    [136, 204, 238],
    [170, 68, 153],
    [204, 102, 119],
];

/// RGBA in `[0, 1]` from 8-bit RGB.
pub fn rgba(c: [u8; 3]) -> [f32; 4] {
    [
        c[0] as f32 / 255.0,
        c[1] as f32 / 255.0,
        c[2] as f32 / 255.0,
        1.0,
    ]
}

/// RGBA in `[0, 1]` from `0xRRGGBB`.
pub fn hex(h: u32) -> [f32; 4] {
    rgba([(h >> 16) as u8, (h >> 8) as u8, h as u8])
}

/// The `i`-th category colour (wrapping past the palette's end).
pub fn category(i: usize) -> [f32; 4] {
    rgba(CATEGORY_PALETTE[i % CATEGORY_PALETTE.len()])
}

/// Piecewise-linear interpolation through evenly spaced stops; `t` outside `[0, 1]` (or not a
/// number) is clamped (NaN maps to the first stop).
fn through(stops: &[[f32; 3]], t: f32) -> [f32; 4] {
    let t = if t.is_finite() {
        t.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let x = t * (stops.len() - 1) as f32;
    let i = (x.floor() as usize).min(stops.len() - 2);
    let f = x - i as f32;
    let (a, b) = (stops[i], stops[i + 1]);
    [
        a[0] + (b[0] - a[0]) * f,
        a[1] + (b[1] - a[1]) * f,
        a[2] + (b[2] - a[2]) * f,
        1.0,
    ]
}

/// Viridis (its end points and three stops between): sequential, perceptually ordered and
/// readable with every common colour-vision deficiency.
pub fn viridis(t: f32) -> [f32; 4] {
    const STOPS: [[f32; 3]; 5] = [
        [0.267, 0.005, 0.329],
        [0.229, 0.322, 0.546],
        [0.128, 0.567, 0.551],
        [0.369, 0.789, 0.383],
        [0.993, 0.906, 0.144],
    ];
    through(&STOPS, t)
}

/// Blue → white → red (ColorBrewer/Tol RdBu, reversed): diverging and colour-blind safe;
/// low values blue, high values red, as Mol*'s B-factor colouring reads.
pub fn blue_white_red(t: f32) -> [f32; 4] {
    const STOPS: [[f32; 3]; 5] = [
        [0.129, 0.400, 0.675],
        [0.573, 0.773, 0.871],
        [0.969, 0.969, 0.969],
        [0.957, 0.647, 0.510],
        [0.698, 0.094, 0.169],
    ];
    through(&STOPS, t)
}

/// Purple → white → orange (ColorBrewer PuOr, reversed): diverging and colour-blind safe;
/// used with hydrophilic low (purple) and hydrophobic high (orange).
pub fn purple_white_orange(t: f32) -> [f32; 4] {
    const STOPS: [[f32; 3]; 5] = [
        [0.329, 0.153, 0.533],
        [0.698, 0.671, 0.824],
        [0.969, 0.969, 0.969],
        [0.992, 0.722, 0.388],
        [0.702, 0.345, 0.024],
    ];
    through(&STOPS, t)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn palette_is_distinct() {
        for (i, a) in CATEGORY_PALETTE.iter().enumerate() {
            for b in &CATEGORY_PALETTE[i + 1..] {
                let d: i32 = (0..3).map(|k| (a[k] as i32 - b[k] as i32).abs()).sum();
                assert!(d > 60, "{a:?} vs {b:?}");
            }
        }
    }

    #[test]
    fn ramps_hit_their_end_points_and_clamp() {
        assert_eq!(viridis(-1.0), viridis(0.0));
        assert_eq!(viridis(2.0), viridis(1.0));
        assert_eq!(viridis(f32::NAN), viridis(0.0));
        let mid = blue_white_red(0.5);
        assert!(mid[..3].iter().all(|&c| c > 0.95), "{mid:?}");
        let (lo, hi) = (blue_white_red(0.0), blue_white_red(1.0));
        assert!(lo[2] > lo[0] && hi[0] > hi[2]);
        let (lo, hi) = (purple_white_orange(0.0), purple_white_orange(1.0));
        assert!(lo[2] > lo[1] && hi[0] > hi[2]);
    }
}
