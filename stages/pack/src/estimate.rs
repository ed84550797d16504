//! Filament and print time, good enough to plan (see [`PackParams`] for the
//! constants).
//!
//! The model, per piece (printed as placed, lowest point on the bed):
//!
//! * walls: the surface seen from the side (Σ triangle area · √(1 − n_z²))
//!   times the perimeters times their width;
//! * skins: the area seen from above (Σ area · n_z over faces up) times the
//!   top layers, and from below times the bottom layers, times the layer height;
//! * infill: the infill fraction of the volume the walls and skins leave
//!   (walls and skins are counted in full even where a thin piece has no
//!   room for them: slicers over-extrude thin walls too);
//! * supports: the support density times the volume between faces that look
//!   down (above the bed) and the bed, grown by the footprint's boundary
//!   length times the support expansion over its area (support reaches
//!   beyond the overhang, which matters for thin strips such as roads).
//!
//! extruded = walls + skins + infill + supports; filament length = extruded /
//! the filament's cross-section; grams = extruded · density.
//!
//! A session's time = Σ (extruded − infill) / flow + Σ infill / infill flow + its layers (tallest piece / layer
//! height) × the layer change time + Σ over pieces of their layers × the
//! per-piece travel and retraction time + the setup time.

use landscaper_design::{measure, Measures, Solid};

use crate::PackParams;

/// One piece's estimate.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PieceEstimate {
    /// Filament extruded (mm³), supports included.
    pub extruded_mm3: f64,
    /// Of which the walls (perimeters) (mm³).
    pub walls_mm3: f64,
    /// Of which the top and bottom skins (mm³).
    pub skins_mm3: f64,
    /// Of which the supports (mm³).
    pub support_mm3: f64,
    /// Of which the sparse infill (mm³).
    pub infill_mm3: f64,
    /// Height as printed (mm).
    pub height_mm: f64,
}

/// Estimates one piece of enclosed volume `volume_mm3` whose footprint has
/// area `area_mm2` and boundary length `perimeter_mm`.
pub fn piece(solid: &Solid, volume_mm3: f64, area_mm2: f64, perimeter_mm: f64, p: &PackParams) -> PieceEstimate {
    from_measures(&measure(solid), volume_mm3, area_mm2, perimeter_mm, p)
}

/// [`piece`] from the solid's [`Measures`] (e.g. those of a solid base a
/// shell replaces, which is never built into a file).
pub fn from_measures(m: &Measures, volume_mm3: f64, area_mm2: f64, perimeter_mm: f64, p: &PackParams) -> PieceEstimate {
    if m.height_mm == 0.0 && m.side_mm2 == 0.0 {
        return PieceEstimate::default();
    }
    let (side, up, down, under) = (m.side_mm2, m.up_mm2, m.down_mm2, m.under_mm3);
    let walls = side * p.perimeters as f64 * p.perimeter_width_mm;
    let skins = (up * p.top_layers as f64 + down * p.bottom_layers as f64) * p.layer_height_mm;
    let volume = volume_mm3.max(0.0);
    // Thin pieces get their walls and skins all the same (thin walls over-extrude).
    let shell = walls + skins;
    // Support grows sideways beyond the overhang's outline.
    let grow = if area_mm2 > 0.0 { 1.0 + perimeter_mm * p.support_expand_mm / area_mm2 } else { 1.0 };
    let support = p.support_density * under * grow;
    let infill = p.infill * (volume - shell).max(0.0);
    let extruded = shell + infill + support;
    PieceEstimate {
        extruded_mm3: extruded,
        walls_mm3: walls,
        skins_mm3: skins,
        support_mm3: support,
        infill_mm3: infill,
        height_mm: m.height_mm,
    }
}

/// The time (s) one piece takes by itself: its extrusion and its layers'
/// travel, without a session's layer changes and setup.
pub fn piece_seconds(e: &PieceEstimate, p: &PackParams) -> f64 {
    (e.extruded_mm3 - e.infill_mm3) / p.flow_mm3_s
        + e.infill_mm3 / p.infill_flow_mm3_s
        + (e.height_mm / p.layer_height_mm).ceil().max(1.0) * p.piece_layer_s
}

/// A session's figures: (filament g, filament m, print minutes).
pub fn session(pieces: &[PieceEstimate], p: &PackParams) -> (f64, f64, f64) {
    let extruded: f64 = pieces.iter().map(|e| e.extruded_mm3).sum();
    let layers = |h: f64| (h / p.layer_height_mm).ceil().max(1.0);
    let tallest = pieces.iter().map(|e| e.height_mm).fold(0.0, f64::max);
    let piece_layers: f64 = pieces.iter().map(|e| layers(e.height_mm)).sum();
    let infill: f64 = pieces.iter().map(|e| e.infill_mm3).sum();
    let seconds = (extruded - infill) / p.flow_mm3_s
        + infill / p.infill_flow_mm3_s
        + layers(tallest) * p.layer_change_s
        + piece_layers * p.piece_layer_s
        + p.session_setup_s;
    let grams = extruded / 1000.0 * p.density_g_cm3;
    let area = std::f64::consts::PI * p.filament_diameter_mm * p.filament_diameter_mm / 4.0;
    let metres = extruded / area / 1000.0;
    (grams, metres, seconds / 60.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cube(s: f64) -> Solid {
        let v = |x: f64, y: f64, z: f64| [x * s, y * s, z * s];
        Solid {
            vertices: vec![
                v(0., 0., 0.),
                v(1., 0., 0.),
                v(1., 1., 0.),
                v(0., 1., 0.),
                v(0., 0., 1.),
                v(1., 0., 1.),
                v(1., 1., 1.),
                v(0., 1., 1.),
            ],
            triangles: vec![
                [0, 2, 1],
                [0, 3, 2],
                [4, 5, 6],
                [4, 6, 7],
                [0, 1, 5],
                [0, 5, 4],
                [1, 2, 6],
                [1, 6, 5],
                [2, 3, 7],
                [2, 7, 6],
                [3, 0, 4],
                [3, 4, 7],
            ],
        }
    }

    #[test]
    fn a_cube() {
        let p = PackParams::default();
        let e = piece(&cube(20.0), 8000.0, 400.0, 80.0, &p);
        // walls 1600 · 2 · 0.45 = 1440, skins 400 · 7 · 0.2 = 560, infill 0.15 · 6000 = 900.
        assert!((e.extruded_mm3 - 2900.0).abs() < 1e-6, "{e:?}");
        assert_eq!(e.height_mm, 20.0);
        let (g, m, min) = session(&[e], &p);
        assert!((g - 2.9 * 1.24).abs() < 1e-9);
        assert!((m - 2900.0 / (std::f64::consts::PI * 0.765625) / 1000.0).abs() < 1e-9);
        let s = 2000.0 / p.flow_mm3_s + 900.0 / p.infill_flow_mm3_s + 100.0 * 2.0 + 100.0 + 300.0;
        assert!((min - s / 60.0).abs() < 1e-9);
    }
}
