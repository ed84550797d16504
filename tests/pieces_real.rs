//! Every output of the example regions and the demo, as written. Pieces:
//! closed and manifold (our checker, admesh, PrusaSlicer), no two pieces of a
//! layer overlapping, every layer piece inside its bed with the fit offset as
//! clearance, base pieces apart by the offset along their cuts, the model as
//! large as the region. Print sessions: see [`check_sessions`].

mod common;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;

use common::{external_checks, landscaper as run_cli, root, shared_data, stderr, tool};
use geo::{Area, BooleanOps, BoundingRect, Contains, Intersects};
use geo_types::MultiPolygon;
use landscaper::pipeline::{pack_params, Pipeline};
use landscaper::report::Report;
use landscaper::BuildOptions;
use landscaper_design::{Designed, DesignedPiece, PieceKind};
use landscaper_geom::{Seg, SegGrid};
use landscaper_model::config::Bed;
use landscaper_model::Config;
use landscaper_pack::Packed;
use landscaper_segment::SegmentOutput;
use landscaper_vegetation::{Trees, VegSummary};

/// 1 µm: the tolerance of every dimension.
const UM: f64 = 1e-3;

/// How much farther in than half the clearance a piece edge may lie (mm):
/// the polygonised arcs and the shrink that opens a pinch (20 µm).
const TOLERANCE_MM: f64 = 0.02;

fn rings(mp: &MultiPolygon<f64>) -> impl Iterator<Item = &geo_types::LineString<f64>> {
    mp.0.iter().flat_map(|p| std::iter::once(p.exterior()).chain(p.interiors()))
}

fn segs(mp: &MultiPolygon<f64>) -> Vec<Seg> {
    rings(mp).flat_map(|r| r.lines().map(|l| [[l.start.x, l.start.y], [l.end.x, l.end.y]])).collect()
}

/// Segments of several footprints, and which footprint each is from.
struct Owned {
    grid: SegGrid,
    owner: Vec<usize>,
}

impl Owned {
    fn new(fps: &[&MultiPolygon<f64>]) -> Owned {
        let (mut all, mut owner) = (Vec::new(), Vec::new());
        for (i, f) in fps.iter().enumerate() {
            let s = segs(f);
            owner.extend(std::iter::repeat_n(i, s.len()));
            all.extend(s);
        }
        Owned { grid: SegGrid::new(all), owner }
    }

    /// The distance from `p` to the nearest segment of another footprint than `me`, within `r`.
    fn others(&self, p: [f64; 2], me: usize, r: f64, scratch: &mut Vec<u32>) -> f64 {
        self.grid.query([[p[0] - r, p[1] - r], [p[0] + r, p[1] + r]], scratch);
        scratch
            .iter()
            .filter(|&&i| self.owner[i as usize] != me)
            .map(|&i| landscaper_geom::point_segment_distance(p, &self.grid.segs[i as usize]))
            .fold(f64::INFINITY, f64::min)
    }
}

/// Every layer piece prints at least its class's minimum width: an
/// opening at (width − 0.02 mm) / 2 takes at most 1 % of it, its rounded
/// convex corners aside.
fn assert_min_width(cfg: &Config, layer: &str, pieces: &[&DesignedPiece]) {
    let Some(class) = cfg.features.iter().find(|c| c.name == layer) else { return };
    for piece in pieces {
        let thin = landscaper_model::width::thin_parts(&piece.footprint, class.min_printed_width_mm);
        let (t, a) = (thin.unsigned_area(), piece.footprint.unsigned_area());
        assert!(
            t <= 0.01 * a,
            "{}: {t:.3} of {a:.3} mm² narrower than {} mm (pinch shrink {} mm)",
            piece.code,
            class.min_printed_width_mm,
            piece.pinch_shrink_mm
        );
    }
}

/// The edges of what design left out of a layer piece as too thin or small
/// (a crumb), where what is left may lie deeper than half the clearance.
fn crumb_edges(seg: &SegmentOutput, piece: &DesignedPiece, off: f64) -> SegGrid {
    let Some(s) = seg.segmented.pieces.iter().find(|s| s.code == piece.code) else { return SegGrid::new(Vec::new()) };
    let want = landscaper_design::offset::shrink(&s.area, off / 2.0);
    let gone = want.difference(&piece.footprint);
    SegGrid::new(segs(&MultiPolygon(gone.0.into_iter().filter(|g| g.unsigned_area() > 1e-6).collect())))
}

/// Which session files PrusaSlicer slices (each takes 20–80 s, so CI
/// slices a sample: every piece's mesh is checked by `--info` anyway, and
/// `cargo run --release --example calibrate` slices every session).
#[derive(Clone, Copy, PartialEq)]
enum Slice {
    /// One session of each material: the one with the smallest file.
    PerMaterial,
    /// The smallest session with a shell on pillars in it.
    Shells,
    /// The smallest session of each of these materials (a region whose
    /// other materials another test slices already: slicing is most of a
    /// large region's test time).
    Only(&'static [&'static str]),
    None,
}

fn check_region(config: &Path, slice: Slice) {
    check_config(Config::load(config).unwrap(), slice);
}

/// Builds `cfg` and checks every output; the vegetation stage's figures.
fn check_config(cfg: Config, slice: Slice) -> VegSummary {
    let dir = tempfile::tempdir().unwrap();
    let opts = BuildOptions {
        out: Some(dir.path().join("out")),
        cache_dir: Some(dir.path().join("cache")),
        quiet: true,
        ..Default::default()
    };
    let clock = std::time::Instant::now();
    let lap = |what: &str| eprintln!("{}: {what} after {:.1} s", cfg.name(), clock.elapsed().as_secs_f64());
    let (report, out) = landscaper::build(&cfg, &opts).unwrap();
    lap("built");
    let off = cfg.fit_offset_mm;

    // Every piece is written, and every file passes every checker.
    let bad: Vec<_> = report.pieces.iter().filter(|p| p.problem.is_some() || p.file.is_none()).collect();
    assert!(bad.is_empty(), "pieces not written: {bad:?}");
    assert!(report.unplaced.is_empty(), "pieces in no session: {:?}", report.unplaced);
    assert!(landscaper::build::incomplete(&report).is_none());
    let files: Vec<PathBuf> = report.pieces.iter().map(|p| out.join(p.file.as_ref().unwrap())).collect();
    let max = [cfg.printer.max_height_mm; 3];
    let diag = 200f64.hypot(250.0);
    for f in &files {
        let (solid, _) = landscaper_design::stl::read_stl(&std::fs::read(f).unwrap()).unwrap();
        landscaper_design::check(&solid)
            .is_printable([diag, diag, max[2]])
            .unwrap_or_else(|e| panic!("{}: {e}", f.display()));
    }
    lap("our checker");
    external_checks(&files);
    lap("admesh and PrusaSlicer --info");

    // The stage outputs behind the files (all cache hits now).
    let store = landscaper::build::open_store(opts.cache_dir.as_deref()).unwrap();
    let mut p = Pipeline::new(&cfg);
    let want = [p.ingest, p.triangulate, p.segment, p.vegetation, p.design, p.pack];
    let run = p.dag.run(Some(&store), &want, true).unwrap();
    let ing: &landscaper_ingest::Ingested = run.output(p.ingest).unwrap();
    let seg: &SegmentOutput = run.output(p.segment).unwrap();
    let d: &Designed = run.output(p.design).unwrap();
    let region = &ing.terrain.region;

    // The base pieces together are exactly as large as the region.
    let rb = region.bounding_rect().unwrap();
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    for piece in d.pieces.iter().filter(|p| p.layer == "base" && p.kind != PieceKind::Pillar) {
        for v in &piece.solid.vertices {
            for k in 0..2 {
                lo[k] = lo[k].min(v[k]);
                hi[k] = hi[k].max(v[k]);
            }
        }
    }
    let size = ing.summary.model_size_mm;
    for (k, (a, b)) in [(rb.min().x, rb.max().x), (rb.min().y, rb.max().y)].into_iter().enumerate() {
        assert!(
            (lo[k] - a).abs() < UM && (hi[k] - b).abs() < UM,
            "axis {k}: pieces {}..{} vs region {a}..{b}",
            lo[k],
            hi[k]
        );
        assert!(
            ((hi[k] - lo[k]) - size[k]).abs() < UM,
            "axis {k}: {} vs the projected size {}",
            hi[k] - lo[k],
            size[k]
        );
    }

    let mut scratch = Vec::new();
    let mut measured = 0usize;
    for (li, layer) in seg.layers.iter().enumerate() {
        // (pillars stand under their shells: checked below)
        let pieces: Vec<&DesignedPiece> =
            d.pieces.iter().filter(|p| p.layer == layer.name && p.kind != PieceKind::Pillar).collect();
        let fps: Vec<&MultiPolygon<f64>> = pieces.iter().map(|p| &p.footprint).collect();
        let owned = Owned::new(&fps);
        // No two pieces of a layer overlap.
        for i in 0..fps.len() {
            for j in i + 1..fps.len() {
                let (a, b) = (fps[i].bounding_rect(), fps[j].bounding_rect());
                let (Some(a), Some(b)) = (a, b) else { continue };
                if a.max().x < b.min().x || b.max().x < a.min().x || a.max().y < b.min().y || b.max().y < a.min().y {
                    continue;
                }
                let o = fps[i].intersection(fps[j]).unsigned_area();
                assert!(o < 1e-6, "{} and {} overlap by {o} mm²", pieces[i].code, pieces[j].code);
            }
        }
        assert_min_width(&cfg, &layer.name, &pieces);
        let bed = SegGrid::new(if li == 0 { segs(&MultiPolygon(vec![region.clone()])) } else { segs(&layer.area) });
        for (i, piece) in pieces.iter().enumerate() {
            if li > 0 {
                let outside = piece.footprint.difference(&layer.area).unsigned_area();
                assert!(outside < 1e-6, "{} lies {outside} mm² outside its bed", piece.code);
            }
            let slack = UM + piece.pinch_shrink_mm;
            let removed = if li > 0 { crumb_edges(seg, piece, off) } else { SegGrid::new(Vec::new()) };
            for r in rings(&piece.footprint) {
                for c in &r.0 {
                    let q = [c.x, c.y];
                    let wall = bed.distance_within(q, off + 1.0, &mut scratch).unwrap_or(f64::INFINITY);
                    if li == 0 && wall < UM {
                        continue; // on the region's outer boundary
                    }
                    // Each side gives up half the clearance: a piece edge is
                    // half of it inside the outline (its bed wall half of it
                    // outside, checked in the design tests), and the whole
                    // of it away from its neighbours of the same layer.
                    let wall = if li == 0 { f64::INFINITY } else { wall };
                    let edge = wall.min(owned.others(q, i, off + 1.0, &mut scratch) / 2.0);
                    let half = off / 2.0;
                    assert!(edge >= half - UM, "{} at {q:?}: {edge} mm inside, not {half}", piece.code);
                    let crumb = removed.distance_within(q, UM, &mut scratch).is_some();
                    assert!(
                        edge <= half + TOLERANCE_MM + slack || edge == f64::INFINITY || crumb,
                        "{} at {q:?}: {edge} mm inside, not {half}",
                        piece.code
                    );
                    measured += 1;
                }
            }
        }
    }
    assert!(measured > 50, "{measured} footprint vertices measured");
    // Every pillar stands under its shell, apart from the others.
    let pillars: Vec<&DesignedPiece> = d.pieces.iter().filter(|p| p.kind == PieceKind::Pillar).collect();
    for (i, pillar) in pillars.iter().enumerate() {
        let shell = pillar.code.rsplit_once("-P").map(|(s, _)| s).unwrap();
        let shell = d.pieces.iter().find(|p| p.code == shell && p.kind == PieceKind::Shell).unwrap();
        assert!(shell.footprint.contains(&pillar.footprint), "{} is not under {}", pillar.code, shell.code);
        for other in &pillars[i + 1..] {
            assert!(!pillar.footprint.intersects(&other.footprint), "{} and {} overlap", pillar.code, other.code);
        }
    }
    assert_codes(d);
    assert_water_flat(&cfg, ing, d);
    lap("footprints and clearances");
    if tool("tesseract") {
        let tri: &landscaper_triangulate::Triangulated = run.output(p.triangulate).unwrap();
        assert_codes_read(&cfg, d, &landscaper_design::TinSurface::new(&tri.mesh));
        lap("engraved codes read");
        assert_guide_reads(&out, d);
        lap("the guide's codes read");
    }
    check_sessions(&cfg, &report, &out, d, run.output(p.pack).unwrap(), slice);
    lap("sessions sliced");
    if !cfg.pillars.enabled && d.pieces.len() >= 10 {
        // (the estimate takes the base as solid pieces, and says so; it
        // counts pieces on a plain grid, too coarse for a model of a few)
        assert_estimate(&cfg, &report, opts.cache_dir.as_deref());
    }
    let trees: &Trees = run.output(p.vegetation).unwrap();
    assert_trees(&cfg, trees, d);
    trees.summary.clone()
}

/// Every printed crown is at least the minimum, no two are closer than the
/// interaction rule allows (d ≥ α (r_i + r_j)), and the forest pieces carry
/// them.
fn assert_trees(cfg: &Config, t: &Trees, d: &Designed) {
    let (alpha, min) = (cfg.vegetation.interaction, cfg.vegetation.min_crown_mm);
    assert!(t.trees.iter().all(|c| 2.0 * c.r >= min - 1e-9), "a crown under {min} mm");
    let mut order: Vec<&landscaper_vegetation::Tree> = t.trees.iter().collect();
    order.sort_by(|a, b| a.p[0].total_cmp(&b.p[0]));
    let reach = 2.0 * alpha * t.trees.iter().fold(0.0f64, |m, c| m.max(c.r));
    for (k, a) in order.iter().enumerate() {
        for b in order[k + 1..].iter().take_while(|b| b.p[0] - a.p[0] < reach) {
            let dist = (a.p[0] - b.p[0]).hypot(a.p[1] - b.p[1]);
            assert!(dist >= alpha * (a.r + b.r) - 1e-9, "crowns {a:?} and {b:?} are {dist} mm apart");
        }
    }
    if !t.trees.is_empty() {
        let s = &d.summary;
        assert!(s.trees > t.trees.len() / 2, "{} of {} trees printed", s.trees, t.trees.len());
        assert!(s.trees + s.trees_left_out <= t.trees.len());
        // The triangle budget: 400 k per 100 × 100 mm of forest.
        let forest = cfg.vegetation.tree_classes(&cfg.features.iter().map(|c| c.name.as_str()).collect::<Vec<_>>());
        let area: f64 =
            d.pieces.iter().filter(|p| forest.contains(&p.layer)).map(|p| p.footprint.unsigned_area()).sum();
        let per_dm2 = s.tree_piece_triangles as f64 / area * 1e4;
        assert!(per_dm2 <= 400_000.0, "{per_dm2:.0} triangles per 100 × 100 mm of forest");
    }
}

/// Every surface of still water (a feature of a flat class not tagged as
/// flowing, or of a coastline class) is flat to 1 µm: the vertices of its
/// pieces over it, in the upper half of their thickness, all at one height
/// (a piece may also hold a river it meets, which follows the terrain).
fn assert_water_flat(cfg: &Config, ing: &landscaper_ingest::Ingested, d: &Designed) {
    let (mut checked, mut waters) = (0, 0);
    for (ci, c) in cfg.features.iter().enumerate().filter(|(_, c)| c.flat || c.coastline) {
        let still: Vec<&MultiPolygon<f64>> = (ing.terrain.features.iter())
            .filter(|f| f.class as usize == ci && (c.coastline || !landscaper_ingest::flowing(&f.attrs)))
            .map(|f| &f.area)
            .collect();
        waters += still.len();
        for p in d.pieces.iter().filter(|p| p.layer == c.name) {
            let top = p.solid.vertices.iter().fold(f64::NEG_INFINITY, |m, v| m.max(v[2]));
            let mut span: BTreeMap<usize, [f64; 2]> = BTreeMap::new();
            for v in p.solid.vertices.iter().filter(|v| v[2] > top - c.layer_thickness_mm / 2.0) {
                let q = geo_types::Point::new(v[0], v[1]);
                if let Some(k) = still.iter().position(|a| a.contains(&q)) {
                    let e = span.entry(k).or_insert([v[2], v[2]]);
                    *e = [e[0].min(v[2]), e[1].max(v[2])];
                }
            }
            for [lo, hi] in span.values() {
                assert!(hi - lo <= UM, "{} ({}): its still water spans {} mm", p.code, c.name, hi - lo);
                checked += 1;
            }
        }
    }
    eprintln!("{}: still water surfaces flat in their pieces: {checked}", cfg.name());
    assert!(waters == 0 || checked > 0, "{waters} still waters, none of them measured in a piece");
}

/// The engraved codes read as their files are named when tesseract sees a
/// height image of the piece's bottom (`common::ocr`) with letters 32, 26
/// or 22 px tall, every one of them. Images are kept in
/// `$LANDSCAPER_OCR_DIR` when it is set.
fn assert_codes_read(cfg: &Config, d: &Designed, tin: &landscaper_design::TinSurface) {
    use landscaper_design::Surface;
    use rayon::prelude::*;
    let (_tmp, dir) = ocr_dir();
    let alphabet = code_alphabet(d);
    let engraved: Vec<(&DesignedPiece, &landscaper_design::Engraving)> =
        d.pieces.iter().filter_map(|p| Some((p, p.label.as_ref()?))).collect();
    let misread: Vec<String> = engraved
        .par_iter()
        .filter_map(|(piece, e)| {
            // A layer piece's bottom is the terrain less its indent, but under its code.
            let indent = cfg.features.iter().find(|c| c.name == piece.layer).map(|c| c.indent_mm);
            let under =
                indent.filter(|_| piece.kind == PieceKind::Solid).map(|i| move |x: f64, y: f64| tin.height(x, y) - i);
            let reference = under.as_ref().map(|f| f as &dyn Fn(f64, f64) -> f64);
            let img = common::ocr::bottom_image_over(&piece.solid, e, cfg.labels.depth_mm, reference);
            // 32 px letters, then 26 px and 22 px
            let (mid, small) = (img.scaled(0.8), img.scaled(0.7));
            let looks = [img, mid, small];
            let stem = dir.join(format!("{}-{}", cfg.name(), piece.code));
            let read = common::ocr::reads_in(&looks, &stem, e.lines.len(), &alphabet, &e.lines.concat());
            read.err().map(|r| format!("{} read as {r:?} ({:.1} mm)", piece.code, e.height_mm))
        })
        .collect();
    assert_read("engraved codes", engraved.len(), &misread);
}

/// Where the OCR images go: `$LANDSCAPER_OCR_DIR` when it is set (to look
/// at them), else a temporary folder (held by the first value).
fn ocr_dir() -> (tempfile::TempDir, PathBuf) {
    let tmp = tempfile::tempdir().unwrap();
    let dir = std::env::var_os("LANDSCAPER_OCR_DIR").map(PathBuf::from).unwrap_or_else(|| tmp.path().to_path_buf());
    std::fs::create_dir_all(&dir).unwrap();
    (tmp, dir)
}

/// The characters the codes of `d` are made of.
fn code_alphabet(d: &Designed) -> String {
    d.pieces.iter().flat_map(|p| p.code.chars()).collect::<std::collections::BTreeSet<char>>().into_iter().collect()
}

/// None of the `n` codes of `what` was `misread`.
fn assert_read(what: &str, n: usize, misread: &[String]) {
    eprintln!("{} of {n} {what} read right", n - misread.len());
    assert!(misread.is_empty(), "{} of {n} {what} misread: {misread:#?}", misread.len());
}

/// The codes drawn in the assembly guide's PNG read as their files are
/// named (tesseract, on the black pixels around where the SVG puts each,
/// letters 22, 30 or 18 px tall, or 22 px with more room around: tesseract
/// reads the guide's "F4" of andorra as "F" at 22 and 30 px, and right at
/// 18 px), every one of them.
fn assert_guide_reads(out: &Path, d: &Designed) {
    use rayon::prelude::*;
    let svg = std::fs::read_to_string(out.join("assembly.svg")).unwrap();
    let file = std::io::BufReader::new(std::fs::File::open(out.join("assembly.png")).unwrap());
    let mut reader = png::Decoder::new(file).read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut buf).unwrap();
    let (w, ch) = (info.width as usize, info.color_type.samples());
    let grey: Vec<u8> = buf[..info.buffer_size()]
        .chunks(ch)
        .map(|p| p[..3.min(ch)].iter().map(|&v| v as u32).max().unwrap() as u8)
        .collect();
    let view: Vec<f64> = svg
        .split("viewBox=\"")
        .nth(1)
        .unwrap()
        .split('"')
        .next()
        .unwrap()
        .split(' ')
        .map(|v| v.parse().unwrap())
        .collect();
    let scale = w as f64 / view[2];
    let codes: std::collections::BTreeSet<&str> = d.pieces.iter().map(|p| p.code.as_str()).collect();
    let alphabet = code_alphabet(d);
    let drawn = common::ocr::drawn_texts(&svg, scale, |t| codes.contains(t));
    let (_tmp, dir) = ocr_dir();
    let misread: Vec<String> = drawn
        .par_iter()
        .enumerate()
        .filter_map(|(i, t)| {
            let stem = dir.join(format!("guide-{}-{i}-{}", d.pieces.len(), t.text));
            // Three sizes close around the text, and one with more of its
            // halo (a cropped edge cost andorra's `F2-C1R1` its last `1`
            // once; more room lets a neighbour's stroke in, as in the
            // andorra 1:50000 `F26` read as `F268`).
            let looks = [(22.0, 0.18), (30.0, 0.18), (18.0, 0.18), (22.0, 0.5)]
                .map(|(px, margin)| common::ocr::guide_crop(&grey, w, t, px, margin));
            let read = common::ocr::reads_in(&looks, &stem, 1, &alphabet, &t.text);
            read.err().map(|r| format!("{} read as {r:?} ({:.1} px)", t.text, t.size_px))
        })
        .collect();
    assert_read("codes in the guide", drawn.len(), &misread);
}

/// At least 90 % of the layer pieces whose footprint holds an 8 mm circle
/// have their code engraved.
fn assert_codes(d: &Designed) {
    let room = |p: &DesignedPiece| {
        p.footprint.0.iter().map(|q| landscaper_geom::pole_of_inaccessibility(q, 0.05, 20_000).1).fold(0.0, f64::max)
    };
    let big: Vec<&DesignedPiece> =
        d.pieces.iter().filter(|p| p.layer != "base" && p.kind == PieceKind::Solid && room(p) >= 4.0).collect();
    let coded = big.iter().filter(|p| p.label.is_some()).count();
    let missing: Vec<&str> = big.iter().filter(|p| p.label.is_none()).map(|p| p.code.as_str()).collect();
    eprintln!("codes on {coded} of {} layer pieces holding an 8 mm circle; without: {missing:?}", big.len());
    assert!(coded * 10 >= big.len() * 9, "codes on {coded} of {}: {missing:?}", big.len());
}

/// `check`'s estimate, made before anything is cut, is within 30 % of what
/// the build reports.
fn assert_estimate(cfg: &Config, report: &Report, cache: Option<&Path>) {
    let s = landscaper::build::check(cfg, cache, false).unwrap();
    let e = &s["estimate"];
    let t = &report.totals;
    for (what, estimate, built) in [
        ("pieces", e["pieces"].as_f64().unwrap(), t.pieces as f64),
        ("sessions", e["sessions"].as_f64().unwrap(), t.sessions as f64),
        ("filament (g)", e["filament_g"].as_f64().unwrap(), t.filament_g),
        ("print time (min)", e["print_minutes"].as_f64().unwrap(), t.print_minutes),
    ] {
        let error = estimate / built - 1.0;
        eprintln!(
            "{}: check estimates {what} {estimate:.0}, the build has {built:.0} ({:+.0} %)",
            cfg.name(),
            100.0 * error
        );
        // (counts of a small model may be off by two, which is more than 30 %)
        let counted = what == "pieces" || what == "sessions";
        assert!(
            error.abs() <= 0.3 || counted && (estimate - built).abs() <= 2.0,
            "{}: {what}: check estimates {estimate:.0}, the build has {built:.0}",
            cfg.name()
        );
    }
}

/// The print sessions: every piece in exactly one session, no two pieces of
/// a session overlapping or closer than the spacing (on their real
/// footprints), every plate inside the bed and the height limit, one material
/// per session, the assembly guide naming every piece once, and (if `slice`)
/// PrusaSlicer slicing every session file as it is.
fn check_sessions(cfg: &Config, report: &Report, out: &Path, d: &Designed, packed: &Packed, slice: Slice) {
    let params = pack_params(cfg);
    let dir = tempfile::tempdir().unwrap();
    // Every printable piece is in exactly one session.
    assert!(packed.unplaced.is_empty(), "unplaced: {:?}", packed.unplaced);
    let mut count: BTreeMap<&str, usize> = BTreeMap::new();
    for s in &packed.sessions {
        for pl in &s.placements {
            *count.entry(pl.code.as_str()).or_default() += 1;
        }
    }
    for piece in &d.pieces {
        assert_eq!(
            count.get(piece.code.as_str()),
            Some(&1),
            "{} is in {:?} sessions",
            piece.code,
            count.get(piece.code.as_str())
        );
    }
    assert_eq!(count.len(), d.pieces.len());
    assert_eq!(report.totals.sessions, packed.sessions.len());
    assert_eq!(report.totals.pieces, d.pieces.len());
    // (a model of a few pieces may print each alone: andorra's forest at 1:2000)
    assert!(report.totals.session_reduction >= 0.0 && report.totals.session_reduction < 1.0);
    assert!(report.totals.session_reduction > 0.0 || d.pieces.len() < 10);
    assert!(
        (report.totals.session_reduction - (1.0 - packed.sessions.len() as f64 / d.pieces.len() as f64)).abs() < 1e-9
    );

    let (w, dep) = match params.bed {
        Bed::Rectangle([w, d]) => (w, d),
        Bed::Circle(c) => (c, c),
    };
    let m = params.margin_mm;
    let mut scratch = Vec::new();
    let by_code: BTreeMap<&str, &landscaper_design::DesignedPiece> =
        d.pieces.iter().map(|p| (p.code.as_str(), p)).collect();
    for s in &packed.sessions {
        // One material, the session's.
        for pl in &s.placements {
            assert_eq!(by_code[pl.code.as_str()].material, s.material, "session {} mixes materials", s.index);
        }
        // The placed footprints are the pieces' own (turned, moved), not boxes.
        for pl in &s.placements {
            let a = by_code[pl.code.as_str()].printed().1.unsigned_area();
            assert!(
                (pl.footprint.unsigned_area() - a).abs() < 1e-6 * a.max(1.0),
                "{}: footprint area changed",
                pl.code
            );
        }
        // No two pieces overlap, and none is closer than the spacing.
        for i in 0..s.placements.len() {
            for j in i + 1..s.placements.len() {
                let (a, b) = (&s.placements[i], &s.placements[j]);
                let (ra, rb) = (a.footprint.bounding_rect().unwrap(), b.footprint.bounding_rect().unwrap());
                let g = params.spacing_mm;
                if ra.max().x + g < rb.min().x
                    || rb.max().x + g < ra.min().x
                    || ra.max().y + g < rb.min().y
                    || rb.max().y + g < ra.min().y
                {
                    continue;
                }
                let overlap = a.footprint.intersection(&b.footprint).unsigned_area();
                assert!(overlap < 1e-9, "session {}: {} and {} overlap by {overlap} mm²", s.index, a.code, b.code);
            }
        }
        // Apart footprints are nearest at a corner of one of them.
        let fps: Vec<&MultiPolygon<f64>> = s.placements.iter().map(|p| &p.footprint).collect();
        let owned = Owned::new(&fps);
        let g = params.spacing_mm;
        for (i, f) in fps.iter().enumerate() {
            for c in rings(f).flat_map(|r| r.0.iter()) {
                let dist = owned.others([c.x, c.y], i, g, &mut scratch);
                assert!(
                    dist >= g - 1e-3,
                    "session {}: {} is {dist} mm from a neighbour",
                    s.index,
                    s.placements[i].code
                );
            }
        }
        // The plate as written: inside the bed less its margin, and the height limit.
        let file = out.join(landscaper_pack::files::stl_path(s));
        let (plate, _) = landscaper_design::stl::read_stl(&std::fs::read(&file).unwrap()).unwrap();
        for v in &plate.vertices {
            assert!(
                v[0] >= m - 1e-3 && v[0] <= w - m + 1e-3 && v[1] >= m - 1e-3 && v[1] <= dep - m + 1e-3,
                "{}: {v:?}",
                file.display()
            );
            assert!(v[2] >= -1e-4 && v[2] <= params.max_height_mm + 1e-4, "{}: {v:?}", file.display());
        }
        if let Bed::Circle(c) = params.bed {
            for v in &plate.vertices {
                assert!((v[0] - c / 2.0).hypot(v[1] - c / 2.0) <= c / 2.0 - m + 1e-3);
            }
        }
    }

    // The assembly guide names every piece exactly once.
    let svg = std::fs::read_to_string(out.join("assembly.svg")).unwrap();
    for piece in &d.pieces {
        let n = svg.matches(&format!(">{}</text>", piece.code)).count();
        assert_eq!(n, 1, "{} appears {n} times in assembly.svg", piece.code);
    }
    assert!(out.join("assembly.png").exists() && out.join("sessions.svg").exists());

    // PrusaSlicer slices the sampled session files as they are: the settings are in the file,
    // and the pieces stay where the file puts them (the GUI does not rearrange on opening).
    if slice != Slice::None && tool("prusa-slicer") {
        let shells: Vec<&str> =
            d.pieces.iter().filter(|p| p.kind == PieceKind::Shell).map(|p| p.code.as_str()).collect();
        let size = |s: &&landscaper::report::SessionRecord| std::fs::metadata(out.join(&s.file)).unwrap().len();
        let mut picked: BTreeMap<&str, &landscaper::report::SessionRecord> = BTreeMap::new();
        for s in &report.sessions {
            let key = match slice {
                Slice::Shells if s.pieces.iter().any(|c| shells.contains(&c.as_str())) => "shells",
                Slice::Shells => continue,
                Slice::Only(materials) if !materials.contains(&s.material.as_str()) => continue,
                _ => s.material.as_str(),
            };
            if picked.get(key).is_none_or(|o| size(&s) < size(o)) {
                picked.insert(key, s);
            }
        }
        assert!(!picked.is_empty(), "no session to slice");
        for s in picked.into_values() {
            let started = std::time::Instant::now();
            let gcode = dir.path().join(format!("{}.gcode", s.index));
            let o = Command::new("prusa-slicer")
                .args(["--export-gcode", "--dont-arrange", "--output"])
                .arg(&gcode)
                .arg(out.join(&s.file))
                .env("QT_QPA_PLATFORM", "offscreen")
                .output()
                .unwrap();
            assert!(o.status.success(), "{}: {}", s.file, String::from_utf8_lossy(&o.stderr));
            let g = std::fs::read_to_string(&gcode).unwrap();
            assert!(g.contains("; estimated printing time"), "{}: no estimate in the G-code", s.file);
            std::fs::remove_file(&gcode).unwrap();
            eprintln!("{}: sliced {} ({}) in {:.1} s", cfg.name(), s.file, s.material, started.elapsed().as_secs_f64());
        }
    }
    eprintln!(
        "{}: {} pieces in {} sessions ({:.0} % fewer than one piece per session), {:.0} g, {:.1} h",
        cfg.name(),
        d.pieces.len(),
        packed.sessions.len(),
        100.0 * report.totals.session_reduction,
        report.totals.filament_g,
        report.totals.print_minutes / 60.0
    );
}

#[test]
fn andorra_pieces_print_and_fit() {
    if shared_data("andorra/andorra.osm.pbf").is_none() {
        return;
    }
    check_region(&root().join("configs/andorra.json"), Slice::PerMaterial);
}

/// The whole SRTM tile's Andorra at 1:50000 with every feature class: a
/// non-manifold bed cut once left a base piece out (exit 0); now every piece
/// is written and in a session, and nothing is lost silently.
#[test]
fn andorra_at_1_50000_builds_every_piece() {
    let (Some(hgt), Some(pbf)) = (shared_data("andorra/N42E001.hgt"), shared_data("andorra/andorra.osm.pbf")) else {
        return;
    };
    let text = format!(
        r#"{{ "name": "andorra50", "region": {{ "bbox": [1.45, 42.45, 1.70, 42.62] }}, "scale": 50000,
             "inputs": {{ "dem": [{:?}], "osm": [{:?}] }} }}"#,
        hgt.display().to_string(),
        pbf.display().to_string()
    );
    let cfg = Config::parse(&text, Path::new("andorra50.json")).unwrap();
    check_config(cfg, Slice::None);
}

/// A small area of andorra's forest at 1:2000, where Scots pine crowns
/// print true to scale (3.8 m is 1.9 mm): the stand's mean crown and density
/// are the species' within 15 and 20 %, and every piece prints (the relief
/// halved, so that no base piece is taller than the printer).
#[test]
fn andorra_forest_at_1_2000_grows_true_to_scale_trees() {
    let (Some(tif), Some(pbf)) = (shared_data("andorra/andorra_srtm3.tif"), shared_data("andorra/andorra.osm.pbf"))
    else {
        return;
    };
    let text = format!(
        r#"{{ "name": "andorra2000", "region": {{ "bbox": [1.575, 42.505, 1.580, 42.509] }}, "scale": 2000,
             "vertical_exaggeration": 0.5,
             "inputs": {{ "dem": [{:?}], "osm": [{:?}] }} }}"#,
        tif.display().to_string(),
        pbf.display().to_string()
    );
    let cfg = Config::parse(&text, Path::new("andorra2000.json")).unwrap();
    let pine = cfg.vegetation.species["needleleaved"].clone();
    let v = check_config(cfg, Slice::PerMaterial);
    let f = v.per_forest.iter().max_by(|a, b| a.area_ha.total_cmp(&b.area_ha)).expect("a forest");
    assert!(f.area_ha > 10.0 && f.symbolic == 1.0, "{f:?}");
    assert!((f.mean_crown_m / pine.crown_mean_m - 1.0).abs() <= 0.15, "{f:?}");
    assert!((f.density_per_ha / pine.density_per_ha - 1.0).abs() <= 0.2, "{f:?}");
}

#[test]
fn andorra_shells_on_pillars_print_and_fit() {
    if shared_data("andorra/andorra.osm.pbf").is_none() {
        return;
    }
    let mut cfg = Config::load(&root().join("configs/andorra.json")).unwrap();
    cfg.pillars.enabled = true;
    check_config(cfg, Slice::Shells);
}

#[test]
fn bayreuth_pieces_print_and_fit() {
    if shared_data("bayreuth/north-bayreuth.osm.pbf").is_none() {
        return;
    }
    // andorra slices every material; bayreuth the dense town's own: its
    // buildings with their roofs and its road network.
    check_region(&root().join("configs/bayreuth.json"), Slice::Only(&["buildings", "roads"]));
}

/// The synthetic coastal region (`common::coast`): the sea, its island and
/// mole, a lake, a road and a footway out onto the mole.
#[test]
fn coast_pieces_print_and_fit() {
    let dir = tempfile::tempdir().unwrap();
    let cfg = Config::load(&common::coast::write(dir.path(), "")).unwrap();
    check_config(cfg, Slice::PerMaterial);
}

#[test]
fn demo_pieces_print_and_fit() {
    let dir = tempfile::tempdir().unwrap();
    // Slicing is left to the two regions (CI's time); everything else is checked.
    check_region(&landscaper::demo::write_inputs(dir.path()).unwrap(), Slice::None);
}

#[test]
fn landscaper_demo_builds_a_whole_model_with_no_files() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("demo");
    let cache = dir.path().join("cache");
    let o = run_cli(&["demo", "--out", out.to_str().unwrap(), "--cache-dir", cache.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(text.contains("design") && text.contains("wrote"), "{text}");
    let r: serde_json::Value = serde_json::from_slice(&std::fs::read(out.join("report.json")).unwrap()).unwrap();
    let pieces = r["pieces"].as_array().unwrap();
    let layers: std::collections::BTreeSet<&str> = pieces.iter().map(|p| p["layer"].as_str().unwrap()).collect();
    for want in
        ["base", "water", "forest", "grass", "residential", "buildings", "roads", "paths", "waterways", "railways"]
    {
        assert!(layers.contains(want), "no {want} piece in {layers:?}");
    }
    assert!(pieces.iter().all(|p| p["file"].is_string()), "every piece is written");
    assert!(out.join("input/demo.json").exists() && out.join("model.3mf").exists());
    // Rebuilding the demo is all cache hits.
    let o = run_cli(&["demo", "--out", out.to_str().unwrap(), "--cache-dir", cache.to_str().unwrap(), "-q"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let r: serde_json::Value = serde_json::from_slice(&std::fs::read(out.join("report.json")).unwrap()).unwrap();
    assert!(r["stages"].as_array().unwrap().iter().all(|s| s["cache"] == "hit"), "{}", r["stages"]);
}
