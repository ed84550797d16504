//! The plate: the printable area of the bed (the bed less the margin) and
//! the occupancy raster over it, shared by the packing (`place.rs`) and its
//! exact checks (`verify.rs`).

use landscaper_model::config::Bed;

use crate::raster::Grid;
use crate::PackParams;
use landscaper_geom::Pt;

/// Slack of the exact fit tests (mm).
pub(crate) const TOL: f64 = 1e-6;

/// The printable area (the bed less the margin) in bed coordinates, and the
/// raster over it.
#[derive(Clone, Debug)]
pub(crate) struct Plate {
    /// Rectangle `[x0, y0, width, depth]` or circle `[cx, cy, radius]`.
    pub area: Printable,
    /// Bed coordinates of the raster's corner.
    pub g0: Pt,
    /// Raster columns and rows.
    pub n: [u32; 2],
    /// Cell size (mm).
    pub c: f64,
    /// Half the spacing (mm).
    pub r: f64,
    /// The spacing (mm).
    pub spacing: f64,
}

/// The printable area.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Printable {
    /// Corner `(x0, y0)`, width and depth (mm).
    Rect(f64, f64, f64, f64),
    /// Centre `(cx, cy)` and radius (mm).
    Circle(f64, f64, f64),
}

impl Plate {
    /// The plate of the parameters.
    pub fn new(p: &PackParams) -> Plate {
        let (c, r) = (p.grid_mm, p.spacing_mm / 2.0);
        let m = p.margin_mm;
        let (area, span) = match p.bed {
            Bed::Rectangle([w, d]) => (Printable::Rect(m, m, w - 2.0 * m, d - 2.0 * m), [w - 2.0 * m, d - 2.0 * m]),
            Bed::Circle(dia) => {
                let rad = dia / 2.0 - m;
                (Printable::Circle(dia / 2.0, dia / 2.0, rad), [2.0 * rad, 2.0 * rad])
            }
        };
        let g0 = [m - r, m - r];
        let n = span.map(|s| ((s + 2.0 * r) / c).ceil() as u32 + 2);
        Plate { area, g0, n, c, r, spacing: p.spacing_mm }
    }

    /// The printable extent `[width, depth]` (a circle's diameter twice).
    pub(crate) fn span(&self) -> Pt {
        match self.area {
            Printable::Rect(_, _, w, d) => [w, d],
            Printable::Circle(_, _, rad) => [2.0 * rad, 2.0 * rad],
        }
    }

    /// An empty plate's grid: for a circle the cells no piece can touch
    /// (entirely outside the circle grown by half the spacing) are occupied.
    pub fn grid(&self) -> Grid {
        let mut g = Grid::new(self.n[0], self.n[1]);
        if let Printable::Circle(cx, cy, rad) = self.area {
            let big = rad + self.r;
            for j in 0..self.n[1] {
                for i in 0..self.n[0] {
                    let (x0, y0) = (self.g0[0] + i as f64 * self.c, self.g0[1] + j as f64 * self.c);
                    let dx = (cx - cx.clamp(x0, x0 + self.c)).abs();
                    let dy = (cy - cy.clamp(y0, y0 + self.c)).abs();
                    if dx.hypot(dy) > big {
                        g.set(i, j);
                    }
                }
            }
            g.refresh();
        }
        g
    }
}
