// Composes the two-layer eye image (layer 0 = left, layer 1 = right) into one colour image:
// one eye, side by side, top and bottom, or a red-cyan anaglyph. A full-screen triangle; texels
// are fetched by integer coordinate (nearest), so a composition of matching size is an exact copy.

struct Composition {
    // 0 = left eye, 1 = right eye, 2 = side by side, 3 = top-bottom, 4 = anaglyph.
    mode: u32,
    // Size of the destination in pixels.
    width: f32,
    height: f32,
}

var<immediate> composition: Composition;

@group(0) @binding(0) var eyes: texture_2d_array<f32>;

@vertex
fn vs_fullscreen(@builtin(vertex_index) index: u32) -> @builtin(position) vec4<f32> {
    let uv = vec2<f32>(f32((index << 1u) & 2u), f32(index & 2u));
    return vec4<f32>(uv * 2.0 - 1.0, 0.0, 1.0);
}

fn fetch(layer: u32, uv: vec2<f32>) -> vec4<f32> {
    let size = vec2<f32>(textureDimensions(eyes));
    let texel = vec2<i32>(clamp(floor(uv * size), vec2<f32>(0.0), size - 1.0));
    return textureLoad(eyes, texel, layer, 0);
}

// Rec. 709 luma of a linear colour: the left eye's red channel in a half-colour anaglyph,
// which avoids the retinal rivalry of strongly red or cyan parts.
fn luma(c: vec3<f32>) -> f32 {
    return dot(c, vec3<f32>(0.2126, 0.7152, 0.0722));
}

@fragment
fn fs_compose(@builtin(position) position: vec4<f32>) -> @location(0) vec4<f32> {
    let uv = position.xy / vec2<f32>(composition.width, composition.height);
    switch composition.mode {
        case 0u, 1u: {
            return fetch(composition.mode, uv);
        }
        case 2u: {
            let right = u32(uv.x >= 0.5);
            return fetch(right, vec2<f32>(fract(uv.x * 2.0), uv.y));
        }
        case 3u: {
            let bottom = u32(uv.y >= 0.5);
            return fetch(bottom, vec2<f32>(uv.x, fract(uv.y * 2.0)));
        }
        default: {
            let left = fetch(0u, uv);
            let right = fetch(1u, uv);
            return vec4<f32>(luma(left.rgb), right.g, right.b, 1.0);
        }
    }
}
