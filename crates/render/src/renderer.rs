//! The scene renderer: solid, lit, depth-tested unit shapes drawn instanced, both eyes in one
//! multiview pass when the device can, one pass per eye otherwise.

use ash::vk;
use glam::{Mat3, Mat4};
use gpu_allocator::MemoryLocation;

use crate::context::Context;
use crate::error::{RenderError, Result, VkContext};
use crate::memory::{full_range, transition, Buffer, Transition};
use crate::mesh::{self, Mesh, Vertex};
use crate::pipeline::{create_pipeline, set_viewport, spirv, PipelineDesc, ShaderModule};
use crate::primitive::{Primitive, Scene, Shape};
use crate::skinned::{SkinnedVertex, JOINT_BLOCK, MAX_SKINNED_DRAWS};
use crate::target::{attachment_format, EyeTarget};

/// Per-instance data, as the scene shader's instance attributes expect (128 bytes).
#[repr(C)]
#[derive(Clone, Copy)]
struct InstanceData {
    model: [f32; 16],
    /// Normal matrix columns; `normal[3]` (first column's w) is the checker cell size.
    normal: [f32; 12],
    color: [f32; 4],
}

const INSTANCE_SIZE: usize = std::mem::size_of::<InstanceData>();
/// `vkCmdUpdateBuffer` carries at most 64 KiB, which bounds one pass's instances.
pub const MAX_PRIMITIVES: usize = 65536 / INSTANCE_SIZE;

/// Rings and segments of the sphere mesh.
const SPHERE_DETAIL: (u32, u32) = (10, 16);

/// How to build a [`Renderer`].
#[derive(Clone, Copy, Debug)]
pub struct RendererOptions {
    /// Format of the eye images it draws into ([`EyeTarget::color_format`]): `R8G8B8A8_SRGB`
    /// or `B8G8R8A8_SRGB`.
    pub color_format: vk::Format,
    /// Use multiview when the device has it; `false` forces one pass per eye.
    pub multiview: bool,
}

impl Default for RendererOptions {
    fn default() -> Self {
        RendererOptions {
            color_format: vk::Format::R8G8B8A8_SRGB,
            multiview: true,
        }
    }
}

/// Where one shape's mesh sits in the shared vertex and index buffers.
struct MeshRange {
    first_index: u32,
    index_count: u32,
    vertex_offset: i32,
}

impl MeshRange {
    fn of(mesh: &Mesh, first_index: usize, vertex_offset: usize) -> MeshRange {
        MeshRange {
            first_index: first_index as u32,
            index_count: mesh.indices.len() as u32,
            vertex_offset: vertex_offset as i32,
        }
    }
}

/// One rendering pass: both eyes with multiview, or one eye.
struct Pass<'a> {
    color: vk::ImageView,
    depth: vk::ImageView,
    view_mask: u32,
    pipelines: Pipelines,
    views: &'a [Mat4],
}

/// The pipelines of one kind of pass (one view or multiview): instanced shapes, skinned meshes.
#[derive(Clone, Copy)]
struct Pipelines {
    shapes: vk::Pipeline,
    skinned: vk::Pipeline,
}

/// The pipeline layout every pipeline shares (the views as push constants, the joint blocks'
/// set), and what skinned draws need: the joint blocks' uniform buffer (one block a draw, bound
/// at a dynamic offset) and its descriptor set.
struct SkinnedResources {
    ctx: Context,
    set_layout: vk::DescriptorSetLayout,
    layout: vk::PipelineLayout,
    pool: vk::DescriptorPool,
    set: vk::DescriptorSet,
    joints: Buffer,
}

/// What instances of one draw share: the shape, and whether their transforms mirror
/// (a negative determinant reverses the triangles' winding, so the front face flips).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
struct BatchKey {
    shape: Shape,
    mirrored: bool,
}

impl BatchKey {
    fn of(primitive: &Primitive) -> BatchKey {
        BatchKey {
            shape: primitive.shape,
            mirrored: Mat3::from_mat4(primitive.transform).determinant() < 0.0,
        }
    }

    /// The meshes wind counter-clockwise seen from outside, and the projection keeps the image
    /// upright, so an outside face is counter-clockwise as Vulkan counts it (as displayed);
    /// a mirroring transform makes it clockwise.
    fn front_face(self) -> vk::FrontFace {
        if self.mirrored {
            vk::FrontFace::CLOCKWISE
        } else {
            vk::FrontFace::COUNTER_CLOCKWISE
        }
    }
}

/// A run of instances sharing a key, as one instanced draw.
struct Batch {
    key: BatchKey,
    first: u32,
    count: u32,
}

/// The runs of equal keys in sorted instances.
fn batches(instances: &[(BatchKey, InstanceData)]) -> Vec<Batch> {
    let mut batches: Vec<Batch> = Vec::new();
    for (index, (key, _)) in instances.iter().enumerate() {
        match batches.last_mut() {
            Some(batch) if batch.key == *key => batch.count += 1,
            _ => batches.push(Batch {
                key: *key,
                first: index as u32,
                count: 1,
            }),
        }
    }
    batches
}

/// A host-visible buffer holding `bytes` (small static data; CPU-visible memory is fine).
pub(crate) fn host_buffer(
    ctx: &Context,
    what: &'static str,
    bytes: &[u8],
    usage: vk::BufferUsageFlags,
) -> Result<Buffer> {
    let mut buffer = Buffer::new(
        ctx,
        what,
        bytes.len() as u64,
        usage,
        MemoryLocation::CpuToGpu,
    )?;
    buffer.write(bytes);
    Ok(buffer)
}

pub struct Renderer {
    ctx: Context,
    single_view: Pipelines,
    multiview: Option<Pipelines>,
    skinned: SkinnedResources,
    vertices: Buffer,
    indices: Buffer,
    instances: Buffer,
    cube: MeshRange,
    sphere: MeshRange,
    color_format: vk::Format,
}

impl Renderer {
    pub fn new(ctx: &Context, options: &RendererOptions) -> Result<Renderer> {
        let attachment = attachment_format(options.color_format)?;
        let (cube, sphere) = (mesh::cube(), mesh::sphere(SPHERE_DETAIL.0, SPHERE_DETAIL.1));
        let vertices: Vec<Vertex> = cube
            .vertices
            .iter()
            .chain(&sphere.vertices)
            .copied()
            .collect();
        let indices: Vec<u32> = cube
            .indices
            .iter()
            .chain(&sphere.indices)
            .copied()
            .collect();
        let vertices = host_buffer(
            ctx,
            "mesh vertices",
            as_bytes(&vertices),
            vk::BufferUsageFlags::VERTEX_BUFFER,
        )?;
        let indices = host_buffer(
            ctx,
            "mesh indices",
            as_bytes(&indices),
            vk::BufferUsageFlags::INDEX_BUFFER,
        )?;
        let instances = Buffer::new(
            ctx,
            "instances",
            (MAX_PRIMITIVES * INSTANCE_SIZE) as u64,
            vk::BufferUsageFlags::VERTEX_BUFFER | vk::BufferUsageFlags::TRANSFER_DST,
            MemoryLocation::GpuOnly,
        )?;
        let skinned = SkinnedResources::new(ctx)?;
        let none = Pipelines {
            shapes: vk::Pipeline::null(),
            skinned: vk::Pipeline::null(),
        };
        // Owned from here, so a failure below releases what exists.
        let mut renderer = Renderer {
            ctx: ctx.clone(),
            single_view: none,
            multiview: None,
            skinned,
            vertices,
            indices,
            instances,
            cube: MeshRange::of(&cube, 0, 0),
            sphere: MeshRange::of(&sphere, cube.indices.len(), cube.vertices.len()),
            color_format: options.color_format,
        };
        let fragment = ShaderModule::new(ctx, spirv!("scene", "fs_main"))?;
        let skinned_fragment = ShaderModule::new(ctx, spirv!("scene", "fs_skinned"))?;
        let layout = renderer.skinned.layout;
        let create = |vertex: &ShaderModule<'_>, entry: &std::ffi::CStr, view_mask, skinned| {
            let (bindings, attributes): (&[_], &[_]) = if skinned {
                (&SKINNED_BINDINGS, &SKINNED_ATTRIBUTES)
            } else {
                (&BINDINGS, &ATTRIBUTES)
            };
            let (fragment, fragment_entry) = if skinned {
                (&skinned_fragment, c"fs_skinned")
            } else {
                (&fragment, c"fs_main")
            };
            create_pipeline(
                ctx,
                &PipelineDesc {
                    vertex,
                    vertex_entry: entry,
                    fragment,
                    fragment_entry,
                    layout,
                    vertex_input: vk::PipelineVertexInputStateCreateInfo::default()
                        .vertex_binding_descriptions(bindings)
                        .vertex_attribute_descriptions(attributes),
                    color_format: attachment,
                    depth_format: Some(ctx.device_info().depth_format),
                    view_mask,
                    cull_back_faces: true,
                },
            )
        };
        let single = ShaderModule::new(ctx, spirv!("scene", "vs_single"))?;
        let skinned_single = ShaderModule::new(ctx, spirv!("scene", "vs_skinned_single"))?;
        let single_view = Pipelines {
            shapes: create(&single, c"vs_single", 0, false)?,
            skinned: create(&skinned_single, c"vs_skinned_single", 0, true)?,
        };
        renderer.single_view = single_view;
        if options.multiview && ctx.device_info().multiview {
            let multi = ShaderModule::new(ctx, spirv!("scene", "vs_multiview"))?;
            let skinned_multi = ShaderModule::new(ctx, spirv!("scene", "vs_skinned_multiview"))?;
            let shapes = create(&multi, c"vs_multiview", 0b11, false)?;
            // Kept at once, so a failure creating the second still releases the first.
            renderer.multiview = Some(Pipelines {
                shapes,
                skinned: vk::Pipeline::null(),
            });
            let skinned = create(&skinned_multi, c"vs_skinned_multiview", 0b11, true)?;
            renderer.multiview = Some(Pipelines { shapes, skinned });
        }
        Ok(renderer)
    }

    /// Whether two-layer targets are drawn in one multiview pass.
    pub fn uses_multiview(&self) -> bool {
        self.multiview.is_some()
    }

    pub fn color_format(&self) -> vk::Format {
        self.color_format
    }

    /// Records the drawing of `scene` into `target`, one view matrix per target layer
    /// (left first for a two-layer target). `cmd` must be recording, outside any rendering.
    /// Afterwards the target's colour image is in `SHADER_READ_ONLY_OPTIMAL`, its writes
    /// visible to fragment shaders and transfers.
    ///
    /// The instance data travels inside `cmd` (`vkCmdUpdateBuffer`), so several frames may be
    /// in flight; they are ordered on the queue by the barriers recorded here.
    pub fn record(
        &self,
        cmd: vk::CommandBuffer,
        target: &EyeTarget,
        scene: &Scene,
        views: &[Mat4],
    ) -> Result<()> {
        if target.color_format() != self.color_format {
            return Err(RenderError::FormatMismatch {
                renderer: self.color_format,
                target: target.color_format(),
            });
        }
        if views.len() != target.layers() as usize {
            return Err(RenderError::ViewCountMismatch {
                views: views.len(),
                layers: target.layers(),
            });
        }
        let mut instances: Vec<(BatchKey, InstanceData)> = scene
            .primitives
            .iter()
            .map(|p| (BatchKey::of(p), instance_data(p, 0.0)))
            .collect();
        if let Some(floor) = scene.floor {
            let primitive = floor.primitive();
            instances.push((
                BatchKey::of(&primitive),
                instance_data(&primitive, floor.checker),
            ));
        }
        if instances.len() > MAX_PRIMITIVES {
            return Err(RenderError::TooManyPrimitives {
                count: instances.len(),
                max: MAX_PRIMITIVES,
            });
        }
        if scene.skinned.len() > MAX_SKINNED_DRAWS {
            return Err(RenderError::TooManySkinnedDraws {
                count: scene.skinned.len(),
                max: MAX_SKINNED_DRAWS,
            });
        }
        for draw in &scene.skinned {
            draw.check()?;
        }
        let joint_blocks: Vec<[f32; 4]> = scene
            .skinned
            .iter()
            .flat_map(|draw| draw.joint_block())
            .collect();
        // One instanced draw per batch; the sort is stable, so the floor (last) is drawn after
        // the boxes in front of it and its hidden part fails the depth test early.
        instances.sort_by_key(|(key, _)| *key);
        let batches = batches(&instances);
        let data: Vec<InstanceData> = instances.into_iter().map(|(_, d)| d).collect();
        let device = self.ctx.device();
        let layers = target.layers();
        // SAFETY: `cmd` is recording (the caller's contract); all handles are alive.
        unsafe {
            let instance_reads = (
                vk::PipelineStageFlags2::VERTEX_ATTRIBUTE_INPUT,
                vk::AccessFlags2::VERTEX_ATTRIBUTE_READ,
            );
            if !data.is_empty() {
                update_between_reads(
                    device,
                    cmd,
                    self.instances.buffer,
                    as_bytes(&data),
                    instance_reads,
                );
            }
            let joint_reads = (
                vk::PipelineStageFlags2::VERTEX_SHADER,
                vk::AccessFlags2::UNIFORM_READ,
            );
            if !joint_blocks.is_empty() {
                update_between_reads(
                    device,
                    cmd,
                    self.skinned.joints.buffer,
                    as_bytes(&joint_blocks),
                    joint_reads,
                );
            }
            transition(device, cmd, &begin_transitions(target));
            // Scenes with skinned meshes are drawn one pass an eye: on lavapipe, a multiview pass
            // with them loses the second eye's floor (not understood yet; two passes cost the
            // same there, see docs/BENCHMARKS.md).
            let multiview = self.multiview.filter(|_| scene.skinned.is_empty());
            let passes: Vec<Pass> = match (multiview, layers) {
                (Some(pipelines), 2) => vec![Pass {
                    color: target.attachment_view.view,
                    depth: target.depth_view.view,
                    view_mask: 0b11,
                    pipelines,
                    views,
                }],
                _ => (0..layers as usize)
                    .map(|layer| Pass {
                        color: target.attachment_layer_views[layer].view,
                        depth: target.depth_layer_views[layer].view,
                        view_mask: 0,
                        pipelines: self.single_view,
                        views: &views[layer..=layer],
                    })
                    .collect(),
            };
            for pass in &passes {
                self.draw_pass(cmd, target, scene, pass, &batches);
            }
            transition(device, cmd, &[end_transition(target)]);
        }
        Ok(())
    }

    /// # Safety
    /// `cmd` is recording outside rendering; the pass's views belong to `target`.
    unsafe fn draw_pass(
        &self,
        cmd: vk::CommandBuffer,
        target: &EyeTarget,
        scene: &Scene,
        pass: &Pass<'_>,
        batches: &[Batch],
    ) {
        let device = self.ctx.device();
        let extent = target.extent();
        let (color, depth, view_mask, views) = (pass.color, pass.depth, pass.view_mask, pass.views);
        let color_attachment = [vk::RenderingAttachmentInfo::default()
            .image_view(color)
            .image_layout(vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL)
            .load_op(vk::AttachmentLoadOp::CLEAR)
            .store_op(vk::AttachmentStoreOp::STORE)
            .clear_value(vk::ClearValue {
                color: vk::ClearColorValue {
                    // Written through the UNORM view, so encoded like the shader's colours.
                    float32: encoded_background(scene.background),
                },
            })];
        let depth_attachment = vk::RenderingAttachmentInfo::default()
            .image_view(depth)
            .image_layout(vk::ImageLayout::DEPTH_ATTACHMENT_OPTIMAL)
            .load_op(vk::AttachmentLoadOp::CLEAR)
            .store_op(vk::AttachmentStoreOp::DONT_CARE)
            .clear_value(vk::ClearValue {
                depth_stencil: vk::ClearDepthStencilValue {
                    depth: 1.0,
                    stencil: 0,
                },
            });
        let rendering = vk::RenderingInfo::default()
            .render_area(vk::Rect2D {
                offset: vk::Offset2D { x: 0, y: 0 },
                extent,
            })
            .layer_count(if view_mask == 0 { 1 } else { 0 })
            .view_mask(view_mask)
            .color_attachments(&color_attachment)
            .depth_attachment(&depth_attachment);
        let mut push = [0u8; 128];
        for (slot, matrix) in push.chunks_exact_mut(64).zip(views) {
            slot.copy_from_slice(as_bytes(&matrix.to_cols_array()));
        }
        // SAFETY: per this function's contract.
        unsafe {
            device.cmd_begin_rendering(cmd, &rendering);
            // One layout for every pipeline, so the views are pushed once a pass (lavapipe's
            // multiview loses the second eye's floor when pushed again under another layout).
            set_viewport(device, cmd, extent);
            let layout = self.skinned.layout;
            device.cmd_push_constants(cmd, layout, vk::ShaderStageFlags::VERTEX, 0, &push);
            if !batches.is_empty() {
                device.cmd_bind_pipeline(
                    cmd,
                    vk::PipelineBindPoint::GRAPHICS,
                    pass.pipelines.shapes,
                );
                device.cmd_bind_vertex_buffers(
                    cmd,
                    0,
                    &[self.vertices.buffer, self.instances.buffer],
                    &[0, 0],
                );
                device.cmd_bind_index_buffer(cmd, self.indices.buffer, 0, vk::IndexType::UINT32);
                for batch in batches {
                    let mesh = match batch.key.shape {
                        Shape::Box => &self.cube,
                        Shape::Sphere => &self.sphere,
                    };
                    device.cmd_set_front_face(cmd, batch.key.front_face());
                    device.cmd_draw_indexed(
                        cmd,
                        mesh.index_count,
                        batch.count,
                        mesh.first_index,
                        mesh.vertex_offset,
                        batch.first,
                    );
                }
            }
            if !scene.skinned.is_empty() {
                self.draw_skinned(cmd, scene, pass);
            }
            device.cmd_end_rendering(cmd);
        }
    }
}

impl Renderer {
    /// Draws the scene's skinned meshes, each with its joint block at its dynamic offset.
    ///
    /// # Safety
    /// `cmd` is recording inside the pass's rendering.
    unsafe fn draw_skinned(&self, cmd: vk::CommandBuffer, scene: &Scene, pass: &Pass<'_>) {
        let device = self.ctx.device();
        let layout = self.skinned.layout;
        // SAFETY: per this function's contract; the meshes' buffers live in the scene.
        unsafe {
            device.cmd_bind_pipeline(cmd, vk::PipelineBindPoint::GRAPHICS, pass.pipelines.skinned);
            // Skinning moves vertices rigidly (no mirroring): outside faces stay counter-clockwise.
            device.cmd_set_front_face(cmd, vk::FrontFace::COUNTER_CLOCKWISE);
            for (index, draw) in scene.skinned.iter().enumerate() {
                device.cmd_bind_descriptor_sets(
                    cmd,
                    vk::PipelineBindPoint::GRAPHICS,
                    layout,
                    0,
                    &[self.skinned.set],
                    &[(index * JOINT_BLOCK) as u32],
                );
                device.cmd_bind_vertex_buffers(cmd, 0, &[draw.mesh.vertices.buffer], &[0]);
                device.cmd_bind_index_buffer(
                    cmd,
                    draw.mesh.indices.buffer,
                    0,
                    vk::IndexType::UINT32,
                );
                device.cmd_draw_indexed(cmd, draw.mesh.index_count, 1, 0, 0, 0);
            }
        }
    }
}

impl SkinnedResources {
    fn new(ctx: &Context) -> Result<SkinnedResources> {
        let device = ctx.device();
        let joints = Buffer::new(
            ctx,
            "skinned joints",
            (MAX_SKINNED_DRAWS * JOINT_BLOCK) as u64,
            vk::BufferUsageFlags::UNIFORM_BUFFER | vk::BufferUsageFlags::TRANSFER_DST,
            MemoryLocation::GpuOnly,
        )?;
        let binding = [vk::DescriptorSetLayoutBinding::default()
            .binding(0)
            .descriptor_type(vk::DescriptorType::UNIFORM_BUFFER_DYNAMIC)
            .descriptor_count(1)
            .stage_flags(vk::ShaderStageFlags::VERTEX)];
        let mut this = SkinnedResources {
            ctx: ctx.clone(),
            set_layout: vk::DescriptorSetLayout::null(),
            layout: vk::PipelineLayout::null(),
            pool: vk::DescriptorPool::null(),
            set: vk::DescriptorSet::null(),
            joints,
        };
        // SAFETY: valid create infos; each object is kept at once, so Drop frees what exists.
        unsafe {
            let info = vk::DescriptorSetLayoutCreateInfo::default().bindings(&binding);
            this.set_layout = device
                .create_descriptor_set_layout(&info, None)
                .vk("vkCreateDescriptorSetLayout")?;
            let set_layouts = [this.set_layout];
            let info = vk::PipelineLayoutCreateInfo::default()
                .set_layouts(&set_layouts)
                .push_constant_ranges(&PUSH);
            this.layout = device
                .create_pipeline_layout(&info, None)
                .vk("vkCreatePipelineLayout")?;
            let sizes = [vk::DescriptorPoolSize {
                ty: vk::DescriptorType::UNIFORM_BUFFER_DYNAMIC,
                descriptor_count: 1,
            }];
            let info = vk::DescriptorPoolCreateInfo::default()
                .max_sets(1)
                .pool_sizes(&sizes);
            this.pool = device
                .create_descriptor_pool(&info, None)
                .vk("vkCreateDescriptorPool")?;
            let info = vk::DescriptorSetAllocateInfo::default()
                .descriptor_pool(this.pool)
                .set_layouts(&set_layouts);
            this.set = device
                .allocate_descriptor_sets(&info)
                .vk("vkAllocateDescriptorSets")?[0];
            let buffer_info = [vk::DescriptorBufferInfo {
                buffer: this.joints.buffer,
                offset: 0,
                range: JOINT_BLOCK as u64,
            }];
            let write = [vk::WriteDescriptorSet::default()
                .dst_set(this.set)
                .dst_binding(0)
                .descriptor_type(vk::DescriptorType::UNIFORM_BUFFER_DYNAMIC)
                .buffer_info(&buffer_info)];
            device.update_descriptor_sets(&write, &[]);
        }
        Ok(this)
    }
}

impl Drop for SkinnedResources {
    fn drop(&mut self) {
        let device = self.ctx.device();
        // SAFETY: the owner guarantees the GPU is done with these objects; null handles are
        // ignored by the destroy calls.
        unsafe {
            device.destroy_descriptor_pool(self.pool, None);
            device.destroy_pipeline_layout(self.layout, None);
            device.destroy_descriptor_set_layout(self.set_layout, None);
        }
    }
}

impl Drop for Renderer {
    fn drop(&mut self) {
        let device = self.ctx.device();
        // SAFETY: the owner guarantees the GPU is done with these objects.
        unsafe {
            for pipelines in [Some(self.single_view), self.multiview]
                .into_iter()
                .flatten()
            {
                device.destroy_pipeline(pipelines.shapes, None);
                device.destroy_pipeline(pipelines.skinned, None);
            }
        }
    }
}

/// Both eyes' view-projection matrices, for every vertex shader.
const PUSH: [vk::PushConstantRange; 1] = [vk::PushConstantRange {
    stage_flags: vk::ShaderStageFlags::VERTEX,
    offset: 0,
    size: 128,
}];

const SKINNED_BINDINGS: [vk::VertexInputBindingDescription; 1] =
    [vk::VertexInputBindingDescription {
        binding: 0,
        stride: std::mem::size_of::<SkinnedVertex>() as u32,
        input_rate: vk::VertexInputRate::VERTEX,
    }];

/// Position, normal, four joint indices, four weights.
const SKINNED_ATTRIBUTES: [vk::VertexInputAttributeDescription; 4] = [
    attribute(0, 0, 0, vk::Format::R32G32B32_SFLOAT),
    attribute(1, 0, 12, vk::Format::R32G32B32_SFLOAT),
    attribute(2, 0, 24, vk::Format::R16G16B16A16_UINT),
    attribute(3, 0, 32, vk::Format::R32G32B32A32_SFLOAT),
];

const BINDINGS: [vk::VertexInputBindingDescription; 2] = [
    vk::VertexInputBindingDescription {
        binding: 0,
        stride: std::mem::size_of::<Vertex>() as u32,
        input_rate: vk::VertexInputRate::VERTEX,
    },
    vk::VertexInputBindingDescription {
        binding: 1,
        stride: INSTANCE_SIZE as u32,
        input_rate: vk::VertexInputRate::INSTANCE,
    },
];

const fn attribute(
    location: u32,
    binding: u32,
    offset: u32,
    format: vk::Format,
) -> vk::VertexInputAttributeDescription {
    vk::VertexInputAttributeDescription {
        location,
        binding,
        format,
        offset,
    }
}

/// Vertex position and normal, then eight vec4 instance attributes (model, normal, colour).
const ATTRIBUTES: [vk::VertexInputAttributeDescription; 10] = {
    const V3: vk::Format = vk::Format::R32G32B32_SFLOAT;
    const V4: vk::Format = vk::Format::R32G32B32A32_SFLOAT;
    [
        attribute(0, 0, 0, V3),
        attribute(1, 0, 12, V3),
        attribute(2, 1, 0, V4),
        attribute(3, 1, 16, V4),
        attribute(4, 1, 32, V4),
        attribute(5, 1, 48, V4),
        attribute(6, 1, 64, V4),
        attribute(7, 1, 80, V4),
        attribute(8, 1, 96, V4),
        attribute(9, 1, 112, V4),
    ]
};

fn instance_data(primitive: &Primitive, checker: f32) -> InstanceData {
    let linear = Mat3::from_mat4(primitive.transform);
    // Normals transform by the inverse transpose; a degenerate (flattened) shape keeps its
    // matrix rather than producing NaNs.
    let normal = if linear.determinant().abs() > 1e-12 {
        linear.inverse().transpose()
    } else {
        linear
    };
    let mut columns = [0.0; 12];
    for (i, column) in [normal.x_axis, normal.y_axis, normal.z_axis]
        .iter()
        .enumerate()
    {
        columns[i * 4..i * 4 + 3].copy_from_slice(&column.to_array());
    }
    columns[3] = checker;
    InstanceData {
        model: primitive.transform.to_cols_array(),
        normal: columns,
        color: primitive.color,
    }
}

fn begin_transitions(target: &EyeTarget) -> [Transition; 2] {
    let layers = target.layers();
    [
        Transition {
            image: target.color.image,
            range: full_range(vk::ImageAspectFlags::COLOR, layers),
            // Previous contents are discarded; wait only for earlier readers.
            from: (
                vk::ImageLayout::UNDEFINED,
                vk::PipelineStageFlags2::FRAGMENT_SHADER
                    | vk::PipelineStageFlags2::ALL_TRANSFER
                    | vk::PipelineStageFlags2::COLOR_ATTACHMENT_OUTPUT,
                vk::AccessFlags2::NONE,
            ),
            to: (
                vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL,
                vk::PipelineStageFlags2::COLOR_ATTACHMENT_OUTPUT,
                vk::AccessFlags2::COLOR_ATTACHMENT_WRITE,
            ),
        },
        Transition {
            image: target.depth.image,
            range: full_range(vk::ImageAspectFlags::DEPTH, layers),
            from: (
                vk::ImageLayout::UNDEFINED,
                vk::PipelineStageFlags2::EARLY_FRAGMENT_TESTS
                    | vk::PipelineStageFlags2::LATE_FRAGMENT_TESTS,
                vk::AccessFlags2::DEPTH_STENCIL_ATTACHMENT_WRITE,
            ),
            to: (
                vk::ImageLayout::DEPTH_ATTACHMENT_OPTIMAL,
                vk::PipelineStageFlags2::EARLY_FRAGMENT_TESTS
                    | vk::PipelineStageFlags2::LATE_FRAGMENT_TESTS,
                vk::AccessFlags2::DEPTH_STENCIL_ATTACHMENT_READ
                    | vk::AccessFlags2::DEPTH_STENCIL_ATTACHMENT_WRITE,
            ),
        },
    ]
}

fn end_transition(target: &EyeTarget) -> Transition {
    Transition {
        image: target.color.image,
        range: full_range(vk::ImageAspectFlags::COLOR, target.layers()),
        from: (
            vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL,
            vk::PipelineStageFlags2::COLOR_ATTACHMENT_OUTPUT,
            vk::AccessFlags2::COLOR_ATTACHMENT_WRITE,
        ),
        to: (
            vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL,
            vk::PipelineStageFlags2::FRAGMENT_SHADER | vk::PipelineStageFlags2::ALL_TRANSFER,
            vk::AccessFlags2::SHADER_SAMPLED_READ | vk::AccessFlags2::TRANSFER_READ,
        ),
    }
}

/// # Safety
/// `cmd` is recording.
unsafe fn memory_barrier(
    device: &ash::Device,
    cmd: vk::CommandBuffer,
    src: (vk::PipelineStageFlags2, vk::AccessFlags2),
    dst: (vk::PipelineStageFlags2, vk::AccessFlags2),
) {
    let barrier = [vk::MemoryBarrier2::default()
        .src_stage_mask(src.0)
        .src_access_mask(src.1)
        .dst_stage_mask(dst.0)
        .dst_access_mask(dst.1)];
    let dependency = vk::DependencyInfo::default().memory_barriers(&barrier);
    // SAFETY: per this function's contract.
    unsafe { device.cmd_pipeline_barrier2(cmd, &dependency) };
}

/// Writes `bytes` at the start of `buffer` within the command buffer: earlier frames' `reads`
/// finish before the write lands, and this frame's reads see it.
///
/// # Safety
/// `cmd` is recording outside a render pass; `buffer` is alive, at least `bytes` long and
/// usable as a transfer destination; `bytes` is at most 65,536 long and a multiple of 4.
unsafe fn update_between_reads(
    device: &ash::Device,
    cmd: vk::CommandBuffer,
    buffer: vk::Buffer,
    bytes: &[u8],
    reads: (vk::PipelineStageFlags2, vk::AccessFlags2),
) {
    let write = (
        vk::PipelineStageFlags2::ALL_TRANSFER,
        vk::AccessFlags2::TRANSFER_WRITE,
    );
    // SAFETY: per this function's contract.
    unsafe {
        memory_barrier(device, cmd, reads, write);
        device.cmd_update_buffer(cmd, buffer, 0, bytes);
        memory_barrier(device, cmd, write, reads);
    }
}

/// The sRGB-encoded colour for a linear RGBA clear colour (alpha stays linear).
fn encoded_background([r, g, b, a]: [f32; 4]) -> [f32; 4] {
    [encode_srgb(r), encode_srgb(g), encode_srgb(b), a]
}

/// The sRGB transfer function (IEC 61966-2-1), exact.
fn encode_srgb(linear: f32) -> f32 {
    let c = linear.clamp(0.0, 1.0);
    if c <= 0.0031308 {
        c * 12.92
    } else {
        1.055 * c.powf(1.0 / 2.4) - 0.055
    }
}

/// The bytes of plain-old-data values (f32/u32 arrays and `#[repr(C)]` structs of them).
pub(crate) fn as_bytes<T: Copy>(values: &[T]) -> &[u8] {
    // SAFETY: callers pass padding-free `Copy` data; any byte pattern of it is readable.
    unsafe {
        std::slice::from_raw_parts(values.as_ptr().cast::<u8>(), std::mem::size_of_val(values))
    }
}
