//! Mesh writers: every format's structure checked byte for byte on a closed cube.

use ferromol_data::Mesh;
use ferromol_io::mesh_out::{write_glb, write_obj, write_ply, write_stl};

fn cube(colors: bool) -> Mesh {
    let positions: Vec<[f32; 3]> = (0..8)
        .map(|i| [(i & 1) as f32, ((i >> 1) & 1) as f32, ((i >> 2) & 1) as f32])
        .collect();
    let q = |a: u32, b: u32, c: u32, d: u32| [[a, b, c], [a, c, d]];
    let triangles = [
        q(0, 2, 3, 1),
        q(4, 5, 7, 6),
        q(0, 1, 5, 4),
        q(2, 6, 7, 3),
        q(1, 3, 7, 5),
        q(0, 4, 6, 2),
    ]
    .concat();
    let mut m = Mesh {
        positions,
        triangles,
        colors: colors.then(|| vec![[255, 0, 0, 255]; 8]),
        ..Mesh::default()
    };
    m.compute_normals();
    assert!((m.enclosed_volume() - 1.0).abs() < 1e-6, "outward cube");
    m
}

#[test]
fn ply_header_and_payload_sizes() {
    let m = cube(true);
    let b = write_ply(&m);
    let end = b.windows(11).position(|w| w == b"end_header\n").unwrap() + 11;
    let head = std::str::from_utf8(&b[..end]).unwrap();
    assert!(
        head.contains("format binary_little_endian 1.0") && head.contains("element vertex 8"),
        "{head}"
    );
    assert!(head.contains("element face 12") && head.contains("property uchar alpha"));
    assert_eq!(b.len() - end, 8 * (24 + 4) + 12 * (1 + 12));
}

#[test]
fn obj_lists_vertices_normals_faces() {
    let s = write_obj(&cube(false));
    assert_eq!(s.lines().filter(|l| l.starts_with("v ")).count(), 8);
    assert_eq!(s.lines().filter(|l| l.starts_with("vn ")).count(), 8);
    assert_eq!(s.lines().filter(|l| l.starts_with("f ")).count(), 12);
    assert!(s.contains("f 1//1 3//3 4//4"), "1-based indices");
}

#[test]
fn stl_binary_layout_and_outward_normals() {
    let m = cube(false);
    let b = write_stl(&m);
    assert_eq!(b.len(), 84 + 50 * 12);
    assert_eq!(u32::from_le_bytes(b[80..84].try_into().unwrap()), 12);
    // The first facet (z = 0 face) points down.
    let nz = f32::from_le_bytes(b[92..96].try_into().unwrap());
    assert!((nz + 1.0).abs() < 1e-6, "{nz}");
}

#[test]
fn glb_is_valid_gltf() {
    let b = write_glb(&cube(true));
    assert_eq!(&b[0..4], b"glTF");
    assert_eq!(u32::from_le_bytes(b[4..8].try_into().unwrap()), 2);
    assert_eq!(
        u32::from_le_bytes(b[8..12].try_into().unwrap()) as usize,
        b.len()
    );
    let json_len = u32::from_le_bytes(b[12..16].try_into().unwrap()) as usize;
    assert_eq!(&b[16..20], b"JSON");
    assert_eq!(json_len % 4, 0);
    let json: serde_json::Value = serde_json::from_slice(&b[20..20 + json_len]).unwrap();
    let bin_len = u32::from_le_bytes(b[20 + json_len..24 + json_len].try_into().unwrap()) as usize;
    assert_eq!(&b[24 + json_len..28 + json_len], b"BIN\0");
    assert_eq!(
        json["buffers"][0]["byteLength"].as_u64().unwrap() as usize,
        bin_len
    );
    let attrs = &json["meshes"][0]["primitives"][0]["attributes"];
    assert_eq!(
        json["accessors"][attrs["POSITION"].as_u64().unwrap() as usize]["count"],
        8
    );
    let max: Vec<f64> = json["accessors"][attrs["POSITION"].as_u64().unwrap() as usize]["max"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    assert_eq!(max, vec![1.0, 1.0, 1.0]);
    assert!(attrs.get("COLOR_0").is_some());
    let idx = json["meshes"][0]["primitives"][0]["indices"]
        .as_u64()
        .unwrap() as usize;
    assert_eq!(json["accessors"][idx]["count"], 36);
    // Every buffer view lies inside the binary chunk.
    for v in json["bufferViews"].as_array().unwrap() {
        let end = v["byteOffset"].as_u64().unwrap() + v["byteLength"].as_u64().unwrap();
        assert!(end as usize <= bin_len);
    }
}
