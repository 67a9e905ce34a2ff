//! What the tests observe of the `mis` camera estimator: every weighted estimate with the
//! densities its strategy assembled and the vertices of its full path, so that the densities can
//! be recomputed from the vertices alone (tests/mis_weights.rs).

use super::weights::{Strategies, VertexPdfs};
use render::math::{Frame, Vec2, Vec3};

/// One weighted estimate, as the tests observe it: the strategy, the densities it assembled, and
/// the full path's vertices z_0 … z_n (z_0's `p` is the direction to it for an environment).
#[derive(Clone, Debug)]
pub struct Observed {
    pub s: usize,
    pub pdfs: Vec<VertexPdfs>,
    pub strategies: Strategies,
    pub vertices: Vec<PathPoint>,
    /// Emitter index of z_0.
    pub emitter: usize,
    /// The camera ray's origin (beyond z_n; the pinhole for light tracing).
    pub camera: Vec3,
    /// The pixel and film position the weight's camera density P(z_n) is for (`None` when the
    /// estimator was not given the pixel sample).
    pub pixel: Option<((u32, u32), Vec2)>,
    pub weight: f32,
}

/// A vertex of a full path, enough to recompute its densities.
#[derive(Clone, Copy, Debug)]
pub struct PathPoint {
    pub p: Vec3,
    pub ng: Vec3,
    pub shading: Frame,
    pub uv: Vec2,
    /// Shape index (for the BSDF); `u32::MAX` for the emitter end.
    pub shape: u32,
    /// At infinity: `p` is the unit direction towards it.
    pub at_infinity: bool,
}

impl PathPoint {
    /// The emitter end z_0: a point (`at_infinity` false) or a direction towards it.
    pub(super) fn emitter_end(p: Vec3, ng: Vec3, at_infinity: bool) -> Self {
        Self {
            p,
            ng,
            shading: Frame::from_normal(Vec3::Z),
            uv: Default::default(),
            shape: u32::MAX,
            at_infinity,
        }
    }
}
