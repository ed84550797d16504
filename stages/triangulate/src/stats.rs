//! Measuring the mesh against the DEM, and what a regular grid would need.
//!
//! *Error*: every grid sample inside the region (inside or on a triangle) is
//! compared once with the plane of the first triangle that covers it.
//!
//! *Regular grid at the same error*: for each stride s = 1 ..= max_edge /
//! spacing (a regular grid is held to the same edge limit), the DEM is
//! subsampled every s samples and each cell split into two triangles along
//! its SW–NE diagonal; its max error is measured exactly on the same region
//! samples. The coarsest stride whose error does not exceed the mesh's max
//! error is reported, with 2 triangles per stride cell that holds a region
//! sample.

use landscaper_model::{HeightGrid, ProgressSink};
use rayon::prelude::*;

use crate::raster::{scan, Plane};
use crate::Mesh;

/// The figures [`measure`] computes.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Stats {
    /// Max vertical error (mm).
    pub max_error: f64,
    /// RMS vertical error (mm).
    pub rms_error: f64,
    /// Grid samples inside the region.
    pub samples: usize,
    /// Coarsest regular-grid stride at the same error.
    pub grid_stride: usize,
    /// Triangles of that regular grid.
    pub grid_triangles: usize,
}

/// Measures the mesh on every grid sample inside the region.
pub(crate) fn measure(mesh: &Mesh, g: &HeightGrid, max_edge: f64, progress: &dyn ProgressSink) -> Stats {
    progress.phase("triangulate: error", mesh.triangles.len() as u64);
    let mut inside = vec![false; g.z.len()];
    let mut err2 = vec![0.0f64; g.z.len()];
    let mut max_error: f64 = 0.0;
    for t in &mesh.triangles {
        let v = t.map(|k| mesh.vertices[k as usize]);
        let p = v.map(|q| [q[0], q[1]]);
        let Some(plane) = Plane::new(g, p, v.map(|q| q[2])) else {
            continue;
        };
        scan(g, p, |i, j| {
            let k = j * g.nx + i;
            if !inside[k] {
                inside[k] = true;
                let e = (plane.at(i, j) - g.z[k] as f64).abs();
                max_error = max_error.max(e);
                err2[k] = e * e;
            }
        });
    }
    progress.inc(mesh.triangles.len() as u64);
    // Summed row by row, then in row order: deterministic.
    let rows: Vec<(usize, f64)> = (0..g.ny)
        .into_par_iter()
        .map(|j| {
            let r = j * g.nx..(j + 1) * g.nx;
            (inside[r.clone()].iter().filter(|&&b| b).count(), err2[r].iter().sum())
        })
        .collect();
    let samples: usize = rows.iter().map(|r| r.0).sum();
    let sum2: f64 = rows.iter().map(|r| r.1).sum();
    let rms_error = if samples > 0 { (sum2 / samples as f64).sqrt() } else { 0.0 };

    let smax = ((max_edge / g.spacing).floor() as usize).clamp(1, 64).min(g.nx - 1).min(g.ny - 1).max(1);
    let mut grid_stride = 1;
    let mut grid_triangles = 2 * cells(g, &inside, 1);
    for s in 2..=smax {
        if grid_error(g, &inside, s) <= max_error + 1e-12 {
            grid_stride = s;
            grid_triangles = 2 * cells(g, &inside, s);
        }
    }
    Stats { max_error, rms_error, samples, grid_stride, grid_triangles }
}

/// The lower-left sub-grid node of the stride-`s` cell holding sample index `i`.
fn anchor(i: usize, s: usize, n: usize) -> usize {
    ((i / s) * s).min(n - 1 - s)
}

/// Max error of the stride-`s` regular grid on the region samples.
fn grid_error(g: &HeightGrid, inside: &[bool], s: usize) -> f64 {
    (0..g.ny)
        .into_par_iter()
        .map(|j| {
            let j0 = anchor(j, s, g.ny);
            let v = (j - j0) as f64 / s as f64;
            let mut worst: f64 = 0.0;
            for i in 0..g.nx {
                if !inside[j * g.nx + i] {
                    continue;
                }
                let i0 = anchor(i, s, g.nx);
                let u = (i - i0) as f64 / s as f64;
                let (z00, z10, z01, z11) = (g.at(i0, j0), g.at(i0 + s, j0), g.at(i0, j0 + s), g.at(i0 + s, j0 + s));
                let z = if u >= v {
                    z00 + u * (z10 - z00) + v * (z11 - z10)
                } else {
                    z00 + u * (z11 - z01) + v * (z01 - z00)
                };
                worst = worst.max((z - g.at(i, j)).abs());
            }
            worst
        })
        .collect::<Vec<f64>>()
        .into_iter()
        .fold(0.0, f64::max)
}

/// Stride-`s` cells that hold at least one region sample.
fn cells(g: &HeightGrid, inside: &[bool], s: usize) -> usize {
    let (cx, cy) = ((g.nx - 1).div_ceil(s), (g.ny - 1).div_ceil(s));
    let mut used = vec![false; cx.max(1) * cy.max(1)];
    for j in 0..g.ny {
        for i in 0..g.nx {
            if inside[j * g.nx + i] {
                // A sample on a cell line belongs to the cell above/right, except at the far edge.
                let (a, b) = ((i / s).min(cx - 1), (j / s).min(cy - 1));
                used[b * cx + a] = true;
            }
        }
    }
    used.iter().filter(|&&b| b).count()
}
