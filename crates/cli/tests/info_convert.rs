//! `ferromol info` against the figures of the data set's MANIFEST, and `ferromol convert` round trips.

use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::Command;

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .canonicalize()
        .unwrap()
}

fn shared(rel: &str) -> String {
    let p = repo().join("../shared/data").join(rel);
    assert!(
        p.exists(),
        "{} is missing: the shared data set must lie beside the repo",
        p.display()
    );
    p.to_str().unwrap().to_string()
}

fn ferromol(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_ferromol"))
        .args(args)
        .current_dir(repo())
        .output()
        .unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn info(file: &str) -> Value {
    let (code, out, err) = ferromol(&["info", "--json", file]);
    assert_eq!(code, 0, "{file}: {err}");
    serde_json::from_str(&out).unwrap()
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("ferromol-convert-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn info_matches_the_manifest() {
    // (file, format, atoms, residues, chains, models, frames) as MANIFEST.md gives them.
    type Case = (
        &'static str,
        &'static str,
        u64,
        Option<u64>,
        Option<u64>,
        Option<u64>,
        u64,
    );
    let cases: &[Case] = &[
        (
            "testdata/structures/1hvr.pdb",
            "pdb",
            1890,
            Some(199),
            Some(2),
            Some(1),
            1,
        ),
        (
            "testdata/structures/4E43.pdb",
            "pdb",
            1877,
            Some(408),
            Some(3),
            Some(1),
            1,
        ),
        (
            "testdata/structures/5i55.cif",
            "mmcif",
            218,
            Some(36),
            Some(1),
            Some(1),
            1,
        ),
        (
            "testdata/structures/1gbt.bcif.gz",
            "bcif",
            1761,
            Some(344),
            Some(1),
            Some(1),
            1,
        ),
        (
            "structures/nmr_neopetrosiamide.pdb",
            "pdb",
            392,
            Some(28),
            Some(1),
            Some(24),
            24,
        ),
        (
            "structures/1AS5.cif",
            "mmcif",
            357,
            Some(25),
            Some(1),
            Some(14),
            14,
        ),
        (
            "md/gromacs/adk_oplsaa.gro",
            "gro",
            47681,
            Some(11302),
            None,
            Some(1),
            1,
        ),
        (
            "md/gromacs/two_water_gro_multiframe.gro",
            "gro",
            6,
            Some(2),
            None,
            Some(1),
            2,
        ),
        (
            "md/gromacs/adk_oplsaa.xtc",
            "xtc",
            47681,
            None,
            None,
            None,
            10,
        ),
        (
            "md/gromacs/cobrotoxin.trr",
            "trr",
            19385,
            None,
            None,
            None,
            3,
        ),
        (
            "md/charmm_namd/adk_dims.dcd",
            "dcd",
            3341,
            None,
            None,
            None,
            98,
        ),
        (
            "md/charmm_namd/adk.psf",
            "psf",
            3341,
            Some(214),
            None,
            Some(1),
            0,
        ),
    ];
    for &(file, format, atoms, residues, chains, models, frames) in cases {
        let path = if file.starts_with("testdata") {
            file.to_string()
        } else {
            shared(file)
        };
        let v = info(&path);
        assert_eq!(v["format"], format, "{file}");
        assert_eq!(v["atoms"], atoms, "{file}");
        if let Some(r) = residues {
            assert_eq!(v["residues"], r, "{file}");
        }
        if let Some(c) = chains {
            assert_eq!(v["chains"], c, "{file}");
        }
        match models {
            Some(m) => assert_eq!(v["models"], m, "{file}"),
            None => assert!(v["models"].is_null(), "{file}"),
        }
        assert_eq!(v["frames"], frames, "{file}");
        for key in [
            "format", "atoms", "residues", "chains", "models", "frames", "bonds",
        ] {
            assert!(v.get(key).is_some(), "{file}: key {key}");
        }
    }
    // Bonds: the PSF's own, and the GRO box.
    assert_eq!(info(&shared("md/charmm_namd/adk.psf"))["bonds"], 3365);
    let gro = info(&shared("md/gromacs/adk_oplsaa.gro"));
    let l = gro["box"]["lengths"][0].as_f64().unwrap();
    assert!((l - 80.017).abs() < 0.01, "{gro}");
    assert!((gro["box"]["angles"][0].as_f64().unwrap() - 60.0).abs() < 0.01);
    // Volumes.
    let dx = info(&shared("density/volmap.dx"));
    assert_eq!(dx["volume"]["dims"], serde_json::json!([80, 94, 83]));
}

#[test]
fn info_text_and_errors() {
    let (code, out, _) = ferromol(&["info", "testdata/structures/1hvr.pdb"]);
    assert_eq!(code, 0);
    assert!(
        out.lines()
            .any(|l| l.starts_with("atoms") && l.ends_with("1890")),
        "{out}"
    );
    let dir = scratch("bad");
    let bad = dir.join("garbage.bin");
    std::fs::write(&bad, [0u8, 1, 2, 3, 250, 251]).unwrap();
    let (code, _, err) = ferromol(&["info", bad.to_str().unwrap()]);
    assert_eq!(code, 1);
    assert!(
        err.contains("garbage.bin") && err.contains("unrecognised"),
        "{err}"
    );
    let truncated = dir.join("cut.xtc");
    let bytes = std::fs::read(shared("md/gromacs/cobrotoxin.xtc")).unwrap();
    std::fs::write(&truncated, &bytes[..bytes.len() / 2]).unwrap();
    let (code, _, err) = ferromol(&["info", truncated.to_str().unwrap()]);
    assert_eq!(code, 1);
    assert!(err.contains("cut.xtc") && err.contains("byte"), "{err}");
}

#[test]
fn convert_trajectory_with_selection_and_frames() {
    let dir = scratch("traj");
    let out = dir.join("ca.pdb");
    let (code, _, err) = ferromol(&[
        "convert",
        &shared("md/charmm_namd/adk_dims.dcd"),
        out.to_str().unwrap(),
        "--topology",
        &shared("md/charmm_namd/adk.psf"),
        "--select",
        "name CA",
        "--frames",
        "::10",
    ]);
    assert_eq!(code, 0, "{err}");
    let v = info(out.to_str().unwrap());
    assert_eq!(
        (
            v["atoms"].as_u64(),
            v["models"].as_u64(),
            v["frames"].as_u64()
        ),
        (Some(214), Some(10), Some(10))
    );
    // GRO → GRO keeps the atoms; XYZ and mmCIF and MMPLD and DCD all read back.
    for (ext, format) in [
        ("gro", "gro"),
        ("xyz", "xyz"),
        ("cif", "mmcif"),
        ("mmpld", "mmpld"),
    ] {
        let o = dir.join(format!("two.{ext}"));
        let (code, _, err) = ferromol(&[
            "convert",
            &shared("md/gromacs/two_water_gro_multiframe.gro"),
            o.to_str().unwrap(),
        ]);
        assert_eq!(code, 0, "{ext}: {err}");
        let v = info(o.to_str().unwrap());
        assert_eq!(v["format"], format);
        assert_eq!(v["atoms"], 6, "{ext}");
        assert_eq!(v["frames"], 2, "{ext}");
    }
    // XTC → XTC and → TRR keep frames and atoms.
    for ext in ["xtc", "trr", "dcd"] {
        let o = dir.join(format!("cobra.{ext}"));
        let (code, _, err) = ferromol(&[
            "convert",
            &shared("md/gromacs/cobrotoxin.xtc"),
            o.to_str().unwrap(),
            "--topology",
            &shared("md/gromacs/cobrotoxin.xtc"),
        ]);
        assert_eq!(code, 1, "an XTC is no topology: {err}");
        let (code, _, err) = ferromol(&[
            "convert",
            &shared("md/gromacs/adk_oplsaa.xtc"),
            o.to_str().unwrap(),
            "--topology",
            &shared("md/gromacs/adk_oplsaa.gro"),
            "--frames",
            "0:4",
        ]);
        assert_eq!(code, 0, "{ext}: {err}");
        let v = info(o.to_str().unwrap());
        assert_eq!(
            (v["atoms"].as_u64(), v["frames"].as_u64()),
            (Some(47681), Some(4)),
            "{ext}"
        );
    }
    let o = dir.join("adk.dcd");
    let (code, _, err) = ferromol(&[
        "convert",
        &shared("md/gromacs/cobrotoxin.xtc"),
        o.to_str().unwrap(),
        "--topology",
        &shared("md/gromacs/cobrotoxin.tpr"),
    ]);
    assert_eq!(code, 1, "TPR is not a topology ferromol reads: {err}");
}

#[test]
fn convert_errors_are_user_errors() {
    let dir = scratch("errs");
    let (code, _, err) = ferromol(&[
        "convert",
        "testdata/structures/1hvr.pdb",
        dir.join("x.unknown").to_str().unwrap(),
    ]);
    assert_eq!(code, 1);
    assert!(err.contains("x.unknown"), "{err}");
    let (code, _, err) = ferromol(&[
        "convert",
        "testdata/structures/1hvr.pdb",
        dir.join("x.pdb").to_str().unwrap(),
        "--select",
        "name (",
    ]);
    assert_eq!(code, 1);
    assert!(err.contains("--select"), "{err}");
    let (code, _, err) = ferromol(&[
        "convert",
        &shared("md/gromacs/adk_oplsaa.xtc"),
        dir.join("x.pdb").to_str().unwrap(),
    ]);
    assert_eq!(code, 1);
    assert!(err.contains("--topology"), "{err}");
}

#[test]
fn surface_writes_every_mesh_format() {
    let dir = scratch("surface");
    for ext in ["ply", "obj", "stl", "glb"] {
        let out = dir.join(format!("adk.{ext}"));
        let (code, stdout, err) = ferromol(&[
            "surface",
            "testdata/structures/adk_open.pdb",
            "-o",
            out.to_str().unwrap(),
            "--resolution",
            "1",
        ]);
        assert_eq!(code, 0, "{ext}: {err}");
        let get = |key: &str| -> f64 {
            let line = stdout
                .lines()
                .find(|l| l.starts_with(key))
                .unwrap_or_else(|| panic!("{key}: {stdout}"));
            line.split_whitespace().nth(1).unwrap().parse().unwrap()
        };
        assert_eq!(get("atoms"), 3341.0);
        let (triangles, area, volume) = (get("triangles"), get("area"), get("volume"));
        assert!(triangles > 20_000.0, "{stdout}");
        // A 214-residue protein: ~12,000 Å² and ~29,000 Å³ for Mol*'s Gaussian surface at 1 Å.
        assert!(
            (10_000.0..15_000.0).contains(&area) && (24_000.0..34_000.0).contains(&volume),
            "{stdout}"
        );
        assert!(std::fs::metadata(&out).unwrap().len() > 100_000);
    }
    // SES and SAS at 1 Å: the SAS (probe centres) encloses the SES, both closed meshes.
    let mut measures = Vec::new();
    for kind in ["ses", "sas"] {
        let out = dir.join(format!("adk-{kind}.ply"));
        let (code, stdout, err) = ferromol(&[
            "surface",
            "testdata/structures/adk_open.pdb",
            "-o",
            out.to_str().unwrap(),
            "--kind",
            kind,
            "--probe",
            "1.4",
            "--resolution",
            "1",
        ]);
        assert_eq!(code, 0, "{kind}: {err}");
        let get = |key: &str| -> f64 {
            let line = stdout.lines().find(|l| l.starts_with(key)).unwrap();
            line.split_whitespace().nth(1).unwrap().parse().unwrap()
        };
        measures.push((get("area"), get("volume")));
    }
    let ((ses_a, ses_v), (sas_a, sas_v)) = (measures[0], measures[1]);
    assert!((20_000.0..35_000.0).contains(&ses_v), "SES volume {ses_v}");
    assert!(
        sas_v > 1.3 * ses_v,
        "SAS {sas_a} {sas_v} vs SES {ses_a} {ses_v}"
    );
    let (code, _, err) = ferromol(&[
        "surface",
        "testdata/structures/adk_open.pdb",
        "-o",
        "x.ply",
        "--kind",
        "ses",
        "--probe=-1",
    ]);
    assert_eq!(code, 1);
    assert!(err.contains("--probe"), "{err}");
}
