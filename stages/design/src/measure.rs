//! The measures of a solid a print estimate is made from: how much of its
//! surface faces sideways, up and down, and how much room lies under the
//! faces looking down (where a slicer puts support).

use serde::{Deserialize, Serialize};

use crate::solid::Solid;

/// Faces looking down this close (mm) to the solid's lowest point lie on
/// the bed: no support under them (half a 0.2 mm layer).
const ON_BED_MM: f64 = 0.1;

/// What [`measure`] found, printed as placed (lowest point on the bed).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Measures {
    /// The surface seen from the side: Σ area · √(1 − n_z²) (mm²).
    pub side_mm2: f64,
    /// The area seen from above of the faces looking up (mm²).
    pub up_mm2: f64,
    /// The area seen from below of the faces looking down (mm²).
    pub down_mm2: f64,
    /// The volume between the faces looking down that are above the bed and
    /// the bed (mm³).
    pub under_mm3: f64,
    /// Height from the lowest to the highest vertex (mm).
    pub height_mm: f64,
}

/// Measures `s`.
pub fn measure(s: &Solid) -> Measures {
    let z0 = s.vertices.iter().map(|v| v[2]).fold(f64::INFINITY, f64::min);
    let z1 = s.vertices.iter().map(|v| v[2]).fold(f64::NEG_INFINITY, f64::max);
    let mut m = Measures::default();
    if !z0.is_finite() {
        return m;
    }
    m.height_mm = z1 - z0;
    for t in &s.triangles {
        let [a, b, c] = t.map(|i| s.vertices[i as usize]);
        let u = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
        let w = [c[0] - a[0], c[1] - a[1], c[2] - a[2]];
        let n = [u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]];
        let twice = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
        if twice <= 0.0 {
            continue;
        }
        let area = twice / 2.0;
        let nz = n[2] / twice;
        m.side_mm2 += area * (1.0 - nz * nz).max(0.0).sqrt();
        let proj = area * nz.abs();
        if nz > 0.0 {
            m.up_mm2 += proj;
        } else {
            m.down_mm2 += proj;
            let zc = (a[2] + b[2] + c[2]) / 3.0 - z0;
            if zc > ON_BED_MM {
                m.under_mm3 += proj * zc;
            }
        }
    }
    m
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::solid::{extrude, ExtrudeOptions, Flat};
    use geo_types::polygon;

    #[test]
    fn a_box_has_its_faces_and_nothing_under_it() {
        let sq = polygon![(x: 0.0, y: 0.0), (x: 10.0, y: 0.0), (x: 10.0, y: 20.0), (x: 0.0, y: 20.0)];
        let s = extrude(&sq, &Flat(5.0), &Flat(0.0), &ExtrudeOptions::default()).unwrap();
        let m = measure(&s);
        assert!((m.side_mm2 - 300.0).abs() < 1e-9, "{m:?}");
        assert!((m.up_mm2 - 200.0).abs() < 1e-9 && (m.down_mm2 - 200.0).abs() < 1e-9, "{m:?}");
        assert_eq!(m.under_mm3, 0.0);
        assert!((m.height_mm - 5.0).abs() < 1e-12);
    }

    #[test]
    fn a_raised_slab_has_room_under_it() {
        let sq = polygon![(x: 0.0, y: 0.0), (x: 10.0, y: 0.0), (x: 10.0, y: 10.0), (x: 0.0, y: 10.0)];
        let slab = extrude(&sq, &Flat(4.0), &Flat(3.0), &ExtrudeOptions::default()).unwrap();
        // Lowest point on the bed: nothing under it.
        assert_eq!(measure(&slab).under_mm3, 0.0);
        // A slab resting on a post is measured from the post's foot.
        let post = polygon![(x: 4.0, y: 4.0), (x: 6.0, y: 4.0), (x: 6.0, y: 6.0), (x: 4.0, y: 6.0)];
        let mut s = slab.clone();
        let p = extrude(&post, &Flat(3.0), &Flat(0.0), &ExtrudeOptions::default()).unwrap();
        let off = s.vertices.len() as u32;
        s.vertices.extend(p.vertices);
        s.triangles.extend(p.triangles.iter().map(|t| t.map(|v| v + off)));
        assert!((measure(&s).under_mm3 - 300.0).abs() < 1e-9, "{:?}", measure(&s));
    }
}
