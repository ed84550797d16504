//! Synthetic terrains for tests and benchmarks (not used by the pipeline).

use std::collections::BTreeMap;

use geo_types::{Coord, LineString, MultiPolygon, Polygon};
use landscaper_model::{Feature, Frame, HeightGrid, Terrain};

/// A grid of `nx × ny` samples at `spacing` mm from `origin`, heights from `f(x, y)`.
pub fn grid(nx: usize, ny: usize, spacing: f64, origin: [f64; 2], f: impl Fn(f64, f64) -> f64) -> HeightGrid {
    let mut z = Vec::with_capacity(nx * ny);
    for j in 0..ny {
        for i in 0..nx {
            z.push(f(origin[0] + i as f64 * spacing, origin[1] + j as f64 * spacing) as f32);
        }
    }
    HeightGrid { origin, spacing, nx, ny, z }
}

/// A deterministic bumpy surface: a few sines plus hashed noise of `noise` mm.
pub fn bumpy(x: f64, y: f64, noise: f64) -> f64 {
    let h = ((x * 12.9898 + y * 78.233).sin() * 43758.5453).fract();
    5.0 + 3.0 * (x / 17.0).sin() * (y / 23.0).cos() + 1.5 * ((x + 2.0 * y) / 7.0).sin() + noise * h
}

/// A polygon from an outer ring and holes, given as coordinate lists (not closed).
pub fn poly(outer: &[[f64; 2]], holes: &[&[[f64; 2]]]) -> Polygon<f64> {
    let ring = |p: &[[f64; 2]]| {
        let mut c: Vec<Coord<f64>> = p.iter().map(|q| Coord { x: q[0], y: q[1] }).collect();
        c.push(c[0]);
        LineString(c)
    };
    Polygon::new(ring(outer), holes.iter().map(|h| ring(h)).collect())
}

/// The rectangle `[x0, x1] × [y0, y1]`, counter-clockwise.
pub fn rect(x0: f64, y0: f64, x1: f64, y1: f64) -> Polygon<f64> {
    poly(&[[x0, y0], [x1, y0], [x1, y1], [x0, y1]], &[])
}

/// A terrain over `region` with the given grid, class names and `(class, area)` features.
pub fn terrain(
    region: Polygon<f64>,
    heights: HeightGrid,
    classes: &[&str],
    features: Vec<(u16, MultiPolygon<f64>)>,
) -> Terrain {
    Terrain {
        frame: Frame { epsg: 32631, origin: [0.0, 0.0], scale: 10000.0, exaggeration: 1.0, datum_m: 0.0, base_mm: 2.0 },
        region,
        heights,
        classes: classes.iter().map(|s| s.to_string()).collect(),
        features: features
            .into_iter()
            .map(|(class, area)| Feature { class, area, sources: Vec::new(), attrs: BTreeMap::new() })
            .collect(),
    }
}
