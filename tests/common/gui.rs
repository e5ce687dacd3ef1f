//! The GUI tests' harness: the real app in kittest's wgpu renderer, each frame laid on the window's clear colour.

use egui::Vec2;
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use rf_homing::frontend::gui::WorkbenchApp;
use rf_homing::session::Launch;

/// kittest's wgpu renderer with each frame laid on the window's clear colour.
///
/// The panels are transparent and the window's clear colour fills in behind them
/// (`WorkbenchApp::clear_color`); kittest clears to transparent, so that its frames (which hold
/// premultiplied alpha) would show holes where the live window shows the panels' colour. Laid
/// on that colour, as the window does, snapshots and screenshots look like the app.
pub struct OnClearColour(pub egui_kittest::wgpu::WgpuTestRenderer);

impl egui_kittest::TestRenderer for OnClearColour {
    fn setup_eframe(&self, cc: &mut eframe::CreationContext<'_>, frame: &mut eframe::Frame) {
        self.0.setup_eframe(cc, frame);
    }

    fn handle_delta(&mut self, delta: &mut egui::TexturesDelta) {
        self.0.handle_delta(delta);
    }

    fn render(
        &mut self,
        ctx: &egui::Context,
        output: &egui::FullOutput,
    ) -> Result<image::RgbaImage, String> {
        let mut image = self.0.render(ctx, output)?;
        let bg = rf_homing::frontend::gui::app::panel_fill(ctx.global_style().visuals.dark_mode);
        for p in image.pixels_mut() {
            let a = f32::from(p.0[3]) / 255.0;
            for (c, b) in p.0.iter_mut().zip([bg.r(), bg.g(), bg.b()]) {
                *c = (f32::from(*c) + f32::from(b) * (1.0 - a))
                    .round()
                    .min(255.0) as u8;
            }
            p.0[3] = 255;
        }
        Ok(image)
    }
}

/// The app as `launch` opens it, in a window of `size`, rendered predictably.
pub fn app_harness(launch: Launch, size: Vec2) -> Harness<'static, WorkbenchApp> {
    Harness::builder()
        .with_size(size)
        .renderer(OnClearColour(
            egui_kittest::wgpu::WgpuTestRenderer::with_render_options(
                eframe::egui_wgpu::RendererOptions::PREDICTABLE,
            ),
        ))
        .build_eframe(move |_cc| WorkbenchApp::new(launch, None))
}

/// Steps the UI until `done` holds (the worker runs on its own thread meanwhile), failing
/// after `limit`; then one more frame.
pub fn run_until_within(
    h: &mut Harness<'static, WorkbenchApp>,
    what: &str,
    limit: std::time::Duration,
    done: impl Fn(&WorkbenchApp) -> bool,
) {
    let start = std::time::Instant::now();
    while !done(h.state()) {
        assert!(start.elapsed() < limit, "timed out waiting for {what}");
        h.step();
        std::thread::sleep(std::time::Duration::from_millis(10));
    }
    h.step();
}

/// Saves the last frame as `screenshots/<name>.png` when `RF_HOMING_SCREENSHOTS` is set
/// (laid on the window's clear colour by [`OnClearColour`]).
pub fn save_screenshot(h: &mut Harness<'static, WorkbenchApp>, name: &str) {
    if std::env::var_os("RF_HOMING_SCREENSHOTS").is_some() {
        h.render()
            .expect("render")
            .save(super::repo(&format!("screenshots/{name}.png")))
            .expect("save screenshot");
    }
}

/// Clicks the widget labelled `label`, then runs `frames` frames (what the click sets off is
/// drawn by then).
pub fn click(h: &mut Harness<'static, WorkbenchApp>, label: &str, frames: usize) {
    h.get_by_label(label).click();
    h.run_steps(frames);
}
