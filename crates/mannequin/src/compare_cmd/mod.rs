//! `mannequin compare TRAINEE EXPERT`: both motions on the trainee's body, their swing events,
//! the alignment through the events, per joint and axis deviations, tempo and metrics, written
//! to `DIR/comparison.json`, and `DIR/report.html` to read them in a browser.

mod analysis;
mod heat_map;
mod page;

pub use analysis::{Analysis, Side, Sources};
pub use page::part_deviations;

use crate::output::{check_free, Existing, Written};
use animation::clip_file::articulation_name;
use anyhow::Context as _;
use body::{Axis, Body, Part, Profile};
use serde_json::{json, Map, Value};
use std::path::{Path, PathBuf};
use swing::DtwOptions;

#[derive(clap::Args)]
pub struct CompareArgs {
    /// The trainee's motion: a BVH capture, a clip TOML or a data.txt.
    pub trainee: PathBuf,
    /// The expert's motion, compared on the trainee's body.
    pub expert: PathBuf,
    /// The trainee's body (TOML profile); the seed's default body otherwise. Both motions are
    /// put on it, so sizes never show up as differences.
    #[arg(long, value_name = "PROFILE")]
    pub trainee_body: Option<PathBuf>,
    /// The body the expert's motion was made on (its root travel is scaled from it to the
    /// trainee's); the seed's default body otherwise.
    #[arg(long, value_name = "PROFILE")]
    pub expert_body: Option<PathBuf>,
    /// The trainee's events (TOML, `name = frame`) instead of finding them.
    #[arg(long, value_name = "FILE")]
    pub events_trainee: Option<PathBuf>,
    /// The expert's events (TOML, `name = frame`) instead of finding them.
    #[arg(long, value_name = "FILE")]
    pub events_expert: Option<PathBuf>,
    /// A Sakoe–Chiba band for the alignment, in frames (per phase); none by default.
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..))]
    pub window: Option<u32>,
    /// Align on the joint angles' slopes (derivative DTW, which ignores offsets but misreads a
    /// change of tempo) instead of their values.
    #[arg(long)]
    pub derivative: bool,
    /// The folder to write into (created if missing).
    #[arg(long, value_name = "DIR", default_value = "comparison")]
    pub out: PathBuf,
    /// Replace the files of an earlier comparison in DIR.
    #[arg(long)]
    pub overwrite: bool,
    /// Open the report in the browser when it is written ($BROWSER, else xdg-open).
    #[arg(long)]
    pub open: bool,
    /// Use this Vulkan device for the report's picture (index or part of its name; also
    /// MANNEQUIN_DEVICE).
    #[arg(long, value_name = "DEVICE")]
    pub device: Option<String>,
}

pub fn run(args: CompareArgs) -> anyhow::Result<()> {
    let json_path = args.out.join("comparison.json");
    let html_path = args.out.join("report.html");
    // The folder may not exist yet (it is made at the end); the file names are checked now.
    let existing = Existing::replaced_if(args.overwrite);
    check_free(&json_path, existing)?;
    check_free(&html_path, existing)?;
    let trainee_body = body_of(args.trainee_body.as_deref())?;
    let expert_body = body_of(args.expert_body.as_deref())?;
    let Analysis {
        trainee,
        expert,
        map,
        distance,
        deviations,
    } = Analysis::new(
        Sources {
            trainee: &args.trainee,
            expert: &args.expert,
            trainee_events: args.events_trainee.as_deref(),
            expert_events: args.events_expert.as_deref(),
        },
        &trainee_body,
        &expert_body,
        DtwOptions {
            window: args.window.map(|w| w as usize),
            derivative: args.derivative,
        },
    )?;
    let mut joints = Map::new();
    for part in Part::ALL {
        let mut axes = Map::new();
        for axis in Axis::ALL {
            let d = &deviations[part.index() * 3 + axis.index()];
            axes.insert(
                axis.name().to_string(),
                json!({"rms_deg": d.rms, "max_deg": d.max, "mean_deg": d.mean,
                       "max_at_trainee_frame": d.max_at_trainee_frame}),
            );
        }
        joints.insert(articulation_name(part).to_string(), Value::Object(axes));
    }
    let trainee_metrics = swing::metrics(&trainee.features, &trainee.events, trainee.lead);
    let expert_metrics = swing::metrics(&expert.features, &expert.events, expert.lead);
    let mut metrics = Map::new();
    for (t, e) in trainee_metrics.iter().zip(&expert_metrics) {
        metrics.insert(
            t.name.clone(),
            json!({"trainee": t.value, "expert": e.value, "unit": t.unit}),
        );
    }
    let part_deviations = page::part_deviations(&deviations);
    let parts: Map<String, Value> = Part::ALL
        .into_iter()
        .map(|p| (p.name().to_string(), json!(part_deviations[p.index()])))
        .collect();
    let report = json!({
        "trainee": describe(&args.trainee, &trainee),
        "expert": describe(&args.expert, &expert),
        "events": {"trainee": events_json(&trainee), "expert": events_json(&expert)},
        "event_times_s": {"trainee": event_times(&trainee), "expert": event_times(&expert)},
        "tempo": {"trainee": tempo_json(&trainee), "expert": tempo_json(&expert)},
        "alignment": {"distance_deg": distance, "window": args.window,
                      "derivative": args.derivative},
        "joints": joints,
        "parts_rms_deg": parts,
        "metrics": metrics,
        "kinematic_sequence": {
            "trainee": sequence_json(&trainee),
            "expert": sequence_json(&expert),
        },
    });
    let heat_map = heat_map::draw(
        &trainee_body,
        &trainee.clip,
        trainee.events.top,
        "top",
        &part_deviations,
        args.device.clone(),
    )
    .map_err(|e| {
        tracing::warn!("the report goes without its picture: {e:#}");
        format!("{e:#}")
    });
    let page = crate::report::page(&page::report(page::Inputs {
        trainee: &trainee,
        expert: &expert,
        trainee_file: args.trainee.display().to_string(),
        expert_file: args.expert.display().to_string(),
        map: &map,
        deviations: &deviations,
        heat_map,
    }))
    .map_err(|e| anyhow::anyhow!("drawing the report's charts: {e}"))?;
    std::fs::create_dir_all(&args.out)
        .with_context(|| format!("creating {}", args.out.display()))?;
    let mut text = serde_json::to_string_pretty(&report)?;
    text.push('\n');
    let mut written = Written::default();
    written.write(&json_path, text.as_bytes(), existing)?;
    written.write(&html_path, page.as_bytes(), existing)?;
    written.keep();
    println!("{}", json_path.display());
    println!("{}", html_path.display());
    if args.open {
        open_in_browser(&html_path);
    }
    Ok(())
}

/// Shows the report in the user's browser: `$BROWSER` if set, else the desktop's opener. Not
/// waited for; a failure is only a warning (the report is written either way).
fn open_in_browser(page: &Path) {
    let opener = std::env::var_os("BROWSER").unwrap_or_else(|| "xdg-open".into());
    if let Err(e) = std::process::Command::new(&opener)
        .arg(page)
        .stdin(std::process::Stdio::null())
        .spawn()
    {
        tracing::warn!(
            "could not open {} with {}: {e}; open it in a browser by hand",
            page.display(),
            opener.to_string_lossy()
        );
    }
}

fn body_of(profile: Option<&Path>) -> anyhow::Result<Body> {
    let profile = match profile {
        Some(path) => Profile::load(path)?,
        None => Profile::default(),
    };
    Ok(Body::new(profile.size))
}

fn describe(path: &Path, side: &Side) -> Value {
    json!({
        "file": path.display().to_string(),
        "name": side.clip.name,
        "frames": side.features.len(),
        "frame_rate": side.features.frame_rate,
        "lead": match side.lead { swing::Lead::Left => "left", swing::Lead::Right => "right" },
    })
}

fn events_json(side: &Side) -> Value {
    let mut map = Map::new();
    for (name, frame) in side.events.named() {
        map.insert(name.to_string(), json!(frame));
    }
    Value::Object(map)
}

fn event_times(side: &Side) -> Value {
    let mut map = Map::new();
    for (name, frame) in side.events.named() {
        map.insert(name.to_string(), json!(side.features.seconds(frame as f64)));
    }
    Value::Object(map)
}

fn tempo_json(side: &Side) -> Value {
    let tempo = swing::Tempo::of(&side.features, &side.events);
    json!({"backswing_s": tempo.backswing_s, "downswing_s": tempo.downswing_s, "ratio": tempo.ratio})
}

fn sequence_json(side: &Side) -> Value {
    swing::kinematic_sequence(&side.features, &side.events, side.lead)
        .into_iter()
        .map(|p| {
            json!({"segment": p.segment, "peak_deg_per_s": p.deg_per_s, "frame": p.frame,
                   "ms_from_impact": p.ms_from_impact})
        })
        .collect()
}
