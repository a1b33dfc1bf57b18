//! What the driver offers for stereo presentation: feedback extensions, direct display, and
//! the displays it can drive (`mannequin view --probe`). Uses its own short-lived instance, so
//! it works even where the renderer's context would not start.

use std::ffi::{CStr, CString};

use ash::vk;

use crate::swapchain::SwapchainError;

/// Instance extensions that matter for stereo output.
const INSTANCE_EXTENSIONS: [&CStr; 3] = [
    ash::khr::display::NAME,
    ash::ext::display_surface_counter::NAME,
    ash::khr::get_display_properties2::NAME,
];

/// Device extensions that matter for stereo output.
const DEVICE_EXTENSIONS: [&CStr; 6] = [
    ash::khr::present_id::NAME,
    ash::khr::present_wait::NAME,
    ash::google::display_timing::NAME,
    ash::ext::display_control::NAME,
    c"VK_NV_display_stereo",
    ash::khr::swapchain::NAME,
];

/// An extension and whether the driver has it.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Offered {
    pub name: String,
    pub available: bool,
}

/// A display the driver can drive directly (`VK_KHR_display`).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct DisplayInfo {
    pub name: String,
    pub resolution: (u32, u32),
    /// Refresh rates of its modes, millihertz.
    pub refresh_millihertz: Vec<u32>,
}

#[derive(Clone, Debug, PartialEq, Eq)]
pub struct DeviceProbe {
    pub name: String,
    pub extensions: Vec<Offered>,
    pub displays: Vec<DisplayInfo>,
}

#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Probe {
    pub instance_extensions: Vec<Offered>,
    pub devices: Vec<DeviceProbe>,
}

/// Asks the Vulkan loader and every device.
pub fn probe() -> Result<Probe, SwapchainError> {
    let call = |call: &'static str| move |result| SwapchainError::Vulkan { call, result };
    // SAFETY: loading the system's Vulkan loader; the instance below is destroyed before return.
    let entry = unsafe { ash::Entry::load() }
        .map_err(|_| call("loading libvulkan")(vk::Result::ERROR_INITIALIZATION_FAILED))?;
    // SAFETY: valid entry.
    let available = unsafe { entry.enumerate_instance_extension_properties(None) }
        .map_err(call("vkEnumerateInstanceExtensionProperties"))?;
    let instance_extensions = offered(&INSTANCE_EXTENSIONS, &available);
    let enabled: Vec<CString> = instance_extensions
        .iter()
        .filter(|e| e.available)
        .filter_map(|e| CString::new(e.name.clone()).ok())
        .collect();
    let enabled_ptrs: Vec<*const std::ffi::c_char> = enabled.iter().map(|e| e.as_ptr()).collect();
    let app = vk::ApplicationInfo::default()
        .application_name(c"mannequin probe")
        .api_version(vk::API_VERSION_1_1);
    let info = vk::InstanceCreateInfo::default()
        .application_info(&app)
        .enabled_extension_names(&enabled_ptrs);
    // SAFETY: the extension names were reported by the loader.
    let instance =
        unsafe { entry.create_instance(&info, None) }.map_err(call("vkCreateInstance"))?;
    let has_display = instance_extensions
        .iter()
        .any(|e| e.available && e.name == name(ash::khr::display::NAME));
    let result = probe_devices(&entry, &instance, has_display);
    // SAFETY: nothing made from the instance outlives this function.
    unsafe { instance.destroy_instance(None) };
    Ok(Probe {
        instance_extensions,
        devices: result?,
    })
}

fn probe_devices(
    entry: &ash::Entry,
    instance: &ash::Instance,
    has_display: bool,
) -> Result<Vec<DeviceProbe>, SwapchainError> {
    let call = |call: &'static str| move |result| SwapchainError::Vulkan { call, result };
    // SAFETY: valid instance.
    let devices = unsafe { instance.enumerate_physical_devices() }
        .map_err(call("vkEnumeratePhysicalDevices"))?;
    let display_loader = has_display.then(|| ash::khr::display::Instance::new(entry, instance));
    let mut probes = Vec::new();
    for device in devices {
        // SAFETY: valid physical device.
        let properties = unsafe { instance.get_physical_device_properties(device) };
        let name = properties
            .device_name_as_c_str()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        // SAFETY: valid physical device.
        let available = unsafe { instance.enumerate_device_extension_properties(device) }
            .map_err(call("vkEnumerateDeviceExtensionProperties"))?;
        let displays = match &display_loader {
            Some(loader) => list_displays(loader, device),
            None => Vec::new(),
        };
        probes.push(DeviceProbe {
            name,
            extensions: offered(&DEVICE_EXTENSIONS, &available),
            displays,
        });
    }
    Ok(probes)
}

/// Displays and their modes; a driver that fails the query simply has none to offer.
fn list_displays(
    loader: &ash::khr::display::Instance,
    device: vk::PhysicalDevice,
) -> Vec<DisplayInfo> {
    // SAFETY: valid physical device of the loader's instance.
    let Ok(displays) = (unsafe { loader.get_physical_device_display_properties(device) }) else {
        return Vec::new();
    };
    displays
        .iter()
        .map(|display| {
            // SAFETY: the display handle was just returned by the driver.
            let modes = unsafe { loader.get_display_mode_properties(device, display.display) }
                .unwrap_or_default();
            DisplayInfo {
                // SAFETY: the driver gives a NUL-terminated name or null.
                name: if display.display_name.is_null() {
                    String::from("(unnamed)")
                } else {
                    unsafe { CStr::from_ptr(display.display_name) }
                        .to_string_lossy()
                        .into_owned()
                },
                resolution: (
                    display.physical_resolution.width,
                    display.physical_resolution.height,
                ),
                refresh_millihertz: modes.iter().map(|m| m.parameters.refresh_rate).collect(),
            }
        })
        .collect()
}

fn offered(wanted: &[&CStr], available: &[vk::ExtensionProperties]) -> Vec<Offered> {
    wanted
        .iter()
        .map(|&wanted| Offered {
            name: name(wanted),
            available: available
                .iter()
                .any(|e| e.extension_name_as_c_str().is_ok_and(|n| n == wanted)),
        })
        .collect()
}

fn name(extension: &CStr) -> String {
    extension.to_string_lossy().into_owned()
}
