//! Inverse kinematics: the joint angles of one person's body that best carry measured markers.
//! Per frame a bounded Levenberg–Marquardt over the root's position and orientation and three
//! angles at every joint (chest and toes included), with an analytic Jacobian, the person's
//! joint ranges as hard bounds inside the solver, warm-started from the previous frame; then
//! the trial smoothed over time and every frame solved again toward its smoothed angles.
//! Missing markers drop out; frames with too few are filled in and marked; nothing is NaN.

pub mod fit;
pub mod model;
pub mod smooth;
pub mod solver;
pub mod trial;

pub use fit::{fit_markers, fit_size, stature_from, FitError};
pub use model::{Model, State, VARS};
pub use solver::{Outcome, Prior, Settings, Solver};
pub use trial::{solve_trial, FrameReport, IkError, Report, Solution, Status, Summary, PASSES};
