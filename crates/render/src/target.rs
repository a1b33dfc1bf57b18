//! The offscreen eye image: one layer (mono or a single eye) or two (left, right), with its
//! depth buffer. The renderer draws into it; the compositor and the readback read from it.

use ash::vk;

use crate::context::Context;
use crate::error::{RenderError, Result};
use crate::memory::{Image, ImageView};

/// The colour image is sRGB, but the renderer writes it through a UNORM view with colours it
/// has encoded itself: on a software rasterizer that is several times cheaper than encoding on
/// store. Readers see an ordinary sRGB image (sampling decodes, copies carry the bytes).
pub struct EyeTarget {
    pub(crate) color: Image,
    pub(crate) depth: Image,
    /// All layers as one 2D-array sRGB view, for sampling.
    pub(crate) color_view: ImageView,
    /// All layers as one 2D-array UNORM view (multiview rendering).
    pub(crate) attachment_view: ImageView,
    pub(crate) depth_view: ImageView,
    /// One UNORM view per layer (two-pass rendering).
    pub(crate) attachment_layer_views: Vec<ImageView>,
    pub(crate) depth_layer_views: Vec<ImageView>,
}

/// The UNORM twin an 8-bit sRGB colour format is written through.
pub(crate) fn attachment_format(format: vk::Format) -> Result<vk::Format> {
    match format {
        vk::Format::R8G8B8A8_SRGB => Ok(vk::Format::R8G8B8A8_UNORM),
        vk::Format::B8G8R8A8_SRGB => Ok(vk::Format::B8G8R8A8_UNORM),
        other => Err(RenderError::UnsupportedFormat(other)),
    }
}

/// Checks an image size against the device's limit.
pub(crate) fn check_size(ctx: &Context, width: u32, height: u32) -> Result<vk::Extent2D> {
    let max = ctx.device_info().max_image_dimension;
    let reason = if width == 0 || height == 0 {
        Some("width and height must be at least 1".to_string())
    } else if width > max || height > max {
        Some(format!("the device allows at most {max} pixels a side"))
    } else {
        None
    };
    match reason {
        Some(reason) => Err(RenderError::BadSize {
            width,
            height,
            reason,
        }),
        None => Ok(vk::Extent2D { width, height }),
    }
}

impl EyeTarget {
    /// An eye image of `layers` (1 or 2) layers of `width`×`height` in `color_format`
    /// (`R8G8B8A8_SRGB` or `B8G8R8A8_SRGB`).
    pub fn new(
        ctx: &Context,
        width: u32,
        height: u32,
        layers: u32,
        color_format: vk::Format,
    ) -> Result<EyeTarget> {
        let extent = check_size(ctx, width, height)?;
        let layers = layers.clamp(1, 2);
        let attachment = attachment_format(color_format)?;
        let color = Image::new(
            ctx,
            "eye colour",
            color_format,
            extent,
            layers,
            vk::ImageUsageFlags::COLOR_ATTACHMENT
                | vk::ImageUsageFlags::SAMPLED
                | vk::ImageUsageFlags::TRANSFER_SRC,
            vk::ImageCreateFlags::MUTABLE_FORMAT,
        )?;
        let depth = Image::new(
            ctx,
            "eye depth",
            ctx.device_info().depth_format,
            extent,
            layers,
            vk::ImageUsageFlags::DEPTH_STENCIL_ATTACHMENT,
            vk::ImageCreateFlags::empty(),
        )?;
        let color_view = color.view(0, layers)?;
        let attachment_view = color.view_as(attachment, 0, layers)?;
        let depth_view = depth.view(0, layers)?;
        let attachment_layer_views = (0..layers)
            .map(|layer| color.view_as(attachment, layer, 1))
            .collect::<Result<Vec<_>>>()?;
        let depth_layer_views = (0..layers)
            .map(|layer| depth.view(layer, 1))
            .collect::<Result<Vec<_>>>()?;
        Ok(EyeTarget {
            color,
            depth,
            color_view,
            attachment_view,
            depth_view,
            attachment_layer_views,
            depth_layer_views,
        })
    }

    pub fn extent(&self) -> vk::Extent2D {
        self.color.extent
    }

    pub fn layers(&self) -> u32 {
        self.color.layers
    }

    pub fn color_format(&self) -> vk::Format {
        self.color.format
    }

    /// The colour image; after [`crate::Renderer::record`] it is in
    /// `SHADER_READ_ONLY_OPTIMAL`.
    pub fn color_image(&self) -> vk::Image {
        self.color.image
    }

    /// All colour layers as a 2D-array view in the sRGB format (sampling decodes).
    pub fn color_view(&self) -> vk::ImageView {
        self.color_view.view
    }

    pub fn aspect(&self) -> f32 {
        let extent = self.extent();
        extent.width as f32 / extent.height as f32
    }
}
