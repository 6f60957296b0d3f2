//! The headless frontend: renders a graph's views with the raster engine for scripts
//! (`mmRenderNextFrame`, `mmScreenshot`) and for `ferromol render`.

use ferromol_core::{FrameRequest, GetData, Graph, ModuleId};
use ferromol_modules::ViewCall;
use ferromol_render::{
    OutlineSettings, PostSettings, RenderContext, RenderError, Renderer, RgbaImage, SsaoSettings,
};
use ferromol_script::Frontend;
use std::path::Path;
use std::time::Instant;

/// Renders views offscreen; the GPU context is made on first use.
#[derive(Default)]
pub struct HeadlessFrontend {
    renderer: Option<Renderer>,
    size: Option<(u32, u32)>,
}

/// Every view module of the graph, in creation order.
pub fn views(graph: &Graph) -> Vec<ModuleId> {
    graph
        .module_ids()
        .filter(|id| graph.info(*id).is_view)
        .collect()
}

impl HeadlessFrontend {
    fn renderer(&mut self) -> Result<&mut Renderer, String> {
        if self.renderer.is_none() {
            let ctx = RenderContext::new_headless().map_err(|e| match e {
                RenderError::NoAdapter { .. } => {
                    format!("{e}; the CPU engine (--engine cpu) is not built yet")
                }
                other => other.to_string(),
            })?;
            tracing::info!(adapter = ctx.adapter_name(), "GPU adapter");
            self.renderer = Some(Renderer::new(&ctx).map_err(|e| e.to_string())?);
        }
        Ok(self.renderer.as_mut().expect("made above"))
    }

    /// Renders one view at its own size (or the framebuffer size set by the script).
    pub fn render_view(&mut self, graph: &Graph, view: ModuleId) -> Result<RgbaImage, String> {
        let name = graph.name(view).to_string();
        let param = |p: &str| {
            graph
                .param(&format!("::{name}::{p}"))
                .map_err(|e| e.to_string())
        };
        let engine = param("engine")?;
        if engine == "cpu" {
            return Err(format!(
                "`::{name}::engine` is cpu, but the CPU engine is not built yet; use gpu or auto"
            ));
        }
        let (w, h) = match self.size {
            Some(s) => s,
            None => (
                param("width")?
                    .parse()
                    .map_err(|_| "bad width".to_string())?,
                param("height")?
                    .parse()
                    .map_err(|_| "bad height".to_string())?,
            ),
        };
        let started = Instant::now();
        let scene = graph
            .pull::<GetData<ViewCall>>(&format!("::{name}::view"), FrameRequest::default())
            .map_err(|e| e.to_string())?;
        let built = started.elapsed();
        let on = |p: &str| param(p).map(|v| v == "true");
        let post = PostSettings {
            ssao: on("post::ssao")?.then(SsaoSettings::default),
            outline: on("post::outline")?.then(OutlineSettings::default),
            fxaa: on("post::antialias")?,
            samples: param("post::samples")?
                .parse()
                .map_err(|_| "bad post::samples".to_string())?,
        };
        let renderer = self.renderer()?;
        renderer.set_post(post);
        let image = renderer
            .render_scene(&scene.data, w, h)
            .map_err(|e| e.to_string())?;
        tracing::info!(
            view = %name,
            width = w,
            height = h,
            scene_ms = built.as_millis() as u64,
            render_ms = (started.elapsed() - built).as_millis() as u64,
            "rendered"
        );
        Ok(image)
    }

    fn first_view(graph: &Graph) -> Result<ModuleId, String> {
        views(graph).into_iter().next().ok_or_else(|| {
            "no view can render yet: create one with mmCreateView(\"graph\", \"View3D\", \"::view\")".to_string()
        })
    }

    /// Renders the first view and writes it as a PNG embedding `project`.
    pub fn write_screenshot(
        &mut self,
        graph: &Graph,
        path: &Path,
        project: &str,
    ) -> Result<(), String> {
        let image = self.render_view(graph, Self::first_view(graph)?)?;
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
