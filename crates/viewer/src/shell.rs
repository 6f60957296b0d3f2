//! The window: winit 0.30 events into egui, egui painted with egui-wgpu on the window's
//! surface. Everything else lives in [`ViewerApp`].

use crate::app::{ViewerApp, ViewerOptions};
use std::sync::Arc;
use winit::application::ApplicationHandler;
use winit::event::WindowEvent;
use winit::event_loop::{ActiveEventLoop, ControlFlow, EventLoop, EventLoopProxy};
use winit::window::{Window, WindowId};

/// Why the viewer could not run.
#[derive(Debug, thiserror::Error)]
pub enum ViewerError {
    /// No display to open a window on (no X11 or Wayland server).
    #[error("cannot open a window: {0} (is DISPLAY or WAYLAND_DISPLAY set?)")]
    NoDisplay(String),
    /// The window's GPU surface could not be set up.
    #[error("cannot draw into the window: {0}")]
    Surface(String),
}

/// Sent to the event loop from the worker threads.
#[derive(Debug, Clone, Copy)]
enum UserEvent {
    Repaint,
}

struct Running {
    window: Arc<Window>,
    state: egui_winit::State,
    painter: egui_wgpu::winit::Painter,
}

struct Shell {
    ctx: egui::Context,
    app: Option<ViewerApp>,
    options: ViewerOptions,
    proxy: EventLoopProxy<UserEvent>,
    running: Option<Running>,
    failure: Option<ViewerError>,
}

impl Shell {
    fn start(&mut self, el: &ActiveEventLoop) -> Result<(), ViewerError> {
        let attrs = Window::default_attributes()
            .with_title("ferromol")
            .with_inner_size(winit::dpi::LogicalSize::new(1280.0, 800.0));
        let window = Arc::new(
            el.create_window(attrs)
                .map_err(|e| ViewerError::NoDisplay(e.to_string()))?,
        );
        let mut config = egui_wgpu::WgpuConfiguration {
            wgpu_setup: egui_wgpu::WgpuSetup::from_display_handle(el.owned_display_handle()),
            ..Default::default()
        };
        // The render thread draws on this device too: ask for what the renderer needs.
        if let egui_wgpu::WgpuSetup::CreateNew(c) = &mut config.wgpu_setup {
            c.device_descriptor = Arc::new(ferromol_render::device_descriptor);
        }
        let mut painter = pollster::block_on(egui_wgpu::winit::Painter::new(
            self.ctx.clone(),
            config,
            false,
            egui_wgpu::RendererOptions::default(),
        ));
        pollster::block_on(painter.set_window(egui::ViewportId::ROOT, Some(Arc::clone(&window))))
            .map_err(|e| ViewerError::Surface(e.to_string()))?;
        let state = egui_winit::State::new(
            self.ctx.clone(),
            egui::ViewportId::ROOT,
            &window,
            Some(window.scale_factor() as f32),
            None,
            painter.max_texture_side(),
        );
        self.running = Some(Running {
            window,
            state,
            painter,
        });
        if self.app.is_none() {
            let proxy = self.proxy.clone();
            let ctx = self.ctx.clone();
            // Worker threads wake the loop; egui's own repaint requests do too.
            let waker = Arc::new(move || {
                let _ = proxy.send_event(UserEvent::Repaint);
            });
            let p2 = self.proxy.clone();
            ctx.set_request_repaint_callback(move |_| {
                let _ = p2.send_event(UserEvent::Repaint);
            });
            let gpu = self.running.as_ref().and_then(|r| r.painter.render_state());
            self.app = Some(ViewerApp::with_gpu(self.options.clone(), waker, gpu));
        }
        Ok(())
    }

    fn redraw(&mut self, el: &ActiveEventLoop) {
        let (Some(r), Some(app)) = (self.running.as_mut(), self.app.as_mut()) else {
            return;
        };
        let mut input = r.state.take_egui_input(&r.window);
        r.painter.handle_screenshots(&mut input.events);
        let out = self.ctx.run_ui(input, |ui| app.ui(ui));
        r.state
            .handle_platform_output(&r.window, out.platform_output);
        let prims = self.ctx.tessellate(out.shapes, out.pixels_per_point);
        let captures: Vec<egui::UserData> = out
            .viewport_output
            .get(&egui::ViewportId::ROOT)
            .map(|v| {
                v.commands
                    .iter()
                    .filter_map(|c| match c {
                        egui::ViewportCommand::Screenshot(d) => Some(d.clone()),
                        _ => None,
                    })
                    .collect()
            })
            .unwrap_or_default();
        let capturing = !captures.is_empty();
        r.painter.paint_and_update_textures(
            egui::ViewportId::ROOT,
            out.pixels_per_point,
            [0.1, 0.1, 0.1, 1.0],
            &prims,
            &out.textures_delta,
            captures,
            &r.window,
        );
        if capturing {
            // The capture arrives with the next frame's input.
            r.window.request_redraw();
        }
        let delay = out
            .viewport_output
            .get(&egui::ViewportId::ROOT)
            .map(|v| v.repaint_delay)
            .unwrap_or(std::time::Duration::MAX);
        if delay.is_zero() {
            r.window.request_redraw();
        } else if let Some(at) = std::time::Instant::now().checked_add(delay) {
            el.set_control_flow(ControlFlow::WaitUntil(at));
        }
        if out
            .viewport_output
            .get(&egui::ViewportId::ROOT)
            .is_some_and(|v| {
                v.commands
                    .iter()
                    .any(|c| matches!(c, egui::ViewportCommand::Close))
            })
        {
            el.exit();
        }
    }
}

impl ApplicationHandler<UserEvent> for Shell {
    fn resumed(&mut self, el: &ActiveEventLoop) {
        if self.running.is_none() {
            if let Err(e) = self.start(el) {
                self.failure = Some(e);
                el.exit();
            }
        }
    }

    fn user_event(&mut self, _el: &ActiveEventLoop, _e: UserEvent) {
        if let Some(r) = &self.running {
            r.window.request_redraw();
        }
    }

    fn window_event(&mut self, el: &ActiveEventLoop, _id: WindowId, event: WindowEvent) {
        let Some(r) = self.running.as_mut() else {
            return;
        };
        let response = r.state.on_window_event(&r.window, &event);
        match &event {
            WindowEvent::CloseRequested => {
                el.exit();
                return;
            }
            WindowEvent::Resized(size) => {
                if let (Some(w), Some(h)) = (
                    std::num::NonZeroU32::new(size.width),
                    std::num::NonZeroU32::new(size.height),
                ) {
                    r.painter.on_window_resized(egui::ViewportId::ROOT, w, h);
                }
            }
            WindowEvent::RedrawRequested => {
                self.redraw(el);
                return;
            }
            _ => {}
        }
        if response.repaint {
            r.window.request_redraw();
        }
    }

    fn about_to_wait(&mut self, _el: &ActiveEventLoop) {}
}

/// Opens the viewer window and runs until it is closed.
pub fn run(options: ViewerOptions) -> Result<(), ViewerError> {
    let el = EventLoop::<UserEvent>::with_user_event()
        .build()
        .map_err(|e| ViewerError::NoDisplay(e.to_string()))?;
    el.set_control_flow(ControlFlow::Wait);
    let mut shell = Shell {
        ctx: egui::Context::default(),
        app: None,
        proxy: el.create_proxy(),
        options,
        running: None,
        failure: None,
    };
    el.run_app(&mut shell)
        .map_err(|e| ViewerError::NoDisplay(e.to_string()))?;
    if let Some(r) = shell.running.take() {
        let mut painter = r.painter;
        painter.destroy();
    }
    // The worker threads stop when the app drops.
    shell.app = None;
    match shell.failure {
        Some(e) => Err(e),
        None => Ok(()),
    }
}
