//! `<transform>` properties: `translate`, `rotate`, `scale`, `lookat` and `matrix` children,
//! each applied after the ones before it (M = T_child · M), computed in double precision as
//! Mitsuba's parser does.
//!
//! `lookat` follows Mitsuba's `Transform4f::look_at`: the camera looks down its local +z towards
//! `target`, local +y is the re-orthogonalised `up`, and local +x = `up × dir` ("left"). When `up`
//! is missing or zero, Mitsuba picks the first vector of `coordinate_system(dir)` (Duff et al.
//! 2017), and so do we.

use glam::{DMat4, DVec3, DVec4};

use crate::error::{LoadError, Result};
use crate::ir::Element;
use crate::properties::{parse_f64, parse_list, parse_xyz};

/// A translation by `v`.
pub fn translate(v: DVec3) -> DMat4 {
    DMat4::from_translation(v)
}

/// A scale by `v` per axis.
pub fn scale(v: DVec3) -> DMat4 {
    DMat4::from_scale(v)
}

/// A right-handed rotation by `angle_deg` degrees about `axis`, as Mitsuba 3's
/// `Transform4f::rotate` computes it: a aᵀ + (I − a aᵀ) cos θ + [a]ₓ sin θ with the axis as
/// given, *not* normalised, so an axis like (1, 1, 0) gives Mitsuba 3's non-rigid matrix (checked
/// with the 3.9.1 wheel, which loads such a file so). Mitsuba 0.x normalised the axis; the
/// upgrade of 0.x files does that before this is called ([`crate::passes::upgrade`]). `None` when
/// the axis is zero or not finite.
pub fn rotate(axis: DVec3, angle_deg: f64) -> Option<DMat4> {
    if !(axis.is_finite() && axis != DVec3::ZERO) {
        return None;
    }
    let (sin, cos) = angle_deg.to_radians().sin_cos();
    let a = axis;
    let outer = |i: usize, j: usize| a[i] * a[j];
    let delta = |i: usize, j: usize| if i == j { 1.0 } else { 0.0 };
    // [a]ₓ, the cross-product matrix: [a]ₓ v = a × v.
    let cross = [[0.0, -a.z, a.y], [a.z, 0.0, -a.x], [-a.y, a.x, 0.0]];
    let m =
        |i: usize, j: usize| outer(i, j) + (delta(i, j) - outer(i, j)) * cos + cross[i][j] * sin;
    Some(DMat4::from_cols(
        glam::DVec4::new(m(0, 0), m(1, 0), m(2, 0), 0.0),
        glam::DVec4::new(m(0, 1), m(1, 1), m(2, 1), 0.0),
        glam::DVec4::new(m(0, 2), m(1, 2), m(2, 2), 0.0),
        glam::DVec4::W,
    ))
}

/// The first tangent of Mitsuba's `coordinate_system(n)` for a unit `n`.
fn coordinate_system_s(n: DVec3) -> DVec3 {
    let sign = 1.0f64.copysign(n.z);
    let a = -1.0 / (sign + n.z);
    DVec3::new(
        1.0 + sign * n.x * n.x * a,
        sign * n.x * n.y * a,
        -sign * n.x,
    )
}

/// Mitsuba's look-at camera-to-world matrix: columns (left, up', dir, origin). `None` when the
/// result is degenerate (origin = target, or `up` parallel to the view direction).
pub fn look_at(origin: DVec3, target: DVec3, up: DVec3) -> Option<DMat4> {
    let dir = (target - origin).try_normalize()?;
    let up = if up == DVec3::ZERO {
        coordinate_system_s(dir)
    } else {
        up.try_normalize()?
    };
    let left = up.cross(dir).try_normalize()?;
    let new_up = dir.cross(left);
    Some(DMat4::from_cols(
        left.extend(0.0),
        new_up.extend(0.0),
        dir.extend(0.0),
        origin.extend(1.0),
    ))
}

/// A matrix from 16 (4×4) or 9 (3×3, linear part only) row-major values.
pub fn from_row_major(values: &[f64]) -> Option<DMat4> {
    let n = match values.len() {
        16 => 4,
        9 => 3,
        _ => return None,
    };
    let mut rows = [DVec4::X, DVec4::Y, DVec4::Z, DVec4::W];
    for (i, row) in rows.iter_mut().enumerate().take(n) {
        for j in 0..n {
            row[j] = values[i * n + j];
        }
    }
    Some(DMat4::from_cols(rows[0], rows[1], rows[2], rows[3]).transpose())
}

fn vector_attr(e: &Element, name: &str) -> Result<Option<DVec3>> {
    let Some(a) = e.attr(name) else {
        return Ok(None);
    };
    let v = parse_list(&a.value, &a.loc, name)?;
    match v.as_slice() {
        [x, y, z] => Ok(Some(DVec3::new(*x, *y, *z))),
        _ => Err(LoadError::new(
            &a.loc,
            format!("'{name}' needs 3 values, found {}", v.len()),
        )),
    }
}

/// Composes the children of a `<transform>` element.
pub fn parse_transform(e: &Element) -> Result<DMat4> {
    let mut m = DMat4::IDENTITY;
    for c in &e.children {
        let step = match c.tag.as_str() {
            "translate" => translate(parse_xyz(c, 0.0)?),
            "scale" => scale(parse_xyz(c, 1.0)?),
            "rotate" => {
                let angle = c.attr("angle").ok_or_else(|| {
                    LoadError::new(&c.loc, "<rotate> is missing its 'angle' attribute")
                })?;
                let angle = parse_f64(&angle.value, &angle.loc, "angle")?;
                rotate(parse_xyz(c, 0.0)?, angle)
                    .ok_or_else(|| LoadError::new(&c.loc, "rotation axis cannot be zero"))?
            }
            "lookat" => {
                let origin = vector_attr(c, "origin")?;
                let target = vector_attr(c, "target")?;
                let (Some(origin), Some(target)) = (origin, target) else {
                    return Err(LoadError::new(
                        &c.loc,
                        "<lookat> needs 'origin' and 'target' attributes",
                    ));
                };
                let up = vector_attr(c, "up")?.unwrap_or(DVec3::ZERO);
                look_at(origin, target, up)
                    .ok_or_else(|| LoadError::new(&c.loc, "invalid lookat transformation"))?
            }
            "matrix" => {
                let a = c.attr("value").ok_or_else(|| {
                    LoadError::new(&c.loc, "<matrix> is missing its 'value' attribute")
                })?;
                let v = parse_list(&a.value, &a.loc, "matrix value")?;
                from_row_major(&v).ok_or_else(|| {
                    LoadError::new(
                        &a.loc,
                        format!("a matrix needs 9 or 16 values, found {}", v.len()),
                    )
                })?
            }
            other => {
                return Err(LoadError::new(
                    &c.loc,
                    format!("unexpected <{other}> inside <transform>"),
                ));
            }
        };
        m = step * m;
    }
    if !m.is_finite() {
        return Err(LoadError::new(&e.loc, "transform is not finite"));
    }
    Ok(m)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: DMat4, b: DMat4) -> bool {
        a.abs_diff_eq(b, 1e-9)
    }

    #[test]
    fn row_major_matrix_puts_translation_in_last_column() {
        let m = from_row_major(&[
            1.0, 0.0, 0.0, 5.0, 0.0, 1.0, 0.0, 6.0, 0.0, 0.0, 1.0, 7.0, 0.0, 0.0, 0.0, 1.0,
        ])
        .unwrap();
        assert_eq!(m.transform_point3(DVec3::ZERO), DVec3::new(5.0, 6.0, 7.0));
        let m3 = from_row_major(&[0.0, -1.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0]).unwrap();
        assert!((m3.transform_vector3(DVec3::X) - DVec3::Y).length() < 1e-12);
    }

    #[test]
    fn rotation_is_right_handed() {
        let r = rotate(DVec3::Z, 90.0).unwrap();
        assert!((r.transform_vector3(DVec3::X) - DVec3::Y).length() < 1e-12);
        assert!(rotate(DVec3::ZERO, 10.0).is_none());
        // A unit axis gives the rigid rotation.
        let a = DVec3::new(1.0, 2.0, 2.0) / 3.0;
        let r = rotate(a, 37.0).unwrap();
        let q = DMat4::from_axis_angle(a, 37f64.to_radians());
        assert!(r.abs_diff_eq(q, 1e-12), "{r:?} vs {q:?}");
    }

    #[test]
    fn rotation_keeps_an_unnormalised_axis_as_mitsuba_3() {
        // mi.ScalarTransform4f().rotate([1, 1, 0], 12).matrix, Mitsuba 3.9.1 (rows).
        let mitsuba = [
            [1.0, 0.02185243, 0.2079117],
            [0.02185243, 1.0, -0.2079117],
            [-0.2079117, 0.2079117, 0.97814757],
        ];
        let r = rotate(DVec3::new(1.0, 1.0, 0.0), 12.0).unwrap();
        for (i, row) in mitsuba.iter().enumerate() {
            for (j, &v) in row.iter().enumerate() {
                assert!(
                    (r.col(j)[i] - v).abs() < 1e-7,
                    "({i}, {j}): {} vs {v}",
                    r.col(j)[i]
                );
            }
        }
    }

    #[test]
    fn look_at_basis() {
        let m = look_at(DVec3::new(0.0, 0.0, 5.0), DVec3::ZERO, DVec3::Y).unwrap();
        // dir = −z, up = +y, left = up × dir = y × (−z) = −x.
        let expected = DMat4::from_cols(
            DVec4::new(-1.0, 0.0, 0.0, 0.0),
            DVec4::new(0.0, 1.0, 0.0, 0.0),
            DVec4::new(0.0, 0.0, -1.0, 0.0),
            DVec4::new(0.0, 0.0, 5.0, 1.0),
        );
        assert!(close(m, expected), "{m}");
        assert!(look_at(DVec3::ZERO, DVec3::ZERO, DVec3::Y).is_none());
        assert!(look_at(DVec3::ZERO, DVec3::Y, DVec3::Y).is_none());
        // A zero up vector picks a perpendicular one.
        let m = look_at(DVec3::ZERO, DVec3::Z, DVec3::ZERO).unwrap();
        assert!(m.x_axis.truncate().dot(DVec3::Z).abs() < 1e-12);
    }
}
