//! The exhaustive search over grid configurations (paper section 5.1.2).

use crate::cost::{self, Prepared};
use crate::geom::{Pt, Rings};
use landscaper_geom::{points_bbox, Rot};
use landscaper_model::ProgressSink;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// A placed grid: rotation `r` about the model origin, then cells of side
/// `cell_mm` whose lines pass through `origin + (k + t)·cell_mm` in the rotated
/// frame (`origin` is the lower-left corner of the layer's bounding box in the
/// rotated frame, so `r = 0, t = 0` is the plain grid starting at the layer's
/// corner).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Grid {
    /// Rotation of the grid in radians, counter-clockwise.
    pub rotation: f64,
    /// Translation in cell units, each in `[0, 1)`.
    pub translation: [f64; 2],
    /// Lower-left corner of the layer's bounding box in the rotated frame, mm.
    pub origin: [f64; 2],
    /// Cell side in mm.
    pub cell_mm: f64,
}

impl Grid {
    /// Model mm to grid mm: cell `(i, j)` is `[i·L, (i+1)·L) × [j·L, (j+1)·L)`.
    pub fn to_grid(&self, p: Pt) -> Pt {
        let q = Rot::radians(self.rotation).inverse(p);
        [
            q[0] - self.origin[0] - self.translation[0] * self.cell_mm,
            q[1] - self.origin[1] - self.translation[1] * self.cell_mm,
        ]
    }
    /// Grid mm back to model mm.
    pub fn from_grid(&self, q: Pt) -> Pt {
        let p = [
            q[0] + self.origin[0] + self.translation[0] * self.cell_mm,
            q[1] + self.origin[1] + self.translation[1] * self.cell_mm,
        ];
        Rot::radians(self.rotation).apply(p)
    }
}

/// The searched rotations: `k·(π/2)/d` for `k = 0..d`, in `[0, π/2)` (a
/// square grid turned by π/2 is the same grid, but θ and π/2 − θ cut a shape
/// that is not mirror-symmetric differently). `d = 18` is every 5°.
pub fn rotations(d: u32) -> Vec<f64> {
    let d = d.max(1);
    (0..d).map(|k| (k as f64 * 90.0 / d as f64).to_radians()).collect()
}

/// The outcome of the search.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Best {
    /// The chosen grid.
    pub grid: Grid,
    /// Its cost as evaluated by the search.
    pub cost: f64,
    /// The cost of the untransformed grid (`r = 0, t = 0`).
    pub plain_cost: f64,
    /// Configurations evaluated.
    pub configurations: usize,
}

/// Prepares the layer in cell units for one rotation.
pub(crate) fn prepare(polys: &[Rings], rotation: f64, cell: f64) -> (Prepared, Pt) {
    let rot = Rot::radians(rotation);
    let rotated: Vec<Rings> =
        polys.iter().map(|p| p.iter().map(|r| r.iter().map(|&q| rot.inverse(q)).collect()).collect()).collect();
    let b = points_bbox(rotated.iter().flatten().flatten().copied()).unwrap_or([[0.0; 2]; 2]);
    let o = b[0];
    let polys: Vec<Rings> = rotated
        .into_iter()
        .map(|p| {
            p.into_iter()
                .map(|r| r.into_iter().map(|q| [(q[0] - o[0]) / cell, (q[1] - o[1]) / cell]).collect())
                .collect()
        })
        .collect();
    let ring_area =
        polys.iter().map(|p: &Rings| p.iter().map(|r| 0.5 * crate::geom::ring_area2(r)).collect()).collect();
    let bb = points_bbox(polys.iter().flatten().flatten().copied()).unwrap_or([[0.0; 2]; 2]);
    (Prepared { polys, ring_area, bbox: bb }, o)
}

/// Evaluates all `d·m²` configurations in parallel and returns the cheapest
/// (ties go to the earlier configuration; configuration 0 is the plain grid).
pub(crate) fn search(polys: &[Rings], cell: f64, d: u32, m: u32, progress: &dyn ProgressSink) -> Best {
    let rots = rotations(d);
    let m = m.max(1) as usize;
    let prepared: Vec<(Prepared, Pt)> = rots.par_iter().map(|&r| prepare(polys, r, cell)).collect();
    let n = rots.len() * m * m;
    let costs: Vec<f64> = (0..n)
        .into_par_iter()
        .map(|idx| {
            let (k, a, b) = (idx / (m * m), (idx / m) % m, idx % m);
            let t = [a as f64 / m as f64, b as f64 / m as f64];
            let c = cost::cost(&prepared[k].0, t).cost;
            progress.inc(1);
            c
        })
        .collect();
    let mut best = 0;
    for (i, c) in costs.iter().enumerate() {
        if c.total_cmp(&costs[best]).is_lt() {
            best = i;
        }
    }
    let (k, a, b) = (best / (m * m), (best / m) % m, best % m);
    Best {
        grid: Grid {
            rotation: rots[k],
            translation: [a as f64 / m as f64, b as f64 / m as f64],
            origin: prepared[k].1,
            cell_mm: cell,
        },
        cost: costs[best],
        plain_cost: costs[0],
        configurations: n,
    }
}
