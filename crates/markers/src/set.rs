//! Marker sets: which marker sits where on which part of our body, with a weight and other
//! names it goes by. A set is TOML:
//!
//! ```toml
//! name = "seed21"
//! [[marker]]
//! name = "l_knee"
//! part = "l_lower_leg"
//! at = [1.0, 0.8, 0.0]   # in the part's frame, in units of its bounding box (-1 to 1 per axis)
//! weight = 1.0           # optional, 1 by default
//! aliases = ["LKNE"]     # optional: other names files use for this marker
//! ```
//!
//! Positions relative to the part's bounding box (its joint sphere and its box, in its own
//! frame) keep a set valid on every body: a marker taped on the outside of the knee stays there
//! on a tall or a short person.

use crate::data::Markers;
use body::{Body, Part, PosedBody};
use glam::Vec3;
use serde::Deserialize;
use std::path::{Path, PathBuf};

/// The sets that ship with the program, by name.
pub const BUILT_IN: [(&str, &str); 2] = [
    ("seed21", include_str!("../sets/seed21.toml")),
    ("gait2354", include_str!("../sets/gait2354.toml")),
];

#[derive(Clone, Debug, PartialEq)]
pub struct SetMarker {
    pub name: String,
    pub part: Part,
    /// In the part's frame, in units of its bounding box.
    pub at: Vec3,
    pub weight: f32,
    pub aliases: Vec<String>,
}

#[derive(Clone, Debug, PartialEq)]
pub struct MarkerSet {
    pub name: String,
    pub markers: Vec<SetMarker>,
}

#[derive(Debug, thiserror::Error)]
pub enum SetError {
    #[error(transparent)]
    Input(#[from] body::InputError),
    #[error("{}: {message}", path.display())]
    Invalid { path: PathBuf, message: String },
    #[error("no marker set {0:?}: expected a built-in set (seed21, gait2354) or a TOML file")]
    Unknown(String),
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SetFile {
    name: String,
    marker: Vec<MarkerEntry>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct MarkerEntry {
    name: String,
    part: Part,
    at: [f32; 3],
    #[serde(default = "one")]
    weight: f32,
    #[serde(default)]
    aliases: Vec<String>,
}

fn one() -> f32 {
    1.0
}

impl MarkerSet {
    /// A built-in set by name, or else a TOML file at that path.
    pub fn named_or_file(name: &str) -> Result<MarkerSet, SetError> {
        if let Some((_, text)) = BUILT_IN.iter().find(|(n, _)| *n == name) {
            return MarkerSet::parse(text, Path::new(name));
        }
        let path = Path::new(name);
        if !path.exists() {
            return Err(SetError::Unknown(name.to_string()));
        }
        MarkerSet::parse(&body::read_text(path)?, path)
    }

    pub fn parse(text: &str, path: &Path) -> Result<MarkerSet, SetError> {
        let invalid = |message: String| SetError::Invalid {
            path: path.to_path_buf(),
            message,
        };
        let file: SetFile = toml::from_str(text).map_err(|e| invalid(e.to_string()))?;
        let mut markers: Vec<SetMarker> = Vec::with_capacity(file.marker.len());
        for entry in file.marker {
            let what = format!("marker {:?}", entry.name);
            if entry.name.trim().is_empty() {
                return Err(invalid("a marker without a name: expected a name".into()));
            }
            if !entry.at.iter().all(|v| v.is_finite() && v.abs() <= 10.0) {
                return Err(invalid(format!(
                    "{what}: at = {:?}, expected numbers within ±10 bounding boxes of its part",
                    entry.at
                )));
            }
            if !(entry.weight.is_finite() && entry.weight > 0.0) {
                return Err(invalid(format!(
                    "{what}: weight {}, expected a number above 0",
                    entry.weight
                )));
            }
            let taken = markers.iter().find(|m| {
                m.name == entry.name
                    || m.aliases.contains(&entry.name)
                    || entry
                        .aliases
                        .iter()
                        .any(|a| *a == m.name || m.aliases.contains(a))
            });
            if let Some(other) = taken {
                return Err(invalid(format!(
                    "{what}: its name or an alias is also marker {:?}'s; expected each name once",
                    other.name
                )));
            }
            markers.push(SetMarker {
                name: entry.name,
                part: entry.part,
                at: Vec3::from(entry.at),
                weight: entry.weight,
                aliases: entry.aliases,
            });
        }
        if markers.is_empty() {
            return Err(invalid("no [[marker]]: expected at least one".into()));
        }
        Ok(MarkerSet {
            name: file.name,
            markers,
        })
    }

    /// The set on a given body: each marker's position in its part's frame.
    pub fn place(&self, body: &Body) -> PlacedSet {
        let boxes = bounding_boxes(body);
        PlacedSet {
            markers: self
                .markers
                .iter()
                .map(|m| {
                    let (low, high) = boxes[m.part.index()];
                    let centre = (low + high) / 2.0;
                    PlacedMarker {
                        part: m.part,
                        local: centre + (high - low) / 2.0 * m.at,
                        weight: m.weight,
                    }
                })
                .collect(),
            names: self.markers.iter().map(|m| m.name.clone()).collect(),
        }
    }

    /// The set with markers moved to new places in their parts' frames on `body` (`None`
    /// keeps a marker where it is): a set fitted to one person's markers.
    pub fn moved_to(&self, body: &Body, locals: &[Option<Vec3>]) -> MarkerSet {
        let boxes = bounding_boxes(body);
        let mut moved = self.clone();
        for (marker, local) in moved.markers.iter_mut().zip(locals) {
            if let Some(local) = local {
                let (low, high) = boxes[marker.part.index()];
                let at = (*local - (low + high) / 2.0) / ((high - low) / 2.0);
                // To the thousandth of a box, as a person would write it.
                marker.at = (at * 1000.0).round() / 1000.0;
            }
        }
        moved
    }

    /// The set as TOML, in the layout [`MarkerSet::parse`] reads.
    pub fn to_toml(&self) -> String {
        let mut out = format!("name = {:?}\n", self.name);
        for m in &self.markers {
            out.push_str(&format!(
                "\n[[marker]]\nname = {:?}\npart = {:?}\nat = [{}, {}, {}]\nweight = {}\n",
                m.name,
                m.part.name(),
                m.at.x,
                m.at.y,
                m.at.z,
                m.weight
            ));
            if !m.aliases.is_empty() {
                out.push_str(&format!("aliases = {:?}\n", m.aliases));
            }
        }
        out
    }

    /// Which of the set's markers each of a file's markers is (by name, then alias, then either
    /// ignoring case); `None` for markers the set does not have.
    pub fn match_names(&self, names: &[String]) -> Vec<Option<usize>> {
        let exact = |name: &str| {
            self.markers
                .iter()
                .position(|m| m.name == name || m.aliases.iter().any(|a| a == name))
        };
        let loose = |name: &str| {
            self.markers.iter().position(|m| {
                m.name.eq_ignore_ascii_case(name)
                    || m.aliases.iter().any(|a| a.eq_ignore_ascii_case(name))
            })
        };
        names
            .iter()
            .map(|n| exact(n.trim()).or_else(|| loose(n.trim())))
            .collect()
    }
}

/// A marker fixed in its part's frame on one body.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlacedMarker {
    pub part: Part,
    pub local: Vec3,
    pub weight: f32,
}

#[derive(Clone, Debug, PartialEq)]
pub struct PlacedSet {
    pub markers: Vec<PlacedMarker>,
    pub names: Vec<String>,
}

impl PlacedSet {
    /// Where each marker is on a posed body, in set order.
    pub fn positions<'a>(&'a self, posed: &'a PosedBody) -> impl Iterator<Item = Vec3> + 'a {
        self.markers
            .iter()
            .map(|m| posed.parts[m.part.index()].transform_point3(m.local))
    }

    /// The markers a sequence of posed bodies carries, as a marker file would hold them.
    pub fn record(&self, frames: &[PosedBody], rate: f64) -> Markers {
        let positions = frames.iter().flat_map(|p| self.positions(p)).collect();
        let times = (0..frames.len()).map(|f| f as f64 / rate).collect();
        Markers::new(self.names.clone(), rate, times, positions)
    }
}

/// Each part's bounding box in its own frame: its joint sphere and its box (or ellipsoid).
fn bounding_boxes(body: &Body) -> Vec<(Vec3, Vec3)> {
    let mut boxes = vec![(Vec3::splat(f32::MAX), Vec3::splat(f32::MIN)); Part::ALL.len()];
    for primitive in body.part_primitives() {
        // A box's half extents and an ellipsoid's radii bound it alike.
        let (low, high) = &mut boxes[primitive.part.index()];
        *low = low.min(Vec3::from(primitive.centre - primitive.scale));
        *high = high.max(Vec3::from(primitive.centre + primitive.scale));
    }
    boxes
}

/// Names a marker file has that the set lacks, and set markers the file lacks: for messages.
pub fn unmatched(set: &MarkerSet, file: &Markers) -> (Vec<String>, Vec<String>) {
    let matched = set.match_names(&file.names);
    let extra = file
        .names
        .iter()
        .zip(&matched)
        .filter(|(_, m)| m.is_none())
        .map(|(n, _)| n.clone())
        .collect();
    let missing = set
        .markers
        .iter()
        .enumerate()
        .filter(|(i, _)| !matched.contains(&Some(*i)))
        .map(|(_, m)| m.name.clone())
        .collect();
    (extra, missing)
}

#[cfg(test)]
mod tests {
    use super::*;
    use body::{Axis, Pose, Profile};

    #[test]
    fn built_in_sets_parse_with_their_counts() -> Result<(), SetError> {
        assert_eq!(MarkerSet::named_or_file("seed21")?.markers.len(), 21);
        let gait = MarkerSet::named_or_file("gait2354")?;
        assert_eq!(gait.markers.len(), 49);
        assert_eq!(gait.markers[0].weight, 10.0);
        Ok(())
    }

    #[test]
    fn markers_scale_with_the_body_and_follow_their_part() -> Result<(), Box<dyn std::error::Error>>
    {
        let set = MarkerSet::named_or_file("seed21")?;
        let small = set.place(&Body::new(Profile::from_stature(1.55, "s")?.size));
        let tall = set.place(&Body::new(Profile::from_stature(1.95, "t")?.size));
        let knee = set.match_names(&["l_knee".into()])[0].ok_or("no l_knee")?;
        let ratio = tall.markers[knee].local.length() / small.markers[knee].local.length();
        assert!((ratio - 1.95 / 1.55).abs() < 0.02, "{ratio}");
        // Bending the knee moves the knee's lateral marker with the shank, around the joint.
        let body = Body::new(Profile::from_stature(1.75, "m")?.size);
        let placed = set.place(&body);
        let mut pose = Pose::default();
        let straight: Vec<Vec3> = placed.positions(&body.pose(&pose)).collect();
        pose.set_angle(Part::LLowerLeg, Axis::X, 90.0);
        let bent: Vec<Vec3> = placed.positions(&body.pose(&pose)).collect();
        let ankle = set.match_names(&["l_ankle".into()])[0].ok_or("no l_ankle")?;
        assert!(
            bent[ankle].z < straight[ankle].z - 0.2,
            "the ankle swings back"
        );
        Ok(())
    }

    #[test]
    fn a_moved_set_writes_and_reads_back() -> Result<(), Box<dyn std::error::Error>> {
        let set = MarkerSet::named_or_file("gait2354")?;
        let body = Body::new(Profile::from_stature(1.7, "m")?.size);
        let mut locals = vec![None; set.markers.len()];
        locals[0] = Some(Vec3::new(-0.05, 0.02, 0.08));
        let moved = MarkerSet::parse(&set.moved_to(&body, &locals).to_toml(), Path::new("m"))?;
        assert_eq!(moved.markers.len(), set.markers.len());
        assert!(
            moved.place(&body).markers[0]
                .local
                .distance(Vec3::new(-0.05, 0.02, 0.08))
                < 1e-3
        );
        assert_eq!(moved.markers[1], set.markers[1]);
        Ok(())
    }

    #[test]
    fn names_match_by_alias_and_case() -> Result<(), SetError> {
        let text = "name = \"t\"\n[[marker]]\nname = \"LKNE\"\npart = \"l_lower_leg\"\nat = [1, 0.8, 0]\naliases = [\"L.Knee.Lat\"]\n";
        let set = MarkerSet::parse(text, Path::new("t.toml"))?;
        let found = set.match_names(&["l.knee.lat".into(), "LKNE".into(), "other".into()]);
        assert_eq!(found, [Some(0), Some(0), None]);
        Ok(())
    }

    #[test]
    fn bad_sets_are_refused_by_name() {
        let cases = [
            ("name = \"t\"\n[[marker]]\nname = \"a\"\npart = \"tail\"\nat = [0, 0, 0]\n", "tail"),
            ("name = \"t\"\n[[marker]]\nname = \"a\"\npart = \"head\"\nat = [0, 0, 0]\nweight = -1\n", "weight -1"),
            ("name = \"t\"\n[[marker]]\nname = \"a\"\npart = \"head\"\nat = [0, 0, 0]\n[[marker]]\nname = \"a\"\npart = \"base\"\nat = [0, 0, 0]\n", "expected each name once"),
            ("name = \"t\"\nmarker = []\n", "at least one"),
        ];
        for (text, expected) in cases {
            let message = MarkerSet::parse(text, Path::new("t.toml"))
                .map(|_| ())
                .unwrap_err()
                .to_string();
            assert!(
                message.starts_with("t.toml: ") && message.contains(expected),
                "{message}"
            );
        }
        assert!(matches!(
            MarkerSet::named_or_file("nonesuch"),
            Err(SetError::Unknown(_))
        ));
    }
}
