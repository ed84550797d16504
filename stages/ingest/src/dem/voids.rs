//! Filling enclosed nodata voids.

use rayon::prelude::*;

use super::Raster;

/// Upper bound of (void pixels x boundary samples) work per void; beyond it
/// the boundary is thinned evenly so that huge voids stay fast.
const WORK_PER_VOID: usize = 200_000_000;

/// Pixel states during labelling.
const VALID: u8 = 0;
const VOID: u8 = 1;
const OUTSIDE: u8 = 2;
const ENCLOSED: u8 = 3;

/// One enclosed void: its pixels and the valid pixels around it.
struct Void {
    pixels: Vec<u32>,
    boundary: Vec<u32>,
}

/// Fills the enclosed nodata voids of a raster; returns the number of
/// pixels filled.
///
/// **Policy.** A void is a 4-connected set of NaN pixels. Voids that touch
/// the raster border are left as NaN: they are usually "outside the data"
/// (sea masks, the edge of a warped raster, a missing neighbour tile) rather
/// than holes, and extrapolating over them would invent terrain. Every other
/// void is filled completely by inverse-distance weighting (power 2) of the
/// valid pixels that are 8-adjacent to it (its boundary). For very large
/// voids, when pixels x boundary exceeds 2e8, the boundary is thinned evenly
/// to bound the time. Distances are in pixel units (for geographic rasters
/// this ignores the east-west shrinking, which is harmless at this scale).
///
/// Each filled value depends only on the original valid pixels, so the
/// result is deterministic and independent of the thread count. Runs in
/// O(pixels) for the labelling plus the IDW work, parallel over voids and
/// pixels with rayon. Panics if `r.data.len() != r.width * r.height`.
pub fn fill_voids(r: &mut Raster) -> usize {
    let (w, h) = (r.width, r.height);
    assert_eq!(r.data.len(), w * h, "raster data size mismatch");
    if w == 0 || h == 0 || w * h > u32::MAX as usize {
        return 0;
    }
    let voids = enclosed_voids(&r.data, w, h);
    let filled = interpolate(&voids, &r.data, w);
    let mut count = 0;
    for (v, vals) in voids.iter().zip(filled) {
        for (&p, val) in v.pixels.iter().zip(vals) {
            r.data[p as usize] = val;
            count += 1;
        }
    }
    count
}

/// The voids of a `w` × `h` raster that do not touch its border, in the
/// order of their first pixel.
fn enclosed_voids(data: &[f32], w: usize, h: usize) -> Vec<Void> {
    let mut state: Vec<u8> = data.iter().map(|v| if v.is_nan() { VOID } else { VALID }).collect();
    let mut stack: Vec<u32> = Vec::new();
    // 1. Everything 4-connected to a border void is outside.
    let border = (0..w).flat_map(|c| [c, (h - 1) * w + c]).chain((0..h).flat_map(|row| [row * w, row * w + w - 1]));
    for i in border {
        if state[i] == VOID {
            state[i] = OUTSIDE;
            stack.push(i as u32);
            flood(&mut state, w, h, &mut stack, OUTSIDE, |_| {});
        }
    }
    // 2. The remaining voids are enclosed.
    let mut voids = Vec::new();
    for start in 0..w * h {
        if state[start] != VOID {
            continue;
        }
        let mut pixels = vec![start as u32];
        state[start] = ENCLOSED;
        stack.push(start as u32);
        flood(&mut state, w, h, &mut stack, ENCLOSED, |p| pixels.push(p));
        pixels.sort_unstable();
        let boundary = boundary(&pixels, &state, w, h);
        voids.push(Void { pixels, boundary });
    }
    voids
}

/// The valid pixels 8-adjacent to a void's (sorted) pixels, sorted and
/// deduplicated.
fn boundary(pixels: &[u32], state: &[u8], w: usize, h: usize) -> Vec<u32> {
    let mut boundary = Vec::new();
    for &p in pixels {
        let (c, row) = (p as usize % w, p as usize / w);
        for dr in -1i64..=1 {
            for dc in -1i64..=1 {
                let (nc, nr) = (c as i64 + dc, row as i64 + dr);
                if nc < 0 || nr < 0 || nc >= w as i64 || nr >= h as i64 {
                    continue;
                }
                let q = nr as usize * w + nc as usize;
                if state[q] == VALID {
                    boundary.push(q as u32);
                }
            }
        }
    }
    boundary.sort_unstable();
    boundary.dedup();
    boundary
}

/// The inverse-distance-weighted value of every pixel of every void, from
/// its (possibly thinned) boundary.
fn interpolate(voids: &[Void], data: &[f32], w: usize) -> Vec<Vec<f32>> {
    voids
        .par_iter()
        .map(|v| {
            let stride = (v.pixels.len() * v.boundary.len()).div_ceil(WORK_PER_VOID).max(1);
            let pts: Vec<(f64, f64, f64)> = v
                .boundary
                .iter()
                .step_by(stride)
                .map(|&q| {
                    let q = q as usize;
                    ((q % w) as f64, (q / w) as f64, data[q] as f64)
                })
                .collect();
            v.pixels
                .par_iter()
                .map(|&p| {
                    let (c, row) = ((p as usize % w) as f64, (p as usize / w) as f64);
                    let (mut num, mut den) = (0.0f64, 0.0f64);
                    for &(x, y, z) in &pts {
                        let d2 = (x - c) * (x - c) + (y - row) * (y - row);
                        let wgt = 1.0 / d2;
                        num += wgt * z;
                        den += wgt;
                    }
                    (num / den) as f32
                })
                .collect()
        })
        .collect()
}

/// Depth-first flood over 4-neighbours in state [`VOID`], marking them
/// `mark` and reporting each newly marked pixel to `visit`.
fn flood(state: &mut [u8], w: usize, h: usize, stack: &mut Vec<u32>, mark: u8, mut visit: impl FnMut(u32)) {
    while let Some(p) = stack.pop() {
        let p = p as usize;
        let (c, row) = (p % w, p / w);
        let mut push = |q: usize, stack: &mut Vec<u32>| {
            if state[q] == VOID {
                state[q] = mark;
                stack.push(q as u32);
                visit(q as u32);
            }
        };
        if c > 0 {
            push(p - 1, stack);
        }
        if c + 1 < w {
            push(p + 1, stack);
        }
        if row > 0 {
            push(p - w, stack);
        }
        if row + 1 < h {
            push(p + w, stack);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dem::GeoTransform;
    use crate::proj::Crs;

    fn raster(w: usize, h: usize, data: Vec<f32>) -> Raster {
        Raster {
            width: w,
            height: h,
            data,
            transform: GeoTransform { origin_x: 0.0, origin_y: 0.0, dx: 1.0, dy: -1.0 },
            crs: Crs::Geographic,
            source: "t".into(),
        }
    }

    #[test]
    fn fills_enclosed_keeps_border() {
        let n = f32::NAN;
        #[rustfmt::skip]
        let mut r = raster(5, 4, vec![
            n,   1.0, 1.0, 1.0, 1.0,
            1.0, 1.0, n,   n,   1.0,
            1.0, 1.0, n,   1.0, 1.0,
            1.0, 1.0, 1.0, 1.0, n,
        ]);
        assert_eq!(fill_voids(&mut r), 3);
        assert!(r.get(0, 0).is_nan() && r.get(4, 3).is_nan());
        assert_eq!(r.get(2, 1), 1.0);
        assert_eq!(r.nodata_count(), 2);
    }

    #[test]
    fn plane_is_reproduced_roughly() {
        let (w, h) = (20, 20);
        let mut data: Vec<f32> = (0..w * h).map(|i| (i % w) as f32 * 2.0).collect();
        for row in 5..15 {
            for c in 5..15 {
                data[row * w + c] = f32::NAN;
            }
        }
        let mut r = raster(w, h, data);
        assert_eq!(fill_voids(&mut r), 100);
        // IDW of a symmetric boundary of a linear ramp: exact on the centre line.
        for row in 5..15 {
            for c in 5..15 {
                let v = r.get(c, row);
                assert!(v > 8.0 && v < 30.0, "{v}");
            }
        }
        assert_eq!(r.nodata_count(), 0);
    }
}
