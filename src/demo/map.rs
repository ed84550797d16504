//! The demo's map: every OSM feature, laid out in local metres on the
//! terrain of [`super::terrain`] (river on the valley's axis, lake in its
//! basin, village on the valley floor, forest on the walls).

use std::f64::consts::TAU;

use landscaper_geom::{point_in_ring, point_segment_distance};

use super::osm::{OsmBuilder, Role};
use super::terrain::{axis, cos, dist_polyline, hash, lake_point, sin, stream_line};

/// Width of the region in local metres (west to east): `REGION_BBOX`'s
/// 0.0326° of longitude.
const WIDTH: f64 = 2498.0;

/// The y of the secondary road through the valley.
fn road_y(x: f64) -> f64 {
    axis(x) + 90.0
}

/// The y of the village's main street.
fn street_y(x: f64) -> f64 {
    axis(x) + 220.0
}

/// Points `(x, f(x))` from `x0` to `x1` (both included) every `step` metres.
fn along(x0: f64, x1: f64, step: f64, f: impl Fn(f64) -> f64) -> Vec<[f64; 2]> {
    let n = ((x1 - x0) / step).abs().floor() as usize;
    let dir = if x1 >= x0 { step.abs() } else { -step.abs() };
    let mut pts: Vec<[f64; 2]> = (0..=n).map(|k| x0 + k as f64 * dir).map(|x| [x, f(x)]).collect();
    if pts.last().map(|p| p[0]) != Some(x1) {
        pts.push([x1, f(x1)]);
    }
    pts
}

/// A ring of `n` points around an ellipse with a slight wobble.
fn ellipse(cx: f64, cy: f64, a: f64, b: f64, n: usize, wobble: f64) -> Vec<[f64; 2]> {
    (0..n)
        .map(|k| {
            let t = TAU * k as f64 / n as f64;
            let r = 1.0 + wobble * sin(3.0 * t + 0.7);
            [cx + a * r * cos(t), cy + b * r * sin(t)]
        })
        .collect()
}

/// Distance from `p` to the ring's outline.
fn dist_ring(p: [f64; 2], ring: &[[f64; 2]]) -> f64 {
    (0..ring.len())
        .map(|i| point_segment_distance(p, &[ring[i], ring[(i + 1) % ring.len()]]))
        .fold(f64::INFINITY, f64::min)
}

/// A ring from a southern and a northern edge, both running west to east.
fn band(south: Vec<[f64; 2]>, mut north: Vec<[f64; 2]>) -> Vec<[f64; 2]> {
    north.reverse();
    let mut ring = south;
    ring.extend(north);
    ring
}

/// Lines that houses keep clear of: centre line and half the printed width
/// (never below half the 5 m that the 0.5 mm minimum width makes at 1:10000).
struct Clear {
    line: Vec<[f64; 2]>,
    half_width: f64,
}

/// Adds the whole map to `b`.
pub(crate) fn build(b: &mut OsmBuilder) {
    water(b);
    let lines = transport(b);
    woods(b);
    let park = meadows(b);
    village(b, lines, &park);
}

/// Lines run from 50 m west of the region to 52 m east of it, with
/// vertices every 50 m so that junctions fall on shared nodes.
const WEST: f64 = -50.0;
/// See [`WEST`].
const EAST: f64 = WIDTH + 52.0;

/// Water: the river down the valley (flowing west), the lake and its outflow.
fn water(b: &mut OsmBuilder) {
    let (w, e) = (WEST, EAST);
    let river: Vec<[f64; 2]> = along(e, w, 50.0, axis);
    b.way(&river, &[("waterway", "river"), ("name", "Demo River")]);
    let lake: Vec<[f64; 2]> = (0..36).map(|k| lake_point(TAU * k as f64 / 36.0, 1.0)).collect();
    b.closed_way(&lake, &[("natural", "water"), ("water", "lake"), ("name", "Demo Lake")]);
    let stream = stream_line();
    b.way(&stream, &[("waterway", "stream")]);
}

/// The lines houses keep clear of, as [`transport`] drew them.
struct Lines {
    road: Vec<[f64; 2]>,
    street: Vec<[f64; 2]>,
    cross: Vec<Vec<[f64; 2]>>,
    track: Vec<[f64; 2]>,
    path: Vec<[f64; 2]>,
}

/// A point `dy` north of the river's axis at `x`.
fn at(x: f64, dy: f64) -> [f64; 2] {
    [x, axis(x) + dy]
}

/// Transport: the valley road, the village streets, a railway on the
/// other bank, a forest track and a footpath up to the lake.
fn transport(b: &mut OsmBuilder) -> Lines {
    let (w, e) = (WEST, EAST);
    let road = along(w, e, 50.0, road_y);
    b.way(&road, &[("highway", "secondary"), ("name", "Valley Road"), ("ref", "D1")]);
    let street = along(950.0, 1500.0, 50.0, street_y);
    b.way(&street, &[("highway", "residential"), ("name", "Main Street")]);
    let cross: Vec<Vec<[f64; 2]>> = [1000.0, 1200.0, 1400.0]
        .iter()
        .map(|&x| vec![[x, road_y(x)], [x + 2.0, 0.5 * (road_y(x) + street_y(x))], [x, street_y(x)]])
        .collect();
    for (c, name) in cross.iter().zip(["Mill Lane", "Church Lane", "School Lane"]) {
        b.way(c, &[("highway", "residential"), ("name", name)]);
    }
    // The railway runs through a 200 m tunnel at the valley's west end
    // (left out of the model: nothing of it shows).
    let rail_tags = [("railway", "narrow_gauge"), ("gauge", "1000"), ("name", "Valley Railway")];
    let rail = |x0: f64, x1: f64| along(x0, x1, 50.0, |x| axis(x) - 70.0);
    b.way(&rail(w, 300.0), &rail_tags);
    let tunnel = [rail_tags[0], rail_tags[1], rail_tags[2], ("tunnel", "yes"), ("layer", "-1")];
    b.way(&rail(300.0, 500.0), &tunnel);
    b.way(&rail(500.0, e), &rail_tags);
    let track = vec![
        [1700.0, road_y(1700.0)],
        at(1760.0, 220.0),
        at(1550.0, 335.0),
        at(1680.0, 420.0),
        at(1350.0, 495.0),
        at(1180.0, 520.0),
    ];
    b.way(&track, &[("highway", "track"), ("tracktype", "grade3")]);
    // The footpath crosses the river on a footbridge (its deck shows over
    // the water) and climbs to the lake.
    let path = vec![
        [1150.0, road_y(1150.0)],
        at(1148.0, 20.0),
        at(1146.0, -20.0),
        at(1140.0, -110.0),
        at(1060.0, -250.0),
        at(1120.0, -330.0),
        at(960.0, -420.0),
        lake_point(0.35, 1.15),
    ];
    let hiking = [("highway", "path"), ("sac_scale", "hiking")];
    b.way(&path[..2], &hiking);
    b.way(&path[1..3], &[("highway", "footway"), ("bridge", "yes"), ("layer", "1")]);
    b.way(&path[2..], &hiking);
    Lines { road, street, cross, track, path }
}

/// Forest on the northern wall: a multipolygon whose outer ring is two
/// ways, with a clearing (itself a meadow) as its inner ring; woods on the
/// southern wall, running off the region's south-east.
fn woods(b: &mut OsmBuilder) {
    let lower = along(-60.0, 1900.0, 40.0, |x| axis(x) + 330.0 + 15.0 * sin(x / 170.0));
    let upper = along(1900.0, -60.0, 40.0, |x| axis(x) + 720.0 + 20.0 * sin(x / 210.0 + 1.0));
    let mut upper_way = vec![*lower.last().unwrap()];
    upper_way.extend(&upper);
    upper_way.push(lower[0]);
    let w1 = b.way(&lower, &[]);
    let w2 = b.way(&upper_way, &[]);
    let clearing = ellipse(1100.0, axis(1100.0) + 520.0, 130.0, 80.0, 20, 0.06);
    let w3 = b.closed_way(&clearing, &[("landuse", "meadow")]);
    b.multipolygon(
        vec![(w1, Role::Outer), (w2, Role::Outer), (w3, Role::Inner)],
        &[("landuse", "forest"), ("leaf_type", "needleleaved"), ("name", "North Wood")],
    );
    let e = EAST;
    let mut wood = along(1300.0, e, 50.0, |x| axis(x) - 260.0 - 20.0 * sin(x / 150.0));
    wood.extend([[e, -40.0], [1420.0, -40.0]]);
    b.closed_way(&wood, &[("natural", "wood")]);
}

/// Meadows: on the floor south of the railway, north-east of the village
/// and around the lake; a park in the village (returned).
fn meadows(b: &mut OsmBuilder) -> Vec<[f64; 2]> {
    let e = EAST;
    let floor_meadow =
        band(along(200.0, 1400.0, 50.0, |x| axis(x) - 180.0), along(200.0, 1400.0, 50.0, |x| axis(x) - 85.0));
    b.closed_way(&floor_meadow, &[("landuse", "meadow")]);
    let east_meadow = band(along(1600.0, e, 50.0, |x| axis(x) + 105.0), along(1600.0, e, 50.0, |x| axis(x) + 300.0));
    b.closed_way(&east_meadow, &[("landuse", "meadow"), ("meadow", "agricultural")]);
    let alp: Vec<[f64; 2]> = (0..24).map(|k| lake_point(TAU * k as f64 / 24.0, 2.5)).collect();
    b.closed_way(&alp, &[("landuse", "meadow"), ("meadow", "pasture")]);
    let park = vec![at(1270.0, 140.0), at(1330.0, 140.0), at(1330.0, 190.0), at(1270.0, 190.0)];
    b.closed_way(&park, &[("leisure", "park"), ("name", "Village Green")]);
    park
}

/// The village: its residential area and its houses, clear of `lines` and
/// the `park`.
fn village(b: &mut OsmBuilder, lines: Lines, park: &[[f64; 2]]) {
    let village =
        band(along(930.0, 1560.0, 50.0, |x| axis(x) + 100.0), along(930.0, 1560.0, 50.0, |x| axis(x) + 290.0));
    b.closed_way(&village, &[("landuse", "residential"), ("name", "Demo Village")]);
    let mut clear = vec![
        Clear { line: lines.road, half_width: 5.0 },
        Clear { line: lines.street, half_width: 3.0 },
        Clear { line: lines.track, half_width: 2.5 },
        Clear { line: lines.path, half_width: 2.5 },
    ];
    clear.extend(lines.cross.into_iter().map(|line| Clear { line, half_width: 3.0 }));
    let buildings = houses(&village, park, &clear);
    for (k, h) in buildings.iter().enumerate() {
        let levels = ["1", "2", "2", "3"][(k * 7) % 4];
        let kind = if k % 6 == 5 { "yes" } else { "house" };
        b.closed_way(h, &[("building", kind), ("building:levels", levels)]);
    }
}

/// Places houses along the village's streets: rectangles and L shapes,
/// turned to their street, none overlapping another house, a street, the
/// park or the village's edge.
fn houses(village: &[[f64; 2]], park: &[[f64; 2]], clear: &[Clear]) -> Vec<Vec<[f64; 2]>> {
    // (x range, centre line offset from the axis or cross street x, turned across)
    let rows: [(f64, f64, f64, bool); 3] =
        [(950.0, 1545.0, 220.0 - 19.0, false), (950.0, 1545.0, 220.0 + 19.0, false), (950.0, 1545.0, 122.0, false)];
    let mut placed: Vec<([f64; 2], f64, Vec<[f64; 2]>)> = Vec::new();
    let mut seed = 0u64;
    let mut candidates: Vec<([f64; 2], bool)> = Vec::new();
    for (x0, x1, dy, across) in rows {
        for p in along(x0, x1, 27.0, |x| axis(x) + dy) {
            candidates.push((p, across));
        }
    }
    for cx in [1000.0, 1200.0, 1400.0] {
        for side in [-19.0, 19.0] {
            for dy in [150.0, 176.0] {
                candidates.push(([cx + side, axis(cx) + dy], true));
            }
        }
    }
    for (p, across) in candidates {
        seed += 1;
        let r = |k: i64| 0.5 * (hash(seed as i64, k, 99) + 1.0);
        let c = [p[0] + 8.0 * (r(0) - 0.5), p[1] + 3.0 * (r(1) - 0.5)];
        let (w, h) = (12.0 + 5.0 * r(2), 10.0 + 3.0 * r(3));
        let l_shape = r(4) < 0.3;
        let (w, h) = if l_shape { (w + 2.0, h + 2.0) } else { (w, h) };
        // Turned to the street (the valley's direction), give or take 6°.
        let slope = (axis(c[0] + 1.0) - axis(c[0] - 1.0)) / 2.0;
        let n = (1.0 + slope * slope).sqrt();
        let (mut ux, mut uy) = (1.0 / n, slope / n);
        if across {
            (ux, uy) = (-uy, ux);
        }
        let j = (r(5) - 0.5) * 0.2;
        let (cj, sj) = (cos(j), sin(j));
        let (ux, uy) = (ux * cj - uy * sj, ux * sj + uy * cj);
        let radius = 0.5 * (w * w + h * h).sqrt();
        let ok_house = placed.iter().all(|(q, rq, _)| {
            let (dx, dy) = (q[0] - c[0], q[1] - c[1]);
            (dx * dx + dy * dy).sqrt() >= radius + rq + 1.5
        });
        let ok_clear = clear.iter().all(|l| dist_polyline(c, &l.line) >= l.half_width + radius + 2.0);
        let ok_village = point_in_ring(c, village) && dist_ring(c, village) >= radius + 2.0;
        let ok_park = !point_in_ring(c, park) && dist_ring(c, park) >= radius + 2.0;
        if !(ok_house && ok_clear && ok_village && ok_park) {
            continue;
        }
        let (hw, hh) = (w / 2.0, h / 2.0);
        let local: Vec<[f64; 2]> = if l_shape {
            let (nw, nh) = (w * 0.4, h * 0.45);
            let m = if r(6) < 0.5 { 1.0 } else { -1.0 };
            let pts = [[-hw, -hh], [hw, -hh], [hw, hh - nh], [hw - nw, hh - nh], [hw - nw, hh], [-hw, hh]];
            // Mirroring reverses the ring; keep it counter-clockwise.
            let mut v: Vec<[f64; 2]> = pts.iter().map(|&[a, b]| [m * a, b]).collect();
            if m < 0.0 {
                v.reverse();
            }
            v
        } else {
            vec![[-hw, -hh], [hw, -hh], [hw, hh], [-hw, hh]]
        };
        let ring = local.iter().map(|&[a, b]| [c[0] + a * ux - b * uy, c[1] + a * uy + b * ux]).collect();
        placed.push((c, radius, ring));
    }
    placed.into_iter().map(|(_, _, ring)| ring).collect()
}
