//! The seed's stereo projection (thesis §2.1.5): two parallel view axes, each eye an
//! off-axis (asymmetric) frustum, never toe-in.
//!
//! The camera sits on +z at `(0, height, camera_distance)` and looks toward −z. The
//! zero-parallax plane is the plane `z = zero_parallax_z`, at distance `d` from the camera. An
//! eye offset sideways by `s = ±c/2` (left −, right +) sees a point at distance `z_c` in front
//! of the camera plane where its ray meets the zero-parallax plane, `s + (x − s)·d/z_c`, and the
//! window on that plane is shifted by `s·(1 − balance)`. With `balance = 1` this is the seed's
//!
//! ```text
//! left:  x' = (x + c/2)·d/(d − z) − c/2      right: x' = (x − c/2)·d/(d − z) + c/2
//! ```
//!
//! (z measured from the plane). `magnitude` scales `c` and `balance` scales the window shift,
//! as the seed's "stereo magnitude" and "parallax balance" adjustments do: balance 0 gives
//! symmetric frusta (everything in negative parallax), balance 1 puts the plane at zero
//! parallax, larger values push the scene behind the screen. Zero parallax then lies at
//! distance `d/balance` from the camera, and the parallax of a point (right image minus left
//! image, in units of the window's half width `w`) is `c·(balance − d/z_c)/w`: positive behind,
//! negative in front.

use glam::{Mat4, Vec2, Vec3, Vec4};

/// One of the two eyes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Eye {
    Left,
    Right,
}

impl Eye {
    pub const BOTH: [Eye; 2] = [Eye::Left, Eye::Right];

    /// −1 for the left eye, +1 for the right.
    pub fn sign(self) -> f32 {
        match self {
            Eye::Left => -1.0,
            Eye::Right => 1.0,
        }
    }
}

/// What a projection is for: the centre (mono) view or one eye.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum View {
    Mono,
    Eye(Eye),
}

impl View {
    fn sign(self) -> f32 {
        match self {
            View::Mono => 0.0,
            View::Eye(eye) => eye.sign(),
        }
    }
}

/// The stereo camera, in world units (the body's model units).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StereoCamera {
    /// World z of the camera (its x is 0; it looks toward −z).
    pub camera_distance: f32,
    /// World y of the camera and of its level view axis.
    pub height: f32,
    /// World z of the zero-parallax plane.
    pub zero_parallax_z: f32,
    /// Overall separation `c` between the two eyes, world units.
    pub eye_separation: f32,
    /// The seed's stereo magnitude adjustment: scales `eye_separation` (1 = as given).
    pub magnitude: f32,
    /// The seed's parallax balance adjustment: scales the frustum asymmetry (1 = zero parallax
    /// on the plane).
    pub balance: f32,
    /// Vertical field of view, degrees.
    pub vertical_fov_deg: f32,
    /// Turns the world about the y axis through the origin before viewing (the seed's
    /// rotation), degrees; positive turns the body's front (+z) toward +x.
    pub turn_deg: f32,
    /// The world point the view is centred on and turns about (x and z; y is ignored): moved
    /// to follow a subject that travels.
    pub centre: Vec3,
    /// Near and far clipping distances from the camera.
    pub near: f32,
    pub far: f32,
}

impl Default for StereoCamera {
    /// A comfortable view of the seed's body (about 2.6 units tall) standing at the origin:
    /// whole body in frame, zero parallax through it.
    fn default() -> Self {
        StereoCamera {
            camera_distance: 6.5,
            height: 1.3,
            zero_parallax_z: 0.0,
            eye_separation: 0.3,
            magnitude: 1.0,
            balance: 1.0,
            vertical_fov_deg: 30.0,
            turn_deg: 0.0,
            centre: Vec3::ZERO,
            near: 0.1,
            far: 50.0,
        }
    }
}

/// Nearest and farthest world z of the scene's content (the range the parallax check uses).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DepthRange {
    /// Largest z: the content nearest the camera.
    pub nearest_z: f32,
    /// Smallest z: the content farthest from the camera.
    pub farthest_z: f32,
}

/// The physical display and viewer: what turns parallax into millimetres and angles.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Screen {
    /// Width of the image on the screen, mm.
    pub width_mm: f32,
    /// Distance from the viewer's eyes to the screen, mm.
    pub viewer_distance_mm: f32,
    /// The viewer's eye separation, mm (adult mean 64).
    pub eye_separation_mm: f32,
}

impl Default for Screen {
    /// A 24-inch 16:9 monitor (531 mm wide) seen from 60 cm by an adult.
    fn default() -> Self {
        Screen {
            width_mm: 531.0,
            viewer_distance_mm: 600.0,
            eye_separation_mm: 64.0,
        }
    }
}

/// The comfort rule: screen parallax within about 1° of visual angle.
pub const COMFORT_ANGLE_DEG: f32 = 1.0;

impl Screen {
    /// Largest comfortable parallax either way, mm (1° at the viewing distance).
    pub fn comfort_limit_mm(&self) -> f32 {
        self.viewer_distance_mm * COMFORT_ANGLE_DEG.to_radians().tan()
    }

    /// Largest positive parallax: comfortable, and never beyond the eye separation (which
    /// would make the eyes diverge).
    pub fn positive_limit_mm(&self) -> f32 {
        self.comfort_limit_mm().min(self.eye_separation_mm)
    }
}

/// The parallax of a scene's depth range on a screen.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ParallaxReport {
    /// Parallax of the nearest content, mm (negative: in front of the screen).
    pub nearest_mm: f32,
    /// Parallax of the farthest content, mm (positive: behind the screen).
    pub farthest_mm: f32,
    /// The limits the check used, mm.
    pub negative_limit_mm: f32,
    pub positive_limit_mm: f32,
}

impl ParallaxReport {
    pub fn comfortable(&self) -> bool {
        let within = |p: f32| p >= -self.negative_limit_mm && p <= self.positive_limit_mm;
        within(self.nearest_mm) && within(self.farthest_mm)
    }
}

impl StereoCamera {
    /// Why the camera cannot be used, if it cannot.
    pub fn check(&self) -> Result<(), String> {
        let values = [
            self.camera_distance,
            self.height,
            self.zero_parallax_z,
            self.eye_separation,
            self.magnitude,
            self.balance,
            self.vertical_fov_deg,
            self.turn_deg,
            self.centre.x,
            self.centre.z,
            self.near,
            self.far,
        ];
        if values.iter().any(|v| !v.is_finite()) {
            return Err("every camera value must be a finite number".into());
        }
        if !(self.near > 0.0 && self.far > self.near) {
            return Err(format!(
                "clipping distances near {} and far {} must satisfy 0 < near < far",
                self.near, self.far
            ));
        }
        if self.plane_distance() <= self.near {
            return Err(format!(
                "the zero-parallax plane (z = {}) must lie in front of the camera (z = {}) by more \
                 than the near distance {}",
                self.zero_parallax_z, self.camera_distance, self.near
            ));
        }
        if !(1.0..=170.0).contains(&self.vertical_fov_deg) {
            return Err(format!(
                "vertical field of view {}° must be between 1° and 170°",
                self.vertical_fov_deg
            ));
        }
        if self.eye_separation < 0.0 || self.magnitude < 0.0 || self.balance < 0.0 {
            return Err(format!(
                "eye separation {}, magnitude {} and balance {} must not be negative",
                self.eye_separation, self.magnitude, self.balance
            ));
        }
        Ok(())
    }

    /// Distance `d` from the camera to the zero-parallax plane.
    pub fn plane_distance(&self) -> f32 {
        self.camera_distance - self.zero_parallax_z
    }

    /// The separation in effect: `eye_separation · magnitude`.
    pub fn separation(&self) -> f32 {
        self.eye_separation * self.magnitude
    }

    /// Half height of the window on the zero-parallax plane, world units.
    pub fn half_height(&self) -> f32 {
        self.plane_distance() * (self.vertical_fov_deg.to_radians() * 0.5).tan()
    }

    /// Sideways offset of a view's centre of projection, world units.
    pub fn eye_offset(&self, view: View) -> f32 {
        view.sign() * self.separation() * 0.5
    }

    /// The world moved so `centre` (on the floor) is at the origin, then turned by `turn_deg`
    /// about y: where the camera's own layout applies.
    pub fn world_to_stage(&self) -> Mat4 {
        Mat4::from_rotation_y(self.turn_deg.to_radians())
            * Mat4::from_translation(Vec3::new(-self.centre.x, 0.0, -self.centre.z))
    }

    /// Where a world point lands on the zero-parallax plane for a view, relative to the
    /// window's centre: the seed's projection (x', y'), world units.
    pub fn plane_position(&self, view: View, point: Vec3) -> Vec2 {
        let p = self.world_to_stage().transform_point3(point);
        let d = self.plane_distance();
        let s = self.eye_offset(view);
        let depth = self.camera_distance - p.z;
        let x = s + (p.x - s) * d / depth - s * (1.0 - self.balance);
        let y = (p.y - self.height) * d / depth;
        Vec2::new(x, y)
    }

    /// Normalised image position of a world point: x right and y up, both −1..1 across the
    /// image.
    pub fn project(&self, view: View, point: Vec3, aspect: f32) -> Vec2 {
        let half_height = self.half_height();
        self.plane_position(view, point) / Vec2::new(half_height * aspect, half_height)
    }

    /// Parallax (right image minus left image) of a point at world depth `z` (after the turn),
    /// in normalised image units (the image is 2 wide).
    pub fn parallax(&self, z: f32, aspect: f32) -> f32 {
        let depth = self.camera_distance - z;
        self.separation() * (self.balance - self.plane_distance() / depth)
            / (self.half_height() * aspect)
    }

    /// Parallax of a point at world depth `z` in pixels of an image `width` pixels wide.
    pub fn parallax_pixels(&self, z: f32, width: u32, height: u32) -> f32 {
        self.parallax(z, width as f32 / height as f32) * width as f32 * 0.5
    }

    /// Parallax of a point at world depth `z` on a physical screen, mm.
    pub fn parallax_mm(&self, z: f32, aspect: f32, screen: &Screen) -> f32 {
        self.parallax(z, aspect) * screen.width_mm * 0.5
    }

    /// The parallax of the nearest and farthest content on the screen, and the limits.
    /// Content nearer than the near clipping plane is clipped, so it is checked at that plane.
    pub fn check_parallax(
        &self,
        depth: DepthRange,
        aspect: f32,
        screen: &Screen,
    ) -> ParallaxReport {
        let nearest_z = depth.nearest_z.min(self.camera_distance - self.near);
        ParallaxReport {
            nearest_mm: self.parallax_mm(nearest_z, aspect, screen),
            farthest_mm: self.parallax_mm(depth.farthest_z, aspect, screen),
            negative_limit_mm: screen.comfort_limit_mm(),
            positive_limit_mm: screen.positive_limit_mm(),
        }
    }

    /// The largest overall separation (`c`, magnitude included) that keeps the depth range
    /// within the screen's limits. Parallax is proportional to `c`, so each end of the range
    /// bounds `c` on its own.
    pub fn comfortable_separation(&self, depth: DepthRange, aspect: f32, screen: &Screen) -> f32 {
        let unit = StereoCamera {
            eye_separation: 1.0,
            magnitude: 1.0,
            ..*self
        };
        let report = unit.check_parallax(depth, aspect, screen);
        [report.nearest_mm, report.farthest_mm]
            .into_iter()
            .map(|per_unit| {
                if per_unit > 0.0 {
                    report.positive_limit_mm / per_unit
                } else if per_unit < 0.0 {
                    report.negative_limit_mm / -per_unit
                } else {
                    f32::INFINITY
                }
            })
            .fold(f32::INFINITY, f32::min)
    }

    /// Zooms by moving the camera toward (`zoom` > 1) or away from (`zoom` < 1) the
    /// zero-parallax plane, keeping the plane on the subject. The separation shrinks with the
    /// distance, so the stereo of the subject looks the same, and is then limited to what
    /// keeps the scene's depth range comfortable on the screen (the seed disabled zoom in
    /// stereo because a plain dolly broke the parallax).
    pub fn zoomed(
        &self,
        zoom: f32,
        depth: DepthRange,
        aspect: f32,
        screen: &Screen,
    ) -> StereoCamera {
        let zoom = if zoom.is_finite() && zoom > 0.0 {
            zoom
        } else {
            1.0
        };
        // Keep the plane beyond the near clipping distance.
        let distance = (self.plane_distance() / zoom).max(self.near * 2.0);
        let mut camera = StereoCamera {
            camera_distance: self.zero_parallax_z + distance,
            eye_separation: self.eye_separation * distance / self.plane_distance(),
            ..*self
        };
        if camera.magnitude > 0.0 {
            let limit = camera.comfortable_separation(depth, aspect, screen) / camera.magnitude;
            camera.eye_separation = camera.eye_separation.min(limit);
        }
        camera
    }

    /// The view matrix of a view: the world turned, then moved so that view's centre of
    /// projection is at the origin looking toward −z.
    pub fn view_matrix(&self, view: View) -> Mat4 {
        let eye = Vec3::new(self.eye_offset(view), self.height, self.camera_distance);
        Mat4::from_translation(-eye) * self.world_to_stage()
    }

    /// The off-axis projection of a view, to Vulkan clip space (y down, depth 0 at `near`
    /// and 1 at `far`).
    pub fn projection_matrix(&self, view: View, aspect: f32) -> Mat4 {
        let d = self.plane_distance();
        let half_height = self.half_height();
        let half_width = half_height * aspect;
        // The window centre sits at s·(1 − balance); relative to the eye that is −s·balance.
        let shift = self.eye_offset(view) * self.balance;
        let (n, f) = (self.near, self.far);
        let a = -f / (f - n);
        Mat4::from_cols(
            Vec4::new(d / half_width, 0.0, 0.0, 0.0),
            Vec4::new(0.0, -d / half_height, 0.0, 0.0),
            Vec4::new(-shift / half_width, 0.0, a, -1.0),
            Vec4::new(0.0, 0.0, a * n, 0.0),
        )
    }

    /// Projection times view: world to Vulkan clip space for a view.
    pub fn view_projection(&self, view: View, aspect: f32) -> Mat4 {
        self.projection_matrix(view, aspect) * self.view_matrix(view)
    }

    /// Both eyes' world-to-clip matrices, left first (the order of the eye image's layers).
    pub fn eye_matrices(&self, aspect: f32) -> [Mat4; 2] {
        Eye::BOTH.map(|eye| self.view_projection(View::Eye(eye), aspect))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const ASPECT: f32 = 16.0 / 9.0;

    fn close(a: f32, b: f32, tolerance: f32) -> bool {
        (a - b).abs() <= tolerance
    }

    fn camera(zero_parallax_z: f32) -> StereoCamera {
        StereoCamera {
            zero_parallax_z,
            ..StereoCamera::default()
        }
    }

    #[test]
    fn plane_position_is_the_seeds_formula() {
        let cam = StereoCamera {
            camera_distance: 14.5 + 1.75,
            zero_parallax_z: 1.75,
            height: 0.0,
            eye_separation: 0.9,
            ..StereoCamera::default()
        };
        let (d, c) = (14.5, 0.9);
        for point in [
            Vec3::new(1.0, 2.0, 1.75 - 3.0),
            Vec3::new(-2.5, -1.0, 1.75 + 4.0),
            Vec3::new(0.3, 0.7, 1.75),
        ] {
            let z = point.z - 1.75;
            let left = cam.plane_position(View::Eye(Eye::Left), point);
            let right = cam.plane_position(View::Eye(Eye::Right), point);
            assert!(close(
                left.x,
                (point.x + c / 2.0) * d / (d - z) - c / 2.0,
                1e-5
            ));
            assert!(close(
                right.x,
                (point.x - c / 2.0) * d / (d - z) + c / 2.0,
                1e-5
            ));
            assert!(close(left.y, point.y * d / (d - z), 1e-5));
            assert!(
                close(right.y, left.y, 1e-6),
                "parallel axes: no vertical parallax"
            );
        }
    }

    #[test]
    fn parallax_sign_follows_depth() {
        let cam = camera(0.0);
        assert!(
            close(cam.parallax(0.0, ASPECT), 0.0, 1e-7),
            "zero on the plane"
        );
        assert!(
            cam.parallax(-2.0, ASPECT) > 0.0,
            "behind: right image to the right"
        );
        assert!(
            cam.parallax(2.0, ASPECT) < 0.0,
            "in front: right image to the left"
        );
    }

    #[test]
    fn parallax_matches_projected_points() {
        let cam = StereoCamera {
            balance: 1.3,
            magnitude: 1.7,
            turn_deg: 0.0,
            ..camera(-0.5)
        };
        for z in [-3.0, -0.5, 0.0, 1.5, 4.0] {
            let point = Vec3::new(0.4, 1.0, z);
            let left = cam.project(View::Eye(Eye::Left), point, ASPECT);
            let right = cam.project(View::Eye(Eye::Right), point, ASPECT);
            assert!(close(right.x - left.x, cam.parallax(z, ASPECT), 1e-5));
        }
    }

    #[test]
    fn balance_moves_the_zero_parallax_plane() {
        let cam = StereoCamera {
            balance: 1.25,
            ..camera(0.0)
        };
        let zero_at = cam.camera_distance - cam.plane_distance() / 1.25;
        assert!(close(cam.parallax(zero_at, ASPECT), 0.0, 1e-6));
        let symmetric = StereoCamera {
            balance: 0.0,
            ..camera(0.0)
        };
        assert!(
            symmetric.parallax(-40.0, ASPECT) < 0.0,
            "balance 0: all negative"
        );
    }

    #[test]
    fn magnitude_scales_parallax() {
        let cam = camera(0.0);
        let doubled = StereoCamera {
            magnitude: 2.0,
            ..cam
        };
        assert!(close(
            doubled.parallax(-2.0, ASPECT),
            2.0 * cam.parallax(-2.0, ASPECT),
            1e-6
        ));
    }

    #[test]
    fn matrices_agree_with_the_formula() {
        let cam = StereoCamera {
            turn_deg: 35.0,
            balance: 0.8,
            ..camera(0.4)
        };
        for view in [View::Mono, View::Eye(Eye::Left), View::Eye(Eye::Right)] {
            let matrix = cam.view_projection(view, ASPECT);
            for point in [Vec3::new(0.5, 2.0, -1.0), Vec3::new(-1.0, 0.0, 1.2)] {
                let clip = matrix * point.extend(1.0);
                let ndc = clip.truncate() / clip.w;
                let expected = cam.project(view, point, ASPECT);
                assert!(close(ndc.x, expected.x, 1e-5), "{view:?} x");
                assert!(close(ndc.y, -expected.y, 1e-5), "{view:?} Vulkan y is down");
                assert!((0.0..=1.0).contains(&ndc.z), "{view:?} depth in 0..1");
            }
        }
    }

    #[test]
    fn depth_maps_near_to_zero_and_far_to_one() {
        let cam = camera(0.0);
        let matrix = cam.view_projection(View::Mono, ASPECT);
        let at = |distance: f32| {
            let clip = matrix * Vec4::new(0.0, cam.height, cam.camera_distance - distance, 1.0);
            clip.z / clip.w
        };
        assert!(close(at(cam.near), 0.0, 1e-6));
        assert!(close(at(cam.far), 1.0, 1e-5));
    }

    #[test]
    fn the_eyes_never_toe_in() {
        // Parallel axes: both eyes' view matrices differ by a pure sideways translation.
        let cam = StereoCamera {
            turn_deg: 20.0,
            ..camera(0.0)
        };
        let left = cam.view_matrix(View::Eye(Eye::Left));
        let right = cam.view_matrix(View::Eye(Eye::Right));
        let difference = right * left.inverse();
        let expected = Mat4::from_translation(Vec3::new(-cam.separation(), 0.0, 0.0));
        assert!(difference.abs_diff_eq(expected, 1e-5));
    }

    #[test]
    fn the_check_rejects_impossible_cameras() {
        assert!(camera(0.0).check().is_ok());
        assert!(camera(6.5).check().is_err(), "plane at the camera");
        assert!(StereoCamera {
            near: 0.0,
            ..camera(0.0)
        }
        .check()
        .is_err());
        assert!(StereoCamera {
            eye_separation: f32::NAN,
            ..camera(0.0)
        }
        .check()
        .is_err());
    }

    #[test]
    fn comfortable_separation_reaches_the_limit_exactly() {
        let screen = Screen::default();
        let depth = DepthRange {
            nearest_z: 1.0,
            farthest_z: -4.0,
        };
        let cam = camera(0.0);
        let c = cam.comfortable_separation(depth, ASPECT, &screen);
        let at_limit = StereoCamera {
            eye_separation: c,
            ..cam
        };
        let report = at_limit.check_parallax(depth, ASPECT, &screen);
        assert!(report.comfortable());
        let worst = (report.farthest_mm - report.positive_limit_mm)
            .abs()
            .min((report.nearest_mm + report.negative_limit_mm).abs());
        assert!(worst < 1e-3, "one end sits on its limit: {report:?}");
        let beyond = StereoCamera {
            eye_separation: c * 1.05,
            ..cam
        };
        assert!(!beyond.check_parallax(depth, ASPECT, &screen).comfortable());
    }

    #[test]
    fn divergence_is_never_comfortable() {
        // A large screen: positive parallax would exceed the viewer's eye separation first.
        let screen = Screen {
            width_mm: 5000.0,
            viewer_distance_mm: 6000.0,
            eye_separation_mm: 64.0,
        };
        assert!(screen.positive_limit_mm() <= 64.0);
    }

    #[test]
    fn zoom_keeps_parallax_comfortable() {
        let screen = Screen::default();
        let depth = DepthRange {
            nearest_z: 0.4,
            farthest_z: -3.0,
        };
        let cam = camera(0.0);
        assert!(cam.check_parallax(depth, ASPECT, &screen).comfortable());
        for zoom in [0.5, 1.0, 1.5, 2.5, 4.0] {
            let zoomed = cam.zoomed(zoom, depth, ASPECT, &screen);
            assert!(zoomed.check().is_ok(), "zoom {zoom}");
            let report = zoomed.check_parallax(depth, ASPECT, &screen);
            assert!(report.comfortable(), "zoom {zoom}: {report:?}");
            assert!(close(zoomed.zero_parallax_z, cam.zero_parallax_z, 0.0));
        }
        let closer = cam.zoomed(2.0, depth, ASPECT, &screen);
        assert!(close(
            closer.plane_distance(),
            cam.plane_distance() / 2.0,
            1e-5
        ));
        // A plain dolly with the same separation would not stay comfortable.
        let dolly = StereoCamera {
            camera_distance: cam.camera_distance / 4.0,
            ..cam
        };
        assert!(!dolly.check_parallax(depth, ASPECT, &screen).comfortable());
    }

    #[test]
    fn defaults_fit_the_seed_body_comfortably() {
        let cam = StereoCamera::default();
        // The seed's body is about 2.6 units tall: it fits the window on the plane.
        assert!(cam.half_height() > 1.35 && cam.half_height() < 2.0);
        for turn_deg in [0.0, 45.0, 90.0] {
            let turned = StereoCamera { turn_deg, ..cam };
            let depth = crate::Scene::default().depth_range(&turned).unwrap();
            let report = turned.check_parallax(depth, ASPECT, &Screen::default());
            assert!(report.comfortable(), "turn {turn_deg}: {report:?}");
        }
    }
}
