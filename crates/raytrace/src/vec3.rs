//! A small 3-vector with operators, the hot-path arithmetic of the tracer.

use std::ops::{Add, Mul, Neg, Sub};

/// A 3-component `f32` vector (`repr(C)`: `x`, `y`, `z` adjacent, see `RayBox`).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[repr(C)]
pub struct V3 {
    /// x.
    pub x: f32,
    /// y.
    pub y: f32,
    /// z.
    pub z: f32,
}

/// Shorthand constructor.
#[inline(always)]
pub fn v3(x: f32, y: f32, z: f32) -> V3 {
    V3 { x, y, z }
}

impl V3 {
    /// From an array.
    #[inline(always)]
    pub fn from(a: [f32; 3]) -> V3 {
        v3(a[0], a[1], a[2])
    }
    /// To an array.
    #[inline(always)]
    pub fn arr(self) -> [f32; 3] {
        [self.x, self.y, self.z]
    }
    /// Component `i` (0..3).
    #[inline(always)]
    pub fn at(self, i: usize) -> f32 {
        match i {
            0 => self.x,
            1 => self.y,
            _ => self.z,
        }
    }
    /// Dot product.
    #[inline(always)]
    pub fn dot(self, o: V3) -> f32 {
        self.x * o.x + self.y * o.y + self.z * o.z
    }
    /// Cross product.
    #[inline(always)]
    pub fn cross(self, o: V3) -> V3 {
        v3(
            self.y * o.z - self.z * o.y,
            self.z * o.x - self.x * o.z,
            self.x * o.y - self.y * o.x,
        )
    }
    /// Length.
    #[inline(always)]
    pub fn length(self) -> f32 {
        self.dot(self).sqrt()
    }
    /// Unit vector (unchanged when zero).
    #[inline(always)]
    pub fn normalize(self) -> V3 {
        let l = self.length();
        if l > 1e-30 {
            self * (1.0 / l)
        } else {
            self
        }
    }
    /// Component-wise product.
    #[inline(always)]
    pub fn hadamard(self, o: V3) -> V3 {
        v3(self.x * o.x, self.y * o.y, self.z * o.z)
    }
    /// Component-wise minimum (NaN-oblivious: compiles to `minps`).
    #[inline(always)]
    pub fn min(self, o: V3) -> V3 {
        v3(fmin(self.x, o.x), fmin(self.y, o.y), fmin(self.z, o.z))
    }
    /// Component-wise maximum (NaN-oblivious: compiles to `maxps`).
    #[inline(always)]
    pub fn max(self, o: V3) -> V3 {
        v3(fmax(self.x, o.x), fmax(self.y, o.y), fmax(self.z, o.z))
    }
    /// `a + (b - a) * t`.
    #[inline(always)]
    pub fn lerp(self, b: V3, t: f32) -> V3 {
        self + (b - self) * t
    }
}

/// `min` without NaN handling (a single instruction); the tracer never feeds it NaN.
#[inline(always)]
pub fn fmin(a: f32, b: f32) -> f32 {
    if a < b {
        a
    } else {
        b
    }
}

/// `max` without NaN handling (a single instruction).
#[inline(always)]
pub fn fmax(a: f32, b: f32) -> f32 {
    if a > b {
        a
    } else {
        b
    }
}

impl Add for V3 {
    type Output = V3;
    #[inline(always)]
    fn add(self, o: V3) -> V3 {
        v3(self.x + o.x, self.y + o.y, self.z + o.z)
    }
}

impl Sub for V3 {
    type Output = V3;
    #[inline(always)]
    fn sub(self, o: V3) -> V3 {
        v3(self.x - o.x, self.y - o.y, self.z - o.z)
    }
}

impl Mul<f32> for V3 {
    type Output = V3;
    #[inline(always)]
    fn mul(self, s: f32) -> V3 {
        v3(self.x * s, self.y * s, self.z * s)
    }
}

impl Neg for V3 {
    type Output = V3;
    #[inline(always)]
    fn neg(self) -> V3 {
        v3(-self.x, -self.y, -self.z)
    }
}

/// An orthonormal basis `(t, b)` completing the unit vector `n` (Duff et al. 2017).
#[inline]
pub fn basis(n: V3) -> (V3, V3) {
    let s = if n.z >= 0.0 { 1.0 } else { -1.0 };
    let a = -1.0 / (s + n.z);
    let b = n.x * n.y * a;
    (
        v3(1.0 + s * n.x * n.x * a, s * b, -s * n.x),
        v3(b, s + n.y * n.y * a, -n.y),
    )
}
