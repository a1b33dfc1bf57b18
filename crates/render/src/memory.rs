//! Buffers and images backed by gpu-allocator; each frees itself on drop.

use ash::vk;
use gpu_allocator::vulkan::{Allocation, AllocationCreateDesc, AllocationScheme};
use gpu_allocator::MemoryLocation;

use crate::context::Context;
use crate::error::{RenderError, Result, VkContext};

pub(crate) struct Buffer {
    ctx: Context,
    pub(crate) buffer: vk::Buffer,
    allocation: Option<Allocation>,
}

impl Buffer {
    pub(crate) fn new(
        ctx: &Context,
        what: &'static str,
        size: u64,
        usage: vk::BufferUsageFlags,
        location: MemoryLocation,
    ) -> Result<Buffer> {
        let device = ctx.device();
        let info = vk::BufferCreateInfo::default()
            .size(size)
            .usage(usage)
            .sharing_mode(vk::SharingMode::EXCLUSIVE);
        // SAFETY: valid create info.
        let buffer = unsafe { device.create_buffer(&info, None) }.vk("vkCreateBuffer")?;
        let mut this = Buffer {
            ctx: ctx.clone(),
            buffer,
            allocation: None,
        };
        // SAFETY: the buffer was just created.
        let requirements = unsafe { device.get_buffer_memory_requirements(buffer) };
        let allocation = ctx
            .allocator()
            .allocate(&AllocationCreateDesc {
                name: what,
                requirements,
                location,
                linear: true,
                allocation_scheme: AllocationScheme::GpuAllocatorManaged,
            })
            .map_err(|error| RenderError::Allocation { what, error })?;
        // SAFETY: the memory is unbound and large enough per the requirements.
        unsafe { device.bind_buffer_memory(buffer, allocation.memory(), allocation.offset()) }
            .vk("vkBindBufferMemory")?;
        this.allocation = Some(allocation);
        Ok(this)
    }

    /// The mapped bytes of a host-visible buffer.
    pub(crate) fn mapped(&self) -> &[u8] {
        self.allocation
            .as_ref()
            .and_then(Allocation::mapped_slice)
            .unwrap_or(&[])
    }

    /// Copies `bytes` to the start of a host-visible buffer (as much as fits).
    pub(crate) fn write(&mut self, bytes: &[u8]) {
        if let Some(mapped) = self
            .allocation
            .as_mut()
            .and_then(Allocation::mapped_slice_mut)
        {
            let n = bytes.len().min(mapped.len());
            mapped[..n].copy_from_slice(&bytes[..n]);
        }
    }
}

impl Drop for Buffer {
    fn drop(&mut self) {
        // SAFETY: the owner guarantees the GPU no longer uses the buffer.
        unsafe { self.ctx.device().destroy_buffer(self.buffer, None) };
        if let Some(allocation) = self.allocation.take() {
            let _ = self.ctx.allocator().free(allocation);
        }
    }
}

/// A 2D image with `layers` array layers, device-local.
pub(crate) struct Image {
    ctx: Context,
    pub(crate) image: vk::Image,
    allocation: Option<Allocation>,
    pub(crate) format: vk::Format,
    pub(crate) extent: vk::Extent2D,
    pub(crate) layers: u32,
}

impl Image {
    pub(crate) fn new(
        ctx: &Context,
        what: &'static str,
        format: vk::Format,
        extent: vk::Extent2D,
        layers: u32,
        usage: vk::ImageUsageFlags,
        flags: vk::ImageCreateFlags,
    ) -> Result<Image> {
        let device = ctx.device();
        let info = vk::ImageCreateInfo::default()
            .flags(flags)
            .image_type(vk::ImageType::TYPE_2D)
            .format(format)
            .extent(vk::Extent3D {
                width: extent.width,
                height: extent.height,
                depth: 1,
            })
            .mip_levels(1)
            .array_layers(layers)
            .samples(vk::SampleCountFlags::TYPE_1)
            .tiling(vk::ImageTiling::OPTIMAL)
            .usage(usage)
            .sharing_mode(vk::SharingMode::EXCLUSIVE)
            .initial_layout(vk::ImageLayout::UNDEFINED);
        // SAFETY: valid create info.
        let image = unsafe { device.create_image(&info, None) }.vk("vkCreateImage")?;
        let mut this = Image {
            ctx: ctx.clone(),
            image,
            allocation: None,
            format,
            extent,
            layers,
        };
        // SAFETY: the image was just created.
        let requirements = unsafe { device.get_image_memory_requirements(image) };
        let allocation = ctx
            .allocator()
            .allocate(&AllocationCreateDesc {
                name: what,
                requirements,
                location: MemoryLocation::GpuOnly,
                linear: false,
                allocation_scheme: AllocationScheme::GpuAllocatorManaged,
            })
            .map_err(|error| RenderError::Allocation { what, error })?;
        // SAFETY: the memory is unbound and large enough per the requirements.
        unsafe { device.bind_image_memory(image, allocation.memory(), allocation.offset()) }
            .vk("vkBindImageMemory")?;
        this.allocation = Some(allocation);
        Ok(this)
    }

    /// A view of `count` layers from `first`, as a 2D array (the form multiview and the
    /// compositor's `texture_2d_array` expect).
    pub(crate) fn view(&self, first: u32, count: u32) -> Result<ImageView> {
        self.view_as(self.format, first, count)
    }

    /// Like [`Image::view`], in another compatible format (the image must be mutable).
    pub(crate) fn view_as(&self, format: vk::Format, first: u32, count: u32) -> Result<ImageView> {
        let aspect = if is_depth(self.format) {
            vk::ImageAspectFlags::DEPTH
        } else {
            vk::ImageAspectFlags::COLOR
        };
        let info = vk::ImageViewCreateInfo::default()
            .image(self.image)
            .view_type(vk::ImageViewType::TYPE_2D_ARRAY)
            .format(format)
            .subresource_range(vk::ImageSubresourceRange {
                aspect_mask: aspect,
                base_mip_level: 0,
                level_count: 1,
                base_array_layer: first,
                layer_count: count,
            });
        // SAFETY: valid create info for this image.
        let view =
            unsafe { self.ctx.device().create_image_view(&info, None) }.vk("vkCreateImageView")?;
        Ok(ImageView {
            ctx: self.ctx.clone(),
            view,
        })
    }
}

impl Drop for Image {
    fn drop(&mut self) {
        // SAFETY: the owner guarantees the GPU no longer uses the image.
        unsafe { self.ctx.device().destroy_image(self.image, None) };
        if let Some(allocation) = self.allocation.take() {
            let _ = self.ctx.allocator().free(allocation);
        }
    }
}

pub(crate) struct ImageView {
    ctx: Context,
    pub(crate) view: vk::ImageView,
}

impl Drop for ImageView {
    fn drop(&mut self) {
        // SAFETY: the owner guarantees the GPU no longer uses the view.
        unsafe { self.ctx.device().destroy_image_view(self.view, None) };
    }
}

pub(crate) fn is_depth(format: vk::Format) -> bool {
    matches!(
        format,
        vk::Format::D32_SFLOAT | vk::Format::D24_UNORM_S8_UINT | vk::Format::D16_UNORM
    )
}

pub(crate) fn full_range(aspect: vk::ImageAspectFlags, layers: u32) -> vk::ImageSubresourceRange {
    vk::ImageSubresourceRange {
        aspect_mask: aspect,
        base_mip_level: 0,
        level_count: 1,
        base_array_layer: 0,
        layer_count: layers,
    }
}

/// One image layout transition with synchronization2.
pub(crate) struct Transition {
    pub image: vk::Image,
    pub range: vk::ImageSubresourceRange,
    pub from: (vk::ImageLayout, vk::PipelineStageFlags2, vk::AccessFlags2),
    pub to: (vk::ImageLayout, vk::PipelineStageFlags2, vk::AccessFlags2),
}

/// Records the transitions as one barrier. Safety rests on `cmd` being in the recording state.
pub(crate) fn transition(device: &ash::Device, cmd: vk::CommandBuffer, transitions: &[Transition]) {
    let barriers: Vec<vk::ImageMemoryBarrier2> = transitions
        .iter()
        .map(|t| {
            vk::ImageMemoryBarrier2::default()
                .image(t.image)
                .subresource_range(t.range)
                .old_layout(t.from.0)
                .src_stage_mask(t.from.1)
                .src_access_mask(t.from.2)
                .new_layout(t.to.0)
                .dst_stage_mask(t.to.1)
                .dst_access_mask(t.to.2)
                .src_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
                .dst_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
        })
        .collect();
    let dependency = vk::DependencyInfo::default().image_memory_barriers(&barriers);
    // SAFETY: the caller records into `cmd`; the barriers name live images.
    unsafe { device.cmd_pipeline_barrier2(cmd, &dependency) };
}
