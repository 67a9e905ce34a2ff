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
    camera_from_world: Mat4,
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
            camera_from_world: self.world_from_camera.inverse(),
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

/// Where a world point appears on the film, for connecting a light path to the camera.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FilmProjection {
    /// Film position in pixels (as [`CameraRays::ray`] takes it).
    pub film_px: Vec2,
    /// Film pixels per steradian around the direction to the point: W·H / (4 h_x h_y cos³θ),
    /// θ the angle to the view axis (the image plane at unit distance has W·H pixels over
    /// 4 h_x h_y, and dω = cos³θ dA there).
    pub pixels_per_sr: f32,
    /// Unit direction from the point towards the camera, and the distances along it from the
    /// point to the near plane (where camera rays start) and to the pinhole.
    pub to_camera: Vec3,
    pub dist_near: f32,
    pub dist: f32,
}

impl CameraRays {
    /// The pinhole.
    pub fn origin(&self) -> Vec3 {
        self.origin
    }

    /// The film position of world point `p`, or `None` when it is off the film or outside the
    /// clip range (so that no camera ray could see it).
    pub fn project(&self, p: Vec3) -> Option<FilmProjection> {
        let d_camera = self.camera_from_world.transform_vector3(p - self.origin);
        if !(d_camera.z > 0.0) {
            return None;
        }
        let x = d_camera.x / d_camera.z;
        let y = d_camera.y / d_camera.z;
        let ndc = Vec2::new(
            0.5 * (1.0 - x / self.half_extent.x),
            0.5 * (1.0 - y / self.half_extent.y),
        );
        if !(0.0..1.0).contains(&ndc.x) || !(0.0..1.0).contains(&ndc.y) {
            return None;
        }
        let dist = (p - self.origin).length();
        // The clip planes are perpendicular to the view axis (as in `ray`).
        let cos_axis = 1.0 / Vec3::new(x, y, 1.0).length();
        let depth = dist * cos_axis;
        if !(depth > self.near_clip && depth < self.far_clip) {
            return None;
        }
        let film_pixels = self.film_size.x * self.film_size.y;
        Some(FilmProjection {
            film_px: ndc * self.film_size,
            pixels_per_sr: film_pixels
                / (4.0 * self.half_extent.x * self.half_extent.y * cos_axis.powi(3)),
            to_camera: (self.origin - p) / dist,
            dist_near: dist - self.near_clip / cos_axis,
            dist,
        })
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

    /// Projection inverts `ray`, and its pixel density is the Jacobian of the ray directions
    /// (finite differences of the solid angle of a small film square).
    #[test]
    fn projection_inverts_rays_and_counts_pixels_per_steradian() {
        let cam = PerspectiveCamera {
            fov_deg: 50.0,
            world_from_camera: Mat4::from_translation(Vec3::new(1.0, 2.0, 3.0))
                * Mat4::from_rotation_y(0.7)
                * Mat4::from_rotation_x(-0.3),
            ..Default::default()
        };
        let rays = cam.prepare(64, 48);
        for film in [
            Vec2::new(32.0, 24.0),
            Vec2::new(3.5, 40.25),
            Vec2::new(60.0, 2.0),
        ] {
            let (ray, _) = rays.ray(film);
            let p = ray.origin + ray.dir * 2.5;
            let proj = rays.project(p).expect("on the film");
            assert!((proj.film_px - film).length() < 1e-3, "{proj:?} vs {film}");
            assert!((proj.to_camera + ray.dir).length() < 1e-5);
            assert!((proj.dist_near - 2.5).abs() < 1e-4);
            // Solid angle of a film square of side h around `film`, from its corner directions.
            let h = 0.01;
            let d = |dx: f32, dy: f32| rays.ray(film + Vec2::new(dx, dy)).0.dir;
            let (a, b, c) = (d(-h, -h), d(h, -h), d(-h, h));
            let sr = (b - a).cross(c - a).length();
            let expected = (4.0 * h * h) / sr;
            assert!(
                (proj.pixels_per_sr / expected - 1.0).abs() < 1e-2,
                "{} vs {expected}",
                proj.pixels_per_sr
            );
        }
        // Behind the camera.
        let (ray, _) = rays.ray(Vec2::new(32.0, 24.0));
        assert!(rays.project(ray.origin - ray.dir * 3.0).is_none());
    }
}
