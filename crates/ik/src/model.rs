//! The body as the solver sees it: the variables (the root's position and orientation, three
//! angles per joint), their bounds from the person's joint limits, forward kinematics in f64
//! and each marker's derivative with respect to every variable above it (the analytic
//! Jacobian: a rotation about axis `a` at pivot `o` moves a point `m` by `a × (m − o)`).
//!
//! The variables form a tree, as the parts do: a marker moves with the variables of its part's
//! chain only (its part's, its parent's, … the root's). [`Model::chain`] lists them, each
//! variable followed by its ancestors, which is all the solver needs to keep its normal
//! equations sparse. Each variable moves every point of its part's subtree alike, by a
//! [`Twist`]: the Jacobian of any marker is the twists of its chain applied to its position.

use body::{
    Axis, Body, Ground, Joint, JointLimits, Part, Pose, PosedBody, JOINT_COUNT, PART_COUNT,
};
use glam::{DMat3, DQuat, DVec3, EulerRot, Vec3};
use markers::PlacedSet;

/// Root translation (3, metres), root rotation (3, a turn in radians about the world axes,
/// always 0 at a state: the orientation itself is the state's quaternion), then x, y, z degrees
/// of each joint in [`Joint::ALL`] order.
pub const VARS: usize = 6 + 3 * JOINT_COUNT;
const ROOT_ROTATION: usize = 3;
const DEGREE: f64 = std::f64::consts::PI / 180.0;
/// The longest chain of variables: a hand's (the root's six, then the waist, chest, shoulder,
/// elbow and wrist, three each at most).
pub const DEPTH: usize = 6 + 3 * 5;

pub fn joint_var(joint: Joint, axis: Axis) -> usize {
    6 + 3 * joint.index() + axis.index()
}

/// A pose in the solver's terms.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct State {
    /// The base's displacement from its standing place (the pose's translation).
    pub translation: DVec3,
    pub root: DQuat,
    /// Degrees, `3 * joint + axis`.
    pub angles: [f64; 3 * JOINT_COUNT],
}

impl Default for State {
    fn default() -> Self {
        State {
            translation: DVec3::ZERO,
            root: DQuat::IDENTITY,
            angles: [0.0; 3 * JOINT_COUNT],
        }
    }
}

impl State {
    pub fn is_finite(&self) -> bool {
        self.translation.is_finite()
            && self.root.is_finite()
            && self.angles.iter().all(|a| a.is_finite())
    }

    /// The pose to play: the root's orientation as the base's x-y-z degrees.
    pub fn to_pose(&self) -> Pose {
        let mut pose = Pose {
            translation: self.translation.as_vec3(),
            ..Pose::default()
        };
        let (x, y, z) = DMat3::from_quat(self.root).to_euler(EulerRot::XYZ);
        pose.rotations[Part::Base.index()] = Vec3::new(
            x.to_degrees() as f32,
            y.to_degrees() as f32,
            z.to_degrees() as f32,
        );
        for joint in Joint::ALL {
            let a = &self.angles[3 * joint.index()..3 * joint.index() + 3];
            pose.rotations[joint.child().index()] =
                Vec3::new(a[0] as f32, a[1] as f32, a[2] as f32);
        }
        pose
    }

    /// The state of a pose (the inverse of [`State::to_pose`]).
    pub fn from_pose(pose: &Pose) -> State {
        let base = pose.rotations[Part::Base.index()].as_dvec3() * DEGREE;
        let mut state = State {
            translation: pose.translation.as_dvec3(),
            root: DQuat::from_euler(EulerRot::XYZ, base.x, base.y, base.z),
            ..State::default()
        };
        for joint in Joint::ALL {
            for axis in Axis::ALL {
                state.angles[3 * joint.index() + axis.index()] =
                    f64::from(pose.angle(joint.child(), axis));
            }
        }
        state
    }

    /// Between two states: positions and angles linearly, the orientation along the shorter arc.
    pub fn lerp(&self, other: &State, t: f64) -> State {
        let mut out = State {
            translation: self.translation.lerp(other.translation, t),
            root: self.root.slerp(other.root, t),
            ..*self
        };
        for (o, (a, b)) in out
            .angles
            .iter_mut()
            .zip(self.angles.iter().zip(&other.angles))
        {
            *o = a + (b - a) * t;
        }
        out
    }
}

/// How one variable moves the points of its part's subtree: a point at `p` (from the base's
/// joint, [`Model::centre`]) moves by `linear + angular × p` per unit of the variable (a metre,
/// a radian turned, or a degree of a joint angle).
#[derive(Clone, Copy, Debug, Default)]
pub struct Twist {
    pub angular: DVec3,
    pub linear: DVec3,
}

impl Twist {
    pub fn at(&self, p: DVec3) -> DVec3 {
        self.linear + self.angular.cross(p)
    }
}

/// One marker on the model: its part, where on it, how much it counts.
#[derive(Clone, Copy, Debug)]
struct ModelMarker {
    part: Part,
    local: DVec3,
    weight: f64,
}

/// Every part's world rotation and joint position for one state, and the world axes its three
/// angles turn about (the x-y-z order's: the parent's x, the parent's y turned by x, the part's
/// own z; the world's axes for the root).
#[derive(Clone, Debug)]
pub struct Frames {
    rotation: [DMat3; PART_COUNT],
    origin: [DVec3; PART_COUNT],
    axes: [[DVec3; 3]; PART_COUNT],
}

pub struct Model {
    offsets: [DVec3; PART_COUNT],
    /// Where the base stands at rest with a zero translation (ground as captured).
    base_rest: DVec3,
    markers: Vec<ModelMarker>,
    /// Bounds per variable: ±∞ for the root, the person's range for each joint axis.
    pub lower: [f64; VARS],
    pub upper: [f64; VARS],
    /// Each part's joint (none for the base).
    joints: [Option<Joint>; PART_COUNT],
    /// The part each variable turns or moves.
    var_parts: [Part; VARS],
    /// Each solved variable's chain: itself, then its ancestors (empty for the others).
    var_chains: [Vec<usize>; VARS],
    /// The variables solved for, ancestors before descendants: the free ones (see
    /// [`Model::is_free`]) of the parts that carry a marker or have one below them. The others
    /// move no marker and stay where the state has them.
    order: Vec<usize>,
}

impl Model {
    /// Every joint's range is a hard bound here, whether or not the profile marks it `clamped`
    /// (that flag decides what playback does with a motion from elsewhere).
    pub fn new(body: &Body, limits: &JointLimits, set: &PlacedSet) -> Model {
        let mut standing = PosedBody::default();
        body.pose_into_grounded(&Pose::default(), Ground::Capture, &mut standing);
        let mut lower = [f64::NEG_INFINITY; VARS];
        let mut upper = [f64::INFINITY; VARS];
        for joint in Joint::ALL {
            for axis in Axis::ALL {
                let range = limits.get(joint).range(axis);
                lower[joint_var(joint, axis)] = f64::from(range.min);
                upper[joint_var(joint, axis)] = f64::from(range.max);
            }
        }
        let joints = Part::ALL.map(Part::joint);
        let mut carries_markers = [false; PART_COUNT];
        for marker in &set.markers {
            for part in std::iter::successors(Some(marker.part), |p| p.parent()) {
                carries_markers[part.index()] = true;
            }
        }
        let solved = |v: usize| lower[v] < upper[v];
        let mut var_parts = [Part::Base; VARS];
        let mut part_chains: [Vec<usize>; PART_COUNT] = Default::default();
        let mut var_chains: [Vec<usize>; VARS] = std::array::from_fn(|_| Vec::new());
        let mut order = Vec::with_capacity(VARS);
        for part in Part::TOP_DOWN {
            let own: Vec<usize> = match joints[part.index()] {
                Some(joint) => Axis::ALL.map(|axis| joint_var(joint, axis)).to_vec(),
                None => (0..6).collect(),
            };
            let mut chain = part
                .parent()
                .map_or(Vec::new(), |p| part_chains[p.index()].clone());
            for v in own {
                var_parts[v] = part;
                if solved(v) && carries_markers[part.index()] {
                    chain.insert(0, v);
                    var_chains[v] = chain.clone();
                    order.push(v);
                }
            }
            assert!(chain.len() <= DEPTH, "{part:?}: {} variables", chain.len());
            part_chains[part.index()] = chain;
        }
        Model {
            joints,
            var_parts,
            var_chains,
            order,
            offsets: Part::ALL.map(|p| body.rest_offset(p).as_dvec3()),
            base_rest: standing.joint_position(Part::Base).as_dvec3(),
            markers: set
                .markers
                .iter()
                .map(|m| ModelMarker {
                    part: m.part,
                    local: m.local.as_dvec3(),
                    weight: f64::from(m.weight),
                })
                .collect(),
            lower,
            upper,
        }
    }

    /// A free variable's chain: itself, then every free variable above it.
    pub fn chain(&self, var: usize) -> &[usize] {
        &self.var_chains[var]
    }

    /// The free variables, every one after its ancestors.
    pub fn order(&self) -> &[usize] {
        &self.order
    }

    pub fn marker_count(&self) -> usize {
        self.markers.len()
    }

    pub fn weight(&self, marker: usize) -> f64 {
        self.markers[marker].weight
    }

    pub fn marker_part(&self, marker: usize) -> Part {
        self.markers[marker].part
    }

    /// The part a variable turns or moves (with every part below it).
    pub fn var_part(&self, var: usize) -> Part {
        self.var_parts[var]
    }

    /// A variable that can move: the root's, and joint axes whose range is not a single value.
    pub fn is_free(&self, var: usize) -> bool {
        self.lower[var] < self.upper[var]
    }

    pub fn forward(&self, state: &State) -> Frames {
        let mut frames = Frames {
            rotation: [DMat3::IDENTITY; PART_COUNT],
            origin: [DVec3::ZERO; PART_COUNT],
            axes: [[DVec3::X, DVec3::Y, DVec3::Z]; PART_COUNT],
        };
        for part in Part::TOP_DOWN {
            let i = part.index();
            match (part.parent(), self.joints[i]) {
                (Some(parent), Some(joint)) => {
                    let p = parent.index();
                    let basis = frames.rotation[p];
                    let a = &state.angles[3 * joint.index()..3 * joint.index() + 3];
                    let (sx, cx) = (a[0] * DEGREE).sin_cos();
                    let (sy, cy) = (a[1] * DEGREE).sin_cos();
                    let (sz, cz) = (a[2] * DEGREE).sin_cos();
                    // basis · Rx · Ry · Rz, one column at a time.
                    let y1 = basis.y_axis * cx + basis.z_axis * sx;
                    let z1 = basis.z_axis * cx - basis.y_axis * sx;
                    let x2 = basis.x_axis * cy - z1 * sy;
                    let z2 = basis.x_axis * sy + z1 * cy;
                    frames.rotation[i] = DMat3::from_cols(x2 * cz + y1 * sz, y1 * cz - x2 * sz, z2);
                    frames.axes[i] = [basis.x_axis, y1, z2];
                    frames.origin[i] = frames.origin[p] + basis * self.offsets[i];
                }
                _ => {
                    frames.rotation[i] = DMat3::from_quat(state.root);
                    frames.origin[i] = self.base_rest + state.translation;
                }
            }
        }
        frames
    }

    /// Every part's world frame (f32, as the body's own kinematics give them).
    pub fn part_frames(&self, state: &State) -> Vec<glam::Affine3A> {
        let frames = self.forward(state);
        (0..PART_COUNT)
            .map(|i| glam::Affine3A {
                matrix3: frames.rotation[i].as_mat3().into(),
                translation: frames.origin[i].as_vec3().into(),
            })
            .collect()
    }

    /// A marker's world position.
    pub fn marker_position(&self, frames: &Frames, marker: usize) -> DVec3 {
        let m = &self.markers[marker];
        frames.origin[m.part.index()] + frames.rotation[m.part.index()] * m.local
    }

    /// The point the twists are taken about: the base's joint.
    pub fn centre(&self, frames: &Frames) -> DVec3 {
        frames.origin[Part::Base.index()]
    }

    /// Every solved variable's twist (zero for the others).
    pub fn twists(&self, frames: &Frames) -> [Twist; VARS] {
        let centre = self.centre(frames);
        let mut twists = [Twist::default(); VARS];
        for &var in &self.order {
            let part = self.var_parts[var].index();
            twists[var] = if var < ROOT_ROTATION {
                Twist {
                    angular: DVec3::ZERO,
                    linear: frames.axes[part][var],
                }
            } else {
                // A turn about `axis` through the joint at `o` moves `p` by axis × (p − (o − centre)).
                let (axis, scale) = if var < 6 {
                    (frames.axes[part][var - ROOT_ROTATION], 1.0)
                } else {
                    (frames.axes[part][(var - 6) % 3], DEGREE)
                };
                let pivot = frames.origin[part] - centre;
                Twist {
                    angular: axis * scale,
                    linear: pivot.cross(axis) * scale,
                }
            };
        }
        twists
    }

    /// `state` moved by `step` (a full variable vector), every joint angle kept inside its
    /// bounds: the projection of the bounded solver.
    pub fn stepped(&self, state: &State, step: &[f64; VARS]) -> State {
        let mut out = *state;
        out.translation += DVec3::new(step[0], step[1], step[2]);
        let turn = DVec3::new(step[3], step[4], step[5]);
        out.root = (DQuat::from_scaled_axis(turn) * state.root).normalize();
        for (k, angle) in out.angles.iter_mut().enumerate() {
            let var = 6 + k;
            *angle = (*angle + step[var]).clamp(self.lower[var], self.upper[var]);
        }
        out
    }

    /// The closest state inside the bounds (a start from outside them).
    pub fn projected(&self, state: &State) -> State {
        self.stepped(state, &[0.0; VARS])
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use body::Profile;

    fn setup() -> (Body, Model) {
        let profile = Profile::from_stature(1.75, "t").expect("profile");
        let body = Body::new(profile.size.clone());
        let set = markers::MarkerSet::named_or_file("gait2354").expect("set");
        let model = Model::new(&body, &profile.limits, &set.place(&body));
        (body, model)
    }

    fn some_state() -> State {
        let mut pose = Pose {
            translation: Vec3::new(0.3, -0.05, 1.0),
            ..Pose::default()
        };
        pose.rotations[Part::Base.index()] = Vec3::new(10.0, 75.0, -5.0);
        pose.set_angle(Part::LUpperLeg, Axis::X, -30.0);
        pose.set_angle(Part::LUpperLeg, Axis::Z, 10.0);
        pose.set_angle(Part::LLowerLeg, Axis::X, 45.0);
        pose.set_angle(Part::Chest, Axis::Y, 20.0);
        pose.set_angle(Part::RUpperArm, Axis::X, -60.0);
        pose.set_angle(Part::RUpperArm, Axis::Y, 30.0);
        // Every free angle strictly inside its range, so that finite differences are not cut.
        pose.set_angle(Part::LLowerArm, Axis::X, -20.0);
        pose.set_angle(Part::RLowerArm, Axis::X, -20.0);
        pose.set_angle(Part::RLowerLeg, Axis::X, 10.0);
        State::from_pose(&pose)
    }

    #[test]
    fn forward_kinematics_matches_the_body() {
        let (body, model) = setup();
        let state = some_state();
        let frames = model.forward(&state);
        let mut posed = PosedBody::default();
        body.pose_into_grounded(&state.to_pose(), Ground::Capture, &mut posed);
        for part in Part::ALL {
            let ours = frames.origin[part.index()];
            let theirs = posed.joint_position(part).as_dvec3();
            assert!(ours.distance(theirs) < 1e-5, "{part:?}: {ours} vs {theirs}");
        }
    }

    #[test]
    fn analytic_jacobian_matches_finite_differences() {
        let (_, model) = setup();
        let state = some_state();
        let frames = model.forward(&state);
        let twists = model.twists(&frames);
        let mut moved_by = vec![0; model.marker_count()];
        for marker in 0..model.marker_count() {
            let at = model.marker_position(&frames, marker);
            for &var in model.order() {
                let h = if var < 6 { 1e-6 } else { 1e-4 };
                let mut step = [0.0; VARS];
                step[var] = h;
                let plus =
                    model.marker_position(&model.forward(&model.stepped(&state, &step)), marker);
                step[var] = -h;
                let minus =
                    model.marker_position(&model.forward(&model.stepped(&state, &step)), marker);
                let numeric = (plus - minus) / (2.0 * h);
                // Only the variables of the marker's chain move it.
                let below = std::iter::successors(Some(model.marker_part(marker)), |p| p.parent())
                    .any(|p| p == model.var_part(var));
                let analytic = if below {
                    twists[var].at(at - model.centre(&frames))
                } else {
                    DVec3::ZERO
                };
                assert!(
                    analytic.distance(numeric) < 1e-6 * (1.0 + numeric.length()),
                    "marker {marker} var {var}: {analytic} vs {numeric}"
                );
                moved_by[marker] += usize::from(below);
            }
            assert!(moved_by[marker] >= 6, "marker {marker}: {moved_by:?}");
        }
    }

    #[test]
    fn states_and_poses_convert_both_ways() {
        let state = some_state();
        let again = State::from_pose(&state.to_pose());
        assert!(again.root.dot(state.root).abs() > 1.0 - 1e-9);
        assert!(again.translation.distance(state.translation) < 1e-6);
    }
}
