//! The expert's swing as a ghost in the trainee's scene: played through the alignment so that
//! each phase lines up, turned (by the analysis) to face as the trainee does at address and
//! moved onto the spot where the trainee stands then (captures are made in different places of
//! different labs), drawn in one pale colour; and the trainee's parts coloured by their
//! deviation on request.

use std::path::{Path, PathBuf};

use body::{Body, Part, PosedBody, PART_COUNT};
use glam::{Affine3A, Mat4, Vec3};
use render::Primitive;

use crate::compare_cmd::{Analysis, Sources};
use crate::report::heat_color_linear;
use crate::scene::body_primitives;

/// The ghost's colour (linear RGB): a pale grey-blue that no part of the trainee has.
pub const GHOST_COLOR: [f32; 4] = [0.55, 0.62, 0.75, 1.0];
/// The ghost's boxes and spheres are drawn a little thinner (its skin a little inside), so where both bodies coincide the trainee shows and
/// the ghost appears only where the expert's body leaves the trainee's.
const GHOST_THINNING: f32 = 0.97;
/// Beside the trainee, the ghost stands this many statures to the right (world +x, the
/// screen's right before the view turns).
const BESIDE_STATURES: f32 = 0.45;
/// Deviations at this many degrees or more are drawn at the top of the heat scale.
const HEAT_FULL_SCALE_DEG: f64 = 20.0;

pub struct Ghost {
    file: PathBuf,
    analysis: Analysis,
    /// From where the expert stands at address to where the trainee does.
    placement: Affine3A,
    heat: [[f32; 4]; PART_COUNT],
    pub shown: bool,
    pub heat_shown: bool,
    /// Beside the trainee rather than over it.
    pub beside: bool,
}

impl Ghost {
    /// The expert's swing in `expert` (made on `expert_body`) against the trainee's in
    /// `trainee`, both on `body`.
    pub fn load(
        trainee: &Path,
        expert: &Path,
        body: &Body,
        expert_body: &Body,
    ) -> anyhow::Result<Ghost> {
        let analysis = Analysis::new(
            Sources {
                trainee,
                expert,
                trainee_events: None,
                expert_events: None,
            },
            body,
            expert_body,
            swing::DtwOptions::default(),
        )?;
        // The analysis turned the expert to the trainee's facing; it is moved onto its spot.
        let spot = |side: &crate::compare_cmd::Side| {
            let pelvis = side.features.frames[side.events.address].pelvis;
            Vec3::new(pelvis.x, 0.0, pelvis.z)
        };
        let placement =
            Affine3A::from_translation(spot(&analysis.trainee) - spot(&analysis.expert));
        let parts = crate::compare_cmd::part_deviations(&analysis.deviations);
        let heat = std::array::from_fn(|part| heat_color_linear(parts[part] / HEAT_FULL_SCALE_DEG));
        tracing::info!(
            "{} is the ghost: aligned on the events, {:.1}° apart overall",
            expert.display(),
            analysis.distance
        );
        Ok(Ghost {
            file: expert.to_path_buf(),
            analysis,
            placement,
            heat,
            shown: true,
            heat_shown: false,
            beside: false,
        })
    }

    /// This ghost, shown the way `earlier` was.
    pub fn shown_as(self, earlier: &Ghost) -> Ghost {
        Ghost {
            shown: earlier.shown,
            heat_shown: earlier.heat_shown,
            beside: earlier.beside,
            ..self
        }
    }

    pub fn file(&self) -> &Path {
        &self.file
    }

    /// The frame of the trainee's swing event `name`.
    pub fn event_frame(&self, name: &str) -> anyhow::Result<u64> {
        self.analysis
            .trainee
            .events
            .named()
            .into_iter()
            .find(|(event, _)| *event == name)
            .map(|(_, frame)| frame as u64)
            .ok_or_else(|| {
                anyhow::anyhow!(
                    "no swing event `{name}`; the events are: {}",
                    swing::EVENT_NAMES.join(", ")
                )
            })
    }

    /// The expert's frame (fractional) matched to the trainee's `frame`.
    pub fn expert_frame(&self, frame: u64) -> f64 {
        self.analysis.map.expert_frame(frame as f64)
    }

    /// The expert posed as it matches the trainee's `frame`, placed in the trainee's spot.
    pub fn pose(&self, body: &Body, frame: u64, out: &mut PosedBody) {
        let clip = &self.analysis.expert.clip;
        let rate = self.analysis.expert.features.frame_rate;
        let time = clip.frame_time(0, rate) + (self.expert_frame(frame) / f64::from(rate)) as f32;
        body.pose_into_grounded(&clip.sample(time), clip.ground, out);
        let aside = if self.beside {
            Vec3::X * BESIDE_STATURES * body.standing_height()
        } else {
            Vec3::ZERO
        };
        let placement = Affine3A::from_translation(aside) * self.placement;
        for part in &mut out.parts {
            *part = placement * *part;
        }
    }

    /// How the expert's motion meets the floor.
    pub fn ground(&self) -> body::Ground {
        self.analysis.expert.clip.ground
    }

    /// The ghost's primitives for the expert posed in `posed`.
    pub fn primitives<'a>(
        &self,
        body: &'a Body,
        posed: &'a PosedBody,
    ) -> impl Iterator<Item = Primitive> + 'a {
        body_primitives(body, posed, |_, _| GHOST_COLOR).map(|p| Primitive {
            transform: p.transform * Mat4::from_scale(Vec3::splat(GHOST_THINNING)),
            ..p
        })
    }

    /// A trainee part's colour on the heat scale of its deviation over the swing.
    pub fn heat(&self, part: Part) -> [f32; 4] {
        self.heat[part.index()]
    }
}
