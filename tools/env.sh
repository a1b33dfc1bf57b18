# Sourced by tools/test.sh and tools/run.sh: installs the system packages the program and its
# tests need (once), and points the Vulkan loader at a software driver when no GPU driver is set.
packages=(mesa-vulkan-drivers vulkan-validationlayers libvulkan1 xvfb xauth xdotool libudev-dev pkg-config chromium)
missing=()
for p in "${packages[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
# Node.js and npm for the glTF validator (machines with their own Node.js keep it).
command -v node >/dev/null && command -v npm >/dev/null || missing+=(nodejs npm)
sudo_cmd=""; [ "$(id -u)" -eq 0 ] || sudo_cmd="sudo"
if [ ${#missing[@]} -gt 0 ]; then
    echo "installing: ${missing[*]}" >&2
    $sudo_cmd apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -qq "${missing[@]}" >/dev/null
fi
# Without a GPU (no DRM render node), use lavapipe, Mesa's software Vulkan.
lavapipe=/usr/share/vulkan/icd.d/lvp_icd.x86_64.json
if [ -z "${VK_DRIVER_FILES:-}" ] && [ -f "$lavapipe" ] && ! compgen -G "/dev/dri/renderD*" >/dev/null; then
    export VK_DRIVER_FILES=$lavapipe
fi
export MANNEQUIN_VALIDATION=${MANNEQUIN_VALIDATION:-1}
# The Khronos glTF validator (npm package gltf-validator, the version tools/gltf-validator's lock
# pins), installed once into target/gltf-validator for the export tests (tests/tests/export.rs).
gltf_tools="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)/gltf-validator"
gltf_validator="$(dirname "$(dirname "$gltf_tools")")/target/gltf-validator"
if ! cmp -s "$gltf_tools/package-lock.json" "$gltf_validator/package-lock.json" \
    || [ ! -d "$gltf_validator/node_modules/gltf-validator" ]; then
    echo "installing: gltf-validator (npm) into $gltf_validator" >&2
    mkdir -p "$gltf_validator"
    cp "$gltf_tools/package.json" "$gltf_tools/package-lock.json" "$gltf_validator/"
    (cd "$gltf_validator" && npm ci --no-audit --no-fund --loglevel=error) >&2
fi
export MANNEQUIN_GLTF_VALIDATOR="$gltf_validator/node_modules"
