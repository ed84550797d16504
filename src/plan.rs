//! What a model will cost before it is built: pieces, print sessions,
//! filament and time, from ingest's output alone (no triangulation, no cut,
//! no solid), for `check`.
//!
//! The model mirrors the build in outline:
//!
//! * the layers are the classes' areas, each less those of the classes
//!   before it in the priorities (what the mark stage decides);
//! * every layer is cut on the plain grid at the region's corner (the
//!   segment stage's configuration 0) into cells of the segment stage's
//!   size, the parts that fit the bed as they are left whole; every
//!   connected part in a cell is a piece;
//! * a base piece is the region in a cell, as tall as the terrain over it;
//!   a layer piece is its layer's thickness over the terrain, and needs
//!   support and a raft where the terrain under it rises more than a
//!   millimetre;
//! * the pieces of a material go onto plates by their bounding boxes, in
//!   rows (the packer nests real outlines, so it needs no more plates);
//! * filament and time are the pack stage's estimate ([`estimate`]) of
//!   those pieces and plates.
//!
//! On the examples it comes within 30 % of what the build reports (tested).

use geo::{Area, BooleanOps, BoundingRect, Centroid, Contains, Euclidean, Length};
use geo_types::{coord, MultiPolygon, Point, Rect};
use landscaper_design::Measures;
use landscaper_ingest::Ingested;
use landscaper_model::config::Bed;
use landscaper_model::Config;
use landscaper_model::HeightGrid;
use landscaper_pack::estimate::{self, Footprint, PieceEstimate};
use landscaper_pack::PackParams;
use rayon::prelude::*;

use crate::pipeline::{pack_params, segment_params};

/// The estimate.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Plan {
    /// Pieces, the base's included.
    pub pieces: usize,
    /// Print sessions.
    pub sessions: usize,
    /// Filament (g).
    pub filament_g: f64,
    /// Printing time (minutes).
    pub print_minutes: f64,
}

/// One estimated piece: its material, bounding box and estimate.
struct Part {
    material: String,
    area: f64,
    size: [f64; 2],
    estimate: PieceEstimate,
}

/// The plain grid at the region's corner: its cells.
struct Cells {
    cells: Vec<Rect<f64>>,
}

/// Estimates the model `cfg` makes of `ing`.
pub fn plan(cfg: &Config, ing: &Ingested) -> Plan {
    let params = pack_params(cfg);
    let t = &ing.terrain;
    // (a config that loaded has a usable bed and a region)
    let (Ok(cell), Some(rb)) = (landscaper_segment::cell_mm(&segment_params(cfg)), t.region.bounding_rect()) else {
        return Plan::default();
    };
    let g = Cells { cells: grid(rb, cell) };
    let region = MultiPolygon(vec![t.region.clone()]);
    let mut parts: Vec<Part> = g
        .cells
        .par_iter()
        .filter_map(|c| {
            let piece = region.intersection(&MultiPolygon(vec![c.to_polygon()]));
            (piece.unsigned_area() > 1.0).then(|| base_part(&piece, &t.heights, &params))
        })
        .collect();
    for (class, area) in layers(cfg, ing) {
        let fc = cfg.features.iter().find(|f| f.name == class).expect("a layer is a class");
        parts.extend(layer_pieces(cfg, fc, area, &g, &t.heights, &params));
    }
    sessions(parts, &params)
}

/// The pieces of one layer: each part that fits the bed whole, larger ones
/// cut into one piece per connected part in each cell they cover.
fn layer_pieces(
    cfg: &Config,
    fc: &landscaper_model::FeatureClass,
    area: MultiPolygon<f64>,
    g: &Cells,
    h: &HeightGrid,
    params: &PackParams,
) -> Vec<Part> {
    let (material, thickness) = (fc.material(), fc.layer_thickness_mm);
    let s = &cfg.segmentation;
    let part = |mp: &MultiPolygon<f64>| layer_part(mp, material, thickness, h, params);
    let [w, d] = sorted(printable(params));
    let fits = |b: [f64; 2]| sorted(b)[0] <= w && sorted(b)[1] <= d;
    let mut parts = Vec::new();
    for c in area.0.into_iter().filter(|c| c.unsigned_area() >= s.min_printable_area_mm2) {
        let mp = MultiPolygon(vec![c]);
        if fits(size(&mp)) {
            parts.push(part(&mp));
        } else {
            let cut: Vec<Part> = g
                .cells
                .par_iter()
                .flat_map_iter(|r| mp.intersection(&MultiPolygon(vec![r.to_polygon()])).0)
                .filter(|q| q.unsigned_area() >= s.min_printable_area_mm2)
                .map(|q| part(&MultiPolygon(vec![q])))
                .collect();
            parts.extend(cut);
        }
    }
    parts
}

fn sorted([a, b]: [f64; 2]) -> [f64; 2] {
    [a.min(b), a.max(b)]
}

/// The bed less its margin: width and depth (a circle's inscribed square).
fn printable(p: &PackParams) -> [f64; 2] {
    match p.bed {
        Bed::Rectangle([w, d]) => [w - 2.0 * p.margin_mm, d - 2.0 * p.margin_mm],
        Bed::Circle(c) => [(c - 2.0 * p.margin_mm) / std::f64::consts::SQRT_2; 2],
    }
}

/// The cells of the plain grid at the corner of `rb` that cover it.
fn grid(rb: Rect<f64>, cell: f64) -> Vec<Rect<f64>> {
    let (nx, ny) = ((rb.width() / cell).ceil().max(1.0) as usize, (rb.height() / cell).ceil().max(1.0) as usize);
    let o = rb.min();
    (0..ny)
        .flat_map(|j| (0..nx).map(move |i| (i, j)))
        .map(|(i, j)| {
            let (x, y) = (o.x + i as f64 * cell, o.y + j as f64 * cell);
            Rect::new(coord! { x: x, y: y }, coord! { x: x + cell, y: y + cell })
        })
        .collect()
}

/// Each class's area less those of the classes before it in the priorities
/// (the classes the priorities leave out come last, in config order).
fn layers(cfg: &Config, ing: &Ingested) -> Vec<(String, MultiPolygon<f64>)> {
    let t = &ing.terrain;
    let mut order = cfg.effective_priorities();
    order.extend(t.classes.iter().filter(|c| !order.contains(c)).cloned().collect::<Vec<_>>());
    let unions: Vec<(String, MultiPolygon<f64>)> = order
        .par_iter()
        .filter_map(|name| {
            let class = t.classes.iter().position(|c| c == name)? as u16;
            let areas: Vec<&MultiPolygon<f64>> =
                t.features.iter().filter(|f| f.class == class).map(|f| &f.area).collect();
            (!areas.is_empty()).then(|| (name.clone(), geo::unary_union(areas)))
        })
        .collect();
    let mut taken = MultiPolygon(Vec::new());
    let mut out = Vec::new();
    for (name, area) in unions {
        let own = area.difference(&taken);
        taken = taken.union(&area);
        if own.unsigned_area() > 0.0 {
            out.push((name, own));
        }
    }
    out
}

/// Height statistics of the terrain under `mp`: (lowest, highest, mean),
/// from the height samples inside it (or its centroid and corners when it
/// holds none).
fn heights(h: &HeightGrid, mp: &MultiPolygon<f64>) -> (f64, f64, f64) {
    let mut zs = Vec::new();
    if let Some(b) = mp.bounding_rect() {
        let s = h.spacing;
        let i0 = ((b.min().x - h.origin[0]) / s).ceil().max(0.0) as usize;
        let j0 = ((b.min().y - h.origin[1]) / s).ceil().max(0.0) as usize;
        let i1 = (((b.max().x - h.origin[0]) / s).floor().max(0.0) as usize).min(h.nx.saturating_sub(1));
        let j1 = (((b.max().y - h.origin[1]) / s).floor().max(0.0) as usize).min(h.ny.saturating_sub(1));
        for j in j0..=j1 {
            for i in i0..=i1 {
                let p = Point::new(h.origin[0] + i as f64 * s, h.origin[1] + j as f64 * s);
                if mp.contains(&p) {
                    zs.push(h.at(i, j));
                }
            }
        }
    }
    if zs.is_empty() {
        let points = mp.centroid().into_iter().chain(mp.0.iter().flat_map(|p| p.exterior().points().step_by(8)));
        zs.extend(points.map(|p| h.height(p.x(), p.y())));
    }
    let lo = zs.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = zs.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    (lo, hi, zs.iter().sum::<f64>() / zs.len().max(1) as f64)
}

fn perimeter(mp: &MultiPolygon<f64>) -> f64 {
    mp.0.iter().flat_map(|p| std::iter::once(p.exterior()).chain(p.interiors())).map(|r| Euclidean.length(r)).sum()
}

fn size(mp: &MultiPolygon<f64>) -> [f64; 2] {
    mp.bounding_rect().map(|b| [b.width(), b.height()]).unwrap_or_default()
}

/// A base piece: flat bottom, the terrain on top, vertical sides.
fn base_part(piece: &MultiPolygon<f64>, h: &HeightGrid, p: &PackParams) -> Part {
    let (a, per) = (piece.unsigned_area(), perimeter(piece));
    let (_, hi, mean) = heights(h, piece);
    let m = Measures { side_mm2: per * mean, up_mm2: a, down_mm2: a, height_mm: hi, ..Measures::default() };
    let f = Footprint { area_mm2: a, perimeter_mm: per, needs_support: false };
    Part {
        material: "base".into(),
        area: a,
        size: size(piece),
        estimate: estimate::from_measures(&m, None, a * mean, &f, p),
    }
}

/// A layer piece: `thickness` over the terrain, its bottom following it.
fn layer_part(mp: &MultiPolygon<f64>, material: &str, thickness: f64, h: &HeightGrid, p: &PackParams) -> Part {
    let (a, per) = (mp.unsigned_area(), perimeter(mp));
    let (lo, hi, mean) = heights(h, mp);
    let relief = hi - lo;
    let support = relief > 1.0;
    let m = Measures {
        side_mm2: per * thickness,
        up_mm2: a,
        down_mm2: a,
        overhang_mm2: if support { a } else { 0.0 },
        under_mm3: if support { a * (mean - lo) } else { 0.0 },
        height_mm: relief + thickness,
    };
    let f = Footprint { area_mm2: a, perimeter_mm: per, needs_support: support };
    Part {
        material: material.to_string(),
        area: a,
        size: size(mp),
        estimate: estimate::from_measures(&m, None, a * thickness, &f, p),
    }
}

/// Each material's plates: the base pieces by their bounding boxes in rows
/// (they are rectangles, mostly), the layer pieces from their area and
/// their boxes' area (the packer nests their outlines, turning them, so a
/// sparse network of paths needs far fewer plates than its boxes cover);
/// then the plates' estimates.
fn sessions(parts: Vec<Part>, p: &PackParams) -> Plan {
    let bed = printable(p);
    let mut by_material: std::collections::BTreeMap<String, Vec<Part>> = Default::default();
    for part in parts {
        by_material.entry(part.material.clone()).or_default().push(part);
    }
    let mut plan = Plan::default();
    for (material, mut parts) in by_material {
        parts.sort_by(|a, b| (b.size[0] * b.size[1]).total_cmp(&(a.size[0] * a.size[1])));
        let unit = bed[0] * bed[1];
        let boxes = parts.iter().map(|q| q.size[0] * q.size[1]).sum::<f64>() / unit;
        let area = parts.iter().map(|q| q.area).sum::<f64>() / unit;
        let plates = if material == "base" {
            rows(&parts, bed, p.spacing_mm)
        } else {
            // Fitted to the packer on the demo and the examples (1:10000 and 1:50000).
            ((0.74 * area + 0.4 * boxes - 0.05).ceil().max(1.0) as usize).min(parts.len())
        }
        .max(plates_by_time(&parts, p));
        tracing::debug!(material, pieces = parts.len(), plates, boxes, area, "estimated plates");
        // Largest first, one to each plate in turn.
        let mut plate: Vec<Vec<PieceEstimate>> = vec![Vec::new(); plates];
        for (i, part) in parts.iter().enumerate() {
            plate[i % plates].push(part.estimate);
        }
        for pl in plate.iter().filter(|pl| !pl.is_empty()) {
            let (grams, _, minutes) = estimate::session(pl, p);
            plan.sessions += 1;
            plan.filament_g += grams;
            plan.print_minutes += minutes;
        }
        plan.pieces += parts.len();
    }
    plan
}

/// The plates the longest session allows at least: one for each piece
/// longer than it alone, and the time of the others over it.
fn plates_by_time(parts: &[Part], p: &PackParams) -> usize {
    let alone: Vec<f64> = parts.iter().map(|q| estimate::session(&[q.estimate], p).2).collect();
    let long = alone.iter().filter(|&&m| m > p.max_session_minutes).count();
    let rest: f64 = alone.iter().filter(|&&m| m <= p.max_session_minutes).sum();
    long + (rest / p.max_session_minutes).ceil() as usize
}

/// Plates for rectangles of `parts`' bounding boxes, in rows across a bed
/// `bed` with `gap` between them.
fn rows(parts: &[Part], bed: [f64; 2], gap: f64) -> usize {
    let [w, d] = bed;
    let (mut plates, mut x, mut y, mut row) = (1, 0.0, 0.0, 0.0f64);
    for part in parts {
        // Turned so that its longer side runs along the bed's longer side.
        let [a, b] = part.size;
        let (pw, pd) = if (a > b) == (w > d) { (a, b) } else { (b, a) };
        if x > 0.0 && x + pw > w {
            (x, y, row) = (0.0, y + row + gap, 0.0);
        }
        if y > 0.0 && y + pd > d {
            (plates, x, y, row) = (plates + 1, 0.0, 0.0, 0.0);
        }
        x += pw + gap;
        row = row.max(pd);
    }
    plates
}
