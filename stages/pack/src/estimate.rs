//! Filament and print time, good enough to plan (see [`PackParams`] for the
//! constants, fitted to PrusaSlicer 2.5's G-code of the demo's and both
//! examples' sessions).
//!
//! The model, per piece (printed as placed, lowest point on the bed):
//!
//! * walls: every layer's cut ([`sections`]) gets its perimeters, the outline
//!   length times the perimeters times their width, but never more than the
//!   cut's area (a strip narrower than its perimeters is all wall);
//! * skins: the area seen from above times the top layers and from below
//!   times the bottom layers, times the layer height and the skin factor (a
//!   slicer adds solid infill where slopes thin the shell), at most what the
//!   walls leave of the volume;
//! * infill: the infill fraction of what walls and skins leave;
//! * support, where the piece has faces a slicer supports (looking down within
//!   [`landscaper_design::SUPPORT_ANGLE_DEG`] of straight down): the support
//!   density times the room under them, a sheath around the footprint as
//!   high as they are on average, and an edge along the footprint;
//! * raft, in a session where any piece needs support: a layer under the
//!   footprint plus a band along its boundary.
//!
//! A session's time = Σ each kind's volume / its flow + Σ over pieces of their
//! layers × the per-piece travel and retraction time + its layers × the layer
//! change time: printing time as a slicer estimates it, without heating,
//! levelling or clearing the plate.

use landscaper_design::{measure, sections, Measures, Section, Solid};

use crate::PackParams;

/// One piece's estimate.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PieceEstimate {
    /// Perimeters (mm³).
    pub walls_mm3: f64,
    /// Top and bottom skins (mm³).
    pub skins_mm3: f64,
    /// Sparse infill (mm³).
    pub infill_mm3: f64,
    /// Support under overhangs (mm³); 0 if the piece needs none.
    pub support_mm3: f64,
    /// The raft under the piece if its session has one (mm³).
    pub raft_mm3: f64,
    /// Whether the piece needs support (and so its session a raft).
    pub needs_support: bool,
    /// Height as printed (mm).
    pub height_mm: f64,
}

impl PieceEstimate {
    /// Filament extruded (mm³): walls, skins, infill, support, and the raft
    /// if `raft`.
    pub(crate) fn extruded_mm3(&self, raft: bool) -> f64 {
        let r = if raft { self.raft_mm3 } else { 0.0 };
        self.walls_mm3 + self.skins_mm3 + self.infill_mm3 + self.support_mm3 + r
    }

    /// Seconds of extrusion (each kind at its flow) and travel, the raft if
    /// `raft`; without a session's layer changes.
    fn seconds(&self, raft: bool, p: &PackParams) -> f64 {
        let r = if raft { self.raft_mm3 / p.raft_flow_mm3_s } else { 0.0 };
        self.walls_mm3 / p.wall_flow_mm3_s
            + self.skins_mm3 / p.skin_flow_mm3_s
            + self.infill_mm3 / p.infill_flow_mm3_s
            + self.support_mm3 / p.support_flow_mm3_s
            + r
            + layers(self.height_mm, p) * p.piece_layer_s
    }
}

/// Estimates one piece of enclosed volume `volume_mm3` whose footprint has
/// area `area_mm2` and boundary length `perimeter_mm`; `needs_support` as the
/// session file will say ([`crate::files::needs_support`]).
pub(crate) fn piece(
    solid: &Solid,
    volume_mm3: f64,
    area_mm2: f64,
    perimeter_mm: f64,
    needs_support: bool,
    p: &PackParams,
) -> PieceEstimate {
    let cuts = sections(solid, p.layer_height_mm);
    let footprint = Footprint { area_mm2, perimeter_mm, needs_support };
    from_measures(&measure(solid), Some(&cuts), volume_mm3, &footprint, p)
}

/// A piece's footprint, as the estimate needs it.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Footprint {
    /// Area (mm²).
    pub area_mm2: f64,
    /// Boundary length, holes included (mm).
    pub perimeter_mm: f64,
    /// Whether the piece needs support.
    pub needs_support: bool,
}

/// `piece` from the solid's [`Measures`] and, if known, its layers' cuts
/// (without them, e.g. for a solid base a shell replaces, which is never
/// built, every wall is taken to have room for all its perimeters).
pub fn from_measures(
    m: &Measures,
    cuts: Option<&[Section]>,
    volume_mm3: f64,
    f: &Footprint,
    p: &PackParams,
) -> PieceEstimate {
    if m.height_mm == 0.0 && m.side_mm2 == 0.0 {
        return PieceEstimate::default();
    }
    let band = p.perimeters as f64 * p.perimeter_width_mm;
    let walls = match cuts {
        Some(c) => c.iter().map(|s| s.area_mm2.max(0.0).min(s.perimeter_mm * band)).sum::<f64>() * p.layer_height_mm,
        None => m.side_mm2 * band,
    };
    let room = (volume_mm3.max(0.0) - walls).max(0.0);
    let skins =
        ((m.up_mm2 * p.top_layers as f64 + m.down_mm2 * p.bottom_layers as f64) * p.layer_height_mm * p.skin_factor)
            .min(room);
    let infill = p.infill * (room - skins);
    let mut e = PieceEstimate {
        walls_mm3: walls,
        skins_mm3: skins,
        infill_mm3: infill,
        needs_support: f.needs_support,
        height_mm: m.height_mm,
        raft_mm3: p.raft_mm * f.area_mm2 + p.raft_edge_mm2 * f.perimeter_mm,
        ..PieceEstimate::default()
    };
    if f.needs_support && m.overhang_mm2 > 0.0 {
        let mean_height = m.under_mm3 / m.overhang_mm2;
        e.support_mm3 = p.support_density * m.under_mm3
            + p.support_sheath_mm * f.perimeter_mm * mean_height
            + p.support_edge_mm2 * f.perimeter_mm;
    }
    e
}

/// Layers of a piece `height` tall (at least one).
fn layers(height: f64, p: &PackParams) -> f64 {
    (height / p.layer_height_mm).ceil().max(1.0)
}

/// The time (s) one piece takes by itself, its raft included if it needs
/// support: its extrusion and its layers' travel, without a session's layer
/// changes.
pub(crate) fn piece_seconds(e: &PieceEstimate, p: &PackParams) -> f64 {
    e.seconds(e.needs_support, p)
}

/// Grams of filament of one piece printed by itself (its raft included if it
/// needs support).
pub(crate) fn piece_grams(e: &PieceEstimate, p: &PackParams) -> f64 {
    e.extruded_mm3(e.needs_support) / 1000.0 * p.density_g_cm3
}

/// A session's figures: (filament g, filament m, print minutes). The session
/// has a raft under every piece if any piece needs support.
pub fn session(pieces: &[PieceEstimate], p: &PackParams) -> (f64, f64, f64) {
    let raft = pieces.iter().any(|e| e.needs_support);
    let extruded: f64 = pieces.iter().map(|e| e.extruded_mm3(raft)).sum();
    let tallest = pieces.iter().map(|e| e.height_mm).fold(0.0, f64::max);
    let seconds: f64 = pieces.iter().map(|e| e.seconds(raft, p)).sum::<f64>() + layers(tallest, p) * p.layer_change_s;
    let grams = extruded / 1000.0 * p.density_g_cm3;
    let area = std::f64::consts::PI * p.filament_diameter_mm * p.filament_diameter_mm / 4.0;
    let metres = extruded / area / 1000.0;
    (grams, metres, seconds / 60.0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use geo_types::polygon;
    use landscaper_design::solid::{extrude, ExtrudeOptions, Flat};

    fn slab(w: f64, d: f64, z0: f64, z1: f64) -> Solid {
        let r = polygon![(x: 0.0, y: 0.0), (x: w, y: 0.0), (x: w, y: d), (x: 0.0, y: d)];
        extrude(&r, &Flat(z1), &Flat(z0), &ExtrudeOptions::default()).unwrap()
    }

    #[test]
    fn a_cube() {
        let p = PackParams::default();
        let e = piece(&slab(20.0, 20.0, 0.0, 20.0), 8000.0, 400.0, 80.0, false, &p);
        // 100 layers of 80 mm outline × 0.9 mm × 0.2 mm of walls; skins 400 · 7 · 0.2 · 1.2.
        assert!((e.walls_mm3 - 1440.0).abs() < 1e-6, "{e:?}");
        assert!((e.skins_mm3 - 672.0).abs() < 1e-6, "{e:?}");
        assert!((e.infill_mm3 - 0.15 * (8000.0 - 1440.0 - 672.0)).abs() < 1e-6, "{e:?}");
        assert_eq!((e.support_mm3, e.height_mm), (0.0, 20.0));
        let (g, m, min) = session(&[e], &p);
        let extruded = 1440.0 + 672.0 + e.infill_mm3;
        assert!((g - extruded / 1000.0 * 1.24).abs() < 1e-9);
        assert!((m - extruded / (std::f64::consts::PI * 0.765625) / 1000.0).abs() < 1e-9);
        let s = 1440.0 / p.wall_flow_mm3_s
            + 672.0 / p.skin_flow_mm3_s
            + e.infill_mm3 / p.infill_flow_mm3_s
            + 100.0 * (p.piece_layer_s + p.layer_change_s);
        assert!((min - s / 60.0).abs() < 1e-9, "{min} {}", s / 60.0);
    }

    #[test]
    fn a_strip_narrower_than_its_perimeters_is_all_wall() {
        let p = PackParams::default();
        let e = piece(&slab(50.0, 0.6, 0.0, 2.0), 60.0, 30.0, 101.2, false, &p);
        assert!((e.walls_mm3 - 60.0).abs() < 1e-4 && e.skins_mm3 == 0.0 && e.infill_mm3 == 0.0, "{e:?}");
    }

    #[test]
    fn a_raised_slab_gets_support_and_its_session_a_raft() {
        let p = PackParams::default();
        // A slab 3 mm above the bed on a post: its 100 mm² bottom is supported, 3 mm high.
        let mut s = slab(10.0, 10.0, 3.0, 4.0);
        let post = slab(2.0, 2.0, 0.0, 3.0);
        let off = s.vertices.len() as u32;
        s.vertices.extend(post.vertices.iter().map(|v| [v[0] + 4.0, v[1] + 4.0, v[2]]));
        s.triangles.extend(post.triangles.iter().map(|t| t.map(|v| v + off)));
        let e = piece(&s, 112.0, 100.0, 40.0, true, &p);
        let want = p.support_density * 300.0 + p.support_sheath_mm * 40.0 * 3.0 + p.support_edge_mm2 * 40.0;
        assert!((e.support_mm3 - want).abs() < 1e-6, "{e:?} {want}");
        assert!((e.raft_mm3 - (p.raft_mm * 100.0 + p.raft_edge_mm2 * 40.0)).abs() < 1e-9);
        // A flat piece in the same session gets the raft too; alone it has none.
        let flat = piece(&slab(10.0, 10.0, 0.0, 1.0), 100.0, 100.0, 40.0, false, &p);
        let (alone, _, _) = session(&[flat], &p);
        let (with, _, _) = session(&[flat, e], &p);
        let (other, _, _) = session(&[e], &p);
        assert!((with - alone - other - flat.raft_mm3 / 1000.0 * p.density_g_cm3).abs() < 1e-9);
        // Without support the same solid gets none.
        assert_eq!(piece(&s, 112.0, 100.0, 40.0, false, &p).support_mm3, 0.0);
    }
}
