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

/// A small seeded generator (SplitMix64) for the property tests: the same seed gives the same
/// cases, so a failure can be run again.
pub struct Rng(u64);

impl Rng {
    /// Seeded from `MANNEQUIN_PROPERTY_SEED` when set (to explore), else from `default`.
    pub fn seeded(default: u64) -> Rng {
        let seed = std::env::var("MANNEQUIN_PROPERTY_SEED")
            .ok()
            .and_then(|s| s.parse().ok())
            .unwrap_or(default);
        eprintln!("property seed {seed} (set MANNEQUIN_PROPERTY_SEED to change it)");
        Rng(seed)
    }

    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// True with probability `p`.
    pub fn chance(&mut self, p: f64) -> bool {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64 <= p
    }

    pub fn pick<'a, T: ?Sized>(&mut self, items: &[&'a T]) -> &'a T {
        items[(self.next_u64() % items.len() as u64) as usize]
    }
}

/// How one run of the binary ended.
pub struct Run {
    pub args: Vec<String>,
    pub status: Option<std::process::ExitStatus>,
    pub stderr: String,
    pub elapsed: std::time::Duration,
}

/// Runs `command` to its end, or kills it after `limit` (then `status` is `None`). Standard
/// output is thrown away; standard error is kept for the message.
pub fn run_bounded(mut command: Command, limit: std::time::Duration) -> Run {
    use std::io::Read as _;
    let args = std::iter::once(command.get_program())
        .chain(command.get_args())
        .map(|a| a.to_string_lossy().into_owned())
        .collect();
    let started = std::time::Instant::now();
    let mut child = command
        .stdin(std::process::Stdio::null())
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .expect("the binary starts");
    let mut pipe = child.stderr.take().expect("stderr is piped");
    let reader = std::thread::spawn(move || {
        let mut text = Vec::new();
        let _ = pipe.read_to_end(&mut text);
        String::from_utf8_lossy(&text).into_owned()
    });
    let status = loop {
        if let Some(status) = child.try_wait().expect("the child can be waited for") {
            break Some(status);
        }
        if started.elapsed() > limit {
            let _ = child.kill();
            let _ = child.wait();
            break None;
        }
        std::thread::sleep(std::time::Duration::from_millis(10));
    };
    Run {
        args,
        status,
        elapsed: started.elapsed(),
        stderr: reader.join().unwrap_or_default(),
    }
}

impl Run {
    /// The properties every run must have: it ended by itself within the limit, without a
    /// panic or a signal, and a failure says why (`error: …`).
    pub fn assert_well_behaved(&self) {
        use std::os::unix::process::ExitStatusExt as _;
        let Some(status) = self.status else {
            panic!(
                "hung: killed after {:.1} s: {:?}\n{}",
                self.elapsed.as_secs_f64(),
                self.args,
                self.stderr
            );
        };
        assert!(
            status.signal().is_none(),
            "killed by signal {:?}: {:?}\n{}",
            status.signal(),
            self.args,
            self.stderr
        );
        assert_ne!(
            status.code(),
            Some(101),
            "panicked: {:?}\n{}",
            self.args,
            self.stderr
        );
        assert!(
            !self.stderr.contains("panicked"),
            "panicked: {:?}\n{}",
            self.args,
            self.stderr
        );
        if !status.success() {
            assert!(
                self.stderr.contains("error:"),
                "failed without a message: {:?}\n{}",
                self.args,
                self.stderr
            );
            // A cause is said once, not again by the error chain ("X: X").
            for line in self.stderr.lines().filter(|l| l.starts_with("error:")) {
                let parts: Vec<&str> = line.split(": ").collect();
                assert!(
                    parts.windows(2).all(|pair| pair[0] != pair[1]),
                    "a message says the same twice: {line}"
                );
            }
        }
    }

    pub fn succeeded(&self) -> bool {
        self.status.is_some_and(|s| s.success())
    }
}

/// Every path under `dir` (relative), sorted: to see what a command left behind.
pub fn tree(dir: &Path) -> Vec<PathBuf> {
    let mut paths = Vec::new();
    let mut todo = vec![dir.to_path_buf()];
    while let Some(folder) = todo.pop() {
        let Ok(entries) = std::fs::read_dir(&folder) else {
            continue;
        };
        for entry in entries.flatten() {
            let path = entry.path();
            if entry.file_type().is_ok_and(|t| t.is_dir()) {
                todo.push(path.clone());
            }
            paths.push(path.strip_prefix(dir).unwrap_or(&path).to_path_buf());
        }
    }
    paths.sort();
    paths
}
