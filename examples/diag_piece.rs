//! Debugging aid: designs one piece of a config's model and prints where its
//! mesh is not closed or not manifold.
//! `cargo run --release --example diag_piece -- CONFIG CODE`

use landscaper::pipeline::Pipeline;
use landscaper_model::{Config, NoProgress};
use landscaper_segment::SegmentOutput;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let cfg = Config::load(std::path::Path::new(&args[1])).expect("config");
    let store = landscaper::build::open_store(None).expect("store");
    let mut p = Pipeline::new(&cfg);
    let run = p.dag.run(Some(&store), &[p.ingest, p.triangulate, p.segment], true).expect("run");
    let ing: &landscaper_ingest::Ingested = run.output(p.ingest).unwrap();
    let tri: &landscaper_triangulate::Triangulated = run.output(p.triangulate).unwrap();
    let seg: &SegmentOutput = run.output(p.segment).unwrap();
    let mut one = seg.clone();
    one.segmented.pieces.retain(|x| x.code == args[2]);
    let dp = landscaper::pipeline::design_params(&cfg);
    let d = landscaper_design::design(&ing.terrain, tri, &one, &dp, &NoProgress).expect("design");
    for piece in &d.pieces {
        let r = landscaper_design::check(&piece.solid);
        println!("{}: {} triangles, {:?}", piece.code, piece.solid.triangles.len(), r);
        for (a, b, n) in landscaper_design::check::bad_edges(&piece.solid) {
            println!("  edge {a:?} -> {b:?} used {n}×");
        }
        for t in &piece.solid.triangles {
            let q = t.map(|v| piece.solid.vertices[v as usize]);
            let u = [0, 1, 2].map(|k| q[1][k] - q[0][k]);
            let w = [0, 1, 2].map(|k| q[2][k] - q[0][k]);
            let c = [u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]];
            let a = 0.5 * (c[0] * c[0] + c[1] * c[1] + c[2] * c[2]).sqrt();
            if a < 1e-12 {
                println!("  degenerate {q:?} area {a:e}");
            }
        }
    }
}
