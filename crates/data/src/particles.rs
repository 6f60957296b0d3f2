//! Particle data after MegaMol's multi-list model: a frame holds lists, each list one
//! kind of particle with its own radius and colour storage.

/// Particle radii of a list: one for all or one per particle.
#[derive(Debug, Clone, PartialEq)]
pub enum Radii {
    /// Every particle of the list has this radius.
    Global(f32),
    /// One radius per particle.
    PerParticle(Vec<f32>),
}

impl Default for Radii {
    fn default() -> Self {
        Radii::Global(0.5)
    }
}

/// Particle colours of a list.
#[derive(Debug, Clone, PartialEq)]
pub enum Colours {
    /// Every particle has this RGBA colour.
    Global([u8; 4]),
    /// Per-particle 8-bit RGBA (RGB sources get alpha 255).
    Rgba8(Vec<[u8; 4]>),
    /// Per-particle 16-bit RGBA.
    Rgba16(Vec<[u16; 4]>),
    /// Per-particle float RGBA in 0..1 (RGB sources get alpha 1).
    RgbaF32(Vec<[f32; 4]>),
    /// Per-particle scalar mapped through a transfer function over `range` (min, max).
    Intensity {
        /// One value per particle.
        values: Vec<f32>,
        /// The value range the file declares, (min, max).
        range: (f32, f32),
    },
}

impl Default for Colours {
    fn default() -> Self {
        Colours::Global([255, 255, 255, 255])
    }
}

/// One list of particles sharing storage layout.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ParticleList {
    /// Positions.
    pub positions: Vec<[f32; 3]>,
    /// Radii.
    pub radii: Radii,
    /// Colours.
    pub colours: Colours,
    /// Optional per-particle ids.
    pub ids: Option<Vec<u64>>,
    /// Bounding box of the list, (min, max), when known.
    pub bbox: Option<([f32; 3], [f32; 3])>,
}

impl ParticleList {
    /// Number of particles in the list.
    pub fn len(&self) -> usize {
        self.positions.len()
    }

    /// Whether the list holds no particles.
    pub fn is_empty(&self) -> bool {
        self.positions.is_empty()
    }

    /// The radius of particle `i` (panics when `i` is past a per-particle radius array).
    pub fn radius(&self, i: usize) -> f32 {
        match &self.radii {
            Radii::Global(r) => *r,
            Radii::PerParticle(v) => v[i],
        }
    }
}

/// One time step of particle data.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ParticleFrame {
    /// Particle lists.
    pub lists: Vec<ParticleList>,
    /// Bounding box of the data (min, max).
    pub bbox: ([f32; 3], [f32; 3]),
    /// Clip box (data plus radii) (min, max).
    pub clip_box: ([f32; 3], [f32; 3]),
    /// Time stamp, if the file records one.
    pub time: Option<f32>,
}

impl ParticleFrame {
    /// Total particle count over all lists.
    pub fn particle_count(&self) -> usize {
        self.lists.iter().map(ParticleList::len).sum()
    }
}
