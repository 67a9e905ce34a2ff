//! Triangle meshes: surface points from hits, bounds and area.
