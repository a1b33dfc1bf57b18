//! Compositions of the eye image for people without shutter glasses (side by side, top and
//! bottom, red-cyan anaglyph) and plain copies of one eye: a full-screen pass from an
//! [`EyeTarget`] into any colour image view (an offscreen image or a swapchain image).

use ash::vk;

use crate::context::Context;
use crate::error::{RenderError, Result, VkContext};
use crate::memory::{full_range, transition, Transition};
use crate::pipeline::{create_pipeline, set_viewport, spirv, PipelineDesc, ShaderModule};
use crate::target::EyeTarget;

/// How the eye image becomes one picture.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Composition {
    /// Layer 0 alone (the left eye, or a one-layer mono image).
    Left,
    /// Layer 1 alone.
    Right,
    /// Left eye in the left half, right eye in the right half.
    SideBySide,
    /// Left eye in the top half, right eye in the bottom half.
    TopBottom,
    /// Red from the left eye (as grey, to avoid rivalry), green and blue from the right.
    Anaglyph,
}

impl Composition {
    /// The shader's mode number (see shaders/compose.wgsl).
    fn mode(self) -> u32 {
        match self {
            Composition::Left => 0,
            Composition::Right => 1,
            Composition::SideBySide => 2,
            Composition::TopBottom => 3,
            Composition::Anaglyph => 4,
        }
    }

    /// Eye image layers the composition reads.
    pub fn layers_needed(self) -> u32 {
        match self {
            Composition::Left => 1,
            _ => 2,
        }
    }
}

/// Where a composition is drawn.
#[derive(Clone, Copy, Debug)]
pub struct Destination {
    pub image: vk::Image,
    /// A 2D colour view of `image` in the compositor's format.
    pub view: vk::ImageView,
    pub extent: vk::Extent2D,
    /// The layout the image is in now (`UNDEFINED` discards it, e.g. a freshly acquired
    /// swapchain image; the wait is at the colour-attachment-output stage).
    pub old_layout: vk::ImageLayout,
    /// The layout to leave it in: `PRESENT_SRC_KHR`, `TRANSFER_SRC_OPTIMAL`, ...
    pub new_layout: vk::ImageLayout,
}

pub struct Compositor {
    ctx: Context,
    set_layout: vk::DescriptorSetLayout,
    layout: vk::PipelineLayout,
    pipeline: vk::Pipeline,
    format: vk::Format,
}

/// An eye image bound for composition. It refers to the [`EyeTarget`]'s view: drop it
/// before the target.
pub struct CompositionSource {
    ctx: Context,
    pool: vk::DescriptorPool,
    set: vk::DescriptorSet,
    layers: u32,
}

impl Compositor {
    /// A compositor drawing into images of `format`.
    pub fn new(ctx: &Context, format: vk::Format) -> Result<Compositor> {
        let device = ctx.device();
        let bindings = [vk::DescriptorSetLayoutBinding::default()
            .binding(0)
            .descriptor_type(vk::DescriptorType::SAMPLED_IMAGE)
            .descriptor_count(1)
            .stage_flags(vk::ShaderStageFlags::FRAGMENT)];
        let set_info = vk::DescriptorSetLayoutCreateInfo::default().bindings(&bindings);
        // SAFETY: valid create info.
        let set_layout = unsafe { device.create_descriptor_set_layout(&set_info, None) }
            .vk("vkCreateDescriptorSetLayout")?;
        let mut compositor = Compositor {
            ctx: ctx.clone(),
            set_layout,
            layout: vk::PipelineLayout::null(),
            pipeline: vk::Pipeline::null(),
            format,
        };
        let push = [vk::PushConstantRange {
            stage_flags: vk::ShaderStageFlags::FRAGMENT,
            offset: 0,
            size: 12,
        }];
        let set_layouts = [set_layout];
        let layout_info = vk::PipelineLayoutCreateInfo::default()
            .set_layouts(&set_layouts)
            .push_constant_ranges(&push);
        // SAFETY: valid create info.
        compositor.layout = unsafe { device.create_pipeline_layout(&layout_info, None) }
            .vk("vkCreatePipelineLayout")?;
        let vertex = ShaderModule::new(ctx, spirv!("compose", "vs_fullscreen"))?;
        let fragment = ShaderModule::new(ctx, spirv!("compose", "fs_compose"))?;
        compositor.pipeline = create_pipeline(
            ctx,
            &PipelineDesc {
                vertex: &vertex,
                vertex_entry: c"vs_fullscreen",
                fragment: &fragment,
                fragment_entry: c"fs_compose",
                layout: compositor.layout,
                vertex_input: vk::PipelineVertexInputStateCreateInfo::default(),
                color_format: format,
                depth_format: None,
                view_mask: 0,
                cull_back_faces: false,
            },
        )?;
        Ok(compositor)
    }

    pub fn format(&self) -> vk::Format {
        self.format
    }

    /// Binds an eye image for composition.
    pub fn source(&self, eyes: &EyeTarget) -> Result<CompositionSource> {
        let device = self.ctx.device();
        let sizes = [vk::DescriptorPoolSize {
            ty: vk::DescriptorType::SAMPLED_IMAGE,
            descriptor_count: 1,
        }];
        let pool_info = vk::DescriptorPoolCreateInfo::default()
            .max_sets(1)
            .pool_sizes(&sizes);
        // SAFETY: valid create info.
        let pool = unsafe { device.create_descriptor_pool(&pool_info, None) }
            .vk("vkCreateDescriptorPool")?;
        let mut source = CompositionSource {
            ctx: self.ctx.clone(),
            pool,
            set: vk::DescriptorSet::null(),
            layers: eyes.layers(),
        };
        let layouts = [self.set_layout];
        let allocate = vk::DescriptorSetAllocateInfo::default()
            .descriptor_pool(pool)
            .set_layouts(&layouts);
        // SAFETY: the pool has room for exactly this set.
        source.set = unsafe { device.allocate_descriptor_sets(&allocate) }
            .vk("vkAllocateDescriptorSets")?[0];
        let image = [vk::DescriptorImageInfo {
            sampler: vk::Sampler::null(),
            image_view: eyes.color_view(),
            image_layout: vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL,
        }];
        let write = vk::WriteDescriptorSet::default()
            .dst_set(source.set)
            .dst_binding(0)
            .descriptor_type(vk::DescriptorType::SAMPLED_IMAGE)
            .image_info(&image);
        // SAFETY: the set is not in use yet.
        unsafe { device.update_descriptor_sets(&[write], &[]) };
        Ok(source)
    }

    /// Records the composition of `source` (an eye image in `SHADER_READ_ONLY_OPTIMAL`, as
    /// [`crate::Renderer::record`] leaves it) into `destination`. `cmd` must be recording,
    /// outside any rendering.
    pub fn record(
        &self,
        cmd: vk::CommandBuffer,
        source: &CompositionSource,
        destination: &Destination,
        composition: Composition,
    ) -> Result<()> {
        if source.layers < composition.layers_needed() {
            return Err(RenderError::CompositionNeedsStereo {
                composition,
                layers: source.layers,
            });
        }
        let device = self.ctx.device();
        let range = full_range(vk::ImageAspectFlags::COLOR, 1);
        let attachment = [vk::RenderingAttachmentInfo::default()
            .image_view(destination.view)
            .image_layout(vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL)
            .load_op(vk::AttachmentLoadOp::DONT_CARE)
            .store_op(vk::AttachmentStoreOp::STORE)];
        let rendering = vk::RenderingInfo::default()
            .render_area(vk::Rect2D {
                offset: vk::Offset2D { x: 0, y: 0 },
                extent: destination.extent,
            })
            .layer_count(1)
            .color_attachments(&attachment);
        let mut push = [0u8; 12];
        push[0..4].copy_from_slice(&composition.mode().to_ne_bytes());
        push[4..8].copy_from_slice(&(destination.extent.width as f32).to_ne_bytes());
        push[8..12].copy_from_slice(&(destination.extent.height as f32).to_ne_bytes());
        let (after_stage, after_access) = consumer_of(destination.new_layout);
        transition(
            device,
            cmd,
            &[Transition {
                image: destination.image,
                range,
                from: (
                    destination.old_layout,
                    vk::PipelineStageFlags2::COLOR_ATTACHMENT_OUTPUT
                        | vk::PipelineStageFlags2::ALL_TRANSFER,
                    vk::AccessFlags2::NONE,
                ),
                to: (
                    vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL,
                    vk::PipelineStageFlags2::COLOR_ATTACHMENT_OUTPUT,
                    vk::AccessFlags2::COLOR_ATTACHMENT_WRITE,
                ),
            }],
        );
        // SAFETY: `cmd` is recording (the caller's contract); all handles are alive.
        unsafe {
            device.cmd_begin_rendering(cmd, &rendering);
            device.cmd_bind_pipeline(cmd, vk::PipelineBindPoint::GRAPHICS, self.pipeline);
            set_viewport(device, cmd, destination.extent);
            device.cmd_bind_descriptor_sets(
                cmd,
                vk::PipelineBindPoint::GRAPHICS,
                self.layout,
                0,
                &[source.set],
                &[],
            );
            device.cmd_push_constants(cmd, self.layout, vk::ShaderStageFlags::FRAGMENT, 0, &push);
            device.cmd_draw(cmd, 3, 1, 0, 0);
            device.cmd_end_rendering(cmd);
        }
        transition(
            device,
            cmd,
            &[Transition {
                image: destination.image,
                range,
                from: (
                    vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL,
                    vk::PipelineStageFlags2::COLOR_ATTACHMENT_OUTPUT,
                    vk::AccessFlags2::COLOR_ATTACHMENT_WRITE,
                ),
                to: (destination.new_layout, after_stage, after_access),
            }],
        );
        Ok(())
    }
}

/// The stage and access that will next use an image left in `layout`.
fn consumer_of(layout: vk::ImageLayout) -> (vk::PipelineStageFlags2, vk::AccessFlags2) {
    match layout {
        vk::ImageLayout::TRANSFER_SRC_OPTIMAL => (
            vk::PipelineStageFlags2::ALL_TRANSFER,
            vk::AccessFlags2::TRANSFER_READ,
        ),
        vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL => (
            vk::PipelineStageFlags2::FRAGMENT_SHADER,
            vk::AccessFlags2::SHADER_SAMPLED_READ,
        ),
        // Presentation: the queue's semaphore signal orders it; nothing to wait for here.
        _ => (vk::PipelineStageFlags2::NONE, vk::AccessFlags2::NONE),
    }
}

impl Drop for Compositor {
    fn drop(&mut self) {
        let device = self.ctx.device();
        // SAFETY: the owner guarantees the GPU is done with these objects.
        unsafe {
            device.destroy_pipeline(self.pipeline, None);
            device.destroy_pipeline_layout(self.layout, None);
            device.destroy_descriptor_set_layout(self.set_layout, None);
        }
    }
}

impl Drop for CompositionSource {
    fn drop(&mut self) {
        // SAFETY: destroying the pool frees its set; the owner guarantees it is unused.
        unsafe { self.ctx.device().destroy_descriptor_pool(self.pool, None) };
    }
}
