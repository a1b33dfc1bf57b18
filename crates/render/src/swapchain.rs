//! A window surface and its swapchain, recreated on resize, out-of-date and suboptimal.
//!
//! Takes plain ash handles, so it works with any device that enabled `VK_KHR_swapchain`.

use ash::vk;
use raw_window_handle::{RawDisplayHandle, RawWindowHandle};

use crate::present::PresentLabel;

#[derive(Debug, thiserror::Error)]
pub enum SwapchainError {
    #[error("cannot create a Vulkan surface for the window: {0}")]
    Surface(vk::Result),
    #[error("the GPU's queue family {family} cannot present to this window")]
    NoPresentSupport { family: u32 },
    #[error("the surface offers no usable colour format")]
    NoFormat,
    #[error("{call} failed: {result}")]
    Vulkan {
        call: &'static str,
        result: vk::Result,
    },
}

fn vulkan(call: &'static str) -> impl FnOnce(vk::Result) -> SwapchainError {
    move |result| SwapchainError::Vulkan { call, result }
}

/// The instance extensions a window surface on this display needs.
pub fn required_instance_extensions(
    display: RawDisplayHandle,
) -> Result<Vec<&'static std::ffi::CStr>, SwapchainError> {
    let names =
        ash_window::enumerate_required_extensions(display).map_err(SwapchainError::Surface)?;
    // SAFETY: ash-window returns pointers to static, NUL-terminated extension names.
    Ok(names
        .iter()
        .map(|&name| unsafe { std::ffi::CStr::from_ptr(name) })
        .collect())
}

/// How presents wait for the vertical blank.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PresentMode {
    /// One image per vertical blank, queued: frame-sequential stereo needs this.
    Fifo,
    Mailbox,
    Immediate,
}

impl PresentMode {
    pub fn name(self) -> &'static str {
        match self {
            PresentMode::Fifo => "fifo",
            PresentMode::Mailbox => "mailbox",
            PresentMode::Immediate => "immediate",
        }
    }

    pub fn parse(text: &str) -> Option<PresentMode> {
        [
            PresentMode::Fifo,
            PresentMode::Mailbox,
            PresentMode::Immediate,
        ]
        .into_iter()
        .find(|mode| mode.name() == text)
    }

    fn vk(self) -> vk::PresentModeKHR {
        match self {
            PresentMode::Fifo => vk::PresentModeKHR::FIFO,
            PresentMode::Mailbox => vk::PresentModeKHR::MAILBOX,
            PresentMode::Immediate => vk::PresentModeKHR::IMMEDIATE,
        }
    }
}

/// The Vulkan objects a swapchain is made with.
#[derive(Clone)]
pub struct SwapchainDevice {
    pub entry: ash::Entry,
    pub instance: ash::Instance,
    pub physical_device: vk::PhysicalDevice,
    pub device: ash::Device,
    pub queue_family: u32,
}

/// The images to draw into this frame.
#[derive(Clone, Copy, Debug)]
pub struct SwapchainImage {
    pub index: u32,
    pub image: vk::Image,
    pub view: vk::ImageView,
    pub extent: vk::Extent2D,
    pub format: vk::Format,
    /// Signal this from the submit that draws the image; the present waits on it.
    pub render_finished: vk::Semaphore,
}

/// A surface with its swapchain. Destroy with [`Swapchain::destroy`] after the device is idle.
pub struct Swapchain {
    handles: SwapchainDevice,
    surface_loader: ash::khr::surface::Instance,
    loader: ash::khr::swapchain::Device,
    surface: vk::SurfaceKHR,
    swapchain: vk::SwapchainKHR,
    images: Vec<vk::Image>,
    views: Vec<vk::ImageView>,
    /// One per image: a present's wait semaphore may only be reused once that image returns.
    render_finished: Vec<vk::Semaphore>,
    format: vk::SurfaceFormatKHR,
    extent: vk::Extent2D,
    requested_mode: PresentMode,
    present_mode: PresentMode,
    /// Set by out-of-date or suboptimal results; the next acquire recreates first.
    stale: bool,
    /// Counts (re)creations, so users can rebuild what depends on the images.
    generation: u64,
}

/// What happened when asking for the next image.
pub enum Acquired {
    Image(SwapchainImage),
    /// The window has no area (minimised) or the swapchain had to be recreated: skip this frame.
    NotNow,
}

impl Swapchain {
    /// Creates the surface of a window and a swapchain of `extent` (used when the surface does
    /// not fix its own size).
    ///
    /// # Safety
    /// The window handles must stay valid until [`Swapchain::destroy`].
    pub unsafe fn new(
        handles: SwapchainDevice,
        display: RawDisplayHandle,
        window: RawWindowHandle,
        extent: vk::Extent2D,
        present_mode: PresentMode,
    ) -> Result<Swapchain, SwapchainError> {
        // SAFETY: the caller keeps the window alive; the instance enabled the surface extensions.
        let surface = unsafe {
            ash_window::create_surface(&handles.entry, &handles.instance, display, window, None)
        }
        .map_err(SwapchainError::Surface)?;
        let surface_loader = ash::khr::surface::Instance::new(&handles.entry, &handles.instance);
        let loader = ash::khr::swapchain::Device::new(&handles.instance, &handles.device);
        let mut swapchain = Swapchain {
            handles,
            surface_loader,
            loader,
            surface,
            swapchain: vk::SwapchainKHR::null(),
            images: Vec::new(),
            views: Vec::new(),
            render_finished: Vec::new(),
            format: vk::SurfaceFormatKHR::default(),
            extent,
            requested_mode: present_mode,
            present_mode,
            stale: true,
            generation: 0,
        };
        let checked = swapchain.check_support().and_then(|()| swapchain.rebuild());
        if let Err(error) = checked {
            // SAFETY: nothing uses the half-built swapchain.
            unsafe { swapchain.destroy() };
            return Err(error);
        }
        Ok(swapchain)
    }

    pub fn handle(&self) -> vk::SwapchainKHR {
        self.swapchain
    }

    pub fn extent(&self) -> vk::Extent2D {
        self.extent
    }

    pub fn format(&self) -> vk::Format {
        self.format.format
    }

    pub fn present_mode(&self) -> PresentMode {
        self.present_mode
    }

    /// How many times the swapchain was built (1 after creation).
    pub fn generation(&self) -> u64 {
        self.generation
    }

    pub fn image_count(&self) -> usize {
        self.images.len()
    }

    /// The present modes the surface offers.
    pub fn supported_present_modes(&self) -> Result<Vec<vk::PresentModeKHR>, SwapchainError> {
        // SAFETY: valid physical device and surface.
        unsafe {
            self.surface_loader
                .get_physical_device_surface_present_modes(
                    self.handles.physical_device,
                    self.surface,
                )
        }
        .map_err(vulkan("vkGetPhysicalDeviceSurfacePresentModesKHR"))
    }

    /// The largest image the surface can present now.
    pub fn max_extent(&self) -> Result<vk::Extent2D, SwapchainError> {
        // SAFETY: valid physical device and surface.
        let caps = unsafe {
            self.surface_loader
                .get_physical_device_surface_capabilities(
                    self.handles.physical_device,
                    self.surface,
                )
        }
        .map_err(vulkan("vkGetPhysicalDeviceSurfaceCapabilitiesKHR"))?;
        Ok(caps.max_image_extent)
    }

    /// Asks for a new size (the window was resized); takes effect at the next acquire.
    pub fn resize(&mut self, extent: vk::Extent2D) {
        if extent != self.extent {
            self.extent = extent;
            self.stale = true;
        }
    }

    /// The next image to draw into; `acquired` is signalled when it may be written.
    pub fn acquire(&mut self, acquired: vk::Semaphore) -> Result<Acquired, SwapchainError> {
        if self.stale {
            self.rebuild()?;
            if self.stale {
                return Ok(Acquired::NotNow);
            }
        }
        // SAFETY: valid swapchain; the semaphore is unsignalled (its last wait has completed).
        let result = unsafe {
            self.loader
                .acquire_next_image(self.swapchain, u64::MAX, acquired, vk::Fence::null())
        };
        match result {
            Ok((index, suboptimal)) => {
                // A suboptimal image still works: draw it, rebuild after presenting it.
                self.stale |= suboptimal;
                let i = index as usize;
                Ok(Acquired::Image(SwapchainImage {
                    index,
                    image: self.images[i],
                    view: self.views[i],
                    extent: self.extent,
                    format: self.format.format,
                    render_finished: self.render_finished[i],
                }))
            }
            Err(vk::Result::ERROR_OUT_OF_DATE_KHR) => {
                self.stale = true;
                Ok(Acquired::NotNow)
            }
            Err(result) => Err(vulkan("vkAcquireNextImageKHR")(result)),
        }
    }

    /// Presents an acquired image, labelled for presentation feedback. Returns whether the
    /// present was queued (false: out of date, rebuilt at the next acquire).
    pub fn present(
        &mut self,
        queue: vk::Queue,
        image: &SwapchainImage,
        label: PresentLabel,
    ) -> Result<bool, SwapchainError> {
        let swapchains = [self.swapchain];
        let indices = [image.index];
        let waits = [image.render_finished];
        let mut info = vk::PresentInfoKHR::default()
            .wait_semaphores(&waits)
            .swapchains(&swapchains)
            .image_indices(&indices);
        let ids;
        let mut id_info;
        let times;
        let mut times_info;
        match label {
            PresentLabel::None => {}
            PresentLabel::Id(id) => {
                ids = [id];
                id_info = vk::PresentIdKHR::default().present_ids(&ids);
                info = info.push_next(&mut id_info);
            }
            PresentLabel::Timing(id) => {
                times = [vk::PresentTimeGOOGLE {
                    present_id: id,
                    desired_present_time: 0,
                }];
                times_info = vk::PresentTimesInfoGOOGLE::default().times(&times);
                info = info.push_next(&mut times_info);
            }
        }
        // SAFETY: the image was acquired from this swapchain and its drawing signals `waits`.
        match unsafe { self.loader.queue_present(queue, &info) } {
            Ok(suboptimal) => {
                self.stale |= suboptimal;
                Ok(true)
            }
            Err(vk::Result::ERROR_OUT_OF_DATE_KHR) => {
                self.stale = true;
                Ok(false)
            }
            Err(result) => Err(vulkan("vkQueuePresentKHR")(result)),
        }
    }

    fn check_support(&self) -> Result<(), SwapchainError> {
        let h = &self.handles;
        // SAFETY: valid physical device, family index and surface.
        let supported = unsafe {
            self.surface_loader.get_physical_device_surface_support(
                h.physical_device,
                h.queue_family,
                self.surface,
            )
        }
        .map_err(vulkan("vkGetPhysicalDeviceSurfaceSupportKHR"))?;
        if supported {
            Ok(())
        } else {
            Err(SwapchainError::NoPresentSupport {
                family: h.queue_family,
            })
        }
    }

    /// (Re)creates the swapchain for the current surface size. Leaves `stale` set when the
    /// surface has no area (a minimised window).
    fn rebuild(&mut self) -> Result<(), SwapchainError> {
        let h = self.handles.clone();
        // SAFETY: valid physical device and surface.
        let caps = unsafe {
            self.surface_loader
                .get_physical_device_surface_capabilities(h.physical_device, self.surface)
        }
        .map_err(vulkan("vkGetPhysicalDeviceSurfaceCapabilitiesKHR"))?;
        let extent = if caps.current_extent.width == u32::MAX {
            vk::Extent2D {
                width: self
                    .extent
                    .width
                    .clamp(caps.min_image_extent.width, caps.max_image_extent.width),
                height: self
                    .extent
                    .height
                    .clamp(caps.min_image_extent.height, caps.max_image_extent.height),
            }
        } else {
            caps.current_extent
        };
        if extent.width == 0 || extent.height == 0 {
            self.stale = true;
            return Ok(());
        }
        // SAFETY: valid physical device and surface.
        let formats = unsafe {
            self.surface_loader
                .get_physical_device_surface_formats(h.physical_device, self.surface)
        }
        .map_err(vulkan("vkGetPhysicalDeviceSurfaceFormatsKHR"))?;
        self.format = choose_format(&formats).ok_or(SwapchainError::NoFormat)?;
        let modes = self.supported_present_modes()?;
        self.present_mode = if modes.contains(&self.requested_mode.vk()) {
            self.requested_mode
        } else {
            PresentMode::Fifo // always supported
        };
        let mut image_count = caps.min_image_count + 1;
        if caps.max_image_count > 0 {
            image_count = image_count.min(caps.max_image_count);
        }
        let usage = vk::ImageUsageFlags::COLOR_ATTACHMENT
            | (caps.supported_usage_flags
                & (vk::ImageUsageFlags::TRANSFER_SRC | vk::ImageUsageFlags::TRANSFER_DST));
        let old = self.swapchain;
        let info = vk::SwapchainCreateInfoKHR::default()
            .surface(self.surface)
            .min_image_count(image_count)
            .image_format(self.format.format)
            .image_color_space(self.format.color_space)
            .image_extent(extent)
            .image_array_layers(1)
            .image_usage(usage)
            .image_sharing_mode(vk::SharingMode::EXCLUSIVE)
            .pre_transform(
                if caps
                    .supported_transforms
                    .contains(vk::SurfaceTransformFlagsKHR::IDENTITY)
                {
                    vk::SurfaceTransformFlagsKHR::IDENTITY
                } else {
                    caps.current_transform
                },
            )
            .composite_alpha(choose_alpha(caps.supported_composite_alpha))
            .present_mode(self.present_mode.vk())
            .clipped(true)
            .old_swapchain(old);
        // Images of the old swapchain may still be in use by earlier presents.
        // SAFETY: valid device.
        unsafe { h.device.device_wait_idle() }.map_err(vulkan("vkDeviceWaitIdle"))?;
        // SAFETY: valid create info; the old swapchain is retired by this call.
        let swapchain = unsafe { self.loader.create_swapchain(&info, None) }
            .map_err(vulkan("vkCreateSwapchainKHR"))?;
        self.destroy_images();
        if old != vk::SwapchainKHR::null() {
            // SAFETY: the device is idle and the old swapchain was retired.
            unsafe { self.loader.destroy_swapchain(old, None) };
        }
        self.swapchain = swapchain;
        self.extent = extent;
        // SAFETY: valid swapchain.
        self.images = unsafe { self.loader.get_swapchain_images(swapchain) }
            .map_err(vulkan("vkGetSwapchainImagesKHR"))?;
        for &image in &self.images {
            let view_info = vk::ImageViewCreateInfo::default()
                .image(image)
                .view_type(vk::ImageViewType::TYPE_2D)
                .format(self.format.format)
                .subresource_range(colour_range());
            // SAFETY: valid image of this device.
            let view = unsafe { h.device.create_image_view(&view_info, None) }
                .map_err(vulkan("vkCreateImageView"))?;
            self.views.push(view);
            // SAFETY: valid device.
            let semaphore = unsafe {
                h.device
                    .create_semaphore(&vk::SemaphoreCreateInfo::default(), None)
            }
            .map_err(vulkan("vkCreateSemaphore"))?;
            self.render_finished.push(semaphore);
        }
        self.stale = false;
        self.generation += 1;
        Ok(())
    }

    fn destroy_images(&mut self) {
        let device = &self.handles.device;
        for view in self.views.drain(..) {
            // SAFETY: the device is idle (callers wait) and nothing else holds the view.
            unsafe { device.destroy_image_view(view, None) };
        }
        for semaphore in self.render_finished.drain(..) {
            // SAFETY: as above.
            unsafe { device.destroy_semaphore(semaphore, None) };
        }
        self.images.clear();
    }

    /// Destroys the swapchain and the surface.
    ///
    /// # Safety
    /// The device must be idle; no image of this swapchain may be used afterwards.
    pub unsafe fn destroy(&mut self) {
        self.destroy_images();
        if self.swapchain != vk::SwapchainKHR::null() {
            // SAFETY: per the function's contract.
            unsafe { self.loader.destroy_swapchain(self.swapchain, None) };
            self.swapchain = vk::SwapchainKHR::null();
        }
        if self.surface != vk::SurfaceKHR::null() {
            // SAFETY: the swapchain using it is gone.
            unsafe { self.surface_loader.destroy_surface(self.surface, None) };
            self.surface = vk::SurfaceKHR::null();
        }
    }
}

/// The colour subresource of a plain 2-D image.
pub fn colour_range() -> vk::ImageSubresourceRange {
    vk::ImageSubresourceRange {
        aspect_mask: vk::ImageAspectFlags::COLOR,
        base_mip_level: 0,
        level_count: 1,
        base_array_layer: 0,
        layer_count: 1,
    }
}

/// 8-bit BGRA or RGBA, sRGB preferred: the renderer and the menus write linear colour and the
/// image encodes it, as in the renderer's own (sRGB) eye images.
fn choose_format(formats: &[vk::SurfaceFormatKHR]) -> Option<vk::SurfaceFormatKHR> {
    let preferred = [
        vk::Format::B8G8R8A8_SRGB,
        vk::Format::R8G8B8A8_SRGB,
        vk::Format::B8G8R8A8_UNORM,
        vk::Format::R8G8B8A8_UNORM,
    ];
    preferred.iter().find_map(|&format| {
        formats
            .iter()
            .copied()
            .find(|f| f.format == format && f.color_space == vk::ColorSpaceKHR::SRGB_NONLINEAR)
    })
}

fn choose_alpha(supported: vk::CompositeAlphaFlagsKHR) -> vk::CompositeAlphaFlagsKHR {
    [
        vk::CompositeAlphaFlagsKHR::OPAQUE,
        vk::CompositeAlphaFlagsKHR::INHERIT,
        vk::CompositeAlphaFlagsKHR::PRE_MULTIPLIED,
        vk::CompositeAlphaFlagsKHR::POST_MULTIPLIED,
    ]
    .into_iter()
    .find(|&flag| supported.contains(flag))
    .unwrap_or(vk::CompositeAlphaFlagsKHR::OPAQUE)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn srgb_bgra_is_preferred_and_odd_formats_refused() {
        let srgb = vk::ColorSpaceKHR::SRGB_NONLINEAR;
        let offered = [
            vk::SurfaceFormatKHR {
                format: vk::Format::B8G8R8A8_SRGB,
                color_space: srgb,
            },
            vk::SurfaceFormatKHR {
                format: vk::Format::B8G8R8A8_UNORM,
                color_space: srgb,
            },
        ];
        assert_eq!(
            choose_format(&offered).map(|f| f.format),
            Some(vk::Format::B8G8R8A8_SRGB)
        );
        let odd = [vk::SurfaceFormatKHR {
            format: vk::Format::R16G16B16A16_SFLOAT,
            color_space: srgb,
        }];
        assert_eq!(choose_format(&odd), None);
    }

    #[test]
    fn present_modes_round_trip_by_name() {
        for mode in [
            PresentMode::Fifo,
            PresentMode::Mailbox,
            PresentMode::Immediate,
        ] {
            assert_eq!(PresentMode::parse(mode.name()), Some(mode));
        }
        assert_eq!(PresentMode::parse("vsync"), None);
    }
}
