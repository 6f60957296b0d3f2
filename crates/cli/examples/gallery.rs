//! The representation gallery: every representation × a few colour themes on a protein
//! (adenylate kinase), a protein–DNA complex (3MHT) and a protein–ligand complex (1HVR), as one
//! PNG grid, with Mol*'s renders of the same structures (from `../shared/reference-images/`)
//! in a row under each structure, below the columns they correspond to, for judging the look
//! side by side. A text legend beside the PNG names rows and columns.
//!
//! `cargo run -p ferromol-cli --example gallery -- OUT.png [TILE_PX]` (or `scripts/gallery.sh`).

#[path = "../tests/support/repr_scenes.rs"]
mod repr_scenes;

use ferromol_render::{read_png, write_png, PostSettings, RenderContext, Renderer, RgbaImage};
use repr_scenes::{default_preset, repo, scene, structure, Repr};
use std::fmt::Write as _;

/// Columns: a label, the representations (theme filled in per row) and the Mol* view shown
/// under it, if any.
fn columns() -> Vec<(&'static str, Vec<Repr>, Option<&'static str>)> {
    let polymer = "protein or nucleic";
    let one = |m, sel| vec![Repr::new(m, sel)];
    let mut cols = vec![
        ("default preset", default_preset(), Some("default")),
        ("cartoon", one("CartoonRenderer", polymer), None),
        ("backbone", one("BackboneRenderer", polymer), None),
        (
            "spacefill",
            one("SpacefillRenderer", "not water"),
            Some("spacefill"),
        ),
        (
            "ball-and-stick",
            one("BallAndStickRenderer", "not water"),
            None,
        ),
        ("licorice", one("LicoriceRenderer", "not water"), None),
        ("lines", one("LinesRenderer", "not water"), None),
        ("points", one("PointsRenderer", "not water"), None),
        (
            "gaussian-surface",
            one("GaussianSurfaceRenderer", polymer),
            Some("gaussian-surface"),
        ),
    ];
    let registry = ferromol_modules::registry();
    if registry
        .modules()
        .iter()
        .any(|m| m.name == "MolecularSurface")
    {
        let surface = |kind: &str| Repr {
            params: vec![("kind", kind.to_string())],
            ..Repr::new("MolecularSurface", polymer)
        };
        cols.push(("molecular-surface (ses)", vec![surface("ses")], None));
        cols.push(("sas", vec![surface("sas")], None));
    } else {
        eprintln!("gallery: no MolecularSurface module in this build; SES/SAS columns left out");
    }
    cols
}

/// Rows: the structures (file, Mol* image stem) and the themes (`None`: each renderer's own).
const STRUCTURES: [(&str, &str); 3] = [
    ("adk_open.pdb", "adk_open"),
    ("pdb3mht.pdb", "pdb3mht"),
    ("1hvr.pdb", "1hvr"),
];
const THEMES: [Option<&str>; 4] = [
    None,
    Some("chain"),
    Some("secondary-structure"),
    Some("b-factor"),
];

/// Copies `src` into `dst` at `(x, y)`.
fn blit(dst: &mut RgbaImage, src: &RgbaImage, x: u32, y: u32) {
    for row in 0..src.height.min(dst.height.saturating_sub(y)) {
        let s = (row * src.width * 4) as usize;
        let d = (((y + row) * dst.width + x) * 4) as usize;
        let n = (src.width.min(dst.width - x) * 4) as usize;
        dst.pixels[d..d + n].copy_from_slice(&src.pixels[s..s + n]);
    }
}

/// `img` shrunk (box filter) to fit a `tile × tile` square, centred on white.
fn fit(img: &RgbaImage, tile: u32) -> RgbaImage {
    let scale = (img.width.max(img.height) as f32 / tile as f32).max(1.0);
    let (w, h) = (
        (img.width as f32 / scale) as u32,
        (img.height as f32 / scale) as u32,
    );
    let mut out = RgbaImage::new(tile, tile);
    out.pixels.fill(255);
    let (ox, oy) = ((tile - w) / 2, (tile - h) / 2);
    for y in 0..h {
        for x in 0..w {
            let (x0, y0) = ((x as f32 * scale) as u32, (y as f32 * scale) as u32);
            let (x1, y1) = (
                (((x + 1) as f32 * scale) as u32).min(img.width),
                (((y + 1) as f32 * scale) as u32).min(img.height),
            );
            let mut acc = [0u32; 4];
            let mut n = 0;
            for sy in y0..y1.max(y0 + 1) {
                for sx in x0..x1.max(x0 + 1) {
                    let i = ((sy * img.width + sx) * 4) as usize;
                    for (a, &p) in acc.iter_mut().zip(&img.pixels[i..i + 4]) {
                        *a += p as u32;
                    }
                    n += 1;
                }
            }
            let o = (((oy + y) * tile + ox + x) * 4) as usize;
            for (p, a) in out.pixels[o..o + 4].iter_mut().zip(acc) {
                *p = (a / n) as u8;
            }
        }
    }
    out
}

/// The part of a Mol* screenshot that is not its background (#fcfbf9), with a small margin,
/// leaving out the axes helper in the bottom-left corner.
fn crop_to_content(img: &RgbaImage) -> RgbaImage {
    let (mut x0, mut y0, mut x1, mut y1) = (u32::MAX, u32::MAX, 0, 0);
    let corner = (img.width / 8, img.height * 7 / 8);
    for y in 0..img.height {
        for x in 0..img.width {
            if x < corner.0 && y > corner.1 {
                continue;
            }
            let i = ((y * img.width + x) * 4) as usize;
            let p = &img.pixels[i..i + 3];
            if p.iter()
                .zip([0xfc, 0xfb, 0xf9])
                .any(|(&a, b)| a.abs_diff(b) > 12)
            {
                (x0, y0, x1, y1) = (x0.min(x), y0.min(y), x1.max(x), y1.max(y));
            }
        }
    }
    if x0 > x1 {
        return img.clone();
    }
    let m = 8;
    let (x0, y0) = (x0.saturating_sub(m), y0.saturating_sub(m));
    let (x1, y1) = ((x1 + m).min(img.width - 1), (y1 + m).min(img.height - 1));
    let mut out = RgbaImage::new(x1 - x0 + 1, y1 - y0 + 1);
    for y in 0..out.height {
        let s = (((y0 + y) * img.width + x0) * 4) as usize;
        let d = (y * out.width * 4) as usize;
        let n = (out.width * 4) as usize;
        out.pixels[d..d + n].copy_from_slice(&img.pixels[s..s + n]);
    }
    out
}

fn main() -> Result<(), String> {
    let mut args = std::env::args().skip(1);
    let out = args.next().unwrap_or_else(|| "gallery.png".into());
    let tile: u32 = args
        .next()
        .map(|t| t.parse().map_err(|_| format!("bad tile size `{t}`")))
        .transpose()?
        .unwrap_or(200);
    let ctx = RenderContext::new_headless().map_err(|e| e.to_string())?;
    let mut renderer = Renderer::new(&ctx).map_err(|e| e.to_string())?;
    // The CLI's default look (SSAO, FXAA), as `ferromol render` draws.
    renderer.set_post(PostSettings::default());
    let cols = columns();
    let rows = STRUCTURES.len() * (THEMES.len() + 1);
    let gap = 2;
    let (w, h) = (cols.len() as u32 * (tile + gap), rows as u32 * (tile + gap));
    let mut sheet = RgbaImage::new(w, h);
    sheet
        .pixels
        .chunks_mut(4)
        .for_each(|p| p.copy_from_slice(&[128, 128, 128, 255]));
    let mut legend = format!(
        "ferromol representation gallery ({tile} px tiles)\ncolumns: {}\nrows:\n",
        cols.iter().map(|c| c.0).collect::<Vec<_>>().join(" | ")
    );
    let mut row = 0u32;
    for (file, stem) in STRUCTURES {
        let path = structure(file);
        for theme in THEMES {
            let _ = writeln!(
                legend,
                "  {row:2}: {file}, theme {}",
                theme.unwrap_or("(each representation's default)")
            );
            for (c, (label, reprs, _)) in cols.iter().enumerate() {
                let reprs: Vec<Repr> = reprs.iter().cloned().map(|r| Repr { theme, ..r }).collect();
                let started = std::time::Instant::now();
                let s = scene(&path, &reprs, tile).map_err(|e| format!("{file} {label}: {e}"))?;
                let img = renderer
                    .render_scene(&s, tile, tile)
                    .map_err(|e| format!("{file} {label}: {e}"))?;
                eprintln!(
                    "{file} {label} {}: {} ms",
                    theme.unwrap_or("default"),
                    started.elapsed().as_millis()
                );
                blit(
                    &mut sheet,
                    &img,
                    c as u32 * (tile + gap),
                    row * (tile + gap),
                );
            }
            row += 1;
        }
        let _ = writeln!(
            legend,
            "  {row:2}: {file}, Mol* 5.11 under the matching columns"
        );
        for (c, (_, _, molstar)) in cols.iter().enumerate() {
            let Some(view) = molstar else { continue };
            let p = repo()
                .join("../shared/reference-images")
                .join(format!("molstar-{stem}-{view}.png"));
            match read_png(&p) {
                Ok(img) => blit(
                    &mut sheet,
                    &fit(&crop_to_content(&img), tile),
                    c as u32 * (tile + gap),
                    row * (tile + gap),
                ),
                Err(e) => eprintln!("gallery: {}: {e}", p.display()),
            }
        }
        row += 1;
    }
    write_png(std::path::Path::new(&out), &sheet, None).map_err(|e| format!("{out}: {e}"))?;
    let legend_path = format!("{}.txt", out.trim_end_matches(".png"));
    std::fs::write(&legend_path, legend).map_err(|e| format!("{legend_path}: {e}"))?;
    eprintln!("wrote {out} ({w}×{h}) and {legend_path}");
    Ok(())
}
