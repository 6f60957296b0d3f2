//! The periodic table: symbols, van der Waals and covalent radii by atomic number.

use crate::structure::Element;

/// Element symbols by atomic number; index 0 is the unknown element `X`.
pub const SYMBOLS: [&str; 119] = [
    "X", "H", "He", "Li", "Be", "B", "C", "N", "O", "F", "Ne", "Na", "Mg", "Al", "Si", "P", "S",
    "Cl", "Ar", "K", "Ca", "Sc", "Ti", "V", "Cr", "Mn", "Fe", "Co", "Ni", "Cu", "Zn", "Ga", "Ge",
    "As", "Se", "Br", "Kr", "Rb", "Sr", "Y", "Zr", "Nb", "Mo", "Tc", "Ru", "Rh", "Pd", "Ag", "Cd",
    "In", "Sn", "Sb", "Te", "I", "Xe", "Cs", "Ba", "La", "Ce", "Pr", "Nd", "Pm", "Sm", "Eu", "Gd",
    "Tb", "Dy", "Ho", "Er", "Tm", "Yb", "Lu", "Hf", "Ta", "W", "Re", "Os", "Ir", "Pt", "Au", "Hg",
    "Tl", "Pb", "Bi", "Po", "At", "Rn", "Fr", "Ra", "Ac", "Th", "Pa", "U", "Np", "Pu", "Am", "Cm",
    "Bk", "Cf", "Es", "Fm", "Md", "No", "Lr", "Rf", "Db", "Sg", "Bh", "Hs", "Mt", "Ds", "Rg", "Cn",
    "Nh", "Fl", "Mc", "Lv", "Ts", "Og",
];

/// Covalent radii in Å (Cordero et al. 2008), by atomic number; 0 for unknown.
pub const COVALENT_RADII: [f32; 119] = [
    0.00, 0.31, 0.28, 1.28, 0.96, 0.84, 0.76, 0.71, 0.66, 0.57, 0.58, 1.66, 1.41, 1.21, 1.11, 1.07,
    1.05, 1.02, 1.06, 2.03, 1.76, 1.70, 1.60, 1.53, 1.39, 1.39, 1.32, 1.26, 1.24, 1.32, 1.22, 1.22,
    1.20, 1.19, 1.20, 1.20, 1.16, 2.20, 1.95, 1.90, 1.75, 1.64, 1.54, 1.47, 1.46, 1.42, 1.39, 1.45,
    1.44, 1.42, 1.39, 1.39, 1.38, 1.39, 1.40, 2.44, 2.15, 2.07, 2.04, 2.03, 2.01, 1.99, 1.98, 1.98,
    1.96, 1.94, 1.92, 1.92, 1.89, 1.90, 1.87, 1.87, 1.75, 1.70, 1.62, 1.51, 1.44, 1.41, 1.36, 1.36,
    1.32, 1.45, 1.46, 1.48, 1.40, 1.50, 1.50, 2.60, 2.21, 2.15, 2.06, 2.00, 1.96, 1.90, 1.87, 1.80,
    1.69, 1.60, 1.60, 1.60, 1.60, 1.60, 1.60, 1.60, 1.60, 1.60, 1.60, 1.60, 1.60, 1.60, 1.60, 1.60,
    1.60, 1.60, 1.60, 1.60, 1.60, 1.60, 1.60,
];

/// Van der Waals radii in Å (Bondi 1964, completed by Alvarez 2013), by atomic number; 1.7 for unknown.
pub const VDW_RADII: [f32; 119] = [
    1.70, 1.10, 1.40, 1.81, 1.53, 1.92, 1.70, 1.55, 1.52, 1.47, 1.54, 2.27, 1.73, 1.84, 2.10, 1.80,
    1.80, 1.75, 1.88, 2.75, 2.31, 2.15, 2.11, 2.07, 2.06, 2.05, 2.04, 2.00, 1.97, 1.96, 2.01, 1.87,
    2.11, 1.85, 1.90, 1.83, 2.02, 3.03, 2.49, 2.32, 2.23, 2.18, 2.17, 2.16, 2.13, 2.10, 2.10, 2.11,
    2.18, 1.93, 2.17, 2.06, 2.06, 1.98, 2.16, 3.43, 2.68, 2.43, 2.42, 2.40, 2.39, 2.38, 2.36, 2.35,
    2.34, 2.33, 2.31, 2.30, 2.29, 2.27, 2.26, 2.24, 2.23, 2.22, 2.18, 2.16, 2.16, 2.13, 2.13, 2.14,
    2.23, 1.96, 2.02, 2.07, 1.97, 2.02, 2.20, 3.48, 2.83, 2.47, 2.45, 2.43, 2.41, 2.39, 2.43, 2.44,
    2.45, 2.44, 2.45, 2.45, 2.45, 2.46, 2.46, 2.46, 2.00, 2.00, 2.00, 2.00, 2.00, 2.00, 2.00, 2.00,
    2.00, 2.00, 2.00, 2.00, 2.00, 2.00, 2.00,
];

impl Element {
    /// The unknown element.
    pub const UNKNOWN: Element = Element(0);
    /// Hydrogen.
    pub const H: Element = Element(1);
    /// Carbon.
    pub const C: Element = Element(6);
    /// Nitrogen.
    pub const N: Element = Element(7);
    /// Oxygen.
    pub const O: Element = Element(8);
    /// Phosphorus.
    pub const P: Element = Element(15);
    /// Sulfur.
    pub const S: Element = Element(16);

    /// Looks an element up by symbol, ignoring case (`"FE"`, `"Fe"`, `"fe"`); `D` and `T` are hydrogen.
    pub fn from_symbol(symbol: &str) -> Option<Element> {
        let s = symbol.trim();
        if s.eq_ignore_ascii_case("D") || s.eq_ignore_ascii_case("T") {
            return Some(Element::H);
        }
        SYMBOLS
            .iter()
            .skip(1)
            .position(|sym| sym.eq_ignore_ascii_case(s))
            .map(|i| Element(i as u8 + 1))
    }

    /// Element from an atomic number, if it is a known one (1..=118).
    pub fn from_number(z: u32) -> Option<Element> {
        (1..=118).contains(&z).then_some(Element(z as u8))
    }

    /// The atomic number (0 for unknown).
    pub fn number(self) -> u8 {
        self.0
    }

    /// The symbol in canonical case (`Fe`), `X` for unknown.
    pub fn symbol(self) -> &'static str {
        SYMBOLS.get(self.0 as usize).copied().unwrap_or("X")
    }

    /// Van der Waals radius in Å.
    pub fn vdw_radius(self) -> f32 {
        VDW_RADII.get(self.0 as usize).copied().unwrap_or(1.7)
    }

    /// The customary CPK colour (Jmol's palette) as 8-bit RGB; pink-grey for the rare rest.
    pub fn cpk_rgb(self) -> [u8; 3] {
        match self.0 {
            1 => [255, 255, 255],
            2 => [217, 255, 255],
            3 => [204, 128, 255],
            5 => [255, 181, 181],
            6 => [144, 144, 144],
            7 => [48, 80, 248],
            8 => [255, 13, 13],
            9 => [144, 224, 80],
            10 => [179, 227, 245],
            11 => [171, 92, 242],
            12 => [138, 255, 0],
            13 => [191, 166, 166],
            14 => [240, 200, 160],
            15 => [255, 128, 0],
            16 => [255, 255, 48],
            17 => [31, 240, 31],
            18 => [128, 209, 227],
            19 => [143, 64, 212],
            20 => [61, 255, 0],
            25 => [156, 122, 199],
            26 => [224, 102, 51],
            27 => [240, 144, 160],
            28 => [80, 208, 80],
            29 => [200, 128, 51],
            30 => [125, 128, 176],
            34 => [255, 161, 0],
            35 => [166, 41, 41],
            53 => [148, 0, 148],
            _ => [255, 20, 147],
        }
    }

    /// Covalent radius in Å (0 for unknown).
    pub fn covalent_radius(self) -> f32 {
        COVALENT_RADII.get(self.0 as usize).copied().unwrap_or(0.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn symbols_round_trip() {
        for z in 1..=118u32 {
            let e = Element::from_number(z).unwrap();
            assert_eq!(Element::from_symbol(e.symbol()), Some(e));
            assert_eq!(Element::from_symbol(&e.symbol().to_uppercase()), Some(e));
        }
        assert_eq!(Element::from_symbol("D"), Some(Element::H));
        assert_eq!(Element::from_symbol("Qq"), None);
        assert_eq!(Element::from_symbol("FE").unwrap().number(), 26);
    }

    #[test]
    fn radii_are_sane() {
        assert_eq!(Element::C.vdw_radius(), 1.70);
        assert_eq!(Element::C.covalent_radius(), 0.76);
        assert!(VDW_RADII.iter().all(|r| *r > 0.5 && *r < 4.0));
    }
}
