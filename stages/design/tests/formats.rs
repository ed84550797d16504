//! STL and 3MF output tests.

mod common;

use std::io::Read;

use common::{assert_printable, bumpy_tin};
use landscaper_design::stl::{read_stl, stl_bytes};
use landscaper_design::threemf::threemf_bytes;
use landscaper_design::{extrude, ExtrudeOptions, Flat, Solid, TinSurface};
use landscaper_triangulate::synthetic::rect;

fn pieces() -> Vec<Solid> {
    let tin = TinSurface::new(&bumpy_tin(25, 60.0));
    let o = ExtrudeOptions::default();
    vec![
        extrude(&rect(0.0, 0.0, 30.0, 30.0), &tin, &Flat(-2.0), &o).unwrap(),
        extrude(&rect(30.0, 0.0, 60.0, 30.0), &tin, &Flat(-2.0), &o).unwrap(),
        extrude(&rect(10.0, 35.0, 20.0, 45.0), &Flat(9.0), &Flat(1.0), &o).unwrap(),
    ]
}

#[test]
fn stl_round_trip() {
    for (i, s) in pieces().iter().enumerate() {
        let bytes = stl_bytes(s, &format!("piece-{i}"));
        assert_eq!(bytes.len(), 84 + 50 * s.triangles.len());
        assert!(!bytes.starts_with(b"solid"));
        assert_eq!(bytes, stl_bytes(s, &format!("piece-{i}")), "deterministic");
        let (back, normals) = read_stl(&bytes).unwrap();
        assert_eq!(back.triangles.len(), s.triangles.len());
        assert_eq!(back.vertices.len(), s.vertices.len(), "vertices merged or split by f32 rounding");
        let r = assert_printable(&back);
        let r0 = assert_printable(s);
        assert!((r.volume_mm3 - r0.volume_mm3).abs() / r0.volume_mm3 < 1e-5);
        for (t, (tb, n)) in s.triangles.iter().zip(back.triangles.iter().zip(&normals)) {
            for k in 0..3 {
                let (a, b) = (s.vertices[t[k] as usize], back.vertices[tb[k] as usize]);
                assert!((0..3).all(|c| (a[c] - b[c]).abs() < 1e-4));
            }
            let l = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
            assert!((l - 1.0).abs() < 1e-5);
        }
    }
}

#[test]
fn threemf_package_is_valid_and_deterministic() {
    let p = pieces();
    let objects: Vec<(String, &Solid, [u8; 3], String)> = vec![
        ("B-01".to_string(), &p[0], [200, 180, 150], "base".to_string()),
        ("B-02".to_string(), &p[1], [200, 180, 150], "base".to_string()),
        ("W-01 <lake & \"pond\">".to_string(), &p[2], [40, 90, 220], "water".to_string()),
    ];
    let bytes = threemf_bytes(&objects);
    assert_eq!(bytes, threemf_bytes(&objects), "deterministic");
    let mut zip = zip::ZipArchive::new(std::io::Cursor::new(&bytes)).unwrap();
    let names: Vec<String> = (0..zip.len()).map(|i| zip.by_index(i).unwrap().name().unwrap().to_string()).collect();
    assert_eq!(names, ["[Content_Types].xml", "_rels/.rels", "3D/3dmodel.model"]);
    let mut xml = String::new();
    zip.by_name("3D/3dmodel.model").unwrap().read_to_string(&mut xml).unwrap();
    let mut rels = String::new();
    zip.by_name("_rels/.rels").unwrap().read_to_string(&mut rels).unwrap();
    assert!(rels.contains("Target=\"/3D/3dmodel.model\""));

    use quick_xml::events::Event;
    let mut reader = quick_xml::Reader::from_str(&xml);
    let (mut objs, mut verts, mut tris, mut items, mut bases) = (Vec::new(), Vec::new(), Vec::new(), 0, Vec::new());
    let mut unit = String::new();
    let mut ns = String::new();
    loop {
        match reader.read_event().unwrap() {
            Event::Eof => break,
            Event::Start(e) | Event::Empty(e) => {
                let attr = |k: &str| {
                    e.attributes()
                        .map(|a| a.unwrap())
                        .find(|a| a.key.as_ref() == k)
                        .map(|a| a.normalized_value(quick_xml::XmlVersion::Implicit1_0).unwrap().to_string())
                };
                match e.name().as_ref() {
                    "model" => {
                        unit = attr("unit").unwrap();
                        ns = attr("xmlns").unwrap();
                    }
                    "base" => bases.push((attr("name").unwrap(), attr("displaycolor").unwrap())),
                    "object" => {
                        objs.push((attr("name").unwrap(), attr("pid").unwrap(), attr("pindex").unwrap()));
                        verts.push(0);
                        tris.push(0);
                    }
                    "vertex" => *verts.last_mut().unwrap() += 1,
                    "triangle" => *tris.last_mut().unwrap() += 1,
                    "item" => items += 1,
                    _ => {}
                }
            }
            _ => {}
        }
    }
    assert_eq!(unit, "millimeter");
    assert_eq!(ns, landscaper_design::threemf::CORE_NS);
    assert_eq!(bases, [("base".to_string(), "#C8B496FF".to_string()), ("water".to_string(), "#285ADCFF".to_string())]);
    assert_eq!(items, 3);
    assert_eq!(objs.len(), 3);
    assert_eq!(objs[2], ("W-01 <lake & \"pond\">".to_string(), "1".to_string(), "1".to_string()));
    assert_eq!(objs[1].2, "0");
    for (i, s) in p.iter().enumerate() {
        assert_eq!(verts[i], s.vertices.len());
        assert_eq!(tris[i], s.triangles.len());
    }
}
