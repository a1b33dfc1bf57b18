//! `mannequin body`: profiles on stdout, and checking a profile file.

use body::{Body, Profile};
use std::path::PathBuf;

#[derive(clap::Subcommand)]
pub enum BodyCommand {
    /// Print the seed's default body (its size dialog's values) as a profile.
    Default,
    /// Print a profile for a person of the given stature, in metres.
    FromStature {
        metres: f32,
        #[arg(long, default_value = "Human Model")]
        name: String,
    },
    /// Check a profile file: valid TOML, every measure finite, positive and plausible.
    Check { file: PathBuf },
}

pub fn run(command: BodyCommand) -> anyhow::Result<()> {
    match command {
        BodyCommand::Default => print!("{}", Profile::default().to_toml()),
        BodyCommand::FromStature { metres, name } => {
            print!("{}", Profile::from_stature(metres, &name)?.to_toml())
        }
        BodyCommand::Check { file } => {
            let profile = Profile::load(&file)?;
            let height = Body::new(profile.size.clone()).standing_height();
            println!(
                "{}: ok: \"{}\", standing height {height:.3}",
                file.display(),
                profile.name
            );
        }
    }
    Ok(())
}
