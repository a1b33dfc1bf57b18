//! The Vulkan context: instance, validation and its error counter, physical device choice,
//! the logical device with one graphics queue, and the gpu-allocator that every allocation uses.

use std::ffi::{c_void, CStr, CString};
use std::mem::ManuallyDrop;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, Mutex, MutexGuard, PoisonError};

use ash::vk;
use gpu_allocator::vulkan::{Allocator, AllocatorCreateDesc};

use crate::error::{RenderError, Result, VkContext};

const VALIDATION_LAYER: &CStr = c"VK_LAYER_KHRONOS_validation";
/// Environment variable that turns validation on (`1`).
pub const VALIDATION_ENV: &str = "MANNEQUIN_VALIDATION";
/// Environment variable that forces a device: its index or part of its name (case-insensitive).
pub const DEVICE_ENV: &str = "MANNEQUIN_DEVICE";

/// How to build a [`Context`].
#[derive(Clone, Debug, Default)]
pub struct ContextOptions {
    /// Turn on the Khronos validation layer and count its errors. Also on when
    /// `MANNEQUIN_VALIDATION=1`.
    pub validation: bool,
    /// Force a device by index or part of its name; `MANNEQUIN_DEVICE` is used when this is `None`.
    pub device: Option<String>,
    /// Instance extensions the caller needs (e.g. the window system's surface extensions).
    pub instance_extensions: Vec<CString>,
    /// Device extensions the caller needs; a device without one of them is not chosen.
    pub device_extensions: Vec<CString>,
    /// Device extensions enabled when the device has them; see [`Context::has_extension`].
    /// `VK_KHR_present_id` and `VK_KHR_present_wait` also get their feature bit turned on.
    pub optional_device_extensions: Vec<CString>,
}

/// What the renderer knows about the chosen device.
#[derive(Clone, Debug)]
pub struct DeviceInfo {
    pub name: String,
    pub kind: vk::PhysicalDeviceType,
    pub api_version: u32,
    /// Multiview (core since Vulkan 1.1) is usable: both eyes can be drawn in one pass.
    pub multiview: bool,
    pub depth_format: vk::Format,
    /// Nanoseconds per timestamp tick.
    pub timestamp_period: f32,
    /// Largest width or height of a 2D image.
    pub max_image_dimension: u32,
}

/// Counts validation errors; the debug messenger's callback gets a pointer to it.
#[derive(Default)]
struct ValidationCounter {
    errors: AtomicU64,
}

struct Debug {
    loader: ash::ext::debug_utils::Instance,
    messenger: vk::DebugUtilsMessengerEXT,
}

pub(crate) struct Core {
    entry: ash::Entry,
    instance: ash::Instance,
    debug: Option<Debug>,
    // Boxed so its address stays fixed for the messenger callback; dropped after the instance.
    counter: Box<ValidationCounter>,
    physical_device: vk::PhysicalDevice,
    info: DeviceInfo,
    pub(crate) device: ash::Device,
    queue: vk::Queue,
    queue_family: u32,
    enabled_extensions: Vec<CString>,
    allocator: ManuallyDrop<Mutex<Allocator>>,
    one_shot_pool: Mutex<vk::CommandPool>,
}

/// The Vulkan context. Cheap to clone; every object made from it keeps it alive, so the device
/// is destroyed only after the last of them.
#[derive(Clone)]
pub struct Context {
    pub(crate) core: Arc<Core>,
}

impl Context {
    pub fn new(options: &ContextOptions) -> Result<Context> {
        let validation = options.validation || env_flag(VALIDATION_ENV);
        let wanted_device = options
            .device
            .clone()
            .or_else(|| std::env::var(DEVICE_ENV).ok().filter(|v| !v.is_empty()));
        // SAFETY: loads the system's Vulkan loader; no Vulkan state exists yet.
        let entry =
            unsafe { ash::Entry::load() }.map_err(|e| RenderError::NoLoader(e.to_string()))?;
        check_loader_version(&entry)?;
        let counter = Box::<ValidationCounter>::default();
        let instance = create_instance(&entry, options, validation, &counter)?;
        let debug = match validation {
            true => match create_messenger(&entry, &instance, &counter) {
                Ok(debug) => Some(debug),
                Err(error) => {
                    // SAFETY: nothing was created from the instance.
                    unsafe { instance.destroy_instance(None) };
                    return Err(error);
                }
            },
            false => None,
        };
        match DeviceParts::new(&instance, options, wanted_device.as_deref()) {
            Ok(parts) => {
                tracing::info!(
                    device = %parts.info.name,
                    multiview = parts.info.multiview,
                    validation,
                    "Vulkan device ready"
                );
                Ok(Context {
                    core: Arc::new(Core {
                        entry,
                        instance,
                        debug,
                        counter,
                        physical_device: parts.physical_device,
                        info: parts.info,
                        device: parts.device,
                        queue: parts.queue,
                        queue_family: parts.queue_family,
                        enabled_extensions: parts.enabled_extensions,
                        allocator: ManuallyDrop::new(Mutex::new(parts.allocator)),
                        one_shot_pool: Mutex::new(parts.one_shot_pool),
                    }),
                })
            }
            Err(error) => {
                // SAFETY: the device parts cleaned up after themselves; only these remain.
                unsafe { destroy_instance(&instance, debug.as_ref()) };
                Err(error)
            }
        }
    }

    pub fn entry(&self) -> &ash::Entry {
        &self.core.entry
    }

    pub fn instance(&self) -> &ash::Instance {
        &self.core.instance
    }

    pub fn physical_device(&self) -> vk::PhysicalDevice {
        self.core.physical_device
    }

    pub fn device(&self) -> &ash::Device {
        &self.core.device
    }

    pub fn device_info(&self) -> &DeviceInfo {
        &self.core.info
    }

    /// The one graphics queue. Submissions from several threads must be serialised by the caller.
    pub fn queue(&self) -> vk::Queue {
        self.core.queue
    }

    pub fn queue_family_index(&self) -> u32 {
        self.core.queue_family
    }

    /// The allocator every buffer and image of the renderer comes from.
    pub fn allocator(&self) -> MutexGuard<'_, Allocator> {
        self.core
            .allocator
            .lock()
            .unwrap_or_else(PoisonError::into_inner)
    }

    /// Whether a device extension (required or optional) was enabled.
    pub fn has_extension(&self, name: &CStr) -> bool {
        self.core
            .enabled_extensions
            .iter()
            .any(|e| e.as_c_str() == name)
    }

    pub fn enabled_extensions(&self) -> &[CString] {
        &self.core.enabled_extensions
    }

    /// Whether the validation layer is watching.
    pub fn validation_enabled(&self) -> bool {
        self.core.debug.is_some()
    }

    /// Validation errors reported so far by this context's debug messenger.
    pub fn validation_errors(&self) -> u64 {
        self.core.counter.errors.load(Ordering::SeqCst)
    }

    /// Records commands into a fresh command buffer, submits it and waits for it to finish.
    pub fn one_shot<T>(&self, record: impl FnOnce(vk::CommandBuffer) -> Result<T>) -> Result<T> {
        let device = &self.core.device;
        let pool = self
            .core
            .one_shot_pool
            .lock()
            .unwrap_or_else(PoisonError::into_inner);
        let allocate = vk::CommandBufferAllocateInfo::default()
            .command_pool(*pool)
            .level(vk::CommandBufferLevel::PRIMARY)
            .command_buffer_count(1);
        // SAFETY: the pool is locked for the whole recording and submission.
        unsafe {
            let cmd = device
                .allocate_command_buffers(&allocate)
                .vk("vkAllocateCommandBuffers")?[0];
            let result = self.record_and_submit(cmd, record);
            device.free_command_buffers(*pool, &[cmd]);
            result
        }
    }

    /// # Safety
    /// `cmd` must be a fresh primary command buffer from a pool the caller holds.
    unsafe fn record_and_submit<T>(
        &self,
        cmd: vk::CommandBuffer,
        record: impl FnOnce(vk::CommandBuffer) -> Result<T>,
    ) -> Result<T> {
        let device = &self.core.device;
        let begin = vk::CommandBufferBeginInfo::default()
            .flags(vk::CommandBufferUsageFlags::ONE_TIME_SUBMIT);
        // SAFETY: per this function's contract.
        unsafe {
            device
                .begin_command_buffer(cmd, &begin)
                .vk("vkBeginCommandBuffer")?;
            let value = record(cmd)?;
            device.end_command_buffer(cmd).vk("vkEndCommandBuffer")?;
            let fence = device
                .create_fence(&vk::FenceCreateInfo::default(), None)
                .vk("vkCreateFence")?;
            let cmds = [cmd];
            let submit = vk::SubmitInfo::default().command_buffers(&cmds);
            let waited = device
                .queue_submit(self.core.queue, &[submit], fence)
                .vk("vkQueueSubmit")
                .and_then(|()| {
                    device
                        .wait_for_fences(&[fence], true, u64::MAX)
                        .vk("vkWaitForFences")
                });
            device.destroy_fence(fence, None);
            waited.map(|()| value)
        }
    }
}

impl Drop for Core {
    fn drop(&mut self) {
        // SAFETY: the last owner is gone; every object made from the device was dropped first
        // (they hold this `Core`), so the device can be idled and destroyed.
        unsafe {
            let _ = self.device.device_wait_idle();
            let pool = *self
                .one_shot_pool
                .get_mut()
                .unwrap_or_else(PoisonError::into_inner);
            self.device.destroy_command_pool(pool, None);
            ManuallyDrop::drop(&mut self.allocator);
            self.device.destroy_device(None);
            destroy_instance(&self.instance, self.debug.as_ref());
        }
    }
}

/// # Safety
/// Nothing made from `instance` other than the messenger may still exist.
unsafe fn destroy_instance(instance: &ash::Instance, debug: Option<&Debug>) {
    // SAFETY: per this function's contract.
    unsafe {
        if let Some(debug) = debug {
            debug
                .loader
                .destroy_debug_utils_messenger(debug.messenger, None);
        }
        instance.destroy_instance(None);
    }
}

fn env_flag(name: &str) -> bool {
    std::env::var(name).is_ok_and(|v| v == "1" || v.eq_ignore_ascii_case("true"))
}

fn check_loader_version(entry: &ash::Entry) -> Result<()> {
    // SAFETY: a plain query on a loaded entry.
    let version = unsafe { entry.try_enumerate_instance_version() }
        .vk("vkEnumerateInstanceVersion")?
        .unwrap_or(vk::API_VERSION_1_0);
    if version < vk::API_VERSION_1_3 {
        return Err(RenderError::LoaderTooOld {
            found: version_string(version),
        });
    }
    Ok(())
}

fn version_string(version: u32) -> String {
    format!(
        "{}.{}.{}",
        vk::api_version_major(version),
        vk::api_version_minor(version),
        vk::api_version_patch(version)
    )
}

fn messenger_info(counter: &ValidationCounter) -> vk::DebugUtilsMessengerCreateInfoEXT<'static> {
    vk::DebugUtilsMessengerCreateInfoEXT::default()
        .message_severity(
            vk::DebugUtilsMessageSeverityFlagsEXT::ERROR
                | vk::DebugUtilsMessageSeverityFlagsEXT::WARNING,
        )
        .message_type(
            vk::DebugUtilsMessageTypeFlagsEXT::GENERAL
                | vk::DebugUtilsMessageTypeFlagsEXT::VALIDATION
                | vk::DebugUtilsMessageTypeFlagsEXT::PERFORMANCE,
        )
        .pfn_user_callback(Some(on_debug_message))
        .user_data(counter as *const ValidationCounter as *mut c_void)
}

unsafe extern "system" fn on_debug_message(
    severity: vk::DebugUtilsMessageSeverityFlagsEXT,
    kind: vk::DebugUtilsMessageTypeFlagsEXT,
    data: *const vk::DebugUtilsMessengerCallbackDataEXT<'_>,
    user_data: *mut c_void,
) -> vk::Bool32 {
    // SAFETY: the layer passes valid callback data; user_data is the boxed counter, which
    // outlives the messenger.
    let (message, counter) = unsafe {
        let message = data
            .as_ref()
            .and_then(|d| d.message_as_c_str())
            .map(|m| m.to_string_lossy().into_owned())
            .unwrap_or_default();
        (message, (user_data as *const ValidationCounter).as_ref())
    };
    if severity.contains(vk::DebugUtilsMessageSeverityFlagsEXT::ERROR) {
        // Only the layer's verdicts count; the loader's own complaints (a stray driver file,
        // say) are logged but are not misuse by this program.
        if kind.contains(vk::DebugUtilsMessageTypeFlagsEXT::VALIDATION) {
            if let Some(counter) = counter {
                counter.errors.fetch_add(1, Ordering::SeqCst);
            }
        }
        tracing::error!(target: "vulkan", ?kind, "{message}");
    } else {
        tracing::warn!(target: "vulkan", ?kind, "{message}");
    }
    vk::FALSE
}

fn create_instance(
    entry: &ash::Entry,
    options: &ContextOptions,
    validation: bool,
    counter: &ValidationCounter,
) -> Result<ash::Instance> {
    // SAFETY: plain queries on a loaded entry.
    let (layers, extensions) = unsafe {
        (
            entry
                .enumerate_instance_layer_properties()
                .vk("vkEnumerateInstanceLayerProperties")?,
            entry
                .enumerate_instance_extension_properties(None)
                .vk("vkEnumerateInstanceExtensionProperties")?,
        )
    };
    let mut wanted: Vec<&CStr> = options
        .instance_extensions
        .iter()
        .map(|e| e.as_c_str())
        .collect();
    let mut layer_names = Vec::new();
    if validation {
        let has_layer = layers
            .iter()
            .any(|l| l.layer_name_as_c_str() == Ok(VALIDATION_LAYER));
        if !has_layer {
            return Err(RenderError::NoValidationLayer);
        }
        layer_names.push(VALIDATION_LAYER.as_ptr());
        wanted.push(ash::ext::debug_utils::NAME);
    }
    for name in &wanted {
        if !extensions
            .iter()
            .any(|e| e.extension_name_as_c_str() == Ok(*name))
        {
            return Err(RenderError::MissingInstanceExtension(
                name.to_string_lossy().into_owned(),
            ));
        }
    }
    let extension_names: Vec<*const i8> = wanted.iter().map(|e| e.as_ptr()).collect();
    let app = vk::ApplicationInfo::default()
        .application_name(c"mannequin")
        .engine_name(c"mannequin-render")
        .api_version(vk::API_VERSION_1_3);
    let mut debug_info = messenger_info(counter);
    let mut info = vk::InstanceCreateInfo::default()
        .application_info(&app)
        .enabled_layer_names(&layer_names)
        .enabled_extension_names(&extension_names);
    if validation {
        // Also catch messages from instance creation and destruction.
        info = info.push_next(&mut debug_info);
    }
    // SAFETY: valid create info; the names outlive the call.
    unsafe { entry.create_instance(&info, None) }.map_err(|result| match result {
        // The loader's answer when it finds no driver at all.
        vk::Result::ERROR_INCOMPATIBLE_DRIVER => RenderError::NoDevice,
        result => RenderError::Vulkan {
            call: "vkCreateInstance",
            result,
        },
    })
}

fn create_messenger(
    entry: &ash::Entry,
    instance: &ash::Instance,
    counter: &ValidationCounter,
) -> Result<Debug> {
    let loader = ash::ext::debug_utils::Instance::new(entry, instance);
    // SAFETY: the instance was created with VK_EXT_debug_utils.
    let messenger = unsafe { loader.create_debug_utils_messenger(&messenger_info(counter), None) }
        .vk("vkCreateDebugUtilsMessengerEXT")?;
    Ok(Debug { loader, messenger })
}

/// Everything made after the instance; cleans up after itself on failure.
struct DeviceParts {
    physical_device: vk::PhysicalDevice,
    info: DeviceInfo,
    queue_family: u32,
    device: ash::Device,
    queue: vk::Queue,
    enabled_extensions: Vec<CString>,
    allocator: Allocator,
    one_shot_pool: vk::CommandPool,
}

impl DeviceParts {
    fn new(
        instance: &ash::Instance,
        options: &ContextOptions,
        wanted: Option<&str>,
    ) -> Result<DeviceParts> {
        let candidate = choose_device(instance, options, wanted)?;
        let (device, enabled_extensions) = create_device(instance, &candidate, options)?;
        let cleanup = |error: RenderError| {
            // SAFETY: nothing made from the device survives this failure path.
            unsafe { device.destroy_device(None) };
            error
        };
        let allocator = Allocator::new(&AllocatorCreateDesc {
            instance: instance.clone(),
            device: device.clone(),
            physical_device: candidate.physical_device,
            debug_settings: Default::default(),
            buffer_device_address: false,
            allocation_sizes: Default::default(),
        })
        .map_err(|error| {
            cleanup(RenderError::Allocation {
                what: "the allocator",
                error,
            })
        })?;
        let pool_info = vk::CommandPoolCreateInfo::default()
            .flags(vk::CommandPoolCreateFlags::RESET_COMMAND_BUFFER)
            .queue_family_index(candidate.queue_family);
        // SAFETY: valid device and create info.
        let pool = match unsafe { device.create_command_pool(&pool_info, None) } {
            Ok(pool) => pool,
            Err(result) => {
                drop(allocator);
                return Err(cleanup(RenderError::Vulkan {
                    call: "vkCreateCommandPool",
                    result,
                }));
            }
        };
        // SAFETY: the device was created with one queue in this family.
        let queue = unsafe { device.get_device_queue(candidate.queue_family, 0) };
        Ok(DeviceParts {
            physical_device: candidate.physical_device,
            info: candidate.info,
            queue_family: candidate.queue_family,
            device,
            queue,
            enabled_extensions,
            allocator,
            one_shot_pool: pool,
        })
    }
}

struct Candidate {
    physical_device: vk::PhysicalDevice,
    info: DeviceInfo,
    queue_family: u32,
    available_extensions: Vec<CString>,
}

/// Picks the forced device, or else the best suitable one: discrete, integrated, virtual,
/// other, then CPU (lavapipe).
fn choose_device(
    instance: &ash::Instance,
    options: &ContextOptions,
    wanted: Option<&str>,
) -> Result<Candidate> {
    // SAFETY: plain query on a valid instance.
    let devices =
        unsafe { instance.enumerate_physical_devices() }.vk("vkEnumeratePhysicalDevices")?;
    if devices.is_empty() {
        return Err(RenderError::NoDevice);
    }
    let mut report = Vec::new();
    let mut suitable = Vec::new();
    let mut names = Vec::new();
    for (index, &device) in devices.iter().enumerate() {
        // SAFETY: plain query on a device of this instance.
        let properties = unsafe { instance.get_physical_device_properties(device) };
        let name = properties
            .device_name_as_c_str()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_else(|_| format!("device {index}"));
        names.push(format!("{index}: {name}"));
        if wanted.is_some_and(|wanted| !index_or_name_matches(wanted, index, &name)) {
            continue;
        }
        match examine(instance, device, name.clone(), options) {
            Ok(candidate) => suitable.push(candidate),
            Err(reason) => report.push(format!("  {name}: {reason}")),
        }
    }
    if let Some(wanted) = wanted {
        if suitable.is_empty() && report.is_empty() {
            return Err(RenderError::DeviceNotFound {
                wanted: wanted.to_string(),
                available: names.join(", "),
            });
        }
    }
    let rank = |kind: vk::PhysicalDeviceType| match kind {
        vk::PhysicalDeviceType::DISCRETE_GPU => 0,
        vk::PhysicalDeviceType::INTEGRATED_GPU => 1,
        vk::PhysicalDeviceType::VIRTUAL_GPU => 2,
        vk::PhysicalDeviceType::CPU => 4,
        _ => 3,
    };
    suitable.sort_by_key(|c| rank(c.info.kind));
    suitable
        .into_iter()
        .next()
        .ok_or_else(|| RenderError::NoSuitableDevice {
            report: report.join("\n"),
        })
}

/// Whether `wanted` (a user's choice of device, display or monitor) means this one: a whole
/// number selects by index only (so `5` never matches a name that merely contains a 5), anything
/// else by part of the name, ignoring case.
pub fn index_or_name_matches(wanted: &str, index: usize, name: &str) -> bool {
    match wanted.trim().parse::<usize>() {
        Ok(wanted_index) => wanted_index == index,
        Err(_) => name.to_lowercase().contains(&wanted.trim().to_lowercase()),
    }
}

/// Why a device cannot be used, or what it offers.
fn examine(
    instance: &ash::Instance,
    device: vk::PhysicalDevice,
    name: String,
    options: &ContextOptions,
) -> std::result::Result<Candidate, String> {
    // SAFETY: plain queries on a device of this instance.
    let (properties, families, extensions) = unsafe {
        (
            instance.get_physical_device_properties(device),
            instance.get_physical_device_queue_family_properties(device),
            instance
                .enumerate_device_extension_properties(device)
                .map_err(|e| format!("cannot list extensions ({e})"))?,
        )
    };
    if properties.api_version < vk::API_VERSION_1_3 {
        return Err(format!(
            "supports Vulkan {}, mannequin needs 1.3 (update the driver)",
            version_string(properties.api_version)
        ));
    }
    let queue_family = families
        .iter()
        .position(|f| f.queue_flags.contains(vk::QueueFlags::GRAPHICS))
        .ok_or("has no graphics queue")? as u32;
    let available_extensions: Vec<CString> = extensions
        .iter()
        .filter_map(|e| e.extension_name_as_c_str().ok().map(CStr::to_owned))
        .collect();
    if let Some(missing) = options
        .device_extensions
        .iter()
        .find(|e| !available_extensions.contains(e))
    {
        return Err(format!("lacks extension {}", missing.to_string_lossy()));
    }
    let mut features11 = vk::PhysicalDeviceVulkan11Features::default();
    let mut features13 = vk::PhysicalDeviceVulkan13Features::default();
    let mut features = vk::PhysicalDeviceFeatures2::default()
        .push_next(&mut features11)
        .push_next(&mut features13);
    // SAFETY: a Vulkan 1.3 device accepts these feature structures.
    unsafe { instance.get_physical_device_features2(device, &mut features) };
    if features13.dynamic_rendering == vk::FALSE || features13.synchronization2 == vk::FALSE {
        return Err("lacks dynamic rendering or synchronization2 (Vulkan 1.3 features)".into());
    }
    let depth_format = [
        vk::Format::D32_SFLOAT,
        vk::Format::D24_UNORM_S8_UINT,
        vk::Format::D16_UNORM,
    ]
    .into_iter()
    .find(|&format| {
        // SAFETY: plain query.
        let props = unsafe { instance.get_physical_device_format_properties(device, format) };
        props
            .optimal_tiling_features
            .contains(vk::FormatFeatureFlags::DEPTH_STENCIL_ATTACHMENT)
    })
    .ok_or("has no depth attachment format")?;
    Ok(Candidate {
        physical_device: device,
        info: DeviceInfo {
            name,
            kind: properties.device_type,
            api_version: properties.api_version,
            multiview: features11.multiview == vk::TRUE,
            depth_format,
            timestamp_period: properties.limits.timestamp_period,
            max_image_dimension: properties.limits.max_image_dimension2_d,
        },
        queue_family,
        available_extensions,
    })
}

fn create_device(
    instance: &ash::Instance,
    candidate: &Candidate,
    options: &ContextOptions,
) -> Result<(ash::Device, Vec<CString>)> {
    let mut enabled: Vec<CString> = options.device_extensions.clone();
    for optional in &options.optional_device_extensions {
        if candidate.available_extensions.contains(optional) && !enabled.contains(optional) {
            enabled.push(optional.clone());
        }
    }
    let names: Vec<*const i8> = enabled.iter().map(|e| e.as_ptr()).collect();
    let priorities = [1.0];
    let queues = [vk::DeviceQueueCreateInfo::default()
        .queue_family_index(candidate.queue_family)
        .queue_priorities(&priorities)];
    let mut features11 =
        vk::PhysicalDeviceVulkan11Features::default().multiview(candidate.info.multiview);
    let mut features13 = vk::PhysicalDeviceVulkan13Features::default()
        .dynamic_rendering(true)
        .synchronization2(true);
    let mut present_id = vk::PhysicalDevicePresentIdFeaturesKHR::default().present_id(true);
    let mut present_wait = vk::PhysicalDevicePresentWaitFeaturesKHR::default().present_wait(true);
    let mut info = vk::DeviceCreateInfo::default()
        .queue_create_infos(&queues)
        .enabled_extension_names(&names)
        .push_next(&mut features11)
        .push_next(&mut features13);
    if enabled
        .iter()
        .any(|e| e.as_c_str() == ash::khr::present_id::NAME)
    {
        info = info.push_next(&mut present_id);
    }
    if enabled
        .iter()
        .any(|e| e.as_c_str() == ash::khr::present_wait::NAME)
    {
        info = info.push_next(&mut present_wait);
    }
    // SAFETY: valid create info for a device of this instance; names outlive the call.
    let device = unsafe { instance.create_device(candidate.physical_device, &info, None) }
        .vk("vkCreateDevice")?;
    Ok((device, enabled))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_number_selects_by_index_only_and_a_word_by_name() {
        let llvmpipe = "llvmpipe (LLVM 15.0.6, 256 bits)";
        assert!(!index_or_name_matches("5", 0, llvmpipe), "5 is an index");
        assert!(index_or_name_matches("0", 0, llvmpipe));
        assert!(index_or_name_matches(" 1 ", 1, "other"));
        assert!(index_or_name_matches("LLVMpipe", 0, llvmpipe));
        assert!(!index_or_name_matches("radv", 0, llvmpipe));
    }
}
