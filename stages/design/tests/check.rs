//! The checker catches what it should: it is what every other test relies on.

use landscaper_design::{check, extrude, ExtrudeOptions, Flat};
use landscaper_triangulate::synthetic::rect;

fn cube() -> landscaper_design::Solid {
    extrude(&rect(0.0, 0.0, 10.0, 10.0), &Flat(10.0), &Flat(0.0), &ExtrudeOptions::default()).unwrap()
}

#[test]
fn a_closed_solid_passes() {
    let r = check(&cube());
    assert_eq!(r.is_printable([200.0, 250.0, 200.0]), Ok(()));
    assert!((r.volume_mm3 - 1000.0).abs() < 1e-9);
}

#[test]
fn defects_are_found() {
    let mut s = cube();
    s.triangles.pop();
    let r = check(&s);
    assert_eq!(r.boundary_edges, 3);
    assert!(r.is_printable([1e3; 3]).unwrap_err().contains("boundary edges"));

    let mut s = cube();
    s.triangles[0].swap(0, 1);
    let r = check(&s);
    assert_eq!(r.inconsistent_edges, 3);

    let mut s = cube();
    let t = s.triangles[0];
    s.triangles.push(t);
    let r = check(&s);
    assert_eq!((r.duplicate_triangles, r.non_manifold_edges), (1, 3));

    let mut s = cube();
    s.triangles.push([0, 0, 1]);
    assert_eq!(check(&s).degenerate_triangles, 1);

    let mut s = cube();
    for t in &mut s.triangles {
        t.swap(0, 1);
    }
    assert!(check(&s).is_printable([1e3; 3]).unwrap_err().contains("volume"));

    let mut s = cube();
    let v = s.vertices[0];
    s.vertices.push(v);
    let n = s.vertices.len() as u32 - 1;
    for t in &mut s.triangles {
        for i in t.iter_mut() {
            if *i == 0 {
                *i = n;
                break;
            }
        }
        if t.contains(&n) {
            break;
        }
    }
    assert_eq!(check(&s).coincident_vertices, 1);

    assert!(check(&cube()).is_printable([200.0, 200.0, 9.0]).unwrap_err().contains("exceeds the printer volume"));
}
