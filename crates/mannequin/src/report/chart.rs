//! Line charts as SVG text, drawn with plotters (its SVG backend leaves text to the browser).

use plotters::prelude::*;

const WIDTH: u32 = 760;
const HEIGHT: u32 = 300;

/// One line of a chart.
pub struct Line<'a> {
    pub label: &'a str,
    pub color: RGBColor,
    pub xs: &'a [f64],
    pub ys: &'a [f64],
}

/// A labelled dot (a peak).
pub struct Dot<'a> {
    pub label: &'a str,
    pub color: RGBColor,
    pub x: f64,
    pub y: f64,
}

pub struct Chart<'a> {
    pub title: &'a str,
    pub x_label: &'a str,
    pub y_label: &'a str,
    pub lines: &'a [Line<'a>],
    pub dots: &'a [Dot<'a>],
    /// Vertical lines with a name at their top (swing events).
    pub markers: &'a [(&'a str, f64)],
}

pub const TRAINEE: RGBColor = RGBColor(214, 96, 20);
pub const EXPERT: RGBColor = RGBColor(30, 90, 180);
pub const SEGMENTS: [RGBColor; 4] = [
    RGBColor(40, 120, 60),
    RGBColor(30, 90, 180),
    RGBColor(214, 96, 20),
    RGBColor(150, 40, 150),
];

impl Chart<'_> {
    /// The chart as an `<svg>` element.
    pub fn svg(&self) -> Result<String, String> {
        let mut svg = String::new();
        self.draw(&mut svg)
            .map_err(|e| format!("{}: {e}", self.title))?;
        Ok(svg)
    }

    fn draw(&self, svg: &mut String) -> Result<(), Box<dyn std::error::Error + '_>> {
        let (x_range, y_range) = self.ranges();
        let root = SVGBackend::with_string(svg, (WIDTH, HEIGHT)).into_drawing_area();
        root.fill(&WHITE)?;
        let mut chart = ChartBuilder::on(&root)
            .caption(self.title, ("sans-serif", 17))
            .margin(12)
            .x_label_area_size(38)
            .y_label_area_size(58)
            .build_cartesian_2d(x_range.clone(), y_range.clone())?;
        chart
            .configure_mesh()
            .x_desc(self.x_label)
            .y_desc(self.y_label)
            .light_line_style(RGBColor(236, 236, 236))
            .draw()?;
        let grey = RGBColor(150, 150, 150);
        // Neighbouring events are often close: their names alternate between two rows.
        let row_height = (y_range.end - y_range.start) * 0.06;
        for (i, &(name, x)) in self.markers.iter().enumerate() {
            chart.draw_series(LineSeries::new(
                [(x, y_range.start), (x, y_range.end)],
                grey.stroke_width(1),
            ))?;
            chart.draw_series(std::iter::once(Text::new(
                name.replace('_', " "),
                (x, y_range.end - row_height * (i % 2) as f64),
                ("sans-serif", 11).into_font().color(&grey),
            )))?;
        }
        for line in self.lines {
            let color = line.color;
            chart
                .draw_series(LineSeries::new(
                    line.xs.iter().copied().zip(line.ys.iter().copied()),
                    color.stroke_width(2),
                ))?
                .label(line.label)
                .legend(move |(x, y)| {
                    PathElement::new([(x, y), (x + 18, y)], color.stroke_width(2))
                });
        }
        for dot in self.dots {
            chart.draw_series(std::iter::once(Circle::new(
                (dot.x, dot.y),
                4,
                dot.color.filled(),
            )))?;
            chart.draw_series(std::iter::once(Text::new(
                dot.label.to_string(),
                (dot.x, dot.y),
                ("sans-serif", 11).into_font().color(&dot.color),
            )))?;
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .background_style(WHITE.mix(0.85))
            .border_style(RGBColor(200, 200, 200))
            .draw()?;
        root.present()?;
        Ok(())
    }

    /// Both axes spanning every line, dot and marker, with a little room; never empty.
    fn ranges(&self) -> (std::ops::Range<f64>, std::ops::Range<f64>) {
        let xs = self
            .lines
            .iter()
            .flat_map(|l| l.xs.iter().copied())
            .chain(self.markers.iter().map(|m| m.1))
            .chain(self.dots.iter().map(|d| d.x));
        let ys = self
            .lines
            .iter()
            .flat_map(|l| l.ys.iter().copied())
            .chain(self.dots.iter().map(|d| d.y));
        (padded(span(xs), 0.0), padded(span(ys), 0.08))
    }
}

fn span(values: impl Iterator<Item = f64>) -> (f64, f64) {
    values
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        })
}

fn padded((lo, hi): (f64, f64), room: f64) -> std::ops::Range<f64> {
    if !(lo.is_finite() && hi.is_finite()) {
        return 0.0..1.0;
    }
    let pad = ((hi - lo) * room).max(if hi > lo { 0.0 } else { 0.5 });
    let (lo, hi) = (lo - pad, hi + pad);
    if hi > lo {
        lo..hi
    } else {
        lo..lo + 1.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_chart_draws_its_lines_labels_and_markers_as_svg() {
        let xs = [0.0, 0.5, 1.0];
        let chart = Chart {
            title: "Pelvis turn",
            x_label: "time (s)",
            y_label: "deg",
            lines: &[
                Line {
                    label: "trainee",
                    color: TRAINEE,
                    xs: &xs,
                    ys: &[0.0, 40.0, -20.0],
                },
                Line {
                    label: "expert",
                    color: EXPERT,
                    xs: &xs,
                    ys: &[0.0, 45.0, -30.0],
                },
            ],
            dots: &[Dot {
                label: "peak",
                color: EXPERT,
                x: 0.5,
                y: 45.0,
            }],
            markers: &[("top", 0.5)],
        };
        let svg = chart.svg().expect("drawn");
        assert!(svg.starts_with("<svg"), "{}", &svg[..40.min(svg.len())]);
        for text in [
            "Pelvis turn",
            "time (s)",
            "trainee",
            "expert",
            "top",
            "peak",
        ] {
            assert!(svg.contains(text), "the chart shows {text}");
        }
        assert!(
            svg.matches("<polyline").count() >= 3,
            "two lines and a marker"
        );
    }

    #[test]
    fn flat_or_empty_data_still_gives_an_axis() {
        assert_eq!(padded(span([2.0, 2.0].into_iter()), 0.1), 1.5..2.5);
        assert_eq!(padded(span(std::iter::empty()), 0.1), 0.0..1.0);
        assert_eq!(
            padded(span([f64::NAN, 1.0, 3.0].into_iter()), 0.0),
            1.0..3.0
        );
    }
}
