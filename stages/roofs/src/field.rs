//! Roof height fields over a footprint, as triangles whose z is a
//! horizontal distance (mm): how far the point lies inside the eaves along
//! its slope. The caller scales z by the slope (the pitch's tangent, or the
//! tagged rise over the largest z).
//!
//! * hipped: the straight skeleton, each face a slope from its wall;
//! * gabled: the skeleton with each end face (a triangle whose apex ends a
//!   ridge) made vertical: its apex moved onto its wall, so the two slopes
//!   beside it reach the wall as a gable; footprints with no such end
//!   (a square) get the ridge field;
//! * the ridge field: a ridge along the long axis of the footprint's
//!   minimum-area rectangle, two planes, exact on any footprint;
//! * skillion: one plane down towards `roof:direction` or the longest wall;
//! * pyramidal: every wall's plane up to an apex at the centre (convex
//!   footprints; others hipped).

use geo::{Area, BooleanOps, Centroid, TriangulateEarcut};
use geo_types::{Coord, LineString, MultiPolygon, Polygon};
use landscaper_geom::Rot;
use landscaper_skeleton::{Options, Skeleton};

/// A roof triangle: (x, y, z) at each corner.
pub(crate) type Tri = [[f64; 3]; 3];

/// The straight skeleton of a footprint.
pub(crate) fn skeleton(outline: &Polygon<f64>) -> Result<Skeleton, String> {
    let ring = |ls: &LineString<f64>| ls.coords().map(|c| [c.x, c.y]).collect::<Vec<_>>();
    let holes: Vec<Vec<[f64; 2]>> = outline.interiors().iter().map(ring).collect();
    landscaper_skeleton::skeleton(&ring(outline.exterior()), &holes, &Options::default()).map_err(|e| e.to_string())
}

/// The points (x, y, t) of every face of `sk`, with `moved` nodes replaced.
fn faces(sk: &Skeleton, moved: &[(u32, [f64; 2])]) -> Vec<Vec<[f64; 3]>> {
    sk.faces
        .iter()
        .map(|f| {
            f.nodes
                .iter()
                .map(|&n| {
                    let node = sk.nodes[n as usize];
                    let p = moved.iter().find(|(m, _)| *m == n).map_or(node.p, |(_, p)| *p);
                    [p[0], p[1], node.t]
                })
                .collect()
        })
        .collect()
}

/// The hipped roof: the skeleton's faces.
pub(crate) fn hipped(sk: &Skeleton) -> Vec<Tri> {
    faces(sk, &[]).iter().flat_map(|f| face_triangles(f)).collect()
}

/// The gabled roof from the skeleton, or `None` if it has no end face.
pub(crate) fn gabled(sk: &Skeleton) -> Option<Vec<Tri>> {
    let ring_nodes: usize = sk.rings.iter().map(Vec::len).sum();
    let tri_faces: Vec<&landscaper_skeleton::Face> = sk.faces.iter().filter(|f| f.nodes.len() == 3).collect();
    let mut moved = Vec::new();
    let mut ends = Vec::new();
    for (k, f) in sk.faces.iter().enumerate() {
        if f.nodes.len() != 3 || (f.nodes[2] as usize) < ring_nodes {
            continue;
        }
        let (a, b, n) = (f.nodes[0], f.nodes[1], f.nodes[2]);
        if tri_faces.iter().filter(|g| g.nodes[2] == n).count() != 1 || moved.iter().any(|(m, _)| *m == n) {
            continue;
        }
        let (pa, pb, pn) = (sk.nodes[a as usize].p, sk.nodes[b as usize].p, sk.nodes[n as usize].p);
        let d = [pb[0] - pa[0], pb[1] - pa[1]];
        let len2 = d[0] * d[0] + d[1] * d[1];
        let s = ((pn[0] - pa[0]) * d[0] + (pn[1] - pa[1]) * d[1]) / len2;
        if !(0.05..=0.95).contains(&s) {
            continue;
        }
        moved.push((n, [pa[0] + s * d[0], pa[1] + s * d[1]]));
        ends.push(k);
    }
    if moved.is_empty() {
        return None;
    }
    let all = faces(sk, &moved);
    let kept = all.iter().enumerate().filter(|(k, _)| !ends.contains(k));
    Some(kept.flat_map(|(_, f)| face_triangles(f)).collect())
}

/// The ridge field: two planes meeting along the long axis of the
/// footprint's minimum-area rectangle.
pub(crate) fn ridge(outline: &Polygon<f64>) -> Result<Vec<Tri>, String> {
    let pts: Vec<[f64; 2]> = outline.exterior().coords().map(|c| [c.x, c.y]).collect();
    let hull = landscaper_geom::convex_hull(pts.iter().copied());
    let angle = landscaper_geom::min_area_rect_angle(&hull);
    let mut r = Rot::degrees(angle);
    let size = landscaper_geom::rotated_size(&hull, r);
    if size[1] > size[0] {
        r = Rot::degrees(angle + 90.0);
    }
    let rotated: Vec<[f64; 2]> = hull.iter().map(|&p| r.apply(p)).collect();
    let (lo, hi) = landscaper_geom::bounds(rotated.iter().copied());
    let (mid, half) = ((lo[1] + hi[1]) / 2.0, (hi[1] - lo[1]) / 2.0);
    if half.is_nan() || half <= 0.0 {
        return Err("the footprint has no width".into());
    }
    let margin = (hi[0] - lo[0]) + 2.0 * half + 1.0;
    let side = |y0: f64, y1: f64| {
        let c = [[lo[0] - margin, y0], [hi[0] + margin, y0], [hi[0] + margin, y1], [lo[0] - margin, y1]];
        let ring: Vec<Coord<f64>> = c.iter().map(|&p| r.inverse(p)).map(|p| Coord { x: p[0], y: p[1] }).collect();
        MultiPolygon(vec![Polygon::new(LineString::new(ring), vec![])])
    };
    let z = |p: [f64; 2]| (half - (r.apply(p)[1] - mid).abs()).max(0.0);
    let fp = MultiPolygon(vec![outline.clone()]);
    let mut out = Vec::new();
    for half_plane in [side(lo[1] - margin, mid), side(mid, hi[1] + margin)] {
        for part in fp.intersection(&half_plane).0 {
            out.extend(poly_triangles(&part, &z));
        }
    }
    Ok(out)
}

/// The skillion roof: one plane falling towards `direction_deg` (compass
/// degrees the slope faces), or towards the longest wall's outside.
pub(crate) fn skillion(outline: &Polygon<f64>, direction_deg: Option<f64>) -> Vec<Tri> {
    let down = match direction_deg {
        Some(d) => [d.to_radians().sin(), d.to_radians().cos()],
        None => {
            let longest = outline.exterior().lines().max_by(|a, b| {
                let l = |s: &geo_types::Line<f64>| s.dx().hypot(s.dy());
                l(a).total_cmp(&l(b))
            });
            // Outer rings are counter-clockwise: the outside of an edge is on its right.
            longest.map_or([0.0, -1.0], |l| {
                let n = l.dx().hypot(l.dy()).max(1e-12);
                [l.dy() / n, -l.dx() / n]
            })
        }
    };
    let proj = |p: [f64; 2]| p[0] * down[0] + p[1] * down[1];
    let top = outline.exterior().coords().map(|c| proj([c.x, c.y])).fold(f64::NEG_INFINITY, f64::max);
    poly_triangles(outline, &|p| (top - proj(p)).max(0.0))
}

/// The pyramidal roof of a convex footprint without holes: every wall's
/// triangle up to the centroid, z there the centroid's distance to the
/// nearest wall line; `None` otherwise.
pub(crate) fn pyramidal(outline: &Polygon<f64>) -> Option<Vec<Tri>> {
    use geo::ConvexHull;
    let hull_area = outline.convex_hull().unsigned_area();
    if !outline.interiors().is_empty() || outline.unsigned_area() < hull_area * (1.0 - 1e-9) {
        return None;
    }
    let c = outline.centroid()?;
    let c = [c.x(), c.y()];
    let apex = outline
        .exterior()
        .lines()
        .map(|l| landscaper_geom::point_segment_distance(c, &[[l.start.x, l.start.y], [l.end.x, l.end.y]]))
        .fold(f64::INFINITY, f64::min);
    let tris = outline
        .exterior()
        .lines()
        .filter(|l| l.dx() != 0.0 || l.dy() != 0.0)
        .map(|l| [[l.start.x, l.start.y, 0.0], [l.end.x, l.end.y, 0.0], [c[0], c[1], apex]])
        .collect();
    Some(tris)
}

/// A face (x, y, z at each point, a simple polygon) as triangles.
fn face_triangles(face: &[[f64; 3]]) -> Vec<Tri> {
    let ring: Vec<Coord<f64>> = face.iter().map(|p| Coord { x: p[0], y: p[1] }).collect();
    let poly = Polygon::new(LineString::new(ring), vec![]);
    let z = |p: [f64; 2]| face.iter().find(|q| q[0] == p[0] && q[1] == p[1]).map_or(0.0, |q| q[2]);
    poly_triangles(&poly, &z)
}

/// `poly` as triangles, z at each corner from `z`.
fn poly_triangles(poly: &Polygon<f64>, z: &dyn Fn([f64; 2]) -> f64) -> Vec<Tri> {
    poly.earcut_triangles_iter()
        .filter(|t| t.unsigned_area() > 0.0)
        .map(|t| [t.v1(), t.v2(), t.v3()].map(|c| [c.x, c.y, z([c.x, c.y])]))
        .collect()
}

/// Whether `tris` cover `outline` once (their areas sum to its area) with
/// finite z of zero or more.
pub(crate) fn covers(tris: &[Tri], outline: &Polygon<f64>) -> bool {
    let area: f64 = tris
        .iter()
        .map(|t| ((t[1][0] - t[0][0]) * (t[2][1] - t[0][1]) - (t[2][0] - t[0][0]) * (t[1][1] - t[0][1])).abs() / 2.0)
        .sum();
    let want = outline.unsigned_area();
    let z_ok = tris.iter().flatten().all(|p| p[2].is_finite() && p[2] >= -1e-9);
    z_ok && !tris.is_empty() && (area - want).abs() <= 1e-6 * want.max(1e-12) + 1e-12
}
