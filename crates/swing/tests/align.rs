//! The alignment against a brute-force reference, and on curves like joint angles: identical,
//! stretched in one phase, offset on one dimension.

use swing::{
    align, align_ignoring_offsets, deviations, distance, AlignError, Alignment, Anchor, Difference,
    DtwOptions, Series, Side,
};

type Aligner = fn(Series, Series, &[Anchor], DtwOptions) -> Result<Alignment, AlignError>;

/// splitmix64: deterministic test data without a dependency.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in [0, 1).
    fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }

    fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }
}

/// Smooth curves like joint angles (degrees): per dimension an offset and three sinusoids, the
/// fastest moving about 2° per frame. `time(i)` gives the (warped) time of frame i.
fn curves(frames: usize, dims: usize, seed: u64, time: impl Fn(usize) -> f64) -> Vec<f64> {
    let mut rng = Rng(seed);
    let shapes: Vec<[f64; 7]> = (0..dims)
        .map(|_| {
            [
                rng.unit() * 120.0 - 60.0,
                10.0 + rng.unit() * 20.0,
                rng.unit() * 6.3,
                5.0 + rng.unit() * 10.0,
                rng.unit() * 6.3,
                2.0 + rng.unit() * 4.0,
                rng.unit() * 6.3,
            ]
        })
        .collect();
    let mut values = Vec::with_capacity(frames * dims);
    for i in 0..frames {
        let t = time(i) / 60.0;
        for s in &shapes {
            values.push(
                s[0] + s[1] * (t + s[2]).sin()
                    + s[3] * (2.3 * t + s[4]).sin()
                    + s[5] * (4.1 * t + s[6]).sin(),
            );
        }
    }
    values
}

fn series(values: &[f64], dims: usize) -> Series<'_> {
    Series::new(values, dims).expect("test series are valid")
}

fn options(window: Option<usize>, derivative: bool) -> DtwOptions {
    DtwOptions { window, derivative }
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-12 * a.abs().max(b.abs()).max(1.0)
}

/// DTW as its definition says, over the whole (n + 1) × (m + 1) matrix: the band is written
/// from dtaidistance's documented rule, not from the crate's code.
fn reference(trainee: &[f64], expert: &[f64], dims: usize, window: Option<usize>) -> f64 {
    let (n, m) = (trainee.len() / dims, expert.len() / dims);
    let w = window.unwrap_or(n.max(m)) as i64;
    let (n_i, m_i) = (n as i64, m as i64);
    let allowed = |i: i64, j: i64| i - j < w + (n_i - m_i).max(0) && j - i < w + (m_i - n_i).max(0);
    let mut d = vec![vec![f64::INFINITY; m + 1]; n + 1];
    d[0][0] = 0.0;
    for i in 1..=n {
        for j in 1..=m {
            if !allowed(i as i64 - 1, j as i64 - 1) {
                continue;
            }
            let cost: f64 = (0..dims)
                .map(|k| (trainee[(i - 1) * dims + k] - expert[(j - 1) * dims + k]).powi(2))
                .sum();
            d[i][j] = cost + d[i - 1][j - 1].min(d[i - 1][j]).min(d[i][j - 1]);
        }
    }
    d[n][m].sqrt()
}

/// Keogh & Pazzani's estimate, written out again for the reference.
fn slopes(values: &[f64], dims: usize) -> Vec<f64> {
    let n = values.len() / dims;
    let q = |i: usize, k: usize| values[i * dims + k];
    let mut out = vec![0.0; values.len()];
    for i in 0..n {
        for k in 0..dims {
            out[i * dims + k] = match n {
                1 => 0.0,
                2 => q(1, k) - q(0, k),
                _ => {
                    let c = i.clamp(1, n - 2);
                    ((q(c, k) - q(c - 1, k)) + (q(c + 1, k) - q(c - 1, k)) / 2.0) / 2.0
                }
            };
        }
    }
    out
}

fn path_cost(path: &[(usize, usize)], trainee: &[f64], expert: &[f64], dims: usize) -> f64 {
    path.iter()
        .map(|&(i, j)| {
            (0..dims)
                .map(|k| (trainee[i * dims + k] - expert[j * dims + k]).powi(2))
                .sum::<f64>()
        })
        .sum::<f64>()
        .sqrt()
}

#[test]
fn brute_force_reference_agrees_on_random_small_series() {
    let mut rng = Rng(7);
    for case in 0..600 {
        let dims = 1 + rng.below(4);
        let (n, m) = (
            1 + rng.below(14),
            1 + rng.below(if case % 5 == 0 { 40 } else { 14 }),
        );
        let window = match rng.below(4) {
            0 => None,
            _ => Some(1 + rng.below(6)),
        };
        let derivative = rng.below(3) == 0;
        // Small integers every third case, so that ties between paths are common.
        let mut value = |_| {
            if case % 3 == 0 {
                rng.below(3) as f64
            } else {
                rng.unit() * 10.0 - 5.0
            }
        };
        let t: Vec<f64> = (0..n * dims).map(&mut value).collect();
        let e: Vec<f64> = (0..m * dims).map(&mut value).collect();
        let (rt, re) = if derivative {
            (slopes(&t, dims), slopes(&e, dims))
        } else {
            (t.clone(), e.clone())
        };
        let expected = reference(&rt, &re, dims, window);
        let opts = options(window, derivative);
        let what =
            format!("case {case}: {n}×{m}×{dims}, window {window:?}, derivative {derivative}");

        let got = distance(series(&t, dims), series(&e, dims), opts).expect("valid input");
        assert!(
            close(got, expected),
            "{what}: distance {got} ≠ reference {expected}"
        );

        let alignment = align(series(&t, dims), series(&e, dims), &[], opts).expect("valid input");
        let pairs = alignment.path().pairs();
        assert_eq!(pairs.first(), Some(&(0, 0)), "{what}");
        assert_eq!(pairs.last(), Some(&(n - 1, m - 1)), "{what}");
        for w in pairs.windows(2) {
            let step = (w[1].0 - w[0].0, w[1].1 - w[0].1);
            assert!(
                matches!(step, (0, 1) | (1, 0) | (1, 1)),
                "{what}: step {w:?}"
            );
        }
        let w = window.unwrap_or(n.max(m)) as i64;
        for &(i, j) in pairs {
            let (i, j) = (i as i64, j as i64);
            assert!(
                i - j < w + (n as i64 - m as i64).max(0)
                    && j - i < w + (m as i64 - n as i64).max(0),
                "{what}"
            );
        }
        let along = path_cost(pairs, &rt, &re, dims);
        assert!(
            close(along, expected),
            "{what}: path costs {along}, best is {expected}"
        );
        assert!(close(alignment.distance(), expected), "{what}");
    }
}

#[test]
fn identical_series_have_distance_zero_and_the_identity_path() {
    // With a constant stretch too, where every pairing in it costs nothing: still the diagonal.
    let mut values = curves(240, 12, 1, |i| i as f64);
    let still = values[100 * 12..101 * 12].to_vec();
    for i in 101..130 {
        values[i * 12..(i + 1) * 12].copy_from_slice(&still);
    }
    let s = series(&values, 12);
    for opts in [
        options(None, false),
        options(Some(5), false),
        options(Some(1), false),
        options(None, true),
    ] {
        assert_eq!(distance(s, s, opts), Ok(0.0), "{opts:?}");
        let alignment = align(s, s, &[], opts).expect("valid");
        assert_eq!(alignment.distance(), 0.0);
        let identity: Vec<_> = (0..240).map(|i| (i, i)).collect();
        assert_eq!(alignment.path().pairs(), identity.as_slice(), "{opts:?}");
        let map = alignment.frame_map();
        for dev in deviations(s, s, &map, Difference::Degrees).expect("same shapes") {
            assert_eq!((dev.rms, dev.max), (0.0, 0.0));
        }
    }
}

#[test]
fn banded_equals_unbanded_when_the_band_is_wide() {
    let t = curves(300, 20, 2, |i| {
        i as f64 * 0.9 + 8.0 * (i as f64 / 50.0).sin()
    });
    let e = curves(270, 20, 2, |i| i as f64);
    let (t, e) = (series(&t, 20), series(&e, 20));
    let unbanded = distance(t, e, options(None, false)).expect("valid");
    let unbanded_path = align(t, e, &[], options(None, false)).expect("valid");
    for window in [300, 301, 1000] {
        assert_eq!(
            distance(t, e, options(Some(window), false)),
            Ok(unbanded),
            "window {window}"
        );
        let banded = align(t, e, &[], options(Some(window), false)).expect("valid");
        assert_eq!(banded.path(), unbanded_path.path());
    }
    // Narrower, but still holding the best path: the same distance; too narrow: a larger one.
    let widest_step = unbanded_path
        .path()
        .pairs()
        .iter()
        .map(|&(i, j)| i.abs_diff(j))
        .max()
        .unwrap_or(0);
    let holding = widest_step + 1;
    assert_eq!(distance(t, e, options(Some(holding), false)), Ok(unbanded));
    assert!(distance(t, e, options(Some(2), false)).expect("valid") > unbanded * 1.01);
}

#[test]
fn a_phase_stretched_by_1_3_is_recovered_by_the_piecewise_path() {
    // The expert's frames 100..200 take 130 frames in the trainee's copy; the rest is unchanged.
    let warp = |i: usize| match i {
        0..=100 => i as f64,
        101..=230 => 100.0 + (i - 100) as f64 / 1.3,
        _ => i as f64 - 30.0,
    };
    let dims = 54;
    let expert_values = curves(320, dims, 3, |i| i as f64);
    // And the same copy with dimension 17 held 10° off.
    let trainee_values = curves(350, dims, 3, warp);
    let mut offset_values = trainee_values.clone();
    for frame in offset_values.chunks_exact_mut(dims) {
        frame[17] += 10.0;
    }
    let expert = series(&expert_values, dims);
    let anchors = [
        Anchor {
            trainee: 100,
            expert: 100,
        },
        Anchor {
            trainee: 230,
            expert: 200,
        },
    ];
    // Not derivative DTW: a stretched copy's slopes are 1/1.3 of the expert's, so matching slopes
    // is not matching phases (it maps up to 0.9 frame off here).
    let cases: [(&str, Aligner, &[f64], f64); 3] = [
        ("align", align, &trainee_values, 0.0),
        (
            "align_ignoring_offsets",
            align_ignoring_offsets,
            &trainee_values,
            0.0,
        ),
        (
            "align_ignoring_offsets, offset",
            align_ignoring_offsets,
            &offset_values,
            10.0,
        ),
    ];
    for (name, aligner, values, offset) in cases {
        let trainee = series(values, dims);
        for opts in [options(Some(40), false), options(None, false)] {
            let alignment = aligner(trainee, expert, &anchors, opts).expect("valid");
            let pairs = alignment.path().pairs();
            assert!(pairs.contains(&(100, 100)) && pairs.contains(&(230, 200)));
            let map = alignment.frame_map();
            for i in 0..350 {
                let error = (map.expert_frame(i as f64) - warp(i)).abs();
                // Whole-frame matches alone would be up to 0.46 frame off (0.57° here).
                assert!(
                    error < 0.15,
                    "{name} {opts:?}: trainee frame {i} mapped off by {error} frames"
                );
            }
            let devs = deviations(trainee, expert, &map, Difference::Degrees).expect("same shapes");
            for (d, dev) in devs.iter().enumerate() {
                let expected = if d == 17 { offset } else { 0.0 };
                assert!(
                    (dev.max - expected).abs() < 0.5 && (dev.mean - expected).abs() < 0.5,
                    "{name} {opts:?}: dimension {d}: {dev:?}"
                );
            }
        }
    }
}

#[test]
fn an_offset_on_one_dimension_shows_on_that_dimension_alone() {
    let dims = 54;
    let expert_values = curves(400, dims, 4, |i| i as f64);
    let mut trainee_values = expert_values.clone();
    for frame in trainee_values.chunks_exact_mut(dims) {
        frame[17] += 10.0;
    }
    let (trainee, expert) = (series(&trainee_values, dims), series(&expert_values, dims));
    // DTW of the values trades part of the offset for a shift in time where dimension 17 moves
    // fast and the others slowly: the other dimensions then show deviations that are not there.
    let map = align(trainee, expert, &[], DtwOptions::default())
        .expect("valid")
        .frame_map();
    let devs = deviations(trainee, expert, &map, Difference::Degrees).expect("same shapes");
    assert!(devs[0].max > 0.5, "the premise: {:?}", devs[0]);
    // Slopes have no offset; and removing the offsets found along the path settles on the
    // identity.
    let cases: [(Aligner, DtwOptions); 4] = [
        (align, options(None, true)),
        (align, options(Some(100), true)),
        (align_ignoring_offsets, options(None, false)),
        (align_ignoring_offsets, options(Some(100), false)),
    ];
    for (aligner, opts) in cases {
        let map = aligner(trainee, expert, &[], opts)
            .expect("valid")
            .frame_map();
        let devs = deviations(trainee, expert, &map, Difference::Degrees).expect("same shapes");
        for (d, dev) in devs.iter().enumerate() {
            if d == 17 {
                assert!(
                    (dev.rms - 10.0).abs() < 1e-9
                        && (dev.max - 10.0).abs() < 1e-9
                        && (dev.mean - 10.0).abs() < 1e-9,
                    "{opts:?}: {dev:?}"
                );
            } else {
                assert!(dev.max < 1e-9, "{opts:?}: dimension {d}: {dev:?}");
            }
        }
    }
}

#[test]
fn angles_wrap_round_the_circle() {
    // The trainee's angle is the expert's + 10°, written in (−180°, 180°]: it jumps where the
    // expert's passes 170°, and is 10° away all the same.
    let expert_values: Vec<f64> = (0..100).map(|i| 150.0 + i as f64 * 0.4).collect();
    let trainee_values: Vec<f64> = expert_values
        .iter()
        .map(|v| {
            if v + 10.0 > 180.0 {
                v + 10.0 - 360.0
            } else {
                v + 10.0
            }
        })
        .collect();
    let expert = series(&expert_values, 1);
    let map = align(expert, expert, &[], DtwOptions::default())
        .expect("valid")
        .frame_map();
    let dev = deviations(
        series(&trainee_values, 1),
        expert,
        &map,
        Difference::Degrees,
    )
    .expect("same shapes");
    assert!(
        (dev[0].max - 10.0).abs() < 1e-9 && (dev[0].rms - 10.0).abs() < 1e-9,
        "{dev:?}"
    );
    let plain = deviations(series(&trainee_values, 1), expert, &map, Difference::Plain)
        .expect("same shapes");
    assert!(plain[0].max > 340.0);
}

#[test]
fn the_largest_deviation_is_found_where_it_is() {
    let expert_values = curves(120, 3, 5, |i| i as f64);
    let mut trainee_values = expert_values.clone();
    trainee_values[77 * 3 + 1] += 4.0;
    let (trainee, expert) = (series(&trainee_values, 3), series(&expert_values, 3));
    // The identity map (the expert against itself), so the spike is not warped around.
    let map = align(expert, expert, &[], DtwOptions::default())
        .expect("valid")
        .frame_map();
    let devs = deviations(trainee, expert, &map, Difference::Plain).expect("same shapes");
    assert_eq!(devs[1].max_at_trainee_frame, 77);
    assert!((devs[1].max - 4.0).abs() < 1e-9);
    assert!((devs[1].rms - (16.0f64 / 120.0).sqrt()).abs() < 1e-9);
}

#[test]
fn short_series_and_unequal_lengths() {
    let one = [3.0, 4.0];
    let many = [0.0, 0.0, 3.0, 4.0, 6.0, 8.0];
    let (one, many) = (series(&one, 2), series(&many, 2));
    // One frame against three: it matches all of them; costs 25 + 0 + 25.
    assert!(close(
        distance(one, many, DtwOptions::default()).expect("valid"),
        50f64.sqrt()
    ));
    assert!(close(
        distance(many, one, options(Some(1), false)).expect("valid"),
        50f64.sqrt()
    ));
    let alignment = align(one, many, &[], DtwOptions::default()).expect("valid");
    assert_eq!(alignment.path().pairs(), &[(0, 0), (0, 1), (0, 2)]);
    assert_eq!(distance(one, one, DtwOptions::default()), Ok(0.0));
    assert_eq!(
        align(one, one, &[], options(None, true))
            .expect("valid")
            .path()
            .pairs(),
        &[(0, 0)]
    );
}

#[test]
fn bad_input_is_refused_with_what_was_wrong() {
    let empty = series(&[], 2);
    let two = [1.0, 2.0, 3.0, 4.0];
    let two = series(&two, 2);
    let opts = DtwOptions::default();
    assert_eq!(
        distance(empty, two, opts),
        Err(AlignError::Empty(Side::Trainee))
    );
    assert_eq!(
        distance(two, empty, opts).map(|_| ()),
        Err(AlignError::Empty(Side::Expert))
    );
    assert!(matches!(
        align(empty, empty, &[], opts),
        Err(AlignError::Empty(Side::Trainee))
    ));
    let three_dims = series(&[1.0, 2.0, 3.0], 3);
    assert_eq!(
        distance(two, three_dims, opts),
        Err(AlignError::DimensionMismatch {
            trainee: 2,
            expert: 3
        })
    );
    assert_eq!(
        distance(two, two, options(Some(0), false)),
        Err(AlignError::ZeroWindow)
    );
    let huge = [1e200, -1e200];
    assert_eq!(
        distance(series(&huge, 1), series(&[0.0], 1), opts),
        Err(AlignError::Overflow)
    );
    assert!(matches!(
        align(
            two,
            two,
            &[Anchor {
                trainee: 1,
                expert: 2
            }],
            opts
        ),
        Err(AlignError::AnchorOutOfRange {
            index: 0,
            expert: 2,
            expert_frames: 2,
            ..
        })
    ));
    let four = series(&[0.0, 1.0, 2.0, 3.0], 1);
    let backwards = [
        Anchor {
            trainee: 1,
            expert: 2,
        },
        Anchor {
            trainee: 2,
            expert: 1,
        },
    ];
    assert!(matches!(
        align(four, four, &backwards, opts),
        Err(AlignError::AnchorOrder { index: 1, .. })
    ));
    let map = align(four, four, &[], opts).expect("valid").frame_map();
    let five = series(&[0.0, 1.0, 2.0, 3.0, 4.0], 1);
    assert_eq!(
        deviations(five, four, &map, Difference::Plain),
        Err(AlignError::FrameCount {
            side: Side::Trainee,
            expected: 4,
            found: 5
        })
    );
    let message = AlignError::NotFinite {
        frame: 3,
        dim: 1,
        value: f64::NAN,
    }
    .to_string();
    assert_eq!(message, "frame 3, dimension 1: NaN is not a finite number");
}

#[test]
fn derivative_dtw_ignores_offsets() {
    let expert_values = curves(150, 6, 6, |i| i as f64);
    let trainee_values: Vec<f64> = expert_values.iter().map(|v| v + 25.0).collect();
    let (trainee, expert) = (series(&trainee_values, 6), series(&expert_values, 6));
    assert!(distance(trainee, expert, options(None, false)).expect("valid") > 100.0);
    let d = distance(trainee, expert, options(None, true)).expect("valid");
    assert!(d < 1e-9, "{d}");
    let identity: Vec<_> = (0..150).map(|i| (i, i)).collect();
    assert_eq!(
        align(trainee, expert, &[], options(None, true))
            .expect("valid")
            .path()
            .pairs(),
        identity.as_slice()
    );
}
