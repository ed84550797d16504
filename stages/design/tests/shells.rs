//! Shells on pillars (paper §7.2) on a synthetic terrain 40 mm up: every
//! shell and pillar closed, every pillar standing in its socket with the
//! fit offset as clearance and its head on the socket's ceiling, far less
//! material than the solid base, and the height limit met by shells.

mod common;

use common::world::{params, sloped_world, tall_world, world};
use geo::{BoundingRect, Contains};
use landscaper_design::{check, design, Designed, DesignedPiece, PieceKind, Solid, PILLAR_LAYER};
use landscaper_model::NoProgress;

/// The heights at which the vertical line through `(x, y)` crosses `s`, sorted.
fn crossings(s: &Solid, x: f64, y: f64) -> Vec<f64> {
    let mut out = Vec::new();
    for t in &s.triangles {
        let [a, b, c] = t.map(|v| s.vertices[v as usize]);
        let d = (b[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (b[1] - a[1]);
        if d.abs() < 1e-12 {
            continue;
        }
        let u = ((x - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (y - a[1])) / d;
        let v = ((b[0] - a[0]) * (y - a[1]) - (x - a[0]) * (b[1] - a[1])) / d;
        if u >= 0.0 && v >= 0.0 && u + v <= 1.0 {
            out.push(a[2] + u * (b[2] - a[2]) + v * (c[2] - a[2]));
        }
    }
    out.sort_by(f64::total_cmp);
    out.dedup_by(|p, q| (*p - *q).abs() < 1e-9);
    out
}

fn printable(p: &DesignedPiece) {
    for s in std::iter::once(&p.solid).chain(p.lying.as_ref().map(|l| &l.solid)) {
        if let Err(e) = check(s).is_printable([1000.0; 3]) {
            panic!("{}: {e}", p.code);
        }
    }
}

#[test]
fn tall_base_pieces_become_shells_on_pillars_that_fit_their_sockets() {
    let (t, tri, seg) = tall_world();
    let mut p = params(0.4);
    let solid = design(&t, &tri, &seg, &p, &NoProgress).unwrap();
    p.pillars.enabled = true;
    let d = design(&t, &tri, &seg, &p, &NoProgress).unwrap();
    let bases = solid.pieces.iter().filter(|q| q.layer == "base").count();
    let shells: Vec<&DesignedPiece> = d.pieces.iter().filter(|q| q.kind == PieceKind::Shell).collect();
    assert_eq!(shells.len(), bases, "every base piece is a shell: {:?}", d.summary.not_shelled);
    assert_eq!(d.summary.shells, bases);
    let offset = p.fit_offset_mm;
    let pp = &p.pillars;
    for q in &d.pieces {
        printable(q);
    }
    let (mut before, mut after) = (0.0, 0.0);
    for shell in &shells {
        let pillars: Vec<&DesignedPiece> =
            d.pieces.iter().filter(|q| q.code.starts_with(&format!("{}-P", shell.code))).collect();
        assert!(pillars.len() >= 3, "{}: {} pillars", shell.code, pillars.len());
        assert!(shell.label.is_some(), "{}: its code is on a plate under it", shell.code);
        let replaced = shell.replaces.expect("a shell says what it replaces");
        before += replaced.volume_mm3;
        after += shell.volume_mm3;
        for pillar in &pillars {
            assert_eq!(pillar.kind, PieceKind::Pillar);
            assert!(shell.footprint.contains(&pillar.footprint), "{} stands under its shell", pillar.code);
            let b = pillar.footprint.bounding_rect().unwrap();
            let (c, half) = (b.center(), b.width() / 2.0);
            assert!(half * 2.0 >= pp.size_mm - 1e-6, "{}: {} mm wide", pillar.code, b.width());
            // The head bears on the socket's ceiling.
            let (x, y) = (c.x + 0.0137, c.y + 0.0213);
            let under = crossings(&pillar.solid, x, y);
            let above = crossings(&shell.solid, x, y);
            assert_eq!(under.len(), 2, "{}: {under:?}", pillar.code);
            assert!(under[0].abs() < 1e-9, "{} stands on the table", pillar.code);
            assert!((above[0] - under[1]).abs() < 1e-4, "{}: head {} vs ceiling {}", pillar.code, under[1], above[0]);
            // The socket is half the offset (the total play) wider than the
            // pillar on every side; just outside it the wall hangs the socket
            // depth down.
            for (dx, dy) in [(1.0, 0.0), (-1.0, 0.0), (0.0, 1.0), (0.0, -1.0)] {
                let at = |r: f64| (c.x + dx * r + dy * 0.0137, c.y + dy * r + dx * 0.0213);
                let (xi, yi) = at(half + offset / 2.0 - 0.02);
                let (xo, yo) = at(half + offset / 2.0 + 0.02);
                let (inside, wall) = (crossings(&shell.solid, xi, yi), crossings(&shell.solid, xo, yo));
                // (the top runs parallel to the underside: compare thicknesses)
                assert!(
                    ((wall[1] - wall[0]) - (inside[1] - inside[0]) - pp.socket_depth_mm).abs() < 1e-3,
                    "{}: socket ceiling {inside:?}, wall {wall:?}",
                    pillar.code
                );
                assert!(crossings(&pillar.solid, xi, yi).is_empty(), "{}: the clearance is empty", pillar.code);
            }
            // Printed lying down: its side is its height.
            let lying = check(&pillar.lying.as_ref().unwrap().solid);
            assert!(lying.bbox[0][2].abs() < 1e-9 && (lying.bbox[1][2] - 2.0 * half).abs() < 1e-4, "{lying:?}");
            assert!((lying.volume_mm3 - pillar.volume_mm3).abs() < 1e-6 * pillar.volume_mm3);
            after += pillar.volume_mm3;
        }
    }
    assert!(after < 0.25 * before, "shells and pillars take {after:.0} mm³ of the solid's {before:.0} mm³");
    assert!((d.summary.shelled_volume_mm3[0] - before).abs() < 1e-6 * before);
    assert!((d.summary.shelled_volume_mm3[1] - after).abs() < 1e-6 * before);
    // Layer pieces are as before.
    let layers = |d: &Designed| -> Vec<DesignedPiece> {
        d.pieces.iter().filter(|q| q.layer != "base" && q.kind == PieceKind::Solid).cloned().collect()
    };
    assert_eq!(layers(&d), layers(&solid));
    assert!(d.pieces.iter().all(|q| (q.kind == PieceKind::Pillar) == (q.layer == PILLAR_LAYER)));
}

#[test]
fn low_base_pieces_stay_solid_without_a_note() {
    let (t, tri, seg) = world();
    let mut p = params(0.4);
    p.pillars.enabled = true;
    let d = design(&t, &tri, &seg, &p, &NoProgress).unwrap();
    assert!(d.pieces.iter().all(|q| q.kind == PieceKind::Solid));
    assert!(d.summary.not_shelled.is_empty(), "{:?}", d.summary.not_shelled);
}

#[test]
fn pieces_taller_than_the_printer_become_shells_even_when_pillars_are_off() {
    let (t, tri, seg) = tall_world();
    let mut p = params(0.4);
    p.max_height_mm = 35.0;
    assert!(!p.pillars.enabled);
    let d = design(&t, &tri, &seg, &p, &NoProgress).unwrap();
    assert!(d.summary.too_tall.is_empty(), "{:?} {:?}", d.summary.too_tall, d.summary.not_shelled);
    assert!(d.summary.shells > 0);
    for q in &d.pieces {
        printable(q);
        let (s, _) = q.printed();
        let r = check(s);
        assert!(r.bbox[1][2] - r.bbox[0][2] <= 35.0, "{}: {:?}", q.code, r.bbox);
    }
    // A printer lower than the shells themselves: they stay too tall, and say why.
    p.max_height_mm = 3.0;
    let d = design(&t, &tri, &seg, &p, &NoProgress).unwrap();
    assert!(!d.summary.too_tall.is_empty());
    assert!(d.summary.not_shelled.iter().all(|n| n.reason.contains("mm tall")), "{:?}", d.summary.not_shelled);
}

#[test]
fn on_a_slope_the_pieces_too_tall_become_shells_with_pillars_where_it_is_high() {
    let (t, tri, seg) = sloped_world();
    let mut p = params(0.4);
    p.max_height_mm = 45.0;
    let d = design(&t, &tri, &seg, &p, &NoProgress).unwrap();
    assert!(d.summary.too_tall.is_empty(), "{:?} {:?}", d.summary.too_tall, d.summary.not_shelled);
    assert!(d.summary.shells > 0 && d.pieces.iter().any(|q| q.layer == "base" && q.kind == PieceKind::Solid));
    for q in &d.pieces {
        printable(q);
        let r = check(q.printed().0);
        assert!(r.bbox[1][2] - r.bbox[0][2] <= 45.0, "{}: {:?}", q.code, r.bbox);
        if q.kind == PieceKind::Shell {
            // Down to the floor between the pillars, never through the table.
            assert!(r.bbox[0][2] >= 1.0, "{}: {:?}", q.code, r.bbox);
            // The pillars stand where it is high: the lowest is above the socket depth.
            let pillars = d.pieces.iter().filter(|x| x.code.starts_with(&format!("{}-P", q.code)));
            for x in pillars {
                assert!(x.size_mm[2] >= p.pillars.socket_depth_mm + 1.0, "{}: {:?}", x.code, x.size_mm);
            }
        }
    }
}
