//! The headless frontend: renders a graph's views with the GPU raster engine or the CPU ray
//! tracer, for scripts (`mmRenderNextFrame`, `mmScreenshot`) and for `ferromol render`.

use ferromol_core::{FrameRequest, GetData, Graph, ModuleId};
use ferromol_data::scene::Scene;
use ferromol_modules::ViewCall;
use ferromol_raytrace::{Mode, RenderOptions, Shadows, Tracer};
use ferromol_render::{PostSettings, RenderContext, RenderError, Renderer, RgbaImage};
use ferromol_script::Frontend;
use std::path::Path;
use std::time::Instant;

/// Renders views offscreen; the GPU context is made on first use, and when none exists
/// `auto` views fall back to the CPU engine.
#[derive(Default)]
pub struct HeadlessFrontend {
    gpu: Option<Result<Renderer, String>>,
    size: Option<(u32, u32)>,
    /// The scene the GPU renderer holds, so a restyled scene only updates styles.
    uploaded: Option<std::sync::Arc<Scene>>,
}

/// Every view module of the graph, in creation order.
pub fn views(graph: &Graph) -> Vec<ModuleId> {
    graph
        .module_ids()
        .filter(|id| graph.info(*id).is_view)
        .collect()
}

/// What a view asks the engines for.
struct ViewJob {
    name: String,
    scene: std::sync::Arc<Scene>,
    width: u32,
    height: u32,
    engine: String,
    cpu: RenderOptions,
    gpu: PostSettings,
    transparency: ferromol_render::TransparencySettings,
}

impl HeadlessFrontend {
    /// The GPU renderer, or why there is none (remembered, so a missing adapter is looked
    /// for once).
    fn gpu(&mut self) -> Result<&mut Renderer, String> {
        let slot = self.gpu.get_or_insert_with(|| {
            let ctx = RenderContext::new_headless().map_err(|e| match e {
                RenderError::NoAdapter { .. } => {
                    format!("{e}; or use the CPU engine (--engine cpu)")
                }
                other => other.to_string(),
            })?;
            tracing::info!(adapter = ctx.adapter_name(), "GPU adapter");
            Renderer::new(&ctx).map_err(|e| e.to_string())
        });
        slot.as_mut().map_err(|e| e.clone())
    }

    fn job(&self, graph: &Graph, view: ModuleId) -> Result<ViewJob, String> {
        let name = graph.name(view).to_string();
        let param = |p: &str| {
            graph
                .param(&format!("::{name}::{p}"))
                .map_err(|e| e.to_string())
        };
        let int = |p: &str| -> Result<u32, String> {
            param(p)?
                .parse()
                .map_err(|_| format!("bad `::{name}::{p}`"))
        };
        let (width, height) = match self.size {
            Some(s) => s,
            None => (int("width")?, int("height")?),
        };
        let ao = int("quality::ao_samples")?;
        let cpu = RenderOptions {
            mode: if ao > 0 {
                Mode::AmbientOcclusion {
                    samples: ao,
                    distance: 0.0,
                }
            } else {
                Mode::Shaded
            },
            shadows: match param("quality::shadows")?.as_str() {
                "hard" => Shadows::Hard,
                "soft" => Shadows::Soft {
                    angle_deg: 4.0,
                    samples: 8,
                },
                _ => Shadows::Off,
            },
            samples_per_pixel: int("quality::samples")?.max(1),
            ..RenderOptions::default()
        };
        let started = Instant::now();
        let scene = graph
            .pull::<GetData<ViewCall>>(&format!("::{name}::view"), FrameRequest::default())
            .map_err(|e| e.to_string())?
            .data;
        tracing::info!(view = %name, ms = started.elapsed().as_millis() as u64, "scene built");
        let engine = param("engine")?;
        let gpu =
            ferromol_render::view_params::post_settings(&param, int("quality::samples")?.max(1))?;
        let transparency = ferromol_render::view_params::transparency_settings(param)?;
        Ok(ViewJob {
            transparency,
            name: name.clone(),
            scene,
            width,
            height,
            engine,
            cpu,
            gpu,
        })
    }

    /// Whether a job goes to the CPU: asked for, or `auto` with no GPU adapter.
    fn use_cpu(&mut self, job: &ViewJob) -> Result<bool, String> {
        match job.engine.as_str() {
            "cpu" => Ok(true),
            "gpu" => self.gpu().map(|_| false),
            _ => match self.gpu() {
                Ok(_) => Ok(false),
                Err(e) => {
                    tracing::warn!("no GPU adapter, rendering on the CPU: {e}");
                    Ok(true)
                }
            },
        }
    }

    /// Renders one view at its own size (or the framebuffer size set by the script).
    pub fn render_view(&mut self, graph: &Graph, view: ModuleId) -> Result<RgbaImage, String> {
        let job = self.job(graph, view)?;
        self.render_job(&job)
    }

    /// Renders a view job on the engine it asks for.
    fn render_job(&mut self, job: &ViewJob) -> Result<RgbaImage, String> {
        let started = Instant::now();
        let image = if self.use_cpu(job)? {
            let tracer = Tracer::new(&job.scene);
            let img = ferromol_raytrace::progress::render_with_bar(
                &tracer, job.width, job.height, &job.cpu,
            );
            RgbaImage {
                width: img.width,
                height: img.height,
                pixels: img.pixels,
            }
        } else {
            let mut uploaded = self.uploaded.take();
            let renderer = self.gpu()?;
            renderer.set_post(job.gpu.clone());
            renderer.set_transparency(job.transparency);
            crate::restyle::upload(renderer, &mut uploaded, &job.scene)
                .map_err(|e| e.to_string())?;
            self.uploaded = uploaded;
            let renderer = self.gpu()?;
            renderer
                .render(job.width, job.height)
                .map_err(|e| e.to_string())?
        };
        tracing::info!(view = %job.name, width = job.width, height = job.height,
            ms = started.elapsed().as_millis() as u64, "rendered");
        Ok(image)
    }

    fn first_view(graph: &Graph) -> Result<ModuleId, String> {
        views(graph).into_iter().next().ok_or_else(|| {
            "no view can render yet: create one with mmCreateView(\"graph\", \"View3D\", \"::view\")".to_string()
        })
    }

    /// Renders the first view and writes it as a PNG embedding `project`. The CPU engine
    /// streams rows into the file, so any size fits in memory.
    pub fn write_screenshot(
        &mut self,
        graph: &Graph,
        path: &Path,
        project: &str,
    ) -> Result<(), String> {
        let view = Self::first_view(graph)?;
        let job = self.job(graph, view)?;
        if self.use_cpu(&job)? {
            let started = Instant::now();
            let tracer = Tracer::new(&job.scene);
            tracing::info!(
                ms = started.elapsed().as_millis() as u64,
                bytes = tracer.bytes(),
                "BVH built"
            );
            ferromol_raytrace::progress::render_to_png_with_bar(
                &tracer,
                job.width,
                job.height,
                &job.cpu,
                path,
                Some(project),
            )
            .map_err(|e| format!("{}: {e}", path.display()))?;
            tracing::info!(
                ms = started.elapsed().as_millis() as u64,
                "rendered on the CPU"
            );
            return Ok(());
        }
        let image = self.render_job(&job)?;
        ferromol_render::write_png(path, &image, Some(project))
            .map_err(|e| format!("{}: {e}", path.display()))
    }
}

impl Frontend for HeadlessFrontend {
    fn render_next_frame(&mut self, graph: &mut Graph) -> Result<(), String> {
        let all = views(graph);
        if all.is_empty() {
            return Err(Self::first_view(graph).unwrap_err());
        }
        for v in all {
            self.render_view(graph, v)?;
        }
        Ok(())
    }

    fn screenshot(&mut self, graph: &mut Graph, path: &Path, project: &str) -> Result<(), String> {
        self.write_screenshot(graph, path, project)
    }

    fn set_framebuffer_size(&mut self, width: u32, height: u32) -> Result<(), String> {
        if width == 0 || height == 0 {
            return Err(format!(
                "framebuffer size {width}×{height}: both must be positive"
            ));
        }
        self.size = Some((width, height));
        Ok(())
    }
}
