//! Splitting a large image into tiles no bigger than the device (or a chosen size) allows.

use crate::camera::Rect;

/// The tiles covering a `width × height` image, row by row, each at most `tile × tile`.
pub fn plan(width: u32, height: u32, tile: u32) -> Vec<Rect> {
    let tile = tile.max(1);
    let mut out = Vec::new();
    let mut y = 0;
    while y < height {
        let h = tile.min(height - y);
        let mut x = 0;
        while x < width {
            let w = tile.min(width - x);
            out.push(Rect {
                x,
                y,
                width: w,
                height: h,
            });
            x += w;
        }
        y += h;
    }
    out
}

/// Copies a tightly packed RGBA8 tile into the full image buffer.
pub fn blit(dst: &mut [u8], dst_width: u32, tile: Rect, src: &[u8]) {
    let row = tile.width as usize * 4;
    for r in 0..tile.height as usize {
        let d = ((tile.y as usize + r) * dst_width as usize + tile.x as usize) * 4;
        dst[d..d + row].copy_from_slice(&src[r * row..(r + 1) * row]);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn plan_covers_exactly() {
        let t = plan(200, 150, 64);
        assert_eq!(t.len(), 4 * 3);
        let area: u32 = t.iter().map(|r| r.width * r.height).sum();
        assert_eq!(area, 200 * 150);
        assert_eq!(
            t.last().unwrap(),
            &Rect {
                x: 192,
                y: 128,
                width: 8,
                height: 22
            }
        );
    }
}
