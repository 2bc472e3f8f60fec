//! Orbit camera for a Z-up world. Pixel coordinates have their origin at the viewport's
//! top-left corner, x to the right and y down (like egui); the centre of the viewport is
//! `viewport / 2`.

use std::f32::consts::{FRAC_PI_2, PI, TAU};

use glam::{Mat4, Vec2, Vec3, Vec4Swizzles};

/// Looks at `target` from `distance` metres away; `azimuth` is measured in the xy plane from
/// +x towards +y, `elevation` up from the xy plane (radians).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OrbitCamera {
    pub target: Vec3,
    pub azimuth: f32,
    pub elevation: f32,
    pub distance: f32,
    /// Vertical field of view, radians.
    pub fov_y: f32,
    pub near: f32,
    pub far: f32,
}

/// Keeps the view direction away from straight up/down, where the Z-up basis degenerates.
const MAX_ELEVATION: f32 = FRAC_PI_2 - 1e-3;

impl Default for OrbitCamera {
    /// A three-quarter view of a table-top arm workspace around the origin.
    fn default() -> Self {
        Self {
            target: Vec3::new(0.0, 0.0, 0.35),
            azimuth: 0.75,
            elevation: 0.42,
            distance: 2.4,
            fov_y: 40f32.to_radians(),
            near: 0.02,
            far: 100.0,
        }
    }
}

impl OrbitCamera {
    /// Unit vector from the target towards the eye.
    fn eye_direction(&self) -> Vec3 {
        let (sa, ca) = self.azimuth.sin_cos();
        let (se, ce) = self.elevation.sin_cos();
        Vec3::new(ce * ca, ce * sa, se)
    }

    pub fn eye(&self) -> Vec3 {
        self.target + self.eye_direction() * self.distance
    }

    /// Camera basis (right, up, forward) in world space.
    pub fn basis(&self) -> (Vec3, Vec3, Vec3) {
        let forward = -self.eye_direction();
        let right = forward.cross(Vec3::Z).normalize_or(Vec3::X);
        let up = right.cross(forward);
        (right, up, forward)
    }

    pub fn view(&self) -> Mat4 {
        glam::camera::rh::view::look_at_mat4(self.eye(), self.target, Vec3::Z)
    }

    /// Perspective projection with wgpu's 0..1 depth range (glam's `directx` convention is
    /// also WebGPU's; it replaces the deprecated `Mat4::perspective_rh`).
    pub fn proj(&self, aspect: f32) -> Mat4 {
        glam::camera::rh::proj::directx::perspective(self.fov_y, aspect, self.near, self.far)
    }

    pub fn view_proj(&self, aspect: f32) -> Mat4 {
        self.proj(aspect) * self.view()
    }

    /// Rotates around the target; elevation is clamped short of the poles.
    pub fn orbit(&mut self, d_azimuth: f32, d_elevation: f32) {
        self.azimuth = (self.azimuth + d_azimuth + PI).rem_euclid(TAU) - PI;
        self.elevation = (self.elevation + d_elevation).clamp(-MAX_ELEVATION, MAX_ELEVATION);
    }

    /// Moves the target so that a point at the target's depth follows a mouse drag of
    /// (`dx_px`, `dy_px`) pixels in a viewport of `viewport` pixels.
    pub fn pan(&mut self, dx_px: f32, dy_px: f32, viewport: Vec2) {
        let metres_per_px = 2.0 * self.distance * (0.5 * self.fov_y).tan() / viewport.y.max(1.0);
        let (right, up, _) = self.basis();
        self.target += (up * dy_px - right * dx_px) * metres_per_px;
    }

    /// Multiplies the distance by `factor` (< 1 zooms in), staying beyond the near plane.
    /// Non-positive or non-finite factors are ignored.
    pub fn zoom(&mut self, factor: f32) {
        if factor > 0.0 && factor.is_finite() {
            self.distance = (self.distance * factor).clamp(self.near * 4.0, self.far * 0.5);
        }
    }

    /// Multiplies the distance by `factor` like [`Self::zoom`], moving the target so that the
    /// point at the target's depth under `pixel` stays under it (zoom toward the cursor).
    pub fn zoom_at(&mut self, factor: f32, pixel: Vec2, viewport: Vec2) {
        let (eye, dir) = self.ray(pixel, viewport);
        let along = dir.dot(self.basis().2);
        let before = self.distance;
        self.zoom(factor);
        if along > 1e-6 {
            let under = eye + dir * (before / along);
            // A scaling about `under`: the eye and the target move toward it alike.
            self.target = under + (self.target - under) * (self.distance / before);
        }
    }

    /// Places the target at `center` and backs off until a sphere of `radius` fits both the
    /// vertical and the horizontal field of view of a viewport `aspect` (width / height) wide.
    pub fn frame_sphere(&mut self, center: Vec3, radius: f32, aspect: f32) {
        let half_y = 0.5 * self.fov_y;
        let half_x = (half_y.tan() * aspect.max(1e-3)).atan();
        self.target = center;
        self.distance = (radius / half_y.min(half_x).sin()).clamp(self.near * 4.0, self.far * 0.5);
    }

    /// World-space ray (origin at the eye, unit direction) through `pixel`, for picking.
    pub fn ray(&self, pixel: Vec2, viewport: Vec2) -> (Vec3, Vec3) {
        let ndc = Vec2::new(
            2.0 * pixel.x / viewport.x - 1.0,
            1.0 - 2.0 * pixel.y / viewport.y,
        );
        let half_h = (0.5 * self.fov_y).tan();
        let half_w = half_h * viewport.x / viewport.y;
        let (right, up, forward) = self.basis();
        let dir = forward + right * (ndc.x * half_w) + up * (ndc.y * half_h);
        (self.eye(), dir.normalize())
    }

    /// Pixel position of `world`, or `None` when it is behind the camera.
    pub fn project(&self, world: Vec3, viewport: Vec2) -> Option<Vec2> {
        let clip = self.view_proj(viewport.x / viewport.y) * world.extend(1.0);
        if clip.w <= 1e-6 {
            return None;
        }
        let ndc = clip.xy() / clip.w;
        Some(Vec2::new(
            (ndc.x + 1.0) * 0.5 * viewport.x,
            (1.0 - ndc.y) * 0.5 * viewport.y,
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const VIEWPORT: Vec2 = Vec2::new(800.0, 500.0);

    fn camera() -> OrbitCamera {
        OrbitCamera {
            target: Vec3::new(0.3, -0.2, 0.5),
            azimuth: 2.1,
            elevation: 0.6,
            distance: 3.0,
            ..Default::default()
        }
    }

    fn distance_to_ray(p: Vec3, (origin, dir): (Vec3, Vec3)) -> f32 {
        (p - origin).cross(dir).length()
    }

    #[test]
    fn target_projects_to_viewport_centre() {
        let px = camera().project(camera().target, VIEWPORT).unwrap();
        assert!((px - VIEWPORT / 2.0).length() < 1e-3, "{px}");
    }

    #[test]
    fn centre_ray_hits_target() {
        let cam = camera();
        let ray = cam.ray(VIEWPORT / 2.0, VIEWPORT);
        assert!((ray.0 - cam.eye()).length() < 1e-5);
        assert!((ray.1.length() - 1.0).abs() < 1e-5);
        assert!(distance_to_ray(cam.target, ray) < 1e-4);
    }

    #[test]
    fn ray_and_project_agree_off_centre() {
        let cam = camera();
        for pixel in [
            Vec2::new(10.0, 20.0),
            Vec2::new(790.0, 480.0),
            Vec2::new(200.0, 400.0),
        ] {
            let (o, d) = cam.ray(pixel, VIEWPORT);
            let back = cam.project(o + d * 2.5, VIEWPORT).unwrap();
            assert!((back - pixel).length() < 1e-2, "{pixel} -> {back}");
        }
    }

    #[test]
    fn projection_is_upright_and_z_up() {
        // With Z up, a point above the target appears above the centre (smaller y).
        let cam = camera();
        let above = cam.project(cam.target + Vec3::Z * 0.2, VIEWPORT).unwrap();
        assert!(above.y < VIEWPORT.y / 2.0 - 5.0, "{above}");
        assert!(cam.project(cam.eye() - cam.basis().2, VIEWPORT).is_none());
    }

    #[test]
    fn orbit_keeps_distance_and_target() {
        let mut cam = camera();
        let before = cam.eye().distance(cam.target);
        cam.orbit(1.3, -0.4);
        cam.orbit(-7.0, 5.0);
        assert!((cam.eye().distance(cam.target) - before).abs() < 1e-4);
        assert_eq!(cam.target, camera().target);
        assert!(cam.elevation <= MAX_ELEVATION && cam.azimuth.abs() <= PI);
    }

    #[test]
    fn pan_follows_the_cursor_and_zoom_scales_distance() {
        let mut cam = camera();
        // A point at the target's depth must stay under the cursor after the drag.
        let grabbed = cam.target;
        let start = cam.project(grabbed, VIEWPORT).unwrap();
        cam.pan(40.0, -25.0, VIEWPORT);
        let now = cam.project(grabbed, VIEWPORT).unwrap();
        assert!(
            (now - start - Vec2::new(40.0, -25.0)).length() < 0.05,
            "{start} -> {now}"
        );
        assert!((cam.eye().distance(cam.target) - 3.0).abs() < 1e-4);

        cam.zoom(0.5);
        assert!((cam.distance - 1.5).abs() < 1e-6);
        cam.zoom(0.0);
        assert!((cam.distance - 1.5).abs() < 1e-6);
    }

    #[test]
    fn zoom_at_keeps_the_point_under_the_cursor() {
        let mut cam = camera();
        let cursor = Vec2::new(620.0, 140.0);
        let (eye, dir) = cam.ray(cursor, VIEWPORT);
        let under = eye + dir * (cam.distance / dir.dot(cam.basis().2));
        cam.zoom_at(0.9, cursor, VIEWPORT);
        assert!((cam.distance - 2.7).abs() < 1e-5);
        let now = cam.project(under, VIEWPORT).unwrap();
        assert!((now - cursor).length() < 0.05, "{cursor} -> {now}");
        // At the centre it is a plain zoom.
        let target = cam.target;
        cam.zoom_at(0.5, VIEWPORT / 2.0, VIEWPORT);
        assert!((cam.target - target).length() < 1e-4);
    }

    #[test]
    fn a_framed_sphere_fits_narrow_and_wide_viewports() {
        let center = Vec3::new(0.2, 0.1, 0.5);
        for viewport in [Vec2::new(300.0, 600.0), Vec2::new(900.0, 300.0)] {
            let mut cam = camera();
            cam.frame_sphere(center, 0.8, viewport.x / viewport.y);
            assert_eq!(cam.target, center);
            let (right, up, forward) = cam.basis();
            // The sphere's silhouette, nearer than its equator, is inside every edge.
            for d in [right, -right, up, -up, forward, -forward] {
                let p = cam.project(center + d * 0.8, viewport).unwrap();
                assert!(
                    p.x >= 0.0 && p.y >= 0.0 && p.x <= viewport.x && p.y <= viewport.y,
                    "{viewport}: {p}"
                );
            }
            // And it fills the narrower direction: not framed from far away.
            let edge = cam.project(center + right * 0.8, viewport).unwrap();
            let top = cam.project(center + up * 0.8, viewport).unwrap();
            let fill = ((edge.x - viewport.x / 2.0) / (viewport.x / 2.0))
                .max((viewport.y / 2.0 - top.y) / (viewport.y / 2.0));
            assert!(fill > 0.85, "{viewport}: fills {fill}");
        }
    }
}
