//! The report page itself.

use std::fmt::Write as _;

use base64::Engine as _;

use super::chart::{Chart, Dot, Line, EXPERT, SEGMENTS, TRAINEE};
use super::{heat_color, Report, Sequence};

const STYLE: &str = "body{font-family:sans-serif;margin:24px auto;max-width:1100px;color:#222}\
h1{font-size:24px}h2{font-size:19px;margin-top:32px;border-bottom:1px solid #ccc}\
table{border-collapse:collapse;margin:8px 0}td,th{padding:3px 10px;border-bottom:1px solid #e4e4e4;\
text-align:right}th{background:#f3f3f3}td:first-child,th:first-child{text-align:left}\
.trainee{color:#d66014}.expert{color:#1e5ab4}.note{color:#666;font-size:13px}\
.charts svg{display:block;margin:6px 0}.heat{display:flex;gap:24px;align-items:flex-start}";

/// The whole page. Fails only if a chart cannot be drawn.
pub fn page(report: &Report) -> Result<String, String> {
    let mut out = String::new();
    let w = &mut out;
    let _ = write!(
        w,
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\
         <title>Swing comparison</title><style>{STYLE}</style></head><body>\n\
         <h1>Swing comparison</h1>\n"
    );
    sides(w, report);
    events(w, report);
    heat_map(w, report);
    curves(w, report)?;
    sequences(w, report)?;
    metrics(w, report);
    deviations(w, report);
    w.push_str("</body></html>\n");
    Ok(out)
}

fn sides(w: &mut String, report: &Report) {
    let _ = write!(
        w,
        "<table><tr><th></th><th>file</th><th>frames</th><th>rate</th><th>lead side</th>\
         <th>backswing</th><th>downswing</th><th>tempo</th></tr>"
    );
    for side in [&report.trainee, &report.expert] {
        let _ = write!(
            w,
            "<tr><td class=\"{role}\">{role}</td><td>{file}</td><td>{frames}</td><td>{rate} Hz</td>\
             <td>{lead}</td><td>{back:.2} s</td><td>{down:.2} s</td><td>{ratio:.1} : 1</td></tr>",
            role = side.role,
            file = escape(&side.file),
            frames = side.frames,
            rate = side.frame_rate,
            lead = side.lead,
            back = side.backswing_s,
            down = side.downswing_s,
            ratio = side.tempo_ratio,
        );
    }
    let _ = write!(
        w,
        "</table>\n<p class=\"note\">Both motions are played on the trainee's body, so size never \
         shows as a difference. Tour players' tempo is close to 3 : 1.</p>\n"
    );
}

fn events(w: &mut String, report: &Report) {
    let _ = write!(
        w,
        "<h2>Swing events</h2><table><tr><th>event</th><th class=\"trainee\">trainee frame</th>\
         <th class=\"trainee\">time</th><th class=\"expert\">expert frame</th>\
         <th class=\"expert\">time</th></tr>"
    );
    for e in &report.events {
        let _ = write!(
            w,
            "<tr><td>{}</td><td>{}</td><td>{:.3} s</td><td>{}</td><td>{:.3} s</td></tr>",
            words(e.name),
            e.trainee_frame,
            e.trainee_s,
            e.expert_frame,
            e.expert_s
        );
    }
    w.push_str("</table>\n");
}

fn heat_map(w: &mut String, report: &Report) {
    w.push_str("<h2>Where the trainee differs</h2>\n");
    let map = match &report.heat_map {
        Ok(map) => map,
        Err(reason) => {
            let _ = writeln!(w, "<p class=\"note\">No picture: {}.</p>", escape(reason));
            return;
        }
    };
    let image = base64::engine::general_purpose::STANDARD.encode(&map.png);
    let _ = write!(
        w,
        "<div class=\"heat\"><img alt=\"the trainee's body at {pose}, each part coloured by its \
         deviation\" width=\"{width}\" height=\"{height}\" src=\"data:image/png;base64,{image}\">\
         <div><p>The trainee at {pose}, each part coloured by the RMS deviation of its joint over \
         the aligned swing (all three axes).</p>{legend}<table><tr><th>part</th><th>RMS</th></tr>",
        pose = words(map.pose_of),
        width = map.width,
        height = map.height,
        legend = legend(map.scale_max_deg),
    );
    for (part, deg) in map.parts.iter().take(8) {
        let [r, g, b] = heat_color(deg / map.scale_max_deg);
        let _ = write!(
            w,
            "<tr><td><span style=\"color:rgb({r},{g},{b})\">&#9632;</span> {}</td><td>{deg:.1}°</td></tr>",
            words(part)
        );
    }
    w.push_str("</table></div></div>\n");
}

/// The colour scale as a bar from 0° to `max_deg`.
fn legend(max_deg: f64) -> String {
    let stops: String = (0..=10)
        .map(|i| {
            let [r, g, b] = heat_color(i as f64 / 10.0);
            format!(
                "<stop offset=\"{}%\" stop-color=\"rgb({r},{g},{b})\"/>",
                i * 10
            )
        })
        .collect();
    format!(
        "<svg width=\"260\" height=\"40\" xmlns=\"http://www.w3.org/2000/svg\"><defs>\
         <linearGradient id=\"heat\">{stops}</linearGradient></defs>\
         <rect x=\"10\" y=\"4\" width=\"240\" height=\"14\" fill=\"url(#heat)\"/>\
         <text x=\"10\" y=\"34\" font-size=\"12\">0°</text>\
         <text x=\"250\" y=\"34\" font-size=\"12\" text-anchor=\"end\">{max_deg:.0}° or more</text></svg>"
    )
}

fn curves(w: &mut String, report: &Report) -> Result<(), String> {
    w.push_str(
        "<h2>Through the swing</h2><p class=\"note\">Over the trainee's time; the expert's \
         values are matched to it through the alignment, so the same phase sits at the same \
         place. Grey lines are the trainee's events.</p><div class=\"charts\">\n",
    );
    let markers: Vec<(&str, f64)> = report
        .events
        .iter()
        .map(|e| (e.name, e.trainee_s))
        .collect();
    for curve in &report.curves {
        let chart = Chart {
            title: &curve.title,
            x_label: "trainee time (s)",
            y_label: curve.unit,
            lines: &[
                Line {
                    label: "trainee",
                    color: TRAINEE,
                    xs: &curve.times_s,
                    ys: &curve.trainee,
                },
                Line {
                    label: "expert (aligned)",
                    color: EXPERT,
                    xs: &curve.times_s,
                    ys: &curve.expert,
                },
            ],
            dots: &[],
            markers: &markers,
        };
        w.push_str(&chart.svg()?);
        w.push('\n');
    }
    w.push_str("</div>\n");
    Ok(())
}

fn sequences(w: &mut String, report: &Report) -> Result<(), String> {
    w.push_str(
        "<h2>Kinematic sequence</h2><p class=\"note\">Angular speed of each segment through the \
         downswing; in a good swing they peak in order, pelvis first and hands last.</p>\
         <div class=\"charts\">\n",
    );
    for sequence in &report.sequences {
        sequence_chart(w, sequence)?;
    }
    let _ = write!(
        w,
        "</div><table><tr><th>segment</th><th class=\"trainee\">trainee peak</th>\
         <th class=\"trainee\">ms from impact</th><th class=\"expert\">expert peak</th>\
         <th class=\"expert\">ms from impact</th></tr>"
    );
    let [trainee, expert] = &report.sequences;
    for (t, e) in trainee.peaks.iter().zip(&expert.peaks) {
        let _ = write!(
            w,
            "<tr><td>{}</td><td>{:.0}°/s</td><td>{:.0}</td><td>{:.0}°/s</td><td>{:.0}</td></tr>",
            words(t.segment),
            t.deg_per_s,
            t.ms_from_impact,
            e.deg_per_s,
            e.ms_from_impact
        );
    }
    let _ = writeln!(
        w,
        "</table><p>Order of the peaks: trainee {}; expert {}.</p>",
        peak_order(trainee),
        peak_order(expert)
    );
    Ok(())
}

fn sequence_chart(w: &mut String, sequence: &Sequence) -> Result<(), String> {
    let lines: Vec<Line> = sequence
        .speeds
        .iter()
        .zip(SEGMENTS)
        .map(|((segment, speeds), color)| Line {
            label: segment,
            color,
            xs: &sequence.times_s,
            ys: speeds,
        })
        .collect();
    let dots: Vec<Dot> = sequence
        .peaks
        .iter()
        .zip(SEGMENTS)
        .map(|(peak, color)| Dot {
            label: "",
            color,
            x: peak.time_s,
            y: peak.deg_per_s,
        })
        .collect();
    let title = format!("{} — segment speeds", sequence.role);
    let chart = Chart {
        title: &title,
        x_label: "time (s)",
        y_label: "deg/s",
        lines: &lines,
        dots: &dots,
        markers: &sequence.events,
    };
    w.push_str(&chart.svg()?);
    w.push('\n');
    Ok(())
}

fn peak_order(sequence: &Sequence) -> String {
    let mut peaks: Vec<_> = sequence.peaks.iter().collect();
    peaks.sort_by(|a, b| a.time_s.total_cmp(&b.time_s));
    peaks
        .iter()
        .map(|p| words(p.segment))
        .collect::<Vec<_>>()
        .join(" → ")
}

fn metrics(w: &mut String, report: &Report) {
    let _ = write!(
        w,
        "<h2>Metrics</h2><table><tr><th>metric</th><th class=\"trainee\">trainee</th>\
         <th class=\"expert\">expert</th><th>difference</th><th>unit</th></tr>"
    );
    for m in &report.metrics {
        let _ = write!(
            w,
            "<tr><td>{}</td><td>{:.1}</td><td>{:.1}</td><td>{:+.1}</td><td>{}</td></tr>",
            words(&m.name),
            m.trainee,
            m.expert,
            m.trainee - m.expert,
            escape(m.unit)
        );
    }
    w.push_str("</table>\n");
}

fn deviations(w: &mut String, report: &Report) {
    let _ = write!(
        w,
        "<h2>Joint angles after alignment</h2><table><tr><th>joint</th><th>axis</th>\
         <th>RMS</th><th>max</th><th>max at (trainee time)</th></tr>"
    );
    for d in &report.deviations {
        let _ = write!(
            w,
            "<tr><td>{}</td><td>{}</td><td>{:.1}°</td><td>{:.1}°</td><td>{:.3} s</td></tr>",
            escape(&d.joint),
            d.axis,
            d.rms_deg,
            d.max_deg,
            d.max_at_s
        );
    }
    w.push_str("</table>\n");
}

/// `lead_elbow_bend_top` → `lead elbow bend top`.
fn words(name: &str) -> String {
    escape(&name.replace('_', " "))
}

fn escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}
