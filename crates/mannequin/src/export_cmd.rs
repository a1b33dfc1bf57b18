//! `mannequin export`: the person's body as a skinned mesh, its skeleton and the motion, as a
//! glTF 2.0 file (`.glb`, or `.gltf` with the buffer embedded) for Blender, three.js and other
//! tools. Axes and units are ours, which are glTF's: +y up, facing +z, left +x, the body's units
//! (metres for a measured person). See docs/export.md.

use crate::look::Look;
use crate::motion::{Motion, MotionArgs};
use crate::output::{check_target, write_file, Existing};
use animation::{Repeat, MAX_FRAMES_PER_PLAY};
use anyhow::{bail, Context as _};
use body::{Body, Part, PosedBody};
use glam::{Affine3A, Quat};
use gltf_export::{Animation, Channel, Container, Joint, Mesh, Scene, Values};
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct ExportArgs {
    #[command(flatten)]
    pub motion: MotionArgs,
    /// Where to write: FILE.glb (binary) or FILE.gltf (JSON with the buffer embedded). An
    /// existing file is kept unless --overwrite.
    #[arg(long, value_name = "FILE")]
    pub out: PathBuf,
    /// The surface: the smooth skin or the mannequin's boxes and spheres.
    #[arg(long, value_enum, default_value = "skin")]
    pub look: Look,
    /// Frames per clip second for keyframes (a capture keeps its own rate).
    #[arg(long, default_value_t = 20, value_parser = clap::value_parser!(u32).range(1..=1000))]
    pub frames: u32,
    /// Replace FILE if it exists.
    #[arg(long)]
    pub overwrite: bool,
}

pub fn run(args: ExportArgs) -> anyhow::Result<()> {
    let existing = Existing::replaced_if(args.overwrite);
    check_target(&args.out, existing)?;
    let container = args
        .out
        .extension()
        .and_then(|e| e.to_str())
        .and_then(Container::from_extension)
        .with_context(|| {
            format!(
                "{}: expected an output ending in .glb or .gltf",
                args.out.display()
            )
        })?;
    let motion = Motion::load(&args.motion, args.frames)?;
    let rate = motion.frames_per_second(args.frames);
    let frame_count = play_frames(&motion, rate);
    if frame_count > MAX_FRAMES_PER_PLAY {
        bail!("{frame_count} frames at {rate} per second; one file holds at most {MAX_FRAMES_PER_PLAY}");
    }
    let mesh = args.look.mesh(&motion.body);
    let bind = skin::bind_pose(&motion.body);
    let colours = args.look.vertex_colours(&mesh);
    let joints = skeleton(&motion.body);
    let animation = sample(&motion, rate, frame_count, |posed| {
        args.look.ground(&mesh, &bind, motion.ground, posed)
    });
    let scene = Scene {
        name: &motion.profile.name,
        mesh: Mesh {
            positions: &mesh.positions,
            normals: &mesh.normals,
            indices: &mesh.indices,
            joints: &mesh.joints,
            weights: &mesh.weights,
            colours: colours.as_deref(),
        },
        joints: &joints,
        animation: Some(&animation),
        colour: args.look.colour(),
    };
    let bytes = gltf_export::export(&scene, container)
        .with_context(|| format!("{}: exporting", args.out.display()))?;
    write_file(&args.out, &bytes, existing)?;
    tracing::info!(
        "{}: {} triangles, {} joints, {} frames at {rate} per second",
        args.out.display(),
        mesh.triangle_count(),
        joints.len(),
        frame_count
    );
    Ok(())
}

/// One play: a capture's every frame; a loop's period and its closing frame (the first again),
/// so a viewer that repeats the animation plays the cycle seamlessly.
fn play_frames(motion: &Motion, rate: u32) -> u64 {
    let frames = motion.clip.frame_count(rate, 1);
    match motion.clip.repeat {
        Repeat::Loop => frames + 1,
        Repeat::Once => frames,
    }
}

/// Joint `i` is part `Part::ALL[i]` (the skin's joint numbering), at rest in the bind pose.
fn skeleton(body: &Body) -> Vec<Joint> {
    let bind = skin::bind_pose(body);
    Part::ALL
        .iter()
        .map(|&part| {
            let (translation, rotation) = local(&bind, part);
            Joint {
                name: part.name().to_string(),
                parent: part.parent().map(Part::index),
                translation: translation.to_array(),
                rotation: rotation.to_array(),
            }
        })
        .collect()
}

/// The motion's frames: the root's translation and every part's rotation, local to its parent;
/// `place` grounds each posed frame as the look stands.
fn sample(
    motion: &Motion,
    rate: u32,
    frame_count: u64,
    place: impl Fn(&mut PosedBody),
) -> Animation {
    let mut translations = Vec::with_capacity(frame_count as usize);
    let mut rotations = vec![Vec::with_capacity(frame_count as usize); Part::ALL.len()];
    let mut posed = PosedBody::default();
    for frame in 0..frame_count {
        motion.pose_into(frame, rate, &mut posed);
        place(&mut posed);
        translations.push(posed.joint_position(Part::Base).to_array());
        for part in Part::ALL {
            rotations[part.index()].push(local(&posed, part).1.to_array());
        }
    }
    let mut channels = vec![Channel {
        joint: Part::Base.index(),
        values: Values::Translation(translations),
    }];
    channels.extend(
        rotations
            .into_iter()
            .enumerate()
            .map(|(joint, values)| Channel {
                joint,
                values: Values::Rotation(values),
            }),
    );
    Animation {
        name: motion.clip.name.clone(),
        frame_rate: rate as f32,
        frame_count: frame_count as usize,
        channels,
    }
}

/// A part's frame relative to its parent's (the base's to the world): translation and rotation.
fn local(posed: &PosedBody, part: Part) -> (glam::Vec3, Quat) {
    let world = posed.parts[part.index()];
    let relative = match part.parent() {
        Some(parent) => posed.parts[parent.index()].inverse() * world,
        None => world,
    };
    let relative: Affine3A = relative;
    (
        relative.translation.into(),
        Quat::from_mat3a(&relative.matrix3).normalize(),
    )
}
