//! Exports a small bending tube and reads it back with the `gltf` crate (another reader than
//! the writer's own types).

use super::*;
use base64::Engine as _;
use glam::{Mat4, Quat, Vec3};

const RINGS: usize = 9;
const SIDES: usize = 8;

/// A closed tube of radius 0.1 from y = 0 to y = 2: joint 0 at the origin, joint 1 (its child)
/// at y = 1; vertices below y = 0.75 follow joint 0, above 1.25 joint 1, blended between.
struct Tube {
    positions: Vec<[f32; 3]>,
    normals: Vec<[f32; 3]>,
    indices: Vec<u32>,
    joints: Vec<[u16; 4]>,
    weights: Vec<[f32; 4]>,
    colours: Vec<[f32; 4]>,
}

fn tube() -> Tube {
    let mut t = Tube {
        positions: Vec::new(),
        normals: Vec::new(),
        indices: Vec::new(),
        joints: Vec::new(),
        weights: Vec::new(),
        colours: Vec::new(),
    };
    for ring in 0..RINGS {
        let y = 2.0 * ring as f32 / (RINGS - 1) as f32;
        let upper = ((y - 0.75) / 0.5).clamp(0.0, 1.0);
        for side in 0..SIDES {
            let a = std::f32::consts::TAU * side as f32 / SIDES as f32;
            t.positions.push([0.1 * a.cos(), y, 0.1 * a.sin()]);
            // Deliberately not unit: the exporter normalises.
            t.normals.push([2.0 * a.cos(), 0.0, 2.0 * a.sin()]);
            // Joint 1 named twice on some vertices: the exporter merges.
            t.joints.push([0, 1, 1, 0]);
            t.weights.push([1.0 - upper, upper / 2.0, upper / 2.0, 0.0]);
            t.colours.push([upper, 0.5, 1.0 - upper, 1.0]);
        }
    }
    for ring in 0..RINGS - 1 {
        for side in 0..SIDES {
            let a = (ring * SIDES + side) as u32;
            let b = (ring * SIDES + (side + 1) % SIDES) as u32;
            let (c, d) = (a + SIDES as u32, b + SIDES as u32);
            t.indices.extend_from_slice(&[a, c, b, b, c, d]);
        }
    }
    // Caps: a fan around each end ring's first vertex.
    for side in 1..SIDES as u32 - 1 {
        t.indices.extend_from_slice(&[0, side, side + 1]);
        let top = ((RINGS - 1) * SIDES) as u32;
        t.indices
            .extend_from_slice(&[top, top + side + 1, top + side]);
    }
    t
}

impl Tube {
    fn mesh(&self) -> Mesh<'_> {
        Mesh {
            positions: &self.positions,
            normals: &self.normals,
            indices: &self.indices,
            joints: &self.joints,
            weights: &self.weights,
            colours: Some(&self.colours),
        }
    }
}

fn skeleton() -> Vec<Joint> {
    vec![
        Joint {
            name: "lower".into(),
            parent: None,
            translation: [0.0, 0.0, 0.0],
            rotation: [0.0, 0.0, 0.0, 1.0],
        },
        Joint {
            name: "upper".into(),
            parent: Some(0),
            translation: [0.0, 1.0, 0.0],
            rotation: [0.0, 0.0, 0.0, 1.0],
        },
    ]
}

const FRAMES: usize = 11;

/// The root walks along +z; the upper joint bends to 100° about x and, past 180° of the
/// quaternion's circle, would flip sign without the exporter's continuity.
fn bend() -> Animation {
    let bend: Vec<[f32; 4]> = (0..FRAMES)
        .map(|i| {
            let q = Quat::from_rotation_x((10.0 * i as f32).to_radians());
            // Every other frame given as -q (the same rotation).
            if i % 2 == 1 { -q } else { q }.to_array()
        })
        .collect();
    Animation {
        name: "bend".into(),
        frame_rate: 30.0,
        frame_count: FRAMES,
        channels: vec![
            Channel {
                joint: 0,
                values: Values::Translation(
                    (0..FRAMES).map(|i| [0.0, 0.0, 0.1 * i as f32]).collect(),
                ),
            },
            Channel {
                joint: 1,
                values: Values::Rotation(bend),
            },
        ],
    }
}

fn scene<'a>(tube: &'a Tube, joints: &'a [Joint], animation: &'a Animation) -> Scene<'a> {
    Scene {
        name: "tube",
        mesh: tube.mesh(),
        joints,
        animation: Some(animation),
        colour: [0.8, 0.6, 0.5, 1.0],
    }
}

/// The document and its buffer's bytes, however packed.
fn read_back(bytes: &[u8]) -> (gltf::Document, Vec<u8>) {
    let gltf = gltf::Gltf::from_slice(bytes).expect("a readable glTF");
    let buffer = gltf.buffers().next().expect("one buffer");
    let data = match buffer.source() {
        gltf::buffer::Source::Bin => gltf.blob.clone().expect("a BIN chunk"),
        gltf::buffer::Source::Uri(uri) => {
            let encoded = uri
                .strip_prefix("data:application/octet-stream;base64,")
                .expect("an embedded buffer");
            base64::engine::general_purpose::STANDARD
                .decode(encoded)
                .expect("base64")
        }
    };
    assert!(data.len() >= buffer.length());
    (gltf.document, data)
}

#[test]
fn glb_chunks_are_aligned_and_padded_as_the_format_says() {
    let (tube, joints, animation) = (tube(), skeleton(), bend());
    let bytes = export(&scene(&tube, &joints, &animation), Container::Binary).unwrap();
    let u32_at = |at: usize| u32::from_le_bytes(bytes[at..at + 4].try_into().unwrap()) as usize;
    assert_eq!(&bytes[0..4], b"glTF");
    assert_eq!(u32_at(4), 2);
    assert_eq!(u32_at(8), bytes.len(), "the header's length is the file's");
    let json_length = u32_at(12);
    assert_eq!(&bytes[16..20], b"JSON");
    assert_eq!(json_length % 4, 0);
    let json = &bytes[20..20 + json_length];
    assert!(
        json.ends_with(b"}") || json.ends_with(b" "),
        "padded with spaces"
    );
    serde_json::from_slice::<serde_json::Value>(json)
        .expect("the JSON chunk parses, padding and all");
    let bin_at = 20 + json_length;
    let bin_length = u32_at(bin_at);
    assert_eq!(&bytes[bin_at + 4..bin_at + 8], b"BIN\0");
    assert_eq!(bin_length % 4, 0);
    assert_eq!(bin_at + 8 + bin_length, bytes.len());
    let (document, _) = read_back(&bytes);
    let declared = document.buffers().next().unwrap().length();
    assert!(declared <= bin_length && bin_length - declared < 4);
    for view in document.views() {
        assert_eq!(view.offset() % 4, 0, "views start on 4-byte boundaries");
    }
}

#[test]
fn both_containers_hold_the_same_document_and_data() {
    let (tube, joints, animation) = (tube(), skeleton(), bend());
    let scene = scene(&tube, &joints, &animation);
    let (glb, glb_data) = read_back(&export(&scene, Container::Binary).unwrap());
    let (gltf, gltf_data) = read_back(&export(&scene, Container::Embedded).unwrap());
    assert_eq!(glb_data, gltf_data);
    assert_eq!(glb.accessors().count(), gltf.accessors().count());
    assert_eq!(glb.nodes().count(), 3, "two joints and the mesh node");
}

#[test]
fn mesh_attributes_read_back_normalised_and_merged() {
    let (tube, joints, animation) = (tube(), skeleton(), bend());
    let bytes = export(&scene(&tube, &joints, &animation), Container::Embedded).unwrap();
    let (document, data) = read_back(&bytes);
    let mesh = document.meshes().next().unwrap();
    let primitive = mesh.primitives().next().unwrap();
    let reader = primitive.reader(|_| Some(&data));
    let positions: Vec<_> = reader.read_positions().unwrap().collect();
    assert_eq!(positions, tube.positions);
    let bounds = primitive.bounding_box();
    assert_eq!(bounds.min, [-0.1, 0.0, -0.1]);
    assert_eq!(bounds.max[1], 2.0);
    for normal in reader.read_normals().unwrap() {
        assert!((Vec3::from(normal).length() - 1.0).abs() < 1e-6);
    }
    let colours: Vec<_> = reader.read_colors(0).unwrap().into_rgba_f32().collect();
    assert_eq!(colours, tube.colours);
    let indices: Vec<_> = reader.read_indices().unwrap().into_u32().collect();
    assert_eq!(indices, tube.indices);
    let joints: Vec<_> = reader.read_joints(0).unwrap().into_u16().collect();
    let weights: Vec<_> = reader.read_weights(0).unwrap().into_f32().collect();
    for (vertex, (j, w)) in joints.iter().zip(&weights).enumerate() {
        let sum: f32 = w.iter().sum();
        assert!((sum - 1.0).abs() < 1e-6, "vertex {vertex}: sum {sum}");
        let upper = ((tube.positions[vertex][1] - 0.75) / 0.5).clamp(0.0, 1.0);
        // Joint 1's two halves merged into one slot; strongest first; unused slots 0.
        let expected_upper = w
            .iter()
            .zip(j)
            .filter(|(_, &joint)| joint == 1)
            .map(|(w, _)| w)
            .sum::<f32>();
        assert!((expected_upper - upper).abs() < 1e-6, "vertex {vertex}");
        assert!(w.windows(2).all(|p| p[0] >= p[1]), "vertex {vertex}: {w:?}");
        for (slot, weight) in w.iter().enumerate() {
            if *weight == 0.0 {
                assert_eq!(j[slot], 0, "vertex {vertex}: an unused slot names joint 0");
            }
        }
    }
}

#[test]
fn inverse_bind_matrices_undo_the_rest_pose() {
    let tube = tube();
    let mut joints = skeleton();
    // A rest pose with a turn and an offset root, so the matrices are not trivial.
    joints[0].translation = [0.5, 1.0, -2.0];
    joints[0].rotation = Quat::from_rotation_y(0.7).to_array();
    let animation = bend();
    let bytes = export(&scene(&tube, &joints, &animation), Container::Binary).unwrap();
    let (document, data) = read_back(&bytes);
    let skin = document.skins().next().unwrap();
    assert_eq!(skin.skeleton().map(|n| n.index()), Some(0));
    let ibms: Vec<_> = skin
        .reader(|_| Some(&data))
        .read_inverse_bind_matrices()
        .unwrap()
        .map(|m| Mat4::from_cols_array_2d(&m))
        .collect();
    let worlds = world_matrices(&document, |node| {
        let (t, r, _) = node.transform().decomposed();
        (Vec3::from(t), Quat::from_array(r))
    });
    for (ibm, world) in ibms.iter().zip(&worlds) {
        assert!(
            (*world * *ibm).abs_diff_eq(Mat4::IDENTITY, 1e-5),
            "{world} · {ibm}"
        );
    }
}

#[test]
fn animation_samples_every_frame_at_the_rate_on_one_hemisphere() {
    let (tube, joints, animation) = (tube(), skeleton(), bend());
    let bytes = export(&scene(&tube, &joints, &animation), Container::Binary).unwrap();
    let (document, data) = read_back(&bytes);
    let exported = document.animations().next().unwrap();
    assert_eq!(exported.name(), Some("bend"));
    let mut seen = 0;
    for channel in exported.channels() {
        assert_eq!(
            channel.sampler().interpolation(),
            gltf::animation::Interpolation::Linear
        );
        let reader = channel.reader(|_| Some(&data));
        let times: Vec<f32> = reader.read_inputs().unwrap().collect();
        assert_eq!(times.len(), FRAMES);
        for (i, t) in times.iter().enumerate() {
            assert!((t - i as f32 / 30.0).abs() < 1e-7);
        }
        match reader.read_outputs().unwrap() {
            gltf::animation::util::ReadOutputs::Translations(values) => {
                assert_eq!(channel.target().node().index(), 0);
                let values: Vec<_> = values.collect();
                assert_eq!(values[10], [0.0, 0.0, 1.0]);
                seen += 1;
            }
            gltf::animation::util::ReadOutputs::Rotations(values) => {
                assert_eq!(channel.target().node().index(), 1);
                let values: Vec<Quat> = values.into_f32().map(Quat::from_array).collect();
                for (i, pair) in values.windows(2).enumerate() {
                    assert!(pair[0].dot(pair[1]) > 0.0, "frames {i}, {}", i + 1);
                }
                let last = Quat::from_rotation_x(100f32.to_radians());
                assert!(values[10].abs_diff_eq(last, 1e-6) || values[10].abs_diff_eq(-last, 1e-6));
                seen += 1;
            }
            _ => panic!("only translations and rotations are written"),
        }
    }
    assert_eq!(seen, 2);
}

#[test]
fn names_reach_the_file() {
    let (tube, joints, animation) = (tube(), skeleton(), bend());
    let bytes = export(&scene(&tube, &joints, &animation), Container::Embedded).unwrap();
    let (document, _) = read_back(&bytes);
    let names: Vec<_> = document.nodes().filter_map(|n| n.name()).collect();
    assert_eq!(names, ["lower", "upper", "tube"]);
    assert_eq!(document.default_scene().unwrap().nodes().count(), 2);
}

#[test]
fn bad_scenes_are_refused_saying_what_and_where() {
    let (tube, joints, animation) = (tube(), skeleton(), bend());
    let error = |f: &dyn Fn(&mut Tube, &mut Vec<Joint>, &mut Animation)| {
        let (mut tube, mut joints, mut animation) = (self::tube(), skeleton(), bend());
        f(&mut tube, &mut joints, &mut animation);
        export(&scene(&tube, &joints, &animation), Container::Binary)
            .unwrap_err()
            .to_string()
    };
    assert_eq!(
        error(&|t, _, _| t.indices.truncate(4)),
        "the mesh has 4 indices, expected a multiple of 3 (whole triangles)"
    );
    assert_eq!(
        error(&|t, _, _| t.indices[5] = 1000),
        "index 5 of the mesh is 1000, expected less than 72 (the vertex count)"
    );
    assert_eq!(
        error(&|t, _, _| {
            t.normals.pop();
        }),
        "the mesh has 72 positions but 71 normals"
    );
    assert_eq!(
        error(&|t, _, _| t.positions[3][1] = f32::NAN),
        "position 3 is not a finite number"
    );
    assert_eq!(
        error(&|t, _, _| t.colours[4][3] = 1.5),
        "colour 4 is [0.0, 0.5, 1.0, 1.5], expected RGBA components from 0 to 1"
    );
    assert_eq!(
        error(&|t, _, _| t.normals[7] = [0.0; 3]),
        "normal 7 has length 0, expected a direction"
    );
    assert_eq!(
        error(&|t, _, _| t.joints[2] = [5, 0, 0, 0]),
        "vertex 2 names joint 5, expected less than 2 (the joint count)"
    );
    assert_eq!(
        error(&|t, _, _| t.weights[9] = [0.0; 4]),
        "vertex 9 has weights [0.0, 0.0, 0.0, 0.0], expected non-negative weights, not all 0"
    );
    assert_eq!(
        error(&|_, j, _| j[0].parent = Some(1)),
        "joint 0 (\"lower\") is its own ancestor, expected a tree"
    );
    assert_eq!(
        error(&|_, j, _| j[1].parent = Some(2)),
        "joint 1 (\"upper\") has parent 2, expected less than 2"
    );
    assert_eq!(
        error(&|_, _, a| a.frame_rate = 0.0),
        "the animation's frame rate is 0, expected a finite number of frames per second above 0"
    );
    assert_eq!(
        error(&|_, _, a| a.frame_count = 12),
        "animation channel 0 has 11 values, expected one per frame (12)"
    );
    assert_eq!(
        error(&|_, _, a| a.channels[1].joint = 2),
        "animation channel 1 drives joint 2, expected less than 2"
    );
    assert_eq!(
        error(&|_, _, a| {
            if let Values::Rotation(v) = &mut a.channels[1].values {
                v[4] = [0.0; 4];
            }
        }),
        "animated rotation 4 has length 0, expected a direction"
    );
    // The unchanged scene exports.
    assert!(export(&scene(&tube, &joints, &animation), Container::Binary).is_ok());
}

/// World matrices of the joint nodes (all but the last node, the mesh's) from local parts.
fn world_matrices(
    document: &gltf::Document,
    local: impl Fn(&gltf::Node) -> (Vec3, Quat),
) -> Vec<Mat4> {
    let nodes: Vec<_> = document.nodes().collect();
    let mut parent = vec![None; nodes.len()];
    for node in &nodes {
        for child in node.children() {
            parent[child.index()] = Some(node.index());
        }
    }
    let mut world: Vec<Mat4> = Vec::new();
    for node in &nodes[..nodes.len() - 1] {
        let (t, r) = local(node);
        let m = Mat4::from_rotation_translation(r, t);
        world.push(match parent[node.index()] {
            Some(p) => world[p] * m,
            None => m,
        });
    }
    world
}
