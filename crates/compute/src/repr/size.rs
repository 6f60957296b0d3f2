//! Size themes: one radius per atom, by van der Waals radius, one size, or B-factor.

use ferromol_data::Structure;

/// How big atoms are drawn (before a representation's own scale factor).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SizeTheme {
    /// The element's van der Waals radius.
    Vdw,
    /// One radius (Å) for all.
    Uniform(f32),
    /// From the B-factor: 0.5 Å plus the atom's RMS displacement `√(3B / 8π²)`, so well
    /// ordered atoms are small and mobile ones big.
    BFactor,
}

/// The names of the size themes.
pub const SIZE_THEME_NAMES: &[&str] = &["vdw", "uniform", "b-factor"];

impl SizeTheme {
    /// The theme a name of [`SIZE_THEME_NAMES`] denotes (`uniform` takes `uniform` Å).
    pub fn from_name(name: &str, uniform: f32) -> Option<SizeTheme> {
        Some(match name {
            "vdw" | "van-der-waals" | "physical" => SizeTheme::Vdw,
            "uniform" => SizeTheme::Uniform(uniform),
            "b-factor" | "uncertainty" => SizeTheme::BFactor,
            _ => return None,
        })
    }
}

/// One radius per atom.
pub fn atom_sizes(s: &Structure, theme: SizeTheme) -> Vec<f32> {
    match theme {
        SizeTheme::Vdw => s.atoms.element.iter().map(|e| e.vdw_radius()).collect(),
        SizeTheme::Uniform(r) => vec![r; s.atom_count()],
        SizeTheme::BFactor => {
            let k = 3.0 / (8.0 * std::f32::consts::PI * std::f32::consts::PI);
            s.atoms
                .b_factor
                .iter()
                .map(|&b| 0.5 + (b.max(0.0) * k).sqrt())
                .map(|r| if r.is_finite() { r } else { 0.5 })
                .collect()
        }
    }
}
