//! The GPU side of drawing a [`SceneFrame`]: pipelines, buffers and draw calls.

use bytemuck::{Pod, Zeroable};
use glam::{Vec3, Vec4};
use wgpu::util::DeviceExt;

use super::frame::{GHOST_BONE_RADIUS, GHOST_JOINT_RADIUS, SceneFrame};
use super::mesh::{MeshVertex, capsule_mesh};
use super::palette;
use crate::forces::ForceKind;

/// Radius of a force arrow's shaft, metres.
const ARROW_RADIUS: f32 = 0.014;
/// Longest arrow head, metres (shorter arrows get a head a quarter of their length).
const ARROW_HEAD: f32 = 0.12;
/// Arrows shorter than this (m) get narrower heads, so a small force is not drawn as a blob.
const ARROW_FULL_HEAD: f32 = 0.3;

/// Depth buffer format the scene pipelines expect.
pub const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;

/// Uniforms shared by all scene shaders (layout matches `Globals` in scene.wgsl).
#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
struct Globals {
    view_proj: [[f32; 4]; 4],
    eye: [f32; 4],
    light_dir: [f32; 4],
    grid: [f32; 4],
}

/// One capsule/sphere to draw (layout matches the instance inputs of `vs_body`).
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
struct Instance {
    a_radius: [f32; 4],
    b: [f32; 4],
    color: [f32; 4],
}

impl Instance {
    fn new(a: Vec3, b: Vec3, radius: f32, color: Vec4) -> Instance {
        Instance { a_radius: a.extend(radius).to_array(), b: b.extend(0.0).to_array(), color: color.to_array() }
    }

    fn is_finite(&self) -> bool {
        self.a_radius.iter().chain(&self.b).all(|v| v.is_finite())
    }
}

/// Draws bodies, ghost and grid into a render pass with a colour target of
/// the given format and sample count and a [`DEPTH_FORMAT`] depth buffer.
pub struct SceneRenderer {
    format: wgpu::TextureFormat,
    sample_count: u32,
    body_pipeline: wgpu::RenderPipeline,
    ghost_pipeline: wgpu::RenderPipeline,
    hidden_ghost_pipeline: wgpu::RenderPipeline,
    grid_pipeline: wgpu::RenderPipeline,
    globals: wgpu::Buffer,
    bind_group: wgpu::BindGroup,
    mesh_vertices: wgpu::Buffer,
    mesh_indices: wgpu::Buffer,
    index_count: u32,
    instances: wgpu::Buffer,
    instance_capacity: usize,
    opaque_count: u32,
    ghost_count: u32,
    draw_grid: bool,
}

/// Which kind of geometry a pipeline draws.
enum PipelineKind {
    Body,
    Ghost,
    /// Ghost parts behind bodies (depth test inverted, fainter).
    HiddenGhost,
    Grid,
}

impl SceneRenderer {
    /// Builds the pipelines for colour `format` and `sample_count` (1 = no MSAA).
    pub fn new(device: &wgpu::Device, format: wgpu::TextureFormat, sample_count: u32) -> SceneRenderer {
        let sample_count = sample_count.max(1);
        let shader = device.create_shader_module(wgpu::include_wgsl!("scene.wgsl"));
        let globals = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("scene globals"),
            size: std::mem::size_of::<Globals>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("scene globals layout"),
            entries: &[wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::VERTEX_FRAGMENT,
                ty: wgpu::BindingType::Buffer { ty: wgpu::BufferBindingType::Uniform, has_dynamic_offset: false, min_binding_size: None },
                count: None,
            }],
        });
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("scene globals"),
            layout: &layout,
            entries: &[wgpu::BindGroupEntry { binding: 0, resource: globals.as_entire_binding() }],
        });
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("scene"),
            bind_group_layouts: &[Some(&layout)],
            immediate_size: 0,
        });
        let make = |kind| make_pipeline(device, &shader, &pipeline_layout, format, sample_count, kind);
        let (vertices, indices) = capsule_mesh(8, 24);
        let mesh_vertices = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("capsule mesh vertices"),
            contents: bytemuck::cast_slice(&vertices),
            usage: wgpu::BufferUsages::VERTEX,
        });
        let mesh_indices = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("capsule mesh indices"),
            contents: bytemuck::cast_slice(&indices),
            usage: wgpu::BufferUsages::INDEX,
        });
        let instance_capacity = 64;
        SceneRenderer {
            format,
            sample_count,
            body_pipeline: make(PipelineKind::Body),
            ghost_pipeline: make(PipelineKind::Ghost),
            hidden_ghost_pipeline: make(PipelineKind::HiddenGhost),
            grid_pipeline: make(PipelineKind::Grid),
            globals,
            bind_group,
            mesh_vertices,
            mesh_indices,
            index_count: indices.len() as u32,
            instances: instance_buffer(device, instance_capacity),
            instance_capacity,
            opaque_count: 0,
            ghost_count: 0,
            draw_grid: false,
        }
    }

    /// Colour format the pipelines were built for.
    pub fn format(&self) -> wgpu::TextureFormat {
        self.format
    }

    /// MSAA sample count the pipelines were built for.
    pub fn sample_count(&self) -> u32 {
        self.sample_count
    }

    /// Uploads `frame` for drawing into a target of `aspect` = width / height.
    pub fn prepare(&mut self, device: &wgpu::Device, queue: &wgpu::Queue, frame: &SceneFrame, aspect: f32) {
        let cam = &frame.camera;
        let grid_half = (cam.distance * 4.0).max(10.0);
        let globals = Globals {
            view_proj: cam.view_proj(aspect).to_cols_array_2d(),
            eye: cam.eye().extend(1.0).to_array(),
            light_dir: Vec3::new(0.35, 1.0, 0.55).normalize().extend(0.0).to_array(),
            grid: [cam.target.x, frame.floor_height.unwrap_or(0.0), cam.target.z, grid_half],
        };
        queue.write_buffer(&self.globals, 0, bytemuck::bytes_of(&globals));
        self.draw_grid = frame.floor_height.is_some_and(f32::is_finite);

        let (opaque, ghost) = build_instances(frame);
        self.opaque_count = opaque.len() as u32;
        self.ghost_count = ghost.len() as u32;
        let all: Vec<Instance> = opaque.into_iter().chain(ghost).collect();
        if all.len() > self.instance_capacity {
            self.instance_capacity = all.len().next_power_of_two();
            self.instances = instance_buffer(device, self.instance_capacity);
        }
        if !all.is_empty() {
            queue.write_buffer(&self.instances, 0, bytemuck::cast_slice(&all));
        }
    }

    /// Records the draw calls for the last prepared frame: opaque bodies,
    /// then the grid, then the translucent ghost (its hidden parts faintly, then its visible parts).
    pub fn draw(&self, pass: &mut wgpu::RenderPass<'_>) {
        pass.set_bind_group(0, &self.bind_group, &[]);
        pass.set_vertex_buffer(0, self.mesh_vertices.slice(..));
        pass.set_vertex_buffer(1, self.instances.slice(..));
        pass.set_index_buffer(self.mesh_indices.slice(..), wgpu::IndexFormat::Uint32);
        if self.opaque_count > 0 {
            pass.set_pipeline(&self.body_pipeline);
            pass.draw_indexed(0..self.index_count, 0, 0..self.opaque_count);
        }
        if self.draw_grid {
            pass.set_pipeline(&self.grid_pipeline);
            pass.draw(0..6, 0..1);
        }
        if self.ghost_count > 0 {
            let start = self.opaque_count;
            pass.set_pipeline(&self.hidden_ghost_pipeline);
            pass.draw_indexed(0..self.index_count, 0, start..start + self.ghost_count);
            pass.set_pipeline(&self.ghost_pipeline);
            pass.draw_indexed(0..self.index_count, 0, start..start + self.ghost_count);
        }
    }
}

fn instance_buffer(device: &wgpu::Device, capacity: usize) -> wgpu::Buffer {
    device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("scene instances"),
        size: (capacity.max(1) * std::mem::size_of::<Instance>()) as u64,
        usage: wgpu::BufferUsages::VERTEX | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    })
}

/// Splits a frame into opaque (bodies) and translucent (ghost) instances,
/// dropping anything with non-finite coordinates or bad joint indices.
fn build_instances(frame: &SceneFrame) -> (Vec<Instance>, Vec<Instance>) {
    let hl = frame.highlight_joint;
    let opaque = frame
        .bodies
        .iter()
        .enumerate()
        .map(|(i, body)| {
            let (a, b, r) = body.segment();
            let lit = hl.is_some() && frame.body_joint.get(i).copied() == hl;
            let color = if lit { palette::HIGHLIGHT } else { palette::body(i) };
            Instance::new(a, b, r, color)
        })
        .filter(Instance::is_finite)
        .collect();
    let joints = &frame.ghost_joints;
    let mut ghost: Vec<Instance> = frame
        .bones
        .iter()
        .filter_map(|&(p, c)| Some((*joints.get(p)?, *joints.get(c)?)))
        .map(|(a, b)| Instance::new(a, b, GHOST_BONE_RADIUS, palette::GHOST))
        .filter(Instance::is_finite)
        .collect();
    ghost.extend(
        joints
            .iter()
            .enumerate()
            .map(|(j, &p)| {
                let color = if Some(j) == hl { palette::GHOST_HIGHLIGHT } else { palette::GHOST };
                Instance::new(p, p, GHOST_JOINT_RADIUS, color)
            })
            .filter(Instance::is_finite),
    );
    for arrow in &frame.arrows {
        let color = match arrow.kind {
            ForceKind::Residual => palette::RESIDUAL,
            ForceKind::Ground => palette::GROUND,
        };
        ghost.extend(arrow_parts(arrow.tail, arrow.tip).into_iter().map(|(a, b, r)| Instance::new(a, b, r, color)).filter(Instance::is_finite));
    }
    (opaque, ghost)
}

/// The capsules of an arrow from `tail` to `tip`: a shaft, then a head of three capsules
/// narrowing towards the tip (narrower for short arrows); nothing for an arrow under a
/// millimetre.
fn arrow_parts(tail: Vec3, tip: Vec3) -> Vec<(Vec3, Vec3, f32)> {
    let length = tail.distance(tip);
    if length.is_nan() || length < 1e-3 {
        return Vec::new();
    }
    let step = (tip - tail) / length * (0.25 * length).min(ARROW_HEAD) / 3.0;
    let base = tip - 3.0 * step;
    let width = ARROW_RADIUS * (length / ARROW_FULL_HEAD).clamp(1.0 / 3.0, 1.0);
    let head = (0..3).map(|k| (base + k as f32 * step, base + (k + 1) as f32 * step, width * (3 - k) as f32));
    std::iter::once((tail, base, ARROW_RADIUS)).chain(head).collect()
}

fn make_pipeline(
    device: &wgpu::Device,
    shader: &wgpu::ShaderModule,
    layout: &wgpu::PipelineLayout,
    format: wgpu::TextureFormat,
    sample_count: u32,
    kind: PipelineKind,
) -> wgpu::RenderPipeline {
    // Shaders compute linear colours; for a non-sRGB target they encode them.
    let encode = !format.is_srgb();
    let body_buffers = [
        Some(wgpu::VertexBufferLayout {
            array_stride: std::mem::size_of::<MeshVertex>() as u64,
            step_mode: wgpu::VertexStepMode::Vertex,
            attributes: &wgpu::vertex_attr_array![0 => Float32x4],
        }),
        Some(wgpu::VertexBufferLayout {
            array_stride: std::mem::size_of::<Instance>() as u64,
            step_mode: wgpu::VertexStepMode::Instance,
            attributes: &wgpu::vertex_attr_array![1 => Float32x4, 2 => Float32x4, 3 => Float32x4],
        }),
    ];
    let alpha = Some(wgpu::BlendState::ALPHA_BLENDING);
    let back = Some(wgpu::Face::Back);
    let less = wgpu::CompareFunction::Less;
    let (label, vs, fs, buffers, blend, depth_write, depth_compare, cull): (_, _, _, &[_], _, _, _, _) = match kind {
        PipelineKind::Body => ("scene bodies", "vs_body", "fs_body", &body_buffers, None, true, less, back),
        PipelineKind::Ghost => ("scene ghost", "vs_body", "fs_body", &body_buffers, alpha, false, less, back),
        PipelineKind::HiddenGhost => {
            ("scene hidden ghost", "vs_body", "fs_ghost_hidden", &body_buffers, alpha, false, wgpu::CompareFunction::Greater, back)
        }
        PipelineKind::Grid => ("scene grid", "vs_grid", "fs_grid", &[], alpha, true, less, None),
    };
    let fs = if encode { format!("{fs}_encode") } else { fs.to_string() };
    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some(label),
        layout: Some(layout),
        vertex: wgpu::VertexState { module: shader, entry_point: Some(vs), compilation_options: Default::default(), buffers },
        primitive: wgpu::PrimitiveState {
            topology: wgpu::PrimitiveTopology::TriangleList,
            front_face: wgpu::FrontFace::Ccw,
            cull_mode: cull,
            ..Default::default()
        },
        depth_stencil: Some(wgpu::DepthStencilState {
            format: DEPTH_FORMAT,
            depth_write_enabled: Some(depth_write),
            depth_compare: Some(depth_compare),
            stencil: Default::default(),
            bias: Default::default(),
        }),
        multisample: wgpu::MultisampleState { count: sample_count, ..Default::default() },
        fragment: Some(wgpu::FragmentState {
            module: shader,
            entry_point: Some(&fs),
            compilation_options: Default::default(),
            targets: &[Some(wgpu::ColorTargetState { format, blend, write_mask: wgpu::ColorWrites::ALL })],
        }),
        multiview_mask: None,
        cache: None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::camera::OrbitCamera;
    use crate::playback::PlacedShape;

    fn frame() -> SceneFrame {
        SceneFrame {
            camera: OrbitCamera::default(),
            bodies: vec![PlacedShape::Sphere { center: Vec3::ZERO, radius: 0.1 }, PlacedShape::Sphere { center: Vec3::NAN, radius: 0.1 }],
            body_joint: vec![1],
            ghost_joints: vec![Vec3::ZERO, Vec3::Y],
            bones: vec![(0, 1), (0, 9)],
            floor_height: Some(0.0),
            highlight_joint: Some(1),
            arrows: Vec::new(),
        }
    }

    #[test]
    fn bad_entries_are_skipped_and_highlight_applies() {
        let (opaque, ghost) = build_instances(&frame());
        assert_eq!(opaque.len(), 1, "NaN body dropped");
        assert_eq!(opaque[0].color, palette::HIGHLIGHT.to_array());
        assert_eq!(ghost.len(), 3, "bone to missing joint dropped; two joints kept");
        assert_eq!(ghost[2].color, palette::GHOST_HIGHLIGHT.to_array());
    }

    #[test]
    fn arrows_are_drawn_with_the_ghost_as_a_shaft_and_a_narrowing_head() {
        let tip = Vec3::new(0.0, 0.8, 0.0);
        let parts = arrow_parts(Vec3::ZERO, tip);
        assert_eq!(parts.len(), 4);
        assert_eq!(parts[0].0, Vec3::ZERO);
        assert!(parts[3].1.distance(tip) < 1e-6);
        assert!((parts[0].1.y - (0.8 - ARROW_HEAD)).abs() < 1e-6, "head at most {ARROW_HEAD} m");
        assert!(parts[1].2 > parts[2].2 && parts[2].2 > parts[3].2);
        assert!(arrow_parts(tip, tip).is_empty());
        // A short arrow's head is no wider than the shaft is thick.
        let short = arrow_parts(Vec3::ZERO, Vec3::new(0.05, 0.0, 0.0));
        assert!(short[1].2 <= ARROW_RADIUS + 1e-6, "{}", short[1].2);

        let mut f = frame();
        f.arrows = vec![crate::forces::Arrow { kind: ForceKind::Ground, tail: Vec3::ZERO, tip }];
        let (opaque, ghost) = build_instances(&f);
        assert_eq!((opaque.len(), ghost.len()), (1, 3 + 4));
        assert_eq!(ghost[3].color, palette::GROUND.to_array());
    }
}
