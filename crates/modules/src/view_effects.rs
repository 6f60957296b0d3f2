//! `View3D`'s image-effect parameters: the post-processing chain the raster engine runs
//! (read by frontends by name) and the backdrop (gradients, image, skybox) that becomes
//! part of the scene, so both engines draw it.

use crate::view::View3D;
use ferromol_core::{Color, Context, ModuleBuilder, ModuleError, Param, PathExistence, PathKind};
use ferromol_data::scene::{Background, BackgroundImage, GradientDirection, Skybox};
use std::path::Path;
use std::sync::Arc;

/// Antialiasing filters of `post::antialias`.
pub const ANTIALIAS: &[&str] = &["off", "fxaa", "smaa"];
/// Backdrop kinds of `background::kind`.
pub const BACKGROUNDS: &[&str] = &[
    "color",
    "vertical",
    "horizontal",
    "radial",
    "image",
    "skybox",
];
/// Skybox face files looked for in a skybox directory, in cube-map order.
pub const SKYBOX_FACES: [&str; 6] = ["px.png", "nx.png", "py.png", "ny.png", "pz.png", "nz.png"];

/// Declares the `post::*` parameters (Mol*'s defaults: occlusion and SMAA on, the rest off).
pub(crate) fn declare_post(b: &mut ModuleBuilder<View3D>) {
    b.bool(
        "post::ssao",
        "screen-space ambient occlusion (on in Mol*)",
        true,
    );
    b.bool(
        "post::ssao::multi_scale",
        "multi-scale occlusion: radii 2, 5, 8 and 11 Å, the strongest kept",
        false,
    );
    b.bool(
        "post::outline",
        "outlines at depth edges (off in Mol*)",
        false,
    );
    b.enumeration(
        "post::antialias",
        "antialiasing filter: SMAA (Mol*'s default), FXAA or none",
        ANTIALIAS,
        "smaa",
    );
    b.bool(
        "post::shadows",
        "screen-space shadows: march the depth buffer towards the light",
        false,
    );
    b.int(
        "post::shadows::steps",
        "shadow march steps per pixel",
        16,
        1,
        256,
    );
    b.float(
        "post::shadows::distance",
        "how far towards the light occluders are looked for (Å)",
        3.0,
        0.0,
        256.0,
    );
    b.float(
        "post::shadows::tolerance",
        "thickest gap (Å) in front of the ray that still blocks the light",
        1.0,
        0.0,
        10.0,
    );
    b.float(
        "post::shadows::intensity",
        "how dark a full shadow is (0 none, 1 black)",
        0.5,
        0.0,
        1.0,
    );
    b.bool(
        "post::bloom",
        "bloom: a glow around emissive or bright pixels",
        false,
    );
    b.enumeration(
        "post::bloom::source",
        "what glows: emissive objects (Mol*) or pixels above the luminance threshold",
        &["emissive", "luminance"],
        "emissive",
    );
    b.float(
        "post::bloom::strength",
        "how much glow is added",
        1.0,
        0.0,
        3.0,
    );
    b.float(
        "post::bloom::radius",
        "how far the glow reaches (0 tight, 1 wide)",
        0.0,
        0.0,
        1.0,
    );
    b.float(
        "post::bloom::threshold",
        "luminance above which pixels glow (luminance source)",
        0.0,
        0.0,
        1.0,
    );
    b.bool(
        "post::dof",
        "depth of field: blur away from the focus",
        false,
    );
    b.enumeration(
        "post::dof::focus",
        "focus shape: a plane facing the camera, or a sphere around the eye",
        &["plane", "sphere"],
        "plane",
    );
    b.float(
        "post::dof::distance",
        "focus distance from the eye (Å); 0 focuses on the camera target",
        0.0,
        0.0,
        1e6,
    );
    b.float(
        "post::dof::in_focus",
        "depth range (Å) around the focus that stays sharp",
        20.0,
        0.0,
        1e5,
    );
    b.float(
        "post::dof::spread",
        "distance (Å) beyond the sharp range over which the blur reaches full size",
        20.0,
        0.001,
        1e5,
    );
    b.float(
        "post::dof::blur",
        "largest blur radius in pixels",
        9.0,
        0.0,
        64.0,
    );
}

/// The backdrop parameters.
pub(crate) struct BackdropParams {
    kind: Param<String>,
    color2: Param<Color>,
    image: Param<String>,
    skybox: Param<String>,
}

impl BackdropParams {
    /// Declares `background::kind`, `background::color2`, `background::image`, `background::skybox`.
    pub(crate) fn declare(b: &mut ModuleBuilder<View3D>) -> BackdropParams {
        BackdropParams {
            kind: b.enumeration(
                "background::kind",
                "backdrop: the flat colour, gradients from `background` to `background::color2`, an image or a skybox",
                BACKGROUNDS,
                "color",
            ),
            color2: b.color(
                "background::color2",
                "second gradient colour (bottom, right or edge)",
                Color([0.6, 0.6, 0.65, 1.0]),
            ),
            image: b.file_path(
                "background::image",
                "PNG shown behind the scene, scaled to cover the frame",
                PathKind::File,
                PathExistence::Any,
                &["png"],
            ),
            skybox: b.string(
                "background::skybox",
                "skybox: an equirectangular PNG, a directory with px/nx/py/ny/pz/nz.png, or six comma-separated face PNGs (+x,-x,+y,-y,+z,-z)",
                "",
            ),
        }
    }

    /// The backdrop the parameters ask for, over the flat colour `first`.
    pub(crate) fn backdrop(
        &self,
        ctx: &Context,
        first: [f32; 4],
    ) -> Result<Option<Background>, ModuleError> {
        let second = ctx.param(&self.color2).0;
        let err = |e: String| ctx.error(e);
        let gradient = |direction| Background::Gradient {
            from: first,
            to: second,
            direction,
        };
        Ok(match ctx.param(&self.kind).as_str() {
            "vertical" => Some(gradient(GradientDirection::Vertical)),
            "horizontal" => Some(gradient(GradientDirection::Horizontal)),
            "radial" => Some(Background::Radial {
                center: first,
                edge: second,
            }),
            "image" => {
                let p = ctx.param(&self.image);
                if p.is_empty() {
                    return Err(err(format!(
                        "background::kind is image but no file is set: set `::{}::background::image`",
                        ctx.module_name()
                    )));
                }
                Some(Background::Image(Arc::new(
                    load_png(Path::new(&p)).map_err(err)?,
                )))
            }
            "skybox" => {
                let s = ctx.param(&self.skybox);
                if s.trim().is_empty() {
                    return Err(err(format!(
                        "background::kind is skybox but no images are set: set `::{}::background::skybox`",
                        ctx.module_name()
                    )));
                }
                Some(Background::Skybox(load_skybox(&s).map_err(err)?))
            }
            _ => None,
        })
    }
}

/// A skybox from `spec`: six comma-separated faces, a directory of [`SKYBOX_FACES`], or one
/// equirectangular image.
pub fn load_skybox(spec: &str) -> Result<Skybox, String> {
    let paths: Vec<std::path::PathBuf> = if spec.contains(',') {
        spec.split(',').map(|p| p.trim().into()).collect()
    } else if Path::new(spec).is_dir() {
        SKYBOX_FACES
            .iter()
            .map(|f| Path::new(spec).join(f))
            .collect()
    } else {
        return Ok(Skybox::Equirect(Arc::new(load_png(Path::new(spec))?)));
    };
    if paths.len() != 6 {
        return Err(format!(
            "skybox `{spec}`: {} faces given, 6 needed (+x,-x,+y,-y,+z,-z)",
            paths.len()
        ));
    }
    let faces: Vec<BackgroundImage> = paths
        .iter()
        .map(|p| load_png(p))
        .collect::<Result<_, _>>()?;
    let (w, h) = (faces[0].width, faces[0].height);
    if let Some((i, f)) = faces
        .iter()
        .enumerate()
        .find(|(_, f)| (f.width, f.height) != (w, h) || f.width != f.height)
    {
        return Err(format!(
            "{}: skybox faces must be square and the same size ({}×{}; the first is {w}×{h})",
            paths[i].display(),
            f.width,
            f.height
        ));
    }
    let faces: [BackgroundImage; 6] = faces.try_into().map_err(|_| "six faces".to_string())?;
    Ok(Skybox::Cube(Arc::new(faces)))
}

/// Reads a PNG as RGBA8 (grey and RGB widened, opaque alpha added); errors name the file.
pub fn load_png(path: &Path) -> Result<BackgroundImage, String> {
    let err = |e: &dyn std::fmt::Display| format!("{}: {e}", path.display());
    let file = std::fs::File::open(path).map_err(|e| err(&e))?;
    let mut dec = png::Decoder::new(std::io::BufReader::new(file));
    dec.set_transformations(png::Transformations::EXPAND | png::Transformations::STRIP_16);
    let mut reader = dec.read_info().map_err(|e| err(&e))?;
    let size = reader
        .output_buffer_size()
        .ok_or_else(|| err(&"image too large"))?;
    let mut buf = vec![0; size];
    let out = reader.next_frame(&mut buf).map_err(|e| err(&e))?;
    buf.truncate(out.buffer_size());
    let pixels: Vec<u8> = match out.color_type {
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
        png::ColorType::Indexed => return Err(err(&"indexed PNG not expanded")),
    };
    if pixels.len() != (out.width * out.height * 4) as usize {
        return Err(err(&"unexpected pixel buffer size"));
    }
    Ok(BackgroundImage {
        width: out.width,
        height: out.height,
        pixels,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    const PNG: &str = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../render/tests/references/background_vertical.png"
    );

    #[test]
    fn pngs_load_and_bad_files_name_themselves() {
        let img = load_png(Path::new(PNG)).unwrap();
        assert_eq!((img.width, img.height), (160, 120));
        assert_eq!(img.pixels.len(), 160 * 120 * 4);
        let e = load_png(Path::new("/nonexistent/sky.png")).unwrap_err();
        assert!(e.contains("/nonexistent/sky.png"), "{e}");
        let bad = concat!(env!("CARGO_MANIFEST_DIR"), "/Cargo.toml");
        let e = load_png(Path::new(bad)).unwrap_err();
        assert!(e.contains("Cargo.toml"), "{e}");
        // An equirectangular skybox is one image; faces must be six square ones.
        assert!(matches!(load_skybox(PNG), Ok(Skybox::Equirect(_))));
        let e = load_skybox(&format!("{PNG},{PNG}")).unwrap_err();
        assert!(e.contains("2 faces"), "{e}");
        let six = [PNG; 6].join(",");
        let e = load_skybox(&six).unwrap_err();
        assert!(e.contains("square"), "{e}");
    }
}
