//! Rotations about the origin.

use geo_types::{Coord, LineString, MultiPolygon, Polygon};

/// A rotation about the origin, counter-clockwise, by its cosine and sine.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rot {
    /// cos θ.
    pub c: f64,
    /// sin θ.
    pub s: f64,
}

impl Rot {
    /// The rotation by `angle` radians.
    pub fn radians(angle: f64) -> Rot {
        Rot { c: angle.cos(), s: angle.sin() }
    }

    /// The rotation by `deg` degrees; multiples of 90° are exact.
    ///
    /// ```
    /// use landscaper_geom::Rot;
    /// assert_eq!(Rot::degrees(90.0).apply([1.0, 0.0]), [0.0, 1.0]);
    /// assert_eq!(Rot::degrees(-180.0).apply([1.0, 2.0]), [-1.0, -2.0]);
    /// ```
    pub fn degrees(deg: f64) -> Rot {
        let d = deg.rem_euclid(360.0);
        let exact = [(0.0, 1.0, 0.0), (90.0, 0.0, 1.0), (180.0, -1.0, 0.0), (270.0, 0.0, -1.0)];
        if let Some(&(_, c, s)) = exact.iter().find(|e| e.0 == d) {
            return Rot { c, s };
        }
        let (s, c) = d.to_radians().sin_cos();
        Rot { c, s }
    }

    /// `R·p`.
    pub fn apply(&self, p: [f64; 2]) -> [f64; 2] {
        [self.c * p[0] - self.s * p[1], self.s * p[0] + self.c * p[1]]
    }

    /// `R⁻¹·p`, the point turned back.
    ///
    /// ```
    /// let r = landscaper_geom::Rot::radians(0.3);
    /// let q = r.inverse(r.apply([2.0, 1.0]));
    /// assert!((q[0] - 2.0).abs() < 1e-12 && (q[1] - 1.0).abs() < 1e-12);
    /// ```
    pub fn inverse(&self, p: [f64; 2]) -> [f64; 2] {
        [self.c * p[0] + self.s * p[1], -self.s * p[0] + self.c * p[1]]
    }
}

/// `R·p + t` applied to every coordinate of `mp`.
pub fn transform(mp: &MultiPolygon<f64>, r: Rot, t: [f64; 2]) -> MultiPolygon<f64> {
    let ring = |ls: &LineString<f64>| {
        LineString(
            ls.0.iter()
                .map(|c| {
                    let q = r.apply([c.x, c.y]);
                    Coord { x: q[0] + t[0], y: q[1] + t[1] }
                })
                .collect(),
        )
    };
    MultiPolygon(
        mp.0.iter().map(|p| Polygon::new(ring(p.exterior()), p.interiors().iter().map(ring).collect())).collect(),
    )
}
