//! Small geometry helpers shared by the modules: rings as point lists,
//! signed areas, centroids, conversions to and from `geo_types`.

use geo_types::{Coord, LineString, MultiPolygon, Polygon};

pub(crate) use landscaper_geom::Pt;

/// One polygon as rings of points, not closed (the last point is not the
/// first): the outer ring first (counter-clockwise), then holes (clockwise).
pub(crate) type Rings = Vec<Vec<Pt>>;

/// Twice the signed area of a ring (positive when counter-clockwise).
pub(crate) fn ring_area2(ring: &[Pt]) -> f64 {
    let n = ring.len();
    if n < 3 {
        return 0.0;
    }
    // Relative to the first point for precision.
    let o = ring[0];
    let mut s = 0.0;
    for k in 1..n - 1 {
        let a = ring[k];
        let b = ring[k + 1];
        s += (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
    }
    s
}

/// Signed area of a polygon given as rings (outer positive, holes negative).
pub(crate) fn rings_area(rings: &[Vec<Pt>]) -> f64 {
    rings.iter().map(|r| ring_area2(r)).sum::<f64>() * 0.5
}

/// Total area of a multipolygon in the same units.
pub(crate) fn multi_area(polys: &[Rings]) -> f64 {
    polys.iter().map(|p| rings_area(p)).sum()
}

/// The points of a `geo_types` ring without the closing repeat.
fn ring_points(ls: &LineString<f64>) -> Vec<Pt> {
    let mut v: Vec<Pt> = ls.0.iter().map(|c| [c.x, c.y]).collect();
    if v.len() > 1 && v.first() == v.last() {
        v.pop();
    }
    v
}

/// Converts a multipolygon to rings, making outer rings counter-clockwise and
/// holes clockwise, and dropping degenerate rings (fewer than 3 points).
pub(crate) fn from_multi(mp: &MultiPolygon<f64>) -> Vec<Rings> {
    let mut out = Vec::with_capacity(mp.0.len());
    for p in &mp.0 {
        let mut outer = ring_points(p.exterior());
        if outer.len() < 3 {
            continue;
        }
        if ring_area2(&outer) < 0.0 {
            outer.reverse();
        }
        let mut rings = vec![outer];
        for h in p.interiors() {
            let mut h = ring_points(h);
            if h.len() < 3 {
                continue;
            }
            if ring_area2(&h) > 0.0 {
                h.reverse();
            }
            rings.push(h);
        }
        out.push(rings);
    }
    out
}

/// Converts rings back to a `geo_types` polygon (rings closed).
pub(crate) fn to_polygon(rings: &[Vec<Pt>]) -> Polygon<f64> {
    let ls = |r: &Vec<Pt>| {
        let mut c: Vec<Coord<f64>> = r.iter().map(|p| Coord { x: p[0], y: p[1] }).collect();
        if let Some(f) = c.first().copied() {
            c.push(f);
        }
        LineString(c)
    };
    let mut it = rings.iter();
    let outer = it.next().map(ls).unwrap_or_else(|| LineString(vec![]));
    Polygon::new(outer, it.map(ls).collect())
}

/// Converts polygons as rings to a `geo_types` multipolygon.
pub(crate) fn to_multi(polys: &[Rings]) -> MultiPolygon<f64> {
    MultiPolygon(polys.iter().map(|p| to_polygon(p)).collect())
}

/// Area-weighted centroid of a polygon's rings (holes subtract); falls back to
/// the first point for degenerate polygons.
pub(crate) fn centroid(rings: &[Vec<Pt>]) -> Pt {
    let o = rings.first().and_then(|r| r.first()).copied().unwrap_or([0.0, 0.0]);
    let (mut a, mut cx, mut cy) = (0.0, 0.0, 0.0);
    for r in rings {
        let n = r.len();
        for k in 0..n {
            let p = [r[k][0] - o[0], r[k][1] - o[1]];
            let q = [r[(k + 1) % n][0] - o[0], r[(k + 1) % n][1] - o[1]];
            let c = p[0] * q[1] - q[0] * p[1];
            a += c;
            cx += (p[0] + q[0]) * c;
            cy += (p[1] + q[1]) * c;
        }
    }
    if a.abs() < 1e-300 {
        return o;
    }
    [o[0] + cx / (3.0 * a), o[1] + cy / (3.0 * a)]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn area_and_centroid_of_square_with_hole() {
        let p = vec![
            vec![[0.0, 0.0], [4.0, 0.0], [4.0, 4.0], [0.0, 4.0]],
            vec![[1.0, 1.0], [1.0, 2.0], [2.0, 2.0], [2.0, 1.0]],
        ];
        assert!((rings_area(&p) - 15.0).abs() < 1e-12);
        let c = centroid(&p);
        // (16·2 − 1·1.5) / 15
        assert!((c[0] - (32.0 - 1.5) / 15.0).abs() < 1e-12);
    }

    #[test]
    fn rotation_roundtrip() {
        let r = landscaper_geom::Rot::radians(0.3);
        let p = r.inverse(r.apply([1.5, -2.0]));
        assert!((p[0] - 1.5).abs() < 1e-14 && (p[1] + 2.0).abs() < 1e-14);
    }
}
