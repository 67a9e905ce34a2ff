//! Mitsuba's built-in shapes as meshes: `rectangle`, `cube`, `disk`.
