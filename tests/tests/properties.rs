//! Property tests: every subcommand run with random and extreme arguments (seeded, a bounded
//! number of cases) never panics, never dies of a signal, never hangs, says why when it fails,
//! and leaves nothing behind when it fails. Set `MANNEQUIN_PROPERTY_SEED` to try other cases.

mod emitter_support;
mod view_support;

use std::path::Path;
use std::process::Command;
use std::time::Duration;

use e2e::{legacy_fixture, mannequin_bin, run_bounded, tree, Rng, Run};

/// Long enough for a legitimate small run on lavapipe on a loaded machine; a hang goes far past.
const GPU_LIMIT: Duration = Duration::from_secs(60);
const CPU_LIMIT: Duration = Duration::from_secs(20);

/// Input files of every kind a user might give by mistake, and a few good ones.
struct Inputs {
    dir: tempfile::TempDir,
}

impl Inputs {
    fn new() -> Inputs {
        let dir = tempfile::tempdir().expect("a temporary folder");
        let write = |name: &str, bytes: &[u8]| {
            std::fs::write(dir.path().join(name), bytes).expect("an input file");
        };
        write(
            "profile.toml",
            b"name = \"Pat\"\n[size]\ntorso_height = 0.9\n",
        );
        write("implausible.toml", b"[size]\nfoot = 40.0\n");
        write("broken.toml", b"[size\ntorso_height = ");
        write("binary.bin", &[0xff, 0xfe, 0x00, 0x41, 0x80]);
        write("empty.txt", b"");
        write(
            "walk.toml",
            b"[[key]]\ntime = 0.0\nl_knee = { x = 10.0 }\n[[key]]\ntime = 1.0\nl_knee = { x = 40.0 }\n",
        );
        write(
            "forever.toml",
            b"repeat = \"once\"\n[[key]]\ntime = 0.0\n[[key]]\ntime = 1e20\nl_knee = { x = 5.0 }\n",
        );
        write("short.txt", b"1 2 3\n");
        write("nan.txt", &b"nan ".repeat(15 * 5));
        std::fs::create_dir(dir.path().join("folder")).expect("a folder");
        let fifo = dir.path().join("fifo");
        let made = Command::new("mkfifo").arg(&fifo).status();
        assert!(made.is_ok_and(|s| s.success()), "mkfifo makes a named pipe");
        let big = std::fs::File::create(dir.path().join("big.txt")).expect("a big file");
        big.set_len(100 << 20).expect("a sparse 100 MiB file");
        Inputs { dir }
    }

    fn path(&self, name: &str) -> String {
        self.dir.path().join(name).to_string_lossy().into_owned()
    }

    /// A file for an input option: good, wrong, or no file at all.
    fn any(&self, rng: &mut Rng, good: &[&str]) -> String {
        let wrong = [
            "implausible.toml",
            "broken.toml",
            "binary.bin",
            "empty.txt",
            "forever.toml",
            "short.txt",
            "nan.txt",
            "folder",
            "fifo",
            "big.txt",
            "missing.toml",
        ];
        if rng.chance(0.75) {
            return self.path(rng.pick(good));
        }
        match rng.next_u64() % 8 {
            0 => "/dev/zero".into(),
            1 => "/dev/null".into(),
            _ => self.path(rng.pick(&wrong)),
        }
    }
}

/// Builds arguments option by option: each present with probability `p`, its value one of
/// `values` (good, edge and nonsense alike).
struct Args<'r> {
    rng: &'r mut Rng,
    list: Vec<String>,
}

impl Args<'_> {
    fn maybe(&mut self, p: f64, option: &str, values: &[&str]) {
        if self.rng.chance(p) {
            self.always(option, values);
        }
    }

    fn always(&mut self, option: &str, values: &[&str]) {
        self.list.push(option.to_string());
        if !values.is_empty() {
            let value = self.rng.pick(values).to_string();
            self.list.push(value);
        }
    }

    fn flag(&mut self, p: f64, flag: &str) {
        if self.rng.chance(p) {
            self.list.push(flag.to_string());
        }
    }

    fn path(&mut self, p: f64, option: &str, value: String) {
        if self.rng.chance(p) {
            self.list.push(option.to_string());
            self.list.push(value);
        }
    }
}

/// The motion options every playing command shares.
fn motion_args(args: &mut Args<'_>, inputs: &Inputs) {
    let body = inputs.any(args.rng, &["profile.toml"]);
    args.path(0.2, "--body", body);
    if args.rng.chance(0.5) {
        let clip = inputs.any(args.rng, &["walk.toml"]);
        args.path(0.3, "--clip", clip);
    } else {
        let walk = legacy_fixture("walk.txt").to_string_lossy().into_owned();
        let data = if args.rng.chance(0.4) {
            walk
        } else {
            inputs.any(args.rng, &["short.txt"])
        };
        args.path(0.3, "--data", data);
    }
    args.maybe(0.3, "--limits", &["off", "warn", "off", "strict", "loose"]);
}

fn mannequin(args: &[String], dir: &Path) -> Command {
    let mut command = Command::new(mannequin_bin());
    command.args(args).current_dir(dir);
    command
}

/// Runs one case and checks the rules: well behaved, and on failure the output folder `out`
/// holds what it held before.
fn check_case(command: Command, out: &Path, limit: Duration) -> Run {
    let before = tree(out);
    let run = run_bounded(command, limit);
    run.assert_well_behaved();
    if !run.succeeded() {
        assert_eq!(
            tree(out),
            before,
            "a failed run left output behind: {:?}\n{}",
            run.args,
            run.stderr
        );
    }
    run
}

fn report(name: &str, runs: &[Run]) {
    let total: Duration = runs.iter().map(|r| r.elapsed).sum();
    let ok = runs.iter().filter(|r| r.succeeded()).count();
    for run in runs.iter().filter(|r| !r.succeeded()).take(3) {
        let reason = run
            .stderr
            .lines()
            .find(|l| l.starts_with("error"))
            .unwrap_or("");
        eprintln!("  refused: {:?}\n    {reason}", &run.args[1..]);
    }
    eprintln!(
        "{name}: {} cases ({ok} succeeded, {} refused) in {:.1} s",
        runs.len(),
        runs.len() - ok,
        total.as_secs_f64()
    );
    assert!(
        ok > 0,
        "{name}: no case succeeded: the generator tests only refusals"
    );
    assert!(
        ok < runs.len(),
        "{name}: no case was refused: the generator is too tame"
    );
}

#[test]
fn body_never_misbehaves() {
    let mut rng = Rng::seeded(13_01);
    let inputs = Inputs::new();
    let mut runs = Vec::new();
    for _ in 0..40 {
        let out = tempfile::tempdir().expect("a temporary folder");
        let mut args = Args {
            rng: &mut rng,
            list: vec!["body".into()],
        };
        match args.rng.next_u64() % 4 {
            0 => args.list.push("default".into()),
            1 | 2 => {
                args.list.push("from-stature".into());
                let metres = args.rng.pick(&[
                    "1.8", "0.5", "2.7", "0.49", "2.71", "0", "-1", "nan", "inf", "1e30", "x", "",
                ]);
                args.list.push(metres.into());
                let long = "n".repeat(101);
                let full = "m".repeat(100);
                let names = [
                    "Ann",
                    "",
                    " ",
                    long.as_str(),
                    full.as_str(),
                    "a\"b\\c",
                    "Ünïcode ☃",
                ];
                let name = args.rng.pick(&names).to_string();
                args.maybe(0.6, "--name", &[name.as_str()]);
            }
            _ => {
                args.list.push("check".into());
                let file = inputs.any(args.rng, &["profile.toml"]);
                args.list.push(file);
            }
        }
        let list = args.list.clone();
        let run = check_case(mannequin(&list, out.path()), out.path(), CPU_LIMIT);
        // Whatever the program writes, it accepts.
        if run.succeeded() && list[1] != "check" {
            let output = mannequin(&list, out.path()).output().expect("runs again");
            let profile = out.path().join("printed.toml");
            std::fs::write(&profile, &output.stdout).expect("the printed profile is kept");
            let checked = run_bounded(
                mannequin(
                    &[
                        "body".into(),
                        "check".into(),
                        profile.to_string_lossy().into(),
                    ],
                    out.path(),
                ),
                CPU_LIMIT,
            );
            assert!(
                checked.succeeded(),
                "{list:?} printed a profile `body check` refuses:\n{}",
                checked.stderr
            );
        }
        runs.push(run);
    }
    report("body", &runs);
}

#[test]
fn animate_never_misbehaves() {
    let mut rng = Rng::seeded(13_02);
    let inputs = Inputs::new();
    let mut runs = Vec::new();
    for _ in 0..30 {
        let out = tempfile::tempdir().expect("a temporary folder");
        let mut args = Args {
            rng: &mut rng,
            list: vec!["animate".into()],
        };
        motion_args(&mut args, &inputs);
        args.maybe(
            0.6,
            "--frames",
            &["1", "20", "2", "0", "10001", "4294967296", "x"],
        );
        args.maybe(0.5, "--cycles", &["1", "2", "1", "0", "100001", ""]);
        let echo = out.path().join("echo.txt").to_string_lossy().into_owned();
        let folder = inputs.path("folder");
        let echo = args
            .rng
            .pick(&[echo.as_str(), folder.as_str(), "/proc/echo.txt"])
            .to_string();
        args.path(0.3, "--echo", echo);
        let list = args.list.clone();
        runs.push(check_case(
            mannequin(&list, out.path()),
            out.path(),
            CPU_LIMIT,
        ));
    }
    report("animate", &runs);
}

#[test]
fn render_never_misbehaves() {
    let mut rng = Rng::seeded(13_03);
    let inputs = Inputs::new();
    let mut runs = Vec::new();
    for _ in 0..40 {
        let out = tempfile::tempdir().expect("a temporary folder");
        // Sometimes a file is already where the output goes.
        std::fs::write(out.path().join("taken.png"), b"keep").expect("a file to keep");
        std::fs::create_dir(out.path().join("seq")).expect("a folder");
        std::fs::write(out.path().join("seq/frame-0002.png"), b"keep").expect("a file to keep");
        let mut args = Args {
            rng: &mut rng,
            list: vec!["render".into()],
        };
        motion_args(&mut args, &inputs);
        args.maybe(
            0.7,
            "--size",
            &[
                "64x48",
                "32x32",
                "48x32",
                "64x64",
                "0x10",
                "100000x100000",
                "16384x16384",
                "7x",
            ],
        );
        args.maybe(
            0.5,
            "--stereo",
            &["mono", "left", "right", "pair", "sbs", "anaglyph", "quad"],
        );
        if args.rng.chance(0.5) {
            args.maybe(
                0.5,
                "--frame",
                &["0", "7", "100", "18446744073709551615", "x"],
            );
        } else {
            args.maybe(
                0.7,
                "--frames",
                &[
                    "0..2",
                    "1..=3",
                    "0..4",
                    "5..5",
                    "0..1000000000",
                    "3..1",
                    "0..18446744073709551615",
                    "..",
                ],
            );
        }
        args.maybe(0.15, "--turn", &["45", "-720", "30", "nan", "inf"]);
        args.maybe(
            0.1,
            "--camera-distance",
            &["10", "8", "0", "-5", "1e38", "nan"],
        );
        args.maybe(0.1, "--eye-separation", &["0.2", "0.3", "-1", "1e9", "nan"]);
        args.maybe(0.1, "--zero-parallax-z", &["0.5", "0.2", "1e9", "nan"]);
        args.maybe(0.15, "--device", &["0", "5", "llvmpipe", "no-such-gpu"]);
        args.flag(0.2, "--two-passes");
        args.flag(0.3, "--overwrite");
        let outs = [
            "a.png",
            "b",
            "a.png",
            "new-seq",
            "c.jpg",
            "taken.png",
            "seq",
            "folder/x.png",
            ".",
            "/proc/x.png",
        ];
        let target = args.rng.pick(&outs).to_string();
        args.list.push("--out".into());
        args.list.push(target);
        let list = args.list.clone();
        let mut command = mannequin(&list, out.path());
        command.env("MANNEQUIN_VALIDATION", "1");
        runs.push(check_case(command, out.path(), GPU_LIMIT));
    }
    report("render", &runs);
}

#[test]
fn view_never_misbehaves() {
    let mut rng = Rng::seeded(13_04);
    let inputs = Inputs::new();
    let lines = [
        "resize 20000 100",
        "resize 100000 100000",
        "resize 64 64",
        "resize 0 5",
        "screenshot /proc/nope.png",
        "screenshot shot.png",
        "screenshot .",
        "size torso_height 50",
        "size torso_height 0.9",
        "size foot 1e30",
        "frames more",
        "animation off",
        "frames fewer",
        "body save .",
        "body load /dev/zero",
        "clip load forever.toml",
        "wait 2",
        "wait 4294967296",
        "name ",
        "stereo mode sbs",
        "fullscreen toggle",
        "fly away",
    ];
    let mut runs = Vec::new();
    for _ in 0..30 {
        let out = tempfile::tempdir().expect("a temporary folder");
        std::fs::write(out.path().join("taken.json"), b"keep").expect("a file to keep");
        let mut args = Args {
            rng: &mut rng,
            list: vec!["view".into()],
        };
        motion_args(&mut args, &inputs);
        args.always(
            "--exit-after-frames",
            &["1", "3", "6", "4", "0", "18446744073709551616", "x"],
        );
        args.maybe(
            0.8,
            "--width",
            &["1", "64", "320", "160", "16384", "0", "100000", "w"],
        );
        args.maybe(0.8, "--height", &["1", "48", "240", "120", "0", "100000"]);
        args.maybe(
            0.3,
            "--stereo",
            &["frame-sequential", "anaglyph", "sbs", "mono", "holo"],
        );
        args.maybe(0.2, "--frames", &["2", "200", "20", "3", "202"]);
        args.maybe(
            0.2,
            "--present-mode",
            &["fifo", "mailbox", "immediate", "vsync"],
        );
        args.maybe(0.1, "--monitor", &["0", "5", "nonesuch"]);
        args.flag(0.1, "--fullscreen");
        args.maybe(0.05, "--emitter-protocol", &["bytes", "framed", "smoke"]);
        args.maybe(0.05, "--emitter-swap", &[]);
        let stats = [
            "stats.json",
            "s2.json",
            "stats.json",
            "taken.json",
            ".",
            "no/such/stats.json",
            "/proc/s.json",
        ];
        let stats = args.rng.pick(&stats).to_string();
        args.path(0.5, "--stats", stats);
        if args.rng.chance(0.6) {
            let script: Vec<&str> = (0..6).map(|_| args.rng.pick(&lines)).collect();
            let path = out.path().join("script.txt");
            std::fs::write(&path, script.join("\n")).expect("a script");
            args.list.push("--script".into());
            args.list.push(path.to_string_lossy().into_owned());
        }
        std::fs::copy(inputs.path("forever.toml"), out.path().join("forever.toml"))
            .expect("a clip for the script");
        let list = args.list.clone();
        let mut command = mannequin(&list, out.path());
        command
            .env("DISPLAY", view_support::display())
            .env("MANNEQUIN_VALIDATION", "1");
        runs.push(check_case(command, out.path(), GPU_LIMIT));
    }
    report("view", &runs);
}

#[test]
fn emitter_never_misbehaves() {
    let mut rng = Rng::seeded(13_05);
    let inputs = Inputs::new();
    let mut runs = Vec::new();
    for _ in 0..24 {
        let out = tempfile::tempdir().expect("a temporary folder");
        let pty = emitter_support::pty();
        let mut args = Args {
            rng: &mut rng,
            list: vec!["emitter".into()],
        };
        if args.rng.chance(0.1) {
            args.list.push("list".into());
        } else {
            args.list.push("run".into());
            let port = if args.rng.chance(0.85) {
                pty.path.clone()
            } else {
                inputs.any(args.rng, &["folder"])
            };
            args.list.push("--port".into());
            args.list.push(port);
            args.always(
                "--protocol",
                &["bytes", "framed", "bytes", "framed", "lines", "morse"],
            );
            args.always("--seconds", &["0.1", "0.2", "0.1", "0", "1e30", "nan"]);
            args.maybe(
                0.3,
                "--vsync",
                &[
                    "simulated:120",
                    "simulated:60",
                    "simulated:0",
                    "display",
                    "presenter",
                    "simulated:1e9",
                ],
            );
            args.maybe(0.2, "--phase-us", &["0", "500", "100000000", "4294967296"]);
            args.maybe(0.1, "--open-us", &["0", "2000", "100000000"]);
            args.maybe(0.1, "--dark-gap-us", &["0", "300", "9000"]);
            args.maybe(0.1, "--baud", &["115200", "0", "9600"]);
            args.maybe(0.1, "--left-byte", &["L", "0x4C", "256", "LL"]);
            args.maybe(0.1, "--right-byte", &["R", "0x4C", "-1"]);
            args.maybe(0.05, "--lines-left", &["dtr", "dtr+rts", "cts"]);
            args.maybe(0.1, "--miss-every", &["2", "3", "1", "0"]);
            args.flag(0.2, "--swap-eyes");
            args.flag(0.5, "--no-realtime");
        }
        let list = args.list.clone();
        runs.push(check_case(
            mannequin(&list, out.path()),
            out.path(),
            CPU_LIMIT,
        ));
        drop(pty);
    }
    report("emitter", &runs);
}

#[test]
fn convert_never_misbehaves() {
    let mut rng = Rng::seeded(13_06);
    let inputs = Inputs::new();
    let mut runs = Vec::new();
    for _ in 0..30 {
        let out = tempfile::tempdir().expect("a temporary folder");
        std::fs::write(out.path().join("taken.toml"), b"keep").expect("a file to keep");
        let mut args = Args {
            rng: &mut rng,
            list: vec!["convert".into()],
        };
        let walk = legacy_fixture("walk.txt").to_string_lossy().into_owned();
        let input = if args.rng.chance(0.3) {
            walk
        } else {
            inputs.any(args.rng, &["walk.toml"])
        };
        args.list.push(input);
        let outputs = [
            "out.toml",
            "out.bvh",
            "out.toml",
            "out.png",
            "taken.toml",
            ".",
            "no/such/x.bvh",
            "/proc/x.toml",
        ];
        let output = args.rng.pick(&outputs).to_string();
        args.list.push(output);
        let body = inputs.any(args.rng, &["profile.toml"]);
        args.path(0.2, "--body", body);
        let map = inputs.any(args.rng, &["empty.txt"]);
        args.path(0.1, "--map", map);
        args.maybe(
            0.3,
            "--frames",
            &["20", "1", "0", "100000", "4294967296", "x"],
        );
        args.flag(0.2, "--overwrite");
        let list = args.list.clone();
        runs.push(check_case(
            mannequin(&list, out.path()),
            out.path(),
            CPU_LIMIT,
        ));
    }
    report("convert", &runs);
}
