//! Microfacet distributions (Beckmann, GGX) with Smith shadowing, as Mitsuba 3 defines them.

/// Which normal distribution function.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MicrofacetDistribution {
    Beckmann,
    Ggx,
}
