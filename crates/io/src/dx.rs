//! OpenDX scalar field reader (the `gridpositions` / `gridconnections` / `array` layout written
//! by APBS, VMD volmap, GridDataFormats), ASCII or binary data.
//!
//! DX lists values with the last (z) index varying fastest; they are reordered to x-fastest.
//! The three `delta` lines are the voxel axes, so skewed grids are kept as they are.
//! [`write`] writes a volume back as ASCII DX.

use std::path::Path;

use ferromol_data::{Volume, VolumeStats};

use crate::molcommon::{parse_count, parse_f32, text_of, Lines};
use crate::{IoError, Result};

/// Reads an OpenDX file holding one regular-grid scalar field.
pub fn read(bytes: &[u8], path: &Path) -> Result<Volume> {
    // The header is ASCII; binary data may follow, so only the header part is decoded as text.
    let header_end = find_data_start(bytes).unwrap_or(bytes.len());
    let text = text_of(&bytes[..header_end]);
    let mut lines = Lines::new(&text);
    let mut counts: Option<[usize; 3]> = None;
    let mut origin: Option<[f32; 3]> = None;
    let mut deltas: Vec<[f32; 3]> = Vec::new();
    let mut array: Option<(usize, bool, bool, bool, u64)> = None; // items, binary, double, msb, line
    #[allow(clippy::while_let_on_iterator)]
    while let Some(l) = lines.next() {
        let ln = lines.line;
        let t = l.trim();
        if t.is_empty() || t.starts_with('#') {
            continue;
        }
        let f: Vec<&str> = t.split_ascii_whitespace().collect();
        match f[0] {
            "object" if t.contains("gridpositions") => {
                let k = f.iter().position(|w| *w == "counts").ok_or_else(|| {
                    IoError::at_line(path, ln, "gridpositions object without counts")
                })?;
                if f.len() < k + 4 {
                    return Err(IoError::at_line(
                        path,
                        ln,
                        "gridpositions needs three counts",
                    ));
                }
                let mut c = [0usize; 3];
                for i in 0..3 {
                    c[i] = parse_count(f[k + 1 + i], path, ln, "grid count")?;
                }
                counts = Some(c);
            }
            "origin" | "delta" => {
                if f.len() < 4 {
                    return Err(IoError::at_line(
                        path,
                        ln,
                        format!("{} needs three numbers", f[0]),
                    ));
                }
                let mut v = [0f32; 3];
                for i in 0..3 {
                    v[i] = parse_f32(f[1 + i], path, ln, f[0])?;
                }
                if f[0] == "origin" {
                    origin = Some(v);
                } else {
                    deltas.push(v);
                }
            }
            "object" if t.contains("class array") => {
                let k = f
                    .iter()
                    .position(|w| *w == "items")
                    .ok_or_else(|| IoError::at_line(path, ln, "array object without items"))?;
                let items = parse_count(f.get(k + 1).copied().unwrap_or(""), path, ln, "items")?;
                let binary = f.contains(&"binary");
                let double = f.windows(2).any(|w| w == ["type", "double"]);
                let msb = f.contains(&"msb");
                if f.windows(2).any(|w| w[0] == "rank" && w[1] != "0") {
                    return Err(IoError::at_line(
                        path,
                        ln,
                        "only rank 0 (scalar) DX arrays are supported",
                    ));
                }
                array = Some((items, binary, double, msb, ln));
                break;
            }
            _ => {}
        }
    }
    let counts = counts
        .ok_or_else(|| IoError::whole(path, "no gridpositions object (not an OpenDX grid)"))?;
    let origin = origin.ok_or_else(|| IoError::whole(path, "no origin line"))?;
    if deltas.len() != 3 {
        return Err(IoError::whole(
            path,
            format!("{} delta lines, expected 3", deltas.len()),
        ));
    }
    let (items, binary, double, msb, array_line) =
        array.ok_or_else(|| IoError::whole(path, "no data array object"))?;
    let n = counts[0]
        .checked_mul(counts[1])
        .and_then(|v| v.checked_mul(counts[2]))
        .ok_or_else(|| IoError::whole(path, "grid size overflows"))?;
    if items != n {
        return Err(IoError::at_line(
            path,
            array_line,
            format!("array has {items} items, the grid {n}"),
        ));
    }
    let start = header_end;
    let mut raw: Vec<f32> = Vec::new();
    if binary {
        let size = if double { 8 } else { 4 };
        let need = n
            .checked_mul(size)
            .ok_or_else(|| IoError::whole(path, "data size overflows"))?;
        if bytes.len() - start < need {
            return Err(IoError::at_byte(
                path,
                bytes.len() as u64,
                format!("binary data ends early: {n} values need {need} bytes"),
            ));
        }
        raw.reserve_exact(n);
        for c in bytes[start..start + need].chunks_exact(size) {
            let v = if double {
                let a: [u8; 8] = c.try_into().unwrap_or([0; 8]);
                (if msb {
                    f64::from_be_bytes(a)
                } else {
                    f64::from_le_bytes(a)
                }) as f32
            } else {
                let a: [u8; 4] = c.try_into().unwrap_or([0; 4]);
                if msb {
                    f32::from_be_bytes(a)
                } else {
                    f32::from_le_bytes(a)
                }
            };
            raw.push(v);
        }
    } else {
        let body = text_of(&bytes[start..]);
        raw.reserve_exact(n.min(body.len() / 2 + 1));
        let mut line = header_lines(&bytes[..start]);
        for l in body.split('\n') {
            line += 1;
            if raw.len() == n {
                break;
            }
            for tok in l.split_ascii_whitespace() {
                if raw.len() == n {
                    return Err(IoError::at_line(
                        path,
                        line,
                        format!("more than {n} values on the last data line"),
                    ));
                }
                match tok.parse::<f32>() {
                    Ok(v) => raw.push(v),
                    Err(_) => {
                        return Err(IoError::at_line(
                            path,
                            line,
                            format!(
                                "expected a number ({} of {n} read), found {:?}",
                                raw.len(),
                                tok.chars().take(30).collect::<String>()
                            ),
                        ))
                    }
                }
            }
        }
        if raw.len() < n {
            return Err(IoError::at_line(
                path,
                line,
                format!("file ends after {} of {n} values", raw.len()),
            ));
        }
    }
    // z-fastest → x-fastest.
    let [nx, ny, nz] = counts;
    let mut data = vec![0f32; n];
    let mut k = 0;
    for i in 0..nx {
        for j in 0..ny {
            for l in 0..nz {
                data[i + nx * (j + ny * l)] = raw[k];
                k += 1;
            }
        }
    }
    let stats = VolumeStats::of(&data);
    Ok(Volume {
        dims: counts,
        data,
        origin,
        axes: [deltas[0], deltas[1], deltas[2]],
        cell: None,
        stats,
    })
}

/// Number of newline-terminated lines in the header bytes.
fn header_lines(b: &[u8]) -> u64 {
    memchr::memchr_iter(b'\n', b).count() as u64
}

/// Byte offset just after the line of the `class array … data follows` object.
fn find_data_start(bytes: &[u8]) -> Option<usize> {
    let mut pos = 0;
    while pos < bytes.len() {
        let end = memchr::memchr(b'\n', &bytes[pos..]).map_or(bytes.len(), |i| pos + i);
        let line = &bytes[pos..end];
        if line.starts_with(b"object")
            && contains(line, b"class array")
            && contains(line, b"follows")
        {
            return Some((end + 1).min(bytes.len()));
        }
        pos = end + 1;
    }
    None
}

fn contains(h: &[u8], n: &[u8]) -> bool {
    memchr::memmem::find(h, n).is_some()
}

/// Writes a volume as ASCII OpenDX (z fastest, three values a line), as VMD and APBS do.
pub fn write(v: &Volume) -> String {
    use std::fmt::Write as _;
    let [nx, ny, nz] = v.dims;
    let n = v.len();
    let mut out = String::with_capacity(n * 14 + 512);
    let _ = writeln!(out, "# written by ferromol");
    let _ = writeln!(out, "object 1 class gridpositions counts {nx} {ny} {nz}");
    let _ = writeln!(
        out,
        "origin {} {} {}",
        v.origin[0], v.origin[1], v.origin[2]
    );
    for a in &v.axes {
        let _ = writeln!(out, "delta {} {} {}", a[0], a[1], a[2]);
    }
    let _ = writeln!(out, "object 2 class gridconnections counts {nx} {ny} {nz}");
    let _ = writeln!(
        out,
        "object 3 class array type float rank 0 items {n} data follows"
    );
    let mut k = 0;
    for i in 0..nx {
        for j in 0..ny {
            for l in 0..nz {
                let val = v.data.get(i + nx * (j + ny * l)).copied().unwrap_or(0.0);
                let _ = write!(out, "{val}");
                k += 1;
                out.push(if k % 3 == 0 { '\n' } else { ' ' });
            }
        }
    }
    if k % 3 != 0 {
        out.push('\n');
    }
    let _ = writeln!(out, "attribute \"dep\" string \"positions\"");
    let _ = writeln!(out, "object \"density\" class field");
    let _ = writeln!(out, "component \"positions\" value 1");
    let _ = writeln!(out, "component \"connections\" value 2");
    let _ = writeln!(out, "component \"data\" value 3");
    out
}
