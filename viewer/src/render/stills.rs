//! Headless rendering of scene frames to an image, and saving it as PNG.

use std::path::Path;

use image::RgbaImage;
use mocapsim_output::{Overwrite, write_bytes};

use super::frame::SceneFrame;
use super::scene::SceneRenderer;
use super::target::SceneTarget;

/// Colour format of headless renders (sRGB, so the image bytes are display-ready).
const STILL_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8UnormSrgb;
/// MSAA samples for stills (guaranteed for [`STILL_FORMAT`] by WebGPU; checked anyway).
const STILL_SAMPLES: u32 = 4;

/// Why a headless render or PNG export failed.
#[derive(Debug, thiserror::Error)]
pub enum RenderError {
    /// No GPU or software adapter could be opened.
    #[error(
        "no graphics adapter was found (neither a GPU nor a software one). On Debian, \
         `apt-get install mesa-vulkan-drivers` provides lavapipe, a software Vulkan driver; \
         `apt-get install libegl1 libgl1-mesa-dri` provides software OpenGL. ({0})"
    )]
    NoAdapter(String),
    /// The adapter was found but a device could not be created on it.
    #[error("could not open the graphics device: {0}")]
    Device(String),
    /// The request itself makes no sense (no frames, zero size, too large).
    #[error("invalid still request: {0}")]
    InvalidRequest(String),
    /// The GPU failed while rendering or reading back.
    #[error("rendering failed: {0}")]
    Gpu(String),
    /// Writing the image file failed.
    #[error("could not write {path}: {message}")]
    Write {
        /// File that was being written.
        path: String,
        /// What went wrong.
        message: String,
    },
}

/// A wgpu device opened without a window, with a description of the adapter.
pub struct Headless {
    /// The device.
    pub device: wgpu::Device,
    /// Its queue.
    pub queue: wgpu::Queue,
    /// Adapter name and backend, e.g. "llvmpipe (LLVM 15.0.6, 256 bits) (Vulkan)".
    pub adapter_name: String,
    adapter: wgpu::Adapter,
}

impl Headless {
    /// Opens a device: a hardware adapter if there is one, else a fallback (software) adapter.
    pub fn open() -> Result<Headless, RenderError> {
        let instance = wgpu::Instance::new(wgpu::InstanceDescriptor::new_without_display_handle_from_env());
        let request = |force_fallback_adapter| {
            pollster::block_on(instance.request_adapter(&wgpu::RequestAdapterOptions {
                power_preference: wgpu::PowerPreference::HighPerformance,
                force_fallback_adapter,
                compatible_surface: None,
                ..Default::default()
            }))
        };
        let adapter = match request(false) {
            Ok(adapter) => adapter,
            Err(hw_err) => request(true).map_err(|sw_err| RenderError::NoAdapter(format!("hardware: {hw_err}; fallback: {sw_err}")))?,
        };
        let info = adapter.get_info();
        let adapter_name = format!("{} ({:?})", info.name, info.backend);
        let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
            label: Some("mocapsim headless"),
            required_limits: wgpu::Limits::downlevel_defaults().using_resolution(adapter.limits()),
            ..Default::default()
        }))
        .map_err(|e| RenderError::Device(e.to_string()))?;
        Ok(Headless { device, queue, adapter_name, adapter })
    }

    /// Largest MSAA sample count (≤ `wanted`) usable for stills on this adapter.
    fn still_samples(&self, wanted: u32) -> u32 {
        let ok = |format, n| self.adapter.get_texture_format_features(format).flags.sample_count_supported(n);
        if ok(STILL_FORMAT, wanted) && ok(super::scene::DEPTH_FORMAT, wanted) { wanted } else { 1 }
    }
}

/// Renders each frame as one panel of `size` pixels, panels side by side
/// left to right (one frame gives one panel). Opens its own headless device.
pub fn render_stills(frames: &[SceneFrame], size: (u32, u32)) -> Result<RgbaImage, RenderError> {
    check_request(frames, size)?;
    let gpu = Headless::open()?;
    render_stills_on(&gpu, frames, size)
}

/// Like [`render_stills`], on a device already opened with [`Headless::open`].
pub fn render_stills_on(gpu: &Headless, frames: &[SceneFrame], size: (u32, u32)) -> Result<RgbaImage, RenderError> {
    check_request(frames, size)?;
    let (w, h) = size;
    let max_dim = gpu.device.limits().max_texture_dimension_2d;
    if w > max_dim || h > max_dim {
        return Err(RenderError::InvalidRequest(format!("panel size {w}x{h} exceeds the adapter's limit of {max_dim}")));
    }
    let padded_row = (w * 4).div_ceil(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT) * wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
    let panel_bytes = u64::from(padded_row) * u64::from(h);
    let total = panel_bytes * frames.len() as u64;
    let max_buffer = gpu.device.limits().max_buffer_size;
    if total > max_buffer {
        return Err(RenderError::InvalidRequest(format!(
            "{} panels of {w}x{h} need {total} bytes, more than the adapter's {max_buffer}",
            frames.len()
        )));
    }
    // Catch GPU errors as values instead of wgpu's default (a panic).
    let validation = gpu.device.push_error_scope(wgpu::ErrorFilter::Validation);
    let memory = gpu.device.push_error_scope(wgpu::ErrorFilter::OutOfMemory);
    let bytes = render_panels(gpu, frames, size, padded_row, panel_bytes);
    for scope in [memory, validation] {
        if let Some(e) = pollster::block_on(scope.pop()) {
            return Err(RenderError::Gpu(e.to_string()));
        }
    }
    let bytes = bytes?;
    let mut out = RgbaImage::new(w * frames.len() as u32, h);
    for (i, panel) in bytes.chunks_exact(panel_bytes as usize).enumerate() {
        for (y, row) in panel.chunks_exact(padded_row as usize).enumerate() {
            for (x, px) in row[..(w * 4) as usize].chunks_exact(4).enumerate() {
                let px = image::Rgba([px[0], px[1], px[2], px[3]]);
                out.put_pixel(i as u32 * w + x as u32, y as u32, px);
            }
        }
    }
    Ok(out)
}

/// Renders each frame and copies it into one mapped-back buffer, `panel_bytes` per frame.
fn render_panels(gpu: &Headless, frames: &[SceneFrame], (w, h): (u32, u32), padded_row: u32, panel_bytes: u64) -> Result<Vec<u8>, RenderError> {
    let device = &gpu.device;
    let mut renderer = SceneRenderer::new(device, STILL_FORMAT, gpu.still_samples(STILL_SAMPLES));
    let target = SceneTarget::new(device, &renderer, (w, h));
    let readback = device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("still readback"),
        size: panel_bytes * frames.len() as u64,
        usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
        mapped_at_creation: false,
    });
    let aspect = w as f32 / h as f32;
    for (i, frame) in frames.iter().enumerate() {
        renderer.prepare(device, &gpu.queue, frame, aspect);
        let mut encoder = device.create_command_encoder(&Default::default());
        target.render(&mut encoder, &renderer);
        encoder.copy_texture_to_buffer(
            target.color_texture().as_image_copy(),
            wgpu::TexelCopyBufferInfo {
                buffer: &readback,
                layout: wgpu::TexelCopyBufferLayout { offset: panel_bytes * i as u64, bytes_per_row: Some(padded_row), rows_per_image: Some(h) },
            },
            wgpu::Extent3d { width: w, height: h, depth_or_array_layers: 1 },
        );
        gpu.queue.submit([encoder.finish()]);
    }
    read_buffer(device, &readback)
}

fn check_request(frames: &[SceneFrame], (w, h): (u32, u32)) -> Result<(), RenderError> {
    if frames.is_empty() {
        return Err(RenderError::InvalidRequest("no frames to render".into()));
    }
    if w == 0 || h == 0 {
        return Err(RenderError::InvalidRequest(format!("panel size {w}x{h} is empty")));
    }
    if u64::from(w) * frames.len() as u64 > u64::from(u32::MAX) {
        return Err(RenderError::InvalidRequest("combined image is too wide".into()));
    }
    Ok(())
}

/// Maps `buffer` and copies its contents out, waiting for the GPU.
fn read_buffer(device: &wgpu::Device, buffer: &wgpu::Buffer) -> Result<Vec<u8>, RenderError> {
    let (tx, rx) = std::sync::mpsc::channel();
    buffer.map_async(wgpu::MapMode::Read, .., move |result| {
        // The receiver only goes away if this function has already returned.
        let _ = tx.send(result);
    });
    device.poll(wgpu::PollType::wait_indefinitely()).map_err(|e| RenderError::Gpu(e.to_string()))?;
    rx.recv()
        .map_err(|e| RenderError::Gpu(format!("readback never completed: {e}")))?
        .map_err(|e| RenderError::Gpu(format!("readback failed: {e}")))?;
    let data = buffer.slice(..).get_mapped_range().map_err(|e| RenderError::Gpu(format!("could not read the mapped buffer: {e}")))?.to_vec();
    buffer.unmap();
    Ok(data)
}

/// Encodes `image` as PNG bytes.
pub fn encode_png(image: &RgbaImage) -> Result<Vec<u8>, RenderError> {
    let mut bytes = Vec::new();
    image
        .write_to(&mut std::io::Cursor::new(&mut bytes), image::ImageFormat::Png)
        .map_err(|e| RenderError::Gpu(format!("could not encode the PNG: {e}")))?;
    Ok(bytes)
}

/// Saves `image` as PNG at `path` through [`mocapsim_output::write_bytes`]: a temporary file in
/// the same folder renamed into place, so `path` is never left half-written. `overwrite` says
/// whether an existing file may be replaced; the files in `inputs` never are.
pub fn write_png(image: &RgbaImage, path: &Path, overwrite: Overwrite, inputs: &[&Path]) -> Result<(), RenderError> {
    let bytes = encode_png(image)?;
    write_bytes(path, overwrite, inputs, &bytes).map_err(|e| RenderError::Write { path: path.display().to_string(), message: e.to_string() })
}

/// Saves `image` as PNG at `path`, atomically, replacing an existing file but never one of
/// `inputs` (see [`write_png`]).
pub fn save_png(image: &RgbaImage, path: &Path, inputs: &[&Path]) -> Result<(), RenderError> {
    write_png(image, path, Overwrite::Allow, inputs)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn empty_requests_are_rejected_before_touching_the_gpu() {
        assert!(matches!(render_stills(&[], (10, 10)), Err(RenderError::InvalidRequest(_))));
    }

    #[test]
    fn no_adapter_message_tells_how_to_get_one() {
        let msg = RenderError::NoAdapter("x".into()).to_string();
        assert!(msg.contains("no graphics adapter was found"));
        assert!(msg.contains("apt-get install mesa-vulkan-drivers"));
        assert!(msg.contains("libgl1-mesa-dri"));
    }

    #[test]
    fn save_png_writes_atomically_and_reports_bad_paths() {
        let tmp = tempfile::tempdir().expect("temp dir");
        let dir = tmp.path();
        let path = dir.join("still.png");
        let img = RgbaImage::from_pixel(3, 2, image::Rgba([10, 20, 30, 255]));
        save_png(&img, &path, &[]).expect("saved");
        let back = image::open(&path).expect("readable").to_rgba8();
        assert_eq!(back, img);
        let leftovers: Vec<_> = std::fs::read_dir(dir).expect("list").flatten().collect();
        assert_eq!(leftovers.len(), 1, "temporary file left behind");
        let bad = dir.join("missing-folder").join("x.png");
        assert!(matches!(save_png(&img, &bad, &[]), Err(RenderError::Write { .. })));
        let capture = dir.join("capture.bvh");
        std::fs::write(&capture, b"HIERARCHY").expect("write");
        assert!(save_png(&img, &capture, &[&capture]).is_err(), "replaced an input");
        assert_eq!(std::fs::read(&capture).expect("read"), b"HIERARCHY");
        let refused = write_png(&img, &path, Overwrite::Refuse, &[]).expect_err("overwrote");
        assert!(refused.to_string().contains("already exists"), "{refused}");
    }
}
