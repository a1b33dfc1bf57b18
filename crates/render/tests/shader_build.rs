//! The build script's shader compiler: every shader in shaders/ compiles, one SPIR-V module per
//! entry point, and a broken shader is reported with its file, line and column.

#[path = "../shader_build.rs"]
mod shader_build;

use std::path::Path;

fn shaders_dir() -> &'static Path {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../../shaders"))
}

#[test]
fn every_shader_compiles_to_one_module_per_entry_point() {
    let out = tempfile::tempdir().expect("a temporary folder");
    let sources = shader_build::compile_all(shaders_dir(), out.path()).expect("shaders compile");
    assert!(sources.len() >= 2, "{sources:?}");
    for name in [
        "scene.vs_multiview.spv",
        "scene.vs_single.spv",
        "scene.fs_main.spv",
        "compose.vs_fullscreen.spv",
        "compose.fs_compose.spv",
    ] {
        let bytes = std::fs::read(out.path().join(name)).expect(name);
        // The SPIR-V magic number, little-endian.
        assert_eq!(bytes[..4], [0x03, 0x02, 0x23, 0x07], "{name}");
    }
}

fn compile_text(name: &str, text: &str) -> Result<(), String> {
    let dir = tempfile::tempdir().expect("a temporary folder");
    let path = dir.path().join(name);
    std::fs::write(&path, text).expect("shader written");
    shader_build::compile(&path, dir.path())
}

#[test]
fn a_syntax_error_names_file_line_and_column() {
    let text = "@fragment\nfn main() -> @location(0) vec4<f32> {\n    return vec4<f32>(1.0, 0.0, 0.0 1.0);\n}\n";
    let error = compile_text("broken.wgsl", text).expect_err("the shader is broken");
    assert!(error.starts_with("shaders/broken.wgsl:3:"), "{error}");
}

#[test]
fn a_type_error_names_file_and_line() {
    let text = "@fragment\nfn main() -> @location(0) vec4<f32> {\n    let x: f32 = 1u;\n    return vec4<f32>(x);\n}\n";
    let error = compile_text("typed.wgsl", text).expect_err("the shader is ill-typed");
    assert!(error.starts_with("shaders/typed.wgsl:3:"), "{error}");
}
