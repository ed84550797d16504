//! The demo's synthetic terrain: a glacial valley with a hanging lake basin,
//! as a height function of local metres.
//!
//! Everything here uses only `+ - * /`, `sqrt`, `floor` and `round`, which
//! IEEE 754 defines exactly, so the heights (and the files written from
//! them) are the same bit for bit on every platform; [`sin`] is our own
//! polynomial rather than the C library's.

use std::f64::consts::{FRAC_PI_2, PI, TAU};

/// Downstream (west) end of the valley floor, metres.
const FLOOR_WEST_M: f64 = 893.0;
/// Rise of the valley floor from the west to the east edge, metres.
const FLOOR_RISE_M: f64 = 22.0;
/// Half width of the flat valley floor, metres.
const FLOOR_HALF_WIDTH: f64 = 170.0;
/// Horizontal run of the valley walls, from the floor's edge to the shoulder.
const WALL_RUN: f64 = 760.0;
/// Height of the valley walls above the floor, metres.
const WALL_HEIGHT: f64 = 490.0;

/// The lake's centre (local metres), semi-axes and surface level.
pub(crate) const LAKE_X: f64 = 700.0;
const LAKE_DY: f64 = -480.0;
pub(crate) const LAKE_A: f64 = 180.0;
pub(crate) const LAKE_B: f64 = 110.0;
/// The lake's surface elevation, metres.
pub(crate) const LAKE_LEVEL_M: f64 = 1078.0;

/// The stream from the lake's north shore to the river: its polyline.
pub(crate) fn stream_line() -> Vec<[f64; 2]> {
    let [sx, sy] = lake_point(FRAC_PI_2, 1.0);
    vec![[sx, sy], [692.0, sy + 70.0], [668.0, axis(668.0) - 150.0], [650.0, axis(650.0)]]
}

/// The sine of `x`, from a Taylor polynomial after range reduction
/// (absolute error below 1e-7, platform independent).
pub(crate) fn sin(x: f64) -> f64 {
    let mut r = x - (x / TAU).round() * TAU;
    if r > FRAC_PI_2 {
        r = PI - r;
    } else if r < -FRAC_PI_2 {
        r = -PI - r;
    }
    let r2 = r * r;
    let mut term = r;
    let mut sum = r;
    for k in 1..7 {
        term *= -r2 / ((2 * k) as f64 * (2 * k + 1) as f64);
        sum += term;
    }
    sum
}

/// The cosine of `x` (see [`sin`]).
pub(crate) fn cos(x: f64) -> f64 {
    sin(x + FRAC_PI_2)
}

/// `3t² - 2t³` of `t` clamped to [0, 1].
fn smoothstep(t: f64) -> f64 {
    let t = t.clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}

/// A well-mixed hash of a lattice point, in [-1, 1).
pub(crate) fn hash(ix: i64, iy: i64, seed: u64) -> f64 {
    let mut h = (ix as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15)
        ^ (iy as u64).wrapping_mul(0xC2B2_AE3D_27D4_EB4F)
        ^ seed.wrapping_mul(0x1656_67B1_9E37_79F9);
    h ^= h >> 33;
    h = h.wrapping_mul(0xFF51_AFD7_ED55_8CCD);
    h ^= h >> 33;
    h = h.wrapping_mul(0xC4CE_B9FE_1A85_EC53);
    h ^= h >> 33;
    (h >> 11) as f64 / (1u64 << 52) as f64 - 1.0
}

/// Smoothly interpolated value noise on the unit lattice, in [-1, 1].
fn value_noise(x: f64, y: f64, seed: u64) -> f64 {
    let (fx, fy) = (x.floor(), y.floor());
    let (ix, iy) = (fx as i64, fy as i64);
    let (tx, ty) = (smoothstep(x - fx), smoothstep(y - fy));
    let a = hash(ix, iy, seed) + tx * (hash(ix + 1, iy, seed) - hash(ix, iy, seed));
    let b = hash(ix, iy + 1, seed) + tx * (hash(ix + 1, iy + 1, seed) - hash(ix, iy + 1, seed));
    a + ty * (b - a)
}

/// Fractal noise: four octaves from a 400 m wavelength down, about [-1, 1].
fn fbm(x: f64, y: f64, seed: u64) -> f64 {
    let (mut sum, mut amp, mut wave) = (0.0, 0.5, 400.0);
    for o in 0..4 {
        sum += amp * value_noise(x / wave, y / wave, seed + o);
        amp *= 0.5;
        wave *= 0.5;
    }
    sum / 0.9375
}

/// The y (northing, local metres) of the valley's axis, where the river runs.
pub(crate) fn axis(x: f64) -> f64 {
    900.0 + 55.0 * sin(TAU * x / 3000.0 + 0.6)
}

/// The lake basin's centre.
fn lake_centre() -> [f64; 2] {
    [LAKE_X, axis(LAKE_X) + LAKE_DY]
}

/// How far the shore line is pushed out in direction (c, s) = (cos θ, sin θ).
fn wobble(c: f64, s: f64) -> f64 {
    // cos 3θ and sin 2θ, without trigonometry.
    1.0 + 0.07 * (4.0 * c * c * c - 3.0 * c) + 0.05 * (2.0 * c * s)
}

/// The basin coordinate of a point: 1 on the shore, < 1 in the lake.
pub(crate) fn lake_e(x: f64, y: f64) -> f64 {
    let [cx, cy] = lake_centre();
    let (dx, dy) = (x - cx, y - cy);
    let rho = (dx * dx + dy * dy).sqrt();
    if rho == 0.0 {
        return 0.0;
    }
    let (u, v) = (dx / LAKE_A, dy / LAKE_B);
    (u * u + v * v).sqrt() / wobble(dx / rho, dy / rho)
}

/// The point at angle `theta` from the lake's centre where the basin
/// coordinate is `e` (1: the shore).
pub(crate) fn lake_point(theta: f64, e: f64) -> [f64; 2] {
    let [cx, cy] = lake_centre();
    let (c, s) = (cos(theta), sin(theta));
    let (u, v) = (c / LAKE_A, s / LAKE_B);
    let r = e * wobble(c, s) / (u * u + v * v).sqrt();
    [cx + r * c, cy + r * s]
}

/// Distance from `p` to a polyline.
pub(crate) fn dist_polyline(p: [f64; 2], line: &[[f64; 2]]) -> f64 {
    line.windows(2).map(|w| landscaper_geom::point_segment_distance(p, &[w[0], w[1]])).fold(f64::INFINITY, f64::min)
}

/// The elevation in metres at local coordinates (x east, y north, metres
/// from the region's south-west corner).
pub(crate) fn elevation(x: f64, y: f64) -> f64 {
    let d = y - axis(x);
    let floor = FLOOR_WEST_M + FLOOR_RISE_M * (x / 2400.0);
    // The U-shaped cross profile: a floor falling gently to the river, walls
    // steepening and then flattening into shoulders.
    let s = ((d.abs() - FLOOR_HALF_WIDTH) / WALL_RUN).max(0.0);
    let mut h = floor + 0.05 * d.abs().min(FLOOR_HALF_WIDTH) + WALL_HEIGHT * smoothstep(s);
    // Beyond the shoulders the terrain keeps climbing slowly.
    h += 60.0 * (s - 1.0).max(0.0);
    // Spurs and gullies across the walls, strongest halfway up, wandering
    // and varying in height.
    let bump = 4.0 * s.min(1.0) * (1.0 - s.min(1.0));
    let phase = if d > 0.0 { 0.0 } else { 2.1 };
    let wander = 1.6 * fbm(0.5 * x, 0.5 * y, 5);
    let strength = 0.8 + 0.5 * value_noise(x / 700.0, d / 500.0, 13);
    let along_wall = TAU * x + 1.6 * d.abs();
    let spurs = 0.65 * sin(along_wall / 430.0 + phase + wander) + 0.35 * sin(along_wall / 265.0 + 2.0 * phase + 0.5);
    h += 34.0 * strength * bump * spurs;
    // Rough ground: a metre or two on the floor, tens of metres up the walls.
    h += (1.5 + 42.0 * s.min(1.2)) * fbm(x, y, 7);
    // The river's channel.
    let q = d / 22.0;
    h -= 4.0 * (1.0 - q * q).max(0.0);
    // The lake's outflow.
    let ds = dist_polyline([x, y], &stream_line()) / 16.0;
    h -= 3.0 * (1.0 - ds * ds).max(0.0);
    lake_basin(x, y, h)
}

/// Replaces the terrain around the lake with a cirque: a flat lake
/// surface, a floor rising gently from the shore to a lip on the valley side
/// and steeply to the back wall, blended into the valley wall around it.
fn lake_basin(x: f64, y: f64, h: f64) -> f64 {
    let e = lake_e(x, y);
    if e <= 1.0 {
        return LAKE_LEVEL_M;
    }
    if e >= 3.0 {
        return h;
    }
    let t = e - 1.0;
    let floor = LAKE_LEVEL_M + 0.5 + 40.0 * t * t + 3.0 * t * fbm(x, y, 11);
    let w = 1.0 - smoothstep((e - 1.5) / 1.5);
    let mixed = w * floor + (1.0 - w) * h;
    if e < 1.5 {
        mixed.max(LAKE_LEVEL_M + 0.3)
    } else {
        mixed
    }
}
