//! `mannequin body`: profiles on stdout, checking a profile file, and the people library.

use anyhow::Context as _;
use body::{Body, Profile};
use std::path::PathBuf;

use crate::output::{write_file, Existing};
use crate::people::{LibraryArgs, NeedsConfirmation, Replace, Saved};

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
    /// Fit a person from a standing trial (TRC or C3D): print a profile of their stature (the
    /// highest head marker unless --stature says) with every segment the set's markers span
    /// sized to the trial, and, with --set-out, write the marker set with every marker where
    /// this person has it.
    FromMarkers {
        trial: PathBuf,
        /// The marker set: built in (seed21, gait2354) or a TOML file.
        #[arg(long, value_name = "SET")]
        set: String,
        /// The person's stature in metres (instead of the highest head marker).
        #[arg(long, value_name = "M")]
        stature: Option<f32>,
        #[arg(long, default_value = "Human Model")]
        name: String,
        /// Where to write the fitted marker set (TOML), for `mannequin ik --set`.
        #[arg(long, value_name = "FILE.toml")]
        set_out: Option<PathBuf>,
        /// The lab's vertical axis (default: y for TRC, z for C3D).
        #[arg(long, value_enum)]
        up: Option<crate::ik_cmd::UpArg>,
        /// Replace --set-out if it exists.
        #[arg(long)]
        overwrite: bool,
    },
    /// Check a profile file: valid TOML, every measure finite, positive and plausible.
    Check { file: PathBuf },
    /// The people in the library: name and file, one a line.
    List {
        #[command(flatten)]
        library: LibraryArgs,
    },
    /// Print the profile of a person in the library.
    Show {
        name: String,
        #[command(flatten)]
        library: LibraryArgs,
    },
    /// Add a profile file to the library under the name inside it.
    Import {
        file: PathBuf,
        /// Replace a different person of the same name already in the library.
        #[arg(long)]
        replace: bool,
        #[command(flatten)]
        library: LibraryArgs,
    },
    /// Write a person from the library to a new profile file.
    Export {
        name: String,
        file: PathBuf,
        #[command(flatten)]
        library: LibraryArgs,
    },
}

pub fn run(command: BodyCommand) -> anyhow::Result<()> {
    match command {
        BodyCommand::Default => print!("{}", Profile::default().to_toml()),
        BodyCommand::FromStature { metres, name } => {
            print!("{}", Profile::from_stature(metres, &name)?.to_toml())
        }
        BodyCommand::FromMarkers {
            trial,
            set,
            stature,
            name,
            set_out,
            up,
            overwrite,
        } => {
            let existing = Existing::replaced_if(overwrite);
            if let Some(out) = &set_out {
                crate::output::check_target(out, existing).context("--set-out")?;
            }
            let set = markers::MarkerSet::named_or_file(&set).context("--set")?;
            let standing = markers::read_file(&trial, up.map(markers::UpAxis::from))?;
            let metres = match stature {
                Some(m) => m,
                None => ik::stature_from(&set, &standing).with_context(|| {
                    format!(
                        "{}: no marker of set {} on the head: give --stature",
                        trial.display(),
                        set.name
                    )
                })?,
            };
            let profile = ik::fit_size(&Profile::from_stature(metres, &name)?, &set, &standing)
                .with_context(|| trial.display().to_string())?;
            let body = Body::new(profile.size.clone());
            let fitted = ik::fit_markers(&body, &profile.limits, &set, &standing)
                .with_context(|| trial.display().to_string())?;
            if let Some(out) = &set_out {
                write_file(out, fitted.to_toml().as_bytes(), existing)?;
            }
            print!("{}", profile.to_toml());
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
        BodyCommand::List { library } => {
            let library = library.open()?;
            let (people, unreadable) = library.people()?;
            for person in &people {
                println!("{}\t{}", person.profile.name, person.file.display());
            }
            for problem in &unreadable {
                tracing::warn!("skipped: {problem}");
            }
            if people.is_empty() {
                tracing::info!("no people in {}", library.dir().display());
            }
        }
        BodyCommand::Show { name, library } => {
            print!("{}", library.open()?.get(&name)?.profile.to_toml())
        }
        BodyCommand::Import {
            file,
            replace,
            library,
        } => {
            let profile = Profile::load(&file)?;
            let replace = if replace {
                Replace::Confirmed
            } else {
                Replace::Never
            };
            let saved =
                library
                    .open()?
                    .save(&profile, replace)
                    .map_err(|error| match error.downcast_ref::<NeedsConfirmation>() {
                        Some(needs) => anyhow::anyhow!("{needs}: give --replace to replace them"),
                        None => error,
                    })?;
            let done = match saved {
                Saved::Created(_) => "added",
                Saved::Replaced(_) => "replaced",
                Saved::Unchanged(_) => "already there, unchanged",
            };
            println!("\"{}\" {done}: {}", profile.name, saved.file().display());
        }
        BodyCommand::Export {
            name,
            file,
            library,
        } => {
            let person = library.open()?.get(&name)?;
            write_file(&file, person.profile.to_toml().as_bytes(), Existing::Keep)?;
            println!("\"{}\" written to {}", person.profile.name, file.display());
        }
    }
    Ok(())
}
