//! Orbit camera: a target point, yaw and pitch around it, a distance and a vertical field of view.
//! The same camera drives the window, headless frames and the mouse ray, so a pixel means the
//! same thing in all three. y is up (the scenes' gravity points along -y); depth runs 0..1 as wgpu
//! expects.

use glam::{Mat4, Vec2, Vec3, Vec4};

/// Pitch stays short of the poles so the view's up vector never degenerates.
const PITCH_LIMIT: f32 = 1.55;
const NEAR_FRACTION: f32 = 0.01;
const FAR_FRACTION: f32 = 20.0;

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OrbitCamera {
    pub target: Vec3,
    /// Rotation about +y, radians; 0 looks along -z.
    pub yaw: f32,
    /// Elevation above the target's horizontal plane, radians.
    pub pitch: f32,
    pub distance: f32,
    /// Vertical field of view, radians.
    pub fov_y: f32,
}

/// A ray from the eye through a pixel: `origin + t direction`, t ≥ 0, `direction` of unit length.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ray {
    pub origin: Vec3,
    pub direction: Vec3,
}

impl Ray {
    pub fn at(&self, t: f32) -> Vec3 {
        self.origin + t * self.direction
    }

    /// Distance of `point` from the ray's line (points behind the origin measure to the line too).
    pub fn distance_to(&self, point: Vec3) -> f32 {
        let d = point - self.origin;
        (d - d.dot(self.direction) * self.direction).length()
    }
}

impl OrbitCamera {
    /// A three-quarter view of the box from the front, far enough that all of it is in frame.
    pub fn framing(domain_min: Vec3, domain_max: Vec3) -> Self {
        let fov_y = 45f32.to_radians();
        let radius = 0.5 * (domain_max - domain_min).length();
        Self {
            target: 0.5 * (domain_min + domain_max),
            yaw: -0.45,
            pitch: 0.35,
            distance: 1.15 * radius / (0.5 * fov_y).sin(),
            fov_y,
        }
    }

    /// Unit vector from the target towards the eye.
    pub fn backward(&self) -> Vec3 {
        let (sy, cy) = self.yaw.sin_cos();
        let (sp, cp) = self.pitch.sin_cos();
        Vec3::new(sy * cp, sp, cy * cp)
    }

    pub fn eye(&self) -> Vec3 {
        self.target + self.distance * self.backward()
    }

    pub fn view(&self) -> Mat4 {
        glam::camera::rh::view::look_at_mat4(self.eye(), self.target, Vec3::Y)
    }

    pub fn projection(&self, aspect: f32) -> Mat4 {
        glam::camera::rh::proj::directx::perspective(
            self.fov_y,
            aspect,
            NEAR_FRACTION * self.distance,
            FAR_FRACTION * self.distance,
        )
    }

    pub fn view_projection(&self, aspect: f32) -> Mat4 {
        self.projection(aspect) * self.view()
    }

    /// Turns the camera about the target by a mouse drag of (dx, dy) pixels.
    pub fn orbit(&mut self, delta: Vec2) {
        const RADIANS_PER_PIXEL: f32 = 0.008;
        self.yaw -= delta.x * RADIANS_PER_PIXEL;
        self.pitch = (self.pitch + delta.y * RADIANS_PER_PIXEL).clamp(-PITCH_LIMIT, PITCH_LIMIT);
    }

    /// Moves the target in the view plane so the scene follows a drag of `delta` pixels in a
    /// viewport `viewport_height` pixels high.
    pub fn pan(&mut self, delta: Vec2, viewport_height: f32) {
        let world_per_pixel = 2.0 * self.distance * (0.5 * self.fov_y).tan() / viewport_height.max(1.0);
        let backward = self.backward();
        let right = Vec3::Y.cross(backward).normalize();
        let up = backward.cross(right);
        self.target += world_per_pixel * (-delta.x * right + delta.y * up);
    }

    /// Zooms by wheel notches: each notch brings the eye 10% closer (negative notches move away).
    pub fn zoom(&mut self, notches: f32) {
        self.distance = (self.distance * 0.9f32.powf(notches)).clamp(1e-4, 1e6);
    }

    /// The ray through the centre of `pixel` (x right, y down, origin at the top-left corner of a
    /// `size` pixel viewport), found by unprojecting the pixel at the near and far planes.
    pub fn ray_through_pixel(&self, pixel: Vec2, size: Vec2) -> Ray {
        let ndc = Vec2::new(2.0 * pixel.x / size.x - 1.0, 1.0 - 2.0 * pixel.y / size.y);
        let inverse = self.view_projection(size.x / size.y).inverse();
        let unproject = |depth: f32| {
            let p = inverse * Vec4::new(ndc.x, ndc.y, depth, 1.0);
            p.truncate() / p.w
        };
        let near = unproject(0.0);
        let far = unproject(1.0);
        Ray { origin: self.eye(), direction: (far - near).normalize() }
    }

    /// Where `point` lands in a `size` pixel viewport (x right, y down); `None` behind the eye.
    pub fn project(&self, point: Vec3, size: Vec2) -> Option<Vec2> {
        let clip = self.view_projection(size.x / size.y) * point.extend(1.0);
        if clip.w <= 0.0 {
            return None;
        }
        let ndc = clip.truncate() / clip.w;
        Some(Vec2::new((ndc.x + 1.0) * 0.5 * size.x, (1.0 - ndc.y) * 0.5 * size.y))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn camera() -> OrbitCamera {
        OrbitCamera::framing(Vec3::ZERO, Vec3::new(1.2, 0.7, 0.3))
    }

    #[test]
    fn the_centre_pixel_looks_at_the_target() {
        let cam = camera();
        let size = Vec2::new(640.0, 480.0);
        let ray = cam.ray_through_pixel(0.5 * size, size);
        assert!((ray.origin - cam.eye()).length() < 1e-5);
        assert!(ray.distance_to(cam.target) < 1e-4 * cam.distance);
        assert!((ray.direction + cam.backward()).length() < 1e-5);
    }

    #[test]
    fn rays_and_projection_are_inverse() {
        let cam = OrbitCamera { yaw: 0.7, pitch: -0.3, ..camera() };
        let size = Vec2::new(800.0, 450.0);
        for pixel in [Vec2::new(10.0, 20.0), Vec2::new(790.0, 5.0), Vec2::new(400.0, 440.0)] {
            let ray = cam.ray_through_pixel(pixel, size);
            for t in [0.3, 1.0, 2.5] {
                let back = cam.project(ray.at(t * cam.distance), size).unwrap();
                assert!((back - pixel).length() < 0.05, "{pixel} -> {back}");
            }
        }
    }

    #[test]
    fn the_top_edge_is_half_the_field_of_view_up() {
        let cam = camera();
        let size = Vec2::new(500.0, 500.0);
        let ray = cam.ray_through_pixel(Vec2::new(250.0, 0.0), size);
        let angle = ray.direction.angle_between(-cam.backward());
        assert!((angle - 0.5 * cam.fov_y).abs() < 1e-4);
        // Up in the image is towards +y in the world for a level camera.
        let level = OrbitCamera { pitch: 0.0, ..cam };
        assert!(level.ray_through_pixel(Vec2::new(250.0, 0.0), size).direction.y > 0.0);
    }

    #[test]
    fn orbit_pan_and_zoom_move_the_eye_as_expected() {
        let mut cam = camera();
        let before = cam;
        cam.zoom(1.0);
        assert!((cam.distance / before.distance - 0.9).abs() < 1e-6);
        cam.orbit(Vec2::new(0.0, 1e6));
        assert!(cam.pitch <= PITCH_LIMIT);
        let mut panned = before;
        panned.pan(Vec2::new(100.0, 0.0), 500.0);
        // Dragging right moves the scene right, i.e. the target to the left of the view.
        let size = Vec2::new(500.0, 500.0);
        let old_target_on_screen = panned.project(before.target, size).unwrap();
        assert!((old_target_on_screen.x - 350.0).abs() < 0.5, "{old_target_on_screen}");
    }

    #[test]
    fn framing_keeps_every_corner_in_view() {
        let (min, max) = (Vec3::ZERO, Vec3::new(1.2, 0.7, 0.3));
        let cam = OrbitCamera::framing(min, max);
        let size = Vec2::new(640.0, 480.0);
        for i in 0..8 {
            let corner = Vec3::new(
                if i & 1 == 0 { min.x } else { max.x },
                if i & 2 == 0 { min.y } else { max.y },
                if i & 4 == 0 { min.z } else { max.z },
            );
            let p = cam.project(corner, size).unwrap();
            assert!(p.x >= 0.0 && p.x <= size.x && p.y >= 0.0 && p.y <= size.y, "corner {corner} at {p}");
        }
    }
}
