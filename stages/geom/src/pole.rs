//! The pole of inaccessibility of a polygon: the interior point farthest
//! from its boundary, found by the quadtree search of Mapbox's polylabel,
//! deterministic (equal cells are taken in the order they were made) and
//! with a budget of cells.
//!
//! (The `polylabel` crate is licensed BlueOak-1.0.0, outside this project's
//! licence list, and has no budget.)

use std::cmp::Ordering;
use std::collections::BinaryHeap;

use geo_types::Polygon;

use crate::distance::point_segment_distance2;
use crate::predicates::crosses_ray;
use crate::segments::points_bbox;
use crate::Pt;

/// Signed distance from `p` to the polygon's boundary: positive inside.
fn signed_distance(p: Pt, poly: &Polygon<f64>) -> f64 {
    let mut inside = false;
    let mut d2 = f64::INFINITY;
    for ring in std::iter::once(poly.exterior()).chain(poly.interiors()) {
        for w in ring.0.windows(2) {
            let (a, b) = ([w[0].x, w[0].y], [w[1].x, w[1].y]);
            inside ^= crosses_ray(p, a, b);
            d2 = d2.min(point_segment_distance2(p, &[a, b]));
        }
    }
    let d = d2.sqrt();
    if inside {
        d
    } else {
        -d
    }
}

/// A square cell of the search: centre, half size, distance, best possible.
#[derive(Clone, Copy, Debug)]
struct Cell {
    c: Pt,
    h: f64,
    d: f64,
    max: f64,
    seq: u64,
}

impl Cell {
    fn new(c: Pt, h: f64, poly: &Polygon<f64>, seq: u64) -> Cell {
        let d = signed_distance(c, poly);
        Cell { c, h, d, max: d + h * std::f64::consts::SQRT_2, seq }
    }
}

impl PartialEq for Cell {
    fn eq(&self, o: &Self) -> bool {
        self.cmp(o) == Ordering::Equal
    }
}
impl Eq for Cell {}
impl PartialOrd for Cell {
    fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}
impl Ord for Cell {
    fn cmp(&self, o: &Self) -> Ordering {
        self.max.total_cmp(&o.max).then(o.seq.cmp(&self.seq))
    }
}

/// The pole of inaccessibility of `poly` to within `precision`, and its
/// distance to the boundary. At most `budget` cells are examined.
///
/// ```
/// use geo_types::polygon;
/// let square = polygon![(x: 0.0, y: 0.0), (x: 4.0, y: 0.0), (x: 4.0, y: 4.0), (x: 0.0, y: 4.0)];
/// let (p, d) = landscaper_geom::pole_of_inaccessibility(&square, 0.01, 1000);
/// assert_eq!((p, d), ([2.0, 2.0], 2.0));
/// ```
pub fn pole_of_inaccessibility(poly: &Polygon<f64>, precision: f64, budget: usize) -> (Pt, f64) {
    let Some(b) = points_bbox(poly.exterior().0.iter().map(|c| [c.x, c.y])) else { return ([0.0, 0.0], 0.0) };
    let (w, h) = (b[1][0] - b[0][0], b[1][1] - b[0][1]);
    let size = w.min(h);
    let mut seq = 0;
    let mut next = || {
        seq += 1;
        seq
    };
    // Start with the centroid-ish centre of the box and the box centre.
    let centre = [b[0][0] + w / 2.0, b[0][1] + h / 2.0];
    let mut best = Cell::new(centre, 0.0, poly, next());
    if size <= 0.0 {
        return (best.c, best.d.max(0.0));
    }
    if let Some(c) = geo::Centroid::centroid(poly) {
        let cc = Cell::new([c.x(), c.y()], 0.0, poly, next());
        if cc.d > best.d {
            best = cc;
        }
    }
    let mut heap = BinaryHeap::new();
    let half = size / 2.0;
    let mut x = b[0][0];
    while x < b[1][0] {
        let mut y = b[0][1];
        while y < b[1][1] {
            heap.push(Cell::new([x + half, y + half], half, poly, next()));
            y += size;
        }
        x += size;
    }
    let mut examined = heap.len();
    while let Some(cell) = heap.pop() {
        if cell.d > best.d {
            best = cell;
        }
        if cell.max - best.d <= precision || examined >= budget {
            continue;
        }
        let q = cell.h / 2.0;
        for (dx, dy) in [(-q, -q), (q, -q), (-q, q), (q, q)] {
            heap.push(Cell::new([cell.c[0] + dx, cell.c[1] + dy], q, poly, next()));
        }
        examined += 4;
    }
    (best.c, best.d.max(0.0))
}

#[cfg(test)]
mod tests {
    use super::*;
    use geo_types::polygon;

    #[test]
    fn pole_of_an_l_is_inside() {
        let l = polygon![(x: 0.0, y: 0.0), (x: 10.0, y: 0.0), (x: 10.0, y: 2.0), (x: 2.0, y: 2.0), (x: 2.0, y: 10.0), (x: 0.0, y: 10.0)];
        let (p, d) = pole_of_inaccessibility(&l, 0.01, 10_000);
        assert!(signed_distance(p, &l) > 0.9, "{p:?} {d}");
        // The largest circle touches both outer sides and the inner corner: r = 2√2 / (1 + √2).
        assert!((d - 2.0 * 2f64.sqrt() / (1.0 + 2f64.sqrt())).abs() < 0.02, "{d}");
    }
}
