//! Headless rendering: draw a scene into an offscreen eye image, optionally compose it, and
//! read the pixels back to CPU memory. Built from the same renderer and compositor a window
//! uses.

use ash::vk;
use glam::Mat4;
use gpu_allocator::MemoryLocation;

use crate::compose::{Composition, CompositionSource, Compositor, Destination};
use crate::context::Context;
use crate::error::{RenderError, Result};
use crate::memory::{full_range, transition, Buffer, Image, ImageView, Transition};
use crate::primitive::Scene;
use crate::renderer::{Renderer, RendererOptions};
use crate::stereo::{Eye, StereoCamera, View};
use crate::target::{check_size, EyeTarget};

/// The format of every image read back: 8-bit sRGB RGBA, as PNG files want it.
pub const OUTPUT_FORMAT: vk::Format = vk::Format::R8G8B8A8_SRGB;

/// What one render produces.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Output {
    /// The centre view, no stereo.
    Mono,
    Left,
    Right,
    /// Two images, left then right.
    Pair,
    SideBySide,
    TopBottom,
    Anaglyph,
}

impl Output {
    fn composition(self) -> Option<Composition> {
        match self {
            Output::SideBySide => Some(Composition::SideBySide),
            Output::TopBottom => Some(Composition::TopBottom),
            Output::Anaglyph => Some(Composition::Anaglyph),
            _ => None,
        }
    }

    fn views(self) -> Vec<View> {
        match self {
            Output::Mono => vec![View::Mono],
            Output::Left => vec![View::Eye(Eye::Left)],
            Output::Right => vec![View::Eye(Eye::Right)],
            _ => Eye::BOTH.map(View::Eye).to_vec(),
        }
    }

    /// Size of each eye image for an output of `width`×`height`.
    fn eye_size(self, width: u32, height: u32) -> Result<(u32, u32)> {
        let bad = |reason: &str| RenderError::BadSize {
            width,
            height,
            reason: reason.to_string(),
        };
        match self {
            Output::SideBySide if !width.is_multiple_of(2) => {
                Err(bad("side by side needs an even width"))
            }
            Output::SideBySide => Ok((width / 2, height)),
            Output::TopBottom if !height.is_multiple_of(2) => {
                Err(bad("top-bottom needs an even height"))
            }
            Output::TopBottom => Ok((width, height / 2)),
            _ => Ok((width, height)),
        }
    }
}

/// 8-bit sRGB RGBA pixels, rows top to bottom, tightly packed.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct RgbaImage {
    pub width: u32,
    pub height: u32,
    pub pixels: Vec<u8>,
}

impl RgbaImage {
    pub fn pixel(&self, x: u32, y: u32) -> [u8; 4] {
        let i = ((y * self.width + x) * 4) as usize;
        [
            self.pixels[i],
            self.pixels[i + 1],
            self.pixels[i + 2],
            self.pixels[i + 3],
        ]
    }
}

#[derive(Clone, Copy, Debug)]
pub struct OffscreenOptions {
    /// Size of each output image.
    pub width: u32,
    pub height: u32,
    pub output: Output,
    /// Draw both eyes in one multiview pass when the device can (`false`: two passes).
    pub multiview: bool,
}

/// The composed picture and what it is composed from.
struct Composed {
    compositor: Compositor,
    // Declared before `image`: views and sources go first.
    view: ImageView,
    source: CompositionSource,
    image: Image,
}

pub struct OffscreenRenderer {
    ctx: Context,
    output: Output,
    renderer: Renderer,
    composed: Option<Composed>,
    eyes: EyeTarget,
    readback: Buffer,
    /// The last render's images; kept so each frame reuses their memory.
    images: Vec<RgbaImage>,
}

impl OffscreenRenderer {
    pub fn new(ctx: &Context, options: &OffscreenOptions) -> Result<OffscreenRenderer> {
        let output = options.output;
        let extent = check_size(ctx, options.width, options.height)?;
        let (eye_width, eye_height) = output.eye_size(extent.width, extent.height)?;
        let renderer = Renderer::new(
            ctx,
            &RendererOptions {
                color_format: OUTPUT_FORMAT,
                multiview: options.multiview,
            },
        )?;
        let layers = output.views().len() as u32;
        let eyes = EyeTarget::new(ctx, eye_width, eye_height, layers, OUTPUT_FORMAT)?;
        let composed = match output.composition() {
            Some(_) => {
                let compositor = Compositor::new(ctx, OUTPUT_FORMAT)?;
                let image = Image::new(
                    ctx,
                    "composed image",
                    OUTPUT_FORMAT,
                    extent,
                    1,
                    vk::ImageUsageFlags::COLOR_ATTACHMENT | vk::ImageUsageFlags::TRANSFER_SRC,
                    vk::ImageCreateFlags::empty(),
                )?;
                Some(Composed {
                    view: image.view(0, 1)?,
                    source: compositor.source(&eyes)?,
                    compositor,
                    image,
                })
            }
            None => None,
        };
        let count = if composed.is_some() { 1 } else { layers };
        let bytes = u64::from(extent.width) * u64::from(extent.height) * 4 * u64::from(count);
        let readback = Buffer::new(
            ctx,
            "readback",
            bytes,
            vk::BufferUsageFlags::TRANSFER_DST,
            MemoryLocation::GpuToCpu,
        )?;
        let image = RgbaImage {
            width: extent.width,
            height: extent.height,
            pixels: vec![0; (bytes / u64::from(count)) as usize],
        };
        Ok(OffscreenRenderer {
            ctx: ctx.clone(),
            output,
            renderer,
            composed,
            eyes,
            readback,
            images: vec![image; count as usize],
        })
    }

    pub fn uses_multiview(&self) -> bool {
        self.renderer.uses_multiview()
    }

    /// The view matrices this output draws with `camera`.
    fn matrices(&self, camera: &StereoCamera) -> Vec<Mat4> {
        let aspect = self.eyes.aspect();
        self.output
            .views()
            .into_iter()
            .map(|view| camera.view_projection(view, aspect))
            .collect()
    }

    /// Renders `scene` seen by `camera` and returns the images (two for [`Output::Pair`]),
    /// valid until the next render.
    pub fn render(&mut self, scene: &Scene, camera: &StereoCamera) -> Result<&[RgbaImage]> {
        camera.check().map_err(RenderError::BadCamera)?;
        let matrices = self.matrices(camera);
        let device = self.ctx.device();
        let image_bytes = self.images.first().map_or(0, |i| i.pixels.len()).max(1);
        let this = &*self;
        self.ctx.one_shot(|cmd| {
            this.renderer.record(cmd, &this.eyes, scene, &matrices)?;
            let (image, layers, extent) = match (&this.composed, this.output.composition()) {
                (Some(composed), Some(composition)) => {
                    let extent = composed.image.extent;
                    composed.compositor.record(
                        cmd,
                        &composed.source,
                        &Destination {
                            image: composed.image.image,
                            view: composed.view.view,
                            extent,
                            old_layout: vk::ImageLayout::UNDEFINED,
                            new_layout: vk::ImageLayout::TRANSFER_SRC_OPTIMAL,
                        },
                        composition,
                    )?;
                    (composed.image.image, 1, extent)
                }
                _ => {
                    let layers = this.eyes.layers();
                    transition(device, cmd, &[eyes_to_transfer(&this.eyes)]);
                    (this.eyes.color_image(), layers, this.eyes.extent())
                }
            };
            let layer_bytes = u64::from(extent.width) * u64::from(extent.height) * 4;
            let regions: Vec<vk::BufferImageCopy> = (0..layers)
                .map(|layer| vk::BufferImageCopy {
                    buffer_offset: layer_bytes * u64::from(layer),
                    buffer_row_length: 0,
                    buffer_image_height: 0,
                    image_subresource: vk::ImageSubresourceLayers {
                        aspect_mask: vk::ImageAspectFlags::COLOR,
                        mip_level: 0,
                        base_array_layer: layer,
                        layer_count: 1,
                    },
                    image_offset: vk::Offset3D::default(),
                    image_extent: vk::Extent3D {
                        width: extent.width,
                        height: extent.height,
                        depth: 1,
                    },
                })
                .collect();
            let to_host = [vk::MemoryBarrier2::default()
                .src_stage_mask(vk::PipelineStageFlags2::ALL_TRANSFER)
                .src_access_mask(vk::AccessFlags2::TRANSFER_WRITE)
                .dst_stage_mask(vk::PipelineStageFlags2::HOST)
                .dst_access_mask(vk::AccessFlags2::HOST_READ)];
            // SAFETY: `cmd` is recording; the image is in TRANSFER_SRC_OPTIMAL and the buffer
            // holds `layers` images of this extent.
            unsafe {
                device.cmd_copy_image_to_buffer(
                    cmd,
                    image,
                    vk::ImageLayout::TRANSFER_SRC_OPTIMAL,
                    this.readback.buffer,
                    &regions,
                );
                device.cmd_pipeline_barrier2(
                    cmd,
                    &vk::DependencyInfo::default().memory_barriers(&to_host),
                );
            }
            Ok(())
        })?;
        let mapped = self.readback.mapped();
        for (image, bytes) in self.images.iter_mut().zip(mapped.chunks_exact(image_bytes)) {
            image.pixels.copy_from_slice(bytes);
        }
        Ok(&self.images)
    }
}

fn eyes_to_transfer(eyes: &EyeTarget) -> Transition {
    Transition {
        image: eyes.color_image(),
        range: full_range(vk::ImageAspectFlags::COLOR, eyes.layers()),
        from: (
            vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL,
            vk::PipelineStageFlags2::ALL_TRANSFER,
            vk::AccessFlags2::TRANSFER_READ,
        ),
        to: (
            vk::ImageLayout::TRANSFER_SRC_OPTIMAL,
            vk::PipelineStageFlags2::ALL_TRANSFER,
            vk::AccessFlags2::TRANSFER_READ,
        ),
    }
}
