//! Loader modules in Lua projects: every data kind loads, frames are served and clamped, bonds
//! follow the chosen mode, selections filter.

use ferromol_core::{FrameRequest, GetData, GetExtent, Graph};
use ferromol_modules::{StructureCall, VolumeCall};
use ferromol_script::{ScriptHost, ScriptOptions};
use std::sync::Arc;

fn repo(rel: &str) -> String {
    format!("{}/../../{rel}", env!("CARGO_MANIFEST_DIR"))
}

fn shared(rel: &str) -> String {
    let p = format!("{}/../../../shared/data/{rel}", env!("CARGO_MANIFEST_DIR"));
    assert!(
        std::path::Path::new(&p).exists(),
        "{p} is missing: the shared data set must lie beside the repo"
    );
    p
}

fn host() -> ScriptHost {
    ScriptHost::new(
        Graph::new(Arc::new(ferromol_modules::registry())),
        ScriptOptions::default(),
    )
    .unwrap()
}

fn run(h: &ScriptHost, code: &str) -> String {
    h.run_code(code, "test")
        .unwrap_or_else(|e| panic!("{code}: {}", e.message))
}

#[test]
fn structure_loader_reads_every_structure_format() {
    let cases = [
        (repo("testdata/structures/1hvr.pdb"), 1890),
        (repo("testdata/structures/5i55.cif"), 218),
        (repo("testdata/structures/1gbt.bcif.gz"), 1761),
        (shared("md/gromacs/two_water_gro_multiframe.gro"), 6),
        (shared("smallmol/molecule.sdf"), 49),
        (shared("smallmol/Molecule.mol2"), 49),
        (shared("md/charmm_namd/adk.psf"), 3341),
        (shared("smallmol/water.xyz"), 3),
    ];
    for (file, atoms) in cases {
        let h = host();
        run(&h, "mmCreateModule('StructureLoader', '::l')");
        run(&h, &format!("mmSetParamValue('::l::filename', {file:?})"));
        assert_eq!(
            run(&h, "return mmPull('::l::output').atoms"),
            atoms.to_string(),
            "{file}"
        );
    }
}

#[test]
fn bond_modes_choose_the_source_of_bonds() {
    let h = host();
    run(&h, "mmCreateModule('StructureLoader', '::l')");
    run(
        &h,
        &format!(
            "mmSetParamValue('::l::filename', {:?})",
            repo("testdata/structures/1hvr.pdb")
        ),
    );
    let auto: usize = run(&h, "return mmPull('::l::output').bonds")
        .parse()
        .unwrap();
    run(&h, "mmSetParamValue('::l::bonds', 'file')");
    let file: usize = run(&h, "return mmPull('::l::output').bonds")
        .parse()
        .unwrap();
    run(&h, "mmSetParamValue('::l::bonds', 'none')");
    assert_eq!(run(&h, "return mmPull('::l::output').bonds"), "0");
    // 1hvr's CONECT records only cover the inhibitor; auto adds the polymer's bonds to them.
    assert!(file > 0 && file < 100, "CONECT bonds: {file}");
    assert!(auto > 1800, "computed plus records: {auto}");
    // A topology format's bonds are complete and kept as they are.
    run(
        &h,
        &format!(
            "mmSetParamValue('::l::filename', {:?})",
            shared("md/charmm_namd/adk.psf")
        ),
    );
    run(&h, "mmSetParamValue('::l::bonds', 'auto')");
    assert_eq!(run(&h, "return mmPull('::l::output').bonds"), "3365");
}

#[test]
fn trajectory_loader_serves_frames_and_clamps_past_the_end() {
    let h = host();
    run(&h, "mmCreateModule('TrajectoryLoader', '::t')");
    run(
        &h,
        &format!(
            "mmSetParamValue('::t::topology', {:?})",
            shared("md/charmm_namd/adk.psf")
        ),
    );
    run(
        &h,
        &format!(
            "mmSetParamValue('::t::trajectory', {:?})",
            shared("md/charmm_namd/adk_dims.dcd")
        ),
    );
    h.with_graph(|g| {
        let ext = g
            .pull::<GetExtent<StructureCall>>("::t::output", FrameRequest { frame: 0 })
            .unwrap();
        assert_eq!(ext.frame_count, 98);
        let f0 = g
            .pull::<GetData<StructureCall>>("::t::output", FrameRequest { frame: 0 })
            .unwrap();
        let f5 = g
            .pull::<GetData<StructureCall>>("::t::output", FrameRequest { frame: 5 })
            .unwrap();
        assert_eq!(f5.version.frame, 5);
        assert_ne!(
            f0.data.atoms.position[0], f5.data.atoms.position[0],
            "frames move"
        );
        assert_eq!(
            f0.data.bonds.len(),
            3365,
            "the topology's bonds travel with every frame"
        );
        let past = g
            .pull::<GetData<StructureCall>>("::t::output", FrameRequest { frame: 500 })
            .unwrap();
        assert_eq!(past.version.frame, 97, "the consumer sees the frame it got");
        let again = g
            .pull::<GetData<StructureCall>>("::t::output", FrameRequest { frame: 5 })
            .unwrap();
        assert_ne!(again.version, f0.version);
    });
    // XTC onto GRO, through a selection.
    let h = host();
    run(
        &h,
        "mmCreateModule('TrajectoryLoader', '::t') mmCreateModule('AtomSelection', '::s')",
    );
    run(
        &h,
        "mmCreateCall('StructureCall', '::s::input', '::t::output')",
    );
    run(
        &h,
        &format!(
            "mmSetParamValue('::t::topology', {:?})",
            shared("md/gromacs/adk_oplsaa.gro")
        ),
    );
    run(
        &h,
        &format!(
            "mmSetParamValue('::t::trajectory', {:?})",
            shared("md/gromacs/adk_oplsaa.xtc")
        ),
    );
    run(
        &h,
        "mmSetParamValue('::s::selection', 'protein and name CA')",
    );
    assert_eq!(
        run(
            &h,
            "local r = mmPull('::s::output', 9) return r.atoms, r.frame"
        ),
        "214\t9"
    );
}

#[test]
fn mismatched_topology_is_reported() {
    let h = host();
    run(&h, "mmCreateModule('TrajectoryLoader', '::t')");
    run(
        &h,
        &format!(
            "mmSetParamValue('::t::topology', {:?})",
            repo("testdata/structures/1hvr.pdb")
        ),
    );
    run(
        &h,
        &format!(
            "mmSetParamValue('::t::trajectory', {:?})",
            shared("md/charmm_namd/adk_dims.dcd")
        ),
    );
    let err = h
        .run_code("mmPull('::t::output')", "test")
        .unwrap_err()
        .message;
    assert!(err.contains("1890 atoms") && err.contains("3341"), "{err}");
}

#[test]
fn volume_loader_reads_maps() {
    let h = host();
    run(&h, "mmCreateModule('VolumeLoader', '::v')");
    run(
        &h,
        &format!(
            "mmSetParamValue('::v::filename', {:?})",
            shared("density/volmap.dx")
        ),
    );
    assert_eq!(
        run(
            &h,
            "local v = mmPull('::v::output') return v.dims[1], v.dims[2], v.dims[3]"
        ),
        "80\t94\t83"
    );
    h.with_graph(|g| {
        let v = g
            .pull::<GetData<VolumeCall>>("::v::output", FrameRequest::default())
            .unwrap();
        assert_eq!(v.data.dims, [80, 94, 83]);
    });
}

#[test]
fn particle_loader_reads_mmpld_frames() {
    // An MMPLD file with two frames made by the writer.
    use ferromol_data::{Colours, ParticleFrame, ParticleList, Radii};
    let frame = |x: f32| ParticleFrame {
        lists: vec![ParticleList {
            positions: vec![[x, 0.0, 0.0], [x + 1.0, 1.0, 1.0]],
            radii: Radii::Global(0.5),
            colours: Colours::Global([255, 0, 0, 255]),
            ids: None,
            bbox: None,
        }],
        bbox: ([0.0; 3], [3.0; 3]),
        clip_box: ([-1.0; 3], [4.0; 3]),
        time: Some(x),
    };
    let bytes = ferromol_io::mmpld::write(&[frame(0.0), frame(2.0)], 103, &[]).unwrap();
    let dir = std::env::temp_dir().join(format!("ferromol-modules-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("two.mmpld");
    std::fs::write(&file, bytes).unwrap();
    let h = host();
    run(&h, "mmCreateModule('ParticleLoader', '::p')");
    run(
        &h,
        &format!(
            "mmSetParamValue('::p::filename', {:?})",
            file.to_str().unwrap()
        ),
    );
    assert_eq!(
        run(
            &h,
            "local p = mmPull('::p::output', 1) return p.particles, p.frame, p.time == 2.0"
        ),
        "2\t1\ttrue"
    );
}

#[test]
fn loaders_report_unset_and_unreadable_files() {
    let h = host();
    run(&h, "mmCreateModule('StructureLoader', '::l')");
    let err = h
        .run_code("mmPull('::l::output')", "test")
        .unwrap_err()
        .message;
    assert!(
        err.contains("no file set") && err.contains("::l::filename"),
        "{err}"
    );
    let dir = std::env::temp_dir().join(format!("ferromol-modules-bad-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let bad = dir.join("bad.pdb");
    std::fs::write(
        &bad,
        "ATOM      1  CA  ALA A   1      xx.xxx  11.000  12.000\n",
    )
    .unwrap();
    run(
        &h,
        &format!(
            "mmSetParamValue('::l::filename', {:?})",
            bad.to_str().unwrap()
        ),
    );
    let err = h
        .run_code("mmPull('::l::output')", "test")
        .unwrap_err()
        .message;
    assert!(err.contains("bad.pdb:1"), "{err}");
}
