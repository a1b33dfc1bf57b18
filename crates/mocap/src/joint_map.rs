//! Which joint of a source skeleton drives each part of ours: built-in maps for our own export,
//! the CMU, Mixamo and Daz (CMU "Daz-friendly") names, a heuristic from names and structure for the rest, and
//! user map files (TOML, their joint → our joint).

use crate::bvh::Skeleton;
use body::source::{line_column, name_list};
use body::{Joint, Part, PART_COUNT};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// For each of our parts (indexed by [`Part::index`]), the source joint whose segment it follows.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct JointMap {
    pub sources: [Option<usize>; PART_COUNT],
    /// Where the map came from: `mannequin`, `cmu`, `mixamo`, `daz`, `heuristic` or the map
    /// file.
    pub kind: String,
}

#[derive(Debug, thiserror::Error)]
pub enum MapError {
    #[error(transparent)]
    Input(#[from] body::InputError),
    #[error("{path}: {message}")]
    Syntax { path: PathBuf, message: String },
    #[error("{path}:{line}:{column}: {message}")]
    Invalid {
        path: PathBuf,
        line: usize,
        column: usize,
        message: String,
    },
    #[error("{0}")]
    Incomplete(String),
}

/// A built-in map: our part → the source joint's name (after any `prefix:`).
type NameMap = [(Part, &'static str); body::PART_COUNT];

const CMU: NameMap = [
    (Part::Base, "Hips"),
    (Part::Torso, "LowerBack"),
    (Part::Chest, "Spine1"),
    (Part::Head, "Neck"),
    (Part::LUpperArm, "LeftArm"),
    (Part::LLowerArm, "LeftForeArm"),
    (Part::LHand, "LeftHand"),
    (Part::RUpperArm, "RightArm"),
    (Part::RLowerArm, "RightForeArm"),
    (Part::RHand, "RightHand"),
    (Part::LUpperLeg, "LeftUpLeg"),
    (Part::LLowerLeg, "LeftLeg"),
    (Part::LFoot, "LeftFoot"),
    (Part::LToes, "LeftToeBase"),
    (Part::RUpperLeg, "RightUpLeg"),
    (Part::RLowerLeg, "RightLeg"),
    (Part::RFoot, "RightFoot"),
    (Part::RToes, "RightToeBase"),
];

const MIXAMO: NameMap = [
    (Part::Base, "Hips"),
    (Part::Torso, "Spine"),
    (Part::Chest, "Spine2"),
    (Part::Head, "Neck"),
    (Part::LUpperArm, "LeftArm"),
    (Part::LLowerArm, "LeftForeArm"),
    (Part::LHand, "LeftHand"),
    (Part::RUpperArm, "RightArm"),
    (Part::RLowerArm, "RightForeArm"),
    (Part::RHand, "RightHand"),
    (Part::LUpperLeg, "LeftUpLeg"),
    (Part::LLowerLeg, "LeftLeg"),
    (Part::LFoot, "LeftFoot"),
    (Part::LToes, "LeftToeBase"),
    (Part::RUpperLeg, "RightUpLeg"),
    (Part::RLowerLeg, "RightLeg"),
    (Part::RFoot, "RightFoot"),
    (Part::RToes, "RightToeBase"),
];

const DAZ: NameMap = [
    (Part::Base, "hip"),
    (Part::Torso, "abdomen"),
    (Part::Chest, "chest"),
    (Part::Head, "neck"),
    (Part::LUpperArm, "lShldr"),
    (Part::LLowerArm, "lForeArm"),
    (Part::LHand, "lHand"),
    (Part::RUpperArm, "rShldr"),
    (Part::RLowerArm, "rForeArm"),
    (Part::RHand, "rHand"),
    (Part::LUpperLeg, "lThigh"),
    (Part::LLowerLeg, "lShin"),
    (Part::LFoot, "lFoot"),
    (Part::LToes, "lToe"),
    (Part::RUpperLeg, "rThigh"),
    (Part::RLowerLeg, "rShin"),
    (Part::RFoot, "rFoot"),
    (Part::RToes, "rToe"),
];

/// A name without a namespace prefix (`mixamorig:Hips` → `Hips`).
fn bare(name: &str) -> &str {
    name.rsplit(':').next().unwrap_or(name)
}

/// The parts a map must cover to be worth using: the root and every limb segment.
const REQUIRED: [Part; 13] = [
    Part::Base,
    Part::LUpperArm,
    Part::LLowerArm,
    Part::LHand,
    Part::RUpperArm,
    Part::RLowerArm,
    Part::RHand,
    Part::LUpperLeg,
    Part::LLowerLeg,
    Part::LFoot,
    Part::RUpperLeg,
    Part::RLowerLeg,
    Part::RFoot,
];

impl JointMap {
    fn empty(kind: &str) -> JointMap {
        JointMap {
            sources: [None; PART_COUNT],
            kind: kind.to_string(),
        }
    }

    pub fn source(&self, part: Part) -> Option<usize> {
        self.sources[part.index()]
    }

    fn covers_required(&self) -> bool {
        REQUIRED.iter().all(|p| self.source(*p).is_some())
    }

    /// The built-in map that matches most of the skeleton's names (covering at least the root
    /// and every limb), else the heuristic.
    pub fn detect(skeleton: &Skeleton) -> Result<JointMap, MapError> {
        let (names, parents) = names_and_parents(skeleton);
        JointMap::detect_names(&names, &parents)
    }

    fn detect_names(names: &[String], parents: &[Option<usize>]) -> Result<JointMap, MapError> {
        let find = |wanted: &str| names.iter().position(|n| bare(n) == wanted);
        // Our own export names every part.
        let mut ours = JointMap::empty("mannequin");
        for part in Part::ALL {
            ours.sources[part.index()] = find(part.name());
        }
        if ours.sources.iter().all(Option::is_some) {
            return Ok(ours);
        }
        let builtin = [("cmu", &CMU), ("mixamo", &MIXAMO), ("daz", &DAZ)]
            .into_iter()
            .map(|(kind, table)| {
                let mut map = JointMap::empty(kind);
                for (part, name) in table {
                    map.sources[part.index()] = find(name);
                }
                map
            })
            .filter(JointMap::covers_required)
            .max_by_key(|map| map.sources.iter().flatten().count());
        if let Some(map) = builtin {
            return Ok(map);
        }
        let map = heuristic(names, parents);
        if map.covers_required() {
            Ok(map)
        } else {
            let missing: Vec<&str> = REQUIRED
                .iter()
                .filter(|p| map.source(**p).is_none())
                .map(|p| p.name())
                .collect();
            Err(MapError::Incomplete(format!(
                "no joint of the source skeleton could be matched to our {}; give a map file \
                 (--map FILE, TOML: \"their joint\" = \"our joint\")",
                missing.join(", ")
            )))
        }
    }

    /// A user's map file: `"their joint" = "our joint"` lines (our joints by name, or `base`).
    pub fn load(path: &Path, skeleton: &Skeleton) -> Result<JointMap, MapError> {
        let text = body::read_text(path)?;
        JointMap::parse(&text, path, &names_and_parents(skeleton).0)
    }

    pub fn parse(text: &str, path: &Path, names: &[String]) -> Result<JointMap, MapError> {
        let table: BTreeMap<toml::Spanned<String>, toml::Spanned<String>> = toml::from_str(text)
            .map_err(|e| MapError::Syntax {
                path: path.to_path_buf(),
                message: e.to_string(),
            })?;
        let invalid = |span: std::ops::Range<usize>, message: String| {
            let (line, column) = line_column(text, span.start);
            MapError::Invalid {
                path: path.to_path_buf(),
                line,
                column,
                message,
            }
        };
        let mut map = JointMap::empty(&path.display().to_string());
        for (theirs, ours) in &table {
            let source = names
                .iter()
                .position(|n| n == theirs.get_ref())
                .ok_or_else(|| {
                    invalid(
                        theirs.span(),
                        format!(
                            "the source skeleton has no joint `{}`; it has: {}",
                            theirs.get_ref(),
                            names.join(", ")
                        ),
                    )
                })?;
            let part = part_by_joint_name(ours.get_ref()).ok_or_else(|| {
                invalid(
                    ours.span(),
                    format!(
                        "unknown joint `{}`; expected `base` or one of: {}",
                        ours.get_ref(),
                        name_list(&Joint::ALL, |j| j.name())
                    ),
                )
            })?;
            if map.sources[part.index()].is_some() {
                return Err(invalid(
                    ours.span(),
                    format!("`{}` is mapped twice", ours.get_ref()),
                ));
            }
            map.sources[part.index()] = Some(source);
        }
        if map.source(Part::Base).is_none() {
            return Err(MapError::Syntax {
                path: path.to_path_buf(),
                message: "the map must give the source joint of `base` (the root)".into(),
            });
        }
        Ok(map)
    }
}

fn names_and_parents(skeleton: &Skeleton) -> (Vec<String>, Vec<Option<usize>>) {
    skeleton
        .joints()
        .iter()
        .map(|j| (j.name().to_string(), j.parent()))
        .unzip()
}

/// Our part for a joint name as users write it: the joint that moves it, or `base`.
fn part_by_joint_name(name: &str) -> Option<Part> {
    if name == "base" {
        return Some(Part::Base);
    }
    Joint::from_name(name).map(Joint::child)
}

/// Side of a source joint from its name: `Left…`, `L…` or `l…` followed by a capital, `…_l`.
fn name_side(name: &str) -> Option<bool> {
    let bare = bare(name);
    let lower = bare.to_ascii_lowercase();
    let capital_after = |prefix: usize| {
        bare[prefix..]
            .chars()
            .next()
            .is_some_and(char::is_uppercase)
    };
    if lower.starts_with("left") || lower.ends_with("_l") || lower.ends_with(".l") {
        Some(true)
    } else if lower.starts_with("right") || lower.ends_with("_r") || lower.ends_with(".r") {
        Some(false)
    } else if (bare.starts_with('L') || bare.starts_with('l')) && bare.len() > 1 && capital_after(1)
    {
        Some(true)
    } else if (bare.starts_with('R') || bare.starts_with('r')) && bare.len() > 1 && capital_after(1)
    {
        Some(false)
    } else {
        None
    }
}

/// From names and structure: the hand and foot by keyword, then their chains upward (the
/// parent of the lower arm is the upper arm, whatever it is called); the spine is the chain
/// from the root to where the arms branch.
fn heuristic(names: &[String], parents: &[Option<usize>]) -> JointMap {
    let mut map = JointMap::empty("heuristic");
    let lower: Vec<String> = names.iter().map(|n| bare(n).to_ascii_lowercase()).collect();
    let find = |keywords: &[&str], left: bool| {
        (0..names.len()).find(|&j| {
            name_side(&names[j]) == Some(left) && keywords.iter().any(|k| lower[j].contains(k))
        })
    };
    let parent = |j: usize| parents.get(j).copied().flatten();
    map.sources[Part::Base.index()] = parents.iter().position(Option::is_none);
    for left in [true, false] {
        let (hand, lower_arm, upper_arm, foot, lower_leg, upper_leg, toes) = if left {
            (
                Part::LHand,
                Part::LLowerArm,
                Part::LUpperArm,
                Part::LFoot,
                Part::LLowerLeg,
                Part::LUpperLeg,
                Part::LToes,
            )
        } else {
            (
                Part::RHand,
                Part::RLowerArm,
                Part::RUpperArm,
                Part::RFoot,
                Part::RLowerLeg,
                Part::RUpperLeg,
                Part::RToes,
            )
        };
        let hand_joint = find(&["wrist", "hand"], left);
        let elbow = find(&["elbow", "forearm", "lowerarm"], left).or(hand_joint.and_then(parent));
        map.sources[hand.index()] = hand_joint;
        map.sources[lower_arm.index()] = elbow;
        map.sources[upper_arm.index()] = elbow.and_then(parent);
        let ankle = find(&["ankle", "foot"], left);
        let knee = find(&["knee", "shin", "calf", "lowerleg"], left).or(ankle.and_then(parent));
        map.sources[foot.index()] = ankle;
        map.sources[lower_leg.index()] = knee;
        map.sources[upper_leg.index()] = knee.and_then(parent);
        map.sources[toes.index()] =
            find(&["toe"], left).filter(|t| ankle.is_some_and(|a| parent(*t) == Some(a)));
    }
    // The spine: from the root up to the joint the upper arms hang from (through any clavicle).
    let root = map.source(Part::Base);
    let shoulder_branch = map.source(Part::LUpperArm).and_then(|arm| {
        let mut j = parent(arm)?;
        while name_side(&names[j]).is_some() {
            j = parent(j)?;
        }
        Some(j)
    });
    if let (Some(root), Some(top)) = (root, shoulder_branch) {
        let mut chain = vec![top];
        let mut j = top;
        while let Some(p) = parent(j) {
            if p == root {
                break;
            }
            chain.push(p);
            j = p;
        }
        chain.reverse(); // from just above the root up to the branch
        map.sources[Part::Torso.index()] = chain.first().copied();
        if chain.len() > 1 {
            map.sources[Part::Chest.index()] = chain.last().copied();
        }
        let neck =
            (0..names.len()).find(|&j| parent(j) == Some(top) && name_side(&names[j]).is_none());
        map.sources[Part::Head.index()] = neck;
    }
    map
}

#[cfg(test)]
mod tests {
    use super::*;

    fn skeleton(joints: &[(&str, Option<usize>)]) -> (Vec<String>, Vec<Option<usize>>) {
        (
            joints.iter().map(|(n, _)| n.to_string()).collect(),
            joints.iter().map(|(_, p)| *p).collect(),
        )
    }

    /// The bvh_anim "mocapbank" layout: its LeftShoulder is the upper arm, not a clavicle.
    fn mocapbank() -> (Vec<String>, Vec<Option<usize>>) {
        skeleton(&[
            ("Hips", None),
            ("Chest", Some(0)),
            ("Chest2", Some(1)),
            ("LeftCollar", Some(2)),
            ("LeftShoulder", Some(3)),
            ("LeftElbow", Some(4)),
            ("LeftWrist", Some(5)),
            ("RightCollar", Some(2)),
            ("RightShoulder", Some(7)),
            ("RightElbow", Some(8)),
            ("RightWrist", Some(9)),
            ("Neck", Some(2)),
            ("Head", Some(11)),
            ("LeftHip", Some(0)),
            ("LeftKnee", Some(13)),
            ("LeftAnkle", Some(14)),
            ("RightHip", Some(0)),
            ("RightKnee", Some(16)),
            ("RightAnkle", Some(17)),
        ])
    }

    #[test]
    fn the_heuristic_follows_structure_not_only_names() {
        let (names, parents) = mocapbank();
        let map = JointMap::detect_names(&names, &parents).unwrap();
        assert_eq!(map.kind, "heuristic");
        let name = |p: Part| map.source(p).map(|j| names[j].as_str());
        assert_eq!(name(Part::LUpperArm), Some("LeftShoulder"));
        assert_eq!(name(Part::RLowerArm), Some("RightElbow"));
        assert_eq!(name(Part::LUpperLeg), Some("LeftHip"));
        assert_eq!(name(Part::RFoot), Some("RightAnkle"));
        assert_eq!(name(Part::Torso), Some("Chest"));
        assert_eq!(name(Part::Chest), Some("Chest2"));
        assert_eq!(name(Part::Head), Some("Neck"));
        assert_eq!(name(Part::LToes), None);
    }

    #[test]
    fn mixamo_names_match_through_their_prefix() {
        let names: Vec<String> = MIXAMO
            .iter()
            .map(|(_, n)| format!("mixamorig:{n}"))
            .collect();
        let parents = vec![None; names.len()];
        let map = JointMap::detect_names(&names, &parents).unwrap();
        assert_eq!(map.kind, "mixamo");
        assert_eq!(map.source(Part::Chest), Some(2), "Spine2, not CMU's Spine1");
        assert_eq!(map.source(Part::RToes), Some(names.len() - 1));
    }

    #[test]
    fn sides_are_read_from_every_common_spelling() {
        for (name, side) in [
            ("LeftArm", Some(true)),
            ("lShldr", Some(true)),
            ("RightUpLeg", Some(false)),
            ("rThigh", Some(false)),
            ("thigh_l", Some(true)),
            ("Hips", None),
            ("head", None),
            ("lowerback", None),
        ] {
            assert_eq!(name_side(name), side, "{name}");
        }
    }

    #[test]
    fn a_map_file_names_unknown_joints_by_line() {
        let (names, _) = mocapbank();
        let ok = "Hips = \"base\"\nLeftShoulder = \"l_shoulder\"\n";
        let map = JointMap::parse(ok, Path::new("m.toml"), &names).unwrap();
        assert_eq!(map.source(Part::LUpperArm), Some(4));
        let bad_ours = "Hips = \"base\"\nLeftShoulder = \"l_shoulda\"\n";
        let error = JointMap::parse(bad_ours, Path::new("m.toml"), &names)
            .unwrap_err()
            .to_string();
        assert!(
            error.starts_with("m.toml:2:16: unknown joint `l_shoulda`"),
            "{error}"
        );
        let bad_theirs = "Hips = \"base\"\nLeftArm = \"l_shoulder\"\n";
        let error = JointMap::parse(bad_theirs, Path::new("m.toml"), &names)
            .unwrap_err()
            .to_string();
        assert!(
            error.contains("m.toml:2:1: the source skeleton has no joint `LeftArm`"),
            "{error}"
        );
        let twice = "Hips = \"base\"\nLeftElbow = \"l_elbow\"\nLeftWrist = \"l_elbow\"\n";
        assert!(JointMap::parse(twice, Path::new("m.toml"), &names).is_err());
    }

    #[test]
    fn a_skeleton_without_limbs_is_refused_with_what_is_missing() {
        let (names, parents) = skeleton(&[("Root", None), ("Thing", Some(0))]);
        let error = JointMap::detect_names(&names, &parents)
            .unwrap_err()
            .to_string();
        assert!(
            error.contains("l_upper_arm") && error.contains("--map"),
            "{error}"
        );
    }
}
