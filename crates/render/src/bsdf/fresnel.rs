//! Fresnel reflectance of dielectric and conductor interfaces.
