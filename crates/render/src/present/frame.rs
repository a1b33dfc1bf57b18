//! One frame in flight on a window: command buffer, fence and acquire semaphore, plus the
//! image barriers and the screenshot copy a window frame needs.

use ash::vk;

use crate::swapchain::{colour_range, SwapchainError, SwapchainImage};

fn vulkan(call: &'static str) -> impl FnOnce(vk::Result) -> SwapchainError {
    move |result| SwapchainError::Vulkan { call, result }
}

/// The per-frame objects. With one frame in flight, the next frame starts when the GPU has
/// finished the last one, which also keeps at most one image queued beyond the one on screen.
pub struct FrameSync {
    device: ash::Device,
    pool: vk::CommandPool,
    pub command_buffer: vk::CommandBuffer,
    done: vk::Fence,
    pub image_acquired: vk::Semaphore,
}

impl FrameSync {
    pub fn new(device: &ash::Device, queue_family: u32) -> Result<FrameSync, SwapchainError> {
        let pool_info = vk::CommandPoolCreateInfo::default()
            .flags(vk::CommandPoolCreateFlags::RESET_COMMAND_BUFFER)
            .queue_family_index(queue_family);
        // SAFETY: valid device; every object is destroyed in `destroy`.
        unsafe {
            let pool = device
                .create_command_pool(&pool_info, None)
                .map_err(vulkan("vkCreateCommandPool"))?;
            let allocate = vk::CommandBufferAllocateInfo::default()
                .command_pool(pool)
                .level(vk::CommandBufferLevel::PRIMARY)
                .command_buffer_count(1);
            let mut sync = FrameSync {
                device: device.clone(),
                pool,
                command_buffer: vk::CommandBuffer::null(),
                done: vk::Fence::null(),
                image_acquired: vk::Semaphore::null(),
            };
            let made = (|| {
                sync.command_buffer = device
                    .allocate_command_buffers(&allocate)
                    .map_err(vulkan("vkAllocateCommandBuffers"))?[0];
                sync.done = device
                    .create_fence(
                        &vk::FenceCreateInfo::default().flags(vk::FenceCreateFlags::SIGNALED),
                        None,
                    )
                    .map_err(vulkan("vkCreateFence"))?;
                sync.image_acquired = device
                    .create_semaphore(&vk::SemaphoreCreateInfo::default(), None)
                    .map_err(vulkan("vkCreateSemaphore"))?;
                Ok(())
            })();
            match made {
                Ok(()) => Ok(sync),
                Err(error) => {
                    sync.destroy();
                    Err(error)
                }
            }
        }
    }

    /// Waits for the previous frame's GPU work, then starts recording this one.
    pub fn begin(&self) -> Result<vk::CommandBuffer, SwapchainError> {
        // SAFETY: objects of this device; the fence guards the command buffer's reuse.
        unsafe {
            self.device
                .wait_for_fences(&[self.done], true, u64::MAX)
                .map_err(vulkan("vkWaitForFences"))?;
            self.device
                .reset_command_buffer(self.command_buffer, vk::CommandBufferResetFlags::empty())
                .map_err(vulkan("vkResetCommandBuffer"))?;
            self.device
                .begin_command_buffer(
                    self.command_buffer,
                    &vk::CommandBufferBeginInfo::default()
                        .flags(vk::CommandBufferUsageFlags::ONE_TIME_SUBMIT),
                )
                .map_err(vulkan("vkBeginCommandBuffer"))?;
        }
        Ok(self.command_buffer)
    }

    /// Ends recording and submits: waits for the image, signals its present semaphore.
    pub fn submit(&self, queue: vk::Queue, image: &SwapchainImage) -> Result<(), SwapchainError> {
        let waits = [self.image_acquired];
        let stages =
            [vk::PipelineStageFlags::COLOR_ATTACHMENT_OUTPUT | vk::PipelineStageFlags::TRANSFER];
        let signals = [image.render_finished];
        let buffers = [self.command_buffer];
        let submit = vk::SubmitInfo::default()
            .wait_semaphores(&waits)
            .wait_dst_stage_mask(&stages)
            .command_buffers(&buffers)
            .signal_semaphores(&signals);
        // SAFETY: the command buffer is recording; the fence was waited on in `begin`.
        unsafe {
            self.device
                .end_command_buffer(self.command_buffer)
                .map_err(vulkan("vkEndCommandBuffer"))?;
            self.device
                .reset_fences(&[self.done])
                .map_err(vulkan("vkResetFences"))?;
            self.device
                .queue_submit(queue, &[submit], self.done)
                .map_err(vulkan("vkQueueSubmit"))
        }
    }

    /// Ends recording without drawing anything (the frame was skipped).
    pub fn abandon(&self) -> Result<(), SwapchainError> {
        // SAFETY: the command buffer is recording and is reset at the next `begin`.
        unsafe { self.device.end_command_buffer(self.command_buffer) }
            .map_err(vulkan("vkEndCommandBuffer"))
    }

    /// Waits for the last submitted frame.
    pub fn wait(&self) -> Result<(), SwapchainError> {
        // SAFETY: a fence of this device.
        unsafe { self.device.wait_for_fences(&[self.done], true, u64::MAX) }
            .map_err(vulkan("vkWaitForFences"))
    }

    /// # Safety
    /// The GPU must have finished with these objects (device idle).
    pub unsafe fn destroy(&mut self) {
        // SAFETY: per the contract; null handles are ignored by Vulkan.
        unsafe {
            self.device.destroy_semaphore(self.image_acquired, None);
            self.device.destroy_fence(self.done, None);
            self.device.destroy_command_pool(self.pool, None);
        }
        self.image_acquired = vk::Semaphore::null();
        self.done = vk::Fence::null();
        self.pool = vk::CommandPool::null();
    }
}

/// Records a layout change of a whole colour image with the usual access masks for each layout.
pub fn transition(
    device: &ash::Device,
    command_buffer: vk::CommandBuffer,
    image: vk::Image,
    from: vk::ImageLayout,
    to: vk::ImageLayout,
) {
    let (src_stage, src_access) = stage_access(from);
    let (dst_stage, dst_access) = stage_access(to);
    let barrier = vk::ImageMemoryBarrier::default()
        .old_layout(from)
        .new_layout(to)
        .src_access_mask(src_access)
        .dst_access_mask(dst_access)
        .src_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
        .dst_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
        .image(image)
        .subresource_range(colour_range());
    // SAFETY: recording command buffer; the image belongs to the device.
    unsafe {
        device.cmd_pipeline_barrier(
            command_buffer,
            src_stage,
            dst_stage,
            vk::DependencyFlags::empty(),
            &[],
            &[],
            &[barrier],
        )
    };
}

fn stage_access(layout: vk::ImageLayout) -> (vk::PipelineStageFlags, vk::AccessFlags) {
    match layout {
        vk::ImageLayout::UNDEFINED => (
            vk::PipelineStageFlags::TOP_OF_PIPE,
            vk::AccessFlags::empty(),
        ),
        vk::ImageLayout::TRANSFER_SRC_OPTIMAL => (
            vk::PipelineStageFlags::TRANSFER,
            vk::AccessFlags::TRANSFER_READ,
        ),
        vk::ImageLayout::TRANSFER_DST_OPTIMAL => (
            vk::PipelineStageFlags::TRANSFER,
            vk::AccessFlags::TRANSFER_WRITE,
        ),
        vk::ImageLayout::PRESENT_SRC_KHR => (
            vk::PipelineStageFlags::BOTTOM_OF_PIPE,
            vk::AccessFlags::empty(),
        ),
        vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL => (
            vk::PipelineStageFlags::FRAGMENT_SHADER,
            vk::AccessFlags::SHADER_READ,
        ),
        _ => (
            vk::PipelineStageFlags::COLOR_ATTACHMENT_OUTPUT,
            vk::AccessFlags::COLOR_ATTACHMENT_READ | vk::AccessFlags::COLOR_ATTACHMENT_WRITE,
        ),
    }
}

/// A host-visible copy of a swapchain image, filled by the frame's command buffer.
pub struct Screenshot {
    device: ash::Device,
    buffer: vk::Buffer,
    memory: vk::DeviceMemory,
    extent: vk::Extent2D,
    format: vk::Format,
}

impl Screenshot {
    /// Records a copy of `image` (in `layout`, returned to it afterwards) into a new buffer.
    pub fn record(
        instance: &ash::Instance,
        physical_device: vk::PhysicalDevice,
        device: &ash::Device,
        command_buffer: vk::CommandBuffer,
        image: &SwapchainImage,
        layout: vk::ImageLayout,
    ) -> Result<Screenshot, SwapchainError> {
        let size = u64::from(image.extent.width) * u64::from(image.extent.height) * 4;
        let buffer_info = vk::BufferCreateInfo::default()
            .size(size)
            .usage(vk::BufferUsageFlags::TRANSFER_DST)
            .sharing_mode(vk::SharingMode::EXCLUSIVE);
        // SAFETY: valid device; the buffer and memory are freed in Drop.
        let buffer = unsafe { device.create_buffer(&buffer_info, None) }
            .map_err(vulkan("vkCreateBuffer"))?;
        // SAFETY: as above.
        let requirements = unsafe { device.get_buffer_memory_requirements(buffer) };
        // SAFETY: valid physical device.
        let memory_properties =
            unsafe { instance.get_physical_device_memory_properties(physical_device) };
        let wanted = vk::MemoryPropertyFlags::HOST_VISIBLE | vk::MemoryPropertyFlags::HOST_COHERENT;
        let type_index = (0..memory_properties.memory_type_count).find(|&i| {
            requirements.memory_type_bits & (1 << i) != 0
                && memory_properties.memory_types[i as usize]
                    .property_flags
                    .contains(wanted)
        });
        let mut shot = Screenshot {
            device: device.clone(),
            buffer,
            memory: vk::DeviceMemory::null(),
            extent: image.extent,
            format: image.format,
        };
        let type_index = type_index.ok_or_else(|| {
            vulkan("finding host-visible memory")(vk::Result::ERROR_OUT_OF_HOST_MEMORY)
        })?;
        let allocate = vk::MemoryAllocateInfo::default()
            .allocation_size(requirements.size)
            .memory_type_index(type_index);
        // SAFETY: valid device and allocation info.
        shot.memory = unsafe { device.allocate_memory(&allocate, None) }
            .map_err(vulkan("vkAllocateMemory"))?;
        // SAFETY: fresh buffer and memory of the right type and size.
        unsafe { device.bind_buffer_memory(buffer, shot.memory, 0) }
            .map_err(vulkan("vkBindBufferMemory"))?;
        transition(
            device,
            command_buffer,
            image.image,
            layout,
            vk::ImageLayout::TRANSFER_SRC_OPTIMAL,
        );
        let region = vk::BufferImageCopy::default()
            .image_subresource(vk::ImageSubresourceLayers {
                aspect_mask: vk::ImageAspectFlags::COLOR,
                mip_level: 0,
                base_array_layer: 0,
                layer_count: 1,
            })
            .image_extent(vk::Extent3D {
                width: image.extent.width,
                height: image.extent.height,
                depth: 1,
            });
        // SAFETY: recording command buffer; the image is in TRANSFER_SRC_OPTIMAL now.
        unsafe {
            device.cmd_copy_image_to_buffer(
                command_buffer,
                image.image,
                vk::ImageLayout::TRANSFER_SRC_OPTIMAL,
                buffer,
                &[region],
            )
        };
        transition(
            device,
            command_buffer,
            image.image,
            vk::ImageLayout::TRANSFER_SRC_OPTIMAL,
            layout,
        );
        Ok(shot)
    }

    pub fn extent(&self) -> vk::Extent2D {
        self.extent
    }

    /// The pixels as RGBA8, rows top to bottom. Call after the frame's fence has signalled.
    pub fn rgba(&self) -> Result<Vec<u8>, SwapchainError> {
        let size = self.extent.width as usize * self.extent.height as usize * 4;
        // SAFETY: host-visible, coherent memory of at least `size` bytes, GPU work finished.
        let mut pixels = unsafe {
            let pointer = self
                .device
                .map_memory(self.memory, 0, size as u64, vk::MemoryMapFlags::empty())
                .map_err(vulkan("vkMapMemory"))?;
            let bytes = std::slice::from_raw_parts(pointer.cast::<u8>(), size).to_vec();
            self.device.unmap_memory(self.memory);
            bytes
        };
        if matches!(
            self.format,
            vk::Format::B8G8R8A8_UNORM | vk::Format::B8G8R8A8_SRGB
        ) {
            for pixel in pixels.chunks_exact_mut(4) {
                pixel.swap(0, 2);
            }
        }
        for pixel in pixels.chunks_exact_mut(4) {
            pixel[3] = 255; // the window is opaque whatever alpha the drawing left
        }
        Ok(pixels)
    }
}

impl Drop for Screenshot {
    fn drop(&mut self) {
        // SAFETY: the copy was waited for before the screenshot is dropped (callers read it
        // after the frame's fence, or the device is idle on error paths).
        unsafe {
            self.device.destroy_buffer(self.buffer, None);
            self.device.free_memory(self.memory, None);
        }
    }
}
