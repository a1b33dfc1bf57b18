//! The people library from the command line: `mannequin body list|show|import|export`,
//! `--person NAME`, `--library DIR` and `MANNEQUIN_LIBRARY`.

use std::path::Path;
use std::process::{Command, Output};

use e2e::{assert_clean_failure, mannequin_bin, stderr_of, stdout_of};

/// `mannequin ARGS…` with the library in `library` (through the environment variable).
fn with_library(library: &Path, args: &[&str]) -> Output {
    Command::new(mannequin_bin())
        .args(args)
        .env("MANNEQUIN_LIBRARY", library)
        .output()
        .expect("mannequin runs")
}

fn ok(output: Output) -> String {
    assert!(output.status.success(), "{}", stderr_of(&output));
    stdout_of(&output)
}

#[test]
fn import_list_show_export_and_play_a_person_by_name() {
    let dir = tempfile::tempdir().unwrap();
    let library = dir.path().join("people");
    let profile = dir.path().join("ines.toml");
    let text = ok(with_library(
        &library,
        &["body", "from-stature", "1.62", "--name", "Inês Sá"],
    ));
    std::fs::write(&profile, &text).unwrap();

    assert!(ok(with_library(&library, &["body", "list"])).is_empty());
    let imported = ok(with_library(
        &library,
        &["body", "import", &profile.to_string_lossy()],
    ));
    assert!(imported.contains("\"Inês Sá\" added"), "{imported}");
    assert!(library.join("inês-sá.toml").is_file(), "{imported}");
    let again = ok(with_library(
        &library,
        &["body", "import", &profile.to_string_lossy()],
    ));
    assert!(again.contains("unchanged"), "{again}");

    let list = ok(with_library(&library, &["body", "list"]));
    assert!(list.starts_with("Inês Sá\t"), "{list}");
    assert_eq!(
        ok(with_library(&library, &["body", "show", "inês sá"])),
        text
    );

    // Another person under the same name is refused without --replace, and kept with it.
    let taller = dir.path().join("taller.toml");
    let text_taller = ok(with_library(
        &library,
        &["body", "from-stature", "1.75", "--name", "Inês Sá"],
    ));
    std::fs::write(&taller, &text_taller).unwrap();
    let stderr = assert_clean_failure(&with_library(
        &library,
        &["body", "import", &taller.to_string_lossy()],
    ));
    assert!(stderr.contains("--replace"), "{stderr}");
    assert_eq!(
        ok(with_library(&library, &["body", "show", "Inês Sá"])),
        text
    );
    ok(with_library(
        &library,
        &["body", "import", "--replace", &taller.to_string_lossy()],
    ));
    assert_eq!(
        ok(with_library(&library, &["body", "show", "Inês Sá"])),
        text_taller
    );

    // Export writes a new file only.
    let exported = dir.path().join("out.toml");
    let exported_arg = exported.to_string_lossy().into_owned();
    ok(with_library(
        &library,
        &["body", "export", "Inês Sá", &exported_arg],
    ));
    assert_eq!(std::fs::read_to_string(&exported).unwrap(), text_taller);
    let stderr = assert_clean_failure(&with_library(
        &library,
        &["body", "export", "Inês Sá", &profile.to_string_lossy()],
    ));
    assert!(stderr.contains("already exists"), "{stderr}");
    assert_eq!(std::fs::read_to_string(&profile).unwrap(), text);

    // --person plays the person; --library overrides the environment.
    let by_name = ok(with_library(
        &library,
        &[
            "animate",
            "--person",
            "Inês Sá",
            "--frames",
            "2",
            "--limits",
            "off",
        ],
    ));
    let by_file = ok(with_library(
        &library,
        &[
            "animate",
            "--body",
            &exported_arg,
            "--frames",
            "2",
            "--limits",
            "off",
        ],
    ));
    assert_eq!(by_name, by_file);
    let elsewhere = dir.path().join("empty");
    let stderr = assert_clean_failure(&with_library(
        &library,
        &[
            "animate",
            "--person",
            "Inês Sá",
            "--library",
            &elsewhere.to_string_lossy(),
        ],
    ));
    assert!(
        stderr.contains("no person called \"Inês Sá\"") && stderr.contains("empty"),
        "{stderr}"
    );
    let stderr = assert_clean_failure(&with_library(&library, &["body", "show", "Nobody"]));
    assert!(stderr.contains("Inês Sá"), "names who is there: {stderr}");
    assert_clean_failure(&with_library(
        &library,
        &["animate", "--person", "Inês Sá", "--body", &exported_arg],
    ));
}

#[test]
fn measures_print_as_people_write_them() {
    let text = stdout_of(&e2e::mannequin(&["body", "from-stature", "1.8"]));
    assert!(text.contains("up_arm_width = 0.09\n"), "{text}");
    assert!(text.contains("foot = 0.2736\n"), "{text}");
}
