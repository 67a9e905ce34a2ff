//! Storage of virtual point lights: flat structure of arrays, one entry per light-path vertex
//! that is not a delta surface.

use render::math::{Rgb, Vec2, Vec3};

/// A set of VPLs from one batch of light paths.
///
/// VPL `i` sits at `position[i]` on shape `shape[i]`; light arrived there from direction
/// `w_in[i]` (unit, world space, pointing back towards the previous path vertex), carrying
/// power `power[i]` (watts per RGB channel, already divided by the number of light paths).
#[derive(Clone, Debug, Default)]
pub struct VplSet {
    pub position: Vec<Vec3>,
    /// Geometric normal (as the shape defines it).
    pub normal_geometric: Vec<Vec3>,
    /// Shading normal.
    pub normal_shading: Vec<Vec3>,
    /// Shading tangent (first axis of the shading frame), for anisotropic BSDFs.
    pub tangent_shading: Vec<Vec3>,
    /// The shading normal before a `bumpmap`/`normalmap` perturbed the frame (equal to
    /// `normal_shading` otherwise; [`render::geometry::SurfacePoint::ns_base`]).
    pub normal_base: Vec<Vec3>,
    pub uv: Vec<Vec2>,
    pub w_in: Vec<Vec3>,
    pub power: Vec<Rgb>,
    /// Shape index (its BSDF is the VPL's BSDF).
    pub shape: Vec<u32>,
    /// Number of scattering vertices from the emitter: 1 for the first surface hit.
    pub bounce: Vec<u16>,
    /// Index of the light path that made the VPL.
    pub path: Vec<u32>,
    /// Number of light paths traced for this set (the power is divided by it).
    pub n_paths: u32,
}

/// One VPL read out of a [`VplSet`].
#[derive(Clone, Copy, Debug)]
pub struct Vpl {
    pub position: Vec3,
    pub normal_geometric: Vec3,
    pub normal_shading: Vec3,
    pub tangent_shading: Vec3,
    /// See [`VplSet::normal_base`].
    pub normal_base: Vec3,
    pub uv: Vec2,
    pub w_in: Vec3,
    pub power: Rgb,
    pub shape: u32,
    pub bounce: u16,
    pub path: u32,
}

impl Vpl {
    /// The VPL's shading frame (normal and tangent as stored).
    #[inline]
    pub fn shading_frame(&self) -> render::math::Frame {
        render::math::Frame::from_normal_tangent(self.normal_shading, self.tangent_shading)
    }

    /// The context for querying its BSDF in `frame` (its shading frame): uv and, for a
    /// perturbed frame, the unperturbed normal.
    #[inline]
    pub fn shading_context(&self, frame: &render::math::Frame) -> render::bsdf::ShadingContext {
        render::bsdf::ShadingContext::perturbed(self.uv, frame, self.normal_base)
    }
}

impl VplSet {
    pub fn len(&self) -> usize {
        self.position.len()
    }

    pub fn is_empty(&self) -> bool {
        self.position.is_empty()
    }

    pub fn push(&mut self, v: Vpl) {
        self.position.push(v.position);
        self.normal_geometric.push(v.normal_geometric);
        self.normal_shading.push(v.normal_shading);
        self.tangent_shading.push(v.tangent_shading);
        self.normal_base.push(v.normal_base);
        self.uv.push(v.uv);
        self.w_in.push(v.w_in);
        self.power.push(v.power);
        self.shape.push(v.shape);
        self.bounce.push(v.bounce);
        self.path.push(v.path);
    }

    #[inline]
    pub fn get(&self, i: usize) -> Vpl {
        Vpl {
            position: self.position[i],
            normal_geometric: self.normal_geometric[i],
            normal_shading: self.normal_shading[i],
            tangent_shading: self.tangent_shading[i],
            normal_base: self.normal_base[i],
            uv: self.uv[i],
            w_in: self.w_in[i],
            power: self.power[i],
            shape: self.shape[i],
            bounce: self.bounce[i],
            path: self.path[i],
        }
    }

    /// Appends another set (keeps the order; `n_paths` adds up).
    pub fn extend(&mut self, other: VplSet) {
        self.position.extend(other.position);
        self.normal_geometric.extend(other.normal_geometric);
        self.normal_shading.extend(other.normal_shading);
        self.tangent_shading.extend(other.tangent_shading);
        self.normal_base.extend(other.normal_base);
        self.uv.extend(other.uv);
        self.w_in.extend(other.w_in);
        self.power.extend(other.power);
        self.shape.extend(other.shape);
        self.bounce.extend(other.bounce);
        self.path.extend(other.path);
        self.n_paths += other.n_paths;
    }

    /// The VPLs at `indices`, in that order (`n_paths` kept: powers are not rescaled).
    pub fn subset(&self, indices: &[u32]) -> VplSet {
        let mut out = VplSet {
            n_paths: self.n_paths,
            ..VplSet::default()
        };
        for &i in indices {
            out.push(self.get(i as usize));
        }
        out
    }

    /// Total power of the VPLs at each bounce (index 0 = bounce 1).
    pub fn power_per_bounce(&self) -> Vec<Rgb> {
        let mut out: Vec<Rgb> = Vec::new();
        for (p, &b) in self.power.iter().zip(&self.bounce) {
            let k = b as usize - 1;
            if out.len() <= k {
                out.resize(k + 1, Rgb::ZERO);
            }
            out[k] += *p;
        }
        out
    }
}
