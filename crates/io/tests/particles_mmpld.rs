//! MMPLD reader/writer tests: every vertex × colour layout and version, plus byte-level files
//! for versions 1.0, 1.1 (cluster data), 1.2 and the 1.3-without-timestamp and colour-6 quirks.

mod md_common;
use ferromol_data::{Colours, ParticleFrame, ParticleList, Radii};
use ferromol_io::mmpld::{self, ColourType, ListLayout, VertexType};
use md_common::fuzz;
use std::path::Path;

const VERTICES: [VertexType; 5] = [
    VertexType::None,
    VertexType::FloatXyz,
    VertexType::FloatXyzr,
    VertexType::ShortXyz,
    VertexType::DoubleXyz,
];
const COLOURS: [ColourType; 8] = [
    ColourType::None,
    ColourType::Rgb8,
    ColourType::Rgba8,
    ColourType::Intensity,
    ColourType::RgbF32,
    ColourType::RgbaF32,
    ColourType::Rgba16,
    ColourType::IntensityF64,
];

fn list_for(v: VertexType, c: ColourType, n: usize) -> ParticleList {
    let positions: Vec<[f32; 3]> = (0..n)
        .map(|i| [i as f32, 2.0 * i as f32 + 1.0, 100.0 - i as f32])
        .collect();
    let radii = if v == VertexType::FloatXyzr {
        Radii::PerParticle((0..n).map(|i| 0.25 + i as f32).collect())
    } else {
        Radii::Global(1.5)
    };
    let colours = match c {
        ColourType::None => Colours::Global([10, 20, 30, 40]),
        ColourType::Rgb8 => Colours::Rgba8((0..n).map(|i| [i as u8, 2, 3, 255]).collect()),
        ColourType::Rgba8 => Colours::Rgba8((0..n).map(|i| [i as u8, 2, 3, 4]).collect()),
        ColourType::Intensity | ColourType::IntensityF64 => Colours::Intensity {
            values: (0..n).map(|i| i as f32 * 0.5).collect(),
            range: (-1.0, 7.0),
        },
        ColourType::RgbF32 => {
            Colours::RgbaF32((0..n).map(|i| [i as f32 / 8.0, 0.5, 0.25, 1.0]).collect())
        }
        ColourType::RgbaF32 => {
            Colours::RgbaF32((0..n).map(|i| [i as f32 / 8.0, 0.5, 0.25, 0.75]).collect())
        }
        ColourType::Rgba16 => {
            Colours::Rgba16((0..n).map(|i| [i as u16 * 1000, 2, 3, 65535]).collect())
        }
    };
    ParticleList {
        positions,
        radii,
        colours,
        ids: None,
        bbox: None,
    }
}

#[test]
fn every_vertex_and_colour_type_round_trips_in_every_version() {
    let p = Path::new("combo.mmpld");
    let mut lists = Vec::new();
    let mut layouts = Vec::new();
    for v in VERTICES {
        for c in COLOURS {
            lists.push(list_for(v, c, 5));
            layouts.push(ListLayout {
                vertex: v,
                colour: c,
            });
        }
    }
    let frames: Vec<ParticleFrame> = (0..3)
        .map(|t| ParticleFrame {
            lists: lists.clone(),
            time: Some(t as f32 * 0.5),
            ..Default::default()
        })
        .collect();
    for version in [100u16, 101, 102, 103] {
        let mut bytes = mmpld::write(&frames, version, &layouts).unwrap();
        if version == 103 {
            bytes = fixture("all_layouts_v103.mmpld", bytes);
        }
        let f = mmpld::read(&bytes, p).unwrap();
        assert_eq!(f.header.version, version);
        assert_eq!(f.frames.len(), 3);
        assert_eq!(f.header.bbox, ([0.0, 1.0, 96.0], [4.0, 9.0, 100.0]));
        for (fi, (frame, info)) in f.frames.iter().zip(&f.info).enumerate() {
            assert_eq!(info.layouts, layouts);
            assert_eq!(info.has_timestamp, version >= 102);
            assert_eq!(frame.time, (version >= 102).then_some(fi as f32 * 0.5));
            for (l, (want, lay)) in frame.lists.iter().zip(lists.iter().zip(&layouts)) {
                if lay.vertex == VertexType::None {
                    assert!(l.is_empty());
                    continue;
                }
                assert_eq!(l.positions, want.positions, "{lay:?}");
                assert_eq!(l.radii, want.radii, "{lay:?}");
                assert_eq!(l.colours, want.colours, "{lay:?}");
                if version >= 103 {
                    assert_eq!(l.bbox, Some(([0.0, 1.0, 96.0], [4.0, 9.0, 100.0])));
                }
            }
        }
        // The streaming reader gives the same frames.
        let mut r = mmpld::MmpldReader::new(std::io::Cursor::new(&bytes), p).unwrap();
        assert_eq!(r.read_frame(2).unwrap(), f.frames[2]);
        assert!(r.read_frame(3).is_err());
    }
}

/// Little-endian byte builder for hand-crafted files.
#[derive(Default)]
struct B(Vec<u8>);
impl B {
    fn u8(&mut self, v: u8) -> &mut Self {
        self.0.push(v);
        self
    }
    fn u16(&mut self, v: u16) -> &mut Self {
        self.0.extend_from_slice(&v.to_le_bytes());
        self
    }
    fn u32(&mut self, v: u32) -> &mut Self {
        self.0.extend_from_slice(&v.to_le_bytes());
        self
    }
    fn u64(&mut self, v: u64) -> &mut Self {
        self.0.extend_from_slice(&v.to_le_bytes());
        self
    }
    fn f32(&mut self, v: f32) -> &mut Self {
        self.0.extend_from_slice(&v.to_le_bytes());
        self
    }
    fn f64(&mut self, v: f64) -> &mut Self {
        self.0.extend_from_slice(&v.to_le_bytes());
        self
    }
}

/// Checks hand-built bytes against the committed copy in `testdata/particles/` (so other
/// readers can use the files); `FERROMOL_REGEN=1` rewrites them.
fn fixture(name: &str, bytes: Vec<u8>) -> Vec<u8> {
    let path = md_common::testdata("particles").join(name);
    if std::env::var_os("FERROMOL_REGEN").is_some() {
        std::fs::write(&path, &bytes).unwrap();
    }
    let stored = md_common::bytes(&path);
    assert_eq!(
        stored,
        bytes,
        "{} differs from the hand-built bytes",
        path.display()
    );
    let m = mmpld::read(&stored, &path).unwrap();
    assert!(!m.frames.is_empty());
    bytes
}

/// Header plus seek table for `frames` (frame byte blobs).
fn file(version: u16, frames: &[Vec<u8>]) -> Vec<u8> {
    let mut b = B::default();
    b.0.extend_from_slice(b"MMPLD\0");
    b.u16(version).u32(frames.len() as u32);
    for v in [
        0.0, 0.0, 0.0, 10.0, 10.0, 10.0, -1.0, -1.0, -1.0, 11.0, 11.0, 11.0,
    ] {
        b.f32(v);
    }
    let mut off = 60 + 8 * (frames.len() as u64 + 1);
    for f in frames {
        b.u64(off);
        off += f.len() as u64;
    }
    b.u64(off);
    for f in frames {
        b.0.extend_from_slice(f);
    }
    b.0
}

#[test]
fn hand_crafted_version_100() {
    // One list: float xyz, u8 rgb, global radius 0.7, 2 particles.
    let mut f = B::default();
    f.u32(1).u8(1).u8(1).f32(0.7).u64(2);
    f.f32(1.0).f32(2.0).f32(3.0).u8(255).u8(0).u8(0);
    f.f32(4.0).f32(5.0).f32(6.0).u8(0).u8(255).u8(0);
    let bytes = fixture("v100.mmpld", file(100, &[f.0]));
    let m = mmpld::read(&bytes, Path::new("v100.mmpld")).unwrap();
    let l = &m.frames[0].lists[0];
    assert_eq!(l.positions, vec![[1.0, 2.0, 3.0], [4.0, 5.0, 6.0]]);
    assert_eq!(l.radii, Radii::Global(0.7));
    assert_eq!(
        l.colours,
        Colours::Rgba8(vec![[255, 0, 0, 255], [0, 255, 0, 255]])
    );
    assert_eq!(m.frames[0].time, None);
    assert_eq!(m.header.clip_box, ([-1.0; 3], [11.0; 3]));
}

#[test]
fn hand_crafted_version_101_with_cluster_data() {
    // Two lists, each followed by cluster info; the second list must still be read right.
    let mut f = B::default();
    f.u32(2);
    f.u8(2)
        .u8(0)
        .u8(9)
        .u8(8)
        .u8(7)
        .u8(6)
        .u64(1)
        .f32(1.0)
        .f32(1.0)
        .f32(1.0)
        .f32(0.3);
    f.u32(3).u64(12).u32(1).u32(2).u32(3);
    f.u8(1)
        .u8(3)
        .f32(0.5)
        .f32(0.0)
        .f32(2.0)
        .u64(1)
        .f32(7.0)
        .f32(8.0)
        .f32(9.0)
        .f32(1.5);
    f.u32(0).u64(0);
    let bytes = fixture("v101_clusters.mmpld", file(101, &[f.0]));
    let m = mmpld::read(&bytes, Path::new("v101.mmpld")).unwrap();
    assert_eq!(m.info[0].clusters, vec![3, 0]);
    let [a, b] = &m.frames[0].lists[..] else {
        panic!("two lists")
    };
    assert_eq!(a.radii, Radii::PerParticle(vec![0.3]));
    assert_eq!(a.colours, Colours::Global([9, 8, 7, 6]));
    assert_eq!(b.positions, vec![[7.0, 8.0, 9.0]]);
    assert_eq!(
        b.colours,
        Colours::Intensity {
            values: vec![1.5],
            range: (0.0, 2.0)
        }
    );
}

#[test]
fn hand_crafted_version_102_with_timestamps() {
    let frame = |t: f32| {
        let mut f = B::default();
        f.f32(t)
            .u32(1)
            .u8(3)
            .u8(6)
            .f32(2.0)
            .u64(1)
            .u16(1)
            .u16(2)
            .u16(3)
            .u16(10)
            .u16(20)
            .u16(30)
            .u16(40);
        f.0
    };
    let bytes = fixture(
        "v102_timestamps.mmpld",
        file(102, &[frame(0.25), frame(0.5)]),
    );
    let m = mmpld::read(&bytes, Path::new("v102.mmpld")).unwrap();
    assert_eq!(m.frames.len(), 2);
    assert_eq!(m.frames[1].time, Some(0.5));
    assert!(m.info[1].has_timestamp);
    assert_eq!(m.frames[0].lists[0].positions, vec![[1.0, 2.0, 3.0]]);
    assert_eq!(
        m.frames[0].lists[0].colours,
        Colours::Rgba16(vec![[10, 20, 30, 40]])
    );
}

#[test]
fn version_103_without_timestamp_quirk() {
    // Marked 1.3 but written without the frame timestamp.
    let mut f = B::default();
    f.u32(1).u8(1).u8(0).f32(1.0).u8(1).u8(2).u8(3).u8(4).u64(2);
    for v in [0.0, 0.0, 0.0, 1.0, 1.0, 1.0] {
        f.f32(v);
    }
    f.f32(0.0).f32(0.0).f32(0.0).f32(1.0).f32(1.0).f32(1.0);
    let bytes = fixture("v103_no_timestamp.mmpld", file(103, &[f.0.clone(), f.0]));
    let m = mmpld::read(&bytes, Path::new("v103.mmpld")).unwrap();
    assert!(!m.info[0].has_timestamp);
    assert_eq!(m.frames[1].time, None);
    assert_eq!(m.frames[1].lists[0].positions, vec![[0.0; 3], [1.0; 3]]);
    assert_eq!(m.frames[1].lists[0].bbox, Some(([0.0; 3], [1.0; 3])));
}

#[test]
fn double_xyz_colour_type_6_quirk() {
    // Double positions without colour, written as colour type 6 plus a global colour.
    let mut f = B::default();
    f.f32(3.0)
        .u32(1)
        .u8(4)
        .u8(6)
        .f32(0.9)
        .u8(5)
        .u8(6)
        .u8(7)
        .u8(8)
        .u64(2);
    for v in [0.0, 0.0, 0.0, 2.0, 2.0, 2.0] {
        f.f32(v);
    }
    f.f64(1.0).f64(1.5).f64(2.0).f64(0.0).f64(0.5).f64(2.0);
    let bytes = fixture("v103_double_colour6.mmpld", file(103, &[f.0]));
    let m = mmpld::read(&bytes, Path::new("q6.mmpld")).unwrap();
    assert!(m.info[0].colour6_quirk && m.info[0].has_timestamp);
    let l = &m.frames[0].lists[0];
    assert_eq!(l.colours, Colours::Global([5, 6, 7, 8]));
    assert_eq!(l.positions, vec![[1.0, 1.5, 2.0], [0.0, 0.5, 2.0]]);
    assert_eq!(m.frames[0].time, Some(3.0));
}

#[test]
fn bad_versions_and_writer_checks() {
    let p = Path::new("bad.mmpld");
    let mut b = file(100, &[]);
    b[6] = 0;
    let e = mmpld::read(&b, p).unwrap_err();
    assert!(e.to_string().contains("never finished"), "{e}");
    b[6] = 200;
    assert!(mmpld::read(&b, p).is_err());
    let bad = ParticleFrame {
        lists: vec![ParticleList {
            positions: vec![[0.0; 3]; 3],
            radii: Radii::PerParticle(vec![1.0]),
            ..Default::default()
        }],
        ..Default::default()
    };
    assert!(mmpld::write(&[bad], 103, &[]).is_err());
    let rgba = ParticleFrame {
        lists: vec![list_for(VertexType::FloatXyz, ColourType::Rgba8, 2)],
        ..Default::default()
    };
    assert!(mmpld::write(
        &[rgba],
        103,
        &[ListLayout {
            vertex: VertexType::FloatXyz,
            colour: ColourType::Intensity
        }]
    )
    .is_err());
}

#[test]
fn truncated_and_corrupt_mmpld_never_panics() {
    let p = Path::new("fuzz.mmpld");
    let lists: Vec<ParticleList> = [
        (VertexType::FloatXyzr, ColourType::Rgba8),
        (VertexType::DoubleXyz, ColourType::Intensity),
        (VertexType::ShortXyz, ColourType::None),
    ]
    .iter()
    .map(|&(v, c)| list_for(v, c, 20))
    .collect();
    let frames = vec![
        ParticleFrame {
            lists,
            ..Default::default()
        };
        3
    ];
    let lay = [
        ListLayout {
            vertex: VertexType::FloatXyzr,
            colour: ColourType::Rgba8,
        },
        ListLayout {
            vertex: VertexType::DoubleXyz,
            colour: ColourType::IntensityF64,
        },
        ListLayout {
            vertex: VertexType::ShortXyz,
            colour: ColourType::None,
        },
    ];
    for version in [101, 103] {
        let bytes = mmpld::write(&frames, version, &lay).unwrap();
        assert!(mmpld::read(&bytes[..bytes.len() - 1], p).is_err());
        fuzz(&bytes, 300, 400, |b| {
            let _ = mmpld::read(b, p);
        });
    }
}
