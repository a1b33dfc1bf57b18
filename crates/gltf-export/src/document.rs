//! The glTF document: nodes, mesh, material, skin and animation over one buffer.

use crate::buffer::{floats, joint_indices, triangle_indices, Buffer};
use crate::check::Checked;
use crate::{ExportError, Scene, Values};
use gltf_json::accessor::Type;
use gltf_json::animation::{Channel, Interpolation, Property, Sampler, Target};
use gltf_json::buffer::Target as BufferTarget;
use gltf_json::mesh::{Mode, Primitive, Semantic};
use gltf_json::scene::UnitQuaternion;
use gltf_json::validation::Checked::Valid;
use gltf_json::{material, Index, Root};
use std::collections::BTreeMap;

/// The document and the bytes of its one buffer (not yet referenced: the container does that).
pub(crate) fn build(scene: &Scene, checked: &Checked) -> Result<(Root, Vec<u8>), ExportError> {
    let mut root = Root {
        asset: gltf_json::Asset {
            generator: Some(format!(
                "mannequin gltf-export {}",
                env!("CARGO_PKG_VERSION")
            )),
            ..Default::default()
        },
        ..Default::default()
    };
    let mut buffer = Buffer::default();

    // Node i is joint i.
    for (i, joint) in scene.joints.iter().enumerate() {
        let children: Vec<_> = scene
            .joints
            .iter()
            .enumerate()
            .filter(|(_, j)| j.parent == Some(i))
            .map(|(c, _)| Index::new(c as u32))
            .collect();
        root.push(gltf_json::Node {
            name: Some(joint.name.clone()),
            translation: Some(joint.translation),
            rotation: Some(UnitQuaternion(checked.rest_rotations[i])),
            children: (!children.is_empty()).then_some(children),
            ..Default::default()
        });
    }

    let mesh = &scene.mesh;
    let positions = buffer.push(
        &mut root,
        floats(
            mesh.positions,
            Type::Vec3,
            Some(BufferTarget::ArrayBuffer),
            true,
        ),
    );
    let normals = buffer.push(
        &mut root,
        floats(
            &checked.normals,
            Type::Vec3,
            Some(BufferTarget::ArrayBuffer),
            false,
        ),
    );
    let joints = buffer.push(&mut root, joint_indices(&checked.joints));
    let weights = buffer.push(
        &mut root,
        floats(
            &checked.weights,
            Type::Vec4,
            Some(BufferTarget::ArrayBuffer),
            false,
        ),
    );
    let indices = buffer.push(&mut root, triangle_indices(mesh.indices));
    let material = root.push(gltf_json::Material {
        name: Some(scene.name.to_string()),
        pbr_metallic_roughness: material::PbrMetallicRoughness {
            base_color_factor: material::PbrBaseColorFactor(scene.colour),
            metallic_factor: material::StrengthFactor(0.0),
            roughness_factor: material::StrengthFactor(0.8),
            ..Default::default()
        },
        ..Default::default()
    });
    let mut attributes = BTreeMap::from([
        (Valid(Semantic::Positions), positions),
        (Valid(Semantic::Normals), normals),
        (Valid(Semantic::Joints(0)), joints),
        (Valid(Semantic::Weights(0)), weights),
    ]);
    if let Some(colours) = mesh.colours {
        let colours = buffer.push(
            &mut root,
            floats(colours, Type::Vec4, Some(BufferTarget::ArrayBuffer), false),
        );
        attributes.insert(Valid(Semantic::Colors(0)), colours);
    }
    let mesh_index = root.push(gltf_json::Mesh {
        name: Some(scene.name.to_string()),
        primitives: vec![Primitive {
            attributes,
            indices: Some(indices),
            material: Some(material),
            mode: Valid(Mode::Triangles),
            targets: None,
            extensions: None,
            extras: Default::default(),
        }],
        weights: None,
        extensions: None,
        extras: Default::default(),
    });

    let inverse_bind = buffer.push(
        &mut root,
        floats(&checked.inverse_bind, Type::Mat4, None, false),
    );
    // Joints share one root when exactly one has no parent; it is then the skeleton.
    let roots: Vec<u32> = (0..scene.joints.len() as u32)
        .filter(|&i| scene.joints[i as usize].parent.is_none())
        .collect();
    let skin = root.push(gltf_json::Skin {
        name: Some(scene.name.to_string()),
        inverse_bind_matrices: Some(inverse_bind),
        joints: (0..scene.joints.len() as u32).map(Index::new).collect(),
        skeleton: (roots.len() == 1).then(|| Index::new(roots[0])),
        extensions: None,
        extras: Default::default(),
    });
    // The skinned mesh's node sits at the scene's root with no transform of its own: the
    // joints alone place its vertices.
    let mesh_node = root.push(gltf_json::Node {
        name: Some(scene.name.to_string()),
        mesh: Some(mesh_index),
        skin: Some(skin),
        ..Default::default()
    });
    let mut scene_nodes: Vec<_> = roots.iter().map(|&i| Index::new(i)).collect();
    scene_nodes.push(mesh_node);
    let scene_index = root.push(gltf_json::Scene {
        name: Some(scene.name.to_string()),
        nodes: scene_nodes,
        extensions: None,
        extras: Default::default(),
    });
    root.scene = Some(scene_index);

    if let Some(animation) = scene.animation {
        add_animation(&mut root, &mut buffer, animation, &checked.channels);
    }
    root.push(gltf_json::Buffer {
        byte_length: buffer.bytes.len().into(),
        name: None,
        uri: None,
        extensions: None,
        extras: Default::default(),
    });
    Ok((root, buffer.bytes))
}

fn add_animation(
    root: &mut Root,
    buffer: &mut Buffer,
    animation: &crate::Animation,
    channels: &[Values],
) {
    // Times from the frame count, never accumulated: frame i at i / rate.
    let times: Vec<[f32; 1]> = (0..animation.frame_count)
        .map(|i| [(i as f64 / f64::from(animation.frame_rate)) as f32])
        .collect();
    let input = buffer.push(root, floats(&times, Type::Scalar, None, true));
    let mut samplers = Vec::with_capacity(channels.len());
    let mut targets = Vec::with_capacity(channels.len());
    for (channel, values) in animation.channels.iter().zip(channels) {
        let (output, property) = match values {
            Values::Translation(v) => (
                buffer.push(root, floats(v, Type::Vec3, None, false)),
                Property::Translation,
            ),
            Values::Rotation(v) => (
                buffer.push(root, floats(v, Type::Vec4, None, false)),
                Property::Rotation,
            ),
        };
        let sampler = Index::push(
            &mut samplers,
            Sampler {
                input,
                interpolation: Valid(Interpolation::Linear),
                output,
                extensions: None,
                extras: Default::default(),
            },
        );
        targets.push(Channel {
            sampler,
            target: Target {
                node: Index::new(channel.joint as u32),
                path: Valid(property),
                extensions: None,
                extras: Default::default(),
            },
            extensions: None,
            extras: Default::default(),
        });
    }
    root.push(gltf_json::Animation {
        name: Some(animation.name.clone()),
        channels: targets,
        samplers,
        extensions: None,
        extras: Default::default(),
    });
}
