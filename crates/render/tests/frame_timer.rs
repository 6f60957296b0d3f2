//! Whole-frame GPU timing: a time where the device takes timestamps, none where it cannot.

mod common;

use common::{context, front_camera, scene, spheres};
use ferromol_data::scene::Camera;
use ferromol_render::{FrameTimer, Renderer};

#[test]
fn frame_timer_times_a_frame_where_timestamps_exist() {
    let Some(ctx) = context() else { return };
    let timer = FrameTimer::new(&ctx);
    let has = ctx
        .device
        .features()
        .contains(wgpu::Features::TIMESTAMP_QUERY);
    assert_eq!(timer.is_some(), has);
    let Some(timer) = timer else {
        eprintln!("device has no TIMESTAMP_QUERY: the viewer shows GPU time as n/a");
        return;
    };
    let mut r = Renderer::new(&ctx).unwrap();
    let cam = front_camera(10.0, Camera::default().projection);
    r.set_scene(&scene(vec![spheres(vec![[0.0; 3]], 1.0, [1.0; 4])], cam))
        .unwrap();
    timer.begin(&ctx);
    r.draw_frame(200, 150).unwrap();
    let ms = timer.end(&ctx).expect("timestamps read back");
    eprintln!("GPU frame: {ms:.2} ms on {}", ctx.adapter_name());
    assert!((0.0..60_000.0).contains(&ms), "{ms}");
}
