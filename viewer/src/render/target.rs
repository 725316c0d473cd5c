//! An offscreen colour + depth target that a [`SceneRenderer`] draws into.

use super::palette;
use super::scene::{DEPTH_FORMAT, SceneRenderer};

/// Textures for rendering a scene offscreen: the (resolved) colour texture
/// can be sampled or copied out afterwards.
pub struct SceneTarget {
    size: (u32, u32),
    color: wgpu::Texture,
    color_view: wgpu::TextureView,
    msaa_view: Option<wgpu::TextureView>,
    depth_view: wgpu::TextureView,
}

impl SceneTarget {
    /// Creates textures of `size` (clamped to at least 1×1) matching `renderer`'s format and sample count.
    pub fn new(device: &wgpu::Device, renderer: &SceneRenderer, size: (u32, u32)) -> SceneTarget {
        let size = (size.0.max(1), size.1.max(1));
        let extent = wgpu::Extent3d { width: size.0, height: size.1, depth_or_array_layers: 1 };
        let texture = |label, format, samples, usage| {
            device.create_texture(&wgpu::TextureDescriptor {
                label: Some(label),
                size: extent,
                mip_level_count: 1,
                sample_count: samples,
                dimension: wgpu::TextureDimension::D2,
                format,
                usage,
                view_formats: &[],
            })
        };
        let format = renderer.format();
        let samples = renderer.sample_count();
        let color = texture(
            "scene colour",
            format,
            1,
            wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_SRC,
        );
        let msaa_view = (samples > 1)
            .then(|| texture("scene msaa colour", format, samples, wgpu::TextureUsages::RENDER_ATTACHMENT).create_view(&Default::default()));
        let depth_view = texture("scene depth", DEPTH_FORMAT, samples, wgpu::TextureUsages::RENDER_ATTACHMENT).create_view(&Default::default());
        let color_view = color.create_view(&Default::default());
        SceneTarget { size, color, color_view, msaa_view, depth_view }
    }

    /// Size in pixels.
    pub fn size(&self) -> (u32, u32) {
        self.size
    }

    /// The resolved colour texture.
    pub fn color_texture(&self) -> &wgpu::Texture {
        &self.color
    }

    /// A view of the resolved colour texture.
    pub fn color_view(&self) -> &wgpu::TextureView {
        &self.color_view
    }

    /// Clears the target and draws `renderer`'s prepared frame into it.
    pub fn render(&self, encoder: &mut wgpu::CommandEncoder, renderer: &SceneRenderer) {
        let (view, resolve_target) = match &self.msaa_view {
            Some(msaa) => (msaa, Some(&self.color_view)),
            None => (&self.color_view, None),
        };
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("scene"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view,
                depth_slice: None,
                resolve_target,
                ops: wgpu::Operations { load: wgpu::LoadOp::Clear(palette::BACKGROUND), store: wgpu::StoreOp::Store },
            })],
            depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                view: &self.depth_view,
                depth_ops: Some(wgpu::Operations { load: wgpu::LoadOp::Clear(1.0), store: wgpu::StoreOp::Discard }),
                stencil_ops: None,
            }),
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        renderer.draw(&mut pass);
    }
}
