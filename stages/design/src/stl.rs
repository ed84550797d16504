//! Binary STL: the writer for piece files and a reader for tests.

use std::collections::HashMap;

use crate::kernel::solid::Solid;

/// The binary STL of `s` (mm, f32), normals from the triangle winding. The
/// 80-byte header holds `name` (never starting with "solid", which some
/// readers take for ASCII STL). Deterministic.
pub fn stl_bytes(s: &Solid, name: &str) -> Vec<u8> {
    let mut out = Vec::with_capacity(84 + 50 * s.triangles.len());
    let mut header = format!("landscaper {name}").into_bytes();
    header.resize(80, b' ');
    out.extend_from_slice(&header);
    out.extend_from_slice(&(s.triangles.len() as u32).to_le_bytes());
    for t in &s.triangles {
        let p = t.map(|v| s.vertices[v as usize]);
        let (u, w) = ([0, 1, 2].map(|k| p[1][k] - p[0][k]), [0, 1, 2].map(|k| p[2][k] - p[0][k]));
        let n = [u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]];
        let l = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
        let n = if l > 0.0 { n.map(|c| c / l) } else { [0.0; 3] };
        for c in n.iter().chain(p.iter().flatten()) {
            out.extend_from_slice(&(*c as f32).to_le_bytes());
        }
        out.extend_from_slice(&0u16.to_le_bytes());
    }
    out
}

/// Reads a binary STL, merging vertices with identical coordinates (as STL
/// tools do). Returns the solid and the stored normals, or None if malformed.
pub fn read_stl(bytes: &[u8]) -> Option<(Solid, Vec<[f32; 3]>)> {
    let n = u32::from_le_bytes(bytes.get(80..84)?.try_into().ok()?) as usize;
    if bytes.len() != 84 + 50 * n {
        return None;
    }
    let f = |o: usize| f32::from_le_bytes(bytes[o..o + 4].try_into().unwrap_or([0; 4]));
    let mut index: HashMap<[u32; 3], u32> = HashMap::new();
    let mut s = Solid { vertices: Vec::new(), triangles: Vec::with_capacity(n) };
    let mut normals = Vec::with_capacity(n);
    for i in 0..n {
        let o = 84 + 50 * i;
        normals.push([f(o), f(o + 4), f(o + 8)]);
        let mut t = [0u32; 3];
        for (k, tk) in t.iter_mut().enumerate() {
            let v = [f(o + 12 + 12 * k), f(o + 16 + 12 * k), f(o + 20 + 12 * k)];
            *tk = *index.entry(v.map(|c| (c + 0.0).to_bits())).or_insert_with(|| {
                s.vertices.push(v.map(f64::from));
                (s.vertices.len() - 1) as u32
            });
        }
        s.triangles.push(t);
    }
    Some((s, normals))
}
