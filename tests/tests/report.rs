//! The comparison's `report.html` in a real browser: headless Chromium (installed by
//! tools/env.sh) loads it from disk with nothing else, and logs no console message; the page
//! fetches nothing, and holds its charts and picture. `--open` hands the page to `$BROWSER`.

use e2e::{fixture, mannequin, stderr_of};
use std::path::Path;
use std::process::Command;
use std::time::{Duration, Instant};

const TRAINEE: &str = "mocap/cmu-64_04-golf-swing.bvh";
const EXPERT: &str = "mocap/cmu-64_01-golf-swing-daz-skeleton.bvh";
const CHROMIUM: &str = "/usr/bin/chromium";

fn path(p: &Path) -> &str {
    p.to_str().expect("a UTF-8 path")
}

/// Chromium's DOM of `page` after loading, and every console message it logged.
fn load_in_chromium(page: &Path, profile: &Path) -> (String, Vec<String>) {
    assert!(
        Path::new(CHROMIUM).is_file(),
        "{CHROMIUM} is missing: tools/env.sh installs it (Debian package chromium)"
    );
    let output = Command::new(CHROMIUM)
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            "--no-first-run",
            "--enable-logging=stderr",
            "--v=0",
            "--virtual-time-budget=2000",
        ])
        .arg(format!("--user-data-dir={}", profile.display()))
        .arg("--dump-dom")
        .arg(format!("file://{}", page.display()))
        .output()
        .expect("chromium runs");
    assert!(output.status.success(), "{}", stderr_of(&output));
    let console = stderr_of(&output)
        .lines()
        .filter(|line| line.contains(":CONSOLE"))
        .map(str::to_string)
        .collect();
    (
        String::from_utf8_lossy(&output.stdout).into_owned(),
        console,
    )
}

#[test]
fn the_report_renders_in_chromium_with_no_console_message_and_fetches_nothing() {
    let (Some(trainee), Some(expert)) = (fixture(TRAINEE), fixture(EXPERT)) else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let run = mannequin(&[
        "compare",
        path(&trainee),
        path(&expert),
        "--out",
        path(&out),
    ]);
    assert!(run.status.success(), "{}", stderr_of(&run));

    // The check itself can fail: a page with a script error is caught.
    let broken = dir.path().join("broken.html");
    std::fs::write(
        &broken,
        "<!DOCTYPE html><p>x</p><script>missing();</script>",
    )
    .unwrap();
    let (_, console) = load_in_chromium(&broken, &dir.path().join("profile-broken"));
    assert!(
        console
            .iter()
            .any(|line| line.contains("missing is not defined")),
        "{console:?}"
    );

    let (dom, console) = load_in_chromium(&out.join("report.html"), &dir.path().join("profile"));
    assert!(console.is_empty(), "console messages: {console:#?}");
    assert!(dom.contains("<h1>Swing comparison</h1>"), "the page loaded");
    // Every coaching curve, the worst joints and both kinematic sequences are drawn.
    let charts = dom.matches("<svg").count();
    assert!(charts >= 9 + 6 + 2, "{charts} charts");
    for text in [
        "pelvis turn",
        "x factor",
        "trainee — segment speeds",
        "impact",
    ] {
        assert!(dom.contains(text), "the page shows {text}");
    }
    assert!(
        dom.contains("src=\"data:image/png;base64,"),
        "the heat map is inline"
    );
    // Self-contained: no attribute points anywhere but into the page itself.
    for attribute in ["src=\"", "href=\""] {
        for value in dom.split(attribute).skip(1) {
            assert!(
                value.starts_with("data:") || value.starts_with('#'),
                "{attribute}{}",
                &value[..value.len().min(60)]
            );
        }
    }
}

#[test]
fn open_hands_the_written_report_to_the_browser() {
    let Some(swing) = fixture(EXPERT) else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let seen = dir.path().join("seen.txt");
    let browser = dir.path().join("browser.sh");
    std::fs::write(
        &browser,
        format!(
            "#!/bin/sh\nprintf '%s' \"$1\" > {}.part && mv {0}.part {0}\n",
            seen.display()
        ),
    )
    .unwrap();
    let mut permissions = std::fs::metadata(&browser).unwrap().permissions();
    std::os::unix::fs::PermissionsExt::set_mode(&mut permissions, 0o755);
    std::fs::set_permissions(&browser, permissions).unwrap();
    let out = dir.path().join("out");
    let run = Command::new(e2e::mannequin_bin())
        .args([
            "compare",
            path(&swing),
            path(&swing),
            "--out",
            path(&out),
            "--open",
        ])
        .env("BROWSER", &browser)
        .output()
        .unwrap();
    assert!(run.status.success(), "{}", stderr_of(&run));
    // The browser is not waited for.
    let start = Instant::now();
    while !seen.exists() && start.elapsed() < Duration::from_secs(10) {
        std::thread::sleep(Duration::from_millis(20));
    }
    let opened = std::fs::read_to_string(&seen).expect("the browser was started");
    assert_eq!(Path::new(&opened), out.join("report.html"));
}
