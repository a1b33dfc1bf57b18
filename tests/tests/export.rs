//! `mannequin export`: the files pass the Khronos glTF validator, and read back (with the
//! `gltf` crate) they put every joint where the program's own pose evaluation (`mannequin
//! animate`) does, frame by frame.

use base64::Engine as _;
use body::{Joint, Part};
use e2e::{assert_clean_failure, fixture, mannequin, stderr_of, stdout_of, workspace_root};
use glam::{Mat4, Quat, Vec3};
use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::Command;

const TOLERANCE: f32 = 1e-4;

fn path(p: &Path) -> &str {
    p.to_str().expect("a UTF-8 temporary path")
}

fn export(args: &[&str]) {
    let output = mannequin(&[&["export"], args].concat());
    assert!(output.status.success(), "{}", stderr_of(&output));
}

/// The validator's report on a file. It is installed by `tools/env.sh` (which CI sources);
/// without it the test fails, saying how to install it.
fn validate(file: &Path) -> Value {
    let modules = std::env::var_os("MANNEQUIN_GLTF_VALIDATOR")
        .map(PathBuf::from)
        .unwrap_or_else(|| workspace_root().join("target/gltf-validator/node_modules"));
    assert!(
        modules.join("gltf-validator").is_dir(),
        "the Khronos glTF validator is not installed in {}: run `source tools/env.sh` \
         (it installs the npm package gltf-validator there)",
        modules.display()
    );
    let output = Command::new("node")
        .arg(workspace_root().join("tools/gltf-validator/validate.js"))
        .arg(file)
        .env("NODE_PATH", &modules)
        .output()
        .expect("node runs");
    assert!(output.status.success(), "{}", stderr_of(&output));
    serde_json::from_slice(&output.stdout).expect("a JSON report")
}

/// Validates and reports: no errors; warnings are printed, not failed on.
fn assert_valid(file: &Path) {
    let report = validate(file);
    let issues = &report["issues"];
    let count = |kind: &str| issues[kind].as_u64().expect("a count");
    for message in issues["messages"].as_array().into_iter().flatten() {
        eprintln!("{}: validator: {message}", file.display());
    }
    assert_eq!(count("numErrors"), 0, "{}: {issues:#}", file.display());
    eprintln!(
        "{}: validator: 0 errors, {} warnings, {} infos, {} hints",
        file.display(),
        count("numWarnings"),
        count("numInfos"),
        count("numHints")
    );
    assert_eq!(report["info"]["hasSkins"], true);
    assert_eq!(report["info"]["animationCount"], 1);
}

/// What a glTF file says about its joints: rest local transforms and, per frame, animated ones.
struct Skeleton {
    names: Vec<String>,
    parents: Vec<Option<usize>>,
    rest: Vec<(Vec3, Quat)>,
    translations: Vec<Option<Vec<Vec3>>>,
    rotations: Vec<Option<Vec<Quat>>>,
    times: Vec<f32>,
    triangles: usize,
    /// The mesh in the bind pose, its joints and weights, and the skin's inverse bind matrices.
    positions: Vec<Vec3>,
    joints: Vec<[u16; 4]>,
    weights: Vec<[f32; 4]>,
    inverse_bind: Vec<Mat4>,
    /// COLOR_0, when the file has it.
    colours: Option<Vec<[f32; 4]>>,
}

fn read_gltf(file: &Path) -> Skeleton {
    let bytes = std::fs::read(file).expect("the exported file");
    let gltf = gltf::Gltf::from_slice(&bytes).expect("a readable glTF");
    let data = match gltf.buffers().next().expect("a buffer").source() {
        gltf::buffer::Source::Bin => gltf.blob.clone().expect("a BIN chunk"),
        gltf::buffer::Source::Uri(uri) => base64::engine::general_purpose::STANDARD
            .decode(
                uri.strip_prefix("data:application/octet-stream;base64,")
                    .expect("an embedded buffer"),
            )
            .expect("base64"),
    };
    let skin = gltf.skins().next().expect("a skin");
    let joints: Vec<_> = skin.joints().collect();
    let node_to_joint = |node: usize| joints.iter().position(|j| j.index() == node);
    let mut parents = vec![None; joints.len()];
    for (j, joint) in joints.iter().enumerate() {
        for child in joint.children() {
            parents[node_to_joint(child.index()).expect("children are joints")] = Some(j);
        }
    }
    let rest = joints
        .iter()
        .map(|joint| {
            let (t, r, s) = joint.transform().decomposed();
            assert_eq!(s, [1.0; 3], "no scale");
            (Vec3::from(t), Quat::from_array(r))
        })
        .collect();
    let mut skeleton = Skeleton {
        names: joints
            .iter()
            .map(|j| j.name().expect("named joints").to_string())
            .collect(),
        parents,
        rest,
        translations: vec![None; joints.len()],
        rotations: vec![None; joints.len()],
        times: Vec::new(),
        triangles: 0,
        positions: Vec::new(),
        joints: Vec::new(),
        weights: Vec::new(),
        inverse_bind: skin
            .reader(|_| Some(&data))
            .read_inverse_bind_matrices()
            .expect("inverse bind matrices")
            .map(|m| Mat4::from_cols_array_2d(&m))
            .collect(),
        colours: None,
    };
    let animation = gltf.animations().next().expect("an animation");
    for channel in animation.channels() {
        let joint = node_to_joint(channel.target().node().index()).expect("animates joints");
        let reader = channel.reader(|_| Some(&data));
        skeleton.times = reader.read_inputs().expect("times").collect();
        match reader.read_outputs().expect("values") {
            gltf::animation::util::ReadOutputs::Translations(v) => {
                skeleton.translations[joint] = Some(v.map(Vec3::from).collect());
            }
            gltf::animation::util::ReadOutputs::Rotations(v) => {
                skeleton.rotations[joint] = Some(v.into_f32().map(Quat::from_array).collect());
            }
            _ => panic!("only translations and rotations are animated"),
        }
    }
    let primitive = gltf
        .meshes()
        .next()
        .expect("a mesh")
        .primitives()
        .next()
        .expect("a primitive");
    skeleton.triangles = primitive.indices().expect("indices").count() / 3;
    let reader = primitive.reader(|_| Some(&data));
    skeleton.positions = reader
        .read_positions()
        .expect("positions")
        .map(Vec3::from)
        .collect();
    skeleton.joints = reader.read_joints(0).expect("joints").into_u16().collect();
    skeleton.weights = reader
        .read_weights(0)
        .expect("weights")
        .into_f32()
        .collect();
    skeleton.colours = reader.read_colors(0).map(|c| c.into_rgba_f32().collect());
    skeleton
}

impl Skeleton {
    /// Every joint's world position at an animation frame, by name.
    fn positions(&self, frame: usize) -> Vec<(String, Vec3)> {
        self.worlds(frame)
            .into_iter()
            .zip(&self.names)
            .map(|(world, name)| (name.clone(), world.w_axis.truncate()))
            .collect()
    }

    /// The mesh at an animation frame as every glTF viewer skins it (linear blend).
    fn deformed(&self, frame: usize) -> Vec<Vec3> {
        let skinning: Vec<Mat4> = self
            .worlds(frame)
            .iter()
            .zip(&self.inverse_bind)
            .map(|(world, inverse)| *world * *inverse)
            .collect();
        self.positions
            .iter()
            .zip(self.joints.iter().zip(&self.weights))
            .map(|(p, (joints, weights))| {
                joints
                    .iter()
                    .zip(weights)
                    .map(|(&j, &w)| w * skinning[j as usize].transform_point3(*p))
                    .sum()
            })
            .collect()
    }

    /// The lowest point of the mesh as a viewer skins it, at a frame.
    fn lowest(&self, frame: usize) -> f32 {
        self.deformed(frame)
            .iter()
            .map(|p| p.y)
            .fold(f32::MAX, f32::min)
    }

    /// Every joint's world matrix at an animation frame.
    fn worlds(&self, frame: usize) -> Vec<Mat4> {
        let local = |j: usize| {
            let (rest_t, rest_r) = self.rest[j];
            let t = self.translations[j].as_ref().map_or(rest_t, |v| v[frame]);
            let r = self.rotations[j].as_ref().map_or(rest_r, |v| v[frame]);
            Mat4::from_rotation_translation(r, t)
        };
        (0..self.names.len())
            .map(|j| {
                let mut world = local(j);
                let mut at = self.parents[j];
                while let Some(parent) = at {
                    world = local(parent) * world;
                    at = self.parents[parent];
                }
                world
            })
            .collect()
    }
}

/// `mannequin animate`'s joint positions of every frame, by part name.
fn animate(args: &[&str]) -> Vec<Vec<(String, Vec3)>> {
    let output = mannequin(&[&["animate"], args].concat());
    assert!(output.status.success(), "{}", stderr_of(&output));
    stdout_of(&output)
        .lines()
        .map(|line| {
            let frame: Value = serde_json::from_str(line).expect("a JSON line");
            frame["joints"]
                .as_object()
                .expect("joints")
                .iter()
                .map(|(name, p)| {
                    let part = match name.as_str() {
                        "base" => Part::Base,
                        joint => Joint::from_name(joint).expect("a joint name").child(),
                    };
                    let p: Vec<f32> = serde_json::from_value(p.clone()).expect("[x, y, z]");
                    (part.name().to_string(), Vec3::new(p[0], p[1], p[2]))
                })
                .collect()
        })
        .collect()
}

/// The largest distance between the file's joints at `frame` and the program's.
fn largest_gap(file: &Skeleton, frame: usize, expected: &[(String, Vec3)]) -> f32 {
    let got = file.positions(frame);
    assert_eq!(got.len(), expected.len(), "every part is a joint");
    expected
        .iter()
        .map(|(name, want)| {
            let (_, at) = got
                .iter()
                .find(|(n, _)| n == name)
                .unwrap_or_else(|| panic!("joint {name} in the file"));
            at.distance(*want)
        })
        .fold(0.0, f32::max)
}

#[test]
fn the_seed_walk_exports_valid_and_every_frame_matches_the_pose() {
    let dir = tempfile::tempdir().unwrap();
    let glb = dir.path().join("walk.glb");
    let gltf = dir.path().join("walk.gltf");
    // The mannequin, grounded as the body grounds itself (the skin is grounded on its own
    // surface: see the skin's test below).
    export(&["--out", path(&glb), "--look", "mannequin"]);
    export(&[
        "--out",
        path(&gltf),
        "--look",
        "mannequin",
        "--frames",
        "20",
    ]);
    assert_valid(&glb);
    assert_valid(&gltf);
    let expected = animate(&["--frames", "20"]);
    for file in [&glb, &gltf] {
        let skeleton = read_gltf(file);
        assert!(
            (1_000..10_000).contains(&skeleton.triangles),
            "{} triangles",
            skeleton.triangles
        );
        // One cycle and its closing frame, at 20 per second.
        assert_eq!(skeleton.times.len(), expected.len() + 1);
        assert!((skeleton.times[20] - 1.0).abs() < 1e-6);
        let worst = (0..expected.len())
            .map(|f| largest_gap(&skeleton, f, &expected[f]))
            .fold(0.0, f32::max);
        assert!(
            worst < TOLERANCE,
            "{}: {worst} from the pose",
            file.display()
        );
        let closing = largest_gap(&skeleton, expected.len(), &expected[0]);
        assert!(
            closing < TOLERANCE,
            "the loop closes on its first frame: {closing}"
        );
    }
}

#[test]
fn a_cmu_capture_exports_valid_at_its_own_rate_and_matches_the_pose() {
    let Some(capture) = fixture("mocap/cmu-07_01-walk.bvh") else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let glb = dir.path().join("cmu walk.glb");
    export(&["--motion", path(&capture), "--out", path(&glb)]);
    assert_valid(&glb);
    let skeleton = read_gltf(&glb);
    let expected = animate(&["--motion", path(&capture)]);
    assert!(expected.len() > 300);
    assert_eq!(skeleton.times.len(), expected.len(), "every captured frame");
    let step = skeleton.times[1] - skeleton.times[0];
    assert!(
        (step - 1.0 / 120.0).abs() < 1e-6,
        "the capture's 120 Hz: {step}"
    );
    let worst = (0..expected.len())
        .map(|f| largest_gap(&skeleton, f, &expected[f]))
        .fold(0.0, f32::max);
    assert!(worst < TOLERANCE, "{worst} from the pose");
}

#[test]
fn a_measured_person_exports_in_metres() {
    let dir = tempfile::tempdir().unwrap();
    let profile = dir.path().join("p.toml");
    let output = mannequin(&["body", "from-stature", "1.8"]);
    assert!(output.status.success(), "{}", stderr_of(&output));
    std::fs::write(&profile, &output.stdout).unwrap();
    let gltf = dir.path().join("p.gltf");
    export(&["--body", path(&profile), "--out", path(&gltf)]);
    assert_valid(&gltf);
    let skeleton = read_gltf(&gltf);
    let head = skeleton
        .positions(0)
        .into_iter()
        .find(|(n, _)| n == "head")
        .unwrap()
        .1;
    assert!(head.y > 1.3 && head.y < 1.8, "the neck at {} m", head.y);
}

#[test]
fn bad_outputs_and_inputs_are_refused_and_existing_files_kept() {
    let dir = tempfile::tempdir().unwrap();
    let existing = dir.path().join("mine.glb");
    std::fs::write(&existing, "not yours").unwrap();
    let stderr = assert_clean_failure(&mannequin(&["export", "--out", path(&existing)]));
    assert!(stderr.contains("already exists and is kept"), "{stderr}");
    assert_eq!(std::fs::read_to_string(&existing).unwrap(), "not yours");
    export(&["--out", path(&existing), "--overwrite"]);
    assert_eq!(&std::fs::read(&existing).unwrap()[..4], b"glTF");

    let stderr = assert_clean_failure(&mannequin(&[
        "export",
        "--out",
        path(&dir.path().join("walk.obj")),
    ]));
    assert!(
        stderr.contains("walk.obj: expected an output ending in .glb or .gltf"),
        "{stderr}"
    );
    let stderr = assert_clean_failure(&mannequin(&[
        "export",
        "--out",
        path(&dir.path().join("no/such/walk.glb")),
    ]));
    assert!(stderr.contains("does not exist"), "{stderr}");
    let stderr = assert_clean_failure(&mannequin(&["export", "--out", path(dir.path())]));
    assert!(stderr.contains("is a directory"), "{stderr}");
    let missing = dir.path().join("missing.bvh");
    let out = dir.path().join("out.glb");
    let stderr = assert_clean_failure(&mannequin(&[
        "export",
        "--motion",
        path(&missing),
        "--out",
        path(&out),
    ]));
    assert!(stderr.contains("missing.bvh"), "{stderr}");
    let bad = dir.path().join("bad.bvh");
    std::fs::write(&bad, "HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0\n").unwrap();
    let stderr = assert_clean_failure(&mannequin(&[
        "export",
        "--motion",
        path(&bad),
        "--out",
        path(&out),
    ]));
    assert!(
        stderr.contains("bad.bvh:5:1: expected the OFFSET's z"),
        "names the file, line and column: {stderr}"
    );
    assert!(!out.exists(), "nothing written on failure");
    let mut names: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    names.sort();
    assert_eq!(names, ["bad.bvh", "mine.glb"], "no temporary files left");
}

/// The skin (the default look) as the body poses it and the skin crate grounds it, by the
/// crates' own formula (linear blend of part frames relative to the bind pose), against the file
/// skinned as a viewer does; and on the floor at every frame.
#[test]
fn the_exported_skin_deforms_as_the_body_poses_it_and_stands_on_the_floor() {
    let dir = tempfile::tempdir().unwrap();
    let glb = dir.path().join("skin.glb");
    export(&["--out", path(&glb)]);
    assert_valid(&glb);
    let file = read_gltf(&glb);
    assert!(
        (10_000..40_000).contains(&file.triangles),
        "{} triangles",
        file.triangles
    );
    let profile = body::Profile::default();
    let body = body::Body::new(profile.size.clone());
    let mesh = skin::skin_mesh(&body);
    assert_eq!(file.positions.len(), mesh.positions.len());
    assert!(
        file.colours.is_none(),
        "the skin is one colour, its material's"
    );
    let bind = skin::bind_pose(&body);
    let clip = animation::Clip::seed_walk();
    for frame in [0, 37, 90, 151] {
        let pose = clip.sample_frame(frame as u64, 20).clamped(&profile.limits);
        let mut posed = body::PosedBody::default();
        body.pose_into_grounded(&pose, clip.ground, &mut posed);
        skin::ground(&mesh, &bind, &mut posed);
        let got = file.deformed(frame);
        let worst = mesh
            .positions
            .iter()
            .zip(mesh.joints.iter().zip(&mesh.weights))
            .zip(&got)
            .map(|((p, (joints, weights)), at)| {
                let want: Vec3 = joints
                    .iter()
                    .zip(weights)
                    .map(|(&j, &w)| {
                        let j = j as usize;
                        w * (posed.parts[j] * bind.parts[j].inverse())
                            .transform_point3(Vec3::from(*p))
                    })
                    .sum();
                want.distance(*at)
            })
            .fold(0.0, f32::max);
        assert!(worst < TOLERANCE, "frame {frame}: a vertex {worst} away");
    }
    // Grounded on the dual-quaternion skin; a viewer's linear blend puts the same sole there.
    assert_on_the_floor(&file);
}

/// The mannequin's boxes and spheres, skinned from the file, stand on the floor at every frame:
/// the body's exact ground contact (its lowest point is a box's corner or a sphere's pole).
#[test]
fn the_exported_mannequin_stands_on_the_floor_at_every_frame() {
    let dir = tempfile::tempdir().unwrap();
    let glb = dir.path().join("mannequin.glb");
    export(&["--out", path(&glb), "--look", "mannequin"]);
    let file = read_gltf(&glb);
    // Coloured as the renderer colours the parts: the two sides differ.
    let colours = file.colours.as_ref().expect("vertex colours");
    assert_eq!(colours.len(), file.positions.len());
    let colour_of = |part: Part| {
        let at = file
            .joints
            .iter()
            .position(|j| j[0] as usize == part.index());
        colours[at.expect("vertices of every part")]
    };
    assert_ne!(colour_of(Part::LUpperArm), colour_of(Part::RUpperArm));
    assert_ne!(colour_of(Part::Head), colour_of(Part::Torso));
    assert_on_the_floor(&file);
}

/// The mesh's lowest point is on y = 0 at every frame.
fn assert_on_the_floor(file: &Skeleton) {
    for frame in 0..file.times.len() {
        let lowest = file.lowest(frame);
        assert!(
            lowest.abs() < TOLERANCE,
            "frame {frame}: the lowest point at y = {lowest}"
        );
    }
}

/// A clip of one key is a still pose: a one-frame animation, still valid.
#[test]
fn a_single_pose_exports_as_one_frame() {
    let dir = tempfile::tempdir().unwrap();
    let clip = dir.path().join("still.toml");
    std::fs::write(
        &clip,
        "name = \"still\"\nrepeat = \"once\"\n\n[[key]]\ntime = 0.0\nl_hip = { x = -30.0 }\n",
    )
    .unwrap();
    let gltf = dir.path().join("STILL.GLTF");
    export(&[
        "--clip",
        path(&clip),
        "--out",
        path(&gltf),
        "--look",
        "mannequin",
    ]);
    assert_valid(&gltf);
    let file = read_gltf(&gltf);
    assert_eq!(file.times, [0.0]);
    let expected = animate(&["--clip", path(&clip)]);
    assert_eq!(expected.len(), 1);
    assert!(largest_gap(&file, 0, &expected[0]) < TOLERANCE);
}
