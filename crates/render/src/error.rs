//! Errors of the renderer. Each one that a user can act on names what to install or change.

use ash::vk;

/// Hint printed when no driver or device is found.
const DRIVER_HINT: &str =
    "install a Vulkan driver: for software rendering Debian's `mesa-vulkan-drivers` \
     (lavapipe), selected with VK_DRIVER_FILES=/usr/share/vulkan/icd.d/lvp_icd.x86_64.json";

#[derive(Debug, thiserror::Error)]
pub enum RenderError {
    #[error(
        "no Vulkan loader ({0}); install the Vulkan loader (Debian: `libvulkan1`) and a driver \
         (`mesa-vulkan-drivers` for software rendering)"
    )]
    NoLoader(String),

    #[error("the Vulkan loader offers version {found}; mannequin needs Vulkan 1.3 (update `libvulkan1`)")]
    LoaderTooOld { found: String },

    #[error("no Vulkan device found; {DRIVER_HINT}")]
    NoDevice,

    #[error("no Vulkan device can draw for mannequin:\n{report}\n{DRIVER_HINT}")]
    NoSuitableDevice { report: String },

    #[error(
        "the requested device `{wanted}` (MANNEQUIN_DEVICE or --device) matches none of: {available}"
    )]
    DeviceNotFound { wanted: String, available: String },

    #[error(
        "validation was asked for but VK_LAYER_KHRONOS_validation is not installed; \
         install Debian's `vulkan-validationlayers` or unset MANNEQUIN_VALIDATION"
    )]
    NoValidationLayer,

    #[error("the Vulkan instance lacks extension {0} (needed by the caller)")]
    MissingInstanceExtension(String),

    #[error("device `{device}` lacks extension {extension} (needed by the caller)")]
    MissingDeviceExtension { device: String, extension: String },

    #[error("{call} failed: {result}")]
    Vulkan {
        call: &'static str,
        result: vk::Result,
    },

    #[error("a built-in shader is not valid SPIR-V ({0}); rebuild mannequin")]
    BadShader(String),

    // Said in the message, so not also a `source` (a chain would say it twice).
    #[error("GPU memory allocation for {what} failed: {error}")]
    Allocation {
        what: &'static str,
        error: gpu_allocator::AllocationError,
    },

    #[error("image size {width}x{height} is not possible: {reason}")]
    BadSize {
        width: u32,
        height: u32,
        reason: String,
    },

    #[error("the scene has {count} primitives; the renderer draws at most {max} in one pass")]
    TooManyPrimitives { count: usize, max: usize },

    #[error("{views} view matrices were given for a target with {layers} layer(s)")]
    ViewCountMismatch { views: usize, layers: u32 },

    #[error("the {composition:?} composition needs a two-layer (stereo) eye image, not {layers} layer(s)")]
    CompositionNeedsStereo {
        composition: crate::Composition,
        layers: u32,
    },

    #[error(
        "colour format {0:?} is not supported: eye images are 8-bit sRGB \
         (R8G8B8A8_SRGB or B8G8R8A8_SRGB)"
    )]
    UnsupportedFormat(ash::vk::Format),

    #[error("the renderer draws {renderer:?} but the eye image is {target:?}")]
    FormatMismatch {
        renderer: ash::vk::Format,
        target: ash::vk::Format,
    },

    #[error("the stereo camera is not usable: {0}")]
    BadCamera(String),

    #[error("the skinned mesh is not usable: {0}")]
    BadMesh(String),

    #[error("the scene has {count} skinned meshes; the renderer draws at most {max}")]
    TooManySkinnedDraws { count: usize, max: usize },
}

pub type Result<T, E = RenderError> = std::result::Result<T, E>;

/// Adds the name of the failing Vulkan call to a `vk::Result`.
pub(crate) trait VkContext<T> {
    fn vk(self, call: &'static str) -> Result<T>;
}

impl<T> VkContext<T> for std::result::Result<T, vk::Result> {
    fn vk(self, call: &'static str) -> Result<T> {
        self.map_err(|result| RenderError::Vulkan { call, result })
    }
}
