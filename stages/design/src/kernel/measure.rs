//! The measures of a solid a print estimate is made from: how much of its
//! surface faces sideways, up and down, how much room lies under the faces
//! that a slicer supports, and the outline of every layer a slicer cuts.

use serde::{Deserialize, Serialize};

use crate::kernel::solid::Solid;

/// Faces looking down this close (mm) to the solid's lowest point lie on
/// the bed: no support under them (half a 0.2 mm layer).
const ON_BED_MM: f64 = 0.1;

/// Faces looking down within this angle (degrees) of straight down get
/// support: PrusaSlicer's automatic overhang threshold at 0.2 mm layers and
/// 0.45 mm lines, as fitted to its support on the examples' layer pieces.
pub const SUPPORT_ANGLE_DEG: f64 = 45.0;

/// What [`measure`] found, printed as placed (lowest point on the bed).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Measures {
    /// The surface seen from the side: Σ area · √(1 − n_z²) (mm²).
    pub side_mm2: f64,
    /// The area seen from above of the faces looking up (mm²).
    pub up_mm2: f64,
    /// The area seen from below of the faces looking down (mm²).
    pub down_mm2: f64,
    /// The area seen from below of the faces a slicer supports: looking down
    /// within [`SUPPORT_ANGLE_DEG`] of straight down, above the bed (mm²).
    pub overhang_mm2: f64,
    /// The volume between those faces and the bed (mm³).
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
    let support_cos = SUPPORT_ANGLE_DEG.to_radians().cos();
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
            if zc > ON_BED_MM && -nz >= support_cos {
                m.overhang_mm2 += proj;
                m.under_mm3 += proj * zc;
            }
        }
    }
    m
}

/// One layer's cut through a solid, as a slicer sees it.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Section {
    /// The area inside the cut (mm²).
    pub area_mm2: f64,
    /// The length of its outline, holes included (mm).
    pub perimeter_mm: f64,
}

/// The solid cut at the middle of every layer `layer_mm` thick, from its
/// lowest point up. A closed, consistently oriented solid's cut is a set of
/// closed loops: each triangle the plane crosses gives one segment, oriented
/// by the triangle's normal, and the loops' area is Green's sum over them.
pub fn sections(s: &Solid, layer_mm: f64) -> Vec<Section> {
    let z0 = s.vertices.iter().map(|v| v[2]).fold(f64::INFINITY, f64::min);
    let z1 = s.vertices.iter().map(|v| v[2]).fold(f64::NEG_INFINITY, f64::max);
    if !(z0.is_finite() && layer_mm > 0.0) {
        return Vec::new();
    }
    let n = ((z1 - z0) / layer_mm).ceil().max(1.0) as usize;
    let mut out = vec![Section::default(); n];
    for t in &s.triangles {
        let p = t.map(|i| s.vertices[i as usize]);
        let lo = p.iter().map(|q| q[2]).fold(f64::INFINITY, f64::min) - z0;
        let hi = p.iter().map(|q| q[2]).fold(f64::NEG_INFINITY, f64::max) - z0;
        let first = (lo / layer_mm - 0.5).ceil().max(0.0) as usize;
        let last = ((hi / layer_mm - 0.5).floor().max(-1.0) + 1.0) as usize;
        let normal = [
            (p[1][1] - p[0][1]) * (p[2][2] - p[0][2]) - (p[1][2] - p[0][2]) * (p[2][1] - p[0][1]),
            (p[1][2] - p[0][2]) * (p[2][0] - p[0][0]) - (p[1][0] - p[0][0]) * (p[2][2] - p[0][2]),
        ];
        for (k, sec) in out.iter_mut().enumerate().take(last.min(n)).skip(first) {
            let z = z0 + (k as f64 + 0.5) * layer_mm;
            if let Some([a, b]) = cut(&p, z) {
                let d = [b[0] - a[0], b[1] - a[1]];
                // The solid lies left of the segment: along the normal turned a quarter left.
                let sign = (d[1] * normal[0] - d[0] * normal[1]).signum();
                sec.area_mm2 += sign * (a[0] * b[1] - b[0] * a[1]) / 2.0;
                sec.perimeter_mm += d[0].hypot(d[1]);
            }
        }
    }
    out
}

/// Where the plane at height `z` crosses a triangle: the two points on its
/// edges, if it crosses it (an edge counts from below to at or above).
fn cut(p: &[[f64; 3]; 3], z: f64) -> Option<[[f64; 2]; 2]> {
    let mut pts = [[0.0; 2]; 2];
    let mut found = 0;
    for (i, j) in [(0, 1), (1, 2), (2, 0)] {
        let (a, b) = (p[i], p[j]);
        if (a[2] < z) != (b[2] < z) && found < 2 {
            let t = (z - a[2]) / (b[2] - a[2]);
            pts[found] = [a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])];
            found += 1;
        }
    }
    (found == 2).then_some(pts)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kernel::solid::{extrude, ExtrudeOptions, Flat};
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
        let m = measure(&s);
        assert!((m.under_mm3 - 300.0).abs() < 1e-9 && (m.overhang_mm2 - 100.0).abs() < 1e-9, "{m:?}");
    }

    #[test]
    fn steep_faces_need_no_support() {
        // A wedge whose underside rises 60° from the bed: too steep for support.
        let wedge = |rise: f64| Solid {
            vertices: vec![[0., 0., 0.], [1., 0., rise], [0., 10., 0.], [1., 10., rise], [0., 0., rise + 1.0]],
            triangles: vec![[0, 2, 1], [1, 2, 3], [0, 1, 4], [2, 4, 3], [0, 4, 2], [1, 3, 4]],
        };
        let m = |r: f64| measure(&wedge(r));
        assert!(m(3f64.sqrt()).under_mm3 == 0.0, "{:?}", m(3f64.sqrt()));
        assert!(m(0.5).under_mm3 > 0.0 && m(0.5).overhang_mm2 > 9.0, "{:?}", m(0.5));
    }

    #[test]
    fn sections_of_a_box_and_a_frame() {
        let sq = polygon![(x: 0.0, y: 0.0), (x: 10.0, y: 0.0), (x: 10.0, y: 20.0), (x: 0.0, y: 20.0)];
        let s = extrude(&sq, &Flat(5.0), &Flat(0.0), &ExtrudeOptions::default()).unwrap();
        let cuts = sections(&s, 0.2);
        assert_eq!(cuts.len(), 25);
        for c in &cuts {
            assert!((c.area_mm2 - 200.0).abs() < 1e-9 && (c.perimeter_mm - 60.0).abs() < 1e-9, "{c:?}");
        }
        // A hole counts against the area and with the outline.
        let frame = geo_types::Polygon::new(
            sq.exterior().clone(),
            vec![geo_types::LineString::from(vec![(2.0, 2.0), (8.0, 2.0), (8.0, 18.0), (2.0, 18.0), (2.0, 2.0)])],
        );
        let s = extrude(&frame, &Flat(1.0), &Flat(0.0), &ExtrudeOptions::default()).unwrap();
        let cuts = sections(&s, 0.2);
        assert_eq!(cuts.len(), 5);
        assert!((cuts[2].area_mm2 - 104.0).abs() < 1e-9 && (cuts[2].perimeter_mm - 104.0).abs() < 1e-9, "{cuts:?}");
    }
}
