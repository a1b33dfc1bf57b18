//! The raw-Vulkan renderer (ash + gpu-allocator): solid, lit, depth-tested unit boxes and
//! spheres and skinned meshes with a floor, in mono or in stereo with the seed's parallel-axis asymmetric-frustum
//! projection. It draws a list of [`Primitive`]s and knows nothing about bodies.
//!
//! # API
//!
//! - [`Context::new`]`(&`[`ContextOptions`]`)`: instance, device, one graphics queue and the
//!   gpu-allocator [`Context::allocator`]. Options: `validation` (also `MANNEQUIN_VALIDATION=1`),
//!   a forced `device` (also `MANNEQUIN_DEVICE`: index or part of the name), extra
//!   `instance_extensions` (e.g. `ash_window::enumerate_required_extensions`), required
//!   `device_extensions` and `optional_device_extensions` (query with
//!   [`Context::has_extension`]; `VK_KHR_present_id`/`present_wait` get their features on).
//!   Accessors: `entry`, `instance`, `physical_device`, `device`, `queue`,
//!   `queue_family_index`, `device_info`. [`Context::validation_errors`] counts the debug
//!   messenger's errors (also logged through `tracing`, target `vulkan`).
//! - [`Renderer::new`]`(&ctx, &`[`RendererOptions`]`)` and [`Renderer::record`]`(cmd, &eyes,
//!   &scene, &views)`: records into the caller's command buffer the drawing of a [`Scene`] into
//!   an [`EyeTarget`] (1 layer: mono or one eye; 2 layers: left, right — one multiview pass, or
//!   two passes when the device lacks multiview or `RendererOptions::multiview` is false; eye
//!   images are `R8G8B8A8_SRGB` or `B8G8R8A8_SRGB`, written through a UNORM view). One
//!   view matrix per layer, from [`StereoCamera::view_projection`] /
//!   [`StereoCamera::eye_matrices`]. Leaves the eye image in `SHADER_READ_ONLY_OPTIMAL`.
//! - Skinned meshes: [`SkinnedMesh::new`]`(&ctx, &`[`SkinnedMeshData`]`)` uploads a mesh whose
//!   vertices name up to four joints with weights; a [`Scene`]'s `skinned` list draws it with
//!   per-frame joint motions (unit dual quaternions) and colours ([`SkinnedDraw`]), deformed in
//!   the vertex shader by dual-quaternion skinning.
//! - [`Compositor::new`]`(&ctx, format)`, [`Compositor::source`]`(&eyes)` and
//!   [`Compositor::record`]`(cmd, &source, &`[`Destination`]`, `[`Composition`]`)`: one eye, side
//!   by side, top-bottom or anaglyph into any colour image view (e.g. a swapchain image, with
//!   `old_layout: UNDEFINED, new_layout: PRESENT_SRC_KHR`).
//! - [`OffscreenRenderer`]: the headless path on the same pieces, returning [`RgbaImage`]s for
//!   an [`Output`] (mono, left, right, pair, side by side, top-bottom, anaglyph).
//! - [`StereoCamera`] (pure maths, see `stereo.rs` and docs/stereo.md): eye separation,
//!   zero-parallax plane, the seed's magnitude and balance, turn, [`StereoCamera::zoomed`] that
//!   keeps parallax comfortable, and the [`Screen`] parallax check.
//!
//! Objects hold the context alive; drop them only once the GPU is done with them (e.g. after
//! `device_wait_idle`).

mod compose;
mod context;
mod error;
mod memory;
mod mesh;
mod offscreen;
mod pipeline;
pub mod present;
mod primitive;
mod renderer;
mod skinned;
mod stereo;
pub mod swapchain;
mod target;

pub use ash;
pub use compose::{Composition, CompositionSource, Compositor, Destination};
pub use context::{
    index_or_name_matches, Context, ContextOptions, DeviceInfo, DEVICE_ENV, VALIDATION_ENV,
};
pub use error::{RenderError, Result};
pub use offscreen::{OffscreenOptions, OffscreenRenderer, Output, RgbaImage, OUTPUT_FORMAT};
pub use primitive::{Floor, Primitive, Scene, Shape};
pub use renderer::{Renderer, RendererOptions, MAX_PRIMITIVES};
pub use skinned::{SkinnedDraw, SkinnedMesh, SkinnedMeshData, MAX_JOINTS, MAX_SKINNED_DRAWS};
pub use stereo::{DepthRange, Eye, ParallaxReport, Screen, StereoCamera, View, COMFORT_ANGLE_DEG};
pub use target::EyeTarget;
