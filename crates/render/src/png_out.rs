//! PNG output with the project that made the picture embedded in a text chunk.

use crate::error::{RenderError, Result};
use crate::target::RgbaImage;
use std::path::Path;

/// Keyword of the text chunk holding the project.
pub const PROJECT_KEYWORD: &str = "ferromol project";

fn err(path: &Path, e: impl std::fmt::Display) -> RenderError {
    RenderError::Image {
        path: path.display().to_string(),
        message: e.to_string(),
    }
}

/// Writes `image` as an 8-bit RGBA PNG; `project_text` goes into a `tEXt` chunk
/// (an `iTXt` one when the text is not Latin-1) under [`PROJECT_KEYWORD`].
pub fn write_png(path: &Path, image: &RgbaImage, project_text: Option<&str>) -> Result<()> {
    let file = std::fs::File::create(path).map_err(|e| err(path, e))?;
    let w = std::io::BufWriter::new(file);
    encode(w, image, project_text).map_err(|e| err(path, e))
}

/// Encodes `image` as PNG into `w` (see [`write_png`]).
pub fn encode<W: std::io::Write>(
    w: W,
    image: &RgbaImage,
    project_text: Option<&str>,
) -> Result<(), png::EncodingError> {
    let mut enc = png::Encoder::new(w, image.width, image.height);
    enc.set_color(png::ColorType::Rgba);
    enc.set_depth(png::BitDepth::Eight);
    if let Some(text) = project_text {
        if text.chars().all(|c| (c as u32) < 256) {
            enc.add_text_chunk(PROJECT_KEYWORD.into(), text.into())?;
        } else {
            enc.add_itxt_chunk(PROJECT_KEYWORD.into(), text.into())?;
        }
    }
    let mut writer = enc.write_header()?;
    writer.write_image_data(&image.pixels)?;
    writer.finish()
}

fn open(path: &Path) -> Result<png::Reader<std::io::BufReader<std::fs::File>>> {
    let file = std::fs::File::open(path).map_err(|e| err(path, e))?;
    let mut dec = png::Decoder::new(std::io::BufReader::new(file));
    dec.set_transformations(png::Transformations::EXPAND | png::Transformations::STRIP_16);
    dec.read_info().map_err(|e| err(path, e))
}

/// The project text embedded by [`write_png`], if the file has one.
pub fn read_png_project(path: &Path) -> Option<String> {
    let reader = open(path).ok()?;
    let info = reader.info();
    if let Some(t) = info
        .uncompressed_latin1_text
        .iter()
        .find(|t| t.keyword == PROJECT_KEYWORD)
    {
        return Some(t.text.clone());
    }
    if let Some(t) = info
        .compressed_latin1_text
        .iter()
        .find(|t| t.keyword == PROJECT_KEYWORD)
    {
        return t.get_text().ok();
    }
    info.utf8_text
        .iter()
        .find(|t| t.keyword == PROJECT_KEYWORD)
        .and_then(|t| t.get_text().ok())
}

/// Reads a PNG as RGBA8 (grey and RGB are widened, alpha added as opaque).
pub fn read_png(path: &Path) -> Result<RgbaImage> {
    let mut reader = open(path)?;
    let size = reader
        .output_buffer_size()
        .ok_or_else(|| err(path, "image too large"))?;
    let mut buf = vec![0; size];
    let out = reader.next_frame(&mut buf).map_err(|e| err(path, e))?;
    buf.truncate(out.buffer_size());
    let (w, h) = (out.width, out.height);
    let n = (w * h) as usize;
    let pixels = match out.color_type {
        png::ColorType::Rgba => buf,
        png::ColorType::Rgb => buf
            .chunks(3)
            .flat_map(|c| [c[0], c[1], c[2], 255])
            .collect(),
        png::ColorType::GrayscaleAlpha => buf
            .chunks(2)
            .flat_map(|c| [c[0], c[0], c[0], c[1]])
            .collect(),
        png::ColorType::Grayscale => buf.iter().flat_map(|&g| [g, g, g, 255]).collect(),
        png::ColorType::Indexed => return Err(err(path, "indexed PNG not expanded")),
    };
    if pixels.len() != n * 4 {
        return Err(err(path, "unexpected pixel buffer size"));
    }
    Ok(RgbaImage {
        width: w,
        height: h,
        pixels,
    })
}
