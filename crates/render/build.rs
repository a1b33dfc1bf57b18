//! Compiles every `shaders/*.wgsl` file to SPIR-V with naga, one module per entry point
//! (`OUT_DIR/<file stem>.<entry point>.spv`), so a vertex shader that uses `view_index`
//! (multiview) does not force the MultiView capability on the other entry points.
//!
//! Y flip: naga's `ADJUST_COORDINATE_SPACE` is turned off. The projection matrices built by
//! `stereo.rs` already produce Vulkan clip space (y down, depth 0..1), so the shaders pass
//! positions through untouched and there is exactly one place that decides the convention.
//!
//! A shader error fails the build with `path:line:column: message` followed by naga's report.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

// Shared with tests/shader_build.rs, which checks the error reports.
mod shader_build;

fn main() -> ExitCode {
    let shader_dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../shaders");
    let out_dir = PathBuf::from(std::env::var_os("OUT_DIR").unwrap_or_default());
    println!("cargo::rerun-if-changed={}", shader_dir.display());
    match shader_build::compile_all(&shader_dir, &out_dir) {
        Ok(sources) => {
            for source in sources {
                println!("cargo::rerun-if-changed={}", source.display());
            }
            ExitCode::SUCCESS
        }
        Err(message) => {
            for line in message.lines() {
                println!("cargo::error={line}");
            }
            ExitCode::FAILURE
        }
    }
}
