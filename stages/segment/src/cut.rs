//! Cutting a layer by the chosen grid into its pieces (the connected
//! components inside each cell), and finding which pieces share a cut.
//!
//! The layer is moved into the grid frame (cells are `[i·L, (i+1)·L) × …`)
//! and sliced by all grid lines at once with i_overlay's `slice_by` on the
//! 64-bit integer engine (its snapping is finer than f64 at model scale, so
//! the pieces tile the layer to rounding). Each resulting shape lies in one
//! cell; its centroid tells which (a centroid of a set inside a convex cell
//! is inside the cell).

use landscaper_geom::points_bbox;

use crate::geom::{centroid, rings_area, Pt, Rings};
use crate::search::Grid;
use i_overlay::core::fill_rule::FillRule;
use i_overlay::float::slice::FloatSlice;
use std::collections::BTreeMap;

/// One piece straight from the cut, in the grid frame (mm).
#[derive(Clone, Debug)]
pub(crate) struct RawPiece {
    /// The cell it lies in.
    pub cell: [i32; 2],
    /// Its outline: outer ring then holes.
    pub rings: Rings,
    /// Area in mm².
    pub area: f64,
}

/// Cuts polygons given in model mm by the grid; pieces in the grid frame,
/// sorted by cell, then by decreasing area.
pub(crate) fn cut(polys: &[Rings], grid: &Grid) -> Vec<RawPiece> {
    let shapes: Vec<Rings> =
        polys.iter().map(|p| p.iter().map(|r| r.iter().map(|&q| grid.to_grid(q)).collect()).collect()).collect();
    let Some(b) = points_bbox(shapes.iter().flatten().flatten().copied()) else {
        return Vec::new();
    };
    let l = grid.cell_mm;
    let mut lines: Vec<Vec<Pt>> = Vec::new();
    let pad = l;
    for ax in 0..2 {
        let mut k = (b[0][ax] / l).floor() as i64;
        while (k as f64) * l < b[1][ax] {
            let g = k as f64 * l;
            if g > b[0][ax] {
                let (lo, hi) = (b[0][1 - ax] - pad, b[1][1 - ax] + pad);
                lines.push(if ax == 0 { vec![[g, lo], [g, hi]] } else { vec![[lo, g], [hi, g]] });
            }
            k += 1;
        }
    }
    let sliced: Vec<Rings> =
        if lines.is_empty() { shapes } else { shapes.slice_by_as::<i64>(&lines, FillRule::NonZero) };
    let mut out: Vec<RawPiece> = sliced
        .into_iter()
        .filter(|r| !r.is_empty())
        .map(|rings| {
            let c = centroid(&rings);
            let area = rings_area(&rings);
            RawPiece { cell: [(c[0] / l).floor() as i32, (c[1] / l).floor() as i32], rings, area }
        })
        .filter(|p| p.area > 0.0)
        .collect();
    out.sort_by(|a, b| {
        a.cell.cmp(&b.cell).then(b.area.total_cmp(&a.area)).then_with(|| {
            let (ca, cb) = (centroid(&a.rings), centroid(&b.rings));
            ca[0].total_cmp(&cb[0]).then(ca[1].total_cmp(&cb[1]))
        })
    });
    out
}

/// A stretch `(lo, hi)` of a grid line on the boundary of a piece.
type Interval = (f64, f64, usize);

/// Pairs of pieces (`a < b`) that share a stretch of a grid line of positive
/// length, in ascending order. `cell_mm` is the cell side.
pub(crate) fn adjacency(pieces: &[RawPiece], cell_mm: f64) -> Vec<(usize, usize)> {
    let tol = 1e-7 * cell_mm.max(1.0);
    // (axis, line index) -> intervals (lo, hi, piece).
    let mut on_line: BTreeMap<(u8, i64), Vec<Interval>> = BTreeMap::new();
    for (pi, p) in pieces.iter().enumerate() {
        for r in &p.rings {
            let n = r.len();
            for k in 0..n {
                let (a, b) = (r[k], r[(k + 1) % n]);
                for ax in 0..2 {
                    let g = (a[ax] / cell_mm).round();
                    let gl = g * cell_mm;
                    if (a[ax] - gl).abs() < tol && (b[ax] - gl).abs() < tol {
                        let o = 1 - ax;
                        let (lo, hi) = (a[o].min(b[o]), a[o].max(b[o]));
                        if hi - lo > tol {
                            on_line.entry((ax as u8, g as i64)).or_default().push((lo, hi, pi));
                        }
                    }
                }
            }
        }
    }
    let mut pairs = Vec::new();
    for (_, mut iv) in on_line {
        iv.sort_by(|x, y| x.0.total_cmp(&y.0).then(x.2.cmp(&y.2)));
        for i in 0..iv.len() {
            let (_, hi, p) = iv[i];
            for &(lo2, hi2, q) in &iv[i + 1..] {
                if lo2 >= hi - tol {
                    break;
                }
                if q != p && hi.min(hi2) - lo2 > tol {
                    pairs.push((p.min(q), p.max(q)));
                }
            }
        }
    }
    pairs.sort_unstable();
    pairs.dedup();
    pairs
}
