//! The central 3D view: camera controls, picking, and painting through egui-wgpu.

use eframe::egui;
use eframe::egui_wgpu;
use glam::Vec2;

use crate::camera::OrbitCamera;
use crate::pick::{self, Hit};
use crate::playback::Playback;
use crate::render::{Blit, GHOST_JOINT_RADIUS, SceneFrame, SceneRenderer, SceneTarget};

/// Offscreen format of the window's 3D view (same as stills, so both look alike).
const VIEW_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8UnormSrgb;
/// MSAA samples of the 3D view.
const VIEW_SAMPLES: u32 = 4;

/// GPU objects of the 3D view, kept in egui-wgpu's callback resources.
pub struct ViewGpu {
    renderer: SceneRenderer,
    target: SceneTarget,
    blit: Blit,
    source: wgpu::BindGroup,
    /// Largest texture side the device allows; the view is clamped to it.
    max_side: u32,
}

impl ViewGpu {
    /// Creates the renderer and a blit into the window's `window_format` (single-sampled, no depth).
    pub fn new(device: &wgpu::Device, window_format: wgpu::TextureFormat) -> ViewGpu {
        let renderer = SceneRenderer::new(device, VIEW_FORMAT, VIEW_SAMPLES);
        let target = SceneTarget::new(device, &renderer, (1, 1));
        let blit = Blit::new(device, window_format, 1);
        let source = blit.bind(device, target.color_view());
        let max_side = device.limits().max_texture_dimension_2d;
        ViewGpu { renderer, target, blit, source, max_side }
    }

    fn resize(&mut self, device: &wgpu::Device, size: (u32, u32)) {
        // Past the limit the picture is rendered smaller and stretched, instead of failing.
        let size = (size.0.clamp(1, self.max_side), size.1.clamp(1, self.max_side));
        if self.target.size() != size {
            self.target = SceneTarget::new(device, &self.renderer, size);
            self.source = self.blit.bind(device, self.target.color_view());
        }
    }
}

/// One frame of the 3D view, handed to egui-wgpu.
struct SceneCallback {
    frame: SceneFrame,
    size_px: (u32, u32),
}

impl egui_wgpu::CallbackTrait for SceneCallback {
    fn prepare(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        _screen: &egui_wgpu::ScreenDescriptor,
        encoder: &mut wgpu::CommandEncoder,
        resources: &mut egui_wgpu::CallbackResources,
    ) -> Vec<wgpu::CommandBuffer> {
        if let Some(gpu) = resources.get_mut::<ViewGpu>() {
            gpu.resize(device, self.size_px);
            let aspect = self.size_px.0 as f32 / self.size_px.1.max(1) as f32;
            gpu.renderer.prepare(device, queue, &self.frame, aspect);
            gpu.target.render(encoder, &gpu.renderer);
        }
        Vec::new()
    }

    fn paint(&self, _info: egui::PaintCallbackInfo, pass: &mut wgpu::RenderPass<'static>, resources: &egui_wgpu::CallbackResources) {
        if let Some(gpu) = resources.get::<ViewGpu>() {
            gpu.blit.draw(pass, &gpu.source);
        }
    }
}

/// Camera and interaction state of the 3D view.
pub struct View3d {
    /// The camera.
    pub camera: OrbitCamera,
    /// Keep the root joint in the centre of the view.
    pub follow_root: bool,
    /// Whether the user chose to show the force arrows; `None` follows the run's default.
    pub forces: Option<bool>,
    /// Whether the camera has been fitted to a playback yet.
    framed: bool,
    /// Size of the view in pixels at the last frame (for PNG stills).
    pub size_px: (u32, u32),
}

impl Default for View3d {
    fn default() -> View3d {
        View3d { camera: OrbitCamera::default(), follow_root: false, forces: None, framed: false, size_px: (800, 600) }
    }
}

/// What the user did in the view this frame.
#[derive(Default)]
pub struct ViewInput {
    /// Joint under the pointer.
    pub hovered_joint: Option<usize>,
    /// Set when the view was clicked: `Some(joint)` or `Some(None)` for empty space.
    pub clicked: Option<Option<usize>>,
}

impl View3d {
    /// Fits the camera to the whole run (all frames) the first time it is called.
    pub fn frame_once(&mut self, playback: &Playback, aspect: f32) {
        if self.framed {
            return;
        }
        let step = (playback.num_frames() / 200).max(1);
        let points = (0..playback.num_frames()).step_by(step).flat_map(|i| {
            let frame = SceneFrame::from_playback(playback, i, self.camera);
            frame.points()
        });
        self.camera.frame_scene(points.collect::<Vec<_>>(), aspect);
        self.framed = true;
    }

    /// Whether the force arrows of `playback` are drawn: as the user chose, else when the run's
    /// controller shows them by default (`torque`).
    pub fn shows_forces(&self, playback: &Playback) -> bool {
        self.forces.unwrap_or_else(|| playback.forces.as_ref().is_some_and(|f| f.shown_by_default))
    }

    /// The scene for frame `index` from the current camera (following the root if asked), with
    /// the force arrows when they are shown.
    pub fn scene(&mut self, playback: &Playback, index: usize, highlight: Option<usize>) -> SceneFrame {
        if self.follow_root
            && let Some(&root) = playback.ghost.get(index).and_then(|g| g.get(playback.root_joint))
        {
            self.camera.follow(root);
        }
        let mut frame = SceneFrame::from_playback(playback, index, self.camera);
        if self.shows_forces(playback) {
            frame = frame.with_forces(playback, index);
        }
        frame.highlight_joint = highlight;
        frame
    }

    /// Draws the view filling `ui`, handling mouse input; returns hover/click results.
    /// Camera input is applied before the frame is built, so the picture never lags the mouse.
    pub fn ui(&mut self, ui: &mut egui::Ui, playback: &Playback, index: usize, highlight: Option<usize>) -> ViewInput {
        let rect = ui.available_rect_before_wrap();
        let response = ui.allocate_rect(rect, egui::Sense::click_and_drag());
        let ppp = ui.ctx().pixels_per_point();
        self.size_px = ((rect.width() * ppp).round().max(1.0) as u32, (rect.height() * ppp).round().max(1.0) as u32);
        let aspect = rect.width().max(1.0) / rect.height().max(1.0);

        let delta = response.drag_delta();
        if response.dragged_by(egui::PointerButton::Primary) {
            self.camera.orbit(-delta.x * 0.01, delta.y * 0.01);
        } else if response.dragged_by(egui::PointerButton::Secondary) || response.dragged_by(egui::PointerButton::Middle) {
            self.follow_root = false;
            self.camera.pan(delta.x / rect.height().max(1.0), delta.y / rect.height().max(1.0));
        }
        if response.hovered() {
            let scroll = ui.input(|i| i.smooth_scroll_delta.y);
            if scroll != 0.0 {
                self.camera.zoom((-scroll * 0.003).exp());
            }
        }

        let frame = self.scene(playback, index, highlight);
        let mut input = ViewInput::default();
        let pointer_joint = |pos: egui::Pos2| {
            let ndc = Vec2::new((pos.x - rect.left()) / rect.width().max(1.0) * 2.0 - 1.0, 1.0 - (pos.y - rect.top()) / rect.height().max(1.0) * 2.0);
            let ray = frame.camera.ray(ndc, aspect);
            pick::pick(&ray, &frame.bodies, &frame.ghost_joints, GHOST_JOINT_RADIUS).and_then(|hit| match hit {
                Hit::Body(b) => frame.body_joint.get(b).copied(),
                Hit::GhostJoint(j) => Some(j),
            })
        };
        if let Some(pos) = response.hover_pos() {
            input.hovered_joint = pointer_joint(pos);
        }
        if response.clicked()
            && let Some(pos) = response.interact_pointer_pos()
        {
            input.clicked = Some(pointer_joint(pos));
        }

        let size_px = self.size_px;
        ui.painter().add(egui_wgpu::Callback::new_paint_callback(rect, SceneCallback { frame, size_px }));

        if let Some(j) = input.hovered_joint
            && !response.dragged()
        {
            response.on_hover_text_at_pointer(joint_tooltip(playback, index, j));
            // The tooltip appears after a short rest; make sure a frame is drawn then.
            ui.ctx().request_repaint_after(std::time::Duration::from_millis(600));
        }
        input
    }
}

/// Tooltip text for `joint` at frame `index`: its name and current squared error.
pub fn joint_tooltip(playback: &Playback, index: usize, joint: usize) -> String {
    match playback.joint_sq_error(index, joint) {
        Some(e) => format!("{}\nsquared error: {e:.5}", playback.joint_name(joint)),
        None => playback.joint_name(joint).to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn force_arrows_follow_the_run_until_the_user_chooses() {
        let forces = |shown_by_default| crate::forces::RunForces { shown_by_default, ..Default::default() };
        let torque = Playback { forces: Some(forces(true)), ..Default::default() };
        let pd = Playback { forces: Some(forces(false)), ..Default::default() };
        let mut view = View3d::default();
        assert!(view.shows_forces(&torque));
        assert!(!view.shows_forces(&pd));
        assert!(!view.shows_forces(&Playback::default()));
        view.forces = Some(true);
        assert!(view.shows_forces(&pd));
        view.forces = Some(false);
        assert!(!view.shows_forces(&torque));
    }

    #[test]
    fn follow_root_follows_the_figures_root_not_a_mover_on_the_floor() {
        use glam::Vec3;
        let ghost = vec![vec![Vec3::ZERO, Vec3::new(2.0, 1.0, 0.0)]];
        let p = Playback { joint_names: vec!["mover".into(), "hips".into()], ghost, root_joint: 1, frame_time: 0.1, ..Default::default() };
        let mut view = View3d { follow_root: true, ..View3d::default() };
        view.scene(&p, 0, None);
        assert_eq!(view.camera.target, Vec3::new(2.0, 1.0, 0.0));
    }

    #[test]
    fn tooltip_names_joint_and_error() {
        let p = Playback { joint_names: vec!["hip".into(), "knee".into()], sq_error: vec![vec![0.5, 0.25]], ..Default::default() };
        assert_eq!(joint_tooltip(&p, 0, 1), "knee\nsquared error: 0.25000");
        assert_eq!(joint_tooltip(&p, 3, 0), "hip");
    }
}
