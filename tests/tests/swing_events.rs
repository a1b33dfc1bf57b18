//! Swing events, tempo and metrics read from the golf captures, against hand labels.

use std::path::Path;

/// Retargets a capture onto the default body and measures it.
fn measured(path: &Path) -> swing::Features {
    let bvh = mocap::read_file(path).expect("the fixture reads");
    let map = mocap::JointMap::detect(bvh.skeleton()).expect("the fixture's joints map");
    let body = body::Body::new(body::Profile::default().size);
    let clip = mocap::retarget(&bvh, map, &body, "swing")
        .expect("the fixture retargets")
        .clip;
    swing::Features::measure(&clip, &body).expect("a capture has a rate")
}

/// Hand labels, made by printing every frame's hand height (world y of the hands' middle), hand
/// speed and the lead arm's rise (shoulder to wrist) and reading the curves: address where the
/// hands are slowest just before they start to speed up for good, takeaway where they are
/// clearly under way (about 2 units/s), mid-backswing / mid-downswing where the lead arm's rise
/// crosses 0, top where the hands pause at their highest, impact at the bottom of the hands' arc,
/// finish where they stop high after the follow-through.
const LABELS: [(&str, [usize; 7]); 2] = [
    (
        "mocap/cmu-64_04-golf-swing.bvh",
        // Read again once the retarget aimed CMU's chest at Neck1 (Neck sits on Spine1): the
        // arms hang from the chest, so the hands' curves moved by a few frames.
        [107, 121, 166, 210, 247, 266, 326],
    ),
    (
        "mocap/cmu-64_01-golf-swing-daz-skeleton.bvh",
        [133, 155, 201, 257, 311, 333, 406],
    ),
];

#[test]
fn events_on_the_golf_captures_are_within_3_frames_of_hand_labels() {
    for (name, labels) in LABELS {
        let Some(path) = e2e::fixture(name) else {
            return;
        };
        let features = measured(&path);
        let events = swing::Events::detect(&features).expect("a golf swing");
        for ((event, frame), label) in events.named().into_iter().zip(labels) {
            assert!(
                frame.abs_diff(label) <= 3,
                "{name}: {event} at frame {frame}, labelled {label}"
            );
        }
    }
}

#[test]
fn a_walk_is_not_a_swing() {
    let Some(path) = e2e::fixture("mocap/cmu-07_01-walk.bvh") else {
        return;
    };
    let error = swing::Events::detect(&measured(&path)).expect_err("a walk has no swing events");
    assert!(
        error.to_string().starts_with("not a golf swing: "),
        "{error}"
    );
}

#[test]
fn tempo_and_metrics_of_a_right_handed_swing() {
    let Some(path) = e2e::fixture("mocap/cmu-64_01-golf-swing-daz-skeleton.bvh") else {
        return;
    };
    let features = measured(&path);
    let events = swing::Events::detect(&features).expect("a golf swing");
    let lead = swing::lead_side(&features, events.address, events.top);
    assert_eq!(
        lead,
        swing::Lead::Left,
        "the capture is a right-handed golfer"
    );
    let tempo = swing::Tempo::of(&features, &events);
    let frames = |a: usize, b: usize| (b - a) as f64 / 120.0;
    assert!((tempo.backswing_s - frames(events.address, events.top)).abs() < 1e-12);
    assert!((tempo.downswing_s - frames(events.top, events.impact)).abs() < 1e-12);
    assert!((tempo.ratio - tempo.backswing_s / tempo.downswing_s).abs() < 1e-12);
    let metric = |name: &str| {
        swing::metrics(&features, &events, lead)
            .into_iter()
            .find(|m| m.name == name)
            .unwrap_or_else(|| panic!("no metric {name}"))
            .value
    };
    // A right-handed swing turns the hips and more so the chest to the trail side at the top,
    // and opens the hips to the target at impact.
    assert!(metric("pelvis_turn_top") > 20.0);
    assert!(metric("thorax_turn_top") > metric("pelvis_turn_top"));
    assert!(
        (metric("x_factor_top") - (metric("thorax_turn_top") - metric("pelvis_turn_top"))).abs()
            < 1e-9
    );
    assert!(metric("pelvis_turn_impact") < 0.0);
    assert!(metric("x_factor_stretch") >= 0.0);
    assert!((10.0..60.0).contains(&metric("spine_bend_address")));
}
