//! Limits on the work a config asks for, checked by `check` and `build`
//! alike before anything is read: a search or a model so large that the
//! build would run out of memory or time is a config error (exit 2) naming
//! the field, the limit and what to change.

/// Most rotations searched per grid (one per degree of [0°, 90°)).
pub(crate) const MAX_ROTATIONS: u32 = 90;

/// Most translations searched along each grid axis.
pub(crate) const MAX_TRANSLATIONS: u32 = 50;

/// Most grid configurations (rotations × translations²) searched per grid:
/// each costs one pass over the layer's rings (the default is 1,000).
pub(crate) const MAX_CONFIGURATIONS: u64 = 50_000;

/// The longest side of a model, mm (10 m: about 2,800 base pieces on the
/// paper's 200 × 250 mm printer).
pub(crate) const MAX_MODEL_SIDE_MM: f64 = 10_000.0;

/// The model's size on the print bed, mm (east–west, north–south), from the
/// region's extent on a sphere and the scale: good to a fraction of a per
/// cent, enough for a limit and an estimate.
pub(crate) fn model_size_mm(bbox: [f64; 4], scale: f64) -> [f64; 2] {
    let [x0, y0, x1, y1] = bbox;
    let m_per_deg = 6_371_008.8 * std::f64::consts::PI / 180.0;
    let east = (x1 - x0) * m_per_deg * ((y0 + y1) / 2.0).to_radians().cos();
    let north = (y1 - y0) * m_per_deg;
    [east / scale * 1000.0, north / scale * 1000.0]
}

/// What the limits look at: the search and the model's extent.
pub(crate) struct Work {
    /// `segmentation.rotations` and `translations`.
    pub rotations: u32,
    /// See `rotations`.
    pub translations: u32,
    /// The region's extent east–west and north–south, m.
    pub size_m: [f64; 2],
    /// The scale denominator.
    pub scale: f64,
    /// The side of a segment cell (the bed's largest square less margins), mm.
    pub cell_mm: f64,
}

/// The first limit `w` exceeds, as (field, message).
pub(crate) fn check(w: &Work) -> Result<(), (&'static str, String)> {
    let s = w;
    if s.rotations > MAX_ROTATIONS {
        return Err((
            "segmentation.rotations",
            format!("{} is more than {MAX_ROTATIONS} (one per degree); the default is 18 (every 5°)", s.rotations),
        ));
    }
    if s.translations > MAX_TRANSLATIONS {
        return Err((
            "segmentation.translations",
            format!("{} is more than {MAX_TRANSLATIONS} per axis; the paper uses 10", s.translations),
        ));
    }
    let configurations = s.rotations as u64 * (s.translations as u64).pow(2);
    if configurations > MAX_CONFIGURATIONS {
        return Err((
            "segmentation",
            format!(
                "{} rotations × {}² translations = {configurations} grid configurations per grid, more than \
                 {MAX_CONFIGURATIONS}; lower rotations or translations",
                s.rotations, s.translations
            ),
        ));
    }
    let scale = s.scale;
    let [w, d] = s.size_m.map(|m| m / scale * 1000.0);
    if w.max(d) > MAX_MODEL_SIDE_MM {
        let cell = s.cell_mm;
        let pieces = (w / cell).ceil() * (d / cell).ceil();
        let fit = (scale * w.max(d) / MAX_MODEL_SIDE_MM).ceil();
        return Err((
            "scale",
            format!(
                "1:{} makes the region a model of {:.1} × {:.1} m, about {pieces:.0} base pieces; at most {} m a \
                 side: use a scale of 1:{fit:.0} or more, or a smaller region",
                scale,
                w / 1000.0,
                d / 1000.0,
                MAX_MODEL_SIDE_MM / 1000.0
            ),
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_and_limits() {
        let bbox = [10.0, 0.0, 10.1, 0.1];
        let [w, d] = model_size_mm(bbox, 10000.0);
        // 0.1° of a great circle is 11.12 km: 1111.9 mm at 1:10000.
        assert!((w - 1111.9).abs() < 0.1 && (d - 1111.9).abs() < 0.1, "{w} {d}");
        let mut c = Work {
            rotations: 10,
            translations: 10,
            size_m: model_size_mm(bbox, 1000.0),
            scale: 1112.0,
            cell_mm: 190.0,
        };
        assert!(check(&c).is_ok(), "just under 10 m a side is allowed");
        c.scale = 1100.0;
        let (field, m) = check(&c).unwrap_err();
        assert_eq!(field, "scale");
        assert!(m.contains("1:1112"), "{m}");
        c.scale = 10000.0;
        c.rotations = 91;
        assert_eq!(check(&c).unwrap_err().0, "segmentation.rotations");
    }
}
