//! `OUT/segments.svg`: one panel per layer, stacked, with every piece filled,
//! outlined and labelled with its code, and each cut feature's grid drawn
//! faintly.
//! Units are model millimetres (north up).

use crate::geom::Pt;
use crate::search::Grid;
use crate::{FeatureGrid, Layer, LayerSummary, Piece, Segmented};
use geo::InteriorPoint;
use landscaper_geom::points_bbox;
use std::fmt::Write;

const PALETTE: [&str; 8] = ["#8dd3c7", "#ffffb3", "#bebada", "#fb8072", "#80b1d3", "#fdb462", "#b3de69", "#fccde5"];

/// Renders the pieces of every layer; the picture a user looks at to judge
/// the cut.
pub fn svg(layers: &[Layer], s: &Segmented) -> String {
    let pad = 10.0;
    let title = 12.0;
    let mut body = String::new();
    let mut y0 = 0.0;
    let mut width: f64 = 100.0;
    for (li, layer) in layers.iter().enumerate() {
        let Some(sum) = s.layers.get(li) else { continue };
        let pieces: Vec<_> = s.pieces.iter().filter(|p| p.layer == li).collect();
        let pts: Vec<Pt> = pieces
            .iter()
            .flat_map(|p| p.area.0.iter())
            .flat_map(|p| p.exterior().0.iter().map(|c| [c.x, c.y]))
            .collect();
        let Some(b) = points_bbox(pts.iter().copied()) else { continue };
        let lines: Vec<[Pt; 2]> = sum
            .grids
            .iter()
            .flat_map(|g| {
                let own: Vec<Pt> = pieces
                    .iter()
                    .filter(|p| p.feature == g.feature)
                    .flat_map(|p| p.area.0.iter())
                    .flat_map(|p| p.exterior().0.iter().map(|c| [c.x, c.y]))
                    .collect();
                grid_lines(&own, g, s.cell_mm)
            })
            .collect();
        let all: Vec<Pt> = pts.iter().copied().chain(lines.iter().flatten().copied()).collect();
        let b = points_bbox(all.iter().copied()).unwrap_or(b);
        let (w, h) = (b[1][0] - b[0][0], b[1][1] - b[0][1]);
        width = width.max(w + 2.0 * pad);
        let top = y0 + title + pad;
        let tx = |p: Pt| [p[0] - b[0][0] + pad, top + (b[1][1] - p[1])];
        let _ = writeln!(
            body,
            "<text x=\"{pad}\" y=\"{:.2}\" font-size=\"9\" font-family=\"sans-serif\">{} ({}): {} pieces, cost {:.3}, lower bound {:.3}, {}</text>",
            y0 + title,
            esc(&layer.name),
            esc(&layer.code),
            sum.pieces,
            sum.cost,
            sum.lower_bound,
            grids_caption(sum)
        );
        piece_paths(&mut body, &pieces, &tx);
        line_elements(&mut body, &lines, &tx);
        piece_codes(&mut body, &pieces, &tx);
        y0 = top + h + pad;
    }
    format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{width:.0}mm\" height=\"{y0:.0}mm\" viewBox=\"0 0 {width:.2} {y0:.2}\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n{body}</svg>\n"
    )
}

/// How many features the layer has and how they were cut.
fn grids_caption(sum: &LayerSummary) -> String {
    let f = if sum.features == 1 { "1 feature".to_string() } else { format!("{} features", sum.features) };
    match sum.grids.as_slice() {
        [] => format!("{f}, none cut"),
        [g] => format!("{f}, 1 cut on a grid at {:.1}°", g.rotation.to_degrees()),
        gs => format!("{f}, {} cut on their own grids", gs.len()),
    }
}

/// A feature's chosen grid's lines over its extent (the points `pts`) in
/// the grid frame, as segments in model mm.
fn grid_lines(pts: &[Pt], g: &FeatureGrid, l: f64) -> Vec<[Pt; 2]> {
    let grid = Grid { rotation: g.rotation, translation: g.translation, origin: g.grid_origin, cell_mm: l };
    let mut lines: Vec<[Pt; 2]> = Vec::new();
    let g: Vec<Pt> = pts.iter().map(|&p| grid.to_grid(p)).collect();
    if let Some(gb) = points_bbox(g.iter().copied()) {
        let (i0, i1) = ((gb[0][0] / l).floor() as i64, (gb[1][0] / l).ceil() as i64);
        let (j0, j1) = ((gb[0][1] / l).floor() as i64, (gb[1][1] / l).ceil() as i64);
        for i in i0..=i1 {
            let x = i as f64 * l;
            lines.push([[x, j0 as f64 * l], [x, j1 as f64 * l]]);
        }
        for j in j0..=j1 {
            let y = j as f64 * l;
            lines.push([[i0 as f64 * l, y], [i1 as f64 * l, y]]);
        }
        for ln in &mut lines {
            *ln = [grid.from_grid(ln[0]), grid.from_grid(ln[1])];
        }
    }
    lines
}

/// One filled and outlined `<path>` per piece, in the palette's colours
/// (`tx` maps model mm into the picture).
fn piece_paths(body: &mut String, pieces: &[&Piece], tx: &dyn Fn(Pt) -> Pt) {
    for (k, p) in pieces.iter().enumerate() {
        let mut d = String::new();
        for poly in &p.area.0 {
            for ring in std::iter::once(poly.exterior()).chain(poly.interiors()) {
                for (i, c) in ring.0.iter().enumerate() {
                    let q = tx([c.x, c.y]);
                    let _ = write!(d, "{}{:.3},{:.3} ", if i == 0 { "M" } else { "L" }, q[0], q[1]);
                }
                d.push_str("Z ");
            }
        }
        let _ = writeln!(
            body,
            "<path d=\"{d}\" fill=\"{}\" fill-rule=\"evenodd\" stroke=\"#333\" stroke-width=\"0.3\"/>",
            PALETTE[k % PALETTE.len()]
        );
    }
}

/// The grid lines, faint and dashed.
fn line_elements(body: &mut String, lines: &[[Pt; 2]], tx: &dyn Fn(Pt) -> Pt) {
    for ln in lines {
        let (a, c) = (tx(ln[0]), tx(ln[1]));
        let _ = writeln!(
            body,
            "<line x1=\"{:.3}\" y1=\"{:.3}\" x2=\"{:.3}\" y2=\"{:.3}\" stroke=\"#888\" stroke-width=\"0.3\" stroke-dasharray=\"2,2\" opacity=\"0.5\"/>",
            a[0], a[1], c[0], c[1]
        );
    }
}

/// Every piece's code at an interior point of its largest polygon.
fn piece_codes(body: &mut String, pieces: &[&Piece], tx: &dyn Fn(Pt) -> Pt) {
    for p in pieces {
        let biggest = p.area.0.iter().max_by(|a, b| {
            use geo::Area;
            a.unsigned_area().total_cmp(&b.unsigned_area())
        });
        if let Some(ip) = biggest.and_then(|g| g.interior_point()) {
            let q = tx([ip.x(), ip.y()]);
            let _ = writeln!(
                body,
                "<text x=\"{:.2}\" y=\"{:.2}\" font-size=\"5\" font-family=\"sans-serif\" text-anchor=\"middle\">{}</text>",
                q[0],
                q[1],
                esc(&p.code)
            );
        }
    }
}

/// Escapes text for XML.
fn esc(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}
