//! Decoding the id pass: which object, instance and group a pixel shows.

/// What is visible at a picked pixel.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PickHit {
    /// Index of the render object in the scene.
    pub object: u32,
    /// Instance index within the object.
    pub instance: u32,
    /// Group id (atom, residue…) of the element hit.
    pub group: u32,
    /// Window depth in `[0, 1]` (0 = near plane).
    pub depth: f32,
}

/// Decodes one `Rgba32Uint` pick texel (object + 1, instance, group, depth bits).
pub fn decode(texel: [u32; 4]) -> Option<PickHit> {
    if texel[0] == 0 {
        return None;
    }
    Some(PickHit {
        object: texel[0] - 1,
        instance: texel[1],
        group: texel[2],
        depth: f32::from_bits(texel[3]),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn background_is_none() {
        assert_eq!(decode([0, 5, 6, 0]), None);
        let h = decode([3, 1, 7, 0.5f32.to_bits()]).unwrap();
        assert_eq!((h.object, h.instance, h.group, h.depth), (2, 1, 7, 0.5));
    }
}
