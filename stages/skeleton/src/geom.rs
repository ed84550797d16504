//! Small planar vector helpers and the predicates the cleaning and the
//! validation share.

/// A point or vector `[x, y]`.
pub(crate) type P = [f64; 2];

pub(crate) fn sub(a: P, b: P) -> P {
    [a[0] - b[0], a[1] - b[1]]
}

pub(crate) fn add(a: P, b: P) -> P {
    [a[0] + b[0], a[1] + b[1]]
}

pub(crate) fn mul(a: P, s: f64) -> P {
    [a[0] * s, a[1] * s]
}

pub(crate) fn dot(a: P, b: P) -> f64 {
    a[0] * b[0] + a[1] * b[1]
}

pub(crate) fn cross(a: P, b: P) -> f64 {
    a[0] * b[1] - a[1] * b[0]
}

pub(crate) fn norm(a: P) -> f64 {
    a[0].hypot(a[1])
}

pub(crate) fn dist(a: P, b: P) -> f64 {
    norm(sub(a, b))
}

pub(crate) fn mid(a: P, b: P) -> P {
    [0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1])]
}

/// The signed area of a ring (positive when counter-clockwise).
pub(crate) fn signed_area(ring: &[P]) -> f64 {
    let n = ring.len();
    let mut s = 0.0;
    for i in 0..n {
        let a = ring[i];
        let b = ring[(i + 1) % n];
        s += cross(a, b);
    }
    0.5 * s
}

/// Whether `p` is inside the ring (crossing number; boundary undefined).
pub(crate) fn point_in_ring(p: P, ring: &[P]) -> bool {
    let n = ring.len();
    let mut inside = false;
    for i in 0..n {
        let a = ring[i];
        let b = ring[(i + 1) % n];
        if (a[1] > p[1]) != (b[1] > p[1]) {
            let x = a[0] + (p[1] - a[1]) / (b[1] - a[1]) * (b[0] - a[0]);
            if p[0] < x {
                inside = !inside;
            }
        }
    }
    inside
}

/// The distance from `p` to the segment `a b`.
pub(crate) fn point_segment_distance(p: P, a: P, b: P) -> f64 {
    let ab = sub(b, a);
    let l2 = dot(ab, ab);
    if l2 <= 0.0 {
        return dist(p, a);
    }
    let s = (dot(sub(p, a), ab) / l2).clamp(0.0, 1.0);
    dist(p, add(a, mul(ab, s)))
}

/// The distance from `p` to the boundary of the ring.
pub(crate) fn ring_distance(p: P, ring: &[P]) -> f64 {
    let n = ring.len();
    (0..n).map(|i| point_segment_distance(p, ring[i], ring[(i + 1) % n])).fold(f64::INFINITY, f64::min)
}

/// Whether the segments `a b` and `c d` cross properly: each one's endpoints
/// lie strictly (more than `tol`) on both sides of the other's line.
pub(crate) fn segments_cross(a: P, b: P, c: P, d: P, tol: f64) -> bool {
    let side = |p: P, q: P, r: P| {
        let l = dist(p, q);
        if l <= 0.0 {
            0.0
        } else {
            cross(sub(q, p), sub(r, p)) / l
        }
    };
    let (d1, d2) = (side(a, b, c), side(a, b, d));
    let (d3, d4) = (side(c, d, a), side(c, d, b));
    let opposite = |x: f64, y: f64| (x > tol && y < -tol) || (x < -tol && y > tol);
    opposite(d1, d2) && opposite(d3, d4)
}

/// The distance between the segments `a b` and `c d` (0 when they cross).
pub(crate) fn segment_distance(a: P, b: P, c: P, d: P) -> f64 {
    if segments_cross(a, b, c, d, 0.0) {
        return 0.0;
    }
    point_segment_distance(a, c, d)
        .min(point_segment_distance(b, c, d))
        .min(point_segment_distance(c, a, b))
        .min(point_segment_distance(d, a, b))
}

/// The axis-aligned bounding box `[min, max]` of the points.
pub(crate) fn bbox<'a>(pts: impl IntoIterator<Item = &'a P>) -> [P; 2] {
    let mut lo = [f64::INFINITY; 2];
    let mut hi = [f64::NEG_INFINITY; 2];
    for p in pts {
        for k in 0..2 {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    [lo, hi]
}
