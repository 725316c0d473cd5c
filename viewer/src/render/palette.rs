//! Colours of the scene, in linear RGB with alpha.

use glam::Vec4;

/// Translucent ghost (mocap) skeleton.
pub const GHOST: Vec4 = Vec4::new(0.15, 0.55, 1.0, 0.45);
/// Highlighted ghost joint.
pub const GHOST_HIGHLIGHT: Vec4 = Vec4::new(1.0, 0.2, 0.8, 0.8);
/// Highlighted (selected or hovered) simulated body.
pub const HIGHLIGHT: Vec4 = Vec4::new(1.0, 0.85, 0.05, 1.0);
/// Arrow of the controller's external (residual) force.
pub const RESIDUAL: Vec4 = Vec4::new(1.0, 0.1, 0.55, 0.95);
/// Arrow of the ground's reaction force.
pub const GROUND: Vec4 = Vec4::new(0.2, 0.95, 0.3, 0.95);
/// Clear colour behind the scene.
pub const BACKGROUND: wgpu::Color = wgpu::Color { r: 0.012, g: 0.014, b: 0.02, a: 1.0 };

/// Simulated body `i`: warm oranges, alternating slightly so neighbours stand apart.
pub fn body(i: usize) -> Vec4 {
    if i.is_multiple_of(2) { Vec4::new(0.85, 0.32, 0.08, 1.0) } else { Vec4::new(0.7, 0.22, 0.05, 1.0) }
}
