//! The project's mesh checker: closedness, edge manifoldness, orientation,
//! degenerate and duplicate triangles, volume and size of a [`Solid`].

use std::collections::HashMap;

use crate::kernel::solid::Solid;

/// Triangles with less area than this (mm²) count as degenerate.
pub const DEGENERATE_AREA_MM2: f64 = 1e-12;

/// What [`check`] found.
#[derive(Clone, Debug, PartialEq)]
pub struct MeshReport {
    /// Number of triangles.
    pub triangles: usize,
    /// Edges used by exactly one triangle (holes in the surface).
    pub boundary_edges: usize,
    /// Edges used by more than two triangles.
    pub non_manifold_edges: usize,
    /// Edges used by two triangles in the same direction (inconsistent orientation).
    pub inconsistent_edges: usize,
    /// Triangles with a repeated vertex index or (nearly) zero area.
    pub degenerate_triangles: usize,
    /// Triangles with the same three vertices as an earlier one.
    pub duplicate_triangles: usize,
    /// Distinct vertex indices at the same position (used by some triangle):
    /// tools that match vertices by position (STL) would see a different mesh.
    pub coincident_vertices: usize,
    /// Connected bodies: sets of triangles joined through shared edges.
    pub bodies: usize,
    /// Signed volume (mm³): positive for an outward-oriented closed mesh.
    pub volume_mm3: f64,
    /// Bounding box `[min, max]` of the used vertices (mm).
    pub bbox: [[f64; 3]; 2],
}

impl MeshReport {
    /// Ok if the mesh is one body, closed, manifold, consistently oriented,
    /// free of degenerate and duplicate triangles, has a positive volume and
    /// fits in a printer volume of `max` (x, y, z extents in mm); else says
    /// what is wrong.
    pub fn is_printable(&self, max: [f64; 3]) -> Result<(), String> {
        let mut bad = Vec::new();
        if self.triangles == 0 {
            bad.push("it has no triangles".to_string());
        }
        let counts = [
            (self.boundary_edges, "boundary edges (not closed)"),
            (self.non_manifold_edges, "non-manifold edges (more than two triangles)"),
            (self.inconsistent_edges, "inconsistently oriented edges"),
            (self.degenerate_triangles, "degenerate triangles"),
            (self.duplicate_triangles, "duplicate triangles"),
            (self.coincident_vertices, "coincident vertices"),
        ];
        for (n, what) in counts {
            if n > 0 {
                bad.push(format!("{n} {what}"));
            }
        }
        if self.bodies > 1 {
            bad.push(format!("it is {} separate bodies", self.bodies));
        }
        if self.volume_mm3.is_nan() || self.volume_mm3 <= 0.0 {
            bad.push(format!("its volume is {} mm³ (inside out or empty)", self.volume_mm3));
        }
        let ext = [0, 1, 2].map(|k| self.bbox[1][k] - self.bbox[0][k]);
        if (0..3).any(|k| ext[k].is_nan() || ext[k] > max[k]) {
            bad.push(format!(
                "its size {:.2} × {:.2} × {:.2} mm exceeds the printer volume {} × {} × {} mm",
                ext[0], ext[1], ext[2], max[0], max[1], max[2]
            ));
        }
        if bad.is_empty() {
            Ok(())
        } else {
            Err(format!("not printable: {}", bad.join(", ")))
        }
    }
}

/// Checks a solid.
pub fn check(s: &Solid) -> MeshReport {
    let mut r = MeshReport {
        triangles: s.triangles.len(),
        boundary_edges: 0,
        non_manifold_edges: 0,
        inconsistent_edges: 0,
        degenerate_triangles: 0,
        duplicate_triangles: 0,
        coincident_vertices: 0,
        bodies: 0,
        volume_mm3: 0.0,
        bbox: [[f64::INFINITY; 3], [f64::NEG_INFINITY; 3]],
    };
    let nv = s.vertices.len() as u32;
    let mut used = vec![false; s.vertices.len()];
    // Undirected edge -> (uses a->b with a < b, uses b->a).
    let mut edges: HashMap<(u32, u32), (u32, u32)> = HashMap::with_capacity(s.triangles.len() * 2);
    let mut seen: HashMap<[u32; 3], ()> = HashMap::with_capacity(s.triangles.len());
    for t in &s.triangles {
        if t.iter().any(|&v| v >= nv) {
            r.degenerate_triangles += 1;
            continue;
        }
        for &v in t {
            used[v as usize] = true;
        }
        let mut key = *t;
        key.sort_unstable();
        if seen.insert(key, ()).is_some() {
            r.duplicate_triangles += 1;
        }
        let p = t.map(|v| s.vertices[v as usize]);
        let (u, w) = (sub(p[1], p[0]), sub(p[2], p[0]));
        let c = cross(u, w);
        let area = 0.5 * (c[0] * c[0] + c[1] * c[1] + c[2] * c[2]).sqrt();
        if t[0] == t[1] || t[1] == t[2] || t[0] == t[2] || area.is_nan() || area < DEGENERATE_AREA_MM2 {
            r.degenerate_triangles += 1;
        }
        count_edges(t, &mut edges);
    }
    for &(f, b) in edges.values() {
        match f + b {
            1 => r.boundary_edges += 1,
            2 if f == 2 || b == 2 => r.inconsistent_edges += 1,
            2 => {}
            _ => r.non_manifold_edges += 1,
        }
    }
    r.bodies = bodies(s);
    let mut positions: HashMap<[u64; 3], ()> = HashMap::new();
    for (i, v) in s.vertices.iter().enumerate() {
        if !used[i] {
            continue;
        }
        // Coincident as a print file (single precision) stores them.
        if positions.insert(v.map(|c| ((c as f32) + 0.0).to_bits() as u64), ()).is_some() {
            r.coincident_vertices += 1;
        }
        for (k, &c) in v.iter().enumerate() {
            r.bbox[0][k] = r.bbox[0][k].min(c);
            r.bbox[1][k] = r.bbox[1][k].max(c);
        }
    }
    // Volume by the divergence theorem, relative to the box's centre for precision.
    let o = [0, 1, 2].map(|k| if r.bbox[0][k].is_finite() { (r.bbox[0][k] + r.bbox[1][k]) / 2.0 } else { 0.0 });
    r.volume_mm3 = s
        .triangles
        .iter()
        .filter(|t| t.iter().all(|&v| v < nv))
        .map(|t| {
            let p = t.map(|v| sub(s.vertices[v as usize], o));
            dot(p[0], cross(p[1], p[2])) / 6.0
        })
        .sum();
    r
}

/// The number of sets of triangles joined through shared edges (triangles
/// with an index out of range are left out).
fn bodies(s: &Solid) -> usize {
    let nv = s.vertices.len() as u32;
    let tris: Vec<&[u32; 3]> = s.triangles.iter().filter(|t| t.iter().all(|&v| v < nv)).collect();
    let mut parent: Vec<u32> = (0..tris.len() as u32).collect();
    fn find(parent: &mut [u32], mut x: u32) -> u32 {
        while parent[x as usize] != x {
            parent[x as usize] = parent[parent[x as usize] as usize];
            x = parent[x as usize];
        }
        x
    }
    let mut first: HashMap<(u32, u32), u32> = HashMap::with_capacity(tris.len() * 2);
    for (i, t) in tris.iter().enumerate() {
        for k in 0..3 {
            let (a, b) = (t[k], t[(k + 1) % 3]);
            let j = *first.entry((a.min(b), a.max(b))).or_insert(i as u32);
            let (ra, rb) = (find(&mut parent, i as u32), find(&mut parent, j));
            if ra != rb {
                parent[ra.max(rb) as usize] = ra.min(rb);
            }
        }
    }
    (0..tris.len() as u32).filter(|&i| find(&mut parent, i) == i).count()
}

/// Counts the edges of `t` in `edges`: undirected edge (low, high) -> (uses
/// low -> high, uses high -> low).
fn count_edges(t: &[u32; 3], edges: &mut HashMap<(u32, u32), (u32, u32)>) {
    for k in 0..3 {
        let (a, b) = (t[k], t[(k + 1) % 3]);
        let e = edges.entry((a.min(b), a.max(b))).or_insert((0, 0));
        if a < b {
            e.0 += 1;
        } else {
            e.1 += 1;
        }
    }
}

fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
}

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// The edges of `s` that are not shared by exactly two oppositely oriented
/// triangles, as `(from, to, number of triangles using it)`, sorted: for
/// error messages and debugging, where [`check`] only counts them.
pub fn bad_edges(s: &Solid) -> Vec<([f64; 3], [f64; 3], u32)> {
    let mut edges: HashMap<(u32, u32), (u32, u32)> = HashMap::with_capacity(s.triangles.len() * 2);
    for t in &s.triangles {
        count_edges(t, &mut edges);
    }
    let mut out: Vec<([f64; 3], [f64; 3], u32)> = edges
        .iter()
        .filter(|(_, &(f, b))| !(f == 1 && b == 1))
        .map(|(&(a, b), &(f, r))| (s.vertices[a as usize], s.vertices[b as usize], f + r))
        .collect();
    out.sort_by(|x, y| {
        x.0.iter()
            .chain(&x.1)
            .zip(y.0.iter().chain(&y.1))
            .fold(std::cmp::Ordering::Equal, |o, (p, q)| o.then(p.total_cmp(q)))
    });
    out
}
