//! The session files and pictures: the 3MF opens as a zip with one named
//! object per piece inside the bed, the STL holds the plate, the SVGs name
//! every piece, the PNG renders, and PrusaSlicer slices a session.

mod common;

use std::io::Read;

use common::*;
use landscaper_design::{Designed, SkippedPiece};
use landscaper_model::NoProgress;
use landscaper_pack::{assembly_png, assembly_svg, pack, session_3mf, session_stl, sessions_svg, PackParams, Packed};

fn sample() -> (Designed, Packed, PackParams) {
    let mut d = mixed(40);
    d.summary.not_manifold.push(SkippedPiece { code: d.pieces[5].code.clone(), reason: "1 non-manifold edge".into() });
    let p = PackParams::default();
    let packed = pack(&d, &p, &NoProgress).unwrap();
    (d, packed, p)
}

/// The `name="…"` attributes and vertices (x, y, z) of each object of a 3MF.
fn read_3mf(bytes: &[u8]) -> Vec<(String, Vec<[f64; 3]>)> {
    let mut z = zip::ZipArchive::new(std::io::Cursor::new(bytes)).expect("a zip");
    for name in ["[Content_Types].xml", "_rels/.rels"] {
        assert!(z.by_name(name).is_ok(), "{name} missing");
    }
    let mut xml = String::new();
    z.by_name("3D/3dmodel.model").expect("model").read_to_string(&mut xml).unwrap();
    let attr = |s: &str, a: &str| -> String {
        let k = format!("{a}=\"");
        let i = s.find(&k).unwrap() + k.len();
        s[i..i + s[i..].find('"').unwrap()].to_string()
    };
    xml.split("<object ")
        .skip(1)
        .map(|obj| {
            let name = attr(obj, "name");
            let verts = obj
                .split("<vertex ")
                .skip(1)
                .map(|v| ["x", "y", "z"].map(|k| attr(v, k).parse::<f64>().unwrap()))
                .collect();
            (name, verts)
        })
        .collect()
}

#[test]
fn threemf_has_one_object_per_piece_inside_the_bed() {
    let (d, packed, p) = sample();
    let (w, dd) = p.bed_size();
    for s in &packed.sessions {
        let objects = read_3mf(&session_3mf(&d, s, &p));
        let names: Vec<&str> = objects.iter().map(|o| o.0.as_str()).collect();
        let codes: Vec<&str> = s.placements.iter().map(|p| p.code.as_str()).collect();
        assert_eq!(names, codes);
        for (name, verts) in &objects {
            assert!(!verts.is_empty());
            let zmin = verts.iter().map(|v| v[2]).fold(f64::INFINITY, f64::min);
            assert!(zmin.abs() < 1e-6, "{name}: lowest at {zmin}");
            for v in verts {
                assert!(v[0] >= 0.0 && v[0] <= w && v[1] >= 0.0 && v[1] <= dd && v[2] >= -1e-6, "{name}: {v:?}");
            }
        }
    }
}

#[test]
fn stl_is_the_plate() {
    let (d, packed, p) = sample();
    let (w, dd) = p.bed_size();
    let s = &packed.sessions[1];
    let (solid, _) = landscaper_design::stl::read_stl(&session_stl(&d, s)).expect("a binary STL");
    let tris: usize =
        s.placements.iter().map(|pl| d.pieces.iter().find(|x| x.code == pl.code).unwrap().solid.triangles.len()).sum();
    assert_eq!(solid.triangles.len(), tris);
    for v in &solid.vertices {
        assert!(v[0] >= p.margin_mm - 1e-3 && v[0] <= w - p.margin_mm + 1e-3 && v[1] >= 0.0 && v[1] <= dd);
    }
}

#[test]
fn not_manifold_pieces_are_left_out() {
    let (d, packed, _) = sample();
    let code = &d.pieces[5].code;
    assert!(packed.sessions.iter().all(|s| s.placements.iter().all(|p| &p.code != code)));
    let u = packed.unplaced.iter().find(|u| &u.code == code).expect("listed");
    assert!(u.reason.contains("mesh check"));
}

#[test]
fn assembly_svg_names_every_piece_once() {
    let (d, packed, _) = sample();
    let svg = assembly_svg(&d, &packed, &[]);
    assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"));
    let texts: Vec<&str> =
        svg.split("<text").skip(1).map(|t| &t[t.find('>').unwrap() + 1..t.find("</text>").unwrap()]).collect();
    for p in &d.pieces {
        assert_eq!(texts.iter().filter(|t| **t == p.code).count(), 1, "{}", p.code);
    }
    // The steps: the base first, then the layers in order, with a legend.
    let base = svg.find("Step 1: base").expect("step 1");
    let forest = svg.find("Step 2: forest").expect("step 2");
    assert!(base < forest);
    assert!(svg.contains("1. base: PLA white, 3 pieces"));
    // The piece left out is dashed and counted in the legend.
    assert!(svg.contains("stroke-dasharray") && svg.contains("1 not printed"));
}

#[test]
fn sessions_svg_shows_every_plate() {
    let (_, packed, p) = sample();
    let svg = sessions_svg(&packed, &p);
    for s in &packed.sessions {
        assert!(svg.contains(&format!("<g id=\"session-{}\">", s.index)));
        for pl in &s.placements {
            assert!(svg.contains(&format!(">{}</text>", pl.code)), "{}", pl.code);
        }
    }
    assert_eq!(svg.matches("<path ").count(), packed.sessions.iter().map(|s| s.placements.len()).sum::<usize>());
}

#[test]
fn assembly_png_renders() {
    let (d, packed, _) = sample();
    let png = assembly_png(&assembly_svg(&d, &packed, &[])).expect("png");
    assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
    // Width and height from the IHDR chunk: the longer side is the promised
    // size, or more where the smallest text would be under MIN_CAP_PX.
    let size = |png: &[u8]| {
        let w = u32::from_be_bytes(png[16..20].try_into().unwrap());
        let h = u32::from_be_bytes(png[20..24].try_into().unwrap());
        w.max(h)
    };
    assert!((landscaper_pack::ASSEMBLY_PX..=landscaper_pack::ASSEMBLY_MAX_PX).contains(&size(&png)), "{}", size(&png));
    // A 1000-unit guide whose smallest text is 2 units (cap height 0.7 em):
    // 1000 × MIN_CAP_PX / (2 × 0.7) px; one whose text is large: the promised size.
    let tiny = r#"<svg xmlns="http://www.w3.org/2000/svg" width="1000" height="500" viewBox="0 0 1000 500"><text x="10" y="10" font-size="2">B-C1R1</text><text x="10" y="30" font-size="20">Step</text></svg>"#;
    let want = (1000.0 * landscaper_pack::MIN_CAP_PX / 1.4).ceil() as u32;
    assert_eq!(size(&assembly_png(tiny).unwrap()), want);
    let large = tiny.replace("font-size=\"2\"", "font-size=\"30\"");
    assert_eq!(size(&assembly_png(&large).unwrap()), landscaper_pack::ASSEMBLY_PX);
    assert!(assembly_png("not svg").is_err());
}

/// Whether prusa-slicer runs; if not, `what` is reported as skipped (a
/// failure in CI).
fn slicer_found(what: &str) -> bool {
    let found = std::process::Command::new("prusa-slicer").arg("--help").env("QT_QPA_PLATFORM", "offscreen").output();
    if found.is_err() {
        landscaper_model::skip(&format!("prusa-slicer is not on PATH: {what}"));
    }
    found.is_ok()
}

#[test]
fn prusa_slicer_slices_a_session() {
    if !slicer_found("the slicing test") {
        return;
    }
    let d = designed(vec![
        flat("A", "base", "PLA", vec![rect(0.0, 0.0, 30.0, 20.0)], 4.0),
        flat("B", "base", "PLA", vec![ell(50.0, 0.0, 30.0, 30.0, 8.0)], 3.0),
        flat("C", "base", "PLA", vec![square_ring(100.0, 0.0, 25.0, 6.0)], 2.0),
    ]);
    let p = PackParams::default();
    let packed = pack(&d, &p, &NoProgress).unwrap();
    assert_eq!(packed.sessions.len(), 1);
    let s = &packed.sessions[0];
    let dir = tempfile::tempdir().unwrap();
    let mf = dir.path().join(format!("{}.3mf", s.file_stem));
    std::fs::write(&mf, session_3mf(&d, s, &p)).unwrap();
    let gcode = dir.path().join("plate.gcode");
    let e = landscaper_pack::slicer::slice(&mf, &gcode, &p).expect("slice");
    assert!(e.print_minutes > 1.0, "{e:?}");
    let g = e.filament_g.expect("filament [g]");
    assert!(g > 0.5 && g < 20.0, "{e:?}");
    // PrusaSlicer kept the objects where the file puts them: every extrusion is on the bed.
    let (w, dd) = p.bed_size();
    let text = std::fs::read_to_string(&gcode).unwrap();
    let mut moves = 0;
    for l in text.lines().filter(|l| l.starts_with("G1 ") && l.contains(" E")) {
        for word in l.split_whitespace() {
            let (axis, v) = word.split_at(1);
            let Ok(v) = v.parse::<f64>() else { continue };
            match axis {
                "X" => assert!((0.0..=w).contains(&v), "{l}"),
                "Y" => assert!((0.0..=dd).contains(&v), "{l}"),
                _ => continue,
            }
            moves += 1;
        }
    }
    assert!(moves > 100, "{moves} extrusion moves");
    // Our estimate is within a factor of three of the slicer's (setup time aside).
    let ours = s.filament_g;
    assert!(ours / g > 0.33 && ours / g < 3.0, "ours {ours} g, PrusaSlicer {g} g");
    println!(
        "session {}: ours {:.2} g {:.1} min, PrusaSlicer {g:.2} g {:.1} min",
        s.file_stem, ours, s.print_minutes, e.print_minutes
    );
}

#[test]
fn the_preview_shows_every_colour_shaded_and_is_deterministic() {
    // A red slab beside a blue one, seen from the south-west.
    let a = piece("A", "base", "red", [200, 30, 30], vec![rect(0.0, 0.0, 40.0, 40.0)], Plane(0.0, 0.0, 0.0), 10.0);
    let b = piece("B", "water", "blue", [30, 60, 200], vec![rect(50.0, 0.0, 40.0, 40.0)], Plane(0.0, 0.0, 0.0), 4.0);
    let d = designed(vec![a, b]);
    let all: Vec<_> = d.pieces.iter().collect();
    let png = landscaper_pack::preview_png(&all, 400).unwrap();
    assert_eq!(png, landscaper_pack::preview_png(&all, 400).unwrap(), "the same bytes every time");
    let img = resvg::tiny_skia::Pixmap::decode_png(&png).unwrap();
    assert_eq!(img.width().max(img.height()), 400);
    let px: Vec<[u32; 3]> = img.data().chunks(4).map(|c| [c[0], c[1], c[2]].map(u32::from)).collect();
    let share = |f: &dyn Fn(&[u32; 3]) -> bool| px.iter().filter(|p| f(p)).count() as f64 / px.len() as f64;
    let red = share(&|p| p[0] > 2 * p[2].max(10) && p[0] > 40);
    let blue = share(&|p| p[2] > 2 * p[0].max(10) && p[2] > 40);
    let white = share(&|p| *p == [255, 255, 255]);
    assert!(red > 0.1 && blue > 0.05 && white > 0.2, "red {red}, blue {blue}, white {white}");
    // Shaded: the tops and the two visible sides of a slab differ in brightness.
    let reds: std::collections::BTreeSet<u32> = px.iter().filter(|p| p[0] > 2 * p[2].max(10)).map(|p| p[0]).collect();
    assert!(reds.len() >= 3, "{reds:?}");
}

/// The extent along x (mm) of the extrusions on the first layer of `gcode`.
fn first_layer_width(gcode: &str) -> f64 {
    let (mut z, mut first, mut x) = (None::<f64>, None::<f64>, (f64::INFINITY, f64::NEG_INFINITY));
    for l in gcode.lines() {
        if let Some(v) = l.strip_prefix(";Z:") {
            z = v.trim().parse().ok();
            if first.is_none() {
                first = z;
            }
            continue;
        }
        if z.is_none() || z != first || !l.starts_with("G1 ") || !l.contains(" E") {
            continue;
        }
        for v in l.split_whitespace().filter_map(|w| w.strip_prefix('X')).filter_map(|v| v.parse::<f64>().ok()) {
            x = (x.0.min(v), x.1.max(v));
        }
    }
    x.1 - x.0
}

#[test]
fn the_session_file_asks_the_slicer_for_elephant_foot_compensation() {
    if !slicer_found("the elephant's-foot test") {
        return;
    }
    let d = designed(vec![flat("A", "base", "PLA", vec![rect(0.0, 0.0, 30.0, 20.0)], 2.0)]);
    let dir = tempfile::tempdir().unwrap();
    let mut widths = Vec::new();
    for foot in [0.0, 0.3] {
        let p = PackParams { elephant_foot_mm: foot, ..PackParams::default() };
        let packed = pack(&d, &p, &NoProgress).unwrap();
        let s = &packed.sessions[0];
        let bytes = session_3mf(&d, s, &p);
        let mut z = zip::ZipArchive::new(std::io::Cursor::new(&bytes[..])).unwrap();
        let mut config = String::new();
        z.by_name("Metadata/Slic3r_PE.config").unwrap().read_to_string(&mut config).unwrap();
        assert_eq!(config.contains("elefant_foot_compensation"), foot > 0.0, "{config}");
        let mf = dir.path().join(format!("{foot}.3mf"));
        std::fs::write(&mf, bytes).unwrap();
        let gcode = dir.path().join(format!("{foot}.gcode"));
        landscaper_pack::slicer::slice(&mf, &gcode, &p).expect("slice");
        widths.push(first_layer_width(&std::fs::read_to_string(&gcode).unwrap()));
    }
    // The piece may be turned on the plate: its first layer is 30 or 20 mm
    // wide less the extrusion; with the compensation 0.3 mm less each side.
    let narrower = widths[0] - widths[1];
    assert!((narrower - 0.6).abs() < 0.15, "first layer {widths:?} mm wide: {narrower} mm narrower");
    println!("first layer {:.3} mm wide, {:.3} mm with 0.3 mm compensation", widths[0], widths[1]);
}
