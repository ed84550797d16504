//! Checks of single config fields that need more than a range: the model's
//! name (it becomes a folder) and the region polygon (it must be simple).

/// A region polygon must be simple: no edge crosses or touches another but
/// its neighbours at their shared corner, and it encloses an area (a
/// bow-tie's two halves cancel, so its area is about 0).
pub(crate) fn check_simple(ring: &[[f64; 2]]) -> Result<(), String> {
    let n = ring.len();
    let cross = |o: [f64; 2], a: [f64; 2], b: [f64; 2]| (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
    for i in 0..n {
        let (a, b) = (ring[i], ring[(i + 1) % n]);
        for j in i + 1..n {
            if j == i + 1 || (i == 0 && j == n - 1) {
                continue; // neighbours share a corner
            }
            let (c, d) = (ring[j], ring[(j + 1) % n]);
            let (d1, d2) = (cross(a, b, c), cross(a, b, d));
            let (d3, d4) = (cross(c, d, a), cross(c, d, b));
            if d1 * d2 <= 0.0 && d3 * d4 <= 0.0 && !(d1 == 0.0 && d2 == 0.0 && !overlap(a, b, c, d)) {
                return Err(format!(
                    "edge {} ({}, {})–({}, {}) crosses edge {} ({}, {})–({}, {}); list the corners in order \
                     around the region, without crossing edges",
                    i + 1,
                    a[0],
                    a[1],
                    b[0],
                    b[1],
                    j + 1,
                    c[0],
                    c[1],
                    d[0],
                    d[1]
                ));
            }
        }
    }
    let twice: f64 = (0..n).map(|i| cross([0.0, 0.0], ring[i], ring[(i + 1) % n])).sum();
    if twice.abs() / 2.0 < 1e-12 {
        return Err("encloses no area; give at least three corners around the region".into());
    }
    Ok(())
}

/// Whether two collinear segments share a stretch or a point.
fn overlap(a: [f64; 2], b: [f64; 2], c: [f64; 2], d: [f64; 2]) -> bool {
    let k = if (b[0] - a[0]).abs() >= (b[1] - a[1]).abs() { 0 } else { 1 };
    let (lo, hi) = (a[k].min(b[k]), a[k].max(b[k]));
    c[k].min(d[k]) <= hi && c[k].max(d[k]) >= lo
}

/// A model's name becomes a folder and file names: one path component.
pub(crate) fn check_name(name: &str) -> Result<(), String> {
    let why = if name.is_empty() {
        "is empty"
    } else if name == "." || name == ".." {
        "is a directory reference"
    } else if name.contains(['/', '\\']) {
        "contains a path separator"
    } else if name.chars().any(char::is_control) {
        "contains a control character"
    } else if name.len() > 200 {
        "is longer than 200 bytes"
    } else {
        return Ok(());
    };
    Err(format!(
        "{name:?} {why}; the name becomes the output folder and file names: use letters, digits, `-`, `_` or \
         spaces (set `output.dir` or `--out` to write elsewhere)"
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_bow_tie_crosses_itself() {
        let bow = [[1.56, 42.50], [1.62, 42.55], [1.62, 42.50], [1.56, 42.55]];
        let e = check_simple(&bow).unwrap_err();
        assert!(e.contains("edge 1") && e.contains("crosses edge 3"), "{e}");
        assert!(check_simple(&[[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]]).is_ok());
        // A concave L is fine; a spike back along an edge is not.
        let l = [[0.0, 0.0], [2.0, 0.0], [2.0, 1.0], [1.0, 1.0], [1.0, 2.0], [0.0, 2.0]];
        assert!(check_simple(&l).is_ok());
        assert!(check_simple(&[[0.0, 0.0], [2.0, 0.0], [1.0, 0.0], [1.0, 1.0]]).is_err());
        // Collinear corners enclose nothing.
        assert!(check_simple(&[[0.0, 0.0], [1.0, 0.0], [2.0, 0.0]]).unwrap_err().contains("no area"));
    }

    #[test]
    fn a_name_is_one_path_component() {
        assert!(check_name("andorra 1-25000").is_ok());
        assert!(check_name("../x").unwrap_err().contains("path separator"));
    }
}
