//! PNG writing with the embedded project text (no GPU needed).

use ferromol_render::{read_png, read_png_project, write_png, RgbaImage};

fn tmp(name: &str) -> std::path::PathBuf {
    let d = std::path::PathBuf::from(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../target/render-test-output"
    ));
    std::fs::create_dir_all(&d).unwrap();
    d.join(name)
}

fn gradient() -> RgbaImage {
    let mut img = RgbaImage::new(37, 21);
    for (i, p) in img.pixels.chunks_mut(4).enumerate() {
        p.copy_from_slice(&[
            (i % 256) as u8,
            (i / 3 % 256) as u8,
            200,
            (255 - i % 100) as u8,
        ]);
    }
    img
}

#[test]
fn project_text_round_trips_in_text_chunk() {
    let path = tmp("project.png");
    let project = "mmCreateView(\"v\", \"::view\", \"view\")\nmmSetParamValue(\"::data::file\", \"1ubq.pdb\")\n";
    let img = gradient();
    write_png(&path, &img, Some(project)).unwrap();
    assert_eq!(read_png_project(&path).as_deref(), Some(project));
    assert_eq!(read_png(&path).unwrap(), img);
    // The chunk really is tEXt with our keyword.
    let bytes = std::fs::read(&path).unwrap();
    let pos = bytes
        .windows(4)
        .position(|w| w == b"tEXt")
        .expect("tEXt chunk");
    assert!(bytes[pos + 4..].starts_with(b"ferromol project\0"));
}

#[test]
fn non_latin1_project_text_round_trips() {
    let path = tmp("project_utf8.png");
    let project = "-- Ångström → 蛋白质";
    write_png(&path, &gradient(), Some(project)).unwrap();
    assert_eq!(read_png_project(&path).as_deref(), Some(project));
}

#[test]
fn png_without_project_has_none() {
    let path = tmp("plain.png");
    write_png(&path, &gradient(), None).unwrap();
    assert_eq!(read_png_project(&path), None);
    assert_eq!(
        read_png_project(std::path::Path::new("/nonexistent/x.png")),
        None
    );
}
