//! The session files: one 3MF and one STL per plate, the pieces at their
//! packed positions (bed coordinates, lowest point at z = 0).

use std::collections::HashMap;

use landscaper_design::{stl::stl_bytes, threemf::threemf_bytes_with, Designed, DesignedPiece, Solid};

use crate::types::{Placement, Session};
use crate::PackParams;
use landscaper_geom::Rot;

/// The file-name form of a material: lowercase, every run of characters other
/// than ASCII letters and digits one `-`, none at the ends (`PLA blue` →
/// `pla-blue`); `material` if nothing is left.
pub(crate) fn slug(material: &str) -> String {
    let mut s = String::new();
    for ch in material.chars() {
        if ch.is_ascii_alphanumeric() {
            s.push(ch.to_ascii_lowercase());
        } else if !s.is_empty() && !s.ends_with('-') {
            s.push('-');
        }
    }
    while s.ends_with('-') {
        s.pop();
    }
    if s.is_empty() {
        "material".into()
    } else {
        s
    }
}

/// The file stem of session `index` (1-based): `01-pla-blue`.
pub(crate) fn file_stem(index: usize, material: &str) -> String {
    format!("{index:02}-{}", slug(material))
}

/// The path of a session's 3MF relative to the output directory.
pub fn threemf_path(session: &Session) -> String {
    format!("sessions/{}.3mf", session.file_stem)
}

/// The path of a session's STL relative to the output directory.
pub fn stl_path(session: &Session) -> String {
    format!("sessions/{}.stl", session.file_stem)
}

/// A solid moved to its placement: rotated about z through the model
/// origin, then translated.
fn place_solid(solid: &Solid, p: &Placement) -> Solid {
    let r = Rot::degrees(p.angle_deg);
    let t = p.translate;
    Solid {
        vertices: solid
            .vertices
            .iter()
            .map(|v| {
                let q = r.apply([v[0], v[1]]);
                [q[0] + t[0], q[1] + t[1], v[2] + t[2]]
            })
            .collect(),
        triangles: solid.triangles.clone(),
    }
}

fn by_code(designed: &Designed) -> HashMap<&str, &DesignedPiece> {
    designed.pieces.iter().map(|p| (p.code.as_str(), p)).collect()
}

/// The session's pieces as placed on the bed, (code, solid), in placement
/// order. Placements whose code is not in `designed` are left out.
pub fn session_solids(designed: &Designed, session: &Session) -> Vec<(String, Solid)> {
    let pieces = by_code(designed);
    session
        .placements
        .iter()
        .filter_map(|p| pieces.get(p.code.as_str()).map(|d| (p.code.clone(), place_solid(d.printed().0, p))))
        .collect()
}

/// Down-facing faces no higher than this above the bed (mm) bridge without
/// support: the ceilings of the codes engraved into flat bottoms.
const BRIDGE_MM: f64 = 1.0;

/// Whether a solid, printed with its lowest point on the bed, needs support:
/// a face looking down (more than about 6° from vertical) higher above the
/// bed than a bridge. Base pieces and lying pillars stand on a flat bottom
/// and need none; pieces that follow the terrain underneath, and shells, do.
pub(crate) fn needs_support(s: &Solid) -> bool {
    let z0 = s.vertices.iter().map(|v| v[2]).fold(f64::INFINITY, f64::min);
    s.triangles.iter().any(|t| {
        let p = t.map(|v| s.vertices[v as usize]);
        let (u, w) = ([0, 1, 2].map(|k| p[1][k] - p[0][k]), [0, 1, 2].map(|k| p[2][k] - p[0][k]));
        let n = [u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]];
        let len = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
        len > 0.0 && n[2] < -0.1 * len && p.iter().map(|q| q[2]).fold(f64::INFINITY, f64::min) - z0 > BRIDGE_MM
    })
}

/// The PrusaSlicer settings stored in a session's 3MF, so that it opens and
/// slices as it is: the bed and height of the printer, the layer height and
/// infill of the estimate, no skirt (the margin is the printer's), and
/// support and a two-layer raft where a piece's bottom follows the terrain
/// (it touches the bed at a point, so it needs both to stand).
fn slicer_config(params: &PackParams, support: bool) -> String {
    let bed = crate::slicer::bed_shape(&params.bed);
    let on = |b: bool| if b { 1 } else { 0 };
    format!(
        "; Landscaper: settings of this print session\n; bed_shape = {bed}\n; max_print_height = {}\n\
         ; layer_height = {}\n; fill_density = {}%\n; skirts = 0\n; support_material = {}\n\
         ; support_material_auto = 1\n; raft_layers = {}\n{}",
        params.max_height_mm,
        params.layer_height_mm,
        (params.infill * 100.0).round(),
        on(support),
        if support { 2 } else { 0 },
        if params.elephant_foot_mm > 0.0 {
            format!("; elefant_foot_compensation = {}\n", params.elephant_foot_mm)
        } else {
            String::new()
        }
    )
}

/// The session's plate as a 3MF: one object per piece, named by its code,
/// with the session's material and colour, and the slicer settings
/// (`slicer_config`) in `Metadata/Slic3r_PE.config`.
pub fn session_3mf(designed: &Designed, session: &Session, params: &PackParams) -> Vec<u8> {
    let solids = session_solids(designed, session);
    let objects: Vec<(String, &Solid, [u8; 3], String)> =
        solids.iter().map(|(code, s)| (code.clone(), s, session.color, session.material.clone())).collect();
    let config = slicer_config(params, solids.iter().any(|(_, s)| needs_support(s)));
    threemf_bytes_with(&objects, &[("Metadata/Slic3r_PE.config", config.as_bytes())])
}

/// The session's plate as one binary STL (every piece a shell of it).
pub fn session_stl(designed: &Designed, session: &Session) -> Vec<u8> {
    let mut all = Solid { vertices: Vec::new(), triangles: Vec::new() };
    for (_, s) in session_solids(designed, session) {
        let off = all.vertices.len() as u32;
        all.vertices.extend(s.vertices);
        all.triangles.extend(s.triangles.into_iter().map(|t| t.map(|v| v + off)));
    }
    stl_bytes(&all, &session.file_stem)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn slugs() {
        assert_eq!(slug("PLA blue"), "pla-blue");
        assert_eq!(slug("  PLA / Grün (matt) "), "pla-gr-n-matt");
        assert_eq!(slug("---"), "material");
        assert_eq!(file_stem(3, "PETG"), "03-petg");
    }
}
