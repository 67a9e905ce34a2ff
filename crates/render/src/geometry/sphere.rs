//! Analytic spheres: intersection, surface points, bounds and area.
