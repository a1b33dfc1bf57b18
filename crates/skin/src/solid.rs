//! The body's volume as smooth solids, one or more per part, sized by the measures: limbs are
//! tapered capsules with an elliptic cross-section (sections swept along the segment), the
//! trunk and head ellipsoids. Each gives an approximate signed distance (negative inside);
//! [`crate::surface`] blends them across the joints and contours the result.

use body::{Body, BodySize, Measure as M, Part, PosedBody};
use glam::Vec3;

/// A solid in the bind pose's world space.
#[derive(Clone, Copy, Debug)]
pub(crate) enum Solid {
    /// An ellipsoid with these semi-axes along x, y, z.
    Ellipsoid { centre: Vec3, radii: Vec3 },
    /// Sections swept from `a` to `b`: the radius runs from `ra` to `rb` (eased, so the side
    /// meets the rounded ends without a crease) and swells by `bulge · ra` at the middle; along
    /// `depth` the section is `aspect` times as thick as it is wide.
    Limb {
        a: Vec3,
        b: Vec3,
        ra: f32,
        rb: f32,
        bulge: f32,
        depth: Vec3,
        aspect: f32,
    },
}

/// A solid and the part it moves with.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Piece {
    pub part: Part,
    pub solid: Solid,
}

impl Solid {
    /// Approximate signed distance (exact enough near the surface for contouring and for
    /// comparing parts; negative inside) as a function of the point, with what does not depend
    /// on the point worked out once: sampling calls it at every grid point near the solid.
    pub fn distance(&self) -> Box<dyn Fn(Vec3) -> f32> {
        match *self {
            Solid::Ellipsoid { centre, radii } => {
                let (inverse, inverse_squared) = (radii.recip(), (radii * radii).recip());
                let smallest = radii.min_element();
                Box::new(move |p| {
                    let q = p - centre;
                    let k0 = (q * inverse).length();
                    let k1 = (q * inverse_squared).length();
                    if k1 < 1e-12 {
                        -smallest
                    } else {
                        k0 * (k0 - 1.0) / k1
                    }
                })
            }
            Solid::Limb {
                a,
                b,
                ra,
                rb,
                bulge,
                depth,
                aspect,
            } => {
                let length = (b - a).length();
                let u = (b - a) / length;
                // Thin the section along `depth` by measuring that component stretched.
                let stretch = 1.0 / aspect - 1.0;
                Box::new(move |p| {
                    let q = p - a;
                    let along = q.dot(u);
                    let radial = q - u * along;
                    let radial = radial + depth * (radial.dot(depth) * stretch);
                    let t = (along / length).clamp(0.0, 1.0);
                    let ease = t * t * (3.0 - 2.0 * t);
                    let swell = 16.0 * t * t * (1.0 - t) * (1.0 - t);
                    let radius = ra + (rb - ra) * ease + bulge * ra * swell;
                    (radial + u * (along - t * length)).length() - radius
                })
            }
        }
    }

    /// A box holding the solid: (lowest corner, highest corner).
    pub fn bounds(&self) -> (Vec3, Vec3) {
        match *self {
            Solid::Ellipsoid { centre, radii } => (centre - radii, centre + radii),
            Solid::Limb {
                a,
                b,
                ra,
                rb,
                bulge,
                aspect,
                ..
            } => {
                let r = Vec3::splat((ra.max(rb) + bulge.max(0.0) * ra) * aspect.max(1.0));
                (a.min(b) - r, a.max(b) + r)
            }
        }
    }
}

/// The pieces of a body in its bind pose.
pub(crate) fn pieces(body: &Body, bind: &PosedBody) -> Vec<Piece> {
    let s = body.size();
    let mut out = Vec::new();
    for part in Part::ALL {
        let frame = bind.parts[part.index()];
        for solid in part_solids(s, part) {
            let solid = match solid {
                Solid::Ellipsoid { centre, radii } => Solid::Ellipsoid {
                    centre: frame.transform_point3(centre),
                    radii,
                },
                Solid::Limb {
                    a,
                    b,
                    ra,
                    rb,
                    bulge,
                    depth,
                    aspect,
                } => Solid::Limb {
                    a: frame.transform_point3(a),
                    b: frame.transform_point3(b),
                    ra,
                    rb,
                    bulge,
                    depth: frame.transform_vector3(depth),
                    aspect,
                },
            };
            out.push(Piece { part, solid });
        }
    }
    out
}

/// How thick the trunk is front to back, relative to the seed's torso depth (its box is a
/// third of the width, flatter than a person).
const TRUNK_DEPTH: f32 = 1.35;

fn side(part: Part) -> f32 {
    match part.side() {
        body::Side::Right => -1.0,
        _ => 1.0,
    }
}

/// A limb hanging straight down from the part's joint (its frame's origin), sections wide in x,
/// thin in z.
fn hanging(top: f32, bottom: f32, ra: f32, rb: f32, bulge: f32, aspect: f32) -> Solid {
    Solid::Limb {
        a: Vec3::new(0.0, -top, 0.0),
        b: Vec3::new(0.0, -bottom, 0.0),
        ra,
        rb,
        bulge,
        depth: Vec3::Z,
        aspect,
    }
}

/// A part's solids in its own frame (origin at its joint), from the measures. The proportions
/// are ours (a slim adult); every length and width comes from the part's measures, so the size
/// dialog reshapes each piece.
fn part_solids(s: &BodySize, part: Part) -> Vec<Solid> {
    let g = |m| s.get(m);
    let depth = g(M::Torso) * TRUNK_DEPTH;
    match part {
        Part::Base => vec![Solid::Ellipsoid {
            centre: Vec3::new(0.0, -0.25 * g(M::BaseHeight), 0.0),
            radii: Vec3::new(
                0.42 * g(M::BaseWidth),
                0.5 * g(M::BaseHeight) + 0.8 * g(M::UpLegJointSize),
                0.55 * depth,
            ),
        }],
        Part::Torso => {
            let height = g(M::TorsoHeight) - g(M::ChestHeight);
            vec![Solid::Ellipsoid {
                centre: Vec3::new(0.0, g(M::TorsoJointSize) + 0.45 * height, 0.0),
                radii: Vec3::new(
                    0.39 * g(M::TorsoWidth),
                    0.6 * height + g(M::TorsoJointSize),
                    0.5 * depth,
                ),
            }]
        }
        Part::Chest => {
            let height = g(M::ChestHeight);
            let shoulder_y = height - g(M::UpArmJointSize);
            let shoulder_x = g(M::TorsoWidth) / 2.0 + g(M::UpArmJointSize);
            let mut solids = vec![Solid::Ellipsoid {
                centre: Vec3::new(0.0, 0.5 * height, 0.05 * depth),
                radii: Vec3::new(0.42 * g(M::TorsoWidth), 0.56 * height, 0.55 * depth),
            }];
            // From the base of the neck out to each shoulder joint: the shoulder's slope.
            for x in [1.0, -1.0] {
                solids.push(Solid::Limb {
                    a: Vec3::new(
                        x * 0.12 * g(M::TorsoWidth),
                        height - 0.6 * g(M::UpArmJointSize),
                        0.0,
                    ),
                    b: Vec3::new(x * shoulder_x, shoulder_y, 0.0),
                    ra: 0.9 * g(M::UpArmJointSize),
                    rb: 0.95 * g(M::UpArmJointSize),
                    bulge: 0.0,
                    depth: Vec3::Z,
                    aspect: 0.9,
                });
            }
            solids
        }
        Part::Head => {
            let joint = g(M::HeadJointSize);
            let (height, width) = (g(M::HeadHeight), g(M::HeadWidth));
            let radius = width / 2.0;
            let centre = joint + height / 2.0;
            let reach = (height / 2.0 - radius).max(0.0);
            vec![
                // The neck, from inside the chest to the middle of the head.
                Solid::Limb {
                    a: Vec3::new(0.0, -1.5 * joint, 0.0),
                    b: Vec3::new(0.0, centre, 0.0),
                    ra: 0.42 * radius,
                    rb: 0.38 * radius,
                    bulge: 0.0,
                    depth: Vec3::Z,
                    aspect: 1.0,
                },
                // The skull and face: deeper than wide, the jaw narrower.
                Solid::Limb {
                    a: Vec3::new(0.0, centre - reach, 0.03 * width),
                    b: Vec3::new(0.0, centre + reach, 0.0),
                    ra: 0.82 * radius,
                    rb: radius,
                    bulge: 0.05,
                    depth: Vec3::Z,
                    aspect: 1.15,
                },
            ]
        }
        Part::LUpperArm | Part::RUpperArm => {
            let (joint, length, width) =
                (g(M::UpArmJointSize), g(M::UpArmHeight), g(M::UpArmWidth));
            let elbow = joint + length + g(M::LoArmJointSize);
            vec![hanging(
                0.0,
                elbow,
                0.46 * width,
                0.36 * g(M::LoArmWidth),
                0.08,
                0.92,
            )]
        }
        Part::LLowerArm | Part::RLowerArm => {
            let (joint, length, width) =
                (g(M::LoArmJointSize), g(M::LoArmHeight), g(M::LoArmWidth));
            let wrist = joint + length + g(M::HandJointSize);
            vec![hanging(0.0, wrist, 0.38 * width, 0.26 * width, 0.12, 0.85)]
        }
        Part::LHand | Part::RHand => {
            let (joint, length, width) = (g(M::HandJointSize), g(M::Hand), g(M::HandWidth));
            let r = 0.42 * width;
            vec![hanging(
                0.3 * joint,
                joint + length - 0.5 * r,
                0.75 * r,
                0.8 * r,
                0.25,
                0.42,
            )]
        }
        Part::LUpperLeg | Part::RUpperLeg => {
            let (joint, length, width) =
                (g(M::UpLegJointSize), g(M::UpLegHeight), g(M::UpLegWidth));
            let knee = joint + length + g(M::LoLegJointSize);
            let x = side(part) * 0.1 * width;
            vec![Solid::Limb {
                a: Vec3::new(x, 0.0, 0.0),
                b: Vec3::new(0.0, -knee, 0.0),
                ra: 0.58 * width,
                rb: 0.36 * g(M::LoLegWidth),
                bulge: 0.05,
                depth: Vec3::Z,
                aspect: 0.95,
            }]
        }
        Part::LLowerLeg | Part::RLowerLeg => {
            let (joint, length, width) =
                (g(M::LoLegJointSize), g(M::LoLegHeight), g(M::LoLegWidth));
            let ankle = joint + length + g(M::FootJointSize);
            vec![hanging(0.0, ankle, 0.36 * width, 0.22 * width, 0.3, 1.0)]
        }
        Part::LFoot | Part::RFoot => {
            let joint = g(M::FootJointSize);
            let (height, width) = (g(M::FootHeight), g(M::FootWidth));
            let sole = -(joint + height);
            let toe_z = g(M::Foot) - width / 2.0 - g(M::ToeLength);
            let (heel_r, ball_r) = (0.3 * width, 0.45 * width);
            let aspect = 0.5 * height / ball_r;
            vec![
                // Sole sections from the heel to the ball, wide and flat, resting on the sole.
                Solid::Limb {
                    a: Vec3::new(0.0, sole + heel_r * aspect, -width / 2.0 + heel_r),
                    b: Vec3::new(0.0, sole + ball_r * aspect, toe_z - 0.5 * ball_r),
                    ra: heel_r,
                    rb: ball_r,
                    bulge: 0.0,
                    depth: Vec3::Y,
                    aspect,
                },
                // The ankle down into the foot.
                Solid::Limb {
                    a: Vec3::ZERO,
                    b: Vec3::new(0.0, sole + 0.6 * height, 0.1 * width),
                    ra: 0.26 * g(M::LoLegWidth),
                    rb: 0.3 * width,
                    bulge: 0.0,
                    depth: Vec3::Z,
                    aspect: 0.9,
                },
            ]
        }
        Part::LToes | Part::RToes => {
            let (height, width, length) = (g(M::FootHeight), g(M::FootWidth), g(M::ToeLength));
            let r = 0.42 * width;
            let aspect = 0.4 * height / r;
            let y = -height / 2.0 + r * aspect;
            vec![Solid::Limb {
                a: Vec3::new(0.0, y, 0.0),
                b: Vec3::new(0.0, y, (length - r).max(0.2 * length)),
                ra: r,
                rb: 0.85 * r,
                bulge: 0.0,
                depth: Vec3::Y,
                aspect,
            }]
        }
    }
}

/// The size of a part's joint, which sets how far its skin blends into its parent's (the
/// joint's sphere in the mannequin look; the chest and toes, which have none, use the waist's
/// and the ankle's).
pub(crate) fn joint_size(s: &BodySize, part: Part) -> f32 {
    s.get(match part {
        Part::Head => M::HeadJointSize,
        Part::Torso | Part::Base | Part::Chest => M::TorsoJointSize,
        Part::LUpperArm | Part::RUpperArm => M::UpArmJointSize,
        Part::LLowerArm | Part::RLowerArm => M::LoArmJointSize,
        Part::LHand | Part::RHand => M::HandJointSize,
        Part::LUpperLeg | Part::RUpperLeg => M::UpLegJointSize,
        Part::LLowerLeg | Part::RLowerLeg => M::LoLegJointSize,
        Part::LFoot | Part::RFoot | Part::LToes | Part::RToes => M::FootJointSize,
    })
}
