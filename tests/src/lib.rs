//! Shared helpers for the end-to-end tests in `tests/`: they run the built `mannequin` binary
//! as a user would.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::OnceLock;

/// The workspace's root folder.
pub fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// The seed's real inputs (its three walk tables, copied from the thesis).
pub fn legacy_fixture(name: &str) -> PathBuf {
    workspace_root().join("tests/fixtures/legacy").join(name)
}

/// The `mannequin` binary, built once per test process so it is never stale.
pub fn mannequin_bin() -> &'static Path {
    static BIN: OnceLock<PathBuf> = OnceLock::new();
    BIN.get_or_init(|| {
        let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
        let status = Command::new(cargo)
            .args(["build", "--quiet", "-p", "mannequin", "--bin", "mannequin"])
            .current_dir(workspace_root())
            .status()
            .expect("cargo runs");
        assert!(status.success(), "building the mannequin binary failed");
        let target = std::env::var_os("CARGO_TARGET_DIR")
            .map(PathBuf::from)
            .unwrap_or_else(|| workspace_root().join("target"));
        target.join("debug").join("mannequin")
    })
}

/// Runs `mannequin ARGS…` to completion.
pub fn mannequin(args: &[&str]) -> Output {
    Command::new(mannequin_bin())
        .args(args)
        .output()
        .expect("mannequin runs")
}

pub fn stdout_of(output: &Output) -> String {
    String::from_utf8_lossy(&output.stdout).into_owned()
}

pub fn stderr_of(output: &Output) -> String {
    String::from_utf8_lossy(&output.stderr).into_owned()
}

/// Asserts the command failed cleanly: a non-zero exit with a message, and no panic.
pub fn assert_clean_failure(output: &Output) -> String {
    let stderr = stderr_of(output);
    assert!(
        !output.status.success(),
        "expected failure, got success; stderr: {stderr}"
    );
    assert_ne!(
        output.status.code(),
        Some(101),
        "exit code 101 is a panic: {stderr}"
    );
    assert!(!stderr.contains("panicked"), "panic: {stderr}");
    assert!(!stderr.trim().is_empty(), "no error message");
    stderr
}
