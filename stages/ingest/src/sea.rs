//! The sea from `natural=coastline` ways (OSM's rule: land on the left,
//! water on the right of the way's direction).
//!
//! Coastline ways are joined end to start into chains ([`chains`]), cut at
//! the region's outline, and the sea is walked: from where a chain leaves
//! the region, clockwise along the outline (the sea lies to the right) to
//! where the next chain enters, along that chain, and so on until the ring
//! closes ([`sea`]). Closed chains inside the region are islands
//! (counter-clockwise) or enclosed sea (clockwise). A region that no
//! coastline crosses is all land, or all sea around its islands; with no
//! coastline at all it is sea only if the caller says so (the DEM is at sea
//! level throughout).

use geo::{Area, BooleanOps, Contains, Orient};
use geo_types::{Coord, LineString, MultiPolygon, Polygon};

/// The sea inside a region and the coastline it was made from.
#[derive(Debug, Clone)]
pub(crate) struct Sea {
    /// The sea, clipped to the region.
    pub area: MultiPolygon<f64>,
    /// The coastline inside the region (what the land is eased down to).
    pub coast: Vec<LineString<f64>>,
    /// Chains that end inside the region (an extract that cuts the
    /// coastline, or a broken coastline): left out.
    pub open_chains: u64,
}

/// Joins coastline ways into chains: a way whose first point is another's
/// last is appended to it (coastline ways share their end nodes, so the
/// coordinates are equal). Chains that close are rings.
pub(crate) fn chains(mut ways: Vec<LineString<f64>>) -> Vec<LineString<f64>> {
    ways.retain(|w| w.0.len() >= 2);
    let key = |c: &Coord<f64>| (c.x.to_bits(), c.y.to_bits());
    let mut by_start: std::collections::BTreeMap<(u64, u64), Vec<usize>> = Default::default();
    for (i, w) in ways.iter().enumerate() {
        by_start.entry(key(&w.0[0])).or_default().push(i);
    }
    let mut used = vec![false; ways.len()];
    let mut out = Vec::new();
    // Start from ways no other way leads into, then from what is left (rings).
    let has_pred: Vec<bool> = {
        let ends: std::collections::BTreeSet<(u64, u64)> = ways.iter().map(|w| key(w.0.last().unwrap())).collect();
        ways.iter().map(|w| ends.contains(&key(&w.0[0]))).collect()
    };
    let order: Vec<usize> = (0..ways.len()).filter(|&i| !has_pred[i]).chain(0..ways.len()).collect();
    for start in order {
        if used[start] {
            continue;
        }
        used[start] = true;
        let mut chain = ways[start].0.clone();
        while chain.first() != chain.last() || chain.len() < 3 {
            let next = by_start.get(&key(chain.last().unwrap())).and_then(|v| v.iter().find(|&&j| !used[j]));
            let Some(&j) = next else { break };
            used[j] = true;
            chain.extend_from_slice(&ways[j].0[1..]);
        }
        out.push(LineString::new(chain));
    }
    out
}

/// The sea of `region` (model mm, exterior counter-clockwise) bounded by
/// the coastline `chains`; `all_sea` says whether a region no coastline
/// touches is sea.
pub(crate) fn sea(chains: &[LineString<f64>], region: &Polygon<f64>, all_sea: bool) -> Sea {
    let outline = Outline::new(region);
    let mut crossings = Vec::new();
    let mut rings = Vec::new();
    let mut s = Sea { area: MultiPolygon(vec![]), coast: Vec::new(), open_chains: 0 };
    for c in chains {
        match cut(c, &outline, region) {
            Cut::Ring(r) => rings.push(r),
            Cut::Pieces(p) => crossings.extend(p),
            Cut::Open => s.open_chains += 1,
            Cut::Outside => {}
        }
    }
    s.coast = crossings.iter().map(|p: &Piece| p.line.clone()).chain(rings.iter().cloned()).collect();
    let (islands, enclosed): (Vec<_>, Vec<_>) = rings.into_iter().partition(|r| ring_area(r) > 0.0);
    let to_mp = |rs: Vec<LineString<f64>>| {
        MultiPolygon(rs.into_iter().map(|r| Polygon::new(r, vec![]).orient(geo::orient::Direction::Default)).collect())
    };
    let region_mp = MultiPolygon(vec![region.clone()]);
    let mut water = if !crossings.is_empty() {
        to_mp(walk(&crossings, &outline))
    } else if !islands.is_empty() || all_sea && enclosed.is_empty() {
        region_mp.clone()
    } else {
        MultiPolygon(vec![])
    };
    water = valid(water).difference(&valid(to_mp(islands))).union(&valid(to_mp(enclosed)));
    s.area = water.intersection(&region_mp).orient(geo::orient::Direction::Default);
    s.area.0.retain(|p| p.unsigned_area() > 1e-9);
    s
}

/// Rings walked by hand may touch themselves; a union with nothing makes
/// them a valid multipolygon for the boolean operations.
fn valid(mp: MultiPolygon<f64>) -> MultiPolygon<f64> {
    geo::unary_union(mp.0.iter())
}

/// The signed area of a closed ring (positive counter-clockwise).
fn ring_area(r: &LineString<f64>) -> f64 {
    Polygon::new(r.clone(), vec![]).signed_area()
}

/// The region's outer ring with its length along it, so points on it can
/// be ordered.
struct Outline {
    /// The ring's points (closed: last = first), counter-clockwise.
    pts: Vec<Coord<f64>>,
    /// The distance along the ring of each point.
    at: Vec<f64>,
}

impl Outline {
    fn new(region: &Polygon<f64>) -> Outline {
        let mut pts = region.exterior().0.clone();
        if ring_area(region.exterior()) < 0.0 {
            pts.reverse();
        }
        let mut at = vec![0.0];
        for w in pts.windows(2) {
            at.push(at.last().unwrap() + (w[1] - w[0]).x.hypot((w[1] - w[0]).y));
        }
        Outline { pts, at }
    }

    fn length(&self) -> f64 {
        *self.at.last().unwrap()
    }

    /// Where segment `a`–`b` crosses the outline: (fraction along a–b,
    /// distance along the outline).
    fn crossings(&self, a: Coord<f64>, b: Coord<f64>) -> Vec<(f64, f64)> {
        let mut out = Vec::new();
        for (k, w) in self.pts.windows(2).enumerate() {
            let (c, d) = (w[0], w[1]);
            let (r, q) = (b - a, d - c);
            let den = r.x * q.y - r.y * q.x;
            if den == 0.0 {
                continue;
            }
            let t = ((c.x - a.x) * q.y - (c.y - a.y) * q.x) / den;
            let u = ((c.x - a.x) * r.y - (c.y - a.y) * r.x) / den;
            if (0.0..1.0).contains(&t) && (0.0..1.0).contains(&u) {
                out.push((t, self.at[k] + u * (self.at[k + 1] - self.at[k])));
            }
        }
        out
    }

    /// The outline's points strictly between distances `from` and `to`
    /// going clockwise (decreasing distance, wrapping at the start).
    fn clockwise(&self, from: f64, to: f64) -> Vec<Coord<f64>> {
        let n = self.pts.len() - 1;
        let gap = (from - to).rem_euclid(self.length());
        let mut out: Vec<(f64, Coord<f64>)> = (0..n)
            .map(|k| ((from - self.at[k]).rem_euclid(self.length()), self.pts[k]))
            .filter(|&(back, _)| back > 0.0 && back < gap)
            .collect();
        out.sort_by(|a, b| a.0.total_cmp(&b.0));
        out.into_iter().map(|(_, p)| p).collect()
    }
}

/// A stretch of coastline inside the region from outline to outline.
#[derive(Debug, Clone)]
struct Piece {
    line: LineString<f64>,
    /// Where it enters and leaves, as distances along the outline.
    enter: f64,
    leave: f64,
}

enum Cut {
    /// A closed chain wholly inside the region.
    Ring(LineString<f64>),
    /// The stretches inside the region of a chain that crosses it.
    Pieces(Vec<Piece>),
    /// A chain that ends inside the region.
    Open,
    /// Nothing inside the region.
    Outside,
}

/// Cuts a chain at the region's outline.
fn cut(chain: &LineString<f64>, outline: &Outline, region: &Polygon<f64>) -> Cut {
    let closed = chain.0.first() == chain.0.last();
    // (point, distance along the outline if it is a crossing)
    let mut pts: Vec<(Coord<f64>, Option<f64>)> = Vec::new();
    for w in chain.0.windows(2) {
        pts.push((w[0], None));
        let mut xs = outline.crossings(w[0], w[1]);
        xs.sort_by(|a, b| a.0.total_cmp(&b.0));
        for (t, s) in xs {
            pts.push((w[0] + (w[1] - w[0]) * t, Some(s)));
        }
    }
    pts.push((*chain.0.last().unwrap(), None));
    let inside = |p: Coord<f64>| region.contains(&geo_types::Point(p));
    if pts.iter().all(|p| p.1.is_none()) {
        return match (inside(chain.0[0]), closed) {
            (true, true) => Cut::Ring(chain.clone()),
            (true, false) => Cut::Open,
            (false, _) => Cut::Outside,
        };
    }
    if closed {
        // Start at the first crossing so no stretch wraps around the end.
        let k = pts.iter().position(|p| p.1.is_some()).unwrap();
        let mut r = pts[k..pts.len() - 1].to_vec();
        r.extend_from_slice(&pts[..=k]);
        pts = r;
    }
    let mut pieces = Vec::new();
    let mut open = false;
    let mut start = 0;
    for k in 1..pts.len() {
        if pts[k].1.is_none() && k + 1 < pts.len() {
            continue;
        }
        let stretch = &pts[start..=k];
        let mid = if stretch.len() > 2 { stretch[1].0 } else { (stretch[0].0 + stretch[1].0) * 0.5 };
        if inside(mid) {
            match (stretch[0].1, stretch[stretch.len() - 1].1) {
                (Some(enter), Some(leave)) => {
                    pieces.push(Piece { line: stretch.iter().map(|p| p.0).collect(), enter, leave })
                }
                _ => open = true,
            }
        }
        start = k;
    }
    match (open, pieces.is_empty()) {
        (true, _) => Cut::Open,
        (false, true) => Cut::Outside,
        (false, false) => Cut::Pieces(pieces),
    }
}

/// The sea rings: from each stretch's exit clockwise along the outline to
/// the nearest entry, and on until back at the first stretch.
fn walk(pieces: &[Piece], outline: &Outline) -> Vec<LineString<f64>> {
    let len = outline.length();
    let mut used = vec![false; pieces.len()];
    let mut rings = Vec::new();
    for first in 0..pieces.len() {
        if used[first] {
            continue;
        }
        let mut ring: Vec<Coord<f64>> = Vec::new();
        let mut k = first;
        for _ in 0..=pieces.len() {
            used[k] = true;
            ring.extend_from_slice(&pieces[k].line.0);
            let leave = pieces[k].leave;
            let next = (0..pieces.len())
                .filter(|&j| j == first || !used[j])
                .min_by(|&a, &b| {
                    let da = (leave - pieces[a].enter).rem_euclid(len);
                    let db = (leave - pieces[b].enter).rem_euclid(len);
                    da.total_cmp(&db)
                })
                .expect("the first stretch is always a candidate");
            ring.extend(outline.clockwise(leave, pieces[next].enter));
            if next == first {
                break;
            }
            k = next;
        }
        ring.push(ring[0]);
        rings.push(LineString::new(ring));
    }
    rings
}

#[cfg(test)]
mod tests {
    use super::*;

    fn square(s: f64) -> Polygon<f64> {
        geo::Rect::new(Coord { x: 0.0, y: 0.0 }, Coord { x: s, y: s }).to_polygon()
    }

    fn line(pts: &[(f64, f64)]) -> LineString<f64> {
        pts.iter().map(|&(x, y)| Coord { x, y }).collect()
    }

    #[test]
    fn a_coastline_across_the_region_leaves_the_sea_on_its_right() {
        // Eastwards along y = 40: land north (left), sea south.
        let s = sea(&[line(&[(-10.0, 40.0), (50.0, 40.0), (110.0, 40.0)])], &square(100.0), false);
        assert!((s.area.unsigned_area() - 4000.0).abs() < 1e-6, "{}", s.area.unsigned_area());
        // Westwards: the sea is north.
        let s = sea(&[line(&[(110.0, 40.0), (-10.0, 40.0)])], &square(100.0), false);
        assert!((s.area.unsigned_area() - 6000.0).abs() < 1e-6);
    }

    #[test]
    fn a_coastline_crossing_twice_with_an_island_in_the_sea() {
        // A bay: the coast comes in from the south edge, turns and leaves
        // by it again, with the sea (a 40 × 60 inlet) inside the loop.
        let coast = line(&[(30.0, -5.0), (30.0, 60.0), (70.0, 60.0), (70.0, -5.0)]);
        let island = line(&[(40.0, 20.0), (60.0, 20.0), (60.0, 30.0), (40.0, 30.0), (40.0, 20.0)]);
        let s = sea(&chains(vec![coast, island]), &square(100.0), false);
        assert!((s.area.unsigned_area() - (40.0 * 60.0 - 200.0)).abs() < 1e-6, "{}", s.area.unsigned_area());
        assert_eq!(s.area.0.len(), 1);
        assert_eq!(s.area.0[0].interiors().len(), 1);
        // The other way round the loop is a peninsula: the sea is outside it.
        let cape = line(&[(70.0, -5.0), (70.0, 60.0), (30.0, 60.0), (30.0, -5.0)]);
        let s = sea(&[cape], &square(100.0), false);
        assert!((s.area.unsigned_area() - (1e4 - 40.0 * 60.0)).abs() < 1e-6);
    }

    #[test]
    fn two_coasts_make_two_seas_and_an_island_alone_means_sea_around_it() {
        let a = line(&[(-5.0, 20.0), (105.0, 20.0)]); // sea south of y = 20
        let b = line(&[(105.0, 80.0), (-5.0, 80.0)]); // sea north of y = 80
        let s = sea(&[a, b], &square(100.0), false);
        assert!((s.area.unsigned_area() - 4000.0).abs() < 1e-6);
        assert_eq!(s.area.0.len(), 2);
        let island = line(&[(10.0, 10.0), (20.0, 10.0), (20.0, 20.0), (10.0, 20.0), (10.0, 10.0)]);
        let s = sea(&[island], &square(100.0), false);
        assert!((s.area.unsigned_area() - 9900.0).abs() < 1e-6);
        assert_eq!(sea(&[], &square(100.0), false).area.0.len(), 0);
        assert!((sea(&[], &square(100.0), true).area.unsigned_area() - 1e4).abs() < 1e-6);
    }

    #[test]
    fn ways_join_into_chains_and_open_ends_inside_are_left_out() {
        let ws = vec![line(&[(50.0, 40.0), (110.0, 40.0)]), line(&[(-10.0, 40.0), (50.0, 40.0)])];
        let c = chains(ws);
        assert_eq!(c.len(), 1);
        assert_eq!(c[0].0.len(), 3);
        let s = sea(&[line(&[(-10.0, 40.0), (50.0, 40.0)])], &square(100.0), false);
        assert_eq!(s.open_chains, 1);
        assert!(s.area.0.is_empty());
    }
}
