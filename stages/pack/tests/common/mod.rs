//! Synthetic design outputs for the pack tests and the bench.
#![allow(dead_code)]

use geo::Area;
use geo_types::{Coord, LineString, MultiPolygon, Polygon};
use landscaper_design::{check, extrude, DesignSummary, Designed, DesignedPiece, ExtrudeOptions, Solid, Surface};

/// A tilted plane `z = z0 + ax·x + ay·y`.
#[derive(Clone, Copy)]
pub struct Plane(pub f64, pub f64, pub f64);

impl Surface for Plane {
    fn height(&self, x: f64, y: f64) -> f64 {
        self.0 + self.1 * x + self.2 * y
    }
}

fn ring(pts: &[[f64; 2]]) -> LineString<f64> {
    let mut v: Vec<Coord<f64>> = pts.iter().map(|p| Coord { x: p[0], y: p[1] }).collect();
    v.push(v[0]);
    LineString(v)
}

/// A polygon from an outer ring (counter-clockwise) and holes (clockwise).
pub fn poly(outer: &[[f64; 2]], holes: &[Vec<[f64; 2]>]) -> Polygon<f64> {
    Polygon::new(ring(outer), holes.iter().map(|h| ring(h)).collect())
}

/// An axis-parallel rectangle.
pub fn rect(x: f64, y: f64, w: f64, d: f64) -> Polygon<f64> {
    poly(&[[x, y], [x + w, y], [x + w, y + d], [x, y + d]], &[])
}

/// An L: a `w × d` box less its upper-right `(w − t) × (d − t)`.
pub fn ell(x: f64, y: f64, w: f64, d: f64, t: f64) -> Polygon<f64> {
    poly(&[[x, y], [x + w, y], [x + w, y + t], [x + t, y + t], [x + t, y + d], [x, y + d]], &[])
}

/// A square ring: side `s`, a square hole leaving walls `t`.
pub fn square_ring(x: f64, y: f64, s: f64, t: f64) -> Polygon<f64> {
    let hole = vec![[x + t, y + t], [x + t, y + s - t], [x + s - t, y + s - t], [x + s - t, y + t]];
    poly(&[[x, y], [x + s, y], [x + s, y + s], [x, y + s]], &[hole])
}

/// A wobbly disk of `n` vertices (a stand-in for a terrain-cut outline).
pub fn blob(cx: f64, cy: f64, r: f64, n: usize, seed: u64) -> Polygon<f64> {
    let mut s = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
    let pts: Vec<[f64; 2]> = (0..n)
        .map(|k| {
            s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            let noise = ((s >> 33) as f64 / (1u64 << 31) as f64) * 0.25;
            let a = k as f64 / n as f64 * std::f64::consts::TAU;
            let rr = r * (0.8 + noise + 0.1 * (3.0 * a).sin());
            [cx + rr * a.cos(), cy + rr * a.sin()]
        })
        .collect();
    poly(&pts, &[])
}

/// A piece of the footprint `polys`, between `bottom` and `bottom + thickness`.
pub fn piece(
    code: &str,
    layer: &str,
    material: &str,
    color: [u8; 3],
    polys: Vec<Polygon<f64>>,
    bottom: Plane,
    thickness: f64,
) -> DesignedPiece {
    let mut solid = Solid { vertices: Vec::new(), triangles: Vec::new() };
    let top = Plane(bottom.0 + thickness, bottom.1, bottom.2);
    for p in &polys {
        let s = extrude(p, &top, &bottom, &ExtrudeOptions::default()).expect("extrude");
        let off = solid.vertices.len() as u32;
        solid.vertices.extend(s.vertices);
        solid.triangles.extend(s.triangles.into_iter().map(|t| t.map(|v| v + off)));
    }
    let r = check(&solid);
    let size_mm = [0, 1, 2].map(|k| r.bbox[1][k] - r.bbox[0][k]);
    DesignedPiece {
        code: code.into(),
        layer: layer.into(),
        material: material.into(),
        color,
        solid,
        size_mm,
        volume_mm3: r.volume_mm3,
        footprint: MultiPolygon(polys),
        pinch_shrink_mm: 0.0,
        label: None,
        kind: landscaper_design::PieceKind::Solid,
        replaces: None,
        lying: None,
    }
}

/// A flat piece on z = 0.
pub fn flat(code: &str, layer: &str, material: &str, polys: Vec<Polygon<f64>>, height: f64) -> DesignedPiece {
    piece(code, layer, material, [200, 120, 40], polys, Plane(0.0, 0.0, 0.0), height)
}

/// A design output of `pieces`.
pub fn designed(pieces: Vec<DesignedPiece>) -> Designed {
    Designed { pieces, summary: DesignSummary::default() }
}

/// A mixed model: base pieces, L-shapes, rings, blobs in three materials,
/// layer pieces on a tilted terrain. `n` scales the number of small pieces.
pub fn mixed(n: usize) -> Designed {
    let mut v = Vec::new();
    for k in 0..3 {
        let x = k as f64 * 200.0;
        v.push(piece(
            &format!("B-C{}R1", k + 1),
            "base",
            "PLA white",
            [240, 240, 240],
            vec![rect(x, 0.0, 150.0 + 10.0 * k as f64, 180.0)],
            Plane(0.0, 0.0, 0.0),
            20.0 + 5.0 * k as f64,
        ));
    }
    for k in 0..n {
        let (x, y) = ((k % 20) as f64 * 30.0, (k / 20) as f64 * 30.0);
        let tilt = Plane(10.0, 0.01, 0.02);
        let (layer, material, color) = match k % 3 {
            0 => ("forest", "PLA green", [40, 140, 40]),
            1 => ("water", "PLA blue", [40, 80, 200]),
            _ => ("buildings", "PLA red", [200, 40, 40]),
        };
        let shape = match k % 4 {
            0 => ell(x, y, 25.0, 20.0, 6.0),
            1 => square_ring(x, y, 22.0, 5.0),
            2 => blob(x + 12.0, y + 12.0, 11.0, 60, k as u64),
            _ => rect(x, y, 8.0 + (k % 7) as f64 * 2.0, 5.0 + (k % 5) as f64 * 3.0),
        };
        v.push(piece(&format!("{}-{}", &layer[..1].to_uppercase(), k), layer, material, color, vec![shape], tilt, 1.0));
    }
    designed(v)
}

/// The area of a multipolygon.
pub fn area(mp: &MultiPolygon<f64>) -> f64 {
    mp.unsigned_area()
}
