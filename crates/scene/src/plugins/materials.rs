//! Named materials: Mitsuba's index-of-refraction table for dielectrics (`ior.h`, values at
//! ~589 nm from Hecht, *Optics*) and the RGB complex IORs of its named conductors
//! (`data/conductors.csv`, as Mitsuba 3's RGB variants use them).

use glam::DVec3;

/// Mitsuba's dielectric IOR table (names are matched case-insensitively).
const IOR_TABLE: &[(&str, f64)] = &[
    ("vacuum", 1.0),
    ("helium", 1.000036),
    ("hydrogen", 1.000132),
    ("air", 1.000277),
    ("carbon dioxide", 1.00045),
    ("water", 1.3330),
    ("acetone", 1.36),
    ("ethanol", 1.361),
    ("carbon tetrachloride", 1.461),
    ("glycerol", 1.4729),
    ("benzene", 1.501),
    ("silicone oil", 1.52045),
    ("bromine", 1.661),
    ("water ice", 1.31),
    ("fused quartz", 1.458),
    ("pyrex", 1.470),
    ("acrylic glass", 1.49),
    ("polypropylene", 1.49),
    ("bk7", 1.5046),
    ("sodium chloride", 1.544),
    ("amber", 1.55),
    ("pet", 1.5750),
    ("diamond", 2.419),
];

/// The IOR of a named dielectric material.
pub fn lookup_ior(name: &str) -> Option<f64> {
    let lower = name.to_ascii_lowercase();
    IOR_TABLE.iter().find(|(n, _)| *n == lower).map(|&(_, v)| v)
}

/// The names [`lookup_ior`] knows, for messages.
pub fn ior_names() -> String {
    IOR_TABLE
        .iter()
        .map(|(n, _)| *n)
        .collect::<Vec<_>>()
        .join(", ")
}

const CONDUCTORS_CSV: &str = include_str!("../../data/conductors.csv");

/// The (eta, k) of a named conductor (`Cu`, `Au`, …, and `none`: eta 0, k 1).
pub fn lookup_conductor(name: &str) -> Option<(DVec3, DVec3)> {
    if name == "none" {
        return Some((DVec3::ZERO, DVec3::ONE));
    }
    conductor_rows()
        .find(|(n, _, _)| *n == name)
        .map(|(_, e, k)| (e, k))
}

/// The conductor names, for messages.
pub fn conductor_names() -> String {
    let mut names: Vec<&str> = vec!["none"];
    names.extend(conductor_rows().map(|(n, _, _)| n));
    names.join(", ")
}

fn conductor_rows() -> impl Iterator<Item = (&'static str, DVec3, DVec3)> {
    CONDUCTORS_CSV
        .lines()
        .filter(|l| !l.starts_with('#') && !l.starts_with("name,"))
        .filter_map(|l| {
            let f: Vec<&str> = l.split(',').map(str::trim).collect();
            let num = |i: usize| f.get(i).and_then(|s| s.parse::<f64>().ok());
            Some((
                *f.first()?,
                DVec3::new(num(1)?, num(2)?, num(3)?),
                DVec3::new(num(4)?, num(5)?, num(6)?),
            ))
        })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tables() {
        assert_eq!(lookup_ior("BK7"), Some(1.5046));
        assert_eq!(lookup_ior("air"), Some(1.000277));
        assert_eq!(lookup_ior("glass"), None);
        let (eta, k) = lookup_conductor("Cu").unwrap();
        assert_eq!(eta.x, 0.201005);
        assert_eq!(k.z, 2.142090);
        assert_eq!(conductor_rows().count(), 37);
        assert!(lookup_conductor("cu").is_none());
    }
}
