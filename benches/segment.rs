//! Segmentation time on synthetic layers of realistic size (~600 × 600 mm):
//! a buffered random road network, a big noisy polygon with holes, and many
//! small buildings.
//!
//! `cargo bench --bench segment` (no arguments).

use geo::Buffer;
use geo_types::{coord, LineString, MultiLineString, MultiPolygon, Polygon};
use landscaper_model::NoProgress;
use landscaper_segment::{segment, Layer, SegParams};
use std::time::Instant;

struct Rng(u64);
impl Rng {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

fn roads(rng: &mut Rng) -> MultiPolygon<f64> {
    let mut lines = Vec::new();
    for k in 0..400 {
        // Streets wander across the region, roughly along x or y.
        let horizontal = k % 2 == 0;
        let mut p = if horizontal { [0.0, rng.next() * 600.0] } else { [rng.next() * 600.0, 0.0] };
        let mut pts = vec![coord! { x: p[0], y: p[1] }];
        let mut dir = if horizontal { 0.0f64 } else { std::f64::consts::FRAC_PI_2 };
        while p[0] >= 0.0 && p[0] <= 600.0 && p[1] >= 0.0 && p[1] <= 600.0 {
            dir += (rng.next() - 0.5) * 0.3;
            p = [p[0] + 4.0 * dir.cos(), p[1] + 4.0 * dir.sin()];
            pts.push(coord! { x: p[0].clamp(0.0, 600.0), y: p[1].clamp(0.0, 600.0) });
        }
        lines.push(LineString(pts));
    }
    MultiLineString(lines).buffer(1.5)
}

fn noisy_with_holes(rng: &mut Rng) -> MultiPolygon<f64> {
    let ring = |c: [f64; 2], r: f64, n: usize, rng: &mut Rng, cw: bool| {
        let mut pts: Vec<_> = (0..n)
            .map(|k| {
                let a = k as f64 / n as f64 * std::f64::consts::TAU;
                let rr = r * (1.0 + 0.0005 * (rng.next() - 0.5) + 0.05 * (7.0 * a).sin() + 0.01 * (53.0 * a).sin());
                coord! { x: c[0] + rr * a.cos(), y: c[1] + rr * a.sin() }
            })
            .collect();
        if cw {
            pts.reverse();
        }
        pts.push(pts[0]);
        LineString(pts)
    };
    let outer = ring([300.0, 300.0], 280.0, 30_000, rng, false);
    let mut holes = Vec::new();
    for i in 0..12 {
        for j in 0..12 {
            let c = [90.0 + i as f64 * 38.0, 90.0 + j as f64 * 38.0];
            holes.push(ring(c, 8.0 + 4.0 * rng.next(), 200, rng, true));
        }
    }
    MultiPolygon(vec![Polygon::new(outer, holes)])
}

fn buildings(rng: &mut Rng) -> MultiPolygon<f64> {
    let mut v = Vec::new();
    for _ in 0..5000 {
        let (x, y) = (rng.next() * 590.0, rng.next() * 590.0);
        let (w, h) = (2.0 + 6.0 * rng.next(), 2.0 + 6.0 * rng.next());
        // Keep them apart: a 10 mm lattice cell each.
        let (x, y) = ((x / 10.0).floor() * 10.0, (y / 10.0).floor() * 10.0);
        v.push(Polygon::new(
            LineString(vec![
                coord! { x: x, y: y },
                coord! { x: x + w, y: y },
                coord! { x: x + w, y: y + h },
                coord! { x: x, y: y + h },
                coord! { x: x, y: y },
            ]),
            vec![],
        ));
    }
    v.sort_by(|a, b| {
        let (p, q) = (a.exterior().0[0], b.exterior().0[0]);
        p.x.total_cmp(&q.x).then(p.y.total_cmp(&q.y))
    });
    v.dedup_by(|a, b| a.exterior().0[0] == b.exterior().0[0]);
    MultiPolygon(v)
}

fn main() {
    let mut rng = Rng(0x2545_F491_4F6C_DD1D);
    let params = SegParams::default();
    let layers = vec![
        ("roads", "R", roads(&mut rng)),
        ("base-noisy", "B", noisy_with_holes(&mut rng)),
        ("buildings", "U", buildings(&mut rng)),
    ];
    println!(
        "rayon threads: {}, configurations per layer: {}",
        rayon::current_num_threads(),
        params.rotations * params.translations * params.translations
    );
    let mut all = Vec::new();
    for (name, code, area) in layers {
        let verts: usize =
            area.0.iter().map(|p| p.exterior().0.len() + p.interiors().iter().map(|r| r.0.len()).sum::<usize>()).sum();
        let l = Layer { name: name.into(), code: code.into(), area };
        let t = Instant::now();
        let s = segment(std::slice::from_ref(&l), &params, &NoProgress).expect("segment");
        let dt = t.elapsed().as_secs_f64();
        let ls = &s.layers[0];
        println!(
            "{name:>11}: {verts:>6} vertices, {:>4} polygons, {:.3} s; area {:.2} cells, cost {:.3} (plain {:.3}, bound {:.3}, ratio {:.2}), pieces {} -> {}, smallest {:.1} mm²",
            l.area.0.len(),
            dt,
            ls.area_cells,
            ls.cost,
            ls.plain_cost,
            ls.lower_bound,
            ls.cost_ratio,
            ls.pieces_before_merge,
            ls.pieces,
            ls.smallest_piece_mm2
        );
        all.push(l);
    }
    let t = Instant::now();
    let s = segment(&all, &params, &NoProgress).expect("segment");
    println!("all layers together: {:.3} s, {} pieces", t.elapsed().as_secs_f64(), s.pieces.len());
}
