//! `mannequin`: the program that wires body → animation → render / emitter.

mod animate_cmd;
mod body_cmd;
mod compare_cmd;
mod convert_cmd;
mod emitter_cmd;
mod export_cmd;
mod ik_cmd;
mod image_size;
mod look;
mod markers_cmd;
mod motion;
mod output;
mod people;
mod render_cmd;
mod report;
mod scene;
mod view;

use clap::{Parser, Subcommand};

#[derive(Parser)]
#[command(
    name = "mannequin",
    version,
    about = "An articulated human in frame-sequential stereo"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Print the animated pose of every frame as JSON Lines.
    Animate(animate_cmd::AnimateArgs),
    /// Compare a trainee's golf swing with an expert's: events, tempo, deviations, metrics,
    /// and a report page with plots and a heat map of the body.
    Compare(compare_cmd::CompareArgs),
    /// Convert a motion between BVH, clip TOML and the seed's data.txt, on a person's body.
    Convert(convert_cmd::ConvertArgs),
    /// Export the body, its skeleton and a motion as glTF 2.0 (.glb or .gltf).
    Export(export_cmd::ExportArgs),
    /// Body profiles: print the default, build one from stature, check a file.
    #[command(subcommand)]
    Body(body_cmd::BodyCommand),
    /// Solve a marker file (TRC or C3D) into a motion of the body (inverse kinematics).
    Ik(ik_cmd::IkArgs),
    /// Write the markers a motion carries on a body (virtual markers) as a TRC file.
    Markers(markers_cmd::MarkersArgs),
    /// Render frames of the animated body to PNG (headless, mono or stereo).
    Render(render_cmd::RenderArgs),
    /// Open the interactive stereo viewer.
    View(view::ViewArgs),
    /// Drive a shutter-glasses emitter over a serial port.
    #[command(subcommand)]
    Emitter(emitter_cmd::EmitterCommand),
}

fn main() -> std::process::ExitCode {
    use std::io::IsTerminal as _;
    tracing_subscriber::fmt()
        .with_writer(std::io::stderr)
        .with_ansi(std::io::stderr().is_terminal())
        .without_time()
        .with_target(false)
        .with_env_filter(
            tracing_subscriber::EnvFilter::try_from_env("MANNEQUIN_LOG")
                .unwrap_or_else(|_| tracing_subscriber::EnvFilter::new("info")),
        )
        .init();
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Animate(args) => animate_cmd::run(args),
        Command::Body(cmd) => body_cmd::run(cmd),
        Command::Compare(args) => compare_cmd::run(args),
        Command::Convert(args) => convert_cmd::run(args),
        Command::Export(args) => export_cmd::run(args),
        Command::Ik(args) => ik_cmd::run(args),
        Command::Markers(args) => markers_cmd::run(args),
        Command::Render(args) => render_cmd::run(args),
        Command::View(args) => view::run(args),
        Command::Emitter(cmd) => emitter_cmd::run(cmd),
    };
    match result {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(error) => {
            eprintln!("error: {error:#}");
            std::process::ExitCode::FAILURE
        }
    }
}
