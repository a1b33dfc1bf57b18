//! The viewer's GPU side: the window's swapchain, the eye images, the composition per stereo
//! mode, the egui overlay, presentation with eye bookkeeping, and screenshots.

use std::ffi::CString;
use std::path::PathBuf;
use std::time::{Duration, Instant};

use anyhow::Context as _;
use ash::vk;
use raw_window_handle::{HasDisplayHandle, HasWindowHandle};
use render::present::{
    transition, Eye, EyeBook, EyeStats, Feedback, FrameSync, RefreshReport, Screenshot,
    DISPLAY_TIMING, PRESENT_ID, PRESENT_WAIT,
};
use render::swapchain::{
    required_instance_extensions, Acquired, PresentMode, Swapchain, SwapchainDevice, SwapchainImage,
};
use render::{
    Composition, CompositionSource, Compositor, Context, ContextOptions, Destination, EyeTarget,
    Renderer, RendererOptions, Scene, StereoCamera, View,
};
use winit::window::Window;

use super::command::StereoMode;
use crate::output::{encode_png, write_file, Existing};

/// The eye images' format: the renderer's default, linear light stored as sRGB.
const EYE_FORMAT: vk::Format = vk::Format::R8G8B8A8_SRGB;

/// What one frame shows.
pub struct FrameRequest<'a> {
    pub scene: &'a Scene,
    pub camera: StereoCamera,
    pub mode: StereoMode,
    pub swap_eyes: bool,
    /// Draw the eye images again (a new stereo pair); otherwise reuse the last pair.
    pub new_pair: bool,
    /// The menus: their new textures are uploaded (and cleared), the shapes drawn.
    pub ui: Option<&'a mut UiFrame>,
    pub screenshot: Option<PathBuf>,
}

/// egui's output for this frame.
pub struct UiFrame {
    pub primitives: Vec<egui::ClippedPrimitive>,
    pub textures: egui::TexturesDelta,
    pub pixels_per_point: f32,
}

/// What a frame did.
pub struct FrameOutcome {
    /// The image's present id (as refresh reports name it) and eye when one was presented;
    /// `None` when the frame was skipped (minimised, or the swapchain was being recreated).
    pub presented: Option<(u64, Eye)>,
    /// Refreshes learnt of during this frame, oldest first.
    pub reports: Vec<RefreshReport>,
    /// A screenshot written during this frame (requested by an earlier one).
    pub screenshot_written: Option<anyhow::Result<PathBuf>>,
    /// The screenshot asked for when the frame was skipped: ask again with the next one.
    pub screenshot_not_taken: Option<PathBuf>,
    /// Time spent blocked on the GPU and the display: presentation feedback, the previous
    /// frame's fence, the present call (on a software driver this is the drawing itself).
    pub waited: Duration,
}

/// The eye images for the current mode and size, and their binding for composition.
struct Eyes {
    target: EyeTarget,
    source: CompositionSource,
    extent: vk::Extent2D,
    layers: u32,
    drawn: bool,
}

pub struct WindowGpu {
    // Field order is drop order after `Drop::drop` waited for the device: users of the context
    // first, the context last.
    egui: egui_ash_renderer::Renderer<egui_ash_renderer::allocator::DefaultAllocator>,
    egui_pool: vk::CommandPool,
    egui_frees: Vec<egui::TextureId>,
    eyes: Option<Eyes>,
    compositor: Compositor,
    renderer: Renderer,
    sync: FrameSync,
    swapchain: Swapchain,
    feedback: Feedback,
    book: EyeBook,
    period: Option<Duration>,
    seen_generation: u64,
    pub recreations: u64,
    pending_screenshot: Option<(Screenshot, PathBuf)>,
    ctx: Context,
}

impl WindowGpu {
    /// The Vulkan context, for uploads (the skin's mesh).
    pub fn context(&self) -> &Context {
        &self.ctx
    }

    pub fn new(window: &Window, present_mode: PresentMode) -> anyhow::Result<WindowGpu> {
        let display = window
            .display_handle()
            .context("the window has no display")?;
        let handle = window.window_handle().context("the window has no handle")?;
        let instance_extensions = required_instance_extensions(display.as_raw())?
            .into_iter()
            .map(CString::from)
            .collect();
        let ctx = Context::new(&ContextOptions {
            instance_extensions,
            device_extensions: vec![CString::from(ash::khr::swapchain::NAME)],
            optional_device_extensions: [PRESENT_ID, PRESENT_WAIT, DISPLAY_TIMING]
                .map(CString::from)
                .to_vec(),
            ..ContextOptions::default()
        })
        .context("starting Vulkan for the viewer window")?;
        let size = window.inner_size();
        let handles = SwapchainDevice {
            entry: ctx.entry().clone(),
            instance: ctx.instance().clone(),
            physical_device: ctx.physical_device(),
            device: ctx.device().clone(),
            queue_family: ctx.queue_family_index(),
        };
        // SAFETY: the window outlives the viewer's GPU state (both live in the app, the GPU
        // state is dropped first).
        let swapchain = unsafe {
            Swapchain::new(
                handles,
                display.as_raw(),
                handle.as_raw(),
                vk::Extent2D {
                    width: size.width.max(1),
                    height: size.height.max(1),
                },
                present_mode,
            )
        }?;
        let feedback = Feedback::new(
            ctx.instance(),
            ctx.device(),
            ctx.has_extension(PRESENT_ID) && ctx.has_extension(PRESENT_WAIT),
            ctx.has_extension(DISPLAY_TIMING),
        );
        let monitor_period = window
            .current_monitor()
            .and_then(|m| m.refresh_rate_millihertz())
            .filter(|&mhz| mhz > 0)
            .map(|mhz| Duration::from_secs_f64(1000.0 / f64::from(mhz)));
        let period = feedback
            .refresh_period(swapchain.handle())
            .or(monitor_period);
        let book = EyeBook::new(feedback.timing_source(), period);
        let sync = FrameSync::new(ctx.device(), ctx.queue_family_index())?;
        let renderer = Renderer::new(
            &ctx,
            &RendererOptions {
                color_format: EYE_FORMAT,
                multiview: true,
            },
        )?;
        let compositor = Compositor::new(&ctx, swapchain.format())?;
        let pool_info = vk::CommandPoolCreateInfo::default()
            .flags(vk::CommandPoolCreateFlags::RESET_COMMAND_BUFFER)
            .queue_family_index(ctx.queue_family_index());
        // SAFETY: valid device; destroyed in Drop.
        let egui_pool = unsafe { ctx.device().create_command_pool(&pool_info, None) }
            .context("creating the menu's command pool")?;
        let egui = egui_ash_renderer::Renderer::with_default_allocator(
            ctx.instance(),
            ctx.physical_device(),
            ctx.device().clone(),
            egui_ash_renderer::RenderMode::DynamicRendering(egui_ash_renderer::DynamicRendering {
                color_attachment_format: swapchain.format(),
                depth_attachment_format: None,
                stencil_attachment_format: None,
            }),
            egui_ash_renderer::Options {
                in_flight_frames: 1,
                enable_depth_test: false,
                enable_depth_write: false,
                srgb_framebuffer: is_srgb(swapchain.format()),
            },
        )
        .context("creating the menu renderer")?;
        let seen_generation = swapchain.generation();
        let offered: Vec<String> = swapchain
            .supported_present_modes()?
            .iter()
            .map(|mode| format!("{mode:?}"))
            .collect();
        tracing::info!(
            offered = offered.join(", "),
            "present modes the window's surface offers"
        );
        tracing::info!(
            device = %ctx.device_info().name,
            present_mode = swapchain.present_mode().name(),
            timing_source = feedback.timing_source().name(),
            refresh_hz = period.map(|p| 1.0 / p.as_secs_f64()),
            images = swapchain.image_count(),
            "viewer window ready"
        );
        if !feedback.timing_source().is_observed() {
            tracing::warn!(
                "the driver gives no presentation feedback (no VK_KHR_present_wait or \
                 VK_GOOGLE_display_timing): the eye on screen is assumed from counting presents, \
                 not observed"
            );
        }
        Ok(WindowGpu {
            egui,
            egui_pool,
            egui_frees: Vec::new(),
            eyes: None,
            compositor,
            renderer,
            sync,
            swapchain,
            feedback,
            book,
            period,
            seen_generation,
            recreations: 0,
            pending_screenshot: None,
            ctx,
        })
    }

    pub fn present_mode(&self) -> PresentMode {
        self.swapchain.present_mode()
    }

    pub fn extent(&self) -> vk::Extent2D {
        self.swapchain.extent()
    }

    pub fn refresh_period(&self) -> Option<Duration> {
        self.period
    }

    pub fn validation_enabled(&self) -> bool {
        self.ctx.validation_enabled()
    }

    pub fn validation_errors(&self) -> u64 {
        self.ctx.validation_errors()
    }

    pub fn eye_stats(&self) -> EyeStats {
        self.book.stats()
    }

    /// The eye the next presented image is for.
    pub fn next_eye(&self) -> Eye {
        self.book.next_eye()
    }

    /// Whether the last pair is still there to reuse (not lost to a resize or mode change).
    pub fn has_pair(&self, mode: StereoMode) -> bool {
        let extent = eye_extent(self.swapchain.extent(), mode);
        self.eyes
            .as_ref()
            .is_some_and(|e| e.drawn && e.extent == extent && e.layers == eye_layers(mode))
    }

    /// Whether the window's surface can present `width` × `height`, and if not, why.
    pub fn check_size(&self, width: u32, height: u32) -> anyhow::Result<()> {
        crate::image_size::check(width, height).map_err(anyhow::Error::msg)?;
        let max = self.swapchain.max_extent()?;
        if width > max.width || height > max.height {
            anyhow::bail!(
                "the window's surface presents at most {}x{} pixels",
                max.width,
                max.height
            );
        }
        Ok(())
    }

    pub fn resize(&mut self, width: u32, height: u32) {
        self.swapchain.resize(vk::Extent2D { width, height });
    }

    /// Draws and presents one frame. See [`FrameRequest`].
    pub fn frame(&mut self, request: FrameRequest<'_>) -> anyhow::Result<FrameOutcome> {
        let mut outcome = FrameOutcome {
            presented: None,
            reports: Vec::new(),
            screenshot_written: None,
            screenshot_not_taken: None,
            waited: Duration::ZERO,
        };
        let wait_started = Instant::now();
        self.feedback.collect(
            self.swapchain.handle(),
            &mut self.book,
            self.period,
            &mut outcome.reports,
        )?;
        let cmd = self.sync.begin()?;
        outcome.waited = wait_started.elapsed();
        // The previous frame is finished: its screenshot can be read, its textures freed.
        if let Some((shot, path)) = self.pending_screenshot.take() {
            outcome.screenshot_written = Some(write_png(&shot, &path).map(|()| path));
        }
        for id in self.egui_frees.drain(..) {
            self.egui.free_texture(id)?;
        }
        let mut request = request;
        if let Some(ui) = request.ui.as_deref_mut() {
            self.apply_textures(&mut ui.textures)?;
        }
        let image = match self.swapchain.acquire(self.sync.image_acquired)? {
            Acquired::Image(image) => image,
            Acquired::NotNow => {
                self.sync.abandon()?;
                self.note_recreation();
                outcome.screenshot_not_taken = request.screenshot;
                return Ok(outcome);
            }
        };
        self.note_recreation();
        let eye = self.book.next_eye();
        self.draw(cmd, &image, eye, &request)?;
        if let Some(ui) = request.ui.as_deref() {
            self.draw_ui(cmd, &image, ui)?;
        }
        transition(
            self.ctx.device(),
            cmd,
            image.image,
            vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL,
            vk::ImageLayout::PRESENT_SRC_KHR,
        );
        if let Some(path) = request.screenshot {
            let shot = Screenshot::record(
                self.ctx.instance(),
                self.ctx.physical_device(),
                self.ctx.device(),
                cmd,
                &image,
                vk::ImageLayout::PRESENT_SRC_KHR,
            )?;
            self.pending_screenshot = Some((shot, path));
        }
        self.sync.submit(self.ctx.queue(), &image)?;
        let label = self.feedback.label(self.book.next_present_id());
        let present_started = Instant::now();
        let queued = self.swapchain.present(self.ctx.queue(), &image, label)?;
        outcome.waited += present_started.elapsed();
        if queued {
            let image = self.book.presented(Instant::now(), &mut outcome.reports);
            outcome.presented = Some((image, eye));
        }
        Ok(outcome)
    }

    /// Waits for the last frame and writes a screenshot still pending.
    pub fn finish(&mut self) -> Option<anyhow::Result<PathBuf>> {
        if let Err(error) = self.sync.wait() {
            return Some(Err(error.into()));
        }
        self.pending_screenshot
            .take()
            .map(|(shot, path)| write_png(&shot, &path).map(|()| path))
    }

    /// After a swapchain rebuild: what was on screen is unknown again.
    fn note_recreation(&mut self) {
        let generation = self.swapchain.generation();
        if generation != self.seen_generation {
            self.seen_generation = generation;
            self.recreations += 1;
            self.feedback.reset(&mut self.book);
            tracing::debug!(
                width = self.swapchain.extent().width,
                height = self.swapchain.extent().height,
                "swapchain recreated"
            );
        }
    }

    /// The eye images (drawn again for a new pair) composed into the swapchain image, left in
    /// `COLOR_ATTACHMENT_OPTIMAL` for the menus.
    fn draw(
        &mut self,
        cmd: vk::CommandBuffer,
        image: &SwapchainImage,
        eye: Eye,
        request: &FrameRequest<'_>,
    ) -> anyhow::Result<()> {
        let extent = eye_extent(image.extent, request.mode);
        let layers = eye_layers(request.mode);
        let stale = self
            .eyes
            .as_ref()
            .is_none_or(|e| e.extent != extent || e.layers != layers);
        if stale {
            // The old eye images may still be read by the previous frame.
            self.sync.wait()?;
            self.eyes = None;
            let target =
                EyeTarget::new(&self.ctx, extent.width, extent.height, layers, EYE_FORMAT)?;
            let source = self.compositor.source(&target)?;
            self.eyes = Some(Eyes {
                target,
                source,
                extent,
                layers,
                drawn: false,
            });
        }
        let Some(eyes) = self.eyes.as_mut() else {
            anyhow::bail!("the eye images are missing");
        };
        if request.new_pair || !eyes.drawn {
            let aspect = extent.width as f32 / extent.height as f32;
            let camera = request.camera;
            let views = if layers == 1 {
                vec![camera.view_projection(View::Mono, aspect)]
            } else {
                let [left, right] = camera.eye_matrices(aspect);
                // Swap eyes: each slot shows the other camera.
                if request.swap_eyes {
                    vec![right, left]
                } else {
                    vec![left, right]
                }
            };
            self.renderer
                .record(cmd, &eyes.target, request.scene, &views)?;
            eyes.drawn = true;
        }
        let composition = match request.mode {
            StereoMode::FrameSequential => match eye {
                Eye::Left => Composition::Left,
                Eye::Right => Composition::Right,
            },
            StereoMode::Anaglyph => Composition::Anaglyph,
            StereoMode::SideBySide => Composition::SideBySide,
            StereoMode::Mono => Composition::Left,
        };
        self.compositor.record(
            cmd,
            &eyes.source,
            &Destination {
                image: image.image,
                view: image.view,
                extent: image.extent,
                old_layout: vk::ImageLayout::UNDEFINED,
                new_layout: vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL,
            },
            composition,
        )?;
        Ok(())
    }

    /// Uploads the menus' new textures (the GPU is idle: the last frame's fence was waited
    /// for) and keeps the ones to free until after this frame.
    fn apply_textures(&mut self, textures: &mut egui::TexturesDelta) -> anyhow::Result<()> {
        for (id, deltas) in &textures.set {
            for delta in deltas {
                self.egui
                    .set_texture(self.ctx.queue(), self.egui_pool, *id, delta)?;
            }
        }
        self.egui_frees.extend(textures.free.iter().copied());
        textures.clear();
        Ok(())
    }

    fn draw_ui(
        &mut self,
        cmd: vk::CommandBuffer,
        image: &SwapchainImage,
        ui: &UiFrame,
    ) -> anyhow::Result<()> {
        let attachment = [vk::RenderingAttachmentInfo::default()
            .image_view(image.view)
            .image_layout(vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL)
            .load_op(vk::AttachmentLoadOp::LOAD)
            .store_op(vk::AttachmentStoreOp::STORE)];
        let rendering = vk::RenderingInfo::default()
            .render_area(vk::Rect2D {
                offset: vk::Offset2D { x: 0, y: 0 },
                extent: image.extent,
            })
            .layer_count(1)
            .color_attachments(&attachment);
        let device = self.ctx.device();
        // SAFETY: recording command buffer; the image is a colour attachment now.
        unsafe { device.cmd_begin_rendering(cmd, &rendering) };
        let drawn = self
            .egui
            .cmd_draw(cmd, image.extent, ui.pixels_per_point, &ui.primitives);
        // SAFETY: as above; rendering must end even when the draw failed.
        unsafe { device.cmd_end_rendering(cmd) };
        drawn.context("drawing the menus")
    }
}

impl Drop for WindowGpu {
    fn drop(&mut self) {
        // SAFETY: waiting for idle makes every object below unused by the GPU.
        unsafe {
            if let Err(error) = self.ctx.device().device_wait_idle() {
                tracing::warn!("vkDeviceWaitIdle at exit: {error}");
            }
            self.pending_screenshot = None;
            self.ctx.device().destroy_command_pool(self.egui_pool, None);
            self.sync.destroy();
            self.swapchain.destroy();
        }
    }
}

/// Side by side gives each eye half the width; everything else the whole window.
fn eye_extent(window: vk::Extent2D, mode: StereoMode) -> vk::Extent2D {
    match mode {
        StereoMode::SideBySide => vk::Extent2D {
            width: (window.width / 2).max(1),
            height: window.height,
        },
        _ => window,
    }
}

fn eye_layers(mode: StereoMode) -> u32 {
    match mode {
        StereoMode::Mono => 1,
        _ => 2,
    }
}

fn is_srgb(format: vk::Format) -> bool {
    matches!(
        format,
        vk::Format::B8G8R8A8_SRGB | vk::Format::R8G8B8A8_SRGB
    )
}

fn write_png(shot: &Screenshot, path: &std::path::Path) -> anyhow::Result<()> {
    let extent = shot.extent();
    let bytes = encode_png(extent.width, extent.height, &shot.rgba()?)?;
    write_file(path, &bytes, Existing::Keep)
}
