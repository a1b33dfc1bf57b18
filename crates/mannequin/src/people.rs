//! The library of named people: one profile file per person in a folder of the user's data
//! directory (`$XDG_DATA_HOME/mannequin/people` on Linux). People are found by the name inside
//! their files; file names are derived from names safely and never decide who is who.

use std::path::{Path, PathBuf};

use anyhow::{bail, Context as _};
use body::Profile;

use crate::output::{write_file, Existing};

/// Overrides the library's folder (tests, or a library kept elsewhere); `--library` wins.
pub const LIBRARY_ENV: &str = "MANNEQUIN_LIBRARY";
/// Deleted people go here, inside the library, not away.
const TRASH: &str = "trash";
/// File names are cut to this many characters (before `.toml`), whatever the name's length.
const STEM_CHARS: usize = 60;

#[derive(clap::Args, Clone, Debug, Default)]
pub struct LibraryArgs {
    /// The people library [default: $MANNEQUIN_LIBRARY, else the platform's data folder,
    /// e.g. ~/.local/share/mannequin/people].
    #[arg(long, value_name = "DIR")]
    pub library: Option<PathBuf>,
}

impl LibraryArgs {
    pub fn open(&self) -> anyhow::Result<Library> {
        let dir = match &self.library {
            Some(dir) => dir.clone(),
            None => default_dir()?,
        };
        Ok(Library::at(dir))
    }
}

fn default_dir() -> anyhow::Result<PathBuf> {
    if let Some(dir) = std::env::var_os(LIBRARY_ENV).filter(|dir| !dir.is_empty()) {
        return Ok(dir.into());
    }
    let data = dirs::data_dir().context(
        "no data folder for the people library (is HOME set?): give --library DIR or set \
         MANNEQUIN_LIBRARY",
    )?;
    Ok(data.join("mannequin").join("people"))
}

/// A person in the library and the file they are kept in.
#[derive(Clone, Debug, PartialEq)]
pub struct Person {
    pub profile: Profile,
    pub file: PathBuf,
}

/// What [`Library::save`] did.
#[derive(Debug, PartialEq, Eq)]
pub enum Saved {
    Created(PathBuf),
    Replaced(PathBuf),
    /// The library already held exactly this person.
    Unchanged(PathBuf),
}

impl Saved {
    pub fn file(&self) -> &Path {
        match self {
            Saved::Created(file) | Saved::Replaced(file) | Saved::Unchanged(file) => file,
        }
    }
}

/// A save that would replace a different person of the same name.
#[derive(Debug, thiserror::Error)]
#[error(
    "\"{name}\" is already in the library ({}) with other measures or limits: replacing that \
     person needs a confirmation",
    file.display()
)]
pub struct NeedsConfirmation {
    pub name: String,
    pub file: PathBuf,
}

/// May a save replace a different person of the same name? Only when the user said so.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Replace {
    Never,
    Confirmed,
}

/// The everyday sense of "the same name": case and surrounding spaces do not count.
pub fn same_name(a: &str, b: &str) -> bool {
    a.trim().to_lowercase() == b.trim().to_lowercase()
}

#[derive(Clone, Debug)]
pub struct Library {
    dir: PathBuf,
}

impl Library {
    pub fn at(dir: impl Into<PathBuf>) -> Library {
        Library { dir: dir.into() }
    }

    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// Everyone in the library by name, and the files that could not be read (with why). A
    /// library that does not exist yet is empty.
    pub fn people(&self) -> anyhow::Result<(Vec<Person>, Vec<String>)> {
        let entries = match std::fs::read_dir(&self.dir) {
            Ok(entries) => entries,
            Err(error) if error.kind() == std::io::ErrorKind::NotFound => {
                return Ok((Vec::new(), Vec::new()))
            }
            Err(error) => {
                return Err(error).with_context(|| format!("reading {}", self.dir.display()))
            }
        };
        let mut people = Vec::new();
        let mut unreadable = Vec::new();
        for entry in entries {
            let file = entry
                .with_context(|| format!("reading {}", self.dir.display()))?
                .path();
            if !file.is_file() || file.extension().is_none_or(|e| e != "toml") {
                continue;
            }
            match Profile::load(&file) {
                Ok(profile) => people.push(Person { profile, file }),
                Err(error) => unreadable.push(error.to_string()),
            }
        }
        people.sort_by_key(|person| person.profile.name.to_lowercase());
        Ok((people, unreadable))
    }

    /// The names in the library, for the menus.
    pub fn names(&self) -> Vec<String> {
        self.people()
            .map(|(people, _)| people.into_iter().map(|p| p.profile.name).collect())
            .unwrap_or_default()
    }

    pub fn find(&self, name: &str) -> anyhow::Result<Option<Person>> {
        let (people, _) = self.people()?;
        Ok(people
            .into_iter()
            .find(|person| same_name(&person.profile.name, name)))
    }

    /// The person called `name`, or an error listing who is there.
    pub fn get(&self, name: &str) -> anyhow::Result<Person> {
        if let Some(person) = self.find(name)? {
            return Ok(person);
        }
        let names = self.names();
        let held = if names.is_empty() {
            "it is empty".to_string()
        } else {
            format!("it holds: {}", names.join(", "))
        };
        bail!(
            "no person called \"{}\" in the library {} ({held})",
            name.trim(),
            self.dir.display()
        )
    }

    /// Keeps `profile` under its name: a new person gets a new file; the same name with other
    /// contents is replaced only when `replace` is [`Replace::Confirmed`].
    pub fn save(&self, profile: &Profile, replace: Replace) -> anyhow::Result<Saved> {
        profile.check_plausible().map_err(anyhow::Error::msg)?;
        match self.find(&profile.name)? {
            Some(existing) if existing.profile == *profile => Ok(Saved::Unchanged(existing.file)),
            Some(existing) if replace == Replace::Confirmed => {
                write_file(
                    &existing.file,
                    profile.to_toml().as_bytes(),
                    Existing::Replace,
                )?;
                Ok(Saved::Replaced(existing.file))
            }
            Some(existing) => Err(NeedsConfirmation {
                name: existing.profile.name,
                file: existing.file,
            }
            .into()),
            None => self.create(profile).map(Saved::Created),
        }
    }

    fn create(&self, profile: &Profile) -> anyhow::Result<PathBuf> {
        std::fs::create_dir_all(&self.dir)
            .with_context(|| format!("creating the people library {}", self.dir.display()))?;
        let file = free_file(&self.dir, &file_stem(&profile.name));
        write_file(&file, profile.to_toml().as_bytes(), Existing::Keep)?;
        Ok(file)
    }

    /// Gives the person called `old` the name `new` (a name nobody else has).
    pub fn rename(&self, old: &str, new: &str) -> anyhow::Result<Person> {
        let person = self.get(old)?;
        if let Some(other) = self.find(new)? {
            if other.file != person.file {
                bail!(
                    "\"{}\" is already in the library ({}): choose another name",
                    other.profile.name,
                    other.file.display()
                );
            }
        }
        let mut profile = person.profile.clone();
        profile.name = new.trim().to_string();
        profile.check_plausible().map_err(anyhow::Error::msg)?;
        let keeps_its_file = person.file.file_stem().and_then(|s| s.to_str())
            == Some(file_stem(&profile.name).as_str());
        let file = if keeps_its_file {
            write_file(
                &person.file,
                profile.to_toml().as_bytes(),
                Existing::Replace,
            )?;
            person.file
        } else {
            let file = self.create(&profile)?;
            std::fs::remove_file(&person.file)
                .with_context(|| format!("removing {}", person.file.display()))?;
            file
        };
        Ok(Person { profile, file })
    }

    /// Moves the person called `name` into the library's trash folder; returns where to.
    pub fn delete(&self, name: &str) -> anyhow::Result<PathBuf> {
        let person = self.get(name)?;
        let trash = self.dir.join(TRASH);
        std::fs::create_dir_all(&trash).with_context(|| format!("creating {}", trash.display()))?;
        let stem = person
            .file
            .file_stem()
            .map_or_else(|| "person".into(), |s| s.to_string_lossy().into_owned());
        let target = free_file(&trash, &stem);
        std::fs::rename(&person.file, &target)
            .with_context(|| format!("moving {} to {}", person.file.display(), target.display()))?;
        Ok(target)
    }
}

/// `stem.toml`, or `stem-2.toml`, `stem-3.toml`, … : the first that is not taken.
fn free_file(dir: &Path, stem: &str) -> PathBuf {
    (1..)
        .map(|n| match n {
            1 => dir.join(format!("{stem}.toml")),
            n => dir.join(format!("{stem}-{n}.toml")),
        })
        .find(|file| !file.exists())
        .unwrap_or_else(|| dir.join(format!("{stem}.toml")))
}

/// A file name for a person's free-text name: letters and digits of any script, lower case,
/// everything else (separators, dots, spaces, control characters) one `-`; never empty, never
/// a path, never a name Windows reserves for a device.
pub fn file_stem(name: &str) -> String {
    let mut stem = String::new();
    for c in name.chars().flat_map(char::to_lowercase) {
        if stem.chars().count() >= STEM_CHARS {
            break;
        }
        if c.is_alphanumeric() {
            stem.push(c);
        } else if !stem.is_empty() && !stem.ends_with('-') {
            stem.push('-');
        }
    }
    let stem = stem.trim_end_matches('-');
    const DEVICES: [&str; 4] = ["con", "prn", "aux", "nul"];
    let device = DEVICES.contains(&stem)
        || ["com", "lpt"].iter().any(|prefix| {
            stem.strip_prefix(prefix)
                .is_some_and(|n| n.len() == 1 && n.chars().all(|c| c.is_ascii_digit()))
        });
    match stem {
        "" => "person".into(),
        _ if device => format!("{stem}-person"),
        _ => stem.into(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn person(name: &str, stature: f32) -> Profile {
        let mut profile = Profile::from_stature(stature, "someone").unwrap();
        profile.name = name.to_string();
        profile
    }

    #[test]
    fn hostile_names_make_plain_file_names_inside_the_library() {
        let dir = tempfile::tempdir().unwrap();
        let library = Library::at(dir.path().join("people"));
        let hostile = [
            "../../etc/passwd",
            "..",
            ".",
            "/",
            "a/b\\c",
            "C:\\Windows",
            "con",
            "LPT1",
            "tab\there\nnewline",
            "nul\0byte",
            "-",
            "José Núñez",
            "José  Núñez!",
            "李小龙",
            "🙂",
            &"x".repeat(100),
        ];
        let mut files = Vec::new();
        for (index, name) in hostile.iter().enumerate() {
            let profile = person(name, 1.5 + index as f32 * 0.01);
            if profile.check_plausible().is_err() {
                // A name profiles refuse is refused here too, and writes nothing.
                assert!(library.save(&profile, Replace::Never).is_err(), "{name:?}");
                continue;
            }
            let saved = library.save(&profile, Replace::Never).unwrap();
            let Saved::Created(file) = saved else {
                panic!("{name:?}: {saved:?}")
            };
            assert_eq!(file.parent(), Some(library.dir()), "{name:?}: {file:?}");
            let file_name = file.file_name().unwrap().to_str().unwrap();
            assert!(
                !file_name.starts_with('.') && !file_name.contains(['/', '\\', '\0', '\n', ':']),
                "{name:?}: {file_name}"
            );
            assert!(file_name.chars().count() <= STEM_CHARS + 8, "{file_name}");
            files.push(file);
            assert_eq!(library.get(name).unwrap().profile, profile, "{name:?}");
        }
        // Names that share a file name get files of their own.
        let saved = files.len();
        assert!(saved >= 12, "only {saved} hostile names were people");
        files.sort();
        files.dedup();
        assert_eq!(files.len(), saved);
        assert_eq!(
            std::fs::read_dir(dir.path()).unwrap().count(),
            1,
            "nothing written outside the library"
        );
        assert_eq!(file_stem("José Núñez"), "josé-núñez");
        assert_eq!(file_stem("con"), "con-person");
        assert_eq!(file_stem("../"), "person");
    }

    #[test]
    fn a_different_person_of_the_same_name_is_replaced_only_when_confirmed() {
        let dir = tempfile::tempdir().unwrap();
        let library = Library::at(dir.path());
        let ann = person("Ann Lee", 1.6);
        let file = library.save(&ann, Replace::Never).unwrap();
        assert!(matches!(file, Saved::Created(_)));
        assert_eq!(
            library.save(&ann, Replace::Never).unwrap(),
            Saved::Unchanged(file.file().to_path_buf())
        );
        let taller = person("ann lee ", 1.7);
        let error = library
            .save(&taller, Replace::Never)
            .unwrap_err()
            .to_string();
        assert!(
            error.contains("Ann Lee") && error.contains("confirmation"),
            "{error}"
        );
        assert_eq!(
            library.get("ANN LEE").unwrap().profile,
            ann,
            "kept as it was"
        );
        assert_eq!(
            library.save(&taller, Replace::Confirmed).unwrap(),
            Saved::Replaced(file.file().to_path_buf())
        );
        assert_eq!(library.get("Ann Lee").unwrap().profile, taller);
        assert_eq!(library.people().unwrap().0.len(), 1);
    }

    #[test]
    fn rename_and_delete_to_the_trash() {
        let dir = tempfile::tempdir().unwrap();
        let library = Library::at(dir.path());
        library.save(&person("Ann", 1.6), Replace::Never).unwrap();
        library.save(&person("Bob", 1.8), Replace::Never).unwrap();
        let error = library.rename("Ann", "bob").unwrap_err().to_string();
        assert!(error.contains("Bob"), "{error}");
        let renamed = library.rename("Ann", "Ann Smith").unwrap();
        assert_eq!(renamed.file, dir.path().join("ann-smith.toml"));
        assert!(!dir.path().join("ann.toml").exists());
        assert_eq!(library.get("ann smith").unwrap().profile.name, "Ann Smith");
        // A change of case only keeps the file.
        assert_eq!(
            library.rename("Bob", "BOB").unwrap().file,
            dir.path().join("bob.toml")
        );

        let trashed = library.delete("Ann Smith").unwrap();
        assert_eq!(trashed, dir.path().join("trash/ann-smith.toml"));
        assert_eq!(Profile::load(&trashed).unwrap().name, "Ann Smith");
        assert!(library.find("Ann Smith").unwrap().is_none());
        // A second Ann Smith deleted later does not overwrite the first in the trash.
        library
            .save(&person("Ann Smith", 1.5), Replace::Never)
            .unwrap();
        let again = library.delete("Ann Smith").unwrap();
        assert_eq!(again, dir.path().join("trash/ann-smith-2.toml"));
        let error = library.get("Nobody").unwrap_err().to_string();
        assert!(error.contains("Nobody") && error.contains("BOB"), "{error}");
    }

    #[test]
    fn an_unreadable_file_is_reported_not_fatal() {
        let dir = tempfile::tempdir().unwrap();
        let library = Library::at(dir.path());
        library.save(&person("Ann", 1.6), Replace::Never).unwrap();
        std::fs::write(dir.path().join("broken.toml"), "[size\n").unwrap();
        std::fs::write(dir.path().join("notes.txt"), "not a profile").unwrap();
        let (people, unreadable) = library.people().unwrap();
        assert_eq!(people.len(), 1);
        assert_eq!(unreadable.len(), 1);
        assert!(unreadable[0].contains("broken.toml"), "{unreadable:?}");
        assert!(Library::at(dir.path().join("missing"))
            .people()
            .unwrap()
            .0
            .is_empty());
    }
}
