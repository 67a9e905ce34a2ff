//! Mitsuba scene loading.
