// Solid, lit primitives (unit cubes and unit spheres), instanced; and skinned meshes.
// Positions arrive in world space through a per-instance model matrix; the push constants carry
// one view-projection matrix per eye, already in Vulkan clip space (see build.rs on the Y flip).

struct Views {
    first: mat4x4<f32>,
    second: mat4x4<f32>,
}

var<immediate> views: Views;

struct VertexIn {
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
    // Per instance: model matrix columns.
    @location(2) model0: vec4<f32>,
    @location(3) model1: vec4<f32>,
    @location(4) model2: vec4<f32>,
    @location(5) model3: vec4<f32>,
    // Per instance: normal matrix columns (xyz); normal0.w is the checker cell size (0 = plain).
    @location(6) normal0: vec4<f32>,
    @location(7) normal1: vec4<f32>,
    @location(8) normal2: vec4<f32>,
    @location(9) color: vec4<f32>,
}

struct VertexOut {
    @builtin(position) clip: vec4<f32>,
    // The lit colour, already sRGB-encoded, and its darker checker square. With one
    // directional light and no highlights, lighting depends on the normal alone: per vertex it
    // is exact on the flat faces of boxes and the floor and smooth enough on the spheres. The
    // fragment stage is left almost nothing to do, which is what counts on a software
    // rasterizer; the colour attachment is a UNORM view of an sRGB image (see target.rs).
    @location(0) color: vec3<f32>,
    @location(1) dark: vec3<f32>,
    @location(2) floor_position: vec2<f32>,
    @location(3) @interpolate(flat) checker: f32,
}

// Light arriving from above, in front and from the viewer's left; colours are linear.
const KEY_DIRECTION: vec3<f32> = vec3<f32>(-0.45, 0.8, 0.55);
const KEY_COLOR: vec3<f32> = vec3<f32>(0.85, 0.82, 0.78);
const SKY_COLOR: vec3<f32> = vec3<f32>(0.32, 0.35, 0.42);
const GROUND_COLOR: vec3<f32> = vec3<f32>(0.12, 0.11, 0.10);
// Brightness of the floor's dark checker squares.
const CHECKER_DARK: f32 = 0.7;

fn lit(albedo: vec3<f32>, normal: vec3<f32>) -> vec3<f32> {
    let n = normalize(normal);
    let key = max(dot(n, normalize(KEY_DIRECTION)), 0.0) * KEY_COLOR;
    let ambient = mix(GROUND_COLOR, SKY_COLOR, n.y * 0.5 + 0.5);
    return albedo * (key + ambient);
}

// The sRGB transfer function (IEC 61966-2-1), with the power 1/2.4 fitted by square roots
// (Ian Taylor's fit, within 0.25/255 of the exact curve).
fn encode_srgb(linear: vec3<f32>) -> vec3<f32> {
    let c = clamp(linear, vec3<f32>(0.0), vec3<f32>(1.0));
    let s1 = sqrt(c);
    let s2 = sqrt(s1);
    let s3 = sqrt(s2);
    let curve = 0.662002687 * s1 + 0.684122060 * s2 - 0.323583601 * s3 - 0.0225411470 * c;
    return select(curve, c * 12.92, c <= vec3<f32>(0.0031308));
}

fn transform(in: VertexIn, view_proj: mat4x4<f32>) -> VertexOut {
    let model = mat4x4<f32>(in.model0, in.model1, in.model2, in.model3);
    let normal_matrix = mat3x3<f32>(in.normal0.xyz, in.normal1.xyz, in.normal2.xyz);
    let world = model * vec4<f32>(in.position, 1.0);
    let color = lit(in.color.rgb, normal_matrix * in.normal);
    var out: VertexOut;
    out.clip = view_proj * world;
    out.color = encode_srgb(color);
    out.dark = encode_srgb(color * CHECKER_DARK);
    out.floor_position = world.xz;
    out.checker = in.normal0.w;
    return out;
}

// Both eyes in one pass (VK_KHR_multiview): the view index picks the eye.
@vertex
fn vs_multiview(in: VertexIn, @builtin(view_index) view: u32) -> VertexOut {
    // Immediate data cannot hold arrays, hence the two named matrices.
    if view == 0u {
        return transform(in, views.first);
    }
    return transform(in, views.second);
}

// One eye per pass: the caller puts that eye's matrix first.
@vertex
fn vs_single(in: VertexIn) -> VertexOut {
    return transform(in, views.first);
}

// Skinned meshes: each vertex follows up to four joints by dual-quaternion skinning (the
// formula of crates/skin/src/skinning.rs, its CPU reference). One draw's joints: real and dual
// parts of each joint's unit dual quaternion, and its colour.
const MAX_JOINTS: u32 = 64u;

struct Joints {
    real: array<vec4<f32>, MAX_JOINTS>,
    dual: array<vec4<f32>, MAX_JOINTS>,
    color: array<vec4<f32>, MAX_JOINTS>,
}

@group(0) @binding(0) var<uniform> joints: Joints;

struct SkinnedIn {
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) joint: vec4<u32>,
    @location(3) weight: vec4<f32>,
}

// The blend so far: dual quaternion (real, dual) and colour.
struct Blend {
    real: vec4<f32>,
    dual: vec4<f32>,
    color: vec3<f32>,
}

// Adds one joint, its quaternion turned into the first joint's hemisphere.
fn add_joint(blend: Blend, pivot: vec4<f32>, joint: u32, weight: f32) -> Blend {
    let real = joints.real[joint];
    let w = select(weight, -weight, dot(real, pivot) < 0.0);
    return Blend(
        blend.real + real * w,
        blend.dual + joints.dual[joint] * w,
        blend.color + joints.color[joint].rgb * weight,
    );
}

// v rotated by the unit quaternion q.
fn rotate(q: vec4<f32>, v: vec3<f32>) -> vec3<f32> {
    let t = 2.0 * cross(q.xyz, v);
    return v + q.w * t + cross(q.xyz, t);
}

// What a skinned vertex hands on: its position and lit colour only (no checker), so a software
// rasterizer sets up and interpolates one attribute a triangle rather than four.
struct SkinnedOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) color: vec3<f32>,
}

fn skin(in: SkinnedIn, view_proj: mat4x4<f32>) -> SkinnedOut {
    let pivot = joints.real[in.joint.x];
    var blend = Blend(vec4<f32>(0.0), vec4<f32>(0.0), vec3<f32>(0.0));
    blend = add_joint(blend, pivot, in.joint.x, in.weight.x);
    blend = add_joint(blend, pivot, in.joint.y, in.weight.y);
    blend = add_joint(blend, pivot, in.joint.z, in.weight.z);
    blend = add_joint(blend, pivot, in.joint.w, in.weight.w);
    let norm = length(blend.real);
    let real = blend.real / norm;
    let dual = blend.dual / norm;
    let translation = 2.0 * (real.w * dual.xyz - dual.w * real.xyz + cross(real.xyz, dual.xyz));
    let world = vec4<f32>(rotate(real, in.position) + translation, 1.0);
    let color = lit(blend.color, rotate(real, in.normal));
    return SkinnedOut(view_proj * world, encode_srgb(color));
}

@vertex
fn vs_skinned_multiview(in: SkinnedIn, @builtin(view_index) view: u32) -> SkinnedOut {
    if view == 0u {
        return skin(in, views.first);
    }
    return skin(in, views.second);
}

@vertex
fn vs_skinned_single(in: SkinnedIn) -> SkinnedOut {
    return skin(in, views.first);
}

@fragment
fn fs_main(in: VertexOut) -> @location(0) vec4<f32> {
    if in.checker > 0.0 {
        let cell = floor(in.floor_position / in.checker);
        if abs(cell.x + cell.y) % 2.0 == 1.0 {
            return vec4<f32>(in.dark, 1.0);
        }
    }
    return vec4<f32>(in.color, 1.0);
}

@fragment
fn fs_skinned(in: SkinnedOut) -> @location(0) vec4<f32> {
    return vec4<f32>(in.color, 1.0);
}
