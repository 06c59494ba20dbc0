//! Pinhole and thin-lens perspective cameras.

use crate::ray::Ray;
use crate::sampling;
use glam::{Vec2, Vec3};

/// Where a camera is and how it sees, independent of image resolution.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CameraDesc {
    /// Eye position.
    pub from: Vec3,
    /// Point looked at.
    pub to: Vec3,
    /// Up direction (need not be orthogonal to the view direction).
    pub up: Vec3,
    /// Horizontal field of view in degrees (Mitsuba's default `fov_axis = "x"`).
    pub fov_deg: f32,
    /// Radius of the thin lens; 0 for a pinhole.
    pub lens_radius: f32,
    /// Distance to the plane in focus (used when `lens_radius > 0`).
    pub focus_distance: f32,
}

/// A camera set up for one image size: turns film positions into primary rays.
#[derive(Clone, Copy, Debug)]
pub struct Camera {
    origin: Vec3,
    forward: Vec3,
    right: Vec3,
    up: Vec3,
    width: f32,
    height: f32,
    lens_radius: f32,
    focus_distance: f32,
}

impl Camera {
    /// The camera `desc` rendering a `width` x `height` image.
    pub fn new(desc: &CameraDesc, width: u32, height: u32) -> Self {
        let forward = (desc.to - desc.from).normalize();
        let right = forward.cross(desc.up).normalize();
        let up = right.cross(forward);
        let tan_x = (0.5 * desc.fov_deg.to_radians()).tan();
        let tan_y = tan_x * height as f32 / width as f32;
        Camera {
            origin: desc.from,
            forward,
            right: right * tan_x,
            up: up * tan_y,
            width: width as f32,
            height: height as f32,
            lens_radius: desc.lens_radius,
            focus_distance: desc.focus_distance,
        }
    }

    /// Whether the camera has a lens (a thin lens of positive radius): a pinhole camera's
    /// rays ignore their lens sample.
    pub fn has_lens(&self) -> bool {
        self.lens_radius > 0.0
    }

    /// The primary ray through film position `film` (pixels; `x` right, `y` down), with `u_lens`
    /// choosing the point on the lens. Directions are unit length.
    pub fn ray(&self, film: Vec2, u_lens: Vec2) -> Ray {
        let ndc = Vec2::new(
            2.0 * film.x / self.width - 1.0,
            1.0 - 2.0 * film.y / self.height,
        );
        let d = (self.forward + ndc.x * self.right + ndc.y * self.up).normalize();
        if self.lens_radius <= 0.0 {
            return Ray::new(self.origin, d);
        }
        // Thin lens: all rays through the lens meet on the plane of focus.
        let focus = self.origin + d * (self.focus_distance / d.dot(self.forward));
        let lens = self.lens_radius * sampling::square_to_uniform_disk(u_lens);
        let o = self.origin + lens.x * self.right.normalize() + lens.y * self.up.normalize();
        Ray::new(o, (focus - o).normalize())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn centre_ray_looks_at_target_and_x_is_right() {
        let desc = CameraDesc {
            from: Vec3::new(0.0, 0.0, 3.9),
            to: Vec3::ZERO,
            up: Vec3::Y,
            fov_deg: 40.0,
            lens_radius: 0.0,
            focus_distance: 1.0,
        };
        let cam = Camera::new(&desc, 64, 32);
        let r = cam.ray(Vec2::new(32.0, 16.0), Vec2::ZERO);
        assert!((r.d - Vec3::NEG_Z).length() < 1e-6);
        let right_edge = cam.ray(Vec2::new(64.0, 16.0), Vec2::ZERO);
        assert!(right_edge.d.x > 0.0);
        let angle = right_edge.d.angle_between(Vec3::NEG_Z).to_degrees();
        assert!((angle - 20.0).abs() < 1e-3, "{angle}");
    }
}
