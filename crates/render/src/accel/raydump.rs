//! Recording the ray queries of a render, and a binary file of them with the scene's triangles,
//! so that the same rays can be traced through another ray tracer (the Embree comparison in
//! `crates/render/benches/embree_rays.rs` and `scripts/embree_rays.py`).
//!
//! File layout (little-endian): the magic `b"MLRAYS01"`, `u32` triangle count, `u32` ray
//! count, then each triangle as nine `f32` (world-space vertices p0, p1, p2), then each ray as
//! seven `f32` (origin, unit direction, `t_max`, which may be +∞) and a `u32` kind
//! ([`RayKind`]). A closest-hit query asks for the nearest hit with `t` in (0, `t_max`), an
//! occlusion query for any hit in that interval: the semantics of [`Accel`].

use super::Accel;
use crate::geometry::{Hit, ShapeGeometry};
use crate::math::{Ray, Vec3};
use std::io::{self, Read, Write};
use std::sync::{Arc, Mutex};

const MAGIC: &[u8; 8] = b"MLRAYS01";

/// Which query a recorded ray was.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(u32)]
pub enum RayKind {
    Closest = 0,
    Occluded = 1,
}

/// One recorded query.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RecordedRay {
    pub origin: Vec3,
    pub dir: Vec3,
    pub t_max: f32,
    pub kind: RayKind,
}

/// The queries a [`Recording`] has seen; a handle that stays with the caller while the
/// recording itself is owned by a scene.
#[derive(Clone, Debug, Default)]
pub struct RayLog(Arc<Mutex<Vec<RecordedRay>>>);

impl RayLog {
    /// The queries so far, in the order they were made (the log is emptied).
    pub fn take(&self) -> Vec<RecordedRay> {
        std::mem::take(&mut *self.0.lock().unwrap_or_else(|e| e.into_inner()))
    }

    fn push(&self, ray: &Ray, t_max: f32, kind: RayKind) {
        self.0
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .push(RecordedRay {
                origin: ray.origin,
                dir: ray.dir,
                t_max,
                kind,
            });
    }
}

/// An [`Accel`] that answers through `inner` and logs every query it was asked.
pub struct Recording {
    pub inner: Box<dyn Accel>,
    log: RayLog,
}

impl Recording {
    pub fn new(inner: Box<dyn Accel>) -> Self {
        Self {
            inner,
            log: RayLog::default(),
        }
    }

    /// A handle on this recording's log.
    pub fn log(&self) -> RayLog {
        self.log.clone()
    }
}

impl Accel for Recording {
    fn closest_hit(&self, ray: &Ray, t_max: f32) -> Option<Hit> {
        self.log.push(ray, t_max, RayKind::Closest);
        self.inner.closest_hit(ray, t_max)
    }
    fn occluded(&self, ray: &Ray, t_max: f32) -> bool {
        self.log.push(ray, t_max, RayKind::Occluded);
        self.inner.occluded(ray, t_max)
    }
}

/// Triangles and rays of one dump.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RayDump {
    pub triangles: Vec<[Vec3; 3]>,
    pub rays: Vec<RecordedRay>,
}

impl RayDump {
    /// The world-space triangles of all meshes among `shapes` (spheres are left out: the
    /// comparison is of triangle hierarchies).
    pub fn triangles_of(shapes: &[ShapeGeometry]) -> Vec<[Vec3; 3]> {
        let mut out = Vec::new();
        for s in shapes {
            if let ShapeGeometry::Mesh(m) = s {
                out.extend((0..m.indices.len()).map(|i| m.triangle(i)));
            }
        }
        out
    }

    pub fn write(&self, w: &mut impl Write) -> io::Result<()> {
        let count = |n: usize| {
            u32::try_from(n).map_err(|_| io::Error::new(io::ErrorKind::InvalidInput, "too many"))
        };
        let mut buf = Vec::with_capacity(16 + self.triangles.len() * 36 + self.rays.len() * 32);
        buf.extend_from_slice(MAGIC);
        buf.extend_from_slice(&count(self.triangles.len())?.to_le_bytes());
        buf.extend_from_slice(&count(self.rays.len())?.to_le_bytes());
        let put = |v: Vec3, buf: &mut Vec<u8>| {
            for c in v.to_array() {
                buf.extend_from_slice(&c.to_le_bytes());
            }
        };
        for t in &self.triangles {
            for &v in t {
                put(v, &mut buf);
            }
        }
        for r in &self.rays {
            put(r.origin, &mut buf);
            put(r.dir, &mut buf);
            buf.extend_from_slice(&r.t_max.to_le_bytes());
            buf.extend_from_slice(&(r.kind as u32).to_le_bytes());
        }
        w.write_all(&buf)
    }

    /// Reads a dump; a wrong magic or a short file is an `InvalidData` error.
    pub fn read(r: &mut impl Read) -> io::Result<Self> {
        let bad = |m: &str| io::Error::new(io::ErrorKind::InvalidData, m.to_string());
        let mut bytes = Vec::new();
        r.read_to_end(&mut bytes)?;
        if bytes.len() < 16 || &bytes[..8] != MAGIC {
            return Err(bad("not a manylight ray dump (magic MLRAYS01)"));
        }
        let word = |i: usize| u32::from_le_bytes(bytes[i..i + 4].try_into().unwrap());
        let (nt, nr) = (word(8) as usize, word(12) as usize);
        if bytes.len() as u64 != 16 + nt as u64 * 36 + nr as u64 * 32 {
            return Err(bad("ray dump size does not match its counts"));
        }
        let f = |i: usize| f32::from_bits(word(i));
        let v = |i: usize| Vec3::new(f(i), f(i + 4), f(i + 8));
        let triangles = (0..nt)
            .map(|k| {
                let o = 16 + 36 * k;
                [v(o), v(o + 12), v(o + 24)]
            })
            .collect();
        let base = 16 + 36 * nt;
        let rays = (0..nr)
            .map(|k| {
                let o = base + 32 * k;
                let kind = match word(o + 28) {
                    0 => Ok(RayKind::Closest),
                    1 => Ok(RayKind::Occluded),
                    _ => Err(bad("ray kind is neither 0 nor 1")),
                }?;
                Ok(RecordedRay {
                    origin: v(o),
                    dir: v(o + 12),
                    t_max: f(o + 24),
                    kind,
                })
            })
            .collect::<io::Result<_>>()?;
        Ok(Self { triangles, rays })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::accel::brute::BruteForce;
    use crate::geometry::TriangleMesh;

    #[test]
    fn recording_keeps_queries_and_answers_like_its_inner_accel() {
        let mesh = TriangleMesh {
            positions: vec![Vec3::ZERO, Vec3::X, Vec3::Y],
            indices: vec![[0, 1, 2]],
            ..Default::default()
        };
        let shapes = vec![ShapeGeometry::Mesh(mesh)];
        let rec = Recording::new(Box::new(BruteForce::new(&shapes)));
        let log = rec.log();
        let down = Ray::new(Vec3::new(0.2, 0.2, 1.0), -Vec3::Z);
        assert!(rec.closest_hit(&down, f32::INFINITY).is_some());
        assert!(!rec.occluded(&down, 0.5));
        let rays = log.take();
        assert_eq!(rays.len(), 2);
        assert_eq!(
            (rays[0].kind, rays[0].t_max, rays[1].kind, rays[1].t_max),
            (RayKind::Closest, f32::INFINITY, RayKind::Occluded, 0.5)
        );
        let dump = RayDump {
            triangles: RayDump::triangles_of(&shapes),
            rays,
        };
        let mut bytes = Vec::new();
        dump.write(&mut bytes).unwrap();
        assert_eq!(bytes.len(), 16 + 36 + 2 * 32);
        assert_eq!(RayDump::read(&mut bytes.as_slice()).unwrap(), dump);
        bytes.pop();
        assert!(RayDump::read(&mut bytes.as_slice()).is_err());
        assert!(RayDump::read(&mut &b"MLRAYS02\0\0\0\0\0\0\0\0"[..]).is_err());
    }
}
