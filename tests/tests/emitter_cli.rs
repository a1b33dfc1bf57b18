//! `mannequin emitter`: the port list, and clear errors for bad arguments and bad ports.

mod emitter_support;

use e2e::{assert_clean_failure, mannequin, stdout_of};
use emitter_support::pty;

fn run(extra: &[&str]) -> String {
    let mut args = vec!["emitter", "run"];
    args.extend_from_slice(extra);
    assert_clean_failure(&mannequin(&args))
}

#[test]
fn list_prints_ports_or_says_there_are_none() {
    let output = mannequin(&["emitter", "list"]);
    assert!(output.status.success());
    assert!(!stdout_of(&output).trim().is_empty());
}

#[test]
fn bad_arguments_are_named() {
    let port = ["--port", "/dev/null"];
    let with = |extra: &[&'static str]| [&port[..], extra].concat();
    assert!(run(&with(&["--protocol", "morse"])).contains("morse"));
    assert!(
        run(&with(&["--protocol", "bytes", "--vsync", "simulated:0"]))
            .contains("simulated refresh rate")
    );
    assert!(run(&with(&["--protocol", "bytes", "--vsync", "presenter"])).contains("simulated:HZ"));
    assert!(run(&with(&["--protocol", "bytes", "--left-byte", "0x1FF"])).contains("0x1FF"));
    assert!(run(&with(&["--protocol", "bytes", "--seconds", "-1"])).contains("-1"));
    let same = run(&with(&[
        "--protocol",
        "bytes",
        "--left-byte",
        "L",
        "--right-byte",
        "0x4c",
    ]));
    assert!(same.contains("both 0x4C"), "{same}");
    let misplaced = run(&with(&["--protocol", "framed", "--left-byte", "1"]));
    assert!(misplaced.contains("--protocol bytes"), "{misplaced}");
    assert!(run(&with(&["--protocol", "lines", "--lines-left", "cts"])).contains("cts"));
    assert!(run(&with(&["--protocol", "bytes", "--miss-every", "1"])).contains("miss-every"));
}

#[test]
fn bad_ports_are_named_with_the_fix() {
    let dir = tempfile::tempdir().unwrap();
    let missing = dir.path().join("ttyUSB7");
    let message = run(&["--port", missing.to_str().unwrap(), "--protocol", "bytes"]);
    assert!(
        message.contains("ttyUSB7") && message.contains("not found"),
        "{message}"
    );

    let file = dir.path().join("capture.txt");
    std::fs::write(&file, "not a port").unwrap();
    let message = run(&["--port", file.to_str().unwrap(), "--protocol", "bytes"]);
    assert!(
        message.contains("capture.txt") && message.contains("regular file"),
        "{message}"
    );
    assert_eq!(
        std::fs::read_to_string(&file).unwrap(),
        "not a port",
        "the file is untouched"
    );

    let pty = pty();
    let message = run(&["--port", &pty.path, "--protocol", "lines", "--seconds", "1"]);
    assert!(
        message.contains(&pty.path) && message.contains("DTR/RTS"),
        "{message}"
    );

    let message = run(&["--port", &pty.path, "--protocol", "vesa", "--seconds", "1"]);
    assert!(message.contains("vesa protocol"), "{message}");

    // Someone else holds the port.
    let _holder = serialport::new(pty.path.as_str(), 9600).open().unwrap();
    let message = run(&["--port", &pty.path, "--protocol", "bytes", "--seconds", "1"]);
    assert!(
        message.contains("busy") && message.contains(&pty.path),
        "{message}"
    );
}

/// Issue 13: an option that cannot take effect is an error, not silence; a refused value is
/// told the whole range it may take, and only choices the command accepts are suggested.
#[test]
fn options_without_effect_are_refused_and_messages_offer_what_works() {
    let port = pty();
    let with = |extra: &[&'static str]| {
        let mut args = vec!["--port", port.path.as_str(), "--seconds", "0.2"];
        args.extend_from_slice(extra);
        args
    };
    let phase = run(&with(&["--protocol", "bytes", "--phase-us", "100000000"]));
    assert!(
        phase.contains("phase offset 100000000 µs is not shorter than the refresh period"),
        "{phase}"
    );
    let open = run(&with(&["--protocol", "bytes", "--open-us", "2000"]));
    assert!(
        open.contains("the bytes protocol has no open time"),
        "{open}"
    );
    let gap = run(&with(&["--protocol", "vesa", "--dark-gap-us", "300"]));
    assert!(gap.contains("the vesa protocol has no dark gap"), "{gap}");
    let seconds = run(&[
        "--port",
        &port.path,
        "--protocol",
        "bytes",
        "--seconds",
        "1e30",
    ]);
    assert!(seconds.contains("at most 1000000"), "{seconds}");
    let vsync = run(&with(&["--protocol", "bytes", "--vsync", "display"]));
    assert!(vsync.contains("expected simulated:HZ"), "{vsync}");
    assert!(
        !vsync.contains("or `presenter`"),
        "presenter is refused here: {vsync}"
    );
}
