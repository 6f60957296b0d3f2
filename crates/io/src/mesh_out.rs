//! Writing meshes for other programs: PLY (binary), OBJ, STL (binary) and glTF binary (GLB).

use ferromol_data::Mesh;

/// Normals for writing: the mesh's own, or area-weighted ones computed here.
fn normals_of(mesh: &Mesh) -> Vec<[f32; 3]> {
    match &mesh.normals {
        Some(n) => n.clone(),
        None => {
            let mut m = mesh.clone();
            m.compute_normals();
            m.normals.unwrap_or_default()
        }
    }
}

/// Binary little-endian PLY with positions, normals, optional RGBA colours and triangles.
pub fn write_ply(mesh: &Mesh) -> Vec<u8> {
    let normals = normals_of(mesh);
    let mut head = format!(
        "ply\nformat binary_little_endian 1.0\ncomment written by ferromol {}\nelement vertex {}\n\
         property float x\nproperty float y\nproperty float z\n\
         property float nx\nproperty float ny\nproperty float nz\n",
        env!("CARGO_PKG_VERSION"),
        mesh.positions.len()
    );
    if mesh.colors.is_some() {
        head.push_str(
            "property uchar red\nproperty uchar green\nproperty uchar blue\nproperty uchar alpha\n",
        );
    }
    head.push_str(&format!(
        "element face {}\nproperty list uchar uint vertex_indices\nend_header\n",
        mesh.triangles.len()
    ));
    let mut out = head.into_bytes();
    for (i, p) in mesh.positions.iter().enumerate() {
        for v in p.iter().chain(&normals[i]) {
            out.extend_from_slice(&v.to_le_bytes());
        }
        if let Some(c) = &mesh.colors {
            out.extend_from_slice(&c[i]);
        }
    }
    for t in &mesh.triangles {
        out.push(3);
        for i in t {
            out.extend_from_slice(&i.to_le_bytes());
        }
    }
    out
}

/// Wavefront OBJ with vertex normals.
pub fn write_obj(mesh: &Mesh) -> String {
    use std::fmt::Write;
    let normals = normals_of(mesh);
    let mut s = format!("# written by ferromol {}\n", env!("CARGO_PKG_VERSION"));
    for p in &mesh.positions {
        let _ = writeln!(s, "v {} {} {}", p[0], p[1], p[2]);
    }
    for n in &normals {
        let _ = writeln!(s, "vn {} {} {}", n[0], n[1], n[2]);
    }
    for t in &mesh.triangles {
        let [a, b, c] = t.map(|i| i + 1);
        let _ = writeln!(s, "f {a}//{a} {b}//{b} {c}//{c}");
    }
    s
}

/// Binary STL (facet normals from the triangles, as STL readers expect).
pub fn write_stl(mesh: &Mesh) -> Vec<u8> {
    let mut out = vec![0u8; 80];
    let title = format!("ferromol {} surface", env!("CARGO_PKG_VERSION"));
    out[..title.len()].copy_from_slice(title.as_bytes());
    out.extend_from_slice(&(mesh.triangles.len() as u32).to_le_bytes());
    for t in &mesh.triangles {
        let [a, b, c] = t.map(|i| mesh.positions[i as usize]);
        let u = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
        let v = [c[0] - a[0], c[1] - a[1], c[2] - a[2]];
        let mut n = [
            u[1] * v[2] - u[2] * v[1],
            u[2] * v[0] - u[0] * v[2],
            u[0] * v[1] - u[1] * v[0],
        ];
        let len = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
        if len > 0.0 {
            n = n.map(|x| x / len);
        }
        for v in n.iter().chain(&a).chain(&b).chain(&c) {
            out.extend_from_slice(&v.to_le_bytes());
        }
        out.extend_from_slice(&0u16.to_le_bytes());
    }
    out
}

fn pad4(buf: &mut Vec<u8>, byte: u8) {
    while !buf.len().is_multiple_of(4) {
        buf.push(byte);
    }
}

/// glTF 2.0 binary with one mesh primitive: POSITION, NORMAL, COLOR_0 (when present), indices.
pub fn write_glb(mesh: &Mesh) -> Vec<u8> {
    let normals = normals_of(mesh);
    let mut bin = Vec::new();
    let mut views = Vec::new();
    let mut push_view = |bin: &mut Vec<u8>, bytes: &[u8], target: u32| {
        let offset = bin.len();
        bin.extend_from_slice(bytes);
        pad4(bin, 0);
        views.push(format!(
            r#"{{"buffer":0,"byteOffset":{offset},"byteLength":{},"target":{target}}}"#,
            bytes.len()
        ));
        views.len() - 1
    };
    let floats = |v: &[[f32; 3]]| {
        v.iter()
            .flatten()
            .flat_map(|f| f.to_le_bytes())
            .collect::<Vec<u8>>()
    };
    let (lo, hi) = mesh.bounds().unwrap_or(([0.0; 3], [0.0; 3]));
    let n = mesh.positions.len();
    let pos_view = push_view(&mut bin, &floats(&mesh.positions), 34962);
    let nrm_view = push_view(&mut bin, &floats(&normals), 34962);
    let mut accessors = vec![
        format!(
            r#"{{"bufferView":{pos_view},"componentType":5126,"count":{n},"type":"VEC3","min":[{},{},{}],"max":[{},{},{}]}}"#,
            lo[0], lo[1], lo[2], hi[0], hi[1], hi[2]
        ),
        format!(r#"{{"bufferView":{nrm_view},"componentType":5126,"count":{n},"type":"VEC3"}}"#),
    ];
    let mut attributes = r#""POSITION":0,"NORMAL":1"#.to_string();
    if let Some(colors) = &mesh.colors {
        let bytes: Vec<u8> = colors.iter().flatten().copied().collect();
        let v = push_view(&mut bin, &bytes, 34962);
        accessors.push(format!(
            r#"{{"bufferView":{v},"componentType":5121,"normalized":true,"count":{n},"type":"VEC4"}}"#
        ));
        attributes.push_str(&format!(r#","COLOR_0":{}"#, accessors.len() - 1));
    }
    let idx: Vec<u8> = mesh
        .triangles
        .iter()
        .flatten()
        .flat_map(|i| i.to_le_bytes())
        .collect();
    let idx_view = push_view(&mut bin, &idx, 34963);
    accessors.push(format!(
        r#"{{"bufferView":{idx_view},"componentType":5125,"count":{},"type":"SCALAR"}}"#,
        mesh.triangles.len() * 3
    ));
    let indices = accessors.len() - 1;
    let json = format!(
        r#"{{"asset":{{"version":"2.0","generator":"ferromol {}"}},"scene":0,"scenes":[{{"nodes":[0]}}],"nodes":[{{"mesh":0}}],"meshes":[{{"primitives":[{{"attributes":{{{attributes}}},"indices":{indices},"mode":4}}]}}],"buffers":[{{"byteLength":{}}}],"bufferViews":[{}],"accessors":[{}]}}"#,
        env!("CARGO_PKG_VERSION"),
        bin.len(),
        views.join(","),
        accessors.join(",")
    );
    let mut json = json.into_bytes();
    pad4(&mut json, b' ');
    let total = 12 + 8 + json.len() + 8 + bin.len();
    let mut out = Vec::with_capacity(total);
    out.extend_from_slice(b"glTF");
    out.extend_from_slice(&2u32.to_le_bytes());
    out.extend_from_slice(&(total as u32).to_le_bytes());
    out.extend_from_slice(&(json.len() as u32).to_le_bytes());
    out.extend_from_slice(b"JSON");
    out.extend_from_slice(&json);
    out.extend_from_slice(&(bin.len() as u32).to_le_bytes());
    out.extend_from_slice(b"BIN\0");
    out.extend_from_slice(&bin);
    out
}
