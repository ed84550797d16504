//! Real building footprints (OpenStreetMap, Bayreuth), if the file is there.

use landscaper_skeleton::{skeleton, Options};
use serde::Deserialize;

#[derive(Deserialize)]
struct Footprint {
    #[serde(default)]
    id: String,
    outer: Vec<[f64; 2]>,
    #[serde(default)]
    holes: Vec<Vec<[f64; 2]>>,
}

const PATH: &str = "/tmp/bayreuth_footprints.json";

fn load() -> Option<Vec<Footprint>> {
    let Ok(text) = std::fs::read_to_string(PATH) else {
        println!("skipped: {PATH} is missing");
        return None;
    };
    Some(serde_json::from_str(&text).expect("the footprints parse"))
}

#[test]
fn bayreuth_footprints_almost_all_succeed() {
    let Some(all) = load() else { return };
    let mut kinds = std::collections::BTreeMap::<String, usize>::new();
    let mut failed = 0;
    for (k, fp) in all.iter().enumerate() {
        match skeleton(&fp.outer, &fp.holes, &Options::default()) {
            Ok(s) => s.validate().expect("a returned skeleton validates"),
            Err(e) => {
                failed += 1;
                let kind = format!("{e:?}").chars().take_while(|c| c.is_alphanumeric()).collect::<String>();
                *kinds.entry(kind).or_default() += 1;
                if failed <= 20 {
                    println!("footprint {k} ({}) with {} vertices: {e}", fp.id, fp.outer.len());
                }
            }
        }
    }
    println!("{failed} of {} footprints failed: {kinds:?}", all.len());
    assert!((failed as f64) < 0.005 * all.len() as f64, "{failed} of {} failed", all.len());
}

#[test]
fn bayreuth_footprints_timing() {
    let Some(all) = load() else { return };
    let t = std::time::Instant::now();
    let ok = all.iter().filter(|fp| skeleton(&fp.outer, &fp.holes, &Options::default()).is_ok()).count();
    println!("{} footprints ({ok} skeletons) in {:?}", all.len(), t.elapsed());
    assert!(ok > 0);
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
