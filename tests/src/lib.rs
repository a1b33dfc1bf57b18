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

/// A file under the shared real fixtures (other people's data, never copied into the project):
/// the folder named by `MANNEQUIN_FIXTURES`, by default `<workspace>/../shared/fixtures`. When
/// the file is not there this says so loudly on stderr and returns `None`, so the test that
/// needs it returns while every other test runs.
pub fn fixture(relative: &str) -> Option<PathBuf> {
    let folder = std::env::var_os("MANNEQUIN_FIXTURES")
        .map(PathBuf::from)
        .unwrap_or_else(|| workspace_root().join("../shared/fixtures"));
    let path = folder.join(relative);
    if path.is_file() {
        Some(path)
    } else {
        eprintln!(
            "FIXTURE MISSING: {} (set MANNEQUIN_FIXTURES)",
            path.display()
        );
        None
    }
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
