//! ferromol's Gaussian surface and SES against Mol*'s meshes for the same structures and
//! parameters (`testdata/surfaces/molstar_reference.json`, made by
//! `bench/surfaces/reference.sh` with npm `molstar`): triangles, area and enclosed volume.
//!
//! Both sides surface every atom of the first model with the same van der Waals radii (Mol*'s
//! `VdwRadius` table is the one `Element::vdw_radius` follows); Gaussian: radius offset 0,
//! smoothness 1.5; SES: probe 1.4 Å (Mol*'s 30 probe positions). Mol* evaluates the Gaussian with an
//! approximate `exp`, ferromol with an exact one.

use std::path::Path;

use ferromol_compute::surface::{
    first_model_atoms, gaussian_surface, ses_surface, GaussianParams, MolecularSurfaceParams,
};
use serde_json::Value;

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b
}

#[test]
fn gaussian_and_ses_within_3_percent_of_molstar() {
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/../../testdata");
    let text = std::fs::read_to_string(format!("{root}/surfaces/molstar_reference.json"))
        .expect("reference numbers");
    let json: Value = serde_json::from_str(&text).expect("JSON");
    let cases = json["cases"].as_array().expect("cases");
    assert!(cases.len() >= 8, "{} cases", cases.len());
    let mut worst = 0.0f64;
    for c in cases {
        let kind = c["kind"].as_str().unwrap();
        let file = c["file"].as_str().unwrap();
        let res = c["resolution"].as_f64().unwrap() as f32;
        let path = format!("{root}/structures/{file}");
        let s = ferromol_io::read_structure(Path::new(&path)).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(
            first_model_atoms(&s).len() as u64,
            c["atoms"].as_u64().unwrap(),
            "{file}: same atoms"
        );
        let m = match kind {
            "gaussian" => gaussian_surface(
                &s,
                &GaussianParams {
                    resolution: res,
                    radius_offset: 0.0,
                    smoothness: 1.5,
                },
            ),
            "ses" => ses_surface(
                &s,
                &MolecularSurfaceParams {
                    resolution: res,
                    probe_radius: 1.4,
                },
            ),
            other => panic!("kind {other}"),
        };
        let (tri, area, vol) = (m.triangles.len() as f64, m.area(), m.enclosed_volume());
        let want = |k: &str| c[k].as_f64().unwrap();
        let (dt, da, dv) = (
            rel(tri, want("triangles")),
            rel(area, want("area")),
            rel(vol, want("volume")),
        );
        println!(
            "{kind:<8} {file:<12} {res} Å: triangles {tri} / {} ({:+.2} %), area {area:.0} / {:.0} ({:+.2} %), volume {vol:.0} / {:.0} ({:+.2} %)",
            want("triangles"),
            100.0 * (tri / want("triangles") - 1.0),
            want("area"),
            100.0 * (area / want("area") - 1.0),
            want("volume"),
            100.0 * (vol / want("volume") - 1.0),
        );
        assert!(
            da < 0.03 && dv < 0.03,
            "{kind} {file} {res}: area {da}, volume {dv}"
        );
        assert!(dt < 0.05, "{kind} {file} {res}: triangles {dt}");
        worst = worst.max(da).max(dv);
    }
    println!("largest area/volume difference: {:.3} %", 100.0 * worst);
}
