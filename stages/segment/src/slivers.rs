//! Sliver elimination: the parts of a layer that cannot print (narrower
//! than its minimum width plus its clearance, or smaller than the printable
//! minimum) go to the neighbouring layer they share the longest boundary
//! with, as map generalisation does (a footway's wedge beside a road
//! becomes road, a 5 m front garden between a house and the street becomes
//! street). Only what touches no layer that takes slivers is removed (the
//! base shows there), so the model loses area only at its edges and
//! between buildings.

use std::collections::HashMap;

use geo::{Area, BooleanOps, Buffer, Simplify};
use geo_types::{Coord, MultiPolygon, Polygon};
use landscaper_geom::point_segment_distance2;
use landscaper_model::width::{thin_parts, Thinned};
use rayon::prelude::*;

use crate::Layer;

/// How near (mm) a sliver's boundary must come to a neighbour's to count as
/// shared (the layers' boundaries are a few micrometres apart where they
/// meet: each layer is a union of its own).
const TOUCH_MM: f64 = 0.02;

/// The closing leaves two points where one was (a bevel at each small
/// turn); points this close (mm) to the line through their neighbours go.
const SIMPLIFY_MM: f64 = 5e-4;

/// Polygons smaller than this (mm²) are rounding noise, not features.
const NOISE_MM2: f64 = 1e-4;

/// A neighbour must share at least this much boundary (mm) to take a
/// sliver; one touching at a corner does not.
const MIN_SHARED_MM: f64 = 0.1;

/// Rounds of [`eliminate`]: a sliver given to a neighbour can leave a part
/// of it too thin there (its tip beyond the neighbour's edge), which the
/// next round gives on; what is left after the last goes in the cut.
const ROUNDS: usize = 3;

/// What one layer gave up before it was cut.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct Losses {
    /// Parts too thin that touched no neighbour and were removed.
    pub thin: Thinned,
    /// Polygons smaller than the printable minimum that were removed.
    pub small: Thinned,
    /// Parts (thin or small) given to a neighbouring layer.
    pub merged: Thinned,
}

/// What to do with each layer: its minimum width (printed + clearance, mm)
/// if it has one, and whether it takes its neighbours' slivers.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Rule {
    /// The narrowest a piece may print and its clearance, mm (`None`: no
    /// width check): parts narrower than their sum are slivers.
    pub min_width_mm: Option<[f64; 2]>,
    /// Takes slivers of other layers (buildings do not: their outline is
    /// their shape).
    pub takes: bool,
}

/// Splits every layer but the base (index 0) into what it keeps and its
/// slivers, then gives each sliver to the neighbour that takes it and
/// shares the longest boundary with it; repeated
/// while slivers move, at most [`ROUNDS`] times. Deterministic.
pub(crate) fn eliminate(layers: &mut [Layer], rules: &[Rule], min_area_mm2: f64) -> Vec<Losses> {
    let mut total = vec![Losses::default(); layers.len()];
    for _ in 0..ROUNDS {
        let losses = round(layers, rules, min_area_mm2);
        let moved = losses.iter().any(|l| l.merged.parts > 0);
        for (t, l) in total.iter_mut().zip(losses) {
            for (a, b) in [(&mut t.thin, l.thin), (&mut t.small, l.small), (&mut t.merged, l.merged)] {
                a.parts += b.parts;
                a.area_mm2 += b.area_mm2;
            }
        }
        if !moved {
            break;
        }
    }
    total
}

/// One round of [`eliminate`].
fn round(layers: &mut [Layer], rules: &[Rule], min_area_mm2: f64) -> Vec<Losses> {
    let split: Vec<Split> = layers
        .par_iter()
        .zip(rules)
        .enumerate()
        .map(|(i, (l, r))| if i == 0 { (l.area.clone(), Vec::new()) } else { split(&l.area, r, min_area_mm2) })
        .collect();
    let edges: Vec<Option<Edges>> = split
        .par_iter()
        .enumerate()
        .map(|(j, (k, s))| (j > 0 && (rules[j].takes || s.iter().any(|x| x.1))).then(|| Edges::new(k)))
        .collect();
    let slivers: Vec<(usize, &Polygon<f64>, bool)> =
        split.iter().enumerate().flat_map(|(i, (_, s))| s.iter().map(move |(p, small)| (i, p, *small))).collect();
    let homes: Vec<Option<usize>> = slivers
        .par_iter()
        .map(|&(i, s, small)| {
            // A small polygon touching the rest of its own layer (a splinter
            // of the cut of its thin parts) goes back to it.
            let takers = edges.iter().enumerate().filter(|&(j, _)| if j == i { small } else { rules[j].takes });
            neighbour(s, takers.filter_map(|(j, e)| e.as_ref().map(|e| (j, e))))
        })
        .collect();
    let mut losses = vec![Losses::default(); layers.len()];
    let mut given: Vec<Vec<Polygon<f64>>> = vec![Vec::new(); layers.len()];
    for (&(i, s, small), home) in slivers.iter().zip(homes) {
        let t = match home {
            Some(j) if j == i => {
                given[j].push(s.clone());
                continue;
            }
            Some(j) => {
                given[j].push(s.clone());
                &mut losses[i].merged
            }
            None if small => &mut losses[i].small,
            None => &mut losses[i].thin,
        };
        t.parts += 1;
        t.area_mm2 += s.unsigned_area();
    }
    let areas: Vec<MultiPolygon<f64>> =
        split.into_par_iter().zip(given).map(|((k, _), g)| if g.is_empty() { k } else { fuse(&k, g) }).collect();
    for (l, a) in layers.iter_mut().zip(areas) {
        l.area = a;
    }
    losses
}

/// `kept` with the slivers `given` to it, closed by [`TOUCH_MM`] so that a
/// sliver whose shared boundary was a few micrometres off (the layers are
/// unions of their own, each rounded on its own grid) is one with it, and
/// without the zero-area splinters such a union leaves.
fn fuse(kept: &MultiPolygon<f64>, given: Vec<Polygon<f64>>) -> MultiPolygon<f64> {
    use geo::algorithm::buffer::{BufferStyle, LineJoin};
    let mitre = |d: f64| BufferStyle::new(d).line_join(LineJoin::Miter(0.05));
    let joined = kept.union(&MultiPolygon(given));
    let closed = joined.buffer_with_style(mitre(TOUCH_MM / 2.0)).buffer_with_style(mitre(-TOUCH_MM / 2.0));
    let closed = closed.simplify(SIMPLIFY_MM);
    MultiPolygon(closed.0.into_iter().filter(|p| p.unsigned_area() >= NOISE_MM2).collect())
}

/// A layer's area without its slivers, and the slivers (`true`: small).
type Split = (MultiPolygon<f64>, Vec<(Polygon<f64>, bool)>);

/// A layer's area without its slivers, and the slivers: its thin parts
/// (each with the splinters the cut left at its ends), then its polygons
/// smaller than `min_area_mm2` (marked `true`).
fn split(area: &MultiPolygon<f64>, r: &Rule, min_area_mm2: f64) -> Split {
    use geo::{Contains, InteriorPoint};
    let thin = r.min_width_mm.map_or(MultiPolygon(Vec::new()), |[w, c]| thin_parts(area, w + c));
    let rest = if thin.0.is_empty() { area.clone() } else { area.difference(&thin) };
    let (keep, small): (Vec<Polygon<f64>>, Vec<Polygon<f64>>) =
        rest.0.into_iter().filter(|p| p.unsigned_area() >= NOISE_MM2).partition(|p| p.unsigned_area() >= min_area_mm2);
    if thin.0.is_empty() {
        return (MultiPolygon(keep), small.into_iter().map(|p| (p, true)).collect());
    }
    let inside: Vec<_> = thin.0.iter().filter_map(|p| p.interior_point()).collect();
    let slivers = thin.union(&MultiPolygon(small));
    let slivers = slivers.0.into_iter().map(|p| {
        let of_thin = inside.iter().any(|q| p.contains(q));
        (p, !of_thin)
    });
    (MultiPolygon(keep), slivers.collect())
}

/// The boundary segments of a layer, bucketed on a square grid of
/// [`Edges::CELL_MM`] for the question "is this point within
/// [`TOUCH_MM`] of the layer's boundary?".
struct Edges {
    cells: HashMap<(i64, i64), Vec<[Coord<f64>; 2]>>,
}

impl Edges {
    const CELL_MM: f64 = 0.5;

    fn key(c: Coord<f64>) -> (i64, i64) {
        ((c.x / Self::CELL_MM).floor() as i64, (c.y / Self::CELL_MM).floor() as i64)
    }

    fn new(area: &MultiPolygon<f64>) -> Edges {
        let mut cells: HashMap<(i64, i64), Vec<[Coord<f64>; 2]>> = HashMap::new();
        for ring in area.0.iter().flat_map(|p| std::iter::once(p.exterior()).chain(p.interiors())) {
            for l in ring.lines() {
                let lo =
                    Self::key(Coord { x: l.start.x.min(l.end.x) - TOUCH_MM, y: l.start.y.min(l.end.y) - TOUCH_MM });
                let hi =
                    Self::key(Coord { x: l.start.x.max(l.end.x) + TOUCH_MM, y: l.start.y.max(l.end.y) + TOUCH_MM });
                for x in lo.0..=hi.0 {
                    for y in lo.1..=hi.1 {
                        cells.entry((x, y)).or_default().push([l.start, l.end]);
                    }
                }
            }
        }
        Edges { cells }
    }

    fn near(&self, c: Coord<f64>) -> bool {
        self.cells.get(&Self::key(c)).is_some_and(|segs| {
            segs.iter().any(|s| {
                point_segment_distance2([c.x, c.y], &[[s[0].x, s[0].y], [s[1].x, s[1].y]]) <= TOUCH_MM * TOUCH_MM
            })
        })
    }

    /// The length of `sliver`'s boundary within [`TOUCH_MM`] of these
    /// edges, measured at points [`STEP_MM`] apart.
    fn shared(&self, sliver: &Polygon<f64>) -> f64 {
        const STEP_MM: f64 = 0.05;
        let mut len = 0.0;
        for ring in std::iter::once(sliver.exterior()).chain(sliver.interiors()) {
            for l in ring.lines() {
                let d = l.delta();
                let n = ((d.x.hypot(d.y) / STEP_MM).ceil() as usize).max(1);
                let step = d.x.hypot(d.y) / n as f64;
                len += (0..n)
                    .filter(|&k| {
                        let t = (k as f64 + 0.5) / n as f64;
                        self.near(Coord { x: l.start.x + t * d.x, y: l.start.y + t * d.y })
                    })
                    .count() as f64
                    * step;
            }
        }
        len
    }
}

/// The neighbour (by index) sharing the longest boundary with `sliver`, at
/// least [`MIN_SHARED_MM`] or a quarter of its perimeter (a splinter);
/// ties go to the lower index.
fn neighbour<'a>(sliver: &Polygon<f64>, candidates: impl Iterator<Item = (usize, &'a Edges)>) -> Option<usize> {
    use geo::{Euclidean, Length};
    let perimeter: f64 =
        std::iter::once(sliver.exterior()).chain(sliver.interiors()).map(|r| Euclidean.length(r)).sum();
    let min = MIN_SHARED_MM.min(perimeter / 4.0);
    let mut best: Option<(f64, usize)> = None;
    for (j, edges) in candidates {
        let shared = edges.shared(sliver);
        if shared >= min && best.is_none_or(|(s, _)| shared > s) {
            best = Some((shared, j));
        }
    }
    best.map(|(_, j)| j)
}

#[cfg(test)]
mod tests {
    use super::*;
    use geo_types::LineString;

    fn rect(x0: f64, y0: f64, x1: f64, y1: f64) -> Polygon<f64> {
        Polygon::new(LineString::from(vec![(x0, y0), (x1, y0), (x1, y1), (x0, y1), (x0, y0)]), vec![])
    }

    fn layer(name: &str, polys: Vec<Polygon<f64>>) -> Layer {
        Layer { name: name.into(), code: name[..1].to_uppercase(), area: MultiPolygon(polys) }
    }

    const AREA: Rule = Rule { min_width_mm: Some([0.8, 0.4]), takes: true };

    /// A road (0..20 × 0..2) with a path beside it whose last 5 mm are only
    /// 0.5 mm wide, a garden strip of 0.6 mm between the road and a house,
    /// and a lone 0.5 mm strip far from everything.
    fn town() -> Vec<Layer> {
        vec![
            layer("base", vec![rect(-10.0, -10.0, 40.0, 40.0)]),
            layer("roads", vec![rect(0.0, 0.0, 20.0, 2.0)]),
            layer("paths", vec![rect(-10.0, 2.0, 0.0, 4.0), rect(0.0, 2.0, 5.0, 2.5)]),
            layer("garden", vec![rect(10.0, 2.0, 14.0, 2.6), rect(30.0, 30.0, 35.0, 30.5)]),
            layer("buildings", vec![rect(10.0, 2.6, 14.0, 8.0)]),
        ]
    }

    #[test]
    fn slivers_go_to_the_neighbour_with_the_longest_shared_boundary() {
        let mut layers = town();
        let building = Rule { min_width_mm: Some([0.8, 0.4]), takes: false };
        let rules = [AREA, AREA, AREA, AREA, building];
        let losses = eliminate(&mut layers, &rules, 1.0);
        // The path's thin end (5 × 0.5 mm) is road now; the path keeps the rest.
        let stub = losses[2].merged.area_mm2;
        assert!((stub - 2.5).abs() < 0.3, "{:?}", losses[2]);
        assert_eq!(losses[2].thin.parts + losses[2].small.parts, 0, "{:?}", losses[2]);
        assert!((layers[2].area.unsigned_area() - 22.5 + stub).abs() < 1e-6);
        // The garden strip shares 4 mm with the road and 4 mm with the house,
        // which takes none: it goes to the road. The lone strip is removed.
        assert_eq!(losses[3].merged.parts, 1);
        assert_eq!(losses[3].thin.parts, 1);
        assert!((losses[3].thin.area_mm2 - 2.5).abs() < 0.01);
        assert!(layers[3].area.0.is_empty());
        let road = 40.0 + stub + 2.4;
        assert!((layers[1].area.unsigned_area() - road).abs() < 0.01, "{}", layers[1].area.unsigned_area());
        assert_eq!(layers[1].area.0.len(), 1, "one road polygon with what it took");
        // The house keeps its shape.
        assert!((layers[4].area.unsigned_area() - 21.6).abs() < 1e-9);
        assert_eq!(losses[0], Losses::default());
    }

    /// A path strip (0.6 mm) beside a road runs 2 mm past the road's end,
    /// into a notch of a forest: the road takes the strip, and the next
    /// round gives the tip it cannot print to the forest, which it fills.
    #[test]
    fn a_tip_left_too_thin_goes_on_in_the_next_round() {
        let forest =
            MultiPolygon(vec![rect(20.0, 2.6, 30.0, 10.0)]).union(&MultiPolygon(vec![rect(22.0, 0.0, 30.0, 2.6)]));
        let mut layers = vec![
            layer("base", vec![rect(-10.0, -10.0, 40.0, 40.0)]),
            layer("forest", forest.0),
            layer("roads", vec![rect(0.0, 0.0, 20.0, 2.0)]),
            layer("paths", vec![rect(5.0, 2.0, 22.0, 2.6)]),
        ];
        let losses = eliminate(&mut layers, &[AREA; 4], 1.0);
        assert!(layers[3].area.0.is_empty());
        assert_eq!(losses[3].merged.parts, 1, "{:?}", losses[3]);
        assert_eq!(losses[2].merged.parts, 1, "the road gave on the tip: {:?}", losses[2]);
        assert!((layers[2].area.unsigned_area() - 49.0).abs() < 0.2, "{}", layers[2].area.unsigned_area());
        assert!(
            (layers[1].area.unsigned_area() - (74.0 + 20.8 + 1.2)).abs() < 0.2,
            "{}",
            layers[1].area.unsigned_area()
        );
        for l in &layers[1..3] {
            assert!(thin_parts(&l.area, 1.2).0.is_empty(), "{} keeps a thin part", l.name);
        }
    }

    #[test]
    fn small_polygons_are_slivers_too() {
        let mut layers = vec![
            layer("base", vec![rect(0.0, 0.0, 50.0, 50.0)]),
            layer("forest", vec![rect(0.0, 0.0, 20.0, 20.0)]),
            layer("waterways", vec![rect(20.0, 5.0, 20.8, 6.0), rect(40.0, 40.0, 40.5, 40.5)]),
        ];
        let rules = [AREA, AREA, Rule { min_width_mm: None, takes: true }];
        let losses = eliminate(&mut layers, &rules, 1.0);
        assert_eq!(losses[2].small.parts, 1, "{:?}", losses[2]);
        assert_eq!(losses[2].merged.parts, 1);
        assert_eq!(losses[2].thin.parts, 0);
        assert!(layers[2].area.0.is_empty());
        assert!((layers[1].area.unsigned_area() - 400.8).abs() < 1e-6);
    }
}
