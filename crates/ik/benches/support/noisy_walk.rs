//! The trial the IK benches solve: the seed's walk (160 frames at 20 a second) on a body,
//! virtual markers of a set with a cheap deterministic jitter of ±5 mm per coordinate.

use animation::Clip;
use body::{Body, Ground, PosedBody};
use glam::Vec3;
use markers::{MarkerSet, Markers};

/// `seed` picks the jitter: different seeds give different trials of the same walk.
pub fn noisy_walk(body: &Body, set: &MarkerSet, seed: u64) -> Markers {
    let clip = Clip::seed_walk();
    let posed: Vec<PosedBody> = (0..clip.frame_count(20, 1))
        .map(|f| {
            let mut out = PosedBody::default();
            body.pose_into_grounded(&clip.sample_frame(f, 20), Ground::Capture, &mut out);
            out
        })
        .collect();
    let clean = set.place(body).record(&posed, 20.0);
    let mut state = 0x9e37_79b9_7f4a_7c15u64 ^ seed;
    let mut jitter = || {
        state = state
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1);
        ((state >> 40) as f32 / (1u64 << 24) as f32 - 0.5) * 0.01
    };
    let positions = (0..clean.frame_count())
        .flat_map(|f| clean.frame(f).to_vec())
        .map(|p| p + Vec3::new(jitter(), jitter(), jitter()))
        .collect();
    Markers::new(clean.names.clone(), 20.0, clean.times.clone(), positions)
}
