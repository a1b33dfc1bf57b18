//! `mannequin body` as a new user tries it (issue 13): every input file through the one reader
//! that refuses what is not a regular file of a sane size, profiles the program prints are ones
//! it accepts, and each error said once.

use std::time::{Duration, Instant};

use e2e::{assert_clean_failure, mannequin, stdout_of};

fn check_fails(path: &str) -> String {
    let started = Instant::now();
    let stderr = assert_clean_failure(&mannequin(&["body", "check", path]));
    assert!(
        started.elapsed() < Duration::from_secs(10),
        "{path}: took too long"
    );
    stderr
}

#[test]
fn files_that_are_not_regular_or_sane_are_refused_by_name() {
    let dir = tempfile::tempdir().unwrap();
    let stderr = check_fails("/dev/zero");
    assert!(
        stderr.contains("/dev/zero: is a character device, expected a regular file"),
        "{stderr}"
    );
    let fifo = dir.path().join("pipe");
    assert!(std::process::Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .unwrap()
        .success());
    let stderr = check_fails(fifo.to_str().unwrap());
    assert!(
        stderr.contains("is a named pipe, expected a regular file"),
        "{stderr}"
    );
    let stderr = check_fails(dir.path().to_str().unwrap());
    assert!(
        stderr.contains("is a directory, expected a regular file"),
        "{stderr}"
    );
    let big = dir.path().join("big.toml");
    std::fs::File::create(&big)
        .unwrap()
        .set_len(1 << 30)
        .unwrap();
    let stderr = check_fails(big.to_str().unwrap());
    assert!(
        stderr.contains("big.toml") && stderr.contains("at most 64 MiB"),
        "{stderr}"
    );
    // The same reader serves clips, data tables and scripts.
    for option in ["--clip", "--data", "--body"] {
        let started = Instant::now();
        let stderr = assert_clean_failure(&mannequin(&["animate", option, "/dev/zero"]));
        assert!(
            stderr.contains("is a character device"),
            "{option}: {stderr}"
        );
        assert!(started.elapsed() < Duration::from_secs(10));
    }
}

#[test]
fn an_operating_system_error_is_said_once() {
    let stderr = check_fails("/no/such/profile.toml");
    assert_eq!(
        stderr.matches("No such file or directory").count(),
        1,
        "{stderr}"
    );
    assert!(!stderr.contains("os error"), "{stderr}");
}

#[test]
fn every_profile_printed_is_one_check_accepts_and_bad_names_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let long = "x".repeat(200);
    for name in ["", "   ", long.as_str()] {
        let stderr =
            assert_clean_failure(&mannequin(&["body", "from-stature", "1.8", "--name", name]));
        assert!(
            stderr.contains("name") && stderr.contains("expected"),
            "{name:?}: {stderr}"
        );
    }
    let hundred = "y".repeat(100);
    for args in [
        vec!["body", "default"],
        vec!["body", "from-stature", "1.8", "--name", "Ann \"the\" Lee"],
        vec!["body", "from-stature", "0.5", "--name", hundred.as_str()],
        vec!["body", "from-stature", "2.7"],
    ] {
        let output = mannequin(&args);
        assert!(output.status.success(), "{args:?}");
        let path = dir.path().join("printed.toml");
        std::fs::write(&path, stdout_of(&output)).unwrap();
        let checked = mannequin(&["body", "check", path.to_str().unwrap()]);
        assert!(
            checked.status.success(),
            "{args:?}: {}",
            e2e::stderr_of(&checked)
        );
    }
}

/// docs/viewer.md says what `body default` prints: the measures of the size dialog.
#[test]
fn the_viewer_page_counts_the_measures_body_default_prints() {
    let output = mannequin(&["body", "default"]);
    let text = stdout_of(&output);
    let size = text
        .split("[size]")
        .nth(1)
        .and_then(|rest| rest.split("\n[").next())
        .expect("a [size] table");
    let count = size.lines().filter(|l| l.contains(" = ")).count();
    let page = std::fs::read_to_string(e2e::workspace_root().join("docs/viewer.md")).unwrap();
    assert!(
        page.contains(&format!(
            "`mannequin body default` prints the {count} of the dialog"
        )),
        "body default prints {count} measures"
    );
}
