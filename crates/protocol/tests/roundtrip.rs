//! Protocol round trips on a real protein's scene: every message kind, every quantization,
//! decoded values within the stated error bound, and malformed frames refused cleanly.

use ferromol_compute::cartoon::CartoonParams;
use ferromol_compute::repr::{
    ball_and_stick, cartoon_object, gaussian_surface_object, spacefill, BallAndStickParams,
    ColorTheme, SpacefillParams, SurfaceParams,
};
use ferromol_data::scene::{Camera, ColorSource, Fog, Lights, Primitive, RenderObject, Scene};
use ferromol_protocol::{
    content_hash, decode, encode, id_ranges, Compression, EncodeOptions, Message, ObjectEntry,
    PickInfo, ProtocolError, Quantization, SceneSnapshot, SelectMode, DEFAULT_MAX_MESSAGE,
    HEADER_LEN,
};
use std::path::Path;

fn protein_scene() -> Scene {
    let path = Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../testdata/structures/1hvr.pdb"
    ));
    let mut s = ferromol_io::read_structure(path).expect("1hvr.pdb reads");
    s.bonds = ferromol_compute::bonds::compute_bonds(&s);
    ferromol_compute::dssp::assign_secondary(&mut s, false);
    let mut scene = Scene::default();
    scene
        .objects
        .push(spacefill(&s, &SpacefillParams::default()));
    scene
        .objects
        .extend(ball_and_stick(&s, &BallAndStickParams::default()));
    scene.objects.push(cartoon_object(
        &s,
        &CartoonParams::default(),
        ColorTheme::SecondaryStructure,
    ));
    scene
        .objects
        .push(gaussian_surface_object(&s, &SurfaceParams::default()));
    scene.objects.push(RenderObject::new(Primitive::Points {
        positions: s.atoms.position.iter().take(50).copied().collect(),
        size_px: 3.0,
        groups: None,
    }));
    let residue_labels = ferromol_compute::repr::LabelParams {
        background: Some([1.0, 1.0, 1.0, 0.8]),
        ..Default::default()
    };
    scene
        .objects
        .push(ferromol_compute::repr::labels(&s, None, &residue_labels));
    scene.objects[0].instances = vec![ferromol_data::scene::math::translation([1.0, 2.0, 3.0])];
    scene.fit_camera(1.5);
    scene.fog = Some(Fog::for_scene(&scene.camera, &scene.bounds()));
    scene
}

fn snapshot(scene: &Scene) -> SceneSnapshot {
    SceneSnapshot {
        revision: 7,
        frame: 3,
        objects: scene
            .objects
            .iter()
            .cloned()
            .enumerate()
            .map(|(i, o)| ObjectEntry {
                id: i as u32 * 10,
                hash: content_hash(&o),
                object: o,
            })
            .collect(),
        camera: scene.camera.clone(),
        lights: Lights::default(),
        background: [1.0, 1.0, 1.0, 1.0],
        fog: scene.fog,
    }
}

fn positions(p: &Primitive) -> Vec<[f32; 3]> {
    match p {
        Primitive::Spheres { centers, .. } => centers.clone(),
        Primitive::Cylinders { starts, ends, .. } | Primitive::Lines { starts, ends, .. } => {
            starts.iter().chain(ends).copied().collect()
        }
        Primitive::Mesh { positions, .. } | Primitive::Points { positions, .. } => {
            positions.clone()
        }
        Primitive::Text { labels, .. } => labels.iter().map(|l| l.position).collect(),
    }
}

/// The largest per-axis error a quantized array of `v` may show.
fn bound(v: &[[f32; 3]], q: Quantization) -> f32 {
    let mut lo = [f32::INFINITY; 3];
    let mut hi = [f32::NEG_INFINITY; 3];
    for p in v {
        for k in 0..3 {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    let extent = (0..3).map(|k| hi[k] - lo[k]).fold(0.0, f32::max);
    q.max_error(extent) * 1.0001 + extent * 2e-7
}

fn max_diff(a: &[[f32; 3]], b: &[[f32; 3]]) -> f32 {
    assert_eq!(a.len(), b.len());
    a.iter()
        .zip(b)
        .flat_map(|(x, y)| (0..3).map(move |k| (x[k] - y[k]).abs()))
        .fold(0.0, f32::max)
}

/// A style with `n` colours (exact in RGBA8), `groups` per instance.
fn per_copy_style(groups: u32, n: usize) -> ferromol_data::scene::Style {
    ferromol_data::scene::Style {
        color: ColorSource::PerInstanceGroup {
            groups,
            colors: (0..n).map(|i| [i as f32 / 255.0, 1.0, 0.0, 1.0]).collect(),
        },
        ..Default::default()
    }
}

/// Writes `frame` as a fuzzing seed into the folder `FERROMOL_FUZZ_SEEDS` names, if set
/// (see `crates/protocol/fuzz/README.md`); the scene seed is the first object only, so the
/// fuzzer's inputs stay small.
fn seed(name: &str, frame: &[u8]) {
    if let Some(dir) = std::env::var_os("FERROMOL_FUZZ_SEEDS") {
        let dir = Path::new(&dir);
        std::fs::create_dir_all(dir).expect("seed folder");
        std::fs::write(dir.join(name), frame).expect("write seed");
    }
}

#[test]
fn scene_round_trips_within_the_quantization_bound() {
    let scene = protein_scene();
    let snap = snapshot(&scene);
    for q in [
        Quantization::Float32,
        Quantization::Bits16,
        Quantization::Bits8,
    ] {
        for compression in [Compression::None, Compression::Lz4] {
            let frame = encode(
                &Message::Scene(snap.clone()),
                EncodeOptions {
                    quantization: q,
                    compression,
                },
            );
            let Message::Scene(back) = decode(&frame, DEFAULT_MAX_MESSAGE).expect("decodes") else {
                panic!("wrong kind")
            };
            assert_eq!((back.revision, back.frame), (7, 3));
            assert_eq!(back.camera, snap.camera);
            assert_eq!(back.lights, snap.lights);
            assert_eq!(back.fog, snap.fog);
            assert_eq!(back.objects.len(), snap.objects.len());
            for (ea, eb) in snap.objects.iter().zip(&back.objects) {
                assert_eq!((ea.id, ea.hash), (eb.id, eb.hash));
                let (a, b) = (&ea.object, &eb.object);
                let (pa, pb) = (positions(&a.primitive), positions(&b.primitive));
                let err = max_diff(&pa, &pb);
                let allowed = if q == Quantization::Float32 {
                    0.0
                } else {
                    bound(&pa, q)
                };
                assert!(err <= allowed, "{q:?}: error {err} > bound {allowed}");
                assert_eq!(a.instances, b.instances);
                assert_eq!(a.flags, b.flags);
                assert_eq!(a.style.alpha, b.style.alpha);
                match (&a.primitive, &b.primitive) {
                    (
                        Primitive::Mesh {
                            indices: ia,
                            groups: ga,
                            normals: na,
                            ..
                        },
                        Primitive::Mesh {
                            indices: ib,
                            groups: gb,
                            normals: nb,
                            ..
                        },
                    ) => {
                        assert_eq!(ia, ib);
                        assert_eq!(ga, gb);
                        if let (Some(na), Some(nb)) = (na, nb) {
                            // Octahedral 8-bit normals stay within ~1.5°, 16-bit far better.
                            let worst = na
                                .iter()
                                .zip(nb)
                                .map(|(x, y)| x[0] * y[0] + x[1] * y[1] + x[2] * y[2])
                                .fold(1.0, f32::min);
                            assert!(worst > 0.999, "{q:?}: normal dot {worst}");
                        }
                    }
                    (
                        Primitive::Spheres { groups: ga, .. },
                        Primitive::Spheres { groups: gb, .. },
                    ) => assert_eq!(ga, gb),
                    (
                        Primitive::Cylinders {
                            groups: ga,
                            caps: ca,
                            ..
                        },
                        Primitive::Cylinders {
                            groups: gb,
                            caps: cb,
                            ..
                        },
                    ) => {
                        assert_eq!(ga, gb);
                        assert_eq!(ca, cb);
                    }
                    (
                        Primitive::Text {
                            labels: la,
                            size: sa,
                            background: ba,
                            ..
                        },
                        Primitive::Text {
                            labels: lb,
                            size: sb,
                            background: bb,
                            ..
                        },
                    ) => {
                        assert!(la.iter().zip(lb).all(|(x, y)| x.text == y.text));
                        assert_eq!((sa, ba), (sb, bb));
                    }
                    _ => assert_eq!(a.primitive.element_count(), b.primitive.element_count()),
                }
                if let (ColorSource::PerGroup(ca), ColorSource::PerGroup(cb)) =
                    (&a.style.color, &b.style.color)
                {
                    let worst = ca
                        .iter()
                        .zip(cb)
                        .flat_map(|(x, y)| (0..4).map(move |k| (x[k] - y[k]).abs()))
                        .fold(0.0, f32::max);
                    assert!(worst <= 0.5 / 255.0 + 1e-6, "colour error {worst}");
                }
            }
        }
    }
}

#[test]
fn every_message_kind_round_trips() {
    let obj = protein_scene().objects.swap_remove(0);
    let msgs = vec![
        Message::Hello {
            server: "ferromol 0.1".into(),
            session: 42,
        },
        Message::Object(ObjectEntry {
            id: 5,
            hash: content_hash(&obj),
            object: obj.clone(),
        }),
        Message::Style {
            id: 5,
            hash: 0xfeed_beef_0123_4567,
            style: obj.style.clone(),
            flags: obj.flags,
        },
        Message::Style {
            id: 6,
            hash: 1,
            style: per_copy_style(2, 4),
            flags: obj.flags,
        },
        Message::Positions {
            id: 5,
            hash: u64::MAX,
            frame: 9,
            positions: vec![[1.0, 2.0, 3.0], [4.0, 5.0, 6.0]],
        },
        Message::Remove { id: 5 },
        Message::Order(vec![3, 1, 2]),
        Message::Picked {
            object: 1,
            group: 77,
            info: None,
        },
        Message::Picked {
            object: 1,
            group: 77,
            info: Some(PickInfo {
                atom: 77,
                atom_name: "CA".into(),
                element: "C".into(),
                residue: 9,
                residue_name: "ASP".into(),
                seq_id: -25,
                chain: 1,
                chain_name: "B".into(),
                position: [1.5, -2.0, 3.25],
            }),
        },
        Message::Camera(Camera::default()),
        Message::Params("{\"modules\":[]}".into()),
        Message::SetParam {
            path: "::view::background".into(),
            value: "#000000".into(),
        },
        Message::Pick {
            object: 1,
            instance: 0,
            group: 77,
        },
        Message::Lua {
            request: 3,
            code: "return 1 + 1".into(),
        },
        Message::Select {
            object: 1,
            instance: 2,
            group: 77,
            mode: SelectMode::Toggle,
        },
        Message::Marks {
            selected: vec![3..9, 12..13, 40..4000],
        },
        Message::Marks {
            selected: Vec::new(),
        },
        Message::Reply {
            request: 3,
            ok: true,
            text: "2".into(),
        },
        Message::Error("bye".into()),
        Message::Environment {
            lights: Lights::default(),
            background: [0.0, 0.0, 0.0, 1.0],
            fog: Some(Fog {
                start: 1.0,
                end: 2.0,
                color: None,
            }),
        },
    ];
    for m in msgs {
        let opts = EncodeOptions {
            quantization: Quantization::Float32,
            ..Default::default()
        };
        let frame = encode(&m, opts);
        seed(&format!("kind-{}", m.kind()), &frame);
        let back = decode(&frame, DEFAULT_MAX_MESSAGE).expect("decodes");
        assert_eq!(back, m);
    }
}

#[test]
// One-range vectors are selections of one range, not mistaken `vec![a; n]`s.
#[allow(clippy::single_range_in_vec_init)]
fn selections_travel_as_clean_ranges() {
    assert_eq!(
        id_ranges([1, 2, 3, 7, 9, 10]),
        vec![1..4, 7..8, 9..11],
        "ascending ids fold into ranges"
    );
    assert!(id_ranges([]).is_empty());
    // Unsorted, overlapping, touching or empty ranges and unknown modes are refused with
    // the byte offset of the bad value.
    for bad in [
        vec![5..9, 2..3],
        vec![1..5, 4..8],
        vec![1..5, 5..8],
        vec![3..3],
    ] {
        let frame = encode(
            &Message::Marks {
                selected: bad.clone(),
            },
            EncodeOptions::default(),
        );
        let e = decode(&frame, DEFAULT_MAX_MESSAGE).unwrap_err().to_string();
        assert!(e.contains("selection range"), "{bad:?}: {e}");
    }
    let mut frame = encode(
        &Message::Select {
            object: 1,
            instance: 0,
            group: 2,
            mode: SelectMode::Clear,
        },
        EncodeOptions {
            compression: Compression::None,
            ..Default::default()
        },
    );
    *frame.last_mut().unwrap() = 9;
    let e = decode(&frame, DEFAULT_MAX_MESSAGE).unwrap_err().to_string();
    assert!(e.contains("selection mode 9"), "{e}");
}

#[test]
fn malformed_frames_are_refused_without_panicking() {
    let scene = protein_scene();
    let small = Scene {
        objects: scene.objects[..1].to_vec(),
        ..scene.clone()
    };
    for compression in [Compression::None, Compression::Lz4] {
        let frame = encode(
            &Message::Scene(snapshot(&small)),
            EncodeOptions {
                compression,
                ..Default::default()
            },
        );
        seed(&format!("scene-{compression:?}"), &frame);
        // Every truncation fails.
        for cut in (0..frame.len()).step_by(7) {
            assert!(
                decode(&frame[..cut], DEFAULT_MAX_MESSAGE).is_err(),
                "cut at {cut}"
            );
        }
        // Byte flips decode to an error or to some message, never a panic.
        for i in (0..frame.len()).step_by(frame.len() / 400 + 1) {
            let mut bad = frame.clone();
            bad[i] ^= 0x5a;
            let _ = decode(&bad, DEFAULT_MAX_MESSAGE);
        }
    }
    let frame = encode(
        &Message::Params("x".repeat(10_000)),
        EncodeOptions::default(),
    );
    assert!(matches!(
        decode(&frame, 1000),
        Err(ProtocolError::TooLarge { .. })
    ));
    let mut bad = frame.clone();
    bad[0] = b'X';
    assert!(decode(&bad, DEFAULT_MAX_MESSAGE)
        .unwrap_err()
        .to_string()
        .contains("magic"));
    let mut bad = frame.clone();
    bad[4] = 99;
    assert!(matches!(
        decode(&bad, DEFAULT_MAX_MESSAGE),
        Err(ProtocolError::Version { got: 99, .. })
    ));
    // An lz4 bomb: a tiny body claiming a huge raw size.
    let mut bomb = frame[..HEADER_LEN + 8].to_vec();
    bomb[7] = 1;
    bomb[8..12].copy_from_slice(&(400u32 << 20).to_le_bytes());
    bomb[12..16].copy_from_slice(&8u32.to_le_bytes());
    assert!(decode(&bomb, DEFAULT_MAX_MESSAGE).is_err());
    // Per-instance-group colours that are not whole copies.
    let ragged = encode(
        &Message::Style {
            id: 1,
            hash: 0,
            style: per_copy_style(3, 4),
            flags: Default::default(),
        },
        EncodeOptions::default(),
    );
    let err = decode(&ragged, DEFAULT_MAX_MESSAGE)
        .unwrap_err()
        .to_string();
    assert!(err.contains("not whole instances of 3"), "{err}");
    // A forged element count larger than the bytes behind it.
    let tiny = encode(
        &Message::Positions {
            id: 1,
            hash: 0,
            frame: 0,
            positions: vec![[0.0; 3]],
        },
        EncodeOptions {
            compression: Compression::None,
            quantization: Quantization::Float32,
        },
    );
    let mut forged = tiny.clone();
    // After id, hash, frame and the quantization tag.
    let count_at = HEADER_LEN + 4 + 8 + 4 + 1;
    forged[count_at..count_at + 4].copy_from_slice(&u32::MAX.to_le_bytes());
    let err = decode(&forged, DEFAULT_MAX_MESSAGE)
        .unwrap_err()
        .to_string();
    assert!(err.contains("claims"), "{err}");
}

#[test]
fn sixteen_bit_spheres_cost_under_eight_bytes_per_atom() {
    let scene = protein_scene();
    let spheres = &scene.objects[0];
    let n = spheres.primitive.element_count();
    let msg = Message::Object(ObjectEntry {
        id: 0,
        hash: content_hash(spheres),
        object: spheres.clone(),
    });
    let sizes: Vec<(Quantization, usize)> = [
        Quantization::Float32,
        Quantization::Bits16,
        Quantization::Bits8,
    ]
    .into_iter()
    .map(|q| {
        (
            q,
            encode(
                &msg,
                EncodeOptions {
                    quantization: q,
                    compression: Compression::Lz4,
                },
            )
            .len(),
        )
    })
    .collect();
    for (q, bytes) in &sizes {
        println!(
            "{q:?}: {bytes} bytes for {n} atoms = {:.2} bytes/atom",
            *bytes as f64 / n as f64
        );
    }
    assert!(sizes[1].1 < sizes[0].1 && sizes[2].1 < sizes[1].1);
    assert!((sizes[1].1 as f64 / n as f64) < 8.0);
}
