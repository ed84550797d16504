//! A picture of the assembled model: every piece where it sits, in its
//! material's colour, seen from the south-west and above, shaded, with a
//! z-buffer. A software rasteriser, so the picture is the same on every
//! machine; written as `OUT/preview.png`.

use landscaper_design::DesignedPiece;

use crate::PackError;

/// Longest side of the preview (pixels).
pub const PREVIEW_PX: u32 = 1600;

/// How the model is seen: the direction the camera looks in (degrees from
/// north, +y, towards east, +x: 45 = north-east, from the south-west) and
/// its elevation above the horizon.
const AZIMUTH_DEG: f64 = 45.0;
const ELEVATION_DEG: f64 = 35.0;

/// The light: from the north-west and above (the cartographic convention).
const LIGHT: [f64; 3] = [-0.5, 0.6, 0.62];

/// How bright a face turned away from the light still is.
const AMBIENT: f64 = 0.35;

/// A camera: model mm to screen (u right, v up) and depth (w, larger is farther).
struct Camera {
    c: f64,
    s: f64,
    ce: f64,
    se: f64,
}

impl Camera {
    fn new() -> Camera {
        let (a, e) = (AZIMUTH_DEG.to_radians(), ELEVATION_DEG.to_radians());
        Camera { c: a.cos(), s: a.sin(), ce: e.cos(), se: e.sin() }
    }

    /// `[u, v, w]` of a model point.
    fn project(&self, p: [f64; 3]) -> [f64; 3] {
        // Turn so the camera looks along +y1, then tilt down by the elevation.
        let x1 = p[0] * self.c - p[1] * self.s;
        let y1 = p[0] * self.s + p[1] * self.c;
        [x1, p[2] * self.ce + y1 * self.se, y1 * self.ce - p[2] * self.se]
    }

    /// The direction from the scene to the camera, in model coordinates.
    fn towards_camera(&self) -> [f64; 3] {
        [-self.s * self.ce, -self.c * self.ce, self.se]
    }
}

fn normalise(v: [f64; 3]) -> [f64; 3] {
    let l = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    if l > 0.0 {
        v.map(|c| c / l)
    } else {
        v
    }
}

/// Renders the assembled model (pillars included: they stand under their
/// shells) as PNG bytes, its longer side `max_px` pixels, on white.
pub fn preview_png(pieces: &[&DesignedPiece], max_px: u32) -> Result<Vec<u8>, PackError> {
    let cam = Camera::new();
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    for piece in pieces {
        for &v in &piece.solid.vertices {
            let q = cam.project(v);
            for k in 0..2 {
                lo[k] = lo[k].min(q[k]);
                hi[k] = hi[k].max(q[k]);
            }
        }
    }
    if !lo[0].is_finite() {
        return Err(PackError::Render("there is no piece to draw".into()));
    }
    let margin = 0.03 * (hi[0] - lo[0]).max(hi[1] - lo[1]).max(1e-9);
    let (ext_u, ext_v) = (hi[0] - lo[0] + 2.0 * margin, hi[1] - lo[1] + 2.0 * margin);
    let scale = max_px.max(16) as f64 / ext_u.max(ext_v);
    let (w, h) = ((ext_u * scale).ceil() as usize, (ext_v * scale).ceil() as usize);
    let mut depth = vec![f64::INFINITY; w * h];
    let mut rgba = vec![255u8; w * h * 4];
    let light = normalise(LIGHT);
    let eye = cam.towards_camera();
    let to_px = |q: [f64; 3]| [(q[0] - lo[0] + margin) * scale, (hi[1] + margin - q[1]) * scale, q[2]];
    for piece in pieces {
        for t in &piece.solid.triangles {
            let p = t.map(|i| piece.solid.vertices[i as usize]);
            let e1 = [p[1][0] - p[0][0], p[1][1] - p[0][1], p[1][2] - p[0][2]];
            let e2 = [p[2][0] - p[0][0], p[2][1] - p[0][1], p[2][2] - p[0][2]];
            let n = normalise([
                e1[1] * e2[2] - e1[2] * e2[1],
                e1[2] * e2[0] - e1[0] * e2[2],
                e1[0] * e2[1] - e1[1] * e2[0],
            ]);
            // Closed, outward solids: a face turned away is hidden behind the front ones.
            if n[0] * eye[0] + n[1] * eye[1] + n[2] * eye[2] <= 0.0 {
                continue;
            }
            let shade = AMBIENT + (1.0 - AMBIENT) * (n[0] * light[0] + n[1] * light[1] + n[2] * light[2]).max(0.0);
            let colour = piece.color.map(|c| (c as f64 * shade).round().clamp(0.0, 255.0) as u8);
            let s = p.map(|v| to_px(cam.project(v)));
            fill(&s, w, h, &mut depth, |i| {
                rgba[4 * i..4 * i + 3].copy_from_slice(&colour);
            });
        }
    }
    let size = resvg::tiny_skia::IntSize::from_wh(w as u32, h as u32)
        .ok_or_else(|| PackError::Render(format!("cannot make a {w} × {h} pixel image")))?;
    let pixmap = resvg::tiny_skia::Pixmap::from_vec(rgba, size)
        .ok_or_else(|| PackError::Render(format!("cannot make a {w} × {h} pixel image")))?;
    pixmap.encode_png().map_err(|e| PackError::Render(e.to_string()))
}

/// Calls `put` for every pixel (index) whose centre is inside the screen
/// triangle `s` (`[x, y, depth]`, pixels) and nearer than `depth` holds there.
fn fill(s: &[[f64; 3]; 3], w: usize, h: usize, depth: &mut [f64], mut put: impl FnMut(usize)) {
    let area = (s[1][0] - s[0][0]) * (s[2][1] - s[0][1]) - (s[2][0] - s[0][0]) * (s[1][1] - s[0][1]);
    if area.abs() < 1e-12 {
        return;
    }
    let min = |k: usize| s[0][k].min(s[1][k]).min(s[2][k]);
    let max = |k: usize| s[0][k].max(s[1][k]).max(s[2][k]);
    let (x0, x1) = ((min(0) - 0.5).ceil().max(0.0) as usize, ((max(0) - 0.5).floor() as i64).min(w as i64 - 1));
    let (y0, y1) = ((min(1) - 0.5).ceil().max(0.0) as usize, ((max(1) - 0.5).floor() as i64).min(h as i64 - 1));
    for y in y0 as i64..=y1 {
        for x in x0 as i64..=x1 {
            let (px, py) = (x as f64 + 0.5, y as f64 + 0.5);
            let l1 = ((px - s[0][0]) * (s[2][1] - s[0][1]) - (s[2][0] - s[0][0]) * (py - s[0][1])) / area;
            let l2 = ((s[1][0] - s[0][0]) * (py - s[0][1]) - (px - s[0][0]) * (s[1][1] - s[0][1])) / area;
            let l0 = 1.0 - l1 - l2;
            if l0 < 0.0 || l1 < 0.0 || l2 < 0.0 {
                continue;
            }
            let z = l0 * s[0][2] + l1 * s[1][2] + l2 * s[2][2];
            let i = y as usize * w + x as usize;
            if z < depth[i] {
                depth[i] = z;
                put(i);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_camera_is_south_west_of_the_model_and_above_it() {
        let cam = Camera::new();
        let e = cam.towards_camera();
        assert!(e[0] < 0.0 && e[1] < 0.0 && e[2] > 0.0, "{e:?}");
        // North-east is farther, higher up is higher on the screen, south-east is to the right.
        assert!(cam.project([1.0, 1.0, 0.0])[2] > cam.project([0.0, 0.0, 0.0])[2]);
        assert!(cam.project([0.0, 0.0, 1.0])[1] > 0.0);
        assert!(cam.project([1.0, -1.0, 0.0])[0] > 0.0);
    }

    #[test]
    fn a_triangle_fills_the_pixels_inside_it_once_nearest_first() {
        let (w, h) = (10, 10);
        let mut depth = vec![f64::INFINITY; w * h];
        let mut hits = 0;
        fill(&[[0.0, 0.0, 5.0], [10.2, 0.0, 5.0], [0.0, 10.2, 5.0]], w, h, &mut depth, |_| hits += 1);
        assert_eq!(hits, 55, "pixel centres below the diagonal");
        // Behind: nothing; in front: the same pixels again.
        let mut again = 0;
        fill(&[[0.0, 0.0, 9.0], [10.2, 0.0, 9.0], [0.0, 10.2, 9.0]], w, h, &mut depth, |_| again += 1);
        assert_eq!(again, 0);
        fill(&[[0.0, 10.2, 1.0], [10.2, 0.0, 1.0], [0.0, 0.0, 1.0]], w, h, &mut depth, |_| again += 1);
        assert_eq!(again, 55);
    }
}
