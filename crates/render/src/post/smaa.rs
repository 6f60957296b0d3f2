//! SMAA (subpixel morphological antialiasing, the orthogonal-pattern core of Jimenez et al.
//! 2012, written afresh): luma edge detection with local contrast adaptation, blending
//! weights from a search along each edge and a precomputed area table, then neighbourhood
//! blending. The area table is generated here at start-up; the edge search reads texels
//! one by one, so no search texture is needed.

/// Longest edge run (pixels each way from a pixel) the search follows.
pub const MAX_SEARCH: u32 = 32;
/// Pixels around a tile SMAA reads: the search, the crossing-edge probes and blending.
pub const GUARD_PX: u32 = MAX_SEARCH + 3;
/// Default luma contrast that makes an edge (SMAA's "high" preset).
pub const THRESHOLD: f32 = 0.1;

/// Kind of crossing edge at one end of a run: none, towards the neighbour across the edge
/// ("up" for a top edge), or towards the pixel's own side ("down").
const CROSSINGS: [f32; 3] = [0.0, 0.5, -0.5];

/// Side of the area table: 3 crossing kinds × (0..=MAX_SEARCH) distances, each way.
pub const AREA_SIZE: u32 = 3 * (MAX_SEARCH + 1);

/// Height of the reconstructed silhouette above the edge at `x` for a run covering
/// `[-dl, dr + 1]` with crossing heights `hl`, `hr` at its ends (MLAA's L, Z and U shapes:
/// a line from a crossing's midpoint to the far end, or to the middle when both ends cross).
fn silhouette(x: f32, dl: f32, dr: f32, hl: f32, hr: f32) -> f32 {
    let (xl, xr) = (-dl, dr + 1.0);
    let lerp = |x0: f32, y0: f32, x1: f32, y1: f32| y0 + (y1 - y0) * (x - x0) / (x1 - x0);
    match (hl != 0.0, hr != 0.0) {
        (false, false) => 0.0,
        (true, false) => lerp(xl, hl, xr, 0.0),
        (false, true) => lerp(xl, 0.0, xr, hr),
        (true, true) => {
            let m = 0.5 * (xl + xr);
            if x < m {
                lerp(xl, hl, m, 0.0)
            } else {
                lerp(m, 0.0, xr, hr)
            }
        }
    }
}

/// Coverage of the pixel `[0, 1]` by the other side (`.0`) and of its neighbour across the
/// edge by this side (`.1`) for one run configuration.
pub fn area(dl: u32, dr: u32, left: usize, right: usize) -> (f32, f32) {
    const N: usize = 64;
    let (hl, hr) = (CROSSINGS[left], CROSSINGS[right]);
    let (mut own, mut other) = (0.0, 0.0);
    for i in 0..N {
        let x = (i as f32 + 0.5) / N as f32;
        let y = silhouette(x, dl as f32, dr as f32, hl, hr);
        own += (-y).max(0.0);
        other += y.max(0.0);
    }
    (own / N as f32, other / N as f32)
}

/// The area table as RGBA8 texels (`AREA_SIZE²`, rows = right crossing × right distance,
/// columns = left crossing × left distance; red = own coverage, green = neighbour's).
pub fn area_texture() -> Vec<u8> {
    let n = MAX_SEARCH + 1;
    let mut out = vec![0u8; (AREA_SIZE * AREA_SIZE * 4) as usize];
    for cl in 0..3 {
        for cr in 0..3 {
            for dl in 0..n {
                for dr in 0..n {
                    let (a, b) = area(dl, dr, cl, cr);
                    let (x, y) = (cl as u32 * n + dl, cr as u32 * n + dr);
                    let i = ((y * AREA_SIZE + x) * 4) as usize;
                    out[i] = (a * 255.0).round() as u8;
                    out[i + 1] = (b * 255.0).round() as u8;
                    out[i + 3] = 255;
                }
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn areas_follow_the_shapes() {
        // No crossing: nothing to blend.
        assert_eq!(area(3, 4, 0, 0), (0.0, 0.0));
        // A lone step (left end rises): the pixel at the crossing lends its neighbour the
        // most, falling off along the run; its own side is never covered.
        let (own, other) = area(0, 3, 1, 0);
        assert!(own == 0.0 && (other - 0.4375).abs() < 1e-3, "{other}");
        assert!(area(2, 1, 1, 0).1 < other);
        // A Z through a run of 2: the line crosses the edge at the run's middle.
        let (l, r) = (area(0, 1, 1, 2), area(1, 0, 1, 2));
        assert!(l.0 == 0.0 && l.1 > 0.0 && r.1 == 0.0 && (r.0 - l.1).abs() < 1e-6);
        // Mirror symmetry: swapping the ends and distances mirrors the areas.
        assert_eq!(area(5, 2, 2, 0), area(2, 5, 0, 2));
        let t = area_texture();
        assert_eq!(t.len(), (AREA_SIZE * AREA_SIZE * 4) as usize);
        assert!(t.chunks(4).all(|p| p[0] <= 128 && p[1] <= 128));
    }
}
