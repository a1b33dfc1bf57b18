//! Compiling WGSL to SPIR-V with naga, one module per entry point; errors as
//! `shaders/<file>:line:column: message` followed by naga's report. Used by build.rs.

use std::path::{Path, PathBuf};

/// Compiles every `*.wgsl` in `shader_dir` into `out_dir`; returns the sources compiled.
pub fn compile_all(shader_dir: &Path, out_dir: &Path) -> Result<Vec<PathBuf>, String> {
    let entries = std::fs::read_dir(shader_dir)
        .map_err(|e| format!("{}: cannot list shaders: {e}", shader_dir.display()))?;
    let mut paths: Vec<PathBuf> = entries
        .filter_map(|entry| entry.ok().map(|entry| entry.path()))
        .filter(|path| path.extension().is_some_and(|ext| ext == "wgsl"))
        .collect();
    paths.sort();
    for path in &paths {
        compile(path, out_dir)?;
    }
    Ok(paths)
}

/// Compiles one WGSL file: `OUT_DIR/<stem>.<entry point>.spv` for each entry point.
pub fn compile(path: &Path, out_dir: &Path) -> Result<(), String> {
    let shown = format!(
        "shaders/{}",
        path.file_name().unwrap_or_default().to_string_lossy()
    );
    let source = std::fs::read_to_string(path).map_err(|e| format!("{shown}: cannot read: {e}"))?;
    let module = naga::front::wgsl::parse_str(&source).map_err(|error| {
        let at = error
            .location(&source)
            .map(|loc| format!("{shown}:{}:{}", loc.line_number, loc.line_position))
            .unwrap_or_else(|| shown.clone());
        format!(
            "{at}: {error}\n{}",
            error.emit_to_string_with_path(&source, &shown)
        )
    })?;
    let capabilities = naga::valid::Capabilities::IMMEDIATES | naga::valid::Capabilities::MULTIVIEW;
    let info = naga::valid::Validator::new(naga::valid::ValidationFlags::all(), capabilities)
        .validate(&module)
        .map_err(|error| {
            let at = error
                .location(&source)
                .map(|loc| format!("{shown}:{}:{}", loc.line_number, loc.line_position))
                .unwrap_or_else(|| shown.clone());
            format!(
                "{at}: {}\n{}",
                error.as_inner(),
                error.emit_to_string_with_path(&source, &shown)
            )
        })?;
    let options = naga::back::spv::Options {
        lang_version: (1, 3),
        flags: naga::back::spv::WriterFlags::LABEL_VARYINGS,
        ..Default::default()
    };
    let stem = path.file_stem().unwrap_or_default().to_string_lossy();
    for entry in &module.entry_points {
        let pipeline = naga::back::spv::PipelineOptions {
            shader_stage: entry.stage,
            entry_point: entry.name.clone(),
        };
        let words = naga::back::spv::write_vec(&module, &info, &options, Some(&pipeline))
            .map_err(|e| format!("{shown}: entry point `{}`: SPIR-V output: {e}", entry.name))?;
        let bytes: Vec<u8> = words.iter().flat_map(|word| word.to_le_bytes()).collect();
        let out = out_dir.join(format!("{stem}.{}.spv", entry.name));
        std::fs::write(&out, bytes).map_err(|e| format!("{}: cannot write: {e}", out.display()))?;
    }
    Ok(())
}
