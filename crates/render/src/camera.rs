//! The sensors: Mitsuba's `perspective` (a pinhole), `thinlens` and `orthographic`, as the closed
//! set [`Camera`], and [`CameraRays`], a camera prepared for one film size.
//!
//! All three look down +z of their local frame, with +y up and film x increasing towards camera
//! −x (Mitsuba's sample-to-camera transform flips both film axes), so that `lookat` to_world
//! transforms give the expected image. Mitsuba 3 (`src/sensors/*.cpp`, `sensor.h`) maps a film
//! position s ∈ [0,1]² to camera space as follows:
//!
//! - `perspective`: the direction (x, y, 1) with x = (1 − 2 s_x) h_x, y = (1 − 2 s_y) h_y, h the
//!   half extents of the image plane at unit distance; the ray starts at the pinhole.
//! - `thinlens`: the same point scaled onto the plane of focus, z = `focus_distance`; the ray
//!   starts at a uniform point of the aperture disk of radius `aperture_radius` (concentric map)
//!   and passes through that focus point, so points at the focus distance are sharp.
//! - `orthographic`: the point (1 − 2 s_x, (1 − 2 s_y) / aspect, near_clip) transformed by the full
//!   to_world (whose scale sets the view extent: the film spans camera x ∈ [−1, 1]), with the
//!   direction to_world·(0, 0, 1), normalised.
//!
//! Every ray starts on the near clip plane and ends on the far one. For the perspective and
//! thin-lens cameras those planes are perpendicular to the view axis, at z = near/far along the
//! ray's own direction (t = near / d_z); for the orthographic camera the ray runs far − near.

use crate::math::{Mat4, Ray, Vec2, Vec3};
use crate::sampling::warp::square_to_concentric_disk;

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

/// Mitsuba's `thinlens`: a perspective camera whose rays leave a disk-shaped aperture and meet
/// on the plane of focus.
#[derive(Clone, Debug)]
pub struct ThinLensCamera {
    /// Field of view, clip planes and camera-to-world transform (rigid: Mitsuba refuses scale).
    pub perspective: PerspectiveCamera,
    /// Radius of the aperture disk, scene units (Mitsuba requires it; 0 becomes ε).
    pub aperture_radius: f32,
    /// Distance from the aperture to the plane of focus along the view axis (Mitsuba's default:
    /// `far_clip`).
    pub focus_distance: f32,
}

/// Mitsuba's `orthographic`: parallel rays along camera +z from the film rectangle
/// [−1, 1] × [−1/aspect, 1/aspect] of the camera's z = near_clip plane.
#[derive(Clone, Debug)]
pub struct OrthographicCamera {
    /// Camera-to-world transform; its scale sets the world extent of the film rectangle.
    pub world_from_camera: Mat4,
    pub near_clip: f32,
    pub far_clip: f32,
}

impl Default for OrthographicCamera {
    fn default() -> Self {
        Self {
            world_from_camera: Mat4::IDENTITY,
            near_clip: 1e-2,
            far_clip: 1e4,
        }
    }
}

/// The scene's sensor.
#[derive(Clone, Debug)]
pub enum Camera {
    Perspective(PerspectiveCamera),
    ThinLens(ThinLensCamera),
    Orthographic(OrthographicCamera),
}

impl Default for Camera {
    fn default() -> Self {
        Camera::Perspective(PerspectiveCamera::default())
    }
}

impl From<PerspectiveCamera> for Camera {
    fn from(c: PerspectiveCamera) -> Self {
        Camera::Perspective(c)
    }
}

impl Camera {
    /// Mitsuba's plugin name.
    pub fn plugin(&self) -> &'static str {
        match self {
            Camera::Perspective(_) => "perspective",
            Camera::ThinLens(_) => "thinlens",
            Camera::Orthographic(_) => "orthographic",
        }
    }

    /// Camera-to-world transform.
    pub fn world_from_camera(&self) -> Mat4 {
        match self {
            Camera::Perspective(c) => c.world_from_camera,
            Camera::ThinLens(c) => c.perspective.world_from_camera,
            Camera::Orthographic(c) => c.world_from_camera,
        }
    }

    /// The field of view and clip planes of a perspective or thin-lens camera.
    pub fn perspective(&self) -> Option<&PerspectiveCamera> {
        match self {
            Camera::Perspective(c) => Some(c),
            Camera::ThinLens(c) => Some(&c.perspective),
            Camera::Orthographic(_) => None,
        }
    }

    pub fn prepare(&self, width: u32, height: u32) -> CameraRays {
        let film_size = Vec2::new(width as f32, height as f32);
        let (world_from_camera, near_clip, far_clip, model) = match self {
            Camera::Perspective(c) => (
                c.world_from_camera,
                c.near_clip,
                c.far_clip,
                Model::Pinhole {
                    half_extent: c.half_extent(width, height),
                },
            ),
            Camera::ThinLens(c) => {
                let p = &c.perspective;
                (
                    p.world_from_camera,
                    p.near_clip,
                    p.far_clip,
                    Model::ThinLens {
                        half_extent: p.half_extent(width, height),
                        aperture_radius: c.aperture_radius,
                        focus_distance: c.focus_distance,
                    },
                )
            }
            Camera::Orthographic(c) => (
                c.world_from_camera,
                c.near_clip,
                c.far_clip,
                Model::Orthographic {
                    half_extent: Vec2::new(1.0, height as f32 / width as f32),
                    dir: c.world_from_camera.transform_vector3(Vec3::Z).normalize(),
                },
            ),
        };
        CameraRays {
            origin: world_from_camera.transform_point3(Vec3::ZERO),
            world_from_camera,
            camera_from_world: world_from_camera.inverse(),
            film_size,
            near_clip,
            far_clip,
            model,
        }
    }
}

/// How a prepared camera turns a film position into a ray.
#[derive(Clone, Copy, Debug)]
enum Model {
    /// Half extents of the image plane at unit distance along +z.
    Pinhole { half_extent: Vec2 },
    ThinLens {
        half_extent: Vec2,
        aperture_radius: f32,
        focus_distance: f32,
    },
    /// Half extents of the film rectangle in camera space, and the world view direction.
    Orthographic { half_extent: Vec2, dir: Vec3 },
}

/// A camera prepared for a film size: generates primary rays for film positions.
#[derive(Clone, Debug)]
pub struct CameraRays {
    origin: Vec3,
    world_from_camera: Mat4,
    camera_from_world: Mat4,
    film_size: Vec2,
    pub near_clip: f32,
    pub far_clip: f32,
    model: Model,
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

    /// This camera prepared for a `width`×`height` film.
    pub fn prepare(&self, width: u32, height: u32) -> CameraRays {
        Camera::Perspective(self.clone()).prepare(width, height)
    }
}

impl CameraRays {
    /// Whether [`ray`](Self::ray) uses its lens sample (only the thin lens does), so that callers
    /// draw one only then and the pinhole's samples stay as they are.
    pub fn needs_lens_sample(&self) -> bool {
        matches!(self.model, Model::ThinLens { .. })
    }

    /// Whether this is the pinhole, the only camera light paths are connected to
    /// ([`project`](Self::project)); the thin lens and the orthographic camera (whose rays are a
    /// delta in direction) are reached by camera paths only.
    pub fn is_pinhole(&self) -> bool {
        matches!(self.model, Model::Pinhole { .. })
    }

    /// The primary ray through film position `film_px` (pixels, origin at the top-left corner,
    /// +x right, +y down), through the aperture point that `u_lens` (unit square) maps to when
    /// the camera has a lens. Returns the ray (starting at the near plane) and the distance
    /// along it to the far plane.
    pub fn ray(&self, film_px: Vec2, u_lens: Vec2) -> (Ray, f32) {
        let ndc = film_px / self.film_size; // [0,1]², y down
        let film = Vec2::new(1.0 - 2.0 * ndc.x, 1.0 - 2.0 * ndc.y);
        match self.model {
            Model::Pinhole { half_extent } => {
                let d_camera = (film * half_extent).extend(1.0);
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
            Model::ThinLens {
                half_extent,
                aperture_radius,
                focus_distance,
            } => {
                let focus = (film * half_extent).extend(1.0) * focus_distance;
                let lens = (square_to_concentric_disk(u_lens) * aperture_radius).extend(0.0);
                let d = (focus - lens).normalize();
                // Mitsuba measures the clip range along the ray from the aperture point.
                let t_near = self.near_clip / d.z;
                let t_far = self.far_clip / d.z;
                let origin = self.world_from_camera.transform_point3(lens + d * t_near);
                let dir = self.world_from_camera.transform_vector3(d).normalize();
                (Ray::new(origin, dir), t_far - t_near)
            }
            Model::Orthographic { half_extent, dir } => {
                let near = (film * half_extent).extend(self.near_clip);
                let origin = self.world_from_camera.transform_point3(near);
                (Ray::new(origin, dir), self.far_clip - self.near_clip)
            }
        }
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
    /// The camera frame's origin (the pinhole, or the lens or film centre).
    pub fn origin(&self) -> Vec3 {
        self.origin
    }

    /// The film position of world point `p`, or `None` when it is off the film or outside the
    /// clip range (so that no camera ray could see it), and for every camera but the pinhole.
    pub fn project(&self, p: Vec3) -> Option<FilmProjection> {
        let Model::Pinhole { half_extent } = self.model else {
            return None;
        };
        let d_camera = self.camera_from_world.transform_vector3(p - self.origin);
        if !(d_camera.z > 0.0) {
            return None;
        }
        let x = d_camera.x / d_camera.z;
        let y = d_camera.y / d_camera.z;
        let ndc = Vec2::new(
            0.5 * (1.0 - x / half_extent.x),
            0.5 * (1.0 - y / half_extent.y),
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
            pixels_per_sr: film_pixels / (4.0 * half_extent.x * half_extent.y * cos_axis.powi(3)),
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
        let (r, _) = rays.ray(Vec2::new(50.0, 25.0), Vec2::ZERO);
        assert!((r.dir - Vec3::Z).length() < 1e-6);
        // Left edge of the film maps to camera +x (Mitsuba flips x), top to +y.
        let (left, _) = rays.ray(Vec2::new(0.0, 25.0), Vec2::ZERO);
        assert!((left.dir - Vec3::new(1.0, 0.0, 1.0).normalize()).length() < 1e-5);
        let (top, _) = rays.ray(Vec2::new(50.0, 0.0), Vec2::ZERO);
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
            let (ray, _) = rays.ray(film, Vec2::ZERO);
            let p = ray.origin + ray.dir * 2.5;
            let proj = rays.project(p).expect("on the film");
            assert!((proj.film_px - film).length() < 1e-3, "{proj:?} vs {film}");
            assert!((proj.to_camera + ray.dir).length() < 1e-5);
            assert!((proj.dist_near - 2.5).abs() < 1e-4);
            // Solid angle of a film square of side h around `film`, from its corner directions.
            let h = 0.01;
            let d = |dx: f32, dy: f32| rays.ray(film + Vec2::new(dx, dy), Vec2::ZERO).0.dir;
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
        let (ray, _) = rays.ray(Vec2::new(32.0, 24.0), Vec2::ZERO);
        assert!(rays.project(ray.origin - ray.dir * 3.0).is_none());
    }

    fn thin_lens(aperture_radius: f32, focus_distance: f32) -> (Camera, PerspectiveCamera) {
        let perspective = PerspectiveCamera {
            fov_deg: 50.0,
            world_from_camera: Mat4::from_translation(Vec3::new(1.0, 2.0, 3.0))
                * Mat4::from_rotation_y(0.7)
                * Mat4::from_rotation_x(-0.3),
            ..Default::default()
        };
        let lens = Camera::ThinLens(ThinLensCamera {
            perspective: perspective.clone(),
            aperture_radius,
            focus_distance,
        });
        (lens, perspective)
    }

    /// Every lens sample's ray through a film position passes through the point the pinhole's
    /// ray reaches at the focus distance (measured along the axis), starts on the aperture disk
    /// (the near plane's offset aside), and the lens centre gives the pinhole's ray itself.
    #[test]
    fn thin_lens_rays_meet_on_the_plane_of_focus() {
        let (lens, pinhole) = thin_lens(0.2, 4.0);
        let (lens, pinhole) = (lens.prepare(64, 48), pinhole.prepare(64, 48));
        assert!(lens.needs_lens_sample() && !lens.is_pinhole());
        let camera_from_world = pinhole.camera_from_world;
        for film in [Vec2::new(32.0, 24.0), Vec2::new(3.5, 40.25)] {
            let (axis_ray, _) = pinhole.ray(film, Vec2::ZERO);
            let axis_dir = camera_from_world.transform_vector3(axis_ray.dir);
            let focus = pinhole.origin + axis_ray.dir * (4.0 / axis_dir.z);
            let (centre, _) = lens.ray(film, Vec2::splat(0.5));
            assert!((centre.dir - axis_ray.dir).length() < 1e-5);
            let mut widest = 0.0f32;
            for k in 0..64 {
                let u = Vec2::new((k as f32 * 0.618).fract(), (k as f32 * 0.377).fract());
                let (ray, t_max) = lens.ray(film, u);
                // The ray reaches z = focus distance in camera space at the focus point.
                let o = camera_from_world.transform_point3(ray.origin);
                let d = camera_from_world.transform_vector3(ray.dir);
                let t = (4.0 - o.z) / d.z;
                assert!((ray.at(t) - focus).length() < 1e-4, "{film} {u}");
                // It starts at z = near on the way from an aperture point of radius ≤ 0.2.
                assert!((o.z - 1e-2).abs() < 1e-5);
                let aperture = o - d * (o.z / d.z);
                widest = widest.max(aperture.truncate().length());
                assert!(aperture.truncate().length() <= 0.2 + 1e-5);
                assert!((t_max - (1e4 - 1e-2) / d.z).abs() < 1.0);
            }
            assert!(widest > 0.15, "lens samples cover the aperture: {widest}");
        }
        // No light-path connections to it.
        assert!(lens.project(focus_point(&pinhole)).is_none());
    }

    fn focus_point(rays: &CameraRays) -> Vec3 {
        let (r, _) = rays.ray(Vec2::new(32.0, 24.0), Vec2::ZERO);
        r.at(4.0)
    }

    /// The orthographic camera's rays are parallel to to_world's z, start on the near plane, and
    /// its film spans to_world's image of [−1, 1] × [−1/aspect, 1/aspect], with Mitsuba's flip:
    /// the film's left edge is camera +x and its top edge camera +y.
    #[test]
    fn orthographic_rays_are_parallel_and_span_the_scaled_square() {
        let world_from_camera = Mat4::from_translation(Vec3::new(0.0, 1.0, 5.0))
            * Mat4::from_rotation_y(std::f32::consts::PI)
            * Mat4::from_scale(Vec3::new(2.0, 2.0, 1.0));
        let cam = Camera::Orthographic(OrthographicCamera {
            world_from_camera,
            near_clip: 0.5,
            far_clip: 20.0,
        });
        let rays = cam.prepare(100, 50);
        assert!(!rays.needs_lens_sample() && !rays.is_pinhole());
        let expected_dir = Vec3::new(0.0, 0.0, -1.0);
        let cases = [
            (Vec2::new(50.0, 25.0), Vec3::new(0.0, 0.0, 0.5)),
            (Vec2::new(0.0, 25.0), Vec3::new(1.0, 0.0, 0.5)),
            (Vec2::new(100.0, 0.0), Vec3::new(-1.0, 0.5, 0.5)),
            (Vec2::new(75.0, 50.0), Vec3::new(-0.5, -0.5, 0.5)),
        ];
        for (film, camera_point) in cases {
            let (ray, t_max) = rays.ray(film, Vec2::new(0.3, 0.9));
            assert!((ray.dir - expected_dir).length() < 1e-6);
            let want = world_from_camera.transform_point3(camera_point);
            assert!(
                (ray.origin - want).length() < 1e-5,
                "{film}: {} vs {want}",
                ray.origin
            );
            assert_eq!(t_max, 19.5);
        }
        assert!(rays.project(Vec3::new(0.0, 1.0, 0.0)).is_none());
    }
}
