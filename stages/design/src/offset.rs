//! Fit offsets of piece footprints (paper §7): layer pieces shrink away from
//! their bed walls and from their neighbours, base pieces only along the cuts
//! between them, never along the region's outer boundary.

use geo::{BooleanOps, Buffer};
use geo_types::{LineString, MultiLineString, MultiPolygon, Polygon};

use landscaper_geom::{clearance_style, Seg, SegGrid};
pub use landscaper_geom::{drop_slivers, grow, shrink, SLIVER_MM2};

/// A piece edge counts as on the region boundary if both its ends and its
/// midpoint are this close (mm) to it.
const ON_BOUNDARY_MM: f64 = 1e-4;

/// The footprint of a layer piece with total clearance `clearance`: the
/// piece shrunk by half of it all round, from its layer's outline, from its
/// cuts to the pieces next to it and from the boundaries it shares with
/// other layers. Its bed reaches the other half beyond the layer's outline
/// (`base/beds.rs`), and each neighbour gives up its own half, so whatever
/// the piece meets is `clearance` away. Returns the footprint and the
/// number of slivers dropped.
pub fn layer_footprint(piece: &MultiPolygon<f64>, clearance: f64) -> (MultiPolygon<f64>, usize) {
    drop_slivers(shrink(piece, clearance / 2.0))
}

/// The parts of the boundary of `piece` that are not on the boundary of
/// `region`: the cuts to neighbouring pieces.
pub fn cut_lines(piece: &MultiPolygon<f64>, region: &Polygon<f64>) -> MultiLineString<f64> {
    let mut region_segs: Vec<Seg> = Vec::new();
    for ls in std::iter::once(region.exterior()).chain(region.interiors()) {
        for l in ls.lines() {
            region_segs.push([[l.start.x, l.start.y], [l.end.x, l.end.y]]);
        }
    }
    let grid = SegGrid::new(region_segs);
    let mut scratch = Vec::new();
    let mut on = |p: [f64; 2]| grid.distance_within(p, ON_BOUNDARY_MM, &mut scratch).is_some();
    let mut lines = Vec::new();
    for p in &piece.0 {
        for ls in std::iter::once(p.exterior()).chain(p.interiors()) {
            for l in ls.lines() {
                let (a, b) = ([l.start.x, l.start.y], [l.end.x, l.end.y]);
                let m = [(a[0] + b[0]) / 2.0, (a[1] + b[1]) / 2.0];
                if a != b && !(on(a) && on(b) && on(m)) {
                    lines.push(LineString::from(vec![(a[0], a[1]), (b[0], b[1])]));
                }
            }
        }
    }
    MultiLineString(lines)
}

/// The footprint of a base piece: the piece less a band of half the fit
/// offset along its cuts to other base pieces; along the region boundary it
/// is unchanged. Returns the footprint and the number of slivers dropped.
pub fn base_footprint(piece: &MultiPolygon<f64>, region: &Polygon<f64>, fit_offset: f64) -> (MultiPolygon<f64>, usize) {
    let cuts = cut_lines(piece, region);
    if cuts.0.is_empty() || fit_offset <= 0.0 {
        return drop_slivers(piece.clone());
    }
    let band = cuts.buffer_with_style(clearance_style(fit_offset / 2.0));
    drop_slivers(piece.difference(&band))
}
