//! Water at one level (paper §4.1): lakes flat at their level and the sea
//! at 0 m, set in the height grid so that the terrain, the beds and the
//! water pieces all follow it and the shore stays watertight.
//!
//! A level is set on every sample that is a corner of a grid cell the
//! water area meets, so the bilinear height anywhere on the water is the
//! level exactly. Waters whose cells share a sample take the lower of
//! their levels. Near the coast the land is eased down to the sea over a
//! band, as a DEM puts the shore metres above the water.

use std::collections::BTreeMap;

use geo_types::{Coord, LineString, MultiPolygon};
use landscaper_model::{Feature, Frame, HeightGrid};

use crate::params::ClassSelect;

/// Lays the water flat in `h`: the land within `band_m` of the `coast`
/// eased down to the sea, then the sea (features of coastline classes) at
/// 0 m and the still water of flat classes at their levels. Returns how
/// many areas were laid flat.
pub(crate) fn level_water(
    h: &mut HeightGrid,
    features: &[Feature],
    classes: &[ClassSelect],
    coast: &[LineString<f64>],
    (frame, band_m): (&Frame, f64),
) -> usize {
    let z0 = frame.z_mm(0.0);
    let sea = |f: &Feature| classes[f.class as usize].coastline;
    if features.iter().any(sea) {
        ease_to_coast(h, coast, z0, frame.mm(band_m));
    }
    let mut levels = Vec::new();
    for f in features {
        let c = &classes[f.class as usize];
        if c.coastline {
            levels.push(Level { area: &f.area, z: z0 });
        } else if c.flat && !flowing(&f.attrs) {
            let shore = shore_level(h, &f.area);
            let ele = f.attrs.get("ele").and_then(|v| v.trim().parse::<f64>().ok()).filter(|e| e.is_finite());
            levels.push(Level { area: &f.area, z: ele.map_or(shore, |e| shore.min(frame.z_mm(e))) });
        }
    }
    set_levels(h, &levels);
    levels.len()
}

/// An area to lay flat at level `z` (model mm).
pub(crate) struct Level<'a> {
    /// The water area (model mm).
    pub area: &'a MultiPolygon<f64>,
    /// Its level.
    pub z: f64,
}

/// Whether an area with these kept tags (a feature's `attrs`) is flowing
/// water, which follows the terrain rather than lying flat.
pub fn flowing(attrs: &BTreeMap<String, String>) -> bool {
    let water = attrs.get("water").map(String::as_str);
    let waterway = attrs.get("waterway").map(String::as_str);
    matches!(water, Some("river" | "stream" | "canal" | "ditch" | "drain" | "rapids" | "stream_pool"))
        || matches!(waterway, Some("riverbank" | "river" | "canal" | "stream"))
}

/// The lowest height (mm) on the rings of `area`, sampled at every vertex
/// and at most a grid spacing apart along the edges.
pub(crate) fn shore_level(h: &HeightGrid, area: &MultiPolygon<f64>) -> f64 {
    let mut lo = f64::INFINITY;
    for ring in area.0.iter().flat_map(|p| std::iter::once(p.exterior()).chain(p.interiors())) {
        for l in ring.lines() {
            let steps = ((l.end - l.start).x.hypot((l.end - l.start).y) / h.spacing).ceil().max(1.0) as usize;
            for k in 0..steps {
                let q = l.start + (l.end - l.start) * (k as f64 / steps as f64);
                lo = lo.min(h.height(q.x, q.y));
            }
        }
    }
    lo
}

/// Sets each area's samples to its level (the lowest of the levels of the
/// waters it shares samples with); returns the levels set, per area.
pub(crate) fn set_levels(h: &mut HeightGrid, levels: &[Level]) -> Vec<f64> {
    let mut group: Vec<usize> = (0..levels.len()).collect();
    fn root(g: &mut [usize], mut k: usize) -> usize {
        while g[k] != k {
            g[k] = g[g[k]];
            k = g[k];
        }
        k
    }
    let mut owner: BTreeMap<usize, usize> = BTreeMap::new();
    let mut samples: Vec<Vec<usize>> = Vec::with_capacity(levels.len());
    for (k, l) in levels.iter().enumerate() {
        let s = area_samples(h, l.area);
        for &q in &s {
            if let Some(&o) = owner.get(&q) {
                let (a, b) = (root(&mut group, o), root(&mut group, k));
                group[a.max(b)] = a.min(b);
            } else {
                owner.insert(q, k);
            }
        }
        samples.push(s);
    }
    let mut lowest: BTreeMap<usize, f64> = BTreeMap::new();
    for (k, l) in levels.iter().enumerate() {
        let r = root(&mut group, k);
        let e = lowest.entry(r).or_insert(f64::INFINITY);
        *e = e.min(l.z);
    }
    let mut out = Vec::with_capacity(levels.len());
    for (k, s) in samples.iter().enumerate() {
        let z = lowest[&root(&mut group, k)];
        for &q in s {
            h.z[q] = z as f32;
        }
        out.push(z);
    }
    out
}

/// Eases the land within `band` (mm) of the coast down to the sea level
/// `z0`: a sample at distance d rises from `z0` with smoothstep(d / band).
/// Samples below `z0` stay.
pub(crate) fn ease_to_coast(h: &mut HeightGrid, coast: &[LineString<f64>], z0: f64, band: f64) {
    if band <= 0.0 {
        return;
    }
    let mut dist = vec![f64::INFINITY; h.z.len()];
    let r = band / h.spacing;
    for l in coast.iter().flat_map(|c| c.lines()) {
        let (a, b) = (index(h, l.start), index(h, l.end));
        let i0 = (a.x.min(b.x) - r).floor().max(0.0) as usize;
        let j0 = (a.y.min(b.y) - r).floor().max(0.0) as usize;
        let i1 = ((a.x.max(b.x) + r).ceil().max(0.0) as usize).min(h.nx - 1);
        let j1 = ((a.y.max(b.y) + r).ceil().max(0.0) as usize).min(h.ny - 1);
        for j in j0..=j1 {
            for i in i0..=i1 {
                let d = landscaper_geom::point_segment_distance([i as f64, j as f64], &[[a.x, a.y], [b.x, b.y]])
                    * h.spacing;
                let q = j * h.nx + i;
                dist[q] = dist[q].min(d);
            }
        }
    }
    for (z, d) in h.z.iter_mut().zip(dist) {
        if d < band && (*z as f64) > z0 {
            let t = d / band;
            *z = (z0 + (*z as f64 - z0) * t * t * (3.0 - 2.0 * t)) as f32;
        }
    }
}

/// A model point in grid index units.
fn index(h: &HeightGrid, p: Coord<f64>) -> Coord<f64> {
    Coord { x: (p.x - h.origin[0]) / h.spacing, y: (p.y - h.origin[1]) / h.spacing }
}

/// The samples (indices into `h.z`) at the corners of the cells `area`
/// meets: the cells its rings pass through, and those inside it.
fn area_samples(h: &HeightGrid, area: &MultiPolygon<f64>) -> Vec<usize> {
    let (cx, cy) = (h.nx - 1, h.ny - 1);
    let mut cells = std::collections::BTreeSet::new();
    let rings: Vec<&LineString<f64>> =
        area.0.iter().flat_map(|p| std::iter::once(p.exterior()).chain(p.interiors())).collect();
    for l in rings.iter().flat_map(|r| r.lines()) {
        traverse(index(h, l.start), index(h, l.end), |i, j| {
            if (0..cx as i64).contains(&i) && (0..cy as i64).contains(&j) {
                cells.insert((j as usize, i as usize));
            }
        });
    }
    for j in 0..cy {
        let y = j as f64 + 0.5;
        let mut xs: Vec<f64> = Vec::new();
        for l in rings.iter().flat_map(|r| r.lines()) {
            let (a, b) = (index(h, l.start), index(h, l.end));
            if (a.y <= y) != (b.y <= y) {
                xs.push(a.x + (y - a.y) * (b.x - a.x) / (b.y - a.y));
            }
        }
        xs.sort_by(f64::total_cmp);
        for pair in xs.chunks_exact(2) {
            let first = (pair[0] - 0.5).ceil().max(0.0) as usize;
            let last = (pair[1] - 0.5).floor();
            if last >= 0.0 {
                cells.extend((first..=(last as usize).min(cx - 1)).map(|i| (j, i)));
            }
        }
    }
    let mut out: Vec<usize> = cells
        .into_iter()
        .flat_map(|(j, i)| [(i, j), (i + 1, j), (i, j + 1), (i + 1, j + 1)])
        .map(|(i, j)| j * h.nx + i)
        .collect();
    out.sort_unstable();
    out.dedup();
    out
}

/// Calls `f` for every grid cell (i, j) the segment a–b (index units)
/// passes through, in order (a grid traversal after Amanatides and Woo).
fn traverse(a: Coord<f64>, b: Coord<f64>, mut f: impl FnMut(i64, i64)) {
    let (mut i, mut j) = (a.x.floor() as i64, a.y.floor() as i64);
    let (ie, je) = (b.x.floor() as i64, b.y.floor() as i64);
    let d = b - a;
    let step = |v: f64| if v > 0.0 { 1 } else { -1 };
    let first = |p: f64, c: i64, v: f64| match v {
        v if v > 0.0 => (c as f64 + 1.0 - p) / v,
        v if v < 0.0 => (p - c as f64) / -v,
        _ => f64::INFINITY,
    };
    let (mut tx, mut ty) = (first(a.x, i, d.x), first(a.y, j, d.y));
    let (dx, dy) = (1.0 / d.x.abs(), 1.0 / d.y.abs());
    f(i, j);
    for _ in 0..(ie - i).abs() + (je - j).abs() {
        if tx < ty {
            tx += dx;
            i += step(d.x);
        } else {
            ty += dy;
            j += step(d.y);
        }
        f(i, j);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use geo_types::Polygon;

    fn grid(n: usize) -> HeightGrid {
        let z = (0..n * n).map(|k| ((k % n) as f32) * 0.5 + (k / n) as f32 * 0.25).collect();
        HeightGrid { origin: [0.0, 0.0], spacing: 1.0, nx: n, ny: n, z }
    }

    fn square(x0: f64, y0: f64, s: f64) -> MultiPolygon<f64> {
        MultiPolygon(vec![Polygon::from(geo::Rect::new(Coord { x: x0, y: y0 }, Coord { x: x0 + s, y: y0 + s }))])
    }

    #[test]
    fn a_lake_is_flat_everywhere_inside_and_on_its_shore() {
        let mut h = grid(20);
        let lake = square(3.3, 4.7, 5.1);
        let z = shore_level(&h, &lake);
        assert!((z - (3.3 * 0.5 + 4.7 * 0.25)).abs() < 1e-9, "{z}");
        let set = set_levels(&mut h, &[Level { area: &lake, z }]);
        assert_eq!(set, vec![z]);
        for k in 0..=40 {
            for m in 0..=40 {
                let (x, y) = (3.3 + 5.1 * k as f64 / 40.0, 4.7 + 5.1 * m as f64 / 40.0);
                assert!((h.height(x, y) - z).abs() < 1e-6, "{x} {y}: {}", h.height(x, y));
            }
        }
        // Outside the cells it meets the terrain is untouched.
        assert_eq!(h.at(15, 15), 15.0 * 0.5 + 15.0 * 0.25);
    }

    #[test]
    fn waters_sharing_a_sample_take_the_lower_level() {
        let mut h = grid(20);
        let (a, b) = (square(2.2, 2.2, 3.0), square(5.6, 2.2, 3.0));
        let set = set_levels(&mut h, &[Level { area: &a, z: 3.0 }, Level { area: &b, z: 2.0 }]);
        assert_eq!(set, vec![2.0, 2.0]);
        let far = square(12.5, 12.5, 2.0);
        let set = set_levels(&mut h, &[Level { area: &a, z: 3.0 }, Level { area: &far, z: 1.0 }]);
        assert_eq!(set, vec![3.0, 1.0]);
    }

    #[test]
    fn the_land_eases_down_to_the_sea_within_the_band() {
        let mut h = HeightGrid { origin: [0.0, 0.0], spacing: 1.0, nx: 30, ny: 5, z: vec![10.0; 150] };
        let coast = LineString::from(vec![(10.0, -1.0), (10.0, 6.0)]);
        ease_to_coast(&mut h, &[coast], 2.0, 5.0);
        assert_eq!(h.at(10, 2), 2.0);
        assert!((h.at(12, 2) - (2.0 + 8.0 * 0.4 * 0.4 * (3.0 - 0.8))).abs() < 1e-5);
        assert_eq!(h.at(16, 2), 10.0);
        assert_eq!(h.at(5, 2), 10.0, "a band's width away");
    }

    #[test]
    fn river_areas_follow_the_terrain() {
        let a = |k: &str, v: &str| [(k.to_string(), v.to_string())].into_iter().collect();
        assert!(flowing(&a("water", "river")));
        assert!(flowing(&a("waterway", "riverbank")));
        assert!(!flowing(&a("water", "lake")));
        assert!(!flowing(&BTreeMap::new()));
    }
}
