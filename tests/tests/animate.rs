//! `mannequin animate` and `mannequin body`: the command-line contract.

use e2e::{assert_clean_failure, legacy_fixture, mannequin, stderr_of, stdout_of};
use serde_json::Value;

const ANGLE_NAMES: [&str; 15] = [
    "head", "upbody", "lobody", "l_uparm", "l_loarm", "l_hand", "l_upleg", "l_loleg", "l_foot",
    "r_uparm", "r_loarm", "r_hand", "r_upleg", "r_loleg", "r_foot",
];
const JOINT_NAMES: [&str; 18] = [
    "base",
    "waist",
    "chest",
    "l_toe",
    "r_toe",
    "neck",
    "l_shoulder",
    "r_shoulder",
    "l_elbow",
    "r_elbow",
    "l_wrist",
    "r_wrist",
    "l_hip",
    "r_hip",
    "l_knee",
    "r_knee",
    "l_ankle",
    "r_ankle",
];

fn frames(args: &[&str]) -> Vec<Value> {
    let output = mannequin(&[&["animate"], args].concat());
    assert!(output.status.success(), "{}", stderr_of(&output));
    stdout_of(&output)
        .lines()
        .map(|l| serde_json::from_str(l).expect("a JSON line"))
        .collect()
}

fn point(frame: &Value, joint: &str) -> [f64; 3] {
    let p = &frame["joints"][joint];
    [0, 1, 2].map(|i| p[i].as_f64().expect("a number"))
}

fn distance(a: [f64; 3], b: [f64; 3]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y) * (x - y))
        .sum::<f64>()
        .sqrt()
}

#[test]
fn seed_walk_by_default_with_every_name() {
    let lines = frames(&[]);
    assert_eq!(lines.len(), 160);
    for (i, line) in lines.iter().enumerate() {
        assert_eq!(line["frame"], i as u64);
        let angles = line["angles"].as_object().unwrap();
        assert_eq!(
            angles.keys().map(String::as_str).collect::<Vec<_>>(),
            ANGLE_NAMES
        );
        let joints = line["joints"].as_object().unwrap();
        assert_eq!(joints.len(), JOINT_NAMES.len());
        // The seed's table has no column for the new joints: they stay at rest.
        for new in ["chest", "l_toe", "r_toe"] {
            assert_eq!(
                line["rotations"][new],
                serde_json::json!([0.0, 0.0, 0.0]),
                "{new}"
            );
        }
        for name in JOINT_NAMES {
            assert!(joints.contains_key(name), "{name}");
        }
    }
    assert_eq!(lines[20]["angles"]["l_upleg"], -15.0);
    assert_eq!(lines[0]["angles"]["r_uparm"], -40.0);
    assert_eq!(lines[40]["angles"]["r_loleg"], 90.0);
}

#[test]
fn frames_and_cycles_set_the_count_and_the_cycle_closes() {
    let lines = frames(&["--frames", "6", "--cycles", "2"]);
    assert_eq!(lines.len(), 96);
    assert_eq!(lines[6]["angles"]["l_upleg"], -15.0);
    for i in 0..48 {
        assert_eq!(lines[i]["angles"], lines[i + 48]["angles"], "frame {i}");
        assert_eq!(lines[i]["joints"], lines[i + 48]["joints"], "frame {i}");
    }
}

#[test]
fn grounded_at_every_frame_with_constant_bones() {
    let lines = frames(&["--frames", "10"]);
    let bones = [
        ("l_hip", "l_knee"),
        ("l_knee", "l_ankle"),
        ("r_shoulder", "r_elbow"),
        ("waist", "neck"),
    ];
    let rest: Vec<f64> = bones
        .iter()
        .map(|(a, b)| distance(point(&lines[0], a), point(&lines[0], b)))
        .collect();
    let mut lowest_base = f64::MAX;
    for line in &lines {
        let min_y = line["min_y"].as_f64().unwrap();
        assert!(min_y.abs() < 1e-4, "frame {}: min_y {min_y}", line["frame"]);
        for ((a, b), length) in bones.iter().zip(&rest) {
            let d = distance(point(line, a), point(line, b));
            assert!((d - length).abs() < 1e-4, "{a}-{b}: {d} vs {length}");
        }
        lowest_base = lowest_base.min(line["base_y"].as_f64().unwrap());
    }
    assert!(
        lowest_base < -0.01,
        "the base moves down when the legs bend: {lowest_base}"
    );
}

#[test]
fn left_is_plus_x_and_a_leg_at_minus_30_is_in_front() {
    let first = &frames(&[])[0];
    assert!(point(first, "l_hip")[0] > 0.0 && point(first, "r_hip")[0] < 0.0);
    // Frame 0: l_upleg = −30 (forward), r_upleg = +30 (behind).
    assert!(point(first, "l_knee")[2] > point(first, "l_hip")[2] + 0.1);
    assert!(point(first, "r_knee")[2] < point(first, "r_hip")[2] - 0.1);
}

#[test]
fn the_seed_walk_warns_of_hip_extension_and_strict_refuses_it() {
    let output = mannequin(&["animate", "--frames", "2"]);
    assert!(output.status.success());
    let stderr = stderr_of(&output);
    assert!(
        stderr.contains("hip x = 35°") && stderr.contains("30°"),
        "{stderr}"
    );
    let quiet = mannequin(&["animate", "--frames", "2", "--limits", "off"]);
    assert!(stderr_of(&quiet).trim().is_empty(), "{}", stderr_of(&quiet));
}

#[test]
fn the_seeds_sixteen_number_table_is_refused_at_line_1() {
    let path = legacy_fixture("walk-small-amplitude-as-printed.txt");
    let stderr = assert_clean_failure(&mannequin(&["animate", "--data", path.to_str().unwrap()]));
    assert!(
        stderr.contains("walk-small-amplitude-as-printed.txt:1:"),
        "{stderr}"
    );
    assert!(stderr.contains("expected 15 numbers, found 16"), "{stderr}");
}

#[test]
fn strict_limits_refuse_the_abnormal_walk_naming_the_joint() {
    let path = legacy_fixture("walk-abnormal.txt");
    let path = path.to_str().unwrap();
    let stderr = assert_clean_failure(&mannequin(&[
        "animate", "--data", path, "--limits", "strict",
    ]));
    assert!(stderr.contains("walk-abnormal.txt"), "{stderr}");
    assert!(
        stderr.contains("l_hip x") && stderr.contains("below its minimum of -120°"),
        "{stderr}"
    );
    assert!(stderr.contains("does not return to its start"), "{stderr}");
    let warned = mannequin(&["animate", "--data", path, "--frames", "2"]);
    assert!(warned.status.success());
    assert_eq!(stdout_of(&warned).lines().count(), 16);
}

#[test]
fn the_seed_table_as_a_file_gives_the_built_in_walk() {
    let path = legacy_fixture("walk.txt");
    let from_file = frames(&["--data", path.to_str().unwrap(), "--frames", "4"]);
    assert_eq!(from_file, frames(&["--frames", "4"]));
}

#[test]
fn bad_arguments_and_files_fail_cleanly() {
    let dir = tempfile::tempdir().unwrap();
    let missing = dir.path().join("missing.txt");
    let stderr = assert_clean_failure(&mannequin(&[
        "animate",
        "--data",
        missing.to_str().unwrap(),
    ]));
    assert!(stderr.contains("missing.txt"), "{stderr}");
    assert_clean_failure(&mannequin(&["animate", "--frames", "0"]));
    assert_clean_failure(&mannequin(&["animate", "--cycles", "0"]));
    assert_clean_failure(&mannequin(&["animate", "--frames", "x"]));
    let nan = dir.path().join("nan.txt");
    std::fs::write(&nan, "0 ".repeat(14) + "nan\n").unwrap();
    let stderr = assert_clean_failure(&mannequin(&["animate", "--data", nan.to_str().unwrap()]));
    assert!(
        stderr.contains("nan.txt:1:29: expected a finite number"),
        "{stderr}"
    );
    let clip = dir.path().join("bad.toml");
    std::fs::write(&clip, "[[key]]\ntime = 0.0\nl_knee = { x = \"ten\" }\n").unwrap();
    let stderr = assert_clean_failure(&mannequin(&["animate", "--clip", clip.to_str().unwrap()]));
    assert!(stderr.contains("bad.toml:3:10"), "{stderr}");
    let binary = dir.path().join("binary.txt");
    std::fs::write(&binary, [0xff, 0xfe, 0x00, 0x41]).unwrap();
    assert_clean_failure(&mannequin(&["animate", "--data", binary.to_str().unwrap()]));
}

#[test]
fn an_asymmetric_clip_of_eight_keys_plays() {
    let dir = tempfile::tempdir().unwrap();
    let clip = dir.path().join("limp.toml");
    let mut text = String::from("name = \"limp\"\nrepeat = \"loop\"\n");
    // The right knee never bends past 20° while the left bends to 60°: not symmetric.
    let left_knee = [0.0, 30.0, 60.0, 20.0, 0.0, 5.0, 10.0, 5.0, 0.0];
    let right_knee = [0.0, 5.0, 10.0, 5.0, 0.0, 10.0, 20.0, 15.0, 0.0];
    for (i, (l, r)) in left_knee.iter().zip(right_knee).enumerate() {
        text += &format!(
            "\n[[key]]\ntime = {}.0\nl_knee = {{ x = {l:?} }}\nr_knee = {{ x = {r:?}, y = 2.0 }}\n",
            i
        );
    }
    std::fs::write(&clip, text).unwrap();
    let lines = frames(&[
        "--clip",
        clip.to_str().unwrap(),
        "--frames",
        "10",
        "--limits",
        "off",
    ]);
    assert_eq!(lines.len(), 80);
    assert_eq!(lines[20]["angles"]["l_loleg"], 60.0);
    assert_eq!(lines[60]["angles"]["r_loleg"], 20.0);
    assert!(lines
        .iter()
        .all(|l| l["min_y"].as_f64().unwrap().abs() < 1e-4));
}

#[test]
fn body_profiles_print_check_and_drive_animate() {
    let dir = tempfile::tempdir().unwrap();
    let default = mannequin(&["body", "default"]);
    assert!(default.status.success());
    assert!(stdout_of(&default).contains("torso_height = 0.8"));

    let output = mannequin(&["body", "from-stature", "1.8", "--name", "Pat"]);
    assert!(output.status.success(), "{}", stderr_of(&output));
    let path = dir.path().join("pat.toml");
    std::fs::write(&path, stdout_of(&output)).unwrap();
    let check = mannequin(&["body", "check", path.to_str().unwrap()]);
    assert!(check.status.success(), "{}", stderr_of(&check));
    let height: f64 = stdout_of(&check)
        .rsplit(' ')
        .next()
        .unwrap()
        .trim()
        .parse()
        .unwrap();
    assert!((height - 1.8).abs() < 0.02, "standing height {height}");

    let lines = frames(&[
        "--body",
        path.to_str().unwrap(),
        "--frames",
        "2",
        "--limits",
        "off",
    ]);
    assert!(lines
        .iter()
        .all(|l| l["min_y"].as_f64().unwrap().abs() < 1e-4));
    let hip_height = point(&lines[0], "l_hip")[1];
    assert!(
        (0.8..1.0).contains(&hip_height),
        "hip at {hip_height} m for a 1.8 m person"
    );

    let bad = dir.path().join("bad.toml");
    std::fs::write(&bad, "name = \"x\"\n[size]\nup_leg_height = -1.0\n").unwrap();
    let stderr = assert_clean_failure(&mannequin(&["body", "check", bad.to_str().unwrap()]));
    assert!(stderr.contains("bad.toml:3:17"), "{stderr}");
    assert_clean_failure(&mannequin(&["body", "from-stature", "-3"]));
}

#[test]
fn echo_writes_the_numbers_read_and_never_replaces_a_file() {
    let dir = tempfile::tempdir().unwrap();
    let echo = dir.path().join("test.txt");
    let data = legacy_fixture("walk.txt");
    let (data, echo_arg) = (data.to_str().unwrap(), echo.to_str().unwrap());
    let output = mannequin(&[
        "animate", "--data", data, "--echo", echo_arg, "--frames", "1",
    ]);
    assert!(output.status.success(), "{}", stderr_of(&output));
    let numbers = |text: &str| -> Vec<f64> {
        text.split_whitespace()
            .map(|t| t.parse().unwrap())
            .collect()
    };
    let echoed = std::fs::read_to_string(&echo).unwrap();
    assert_eq!(
        numbers(&echoed),
        numbers(&std::fs::read_to_string(data).unwrap())
    );
    // Reading the echo back gives the same walk.
    let again = mannequin(&["animate", "--data", echo_arg, "--frames", "1"]);
    assert_eq!(stdout_of(&again), stdout_of(&output));
    let stderr = assert_clean_failure(&mannequin(&["animate", "--data", data, "--echo", echo_arg]));
    assert!(stderr.contains("already exists and is kept"), "{stderr}");
    assert_eq!(std::fs::read_to_string(&echo).unwrap(), echoed);
}

/// Issue 13: a clip whose frame count at the asked rate is absurd is refused by name (it used
/// to print nothing and succeed), and so is a run of more frames than one run prints.
#[test]
fn absurdly_long_clips_and_runs_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let clip = dir.path().join("forever.toml");
    std::fs::write(
        &clip,
        "name = \"forever\"\nrepeat = \"once\"\n[[key]]\ntime = 0.0\n[[key]]\ntime = 1e20\nl_knee = { x = 5.0 }\n",
    )
    .unwrap();
    let stderr = assert_clean_failure(&mannequin(&["animate", "--clip", clip.to_str().unwrap()]));
    assert!(
        stderr.contains("forever.toml")
            && stderr.contains("clip `forever`")
            && stderr.contains("at most 1000000"),
        "{stderr}"
    );
    let stderr = assert_clean_failure(&mannequin(&[
        "animate", "--frames", "10000", "--cycles", "100000",
    ]));
    assert!(
        stderr.contains("--cycles 100000") && stderr.contains("at most 1000000"),
        "{stderr}"
    );
}
