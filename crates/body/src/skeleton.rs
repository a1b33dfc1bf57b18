//! The body's hierarchy: the seed's 15 rigid parts and the three its §6.2.1 asks for (the chest,
//! splitting the torso, and the toes of each foot), each but the base hung from its parent by one
//! joint.

use serde::{Deserialize, Serialize};

/// A rigid part of the body. The first 15 are in the column order of the seed's `data.txt`, so
/// their index is also their angle column; the parts the seed did not have follow.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Part {
    Head,
    Torso,
    Base,
    LUpperArm,
    LLowerArm,
    LHand,
    LUpperLeg,
    LLowerLeg,
    LFoot,
    RUpperArm,
    RLowerArm,
    RHand,
    RUpperLeg,
    RLowerLeg,
    RFoot,
    /// The upper torso (thorax); `Torso` is the abdomen below it.
    Chest,
    LToes,
    RToes,
}

/// A joint: where a part hangs from its parent. The base has none; its rotation is the root's.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Joint {
    Neck,
    Waist,
    LShoulder,
    LElbow,
    LWrist,
    LHip,
    LKnee,
    LAnkle,
    RShoulder,
    RElbow,
    RWrist,
    RHip,
    RKnee,
    RAnkle,
    Chest,
    LToe,
    RToe,
}

/// Which side of the body a part is on (the body's left is +x).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Side {
    Centre,
    Left,
    Right,
}

pub const PART_COUNT: usize = 18;
pub const JOINT_COUNT: usize = 17;
/// The parts with an angle column in the seed's `data.txt`.
pub const SEED_PART_COUNT: usize = 15;

impl Part {
    pub const ALL: [Part; PART_COUNT] = [
        Part::Head,
        Part::Torso,
        Part::Base,
        Part::LUpperArm,
        Part::LLowerArm,
        Part::LHand,
        Part::LUpperLeg,
        Part::LLowerLeg,
        Part::LFoot,
        Part::RUpperArm,
        Part::RLowerArm,
        Part::RHand,
        Part::RUpperLeg,
        Part::RLowerLeg,
        Part::RFoot,
        Part::Chest,
        Part::LToes,
        Part::RToes,
    ];

    /// Parents before children: the order forward kinematics walks.
    pub const TOP_DOWN: [Part; PART_COUNT] = [
        Part::Base,
        Part::Torso,
        Part::Chest,
        Part::Head,
        Part::LUpperArm,
        Part::LLowerArm,
        Part::LHand,
        Part::RUpperArm,
        Part::RLowerArm,
        Part::RHand,
        Part::LUpperLeg,
        Part::LLowerLeg,
        Part::LFoot,
        Part::LToes,
        Part::RUpperLeg,
        Part::RLowerLeg,
        Part::RFoot,
        Part::RToes,
    ];

    pub fn index(self) -> usize {
        self as usize
    }

    pub fn name(self) -> &'static str {
        match self {
            Part::Head => "head",
            Part::Torso => "torso",
            Part::Base => "base",
            Part::LUpperArm => "l_upper_arm",
            Part::LLowerArm => "l_lower_arm",
            Part::LHand => "l_hand",
            Part::LUpperLeg => "l_upper_leg",
            Part::LLowerLeg => "l_lower_leg",
            Part::LFoot => "l_foot",
            Part::RUpperArm => "r_upper_arm",
            Part::RLowerArm => "r_lower_arm",
            Part::RHand => "r_hand",
            Part::RUpperLeg => "r_upper_leg",
            Part::RLowerLeg => "r_lower_leg",
            Part::RFoot => "r_foot",
            Part::Chest => "chest",
            Part::LToes => "l_toes",
            Part::RToes => "r_toes",
        }
    }

    /// The parts with a `data.txt` column, in column order.
    pub fn seed_columns() -> &'static [Part] {
        &Part::ALL[..SEED_PART_COUNT]
    }

    /// The part's angle column name in the seed's `data.txt`, if it has one.
    pub fn column_name(self) -> Option<&'static str> {
        const COLUMNS: [&str; SEED_PART_COUNT] = [
            "head", "upbody", "lobody", "l_uparm", "l_loarm", "l_hand", "l_upleg", "l_loleg",
            "l_foot", "r_uparm", "r_loarm", "r_hand", "r_upleg", "r_loleg", "r_foot",
        ];
        COLUMNS.get(self.index()).copied()
    }

    pub fn from_column_name(name: &str) -> Option<Part> {
        Part::ALL
            .into_iter()
            .find(|p| p.column_name() == Some(name))
    }

    pub fn parent(self) -> Option<Part> {
        match self {
            Part::Base => None,
            Part::Torso | Part::LUpperLeg | Part::RUpperLeg => Some(Part::Base),
            Part::Chest => Some(Part::Torso),
            Part::Head | Part::LUpperArm | Part::RUpperArm => Some(Part::Chest),
            Part::LLowerArm => Some(Part::LUpperArm),
            Part::LHand => Some(Part::LLowerArm),
            Part::RLowerArm => Some(Part::RUpperArm),
            Part::RHand => Some(Part::RLowerArm),
            Part::LLowerLeg => Some(Part::LUpperLeg),
            Part::LFoot => Some(Part::LLowerLeg),
            Part::RLowerLeg => Some(Part::RUpperLeg),
            Part::RFoot => Some(Part::RLowerLeg),
            Part::LToes => Some(Part::LFoot),
            Part::RToes => Some(Part::RFoot),
        }
    }

    /// The joint the part hangs from (none for the base, the root).
    pub fn joint(self) -> Option<Joint> {
        Joint::ALL.into_iter().find(|j| j.child() == self)
    }

    pub fn side(self) -> Side {
        match self {
            Part::Head | Part::Torso | Part::Base | Part::Chest => Side::Centre,
            Part::LUpperArm
            | Part::LLowerArm
            | Part::LHand
            | Part::LUpperLeg
            | Part::LLowerLeg
            | Part::LFoot
            | Part::LToes => Side::Left,
            _ => Side::Right,
        }
    }

    /// The same part on the other side; central parts are their own mirror.
    pub fn mirror(self) -> Part {
        use Part::*;
        const PAIRS: [(Part, Part); 7] = [
            (LUpperArm, RUpperArm),
            (LLowerArm, RLowerArm),
            (LHand, RHand),
            (LUpperLeg, RUpperLeg),
            (LLowerLeg, RLowerLeg),
            (LFoot, RFoot),
            (LToes, RToes),
        ];
        for (left, right) in PAIRS {
            if self == left {
                return right;
            }
            if self == right {
                return left;
            }
        }
        self
    }
}

impl Joint {
    pub const ALL: [Joint; JOINT_COUNT] = [
        Joint::Neck,
        Joint::Waist,
        Joint::LShoulder,
        Joint::LElbow,
        Joint::LWrist,
        Joint::LHip,
        Joint::LKnee,
        Joint::LAnkle,
        Joint::RShoulder,
        Joint::RElbow,
        Joint::RWrist,
        Joint::RHip,
        Joint::RKnee,
        Joint::RAnkle,
        Joint::Chest,
        Joint::LToe,
        Joint::RToe,
    ];

    pub fn index(self) -> usize {
        self as usize
    }

    pub fn name(self) -> &'static str {
        match self {
            Joint::Neck => "neck",
            Joint::Waist => "waist",
            Joint::LShoulder => "l_shoulder",
            Joint::LElbow => "l_elbow",
            Joint::LWrist => "l_wrist",
            Joint::LHip => "l_hip",
            Joint::LKnee => "l_knee",
            Joint::LAnkle => "l_ankle",
            Joint::RShoulder => "r_shoulder",
            Joint::RElbow => "r_elbow",
            Joint::RWrist => "r_wrist",
            Joint::RHip => "r_hip",
            Joint::RKnee => "r_knee",
            Joint::RAnkle => "r_ankle",
            Joint::Chest => "chest",
            Joint::LToe => "l_toe",
            Joint::RToe => "r_toe",
        }
    }

    pub fn from_name(name: &str) -> Option<Joint> {
        Joint::ALL.into_iter().find(|j| j.name() == name)
    }

    /// The part this joint moves. Joints are listed in the same order as their parts
    /// (skipping the base), so the mapping is by position.
    pub fn child(self) -> Part {
        let index = self.index();
        if index < Part::Base.index() {
            Part::ALL[index]
        } else {
            Part::ALL[index + 1]
        }
    }

    pub fn side(self) -> Side {
        self.child().side()
    }
}

/// A rotation axis of a joint.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Axis {
    X,
    Y,
    Z,
}

impl Axis {
    pub const ALL: [Axis; 3] = [Axis::X, Axis::Y, Axis::Z];

    pub fn index(self) -> usize {
        self as usize
    }

    pub fn name(self) -> &'static str {
        ["x", "y", "z"][self.index()]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_part_but_the_base_has_one_joint() {
        for part in Part::ALL {
            assert_eq!(part.joint().is_none(), part == Part::Base, "{part:?}");
            if let Some(joint) = part.joint() {
                assert_eq!(joint.child(), part);
            }
        }
        let mut children: Vec<_> = Joint::ALL.iter().map(|j| j.child()).collect();
        children.dedup();
        assert_eq!(children.len(), JOINT_COUNT);
    }

    #[test]
    fn top_down_order_visits_parents_first() {
        for (i, part) in Part::TOP_DOWN.iter().enumerate() {
            if let Some(parent) = part.parent() {
                let parent_at = Part::TOP_DOWN.iter().position(|p| *p == parent);
                assert!(parent_at.is_some_and(|p| p < i), "{part:?}");
            }
        }
    }

    #[test]
    fn mirror_swaps_sides_and_names() {
        for part in Part::ALL {
            let m = part.mirror();
            assert_eq!(m.mirror(), part);
            match part.side() {
                Side::Centre => assert_eq!(m, part),
                Side::Left => assert_eq!(m.name().replacen("r_", "l_", 1), part.name()),
                Side::Right => assert_eq!(m.name().replacen("l_", "r_", 1), part.name()),
            }
        }
    }

    #[test]
    fn joint_names_match_the_design() {
        let names: Vec<_> = Joint::ALL.iter().map(|j| j.name()).collect();
        for expected in [
            "waist",
            "neck",
            "l_shoulder",
            "r_shoulder",
            "l_elbow",
            "r_elbow",
            "l_wrist",
            "r_wrist",
            "l_hip",
            "r_hip",
            "l_knee",
            "r_knee",
            "l_ankle",
            "r_ankle",
            "chest",
            "l_toe",
            "r_toe",
        ] {
            assert!(names.contains(&expected), "{expected}");
        }
        assert_eq!(Joint::from_name("l_knee"), Some(Joint::LKnee));
        assert_eq!(Part::from_column_name("lobody"), Some(Part::Base));
    }
}
