//! The pack stage on synthetic design outputs: every piece placed once or
//! left out with a reason, no overlap and the spacing kept on the exact
//! footprints, inside the bed, height limit, one material a session,
//! determinism, and non-convex pieces packing tighter than their boxes.

mod common;

use std::collections::BTreeMap;

use common::*;
use geo::{Area, BooleanOps, Distance, Euclidean};
use landscaper_design::{Designed, SkippedPiece};
use landscaper_model::config::Bed;
use landscaper_model::NoProgress;
use landscaper_pack::{pack, session_solids, PackError, PackParams, Packed};

fn run(d: &Designed, p: &PackParams) -> Packed {
    pack(d, p, &NoProgress).expect("pack")
}

/// Every piece exactly once in a session or in `unplaced`.
fn each_once(d: &Designed, packed: &Packed) {
    let mut seen: BTreeMap<&str, usize> = BTreeMap::new();
    for s in &packed.sessions {
        for p in &s.placements {
            *seen.entry(&p.code).or_default() += 1;
        }
    }
    for u in &packed.unplaced {
        assert!(!u.reason.is_empty(), "{} has no reason", u.code);
        *seen.entry(&u.code).or_default() += 1;
    }
    for p in &d.pieces {
        assert_eq!(seen.get(p.code.as_str()), Some(&1), "{} is not placed exactly once", p.code);
    }
    assert_eq!(seen.len(), d.pieces.len());
}

/// The exact polygons: no overlap, at least the spacing apart, inside the printable area.
fn exact(packed: &Packed, p: &PackParams) {
    for s in &packed.sessions {
        for (i, a) in s.placements.iter().enumerate() {
            for b in &s.placements[..i] {
                let overlap = a.footprint.intersection(&b.footprint).unsigned_area();
                assert!(overlap < 1e-6, "session {}: {} and {} overlap by {overlap} mm²", s.index, a.code, b.code);
                for pa in &a.footprint.0 {
                    for pb in &b.footprint.0 {
                        let dist = Euclidean.distance(pa, pb);
                        assert!(
                            dist >= p.spacing_mm - 1e-3,
                            "session {}: {} and {} are {dist} mm apart",
                            s.index,
                            a.code,
                            b.code
                        );
                    }
                }
            }
            assert!(landscaper_pack::verify::in_printable(&a.footprint, p), "{} outside the printable area", a.code);
        }
    }
    assert_eq!(landscaper_pack::verify::problems(packed, p, 1e-3), Vec::<String>::new());
}

/// The session solids: inside the printable area (to 1 µm and f32), lowest point at 0.
fn solids_on_bed(d: &Designed, packed: &Packed, p: &PackParams) {
    let (w, dd) = p.bed_size();
    for s in &packed.sessions {
        for (code, solid) in session_solids(d, s) {
            let zmin = solid.vertices.iter().map(|v| v[2]).fold(f64::INFINITY, f64::min);
            assert!(zmin.abs() < 1e-9, "{code}: lowest point at {zmin}");
            for v in &solid.vertices {
                let ok = match p.bed {
                    Bed::Rectangle(_) => {
                        v[0] >= p.margin_mm - 1e-3
                            && v[1] >= p.margin_mm - 1e-3
                            && v[0] <= w - p.margin_mm + 1e-3
                            && v[1] <= dd - p.margin_mm + 1e-3
                    }
                    Bed::Circle(dia) => (v[0] - dia / 2.0).hypot(v[1] - dia / 2.0) <= dia / 2.0 - p.margin_mm + 1e-3,
                };
                assert!(ok, "session {} {code}: vertex {v:?} outside the printable area", s.index);
                assert!(v[2] <= s.height_mm + 1e-9 && s.height_mm <= p.max_height_mm);
            }
        }
    }
}

#[test]
fn mixed_pieces_on_a_rectangle() {
    let d = mixed(120);
    let p = PackParams::default();
    let packed = run(&d, &p);
    each_once(&d, &packed);
    exact(&packed, &p);
    solids_on_bed(&d, &packed, &p);
    assert!(packed.unplaced.is_empty(), "{:?}", packed.unplaced);
    assert!(packed.summary.sessions < 12, "{} sessions", packed.summary.sessions);
    let s = &packed.summary;
    assert_eq!(s.one_piece_per_session, d.pieces.len());
    assert!((s.session_reduction - (1.0 - s.sessions as f64 / s.pieces as f64)).abs() < 1e-12);
    assert_eq!(s.per_material.iter().map(|m| m.sessions).sum::<usize>(), s.sessions);
}

#[test]
fn mixed_pieces_on_a_circle() {
    let mut d = mixed(60);
    d.pieces.retain(|p| p.layer != "base");
    let p = PackParams { bed: Bed::Circle(180.0), spacing_mm: 2.0, rotation_step_deg: 30.0, ..PackParams::default() };
    let packed = run(&d, &p);
    each_once(&d, &packed);
    exact(&packed, &p);
    solids_on_bed(&d, &packed, &p);
    assert!(packed.unplaced.is_empty(), "{:?}", packed.unplaced);
}

#[test]
fn a_large_piece_fits_a_circle_at_its_centre() {
    // Needs a 159.74 mm circle: the printable circle is 160 mm, so only at the centre.
    let d = designed(vec![flat("BIG", "base", "PLA", vec![rect(0.0, 0.0, 112.9, 113.0)], 5.0)]);
    let p = PackParams { bed: Bed::Circle(170.0), ..PackParams::default() };
    let packed = run(&d, &p);
    assert_eq!(packed.sessions.len(), 1, "{:?}", packed.unplaced);
    exact(&packed, &p);
    solids_on_bed(&d, &packed, &p);
}

#[test]
fn materials_are_never_mixed() {
    let d = mixed(90);
    let packed = run(&d, &PackParams::default());
    let material: BTreeMap<&str, &str> = d.pieces.iter().map(|p| (p.code.as_str(), p.material.as_str())).collect();
    for s in &packed.sessions {
        for p in &s.placements {
            assert_eq!(material[p.code.as_str()], s.material, "session {} holds {}", s.index, p.code);
        }
        assert!(s.file_stem.starts_with(&format!("{:02}-", s.index)));
    }
    let stems: Vec<&str> = packed.sessions.iter().map(|s| s.file_stem.as_str()).collect();
    assert!(stems.contains(&"01-pla-white"), "{stems:?}");
    assert!(stems.iter().any(|s| s.ends_with("-pla-green")));
}

#[test]
fn tall_wide_broken_and_empty_pieces_are_left_out_with_a_reason() {
    let mut d = designed(vec![
        flat("OK", "base", "PLA", vec![rect(0.0, 0.0, 20.0, 20.0)], 10.0),
        flat("TALL", "base", "PLA", vec![rect(30.0, 0.0, 20.0, 20.0)], 60.0),
        flat("WIDE", "base", "PLA", vec![rect(0.0, 100.0, 300.0, 30.0)], 5.0),
        flat("BROKEN", "base", "PLA", vec![rect(60.0, 0.0, 20.0, 20.0)], 5.0),
    ]);
    d.summary.not_manifold.push(SkippedPiece { code: "BROKEN".into(), reason: "3 non-manifold edges".into() });
    let p = PackParams { max_height_mm: 50.0, ..PackParams::default() };
    let packed = run(&d, &p);
    each_once(&d, &packed);
    let why: BTreeMap<&str, &str> = packed.unplaced.iter().map(|u| (u.code.as_str(), u.reason.as_str())).collect();
    assert_eq!(why.len(), 3, "{why:?}");
    assert!(why["TALL"].contains("60.0 mm tall"), "{}", why["TALL"]);
    assert!(why["WIDE"].contains("no rotation"), "{}", why["WIDE"]);
    assert!(why["BROKEN"].contains("mesh check") && why["BROKEN"].contains("non-manifold"));
    assert_eq!(packed.summary.unplaced, 3);
    let circle = PackParams { bed: Bed::Circle(100.0), ..p };
    let packed = run(&d, &circle);
    let why: BTreeMap<&str, &str> = packed.unplaced.iter().map(|u| (u.code.as_str(), u.reason.as_str())).collect();
    assert!(why["WIDE"].contains("circle"), "{}", why["WIDE"]);
}

#[test]
fn terrain_following_pieces_are_dropped_to_the_bed() {
    let d = designed(vec![
        piece(
            "T1",
            "forest",
            "PLA green",
            [0, 128, 0],
            vec![ell(0.0, 0.0, 40.0, 30.0, 8.0)],
            Plane(25.0, 0.2, -0.1),
            1.2,
        ),
        piece(
            "T2",
            "forest",
            "PLA green",
            [0, 128, 0],
            vec![square_ring(50.0, 0.0, 30.0, 6.0)],
            Plane(40.0, -0.1, 0.3),
            1.2,
        ),
    ]);
    let p = PackParams::default();
    let packed = run(&d, &p);
    each_once(&d, &packed);
    solids_on_bed(&d, &packed, &p);
    let s = &packed.sessions[0];
    assert!(s.height_mm > 5.0 && s.height_mm < 20.0, "{}", s.height_mm);
    // Supports under the tilted bottoms count in the estimate.
    assert!(s.filament_g > 0.0 && s.print_minutes > 0.0);
}

#[test]
fn l_shapes_pack_tighter_than_their_boxes() {
    // Two 70 × 70 mm L's with 15 mm arms on a 100 × 100 bed (90 × 90 printable):
    // their boxes (2 × 4900 mm² > 8100 mm²) need two plates, the L's interlock on one.
    let d = designed(vec![
        flat("L1", "base", "PLA", vec![ell(0.0, 0.0, 70.0, 70.0, 15.0)], 5.0),
        flat("L2", "base", "PLA", vec![ell(100.0, 0.0, 70.0, 70.0, 15.0)], 5.0),
    ]);
    let p = PackParams { bed: Bed::Rectangle([100.0, 100.0]), ..PackParams::default() };
    let packed = run(&d, &p);
    let boxes: f64 = d
        .pieces
        .iter()
        .map(|p| geo::MinimumRotatedRect::minimum_rotated_rect(&p.footprint).unwrap().unsigned_area())
        .sum();
    assert!(boxes > 90.0 * 90.0, "{boxes}");
    assert_eq!(packed.sessions.len(), 1, "{packed:#?}");
    assert_eq!(packed.sessions[0].placements.len(), 2);
    assert_eq!(packed.summary.session_reduction, 0.5);
    exact(&packed, &p);
    solids_on_bed(&d, &packed, &p);
}

#[test]
fn small_pieces_go_into_a_ring_hole() {
    // A 90 mm ring with a 70 mm hole fills the printable 90 × 90: the squares must go inside.
    let mut v = vec![flat("RING", "base", "PLA", vec![square_ring(0.0, 0.0, 90.0, 10.0)], 5.0)];
    for k in 0..4 {
        v.push(flat(&format!("SQ{k}"), "base", "PLA", vec![rect(100.0 + 30.0 * k as f64, 0.0, 25.0, 25.0)], 5.0));
    }
    let d = designed(v);
    let p = PackParams { bed: Bed::Rectangle([100.0, 100.0]), ..PackParams::default() };
    let packed = run(&d, &p);
    assert_eq!(packed.sessions.len(), 1, "{packed:#?}");
    exact(&packed, &p);
}

#[test]
fn tight_pieces_fit_by_rotation() {
    let p = PackParams::default(); // printable 190 × 240
    let r = |a: f64| {
        let (s, c) = a.to_radians().sin_cos();
        let pts: Vec<[f64; 2]> = [[0.0, 0.0], [185.0, 0.0], [185.0, 232.0], [0.0, 232.0]]
            .iter()
            .map(|q| [c * q[0] - s * q[1] + 500.0, s * q[0] + c * q[1] + 300.0])
            .collect();
        poly(&pts, &[])
    };
    let d = designed(vec![
        flat("EXACT", "base", "PLA", vec![rect(0.0, 0.0, 190.0, 240.0)], 5.0),
        flat("TURNED", "base", "PLA", vec![rect(0.0, 0.0, 240.0, 190.0)], 5.0),
        flat("ODD", "base", "PLA", vec![r(7.3)], 5.0),
    ]);
    let packed = run(&d, &p);
    assert!(packed.unplaced.is_empty(), "{:?}", packed.unplaced);
    assert_eq!(packed.sessions.len(), 3);
    exact(&packed, &p);
    solids_on_bed(&d, &packed, &p);
    let odd = packed.sessions.iter().flat_map(|s| &s.placements).find(|p| p.code == "ODD").unwrap();
    assert!((odd.angle_deg.rem_euclid(90.0) - (90.0 - 7.3)).abs() < 0.01, "{}", odd.angle_deg);
}

#[test]
fn deterministic_bytes_whatever_the_threads() {
    let d = mixed(80);
    let p = PackParams::default();
    let a = run(&d, &p);
    let pool = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap();
    let b = pool.install(|| run(&d, &p));
    assert_eq!(a, b);
    for (x, y) in a.sessions.iter().zip(&b.sessions) {
        assert_eq!(landscaper_pack::session_3mf(&d, x, &p), landscaper_pack::session_3mf(&d, y, &p));
        assert_eq!(landscaper_pack::session_stl(&d, x), landscaper_pack::session_stl(&d, y));
    }
    assert_eq!(landscaper_pack::sessions_svg(&a, &p), landscaper_pack::sessions_svg(&b, &p));
    assert_eq!(landscaper_pack::assembly_svg(&d, &a, &[]), landscaper_pack::assembly_svg(&d, &b, &[]));
    let bytes = bincode::serde::encode_to_vec(&a, bincode::config::standard()).unwrap();
    let (back, _): (Packed, usize) = bincode::serde::decode_from_slice(&bytes, bincode::config::standard()).unwrap();
    assert_eq!(back, a);
}

#[test]
fn bad_params_are_errors() {
    let d = mixed(3);
    for p in [
        PackParams { spacing_mm: -1.0, ..PackParams::default() },
        PackParams { rotation_step_deg: 0.0, ..PackParams::default() },
        PackParams { bed: Bed::Rectangle([8.0, 100.0]), ..PackParams::default() },
        PackParams { infill: 1.5, ..PackParams::default() },
        PackParams { grid_mm: f64::NAN, ..PackParams::default() },
    ] {
        match pack(&d, &p, &NoProgress) {
            Err(PackError::BadParams(m)) => assert!(!m.is_empty()),
            other => panic!("{other:?}"),
        }
    }
    let mut dup = mixed(2);
    let c = dup.pieces[0].code.clone();
    dup.pieces[1].code = c;
    assert!(matches!(pack(&dup, &PackParams::default(), &NoProgress), Err(PackError::DuplicateCode(_))));
}

#[test]
fn progress_is_reported() {
    use std::sync::atomic::{AtomicU64, Ordering};
    struct Count(AtomicU64, AtomicU64);
    impl landscaper_model::ProgressSink for Count {
        fn phase(&self, msg: &str, len: u64) {
            assert_eq!(msg, "pack");
            self.0.store(len, Ordering::SeqCst);
        }
        fn inc(&self, n: u64) {
            self.1.fetch_add(n, Ordering::SeqCst);
        }
    }
    let d = mixed(10);
    let c = Count(AtomicU64::new(0), AtomicU64::new(0));
    pack(&d, &PackParams::default(), &c).unwrap();
    assert_eq!(c.0.load(Ordering::SeqCst), d.pieces.len() as u64);
    assert_eq!(c.1.load(Ordering::SeqCst), d.pieces.len() as u64);
}

#[test]
fn sessions_keep_within_the_cap_but_for_a_long_piece_alone() {
    // 20 small tiles (a few minutes each) and one tall block of a couple of hours.
    let mut pieces: Vec<_> =
        (0..20).map(|i| flat(&format!("T{i:02}"), "roads", "PLA", vec![rect(0.0, 0.0, 30.0, 30.0)], 6.0)).collect();
    pieces.push(flat("TALL", "roads", "PLA", vec![rect(0.0, 0.0, 60.0, 60.0)], 60.0));
    let d = designed(pieces);
    let free = run(&d, &PackParams::default());
    let minutes: Vec<f64> = free.sessions.iter().map(|s| s.print_minutes).collect();
    let total: f64 = minutes.iter().sum();
    assert_eq!(free.sessions.len(), 1, "without a tight cap one plate holds all: {minutes:?}");
    // A cap below the block's time, above any tile's: the tiles fill plates up
    // to it, the block is alone and over it.
    let tall = run(&designed(vec![d.pieces[20].clone()]), &PackParams::default()).summary.print_minutes;
    let cap = tall * 0.5;
    let p = PackParams { max_session_minutes: cap, ..PackParams::default() };
    let packed = run(&d, &p);
    each_once(&d, &packed);
    exact(&packed, &p);
    for s in &packed.sessions {
        let alone = s.placements.len() == 1;
        assert!(s.print_minutes <= cap + 1e-9 || alone, "session {} {:.0} min > {cap:.0}", s.index, s.print_minutes);
    }
    assert_eq!(packed.summary.long_pieces, vec!["TALL".to_string()]);
    // the tall piece alone, and the rest in sessions within the cap
    let rest = ((total - tall) / cap).ceil() as usize;
    assert!(packed.sessions.len() > rest, "{} sessions", packed.sessions.len());
    // The filament to buy: the estimate, 15 % more, rounded up to 0.1 kg.
    let m = &packed.summary.per_material[0];
    assert_eq!((m.first_session, m.sessions), (1, packed.sessions.len()));
    assert!(m.buy_kg >= m.filament_g * 1.15 / 1000.0 && m.buy_kg < m.filament_g * 1.15 / 1000.0 + 0.1 + 1e-9);
}
