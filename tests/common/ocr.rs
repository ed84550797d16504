//! Reading engraved codes as a user does, by an independent reader: a
//! height image of a piece's bottom seen from below (the lowest surface at
//! each point), its letters where the bottom steps up into the piece, read
//! by tesseract (Debian's `tesseract-ocr`).

use std::path::Path;
use std::process::Command;

use landscaper_design::{Engraving, Solid};

/// Pixels per letter height: tesseract reads capitals of 20–40 px best.
const PX_PER_LETTER: f64 = 32.0;

/// Below this (of 255) a guide pixel is black: the codes are black on a
/// white halo, the pieces' colours and outlines lighter.
const BLACK: f64 = 110.0;

/// A grey image, row-major, top row first.
pub struct Grey {
    pub w: usize,
    pub h: usize,
    pub px: Vec<u8>,
}

impl Grey {
    /// Writes a binary PGM, which tesseract (leptonica) reads.
    pub fn write_pgm(&self, path: &Path) {
        let mut out = format!("P5\n{} {}\n255\n", self.w, self.h).into_bytes();
        out.extend(&self.px);
        std::fs::write(path, out).unwrap();
    }
}

/// The letters on `solid`'s bottom where `e` says they are, black on white,
/// turned to read left to right: a pixel is black where the bottom lies at
/// least half of `depth_mm` deeper into the piece than around it. Around it
/// is a grey-scale opening (or, for depths into the piece, closing) with a
/// window wider than the strokes, exact on planes: of the bottom's height
/// where the bottom is flat (base pieces, plates), else of the piece's
/// thickness (a layer piece's bottom and top follow the terrain together).
pub fn bottom_image(solid: &Solid, e: &Engraving, depth_mm: f64) -> Grey {
    bottom_image_over(solid, e, depth_mm, None)
}

/// [`bottom_image`] of a piece whose bottom, without the code, is the
/// surface `reference` (a layer piece draped on the terrain: the terrain
/// less its indent), where the letters are wherever the bottom lies above
/// it; an even thickness cannot tell them where trees stand on the top.
pub fn bottom_image_over(
    solid: &Solid,
    e: &Engraving,
    depth_mm: f64,
    reference: Option<&dyn Fn(f64, f64) -> f64>,
) -> Grey {
    let s = PX_PER_LETTER / e.height_mm; // px per mm
    let n = e.lines.len() as f64;
    let widest = e.lines.iter().map(|l| landscaper_geom::text_width(l, e.height_mm, e.stroke_mm)).fold(0.0, f64::max);
    let margin = 0.3 * e.height_mm;
    let (half_w, half_h) = (widest / 2.0 + margin, e.height_mm * (0.5 + 0.75 * (n - 1.0)) + margin);
    let (w, h) = ((2.0 * half_w * s).ceil() as usize, (2.0 * half_h * s).ceil() as usize);
    let [bottom, top] = surfaces(solid, e, [half_w, half_h], s, [w, h]);
    let r = ((1.25 * e.stroke_mm * s).ceil() as usize).max(2);
    let finite = || bottom.iter().copied().filter(|v| v.is_finite());
    let range = finite().fold(f64::NEG_INFINITY, f64::max) - finite().fold(f64::INFINITY, f64::min);
    // How far into the piece each pixel's bottom lies beyond its surroundings.
    let into: Vec<f64> = if range <= depth_mm * 1.01 {
        let open = filter(&filter(&bottom, w, h, r, f64::min), w, h, r, f64::max);
        bottom.iter().zip(&open).map(|(a, b)| a - b).collect()
    } else if let Some(reference) = reference {
        let (sn, cs) = e.angle_deg.to_radians().sin_cos();
        (0..w * h)
            .map(|k| {
                // The pixel's centre in the model (the inverse of `surfaces`' frame).
                let (u, v) = (half_w - ((k % w) as f64 + 0.5) / s, half_h - ((k / w) as f64 + 0.5) / s);
                let (x, y) = (e.centre[0] + u * cs - v * sn, e.centre[1] + u * sn + v * cs);
                bottom[k] - reference(x, y)
            })
            .collect()
    } else {
        let thick: Vec<f64> = bottom
            .iter()
            .zip(&top)
            .map(|(b, t)| if b.is_finite() && t.is_finite() { t - b } else { f64::NAN })
            .collect();
        let close = filter(&filter(&thick, w, h, r, f64::max), w, h, r, f64::min);
        close.iter().zip(&thick).map(|(c, t)| c - t).collect()
    };
    let px = into.iter().map(|&d| if d > depth_mm / 2.0 { 0 } else { 255 }).collect();
    pad(Grey { w, h, px }, 16)
}

/// The lowest z of `solid`'s downward-facing triangles and the highest of
/// its upward-facing ones at each pixel centre of a `size` image `s` px per
/// mm, in the reading frame of `e` (seen from below, so mirrored in x, and
/// turned by its angle) centred on `e.centre`; NaN where no triangle is.
fn surfaces(solid: &Solid, e: &Engraving, half: [f64; 2], s: f64, size: [usize; 2]) -> [Vec<f64>; 2] {
    let (sn, cs) = e.angle_deg.to_radians().sin_cos();
    // Model to reading frame: p = centre + R(angle)·(−x, y).
    let frame = |v: [f64; 3]| {
        let (dx, dy) = (v[0] - e.centre[0], v[1] - e.centre[1]);
        let (u, w) = (dx * cs + dy * sn, -dx * sn + dy * cs);
        [(-u + half[0]) * s, (half[1] - w) * s, v[2]]
    };
    let [w, h] = size;
    let (mut bottom, mut top) = (vec![f64::NAN; w * h], vec![f64::NAN; w * h]);
    for t in &solid.triangles {
        let q = t.map(|i| solid.vertices[i as usize]);
        let nz = (q[1][0] - q[0][0]) * (q[2][1] - q[0][1]) - (q[1][1] - q[0][1]) * (q[2][0] - q[0][0]);
        if nz == 0.0 {
            continue; // (vertical)
        }
        let pick: fn(f64, f64) -> f64 = if nz < 0.0 { f64::min } else { f64::max };
        let img = if nz < 0.0 { &mut bottom } else { &mut top };
        raster(q.map(frame), [w, h], |i, z| img[i] = if img[i].is_nan() { z } else { pick(img[i], z) });
    }
    [bottom, top]
}

/// Calls `put(pixel index, z)` for each pixel centre of a `size` image in
/// the triangle `p` (pixel coordinates and z).
fn raster(p: [[f64; 3]; 3], size: [usize; 2], mut put: impl FnMut(usize, f64)) {
    let [w, h] = size;
    let lo = [0, 1].map(|k| p.iter().map(|v| v[k]).fold(f64::INFINITY, f64::min).floor().max(0.0) as usize);
    let hi = [0, 1].map(|k| p.iter().map(|v| v[k]).fold(f64::NEG_INFINITY, f64::max).ceil().max(0.0) as usize);
    let d = (p[1][0] - p[0][0]) * (p[2][1] - p[0][1]) - (p[1][1] - p[0][1]) * (p[2][0] - p[0][0]);
    if d == 0.0 {
        return;
    }
    for y in lo[1]..hi[1].min(h) {
        for x in lo[0]..hi[0].min(w) {
            let c = [x as f64 + 0.5, y as f64 + 0.5];
            let b1 = ((c[0] - p[0][0]) * (p[2][1] - p[0][1]) - (c[1] - p[0][1]) * (p[2][0] - p[0][0])) / d;
            let b2 = ((p[1][0] - p[0][0]) * (c[1] - p[0][1]) - (p[1][1] - p[0][1]) * (c[0] - p[0][0])) / d;
            if b1 >= 0.0 && b2 >= 0.0 && b1 + b2 <= 1.0 {
                put(y * w + x, p[0][2] + b1 * (p[1][2] - p[0][2]) + b2 * (p[2][2] - p[0][2]));
            }
        }
    }
}

/// A square window filter of radius `r` (separable), by `f` (min or max),
/// ignoring pixels no triangle covers (NaN).
fn filter(z: &[f64], w: usize, h: usize, r: usize, f: fn(f64, f64) -> f64) -> Vec<f64> {
    let pass = |src: &[f64], stride: usize, len: usize, lines: usize, step: usize| {
        let mut out = vec![f64::NAN; src.len()];
        for l in 0..lines {
            for i in 0..len {
                let (a, b) = (i.saturating_sub(r), (i + r).min(len - 1));
                let v = (a..=b).map(|j| src[l * step + j * stride]).filter(|v| !v.is_nan()).reduce(f);
                out[l * step + i * stride] = v.unwrap_or(f64::NAN);
            }
        }
        out
    };
    let rows = pass(z, 1, w, h, w);
    pass(&rows, w, h, w, 1)
}

/// `g` with a white border `b` px wide (tesseract wants one).
fn pad(g: Grey, b: usize) -> Grey {
    let w = g.w + 2 * b;
    let mut px = vec![255u8; w * (g.h + 2 * b)];
    for y in 0..g.h {
        px[(y + b) * w + b..(y + b) * w + b + g.w].copy_from_slice(&g.px[y * g.w..(y + 1) * g.w]);
    }
    Grey { w, h: g.h + 2 * b, px }
}

/// What tesseract reads in the image at `path` (`lines` lines of code),
/// whitespace removed, knowing the characters codes are made of (`alphabet`,
/// as a user knows what codes look like).
pub fn read(path: &Path, lines: usize, alphabet: &str) -> String {
    let psm = if lines > 1 { "6" } else { "7" };
    let out = Command::new("tesseract")
        .arg(path)
        .arg("stdout")
        .args(["--psm", psm, "-c", "load_system_dawg=0", "-c", "load_freq_dawg=0"])
        .args(["-c", &format!("tessedit_char_whitelist={alphabet}")])
        .output()
        .expect("run tesseract");
    String::from_utf8_lossy(&out.stdout).split_whitespace().collect()
}

/// A code drawn in the assembly guide: its text and where (PNG pixels:
/// centre, em size).
pub struct Drawn {
    pub text: String,
    pub centre: [f64; 2],
    pub size_px: f64,
}

/// The texts of `svg` (the guide) for which `wanted` holds, at their places
/// in its PNG rendering `px_per_unit` pixels per SVG unit (the guide's
/// groups are translated, nothing else).
pub fn drawn_texts(svg: &str, px_per_unit: f64, wanted: impl Fn(&str) -> bool) -> Vec<Drawn> {
    let attr = |tag: &str, name: &str| -> Option<f64> {
        let at = tag.find(&format!(" {name}=\""))? + name.len() + 3;
        tag[at..].split('"').next()?.parse().ok()
    };
    let mut at = vec![[0.0, 0.0]];
    let mut out = Vec::new();
    let mut rest = svg;
    while let Some(k) = rest.find('<') {
        rest = &rest[k..];
        let end = rest.find('>').unwrap_or(rest.len() - 1);
        let tag = &rest[..=end];
        let here = *at.last().unwrap();
        if tag.starts_with("<g") && !tag.ends_with("/>") {
            let t = tag.split("translate(").nth(1).and_then(|t| t.split(')').next()).unwrap_or("0 0");
            let v: Vec<f64> = t.split([' ', ',']).filter_map(|v| v.parse().ok()).collect();
            at.push([here[0] + v.first().unwrap_or(&0.0), here[1] + v.get(1).unwrap_or(&0.0)]);
        } else if tag.starts_with("</g") {
            at.pop();
        } else if tag.starts_with("<text") {
            let text = rest[end + 1..].split('<').next().unwrap_or("").to_string();
            let (Some(x), Some(y), Some(size)) = (attr(tag, "x"), attr(tag, "y"), attr(tag, "font-size")) else {
                continue;
            };
            if wanted(&text) && tag.contains("text-anchor=\"middle\"") {
                let centre = [(here[0] + x) * px_per_unit, (here[1] + y) * px_per_unit];
                out.push(Drawn { text, centre, size_px: size * px_per_unit });
            }
        }
        rest = &rest[end + 1..];
    }
    out
}

/// The pixels around `d` in the guide's image (`w` wide, each pixel its
/// brightest channel), resampled so the letters are `px_per_letter` tall
/// and thresholded at [`BLACK`] (the codes are black on a white halo; the
/// pieces' colours and outlines are lighter), on a white border. The crop
/// is the text's extent and `margin` cap heights more a side, of its halo.
pub fn guide_crop(grey: &[u8], w: usize, d: &Drawn, px_per_letter: f64, margin: f64) -> Grey {
    let h = grey.len() / w;
    let cap = 0.7 * d.size_px;
    // the text's extent: advance one cap height, cell 2/3 of it
    let n = d.text.chars().count() as f64;
    let half = [((n - 1.0) + 2.0 / 3.0) * cap / 2.0 + margin * cap, 0.68 * cap];
    let lo = [(d.centre[0] - half[0]).floor().max(0.0) as usize, (d.centre[1] - half[1]).floor().max(0.0) as usize];
    let hi = [((d.centre[0] + half[0]).ceil() as usize).min(w), ((d.centre[1] + half[1]).ceil() as usize).min(h)];
    let src = Grey { w, h, px: grey.to_vec() };
    pad(src.resampled(lo, hi, px_per_letter / cap, BLACK), 16)
}

impl Grey {
    /// The pixels `lo..hi` of this image resampled bilinearly (between
    /// pixel centres, so strokes keep their shape) by `k`, black where they
    /// are darker than `black`, white elsewhere.
    pub fn resampled(&self, lo: [usize; 2], hi: [usize; 2], k: f64, black: f64) -> Grey {
        let size = |a: usize, b: usize| (b.saturating_sub(a) as f64 * k).round() as usize;
        let (cw, ch) = (size(lo[0], hi[0]), size(lo[1], hi[1]));
        let at = |x: usize, y: usize| self.px[y.min(self.h - 1) * self.w + x.min(self.w - 1)] as f64;
        let mut px = vec![255u8; cw * ch];
        for y in 0..ch {
            for x in 0..cw {
                let (fx, fy) = (((x as f64 + 0.5) / k - 0.5).max(0.0), ((y as f64 + 0.5) / k - 0.5).max(0.0));
                let (x0, y0) = (lo[0] + fx as usize, lo[1] + fy as usize);
                let (tx, ty) = (fx.fract(), fy.fract());
                let top = at(x0, y0) * (1.0 - tx) + at(x0 + 1, y0) * tx;
                let bottom = at(x0, y0 + 1) * (1.0 - tx) + at(x0 + 1, y0 + 1) * tx;
                if top * (1.0 - ty) + bottom * ty < black {
                    px[y * cw + x] = 0;
                }
            }
        }
        Grey { w: cw, h: ch, px }
    }

    /// This (black and white) image at `k` times its size.
    pub fn scaled(&self, k: f64) -> Grey {
        self.resampled([0, 0], [self.w, self.h], k, 128.0)
    }
}

/// Whether tesseract reads `want` in one of `looks` (images of the same
/// code at different sizes, written to `stem-<i>.pgm`): a reader gets more
/// than one look, as a person turns a piece to the light. Tesseract drops a
/// narrow `1` at the end of a line at some sizes and not at others
/// (andorra 1:50000's `F41` reads as `F4` at 32 and 24 px and right at 26
/// and 22 px; the demo's `F1` reads at 32 px and as `F` at 26 px); a code
/// that is not legible reads at none. `Err` holds what it read.
pub fn reads_in(looks: &[Grey], stem: &Path, lines: usize, alphabet: &str, want: &str) -> Result<(), Vec<String>> {
    let mut reads = Vec::new();
    for (i, g) in looks.iter().enumerate() {
        let path = stem.with_file_name(format!("{}-{i}.pgm", stem.file_name().unwrap().to_string_lossy()));
        g.write_pgm(&path);
        let r = read(&path, lines, alphabet);
        if r == want {
            return Ok(());
        }
        reads.push(r);
    }
    Err(reads)
}
