//! The AVX2 builds of the surface and SASA kernels give bit-identical results to the baseline
//! (SSE2) code on a real structure. Both paths run in this one process (nextest gives each test
//! its own), switched with `simd::set_wide_vectors`.

#[path = "../../data/tests/common/pdbmini.rs"]
mod pdbmini;

use ferromol_compute::sasa::sasa;
use ferromol_compute::simd;
use ferromol_compute::surface::{
    gaussian_surface, marching_cubes, ses_field, structure_density, GaussianParams,
    MolecularSurfaceParams,
};
use ferromol_data::{Mesh, Structure};

/// Everything the kernels output for `s`, as raw bits.
fn outputs(s: &Structure) -> Vec<Vec<u32>> {
    let g = GaussianParams {
        resolution: 0.5,
        ..Default::default()
    };
    let (v, ids) = structure_density(s, &g);
    let gm = marching_cubes(&v, g.iso_level(), Some(&ids));
    let radii: Vec<f32> = s.atoms.element.iter().map(|e| e.vdw_radius()).collect();
    let (sv, sids) = ses_field(
        &s.atoms.position,
        &radii,
        &MolecularSurfaceParams::default(),
    );
    let sm = marching_cubes(&sv, 1.4, Some(&sids));
    let area = sasa(s, 1.4, 100);
    let bits = |x: &[f32]| x.iter().map(|v| v.to_bits()).collect::<Vec<u32>>();
    let mesh = |m: &Mesh| {
        let p: Vec<f32> = m.positions.iter().flatten().copied().collect();
        let n: Vec<f32> = m.normals.iter().flatten().flatten().copied().collect();
        let t: Vec<u32> = m.triangles.iter().flatten().copied().collect();
        vec![bits(&p), bits(&n), t, m.groups.clone().unwrap_or_default()]
    };
    let mut out = vec![
        bits(&v.data),
        ids,
        bits(&sv.data),
        sids,
        bits(&area.per_atom),
    ];
    out.extend(mesh(&gm));
    out.extend(mesh(&sm));
    out.extend(mesh(&gaussian_surface(s, &g)));
    out
}

#[test]
fn wide_and_baseline_kernels_agree_bit_for_bit() {
    let s = pdbmini::load("adk_open.pdb");
    simd::set_wide_vectors(true);
    let wide_available = simd::wide_vectors();
    let wide = outputs(&s);
    simd::set_wide_vectors(false);
    assert!(!simd::wide_vectors());
    let base = outputs(&s);
    simd::set_wide_vectors(true);
    let names = [
        "density",
        "density ids",
        "SES field",
        "SES ids",
        "SASA",
        "Gaussian positions",
        "Gaussian normals",
        "Gaussian triangles",
        "Gaussian groups",
        "SES positions",
        "SES normals",
        "SES triangles",
        "SES groups",
        "fused Gaussian positions",
        "fused Gaussian normals",
        "fused Gaussian triangles",
        "fused Gaussian groups",
    ];
    for ((w, b), name) in wide.iter().zip(&base).zip(names) {
        assert!(!b.is_empty(), "{name} is empty");
        let diff = w.iter().zip(b).filter(|(x, y)| x != y).count();
        assert!(
            w.len() == b.len() && diff == 0,
            "{name}: {} vs {} values, {diff} differ (AVX2 available: {wide_available})",
            w.len(),
            b.len()
        );
    }
}
