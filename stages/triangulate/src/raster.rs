//! Which DEM grid samples lie in a triangle, and the plane through it.

use landscaper_model::HeightGrid;

/// Tolerance (in grid cells) for counting a sample on a triangle's edge as inside.
const EPS: f64 = 1e-9;

/// Calls `f(i, j)` for every grid sample inside or on the triangle `p`
/// (model mm). Samples on a shared edge are visited for both triangles.
pub(crate) fn scan(g: &HeightGrid, p: [[f64; 2]; 3], mut f: impl FnMut(usize, usize)) {
    let uv = p.map(|q| [(q[0] - g.origin[0]) / g.spacing, (q[1] - g.origin[1]) / g.spacing]);
    let vmin = uv.iter().map(|q| q[1]).fold(f64::INFINITY, f64::min);
    let vmax = uv.iter().map(|q| q[1]).fold(f64::NEG_INFINITY, f64::max);
    if !(vmin.is_finite() && vmax.is_finite()) {
        return;
    }
    let j0 = (vmin - EPS).ceil().max(0.0);
    let j1 = (vmax + EPS).floor().min((g.ny - 1) as f64);
    if j0 > j1 {
        return;
    }
    for j in j0 as usize..=j1 as usize {
        let v = j as f64;
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for k in 0..3 {
            let [a, b] = [uv[k], uv[(k + 1) % 3]];
            let (va, vb) = (a[1], b[1]);
            if (va - vb).abs() <= EPS {
                if (v - va).abs() <= EPS {
                    lo = lo.min(a[0].min(b[0]));
                    hi = hi.max(a[0].max(b[0]));
                }
                continue;
            }
            let (vl, vh) = if va < vb { (va, vb) } else { (vb, va) };
            if v < vl - EPS || v > vh + EPS {
                continue;
            }
            let t = ((v - va) / (vb - va)).clamp(0.0, 1.0);
            let u = a[0] + t * (b[0] - a[0]);
            lo = lo.min(u);
            hi = hi.max(u);
        }
        if lo > hi {
            continue;
        }
        let i0 = (lo - EPS).ceil().max(0.0);
        let i1 = (hi + EPS).floor().min((g.nx - 1) as f64);
        if i0 > i1 {
            continue;
        }
        for i in i0 as usize..=i1 as usize {
            f(i, j);
        }
    }
}

/// The plane through three points (x, y, z in model mm), evaluated at grid samples.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Plane {
    u0: f64,
    v0: f64,
    z0: f64,
    a: f64,
    b: f64,
}

impl Plane {
    /// The plane through `p` (positions) with heights `z`; `None` if the triangle is degenerate.
    pub fn new(g: &HeightGrid, p: [[f64; 2]; 3], z: [f64; 3]) -> Option<Plane> {
        let uv = p.map(|q| [(q[0] - g.origin[0]) / g.spacing, (q[1] - g.origin[1]) / g.spacing]);
        let (du1, dv1, dz1) = (uv[1][0] - uv[0][0], uv[1][1] - uv[0][1], z[1] - z[0]);
        let (du2, dv2, dz2) = (uv[2][0] - uv[0][0], uv[2][1] - uv[0][1], z[2] - z[0]);
        let det = du1 * dv2 - du2 * dv1;
        if det == 0.0 || !det.is_finite() {
            return None;
        }
        Some(Plane {
            u0: uv[0][0],
            v0: uv[0][1],
            z0: z[0],
            a: (dz1 * dv2 - dz2 * dv1) / det,
            b: (du1 * dz2 - du2 * dz1) / det,
        })
    }

    /// The plane's height at grid sample (i, j).
    #[inline]
    pub fn at(&self, i: usize, j: usize) -> f64 {
        self.z0 + self.a * (i as f64 - self.u0) + self.b * (j as f64 - self.v0)
    }
}

/// Model position of grid sample (i, j).
#[inline]
pub(crate) fn sample_pos(g: &HeightGrid, i: usize, j: usize) -> [f64; 2] {
    [g.origin[0] + i as f64 * g.spacing, g.origin[1] + j as f64 * g.spacing]
}
