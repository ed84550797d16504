//! Our straight skeleton on every building footprint of the bayreuth
//! extract (4,267 real OpenStreetMap buildings, read by the buildings node
//! at 1:1000, so model mm are metres), as mapped and perturbed: rotated,
//! snapped to grids, with near-collinear vertices, as holes in a square.
//! Fewer than 0.5 % may fail, and every skeleton returned validates.

mod common;

use std::path::Path;

use landscaper_model::{Config, NoProgress};
use landscaper_skeleton::{skeleton, Options};

/// A footprint's rings.
struct Footprint {
    outer: Vec<[f64; 2]>,
    holes: Vec<Vec<[f64; 2]>>,
}

fn load() -> Option<Vec<Footprint>> {
    let osm = common::shared_data("bayreuth/north-bayreuth.osm.pbf")?;
    let dem = common::shared_data("bayreuth/bayreuth_srtm3.tif")?;
    let text = format!(
        r#"{{ "region": {{ "bbox": [11.4807, 49.9721, 11.6053, 50.047] }}, "scale": 1000,
             "inputs": {{ "dem": [{:?}], "osm": [{:?}] }} }}"#,
        dem.display().to_string(),
        osm.display().to_string()
    );
    let cfg = Config::parse(&text, Path::new("bayreuth_all.json")).expect("config");
    let input =
        landscaper_ingest::buildings(&landscaper_ingest::BuildingParams::from_config(&cfg), &NoProgress).ok()?;
    let ring = |ls: &geo_types::LineString<f64>| {
        let mut r: Vec<[f64; 2]> = ls.coords().map(|c| [c.x, c.y]).collect();
        r.pop();
        r
    };
    Some(
        input
            .footprints
            .iter()
            .map(|f| Footprint {
                outer: ring(f.outline.exterior()),
                holes: f.outline.interiors().iter().map(ring).collect(),
            })
            .collect(),
    )
}

#[test]
fn bayreuth_footprints_almost_all_succeed() {
    let Some(all) = load() else { return };
    assert!(all.len() >= 4267, "{} footprints", all.len());
    let t = std::time::Instant::now();
    let mut failed = Vec::new();
    for fp in &all {
        match skeleton(&fp.outer, &fp.holes, &Options::default()) {
            Ok(s) => s.validate().expect("a returned skeleton validates"),
            Err(e) => failed.push(format!("{e}")),
        }
    }
    eprintln!("{} of {} footprints failed in {:?}: {failed:?}", failed.len(), all.len(), t.elapsed());
    assert!((failed.len() as f64) < 0.005 * all.len() as f64, "{} of {} failed", failed.len(), all.len());
}

/// A tiny deterministic PRNG (xorshift64*), uniform in [0, 1).
struct Prng(u64);

impl Prng {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// The footprint rotated, snapped to a grid, with near-collinear vertices
/// inserted on its edges, as a hole in a square around it.
fn perturbed(fp: &Footprint, rng: &mut Prng, variant: usize) -> (Vec<[f64; 2]>, Vec<Vec<[f64; 2]>>) {
    let a = rng.next() * 6.3;
    let (c, s) = (a.cos(), a.sin());
    let grid = [0.0, 0.01, 0.1, 0.5][variant % 4];
    let off = [0.0, 1e-7, 1e-5, 1e-3][(variant / 4) % 4];
    let mut outer = Vec::new();
    let n = fp.outer.len();
    for i in 0..n {
        let (p, q) = (fp.outer[i], fp.outer[(i + 1) % n]);
        let mut pts = vec![p];
        if off > 0.0 {
            let m = [0.5 * (p[0] + q[0]) + off * (rng.next() - 0.5), 0.5 * (p[1] + q[1]) + off * (rng.next() - 0.5)];
            pts.push(m);
        }
        for p in pts {
            let r = [c * p[0] - s * p[1], s * p[0] + c * p[1]];
            outer.push(if grid > 0.0 { [(r[0] / grid).round() * grid, (r[1] / grid).round() * grid] } else { r });
        }
    }
    if variant.is_multiple_of(3) {
        let lo = outer.iter().fold([f64::INFINITY; 2], |l, p| [l[0].min(p[0]), l[1].min(p[1])]);
        let hi = outer.iter().fold([f64::NEG_INFINITY; 2], |h, p| [h[0].max(p[0]), h[1].max(p[1])]);
        let (lo, hi) = ([lo[0] - 3.0, lo[1] - 3.0], [hi[0] + 3.0, hi[1] + 3.0]);
        let square = vec![lo, [hi[0], lo[1]], hi, [lo[0], hi[1]]];
        return (square, vec![outer]);
    }
    (outer, vec![])
}

#[test]
fn perturbed_bayreuth_footprints() {
    let Some(all) = load() else { return };
    let mut rng = Prng(99);
    let mut kinds = std::collections::BTreeMap::<String, usize>::new();
    let (mut failed, mut total) = (0, 0);
    for (k, fp) in all.iter().enumerate() {
        for variant in [k % 16, (k + 5) % 16] {
            let (outer, holes) = perturbed(fp, &mut rng, variant);
            total += 1;
            match skeleton(&outer, &holes, &Options::default()) {
                Ok(s) => s.validate().expect("a returned skeleton validates"),
                Err(
                    e @ (landscaper_skeleton::SkeletonError::NotSimple
                    | landscaper_skeleton::SkeletonError::TooFewVertices),
                ) => {
                    // Snapping may make a footprint touch itself.
                    *kinds.entry(format!("{e:?}")).or_default() += 1;
                }
                Err(e) => {
                    failed += 1;
                    let kind = format!("{e:?}").chars().take_while(|c| c.is_alphanumeric()).collect::<String>();
                    *kinds.entry(kind).or_default() += 1;
                    if failed <= 10 {
                        println!("footprint {k} variant {variant}: {e}\n  {outer:?}\n  {holes:?}");
                    }
                }
            }
        }
    }
    println!("perturbed: {failed} of {total} failed: {kinds:?}");
    assert!((failed as f64) < 0.005 * total as f64, "{failed} of {total} failed");
}
