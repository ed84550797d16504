//! A building's heights in real metres and its roof shape, from its tags,
//! its `building=` type's defaults or, untagged, its footprint, its
//! neighbours and the landuse around it (the table and rules of
//! `landscaper_model::buildings`).

use geo::Area;
use landscaper_model::buildings::{Buildings, Footprint, HeightSource, RoofShape};

use crate::draw::unit;

/// What a building's tags and defaults say, in metres.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Heights {
    /// The walls' height up to the eaves, if known apart from the roof.
    pub walls_m: Option<f64>,
    /// The whole height (roof included), if tagged.
    pub total_m: Option<f64>,
    /// The roof's rise, if tagged.
    pub rise_m: Option<f64>,
    /// The roof's pitch (degrees), if tagged.
    pub pitch_deg: Option<f64>,
    /// Where the height came from.
    pub source: HeightSource,
    /// The roof shape.
    pub shape: RoofShape,
    /// Whether the shape came from `roof:shape`.
    pub shape_tagged: bool,
}

/// A length tag in metres: `12`, `12.5 m`, `12m`, `40'` (feet); `None` if
/// it is not a positive number.
pub(crate) fn parse_m(v: &str) -> Option<f64> {
    let v = v.trim();
    let (num, factor) = if let Some(n) = v.strip_suffix('\'') {
        (n, 0.3048)
    } else if let Some(n) = v.strip_suffix("ft") {
        (n, 0.3048)
    } else if let Some(n) = v.strip_suffix('m') {
        (n, 1.0)
    } else {
        (v, 1.0)
    };
    let x: f64 = num.trim().replace(',', ".").parse().ok()?;
    (x.is_finite() && x > 0.0 && x < 1000.0).then_some(x * factor)
}

/// A `roof:direction`: compass degrees, or a point of the compass (`N`,
/// `NNE`, …, `NW`).
pub(crate) fn parse_direction(v: &str) -> Option<f64> {
    const POINTS: [&str; 16] =
        ["N", "NNE", "NE", "ENE", "E", "ESE", "SE", "SSE", "S", "SSW", "SW", "WSW", "W", "WNW", "NW", "NNW"];
    let v = v.trim();
    match POINTS.iter().position(|p| p.eq_ignore_ascii_case(v)) {
        Some(i) => Some(i as f64 * 22.5),
        None => v.parse::<f64>().ok().filter(|d| d.is_finite()),
    }
}

fn parse_levels(v: &str) -> Option<f64> {
    let x: f64 = v.trim().replace(',', ".").parse().ok()?;
    (x.is_finite() && (0.0..200.0).contains(&x)).then_some(x)
}

/// The heights and roof shape of footprint `f`, whose area is `area_m2`
/// and whose neighbours cover `coverage` of the ground around it.
pub(crate) fn heights(f: &Footprint, area_m2: f64, coverage: f64, cfg: &Buildings) -> Heights {
    let tag = |k: &str| f.tags.get(k).map(String::as_str);
    let kind = tag("building").unwrap_or("yes");
    let type_default = cfg.types.get(kind);
    let total_m = tag("height").and_then(parse_m);
    let levels = tag("building:levels").and_then(parse_levels).filter(|l| *l >= 1.0);
    let rise_m = tag("roof:height")
        .and_then(parse_m)
        .or_else(|| tag("roof:levels").and_then(parse_levels).filter(|l| *l > 0.0).map(|l| l * cfg.storey_m));
    let pitch_deg = tag("roof:angle").and_then(|v| v.trim().parse::<f64>().ok()).filter(|a| (1.0..=75.0).contains(a));
    let hall = f.landuse.is_some() || area_m2 >= cfg.flat_above_m2;
    let vary = |m: f64, salt: &str| m * (1.0 + cfg.variation * (2.0 * unit(cfg.seed, &f.source, salt) - 1.0));
    let (walls_m, source) = match (total_m, levels, type_default) {
        (Some(_), _, _) => (None, HeightSource::Height),
        (None, Some(l), _) => (Some(l * cfg.storey_m), HeightSource::Levels),
        (None, None, Some(t)) => (Some(vary(t.walls_m, "walls")), HeightSource::Type),
        (None, None, None) => (Some(vary(untagged_m(area_m2, coverage, cfg), "walls")), HeightSource::Untagged),
    };
    let tagged = tag("roof:shape").map(|v| RoofShape::from_tag(v).unwrap_or(RoofShape::Hipped));
    let shape = match (tagged, type_default.and_then(|t| t.roof)) {
        (Some(s), _) => s,
        (None, Some(s)) => s,
        (None, None) if hall && source == HeightSource::Untagged => RoofShape::Flat,
        (None, None) => drawn(f, cfg),
    };
    Heights { walls_m, total_m, rise_m, pitch_deg, source, shape, shape_tagged: tagged.is_some() }
}

/// The untagged walls' height (m): the band of the area, taller in a dense
/// neighbourhood.
fn untagged_m(area_m2: f64, coverage: f64, cfg: &Buildings) -> f64 {
    let band = cfg.untagged.iter().find(|b| area_m2 < b.below_m2).or(cfg.untagged.last());
    let walls = band.map_or(6.0, |b| b.walls_m);
    if coverage > cfg.dense_coverage && area_m2 >= 60.0 {
        walls + cfg.dense_extra_m
    } else {
        walls
    }
}

/// A roof shape drawn from the configured distribution, per OSM id.
fn drawn(f: &Footprint, cfg: &Buildings) -> RoofShape {
    let total: f64 = cfg.roof_shapes.values().sum();
    let mut u = unit(cfg.seed, &f.source, "roof") * total;
    for (s, w) in &cfg.roof_shapes {
        if u < *w {
            return *s;
        }
        u -= w;
    }
    cfg.roof_shapes.keys().next_back().copied().unwrap_or(RoofShape::Flat)
}

/// The share of the ground within `radius` (mm) of each footprint's centre
/// that the buildings cover (their areas counted at their centres), and
/// each footprint's area (mm²).
pub(crate) fn coverage(footprints: &[Footprint], radius: f64) -> (Vec<f64>, Vec<f64>) {
    use geo::Centroid;
    let areas: Vec<f64> = footprints.iter().map(|f| f.outline.unsigned_area()).collect();
    let centres: Vec<[f64; 2]> =
        footprints.iter().map(|f| f.outline.centroid().map_or([0.0, 0.0], |c| [c.x(), c.y()])).collect();
    if centres.is_empty() || radius.is_nan() || radius <= 0.0 {
        return (vec![0.0; centres.len()], areas);
    }
    let (lo, hi) = landscaper_geom::bounds(centres.iter().copied());
    let cell = radius.max((hi[0] - lo[0]).max(hi[1] - lo[1]) / 1024.0);
    let size = [((hi[0] - lo[0]) / cell) as usize + 1, ((hi[1] - lo[1]) / cell) as usize + 1];
    let grid = landscaper_geom::BoxGrid::new(lo, cell, size, centres.len(), |i| [centres[i], centres[i]]);
    let disc = std::f64::consts::PI * radius * radius;
    let cover = centres
        .iter()
        .enumerate()
        .map(|(i, &c)| {
            // The neighbours only: a lone large hall is not a town centre.
            let mut sum = -areas[i];
            grid.cells([[c[0] - radius, c[1] - radius], [c[0] + radius, c[1] + radius]], |cell| {
                for &j in grid.items(cell) {
                    let d = [centres[j as usize][0] - c[0], centres[j as usize][1] - c[1]];
                    if d[0] * d[0] + d[1] * d[1] < radius * radius {
                        sum += areas[j as usize];
                    }
                }
            });
            sum / disc
        })
        .collect();
    (cover, areas)
}
