//! Mitsuba's `perspective` sensor: a pinhole camera looking down +z of its local frame, with +y
//! up and film x increasing towards camera −x (Mitsuba's sample-to-camera transform flips both
//! film axes), so that `lookat` to_world transforms give the expected image.

use crate::math::{Mat4, Ray, Vec2, Vec3};

/// Which film extent the field of view spans (Mitsuba's `fov_axis`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FovAxis {
    X,
    Y,
    Diagonal,
    Smaller,
    Larger,
}

/// A perspective camera as described in the scene file.
#[derive(Clone, Debug)]
pub struct PerspectiveCamera {
    /// Camera-to-world transform (may contain scale; only its rigid part matters for rays).
    pub world_from_camera: Mat4,
    /// Field of view in degrees along `fov_axis`.
    pub fov_deg: f32,
    pub fov_axis: FovAxis,
    pub near_clip: f32,
    pub far_clip: f32,
}

impl Default for PerspectiveCamera {
    fn default() -> Self {
        Self {
            world_from_camera: Mat4::IDENTITY,
            fov_deg: 39.3077,
            fov_axis: FovAxis::X,
            near_clip: 1e-2,
            far_clip: 1e4,
        }
    }
}

/// A camera prepared for a film size: generates primary rays for film positions.
#[derive(Clone, Debug)]
pub struct CameraRays {
    origin: Vec3,
    world_from_camera: Mat4,
    /// Half extents of the image plane at distance 1 along +z.
    half_extent: Vec2,
    film_size: Vec2,
    pub near_clip: f32,
    pub far_clip: f32,
}

impl PerspectiveCamera {
    /// Half-width and half-height of the image plane at unit distance, for a film of
    /// `width`×`height` pixels.
    pub fn half_extent(&self, width: u32, height: u32) -> Vec2 {
        let aspect = width as f32 / height as f32;
        let t = (self.fov_deg.to_radians() * 0.5).tan();
        let axis = match self.fov_axis {
            FovAxis::Smaller => {
                if aspect > 1.0 {
                    FovAxis::Y
                } else {
                    FovAxis::X
                }
            }
            FovAxis::Larger => {
                if aspect > 1.0 {
                    FovAxis::X
                } else {
                    FovAxis::Y
                }
            }
            a => a,
        };
        match axis {
            FovAxis::X => Vec2::new(t, t / aspect),
            FovAxis::Y => Vec2::new(t * aspect, t),
            _ => {
                // Diagonal: t is the half diagonal.
                let hy = t / (1.0 + aspect * aspect).sqrt();
                Vec2::new(hy * aspect, hy)
            }
        }
    }

    pub fn prepare(&self, width: u32, height: u32) -> CameraRays {
        CameraRays {
            origin: self.world_from_camera.transform_point3(Vec3::ZERO),
            world_from_camera: self.world_from_camera,
            half_extent: self.half_extent(width, height),
            film_size: Vec2::new(width as f32, height as f32),
            near_clip: self.near_clip,
            far_clip: self.far_clip,
        }
    }
}

impl CameraRays {
    /// The primary ray through film position `film_px` (pixels, origin at the top-left corner,
    /// +x right, +y down). Returns the ray (starting at the near plane) and the distance along
    /// it to the far plane.
    pub fn ray(&self, film_px: Vec2) -> (Ray, f32) {
        let ndc = film_px / self.film_size; // [0,1]², y down
        let x = (1.0 - 2.0 * ndc.x) * self.half_extent.x;
        let y = (1.0 - 2.0 * ndc.y) * self.half_extent.y;
        let d_camera = Vec3::new(x, y, 1.0);
        let inv_z = 1.0 / d_camera.length();
        let dir = self
            .world_from_camera
            .transform_vector3(d_camera)
            .normalize();
        // Clip planes are perpendicular to the view axis: scale by the cosine to the axis.
        let t_near = self.near_clip / inv_z;
        let t_far = self.far_clip / inv_z;
        (Ray::new(self.origin + dir * t_near, dir), t_far - t_near)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn centre_pixel_looks_down_z_and_corners_follow_mitsuba_flip() {
        let cam = PerspectiveCamera {
            fov_deg: 90.0,
            ..Default::default()
        };
        let rays = cam.prepare(100, 50);
        let (r, _) = rays.ray(Vec2::new(50.0, 25.0));
        assert!((r.dir - Vec3::Z).length() < 1e-6);
        // Left edge of the film maps to camera +x (Mitsuba flips x), top to +y.
        let (left, _) = rays.ray(Vec2::new(0.0, 25.0));
        assert!((left.dir - Vec3::new(1.0, 0.0, 1.0).normalize()).length() < 1e-5);
        let (top, _) = rays.ray(Vec2::new(50.0, 0.0));
        assert!((top.dir - Vec3::new(0.0, 0.5, 1.0).normalize()).length() < 1e-5);
    }
}
