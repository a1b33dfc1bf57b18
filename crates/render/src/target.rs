//! The offscreen eye image: one layer (mono or a single eye) or two (left, right), with its
//! depth buffer. The renderer draws into it; the compositor and the readback read from it.

use ash::vk;

use crate::context::Context;
use crate::error::{RenderError, Result};
use crate::memory::{Image, ImageView};

pub struct EyeTarget {
    pub(crate) color: Image,
    pub(crate) depth: Image,
    /// All layers as one 2D-array view (multiview rendering, sampling).
    pub(crate) color_view: ImageView,
    pub(crate) depth_view: ImageView,
    /// One view per layer (two-pass rendering).
    pub(crate) color_layer_views: Vec<ImageView>,
    pub(crate) depth_layer_views: Vec<ImageView>,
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
    /// An eye image of `layers` (1 or 2) layers of `width`×`height` in `color_format`.
    pub fn new(
        ctx: &Context,
        width: u32,
        height: u32,
        layers: u32,
        color_format: vk::Format,
    ) -> Result<EyeTarget> {
        let extent = check_size(ctx, width, height)?;
        let layers = layers.clamp(1, 2);
        let color = Image::new(
            ctx,
            "eye colour",
            color_format,
            extent,
            layers,
            vk::ImageUsageFlags::COLOR_ATTACHMENT
                | vk::ImageUsageFlags::SAMPLED
                | vk::ImageUsageFlags::TRANSFER_SRC,
        )?;
        let depth = Image::new(
            ctx,
            "eye depth",
            ctx.device_info().depth_format,
            extent,
            layers,
            vk::ImageUsageFlags::DEPTH_STENCIL_ATTACHMENT,
        )?;
        let color_view = color.view(0, layers)?;
        let depth_view = depth.view(0, layers)?;
        let color_layer_views = (0..layers)
            .map(|layer| color.view(layer, 1))
            .collect::<Result<Vec<_>>>()?;
        let depth_layer_views = (0..layers)
            .map(|layer| depth.view(layer, 1))
            .collect::<Result<Vec<_>>>()?;
        Ok(EyeTarget {
            color,
            depth,
            color_view,
            depth_view,
            color_layer_views,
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

    /// All colour layers as a 2D-array view.
    pub fn color_view(&self) -> vk::ImageView {
        self.color_view.view
    }

    pub fn aspect(&self) -> f32 {
        let extent = self.extent();
        extent.width as f32 / extent.height as f32
    }
}
