//! Shader modules from the build script's SPIR-V, and graphics pipeline creation shared by
//! the scene renderer and the compositor.

use ash::vk;

use crate::context::Context;
use crate::error::{RenderError, Result, VkContext};

/// SPIR-V compiled by build.rs from `shaders/<file>.wgsl`, entry point `<entry>`.
macro_rules! spirv {
    ($file:literal, $entry:literal) => {
        include_bytes!(concat!(env!("OUT_DIR"), "/", $file, ".", $entry, ".spv"))
    };
}
pub(crate) use spirv;

pub(crate) struct ShaderModule<'a> {
    ctx: &'a Context,
    pub(crate) module: vk::ShaderModule,
}

impl<'a> ShaderModule<'a> {
    pub(crate) fn new(ctx: &'a Context, bytes: &[u8]) -> Result<ShaderModule<'a>> {
        let words = ash::util::read_spv(&mut std::io::Cursor::new(bytes))
            .map_err(|e| RenderError::BadShader(e.to_string()))?;
        let info = vk::ShaderModuleCreateInfo::default().code(&words);
        // SAFETY: valid SPIR-V from the build script.
        let module =
            unsafe { ctx.device().create_shader_module(&info, None) }.vk("vkCreateShaderModule")?;
        Ok(ShaderModule { ctx, module })
    }
}

impl Drop for ShaderModule<'_> {
    fn drop(&mut self) {
        // SAFETY: modules are only needed while pipelines are created.
        unsafe { self.ctx.device().destroy_shader_module(self.module, None) };
    }
}

/// What differs between the renderer's and the compositor's pipelines.
pub(crate) struct PipelineDesc<'a> {
    pub vertex: &'a ShaderModule<'a>,
    pub vertex_entry: &'a std::ffi::CStr,
    pub fragment: &'a ShaderModule<'a>,
    pub fragment_entry: &'a std::ffi::CStr,
    pub layout: vk::PipelineLayout,
    pub vertex_input: vk::PipelineVertexInputStateCreateInfo<'a>,
    pub color_format: vk::Format,
    /// `None`: no depth attachment.
    pub depth_format: Option<vk::Format>,
    pub view_mask: u32,
    /// Cull back faces, with the front face set per draw (`vkCmdSetFrontFace`).
    pub cull_back_faces: bool,
}

pub(crate) fn create_pipeline(ctx: &Context, desc: &PipelineDesc<'_>) -> Result<vk::Pipeline> {
    let stages = [
        vk::PipelineShaderStageCreateInfo::default()
            .stage(vk::ShaderStageFlags::VERTEX)
            .module(desc.vertex.module)
            .name(desc.vertex_entry),
        vk::PipelineShaderStageCreateInfo::default()
            .stage(vk::ShaderStageFlags::FRAGMENT)
            .module(desc.fragment.module)
            .name(desc.fragment_entry),
    ];
    let assembly = vk::PipelineInputAssemblyStateCreateInfo::default()
        .topology(vk::PrimitiveTopology::TRIANGLE_LIST);
    let viewport = vk::PipelineViewportStateCreateInfo::default()
        .viewport_count(1)
        .scissor_count(1);
    let raster = vk::PipelineRasterizationStateCreateInfo::default()
        .polygon_mode(vk::PolygonMode::FILL)
        .cull_mode(if desc.cull_back_faces {
            vk::CullModeFlags::BACK
        } else {
            vk::CullModeFlags::NONE
        })
        .front_face(vk::FrontFace::COUNTER_CLOCKWISE)
        .line_width(1.0);
    let multisample = vk::PipelineMultisampleStateCreateInfo::default()
        .rasterization_samples(vk::SampleCountFlags::TYPE_1);
    let depth = vk::PipelineDepthStencilStateCreateInfo::default()
        .depth_test_enable(desc.depth_format.is_some())
        .depth_write_enable(desc.depth_format.is_some())
        .depth_compare_op(vk::CompareOp::LESS);
    let attachments = [vk::PipelineColorBlendAttachmentState::default()
        .color_write_mask(vk::ColorComponentFlags::RGBA)];
    let blend = vk::PipelineColorBlendStateCreateInfo::default().attachments(&attachments);
    let mut dynamic_states = vec![vk::DynamicState::VIEWPORT, vk::DynamicState::SCISSOR];
    if desc.cull_back_faces {
        dynamic_states.push(vk::DynamicState::FRONT_FACE);
    }
    let dynamic = vk::PipelineDynamicStateCreateInfo::default().dynamic_states(&dynamic_states);
    let color_formats = [desc.color_format];
    let mut rendering = vk::PipelineRenderingCreateInfo::default()
        .view_mask(desc.view_mask)
        .color_attachment_formats(&color_formats)
        .depth_attachment_format(desc.depth_format.unwrap_or(vk::Format::UNDEFINED));
    let info = vk::GraphicsPipelineCreateInfo::default()
        .stages(&stages)
        .vertex_input_state(&desc.vertex_input)
        .input_assembly_state(&assembly)
        .viewport_state(&viewport)
        .rasterization_state(&raster)
        .multisample_state(&multisample)
        .depth_stencil_state(&depth)
        .color_blend_state(&blend)
        .dynamic_state(&dynamic)
        .layout(desc.layout)
        .push_next(&mut rendering);
    // SAFETY: valid create info; the modules and layout are alive.
    let pipelines = unsafe {
        ctx.device()
            .create_graphics_pipelines(vk::PipelineCache::null(), &[info], None)
    }
    .map_err(|(_, result)| RenderError::Vulkan {
        call: "vkCreateGraphicsPipelines",
        result,
    })?;
    Ok(pipelines[0])
}

/// Sets a viewport and scissor covering `extent`.
pub(crate) fn set_viewport(device: &ash::Device, cmd: vk::CommandBuffer, extent: vk::Extent2D) {
    let viewport = vk::Viewport {
        x: 0.0,
        y: 0.0,
        width: extent.width as f32,
        height: extent.height as f32,
        min_depth: 0.0,
        max_depth: 1.0,
    };
    let scissor = vk::Rect2D {
        offset: vk::Offset2D { x: 0, y: 0 },
        extent,
    };
    // SAFETY: the caller records into `cmd` with a pipeline using dynamic viewport/scissor.
    unsafe {
        device.cmd_set_viewport(cmd, 0, &[viewport]);
        device.cmd_set_scissor(cmd, 0, &[scissor]);
    }
}
