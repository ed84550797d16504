//! The design stage end to end on a synthetic terrain: every piece printable,
//! fit-offset gaps measured on the footprints, outer dimensions, volumes,
//! determinism.

mod common;

use common::world::{params, world};
use geo::{Area, BooleanOps, BoundingRect};
use geo_types::MultiPolygon;
use landscaper_design::{check, design, DesignError, DesignParams, Designed};
use landscaper_geom::{Seg, SegGrid};
use landscaper_model::NoProgress;

fn segs(m: &MultiPolygon<f64>) -> Vec<Seg> {
    let mut out = Vec::new();
    for p in &m.0 {
        for ls in std::iter::once(p.exterior()).chain(p.interiors()) {
            for l in ls.lines() {
                out.push([[l.start.x, l.start.y], [l.end.x, l.end.y]]);
            }
        }
    }
    out
}

fn dist(grid: &SegGrid, p: [f64; 2]) -> f64 {
    let mut s = Vec::new();
    grid.distance_within(p, 10.0, &mut s).unwrap_or(f64::INFINITY)
}

fn union(ms: &[&MultiPolygon<f64>]) -> MultiPolygon<f64> {
    ms.iter().fold(MultiPolygon(vec![]), |acc, m| acc.union(*m))
}

#[test]
fn every_piece_is_printable_and_fits_its_bed() {
    let (t, tri, seg) = world();
    let p = params(0.4);
    let d = design(&t, &tri, &seg, &p, &NoProgress).unwrap();
    assert_eq!(d.pieces.len(), seg.segmented.pieces.len(), "{:?}", d.summary);
    assert!(d.summary.skipped.is_empty());
    let layers: Vec<&str> = seg.layers.iter().map(|l| l.name.as_str()).collect();
    assert_eq!(layers, ["base", "water", "buildings", "forest"]);
    assert!(d.pieces.iter().filter(|x| x.layer == "base").count() >= 2, "the base is cut");
    assert!(d.pieces.iter().filter(|x| x.layer == "forest").count() >= 2, "the forest is cut");
    for piece in &d.pieces {
        let r = check(&piece.solid);
        if let Err(e) = r.is_printable([1000.0; 3]) {
            panic!("{}: {e}\n{r:?}", piece.code);
        }
        assert!((r.volume_mm3 - piece.volume_mm3).abs() < 1e-9);
    }
    let o = p.fit_offset_mm;
    use landscaper_design::Surface;
    let tin = landscaper_design::TinSurface::new(&tri.mesh);
    let region = SegGrid::new(segs(&MultiPolygon(vec![t.region.clone()])));
    for (li, layer) in seg.layers.iter().enumerate().skip(1) {
        let fps: Vec<&MultiPolygon<f64>> =
            d.pieces.iter().filter(|x| x.layer == layer.name).map(|x| &x.footprint).collect();
        // Inside the outline: never a negative gap.
        for fp in &fps {
            let outside = fp.difference(&layer.area).unsigned_area();
            assert!(outside < 1e-6, "{}: {outside} mm² outside the outline", layer.name);
        }
        // Every piece edge is half the offset inside the outline, measured
        // along its inward normal (away from corners and from cuts, where
        // the ray runs along the gap between pieces).
        let own: Vec<_> = seg.segmented.pieces.iter().filter(|x| x.layer == li).collect();
        let bed = SegGrid::new(segs(&layer.area));
        let cuts: Vec<Seg> = own
            .iter()
            .flat_map(|x| segs(&x.area))
            .filter(|[a, b]| dist(&bed, [(a[0] + b[0]) / 2.0, (a[1] + b[1]) / 2.0]) > 1e-6)
            .collect();
        let cut_grid = SegGrid::new(cuts.clone());
        let all: Vec<Seg> = fps.iter().flat_map(|f| segs(f)).collect();
        let corners: Vec<[f64; 2]> = segs(&layer.area).iter().map(|s| s[0]).collect();
        let others: Vec<Seg> =
            seg.layers.iter().skip(1).filter(|l| l.name != layer.name).flat_map(|l| segs(&l.area)).collect();
        let others = SegGrid::new(others);
        let style = p.styles.iter().find(|s| s.name == layer.name).unwrap();
        let (mut walls, mut edges) = (0, 0);
        for (q, n) in normal_samples(&layer.area, 0.25) {
            if (!cuts.is_empty() && dist(&cut_grid, q) < o)
                || corners.iter().any(|c| (c[0] - q[0]).hypot(c[1] - q[1]) < o)
            {
                continue;
            }
            let g = ray(q, n, &all);
            assert!(g >= o / 2.0 - 1e-3 && g <= o / 2.0 + 0.02, "{}: edge {g} mm inside at {q:?}", layer.name);
            edges += 1;
            // The bed wall is half the offset outside the outline: just
            // inside it the base is at the bed's floor, just outside at the
            // terrain (away from other layers and the region's edge).
            let at = |r: f64| [q[0] - n[0] * r, q[1] - n[1] * r];
            let (inner, outer) = (at(o / 2.0 - 1e-3), at(o / 2.0 + 0.02));
            // (Near a corner the base's corners pointing into the bed are
            // rounded to half the minimum wall.)
            if dist(&others, q) < 2.0 * o
                || dist(&region, q) < 2.0 * o
                || corners.iter().any(|c| (c[0] - q[0]).hypot(c[1] - q[1]) < o + p.min_bed_wall_mm)
            {
                continue;
            }
            let (Some(zi), Some(zo)) = (base_top(&d, inner), base_top(&d, outer)) else { continue };
            let h = |p: [f64; 2]| tin.height(p[0], p[1]);
            assert!((zi - (h(inner) - style.indent_mm)).abs() < 1e-4, "{}: bed floor {zi} at {inner:?}", layer.name);
            assert!((zo - h(outer)).abs() < 1e-4, "{}: terrain {zo} vs {} at {outer:?}", layer.name, h(outer));
            walls += 1;
        }
        assert!(edges > 20 && walls > 20, "{}: {edges} edges, {walls} walls measured", layer.name);
        let areas: Vec<(&str, &MultiPolygon<f64>)> = own.iter().map(|x| (x.code.as_str(), &x.area)).collect();
        assert_cut_gaps(&areas, &fps, &layer.area, o);
    }
}

/// The height of the highest upward face of a base piece over `q`.
fn base_top(d: &Designed, q: [f64; 2]) -> Option<f64> {
    let mut best: Option<f64> = None;
    for piece in d.pieces.iter().filter(|x| x.layer == "base") {
        for t in &piece.solid.triangles {
            let v = t.map(|i| piece.solid.vertices[i as usize]);
            let area2 = (v[1][0] - v[0][0]) * (v[2][1] - v[0][1]) - (v[2][0] - v[0][0]) * (v[1][1] - v[0][1]);
            if area2 <= 1e-12 {
                continue;
            }
            let w = |a: [f64; 3], b: [f64; 3]| ((b[0] - a[0]) * (q[1] - a[1]) - (q[0] - a[0]) * (b[1] - a[1])) / area2;
            let (l0, l1, l2) = (w(v[1], v[2]), w(v[2], v[0]), w(v[0], v[1]));
            if l0 >= 0.0 && l1 >= 0.0 && l2 >= 0.0 {
                let z = l0 * v[0][2] + l1 * v[1][2] + l2 * v[2][2];
                best = Some(best.map_or(z, |b: f64| b.max(z)));
            }
        }
    }
    best
}

/// Neighbouring pieces (`areas`: code and segment-stage area; `fps`: their
/// footprints) do not overlap, and across every cut (a piece edge away from
/// `outline`) the gap measured along the normal is the offset `o`.
fn assert_cut_gaps(
    areas: &[(&str, &MultiPolygon<f64>)],
    fps: &[&MultiPolygon<f64>],
    outline: &MultiPolygon<f64>,
    o: f64,
) {
    let edge = SegGrid::new(segs(outline));
    let mut cut_samples = 0;
    for (i, (code, area)) in areas.iter().enumerate() {
        for (j, (other, _)) in areas.iter().enumerate().skip(i + 1) {
            assert!(fps[i].intersection(fps[j]).unsigned_area() < 1e-9, "{code} and {other} overlap");
        }
        let mine = segs(fps[i]);
        let others: Vec<Seg> = (0..areas.len()).filter(|&j| j != i).flat_map(|j| segs(fps[j])).collect();
        let corners: Vec<[f64; 2]> = segs(area).iter().map(|s| s[0]).collect();
        for (q, n) in normal_samples(area, 0.25) {
            // Cut edges only, away from the outline and from corners (where
            // the normal may run along another cut's gap).
            let near_corner = corners.iter().any(|c| (c[0] - q[0]).hypot(c[1] - q[1]) < o);
            if dist(&edge, q) < o || others.is_empty() || near_corner {
                continue;
            }
            let g = ray(q, n, &mine) + ray(q, [-n[0], -n[1]], &others);
            assert!(g >= o - 1e-3 && g <= o + 1e-3, "{code}: cut gap {g} mm at {q:?}");
            cut_samples += 1;
        }
    }
    assert!(areas.len() < 2 || cut_samples > 0, "no cut was measured");
}

/// Points strictly inside the boundary edges of `m`, about `step` apart, with
/// the unit normal pointing into `m`.
fn normal_samples(m: &MultiPolygon<f64>, step: f64) -> Vec<([f64; 2], [f64; 2])> {
    let mut out = Vec::new();
    for p in &m.0 {
        for (k, ls) in std::iter::once(p.exterior()).chain(p.interiors()).enumerate() {
            let area2: f64 = ls.lines().map(|l| l.start.x * l.end.y - l.end.x * l.start.y).sum();
            // Left of the edge is inside for a CCW outer ring and a CW hole.
            let left = (k == 0) == (area2 > 0.0);
            for l in ls.lines() {
                let (a, b) = ([l.start.x, l.start.y], [l.end.x, l.end.y]);
                let len = (b[0] - a[0]).hypot(b[1] - a[1]);
                if len == 0.0 {
                    continue;
                }
                let mut n = [-(b[1] - a[1]) / len, (b[0] - a[0]) / len];
                if !left {
                    n = [-n[0], -n[1]];
                }
                let c = (len / step).ceil() as usize;
                for i in 0..c {
                    let t = (i as f64 + 0.5) / c as f64;
                    out.push(([a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])], n));
                }
            }
        }
    }
    out
}

/// The distance from `q` along `n` to the first of `segs` (infinite if none).
fn ray(q: [f64; 2], n: [f64; 2], segs: &[Seg]) -> f64 {
    let mut best = f64::INFINITY;
    for [a, b] in segs {
        let e = [b[0] - a[0], b[1] - a[1]];
        let den = n[0] * e[1] - n[1] * e[0];
        if den.abs() < 1e-15 {
            continue;
        }
        let w = [a[0] - q[0], a[1] - q[1]];
        let s = (w[0] * e[1] - w[1] * e[0]) / den;
        let u = (w[0] * n[1] - w[1] * n[0]) / den;
        if s > 1e-9 && (-1e-12..=1.0 + 1e-12).contains(&u) {
            best = best.min(s);
        }
    }
    best
}

#[test]
fn base_keeps_the_region_outline_and_is_cut_with_the_offset() {
    let (t, tri, seg) = world();
    let d = design(&t, &tri, &seg, &params(0.4), &NoProgress).unwrap();
    let base: Vec<_> = d.pieces.iter().filter(|x| x.layer == "base").collect();
    let (mut lo, mut hi) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
    for b in &base {
        let r = check(&b.solid);
        for k in 0..3 {
            lo[k] = lo[k].min(r.bbox[0][k]);
            hi[k] = hi[k].max(r.bbox[1][k]);
        }
    }
    let rb = t.region.bounding_rect().unwrap();
    for (got, want) in [(lo[0], rb.min().x), (lo[1], rb.min().y), (hi[0], rb.max().x), (hi[1], rb.max().y)] {
        assert!((got - want).abs() < 1e-3, "outer dimension {got} vs {want}");
    }
    assert_eq!(lo[2], 0.0);
    // The base pieces do not overlap, and their cut gaps are the offset.
    let areas: Vec<(&str, &MultiPolygon<f64>)> =
        seg.segmented.pieces.iter().filter(|x| x.layer == 0).map(|x| (x.code.as_str(), &x.area)).collect();
    let fps: Vec<&MultiPolygon<f64>> = base.iter().map(|b| &b.footprint).collect();
    assert_cut_gaps(&areas, &fps, &MultiPolygon(vec![t.region.clone()]), 0.4);
    let all: Vec<&MultiPolygon<f64>> = base.iter().map(|b| &b.footprint).collect();
    let lost = t.region.unsigned_area() - union(&all).unsigned_area();
    // The cuts of a 100 mm square on a ≤ 50 mm grid: at least one 100 mm line,
    // each losing a band of the offset's width.
    assert!(lost > 0.4 * 100.0 * 0.95 && lost < 0.4 * 400.0, "lost {lost} mm²");
}

#[test]
fn offset_change_moves_layer_footprints_by_the_expected_area() {
    let (t, tri, seg) = world();
    let (o1, o2) = (0.4, 0.6);
    let d1 = design(&t, &tri, &seg, &params(o1), &NoProgress).unwrap();
    let d2 = design(&t, &tri, &seg, &params(o2), &NoProgress).unwrap();
    for layer in ["water", "buildings"] {
        // Whole layers (one piece each): every edge is an outline and moves by Δo/2.
        let a = d1.pieces.iter().find(|x| x.layer == layer).unwrap();
        let b = d2.pieces.iter().find(|x| x.layer == layer).unwrap();
        let len = |m: &MultiPolygon<f64>| segs(m).iter().map(|[p, q]| (p[0] - q[0]).hypot(p[1] - q[1])).sum::<f64>();
        // The mean perimeter makes it exact for straight edges and sharp corners.
        let perimeter = (len(&a.footprint) + len(&b.footprint)) / 2.0;
        let got = a.footprint.unsigned_area() - b.footprint.unsigned_area();
        let want = perimeter * (o2 - o1) / 2.0;
        assert!((got - want).abs() < 1e-3 * want, "{layer}: area change {got} vs {want}");
    }
}

#[test]
fn volumes_add_up_without_offset() {
    let (t, tri, seg) = world();
    // Without engraved codes (the next test measures those).
    let p = DesignParams { labels: None, ..params(0.0) };
    let d = design(&t, &tri, &seg, &p, &NoProgress).unwrap();
    // Volume under the TIN over the region: exact per triangle.
    let under: f64 = tri
        .mesh
        .triangles
        .iter()
        .map(|tr| {
            let v = tr.map(|i| tri.mesh.vertices[i as usize]);
            let a = ((v[1][0] - v[0][0]) * (v[2][1] - v[0][1]) - (v[2][0] - v[0][0]) * (v[1][1] - v[0][1])) / 2.0;
            a * (v[0][2] + v[1][2] + v[2][2]) / 3.0
        })
        .sum();
    let mut base = 0.0;
    let mut want_base = under;
    let mut layers = 0.0;
    let mut want_layers = 0.0;
    for piece in &d.pieces {
        if piece.layer == "base" {
            base += piece.volume_mm3;
            continue;
        }
        layers += piece.volume_mm3;
        let s = p.styles.iter().find(|s| s.name == piece.layer).unwrap();
        want_layers += s.thickness_mm * piece.footprint.unsigned_area();
    }
    for (l, s) in seg.layers.iter().skip(1).zip(&p.styles[1..]) {
        assert_eq!(l.name, s.name);
        want_base -= s.indent_mm * l.area.unsigned_area();
    }
    // Both are exact up to rounding (the caps are the TIN restricted to the
    // footprint, the beds are the layer areas), and the solids hold single
    // precision coordinates as the files do: 1e-6 relative.
    assert!((base - want_base).abs() < 1e-6 * want_base, "base {base} vs {want_base}");
    assert!((layers - want_layers).abs() < 1e-6 * want_layers, "layers {layers} vs {want_layers}");
    // Base plus layers = under the terrain plus the protruding parts.
    let protruding: f64 = seg
        .layers
        .iter()
        .skip(1)
        .zip(&p.styles[1..])
        .map(|(l, s)| (s.thickness_mm - s.indent_mm) * l.area.unsigned_area())
        .sum();
    let total = base + layers;
    assert!((total - (under + protruding)).abs() < 1e-6 * total, "{total} vs {}", under + protruding);
}

#[test]
fn deterministic() {
    let (t, tri, seg) = world();
    let enc = |d: &Designed| bincode::serde::encode_to_vec(d, bincode::config::standard()).unwrap();
    let a = design(&t, &tri, &seg, &params(0.4), &NoProgress).unwrap();
    let b = design(&t, &tri, &seg, &params(0.4), &NoProgress).unwrap();
    assert_eq!(enc(&a), enc(&b));
}

#[test]
fn too_deep_beds_and_missing_styles_are_errors() {
    let (t, tri, seg) = world();
    let mut p = params(0.4);
    let w = p.styles.iter_mut().find(|s| s.name == "water").unwrap();
    w.indent_mm = 40.0;
    w.thickness_mm = 41.0;
    match design(&t, &tri, &seg, &p, &NoProgress) {
        Err(DesignError::BedTooDeep { layer, .. }) => assert_eq!(layer, "water"),
        other => panic!("{:?}", other.map(|d| d.summary)),
    }
    let mut p = params(0.4);
    p.styles.retain(|s| s.name != "forest");
    assert!(matches!(design(&t, &tri, &seg, &p, &NoProgress), Err(DesignError::NoStyle(n)) if n == "forest"));
}

/// The solid vertices of all base pieces at `(x, y)`, sorted by z.
fn base_copies(d: &Designed, x: f64, y: f64) -> Vec<f64> {
    let mut z: Vec<f64> = d
        .pieces
        .iter()
        .filter(|p| p.layer == "base")
        .flat_map(|p| p.solid.vertices.iter().filter(|v| (v[0] - x).abs() < 1e-5 && (v[1] - y).abs() < 1e-5))
        .map(|v| v[2])
        .collect();
    z.sort_by(f64::total_cmp);
    z
}

#[test]
fn steps_meet_each_other_and_the_outer_wall() {
    // Without an offset the beds are the layers' areas exactly.
    let (t, tri, seg) = world();
    let d = design(&t, &tri, &seg, &params(0.0), &NoProgress).unwrap();
    let tin = landscaper_design::TinSurface::new(&tri.mesh);
    use landscaper_design::Surface;
    // Water (indent 1), buildings (0.6) and the bare base meet at (45, 20):
    // three top copies, joined by walls that carry the middle one.
    let h = tin.height(45.0, 20.0);
    let z = base_copies(&d, 45.0, 20.0);
    assert_eq!(z.len(), 3, "{z:?}");
    for (got, want) in z.iter().zip([h - 1.0, h - 0.6, h]) {
        // Single precision, as in the files.
        assert!((got - want).abs() < 1e-5, "{z:?} vs terrain {h}");
    }
    // The forest's bed edge meets the region's edge at (100, 55): the bottom,
    // the bed floor and the terrain, all on the outer wall.
    let h = tin.height(100.0, 55.0);
    let z = base_copies(&d, 100.0, 55.0);
    assert_eq!(z.len(), 3, "{z:?}");
    for (got, want) in z.iter().zip([0.0, h - 0.6, h]) {
        // Single precision, as in the files.
        assert!((got - want).abs() < 1e-5, "{z:?} vs terrain {h}");
    }
    // With the offset, the band round both beds is at one of their floors
    // where they meet (no piece stands there); the terrain starts half the
    // offset out.
    let d = design(&t, &tri, &seg, &params(0.4), &NoProgress).unwrap();
    for (x, y, indents) in [
        (45.1, 19.9, &[1.0, 0.6][..]),
        (44.9, 19.9, &[1.0][..]),
        (45.0, 19.75, &[0.0][..]),
        (52.0, 19.9, &[0.6][..]),
        (52.0, 19.75, &[0.0][..]),
    ] {
        let z = base_top(&d, [x, y]).unwrap_or_else(|| panic!("no base at ({x}, {y})"));
        let h = tin.height(x, y);
        assert!(indents.iter().any(|i| (z - (h - i)).abs() < 1e-4), "({x}, {y}): {z}, terrain {h}, {indents:?}");
    }
}

#[test]
fn beds_touching_at_a_corner_are_still_manifold() {
    // Buildings and forest (same indent) touch at (60, 40): without the pinch
    // copies the base would touch itself along a vertical edge there. (With
    // an offset their bands overlap there and it is no pinch.)
    let (t, tri, seg) = common::world::pinched_world();
    let d = design(&t, &tri, &seg, &params(0.0), &NoProgress).unwrap();
    assert!(d.summary.not_manifold.is_empty(), "{:?}", d.summary.not_manifold);
    for piece in &d.pieces {
        let r = check(&piece.solid);
        if let Err(e) = r.is_printable([1000.0; 3]) {
            panic!("{}: {e}\n{r:?}", piece.code);
        }
    }
    // The pinch copy is within 1 µm of the corner, on the terrain.
    let near: Vec<[f64; 3]> = d
        .pieces
        .iter()
        .filter(|p| p.layer == "base")
        .flat_map(|p| p.solid.vertices.iter().copied())
        .filter(|v| (v[0] - 60.0).hypot(v[1] - 40.0) < 1e-3 && v[2] > 0.0)
        .collect();
    assert_eq!(near.len(), 3, "terrain, shifted terrain copy, bed floor: {near:?}");
}

#[test]
fn codes_are_engraved_into_the_bottoms_and_take_their_volume() {
    let (t, tri, seg) = world();
    let plain = design(&t, &tri, &seg, &DesignParams { labels: None, ..params(0.4) }, &NoProgress).unwrap();
    let p = params(0.4);
    let depth = p.labels.as_ref().unwrap().depth_mm;
    let d = design(&t, &tri, &seg, &p, &NoProgress).unwrap();
    assert_eq!(d.pieces.len(), plain.pieces.len());
    let mut engraved = 0;
    for (a, b) in d.pieces.iter().zip(&plain.pieces) {
        assert_eq!(a.code, b.code);
        landscaper_design::check(&a.solid).is_printable([1000.0; 3]).unwrap_or_else(|e| panic!("{}: {e}", a.code));
        let Some(h) = a.label.as_ref().map(|l| l.height_mm) else {
            assert_eq!(a.volume_mm3, b.volume_mm3, "{}: no code, same solid", a.code);
            assert!(d.summary.not_engraved.iter().any(|n| n.code == a.code), "{}: says why", a.code);
            continue;
        };
        engraved += 1;
        // The pocket: its letters' area times the depth (at most 0.6 mm for the base, less for thin layers).
        let taken = b.volume_mm3 - a.volume_mm3;
        assert!(
            taken > 0.0 && taken <= depth * h * landscaper_geom::text_width(&a.code, h, 0.8),
            "{}: {taken}",
            a.code
        );
        // The lowest points are still the bottom (z = 0 for the base): the code is cut in, not added.
        assert_eq!(a.size_mm[2], b.size_mm[2], "{}", a.code);
    }
    let bases = d.pieces.iter().filter(|p| p.layer == "base").count();
    assert!(d.pieces.iter().filter(|p| p.layer == "base").all(|p| p.label.is_some()), "every base piece has its code");
    assert!(engraved > bases, "{engraved} pieces engraved, {bases} of them base pieces");
}

#[test]
fn crumbs_are_left_out_with_their_beds() {
    let (t, tri, seg) = common::world::crumb_world();
    let d = design(&t, &tri, &seg, &params(0.4), &NoProgress).unwrap();
    // The lake and the crumb are pieces of their own (every piece is one
    // body): the crumb is left out whole, and says why.
    let mut water: Vec<_> = seg.segmented.pieces.iter().filter(|p| seg.layers[p.layer].name == "water").collect();
    assert_eq!(water.len(), 2);
    assert!(water.iter().all(|p| p.area.0.len() == 1));
    water.sort_by(|a, b| b.area_mm2.total_cmp(&a.area_mm2));
    let lake = d.pieces.iter().find(|p| p.code == water[0].code).unwrap();
    assert_eq!(lake.footprint.0.len(), 1, "only the lake is printed");
    let why = d.summary.skipped.iter().find(|s| s.code == water[1].code).expect("the crumb piece is listed");
    assert!(why.reason.contains("crumb"), "{}", why.reason);
    let (n, mm2) = d.summary.crumbs_per_layer["water"];
    assert_eq!(n, 0, "a piece left out whole is counted as a piece");
    assert!((mm2 - 1.21).abs() < 1e-6, "{mm2}");
    // As an island of the lake's piece it is dropped from it.
    let (t2, tri2, mut seg2) = common::world::crumb_world();
    let crumb = seg2.segmented.pieces.iter().position(|p| p.code == water[1].code).unwrap();
    let island = seg2.segmented.pieces.remove(crumb).area.0.remove(0);
    seg2.segmented.pieces.iter_mut().find(|p| p.code == water[0].code).unwrap().area.0.push(island);
    let d2 = design(&t2, &tri2, &seg2, &params(0.4), &NoProgress).unwrap();
    let lake2 = d2.pieces.iter().find(|p| p.code == water[0].code).unwrap();
    assert_eq!(lake2.footprint.0.len(), 1, "only the lake is printed");
    let (n, mm2) = d2.summary.crumbs_per_layer["water"];
    assert_eq!(n, 1);
    assert!((mm2 - 1.21).abs() < 1e-6, "{mm2}");
    // No bed under it: the base is the terrain there (and round it).
    use landscaper_design::Surface;
    let tin = landscaper_design::TinSurface::new(&tri.mesh);
    for q in [[70.55, 20.55], [70.05, 20.05], [69.9, 20.55]] {
        let z = base_top(&d, q).unwrap();
        assert!((z - tin.height(q[0], q[1])).abs() < 1e-4, "{q:?}: {z}");
    }
    // The lake keeps its bed.
    let z = base_top(&d, [30.0, 30.0]).unwrap();
    assert!((z - (tin.height(30.0, 30.0) - 1.0)).abs() < 1e-4);
}
