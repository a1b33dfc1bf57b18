# Sourced by tools/test.sh and tools/run.sh: installs the system packages the program and its
# tests need (once), and points the Vulkan loader at a software driver when no GPU driver is set.
packages=(mesa-vulkan-drivers vulkan-validationlayers libvulkan1 xvfb xauth xdotool libudev-dev pkg-config chromium)
missing=()
for p in "${packages[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
    echo "installing: ${missing[*]}" >&2
    sudo_cmd=""; [ "$(id -u)" -eq 0 ] || sudo_cmd="sudo"
    $sudo_cmd apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -qq "${missing[@]}" >/dev/null
fi
# Without a GPU (no DRM render node), use lavapipe, Mesa's software Vulkan.
lavapipe=/usr/share/vulkan/icd.d/lvp_icd.x86_64.json
if [ -z "${VK_DRIVER_FILES:-}" ] && [ -f "$lavapipe" ] && ! compgen -G "/dev/dri/renderD*" >/dev/null; then
    export VK_DRIVER_FILES=$lavapipe
fi
export MANNEQUIN_VALIDATION=${MANNEQUIN_VALIDATION:-1}
