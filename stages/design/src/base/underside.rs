//! What is under a base piece's top: a flat bottom at z = 0 (with the
//! piece's code cut into it), or a thin shell's underside with its bosses
//! (pillar sockets, a code plate) hanging from it.

use std::collections::HashMap;

use geo::{BoundingRect, Contains};
use geo_types::{MultiPolygon, Point};
use landscaper_geom::Seg;

use crate::kernel::footprint::outline_segments;
use crate::kernel::planar::Planar;
use crate::kernel::solid::{Bottom, Surface};
use crate::DesignError;

/// What is under a base piece's top.
#[derive(Clone, Copy)]
pub enum Under<'a> {
    /// A flat bottom at z = 0, with an optional code (letters, depth in mm)
    /// cut into it.
    Flat(Option<(&'a MultiPolygon<f64>, f64)>),
    /// A thin shell's underside (paper §7.2): `surface`, lowered by
    /// each of `bosses` inside it.
    Shell {
        /// The underside (model mm).
        surface: &'a dyn Surface,
        /// Parts of the underside hanging lower: pillar sockets, code plates.
        bosses: &'a [Boss],
    },
}

/// A part of a shell's underside lowered by `depth_mm`: `area` less `minus`.
#[derive(Clone, Debug, PartialEq)]
pub struct Boss {
    /// Where the underside is lowered (model mm).
    pub area: MultiPolygon<f64>,
    /// Holes in it (a socket, the letters of a code).
    pub minus: MultiPolygon<f64>,
    /// How far it hangs below the underside (mm).
    pub depth_mm: f64,
}

/// The outline segments of every boss (constraints of the triangulation).
pub(crate) fn outlines(bosses: &[Boss]) -> Vec<Seg> {
    bosses.iter().flat_map(|b| outline_segments(&b.area).into_iter().chain(outline_segments(&b.minus))).collect()
}

/// A shell's underside over the triangulation `fine` (boundary edges
/// `walls`, directed edge → triangle `owner`): `surface` lowered by the
/// boss each triangle's centroid lies in, with vertical walls where two
/// triangles of different bosses meet. Each vertex has one copy per boss
/// around it; bosses never touch each other or the boundary, so at most two
/// meet at a vertex and every vertical edge has exactly two walls.
pub(crate) fn underside(
    fine: &Planar,
    walls: &[(u32, u32)],
    owner: &HashMap<(u32, u32), usize>,
    surface: &dyn Surface,
    bosses: &[Boss],
) -> Result<Bottom, DesignError> {
    let boxes: Vec<_> = bosses.iter().map(|b| b.area.bounding_rect()).collect();
    let region: Vec<usize> = fine
        .triangles
        .iter()
        .map(|t| {
            let p = t.map(|v| fine.points[v as usize]);
            let c = Point::new((p[0][0] + p[1][0] + p[2][0]) / 3.0, (p[0][1] + p[1][1] + p[2][1]) / 3.0);
            bosses
                .iter()
                .zip(&boxes)
                .position(|(b, r)| r.is_some_and(|r| r.contains(&c)) && b.area.contains(&c) && !b.minus.contains(&c))
                .map_or(0, |k| k + 1)
        })
        .collect();
    if walls.iter().any(|e| region[owner[e]] != 0) {
        return Err(DesignError::BadParams("a pillar socket or code plate reaches the piece's edge".into()));
    }
    let depth = |r: usize| if r == 0 { 0.0 } else { bosses[r - 1].depth_mm };
    let mut vertices: Vec<[f64; 3]> = Vec::new();
    let mut copy: HashMap<(u32, usize), u32> = HashMap::new();
    let mut at = |v: u32, r: usize, vertices: &mut Vec<[f64; 3]>| {
        *copy.entry((v, r)).or_insert_with(|| {
            let p = fine.points[v as usize];
            vertices.push([p[0], p[1], surface.height(p[0], p[1]) - depth(r)]);
            vertices.len() as u32 - 1
        })
    };
    let mut triangles = Vec::with_capacity(fine.triangles.len() + 64);
    for (ti, t) in fine.triangles.iter().enumerate() {
        let r = region[ti];
        let c = t.map(|v| at(v, r, &mut vertices));
        triangles.push([c[0], c[2], c[1]]);
        for k in 0..3 {
            let (a, b) = (t[k], t[(k + 1) % 3]);
            let Some(&t2) = owner.get(&(b, a)) else { continue };
            let r2 = region[t2];
            if r2 != r && a < b {
                // Between a -> b (this triangle on its left) and the other side.
                let (a1, b1) = (at(a, r, &mut vertices), at(b, r, &mut vertices));
                let (a2, b2) = (at(a, r2, &mut vertices), at(b, r2, &mut vertices));
                triangles.push([a1, b1, b2]);
                triangles.push([a1, b2, a2]);
            }
        }
    }
    let mut rim: Vec<(u32, u32)> = walls.iter().map(|&(a, _)| (a, at(a, 0, &mut vertices))).collect();
    rim.sort_unstable();
    rim.dedup();
    Ok(Bottom { vertices, triangles, rim })
}
