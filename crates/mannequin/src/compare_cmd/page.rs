//! The report's numbers, gathered from both sides and their alignment.

use animation::clip_file::articulation_name;
use body::{Axis, Part, PART_COUNT};
use swing::{Deviation, FrameMap};

use super::Side;
use crate::report::{
    CurvePair, DeviationRow, EventRow, HeatMap, MetricRow, Peak, Report, Sequence, SideInfo,
};

/// Joint curves shown beside the coaching ones: the joints and axes that deviate most.
const WORST_JOINT_CURVES: usize = 6;
/// The kinematic sequence is drawn from this long before the top to after impact, seconds.
const SEQUENCE_LEAD_IN_S: f64 = 0.15;
const SEQUENCE_FOLLOW_S: f64 = 0.25;

pub struct Inputs<'a> {
    pub trainee: &'a Side,
    pub expert: &'a Side,
    pub trainee_file: String,
    pub expert_file: String,
    pub map: &'a FrameMap,
    pub deviations: &'a [Deviation],
    pub heat_map: Result<HeatMap, String>,
}

pub fn report(inputs: Inputs) -> Report {
    let Inputs {
        trainee,
        expert,
        map,
        deviations,
        ..
    } = inputs;
    let trainee_curves = swing::curves(&trainee.features, &trainee.events, trainee.lead);
    let expert_curves = swing::curves(&expert.features, &expert.events, expert.lead);
    let times_s: Vec<f64> = (0..trainee.features.len())
        .map(|i| trainee.features.seconds(i as f64))
        .collect();
    let aligned = |values: &[f64], wrap: bool| -> Vec<f64> {
        (0..trainee.features.len())
            .map(|i| sample(values, map.expert_frame(i as f64), wrap))
            .collect()
    };
    let mut curves: Vec<CurvePair> = trainee_curves
        .iter()
        .zip(&expert_curves)
        .map(|(t, e)| CurvePair {
            title: t.name.replace('_', " "),
            unit: t.unit,
            times_s: times_s.clone(),
            trainee: t.values.clone(),
            expert: aligned(&e.values, false),
        })
        .collect();
    let rows = deviation_rows(deviations, trainee);
    let dims = PART_COUNT * 3;
    for row in rows.iter().take(WORST_JOINT_CURVES) {
        let d = row.dimension;
        let column = |side: &Side| -> Vec<f64> {
            side.angles.iter().skip(d).step_by(dims).copied().collect()
        };
        curves.push(CurvePair {
            title: format!(
                "{} {} (RMS deviation {:.1}°)",
                row.row.joint, row.row.axis, row.row.rms_deg
            ),
            unit: "deg",
            times_s: times_s.clone(),
            trainee: column(trainee),
            expert: aligned(&column(expert), true),
        });
    }
    Report {
        trainee: side_info("trainee", inputs.trainee_file, trainee),
        expert: side_info("expert", inputs.expert_file, expert),
        events: trainee
            .events
            .named()
            .iter()
            .zip(expert.events.named())
            .map(|(&(name, t), (_, e))| EventRow {
                name,
                trainee_frame: t,
                trainee_s: trainee.features.seconds(t as f64),
                expert_frame: e,
                expert_s: expert.features.seconds(e as f64),
            })
            .collect(),
        metrics: swing::metrics(&trainee.features, &trainee.events, trainee.lead)
            .into_iter()
            .zip(swing::metrics(
                &expert.features,
                &expert.events,
                expert.lead,
            ))
            .map(|(t, e)| MetricRow {
                name: t.name,
                unit: t.unit,
                trainee: t.value,
                expert: e.value,
            })
            .collect(),
        curves,
        sequences: [sequence("trainee", trainee), sequence("expert", expert)],
        deviations: rows.into_iter().map(|r| r.row).collect(),
        heat_map: inputs.heat_map,
    }
}

/// Each part's deviation over the swing: the RMS of its joint's three axes.
pub fn part_deviations(deviations: &[Deviation]) -> [f64; PART_COUNT] {
    std::array::from_fn(|part| {
        let axes = &deviations[part * 3..part * 3 + 3];
        (axes.iter().map(|d| d.rms * d.rms).sum::<f64>() / 3.0).sqrt()
    })
}

fn side_info(role: &'static str, file: String, side: &Side) -> SideInfo {
    let tempo = swing::Tempo::of(&side.features, &side.events);
    SideInfo {
        role,
        file,
        frames: side.features.len(),
        frame_rate: side.features.frame_rate,
        lead: match side.lead {
            swing::Lead::Left => "left",
            swing::Lead::Right => "right",
        },
        backswing_s: tempo.backswing_s,
        downswing_s: tempo.downswing_s,
        tempo_ratio: tempo.ratio,
    }
}

struct RankedRow {
    dimension: usize,
    row: DeviationRow,
}

fn deviation_rows(deviations: &[Deviation], trainee: &Side) -> Vec<RankedRow> {
    let mut rows: Vec<RankedRow> = Part::ALL
        .into_iter()
        .flat_map(|part| Axis::ALL.into_iter().map(move |axis| (part, axis)))
        .map(|(part, axis)| {
            let dimension = part.index() * 3 + axis.index();
            let d = &deviations[dimension];
            RankedRow {
                dimension,
                row: DeviationRow {
                    joint: articulation_name(part).to_string(),
                    axis: axis.name(),
                    rms_deg: d.rms,
                    max_deg: d.max,
                    max_at_s: trainee.features.seconds(d.max_at_trainee_frame as f64),
                },
            }
        })
        .collect();
    rows.sort_by(|a, b| b.row.rms_deg.total_cmp(&a.row.rms_deg));
    rows
}

fn sequence(role: &'static str, side: &Side) -> Sequence {
    let features = &side.features;
    let events = &side.events;
    let frames_of = |seconds: f64| (seconds * f64::from(features.frame_rate)).round() as usize;
    let first = events.top.saturating_sub(frames_of(SEQUENCE_LEAD_IN_S));
    let end = (events.impact + frames_of(SEQUENCE_FOLLOW_S)).min(features.len());
    let window = first..end.max(first + 1).min(features.len());
    let speeds = swing::segment_speeds(features, side.lead);
    Sequence {
        role,
        times_s: window.clone().map(|i| features.seconds(i as f64)).collect(),
        speeds: swing::SEQUENCE
            .iter()
            .zip(&speeds)
            .map(|(&segment, values)| (segment, values[window.clone()].to_vec()))
            .collect(),
        peaks: swing::kinematic_sequence(features, events, side.lead)
            .into_iter()
            .map(|p| Peak {
                segment: p.segment,
                time_s: features.seconds(p.frame as f64),
                deg_per_s: p.deg_per_s,
                ms_from_impact: p.ms_from_impact,
            })
            .collect(),
        events: vec![
            ("top", features.seconds(events.top as f64)),
            ("impact", features.seconds(events.impact as f64)),
        ],
    }
}

/// `values` at a fractional frame, linear between frames (angles in degrees the short way
/// round when `wrap`), held at the ends.
fn sample(values: &[f64], frame: f64, wrap: bool) -> f64 {
    let Some(last) = values.len().checked_sub(1) else {
        return f64::NAN;
    };
    let frame = frame.clamp(0.0, last as f64);
    let below = frame.floor() as usize;
    let above = (below + 1).min(last);
    let (a, b) = (values[below], values[above]);
    let mut step = b - a;
    if wrap {
        step -= 360.0 * (step / 360.0).round();
    }
    a + step * (frame - below as f64)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sampling_interpolates_holds_the_ends_and_wraps_angles() {
        let values = [0.0, 10.0, 30.0];
        assert_eq!(sample(&values, 0.5, false), 5.0);
        assert_eq!(sample(&values, 1.25, false), 15.0);
        assert_eq!(sample(&values, -3.0, false), 0.0);
        assert_eq!(sample(&values, 9.0, false), 30.0);
        // 350° to 10° goes through 0°, not through 180°.
        assert_eq!(sample(&[350.0, 10.0], 0.5, true), 360.0);
        assert!(sample(&[], 0.0, false).is_nan());
    }
}
