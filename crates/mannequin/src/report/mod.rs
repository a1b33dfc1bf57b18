//! The comparison report: one self-contained HTML page (inline SVG charts, the heat map as an
//! embedded PNG, no script and nothing fetched), drawn from plain numbers that `compare` gathers.

mod chart;
mod html;

pub use html::page;

/// Everything the page shows.
pub struct Report {
    pub trainee: SideInfo,
    pub expert: SideInfo,
    pub events: Vec<EventRow>,
    pub metrics: Vec<MetricRow>,
    /// The coaching quantities first, then the joints that deviate most.
    pub curves: Vec<CurvePair>,
    pub sequences: [Sequence; 2],
    /// Every joint and axis, largest RMS first.
    pub deviations: Vec<DeviationRow>,
    /// The picture, or why there is none (no Vulkan device, say).
    pub heat_map: Result<HeatMap, String>,
}

pub struct SideInfo {
    pub role: &'static str,
    pub file: String,
    pub frames: usize,
    pub frame_rate: u32,
    pub lead: &'static str,
    pub backswing_s: f64,
    pub downswing_s: f64,
    pub tempo_ratio: f64,
}

pub struct EventRow {
    pub name: &'static str,
    pub trainee_frame: usize,
    pub trainee_s: f64,
    pub expert_frame: usize,
    pub expert_s: f64,
}

pub struct MetricRow {
    pub name: String,
    pub unit: &'static str,
    pub trainee: f64,
    pub expert: f64,
}

/// One quantity over the trainee's time, with the expert's aligned to it frame by frame.
pub struct CurvePair {
    pub title: String,
    pub unit: &'static str,
    pub times_s: Vec<f64>,
    pub trainee: Vec<f64>,
    pub expert: Vec<f64>,
}

/// One swing's segment speeds through the downswing and their peaks.
pub struct Sequence {
    pub role: &'static str,
    pub times_s: Vec<f64>,
    pub speeds: Vec<(&'static str, Vec<f64>)>,
    pub peaks: Vec<Peak>,
    /// Event lines (top, impact…) in this swing's own seconds.
    pub events: Vec<(&'static str, f64)>,
}

pub struct Peak {
    pub segment: &'static str,
    pub time_s: f64,
    pub deg_per_s: f64,
    pub ms_from_impact: f64,
}

pub struct DeviationRow {
    pub joint: String,
    pub axis: &'static str,
    pub rms_deg: f64,
    pub max_deg: f64,
    pub max_at_s: f64,
}

/// The trainee's body drawn with each part coloured by its deviation.
pub struct HeatMap {
    pub png: Vec<u8>,
    pub width: u32,
    pub height: u32,
    /// The event whose pose is drawn.
    pub pose_of: &'static str,
    /// The deviation that maps to the top of the colour scale.
    pub scale_max_deg: f64,
    /// Each part's deviation, largest first.
    pub parts: Vec<(String, f64)>,
}

/// The colour scale of the heat map, in sRGB: a cool grey-blue at no deviation through yellow
/// to red at `fraction` 1 (and beyond).
pub fn heat_color(fraction: f64) -> [u8; 3] {
    const STOPS: [(f64, [f64; 3]); 4] = [
        (0.0, [70.0, 110.0, 190.0]),
        (0.4, [120.0, 200.0, 130.0]),
        (0.7, [250.0, 210.0, 60.0]),
        (1.0, [215.0, 40.0, 30.0]),
    ];
    let t = if fraction.is_finite() {
        fraction.clamp(0.0, 1.0)
    } else {
        1.0
    };
    let upper = STOPS
        .iter()
        .position(|&(at, _)| at >= t)
        .unwrap_or(3)
        .max(1);
    let ((a, from), (b, to)) = (STOPS[upper - 1], STOPS[upper]);
    let s = (t - a) / (b - a);
    [0, 1, 2].map(|i| (from[i] + (to[i] - from[i]) * s).round() as u8)
}

/// [`heat_color`] as the renderer takes colours: linear RGBA, opaque.
pub fn heat_color_linear(fraction: f64) -> [f32; 4] {
    let [r, g, b] = heat_color(fraction).map(|channel| {
        let c = f32::from(channel) / 255.0;
        if c <= 0.04045 {
            c / 12.92
        } else {
            ((c + 0.055) / 1.055).powf(2.4)
        }
    });
    [r, g, b, 1.0]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_linear_heat_colour_keeps_black_white_and_the_midpoint() {
        let [r, g, b, a] = heat_color_linear(0.0);
        let [sr, sg, sb] = heat_color(0.0);
        assert_eq!(a, 1.0);
        // sRGB 188 is linear 0.5; darker stays darker.
        for (linear, srgb) in [(r, sr), (g, sg), (b, sb)] {
            assert_eq!(linear < 0.5, srgb < 188, "{linear} vs {srgb}");
        }
        assert!(
            (heat_color_linear(1.0)[0] - 0.6795).abs() < 1e-3,
            "sRGB 215 is linear 0.6795"
        );
    }

    #[test]
    fn the_heat_scale_runs_from_blue_to_red_and_holds_at_its_ends() {
        assert_eq!(heat_color(0.0), [70, 110, 190]);
        assert_eq!(heat_color(1.0), [215, 40, 30]);
        assert_eq!(heat_color(7.0), heat_color(1.0));
        assert_eq!(heat_color(-1.0), heat_color(0.0));
        assert_eq!(heat_color(f64::NAN), heat_color(1.0));
        // Blue fades along the whole scale.
        let blues: Vec<u8> = (0..=20).map(|i| heat_color(i as f64 / 20.0)[2]).collect();
        assert!(blues.windows(2).all(|w| w[0] >= w[1]), "{blues:?}");
    }
}
