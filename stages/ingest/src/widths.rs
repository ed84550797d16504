//! The width of a path object (paper section 6.1). Its real width is the
//! `width` tag (metres, or feet written `12'`), else its `lanes` times a
//! lane's width, else its class's width for its value (`widths_m`), else
//! the class's default. It prints at least the class's minimum printed width
//! times the factor for its value (`min_width_factors`), so that a motorway
//! stays wider than a street where both are below the minimum at scale.
//! The clearance comes on top, as each side gives up half of it.

use landscaper_model::Frame;

use crate::osm::OsmObject;
use crate::params::ClassSelect;

/// The width (m) of one lane, for ways with a `lanes` tag.
pub(crate) const LANE_M: f64 = 3.0;

/// The outline width (mm) a path object of class `c` is buffered to:
/// its real width at scale, never less than its printed minimum plus the
/// clearance. `key` is the class's first tag key.
pub(crate) fn outline_mm(o: &OsmObject, key: &str, c: &ClassSelect, frame: &Frame) -> f64 {
    let value = o.tag(key);
    let factor = value.and_then(|v| c.min_width_factors.get(v)).copied().unwrap_or(1.0);
    let printed = (c.min_outline_mm - c.clearance_mm) * factor;
    frame.mm(real_width_m(o, value, c)).max(printed + c.clearance_mm)
}

/// The real width (m) of a path object whose class key has `value`.
fn real_width_m(o: &OsmObject, value: Option<&str>, c: &ClassSelect) -> f64 {
    if let Some(w) = o.tag("width").and_then(parse_width_m) {
        return w;
    }
    if let Some(n) = o.tag("lanes").and_then(|v| v.trim().parse::<u32>().ok()).filter(|n| (1..=20).contains(n)) {
        return n as f64 * LANE_M;
    }
    value.and_then(|v| c.widths_m.get(v)).copied().unwrap_or(c.width_m)
}

/// An OSM `width` value in metres: `7`, `7.5 m`, `7.5m`, `24'` (feet);
/// `None` for anything else or a width outside (0, 500) m.
pub(crate) fn parse_width_m(v: &str) -> Option<f64> {
    let v = v.trim();
    let (num, k) = match v.strip_suffix('\'') {
        Some(feet) => (feet, 0.3048),
        None => (v.strip_suffix('m').unwrap_or(v), 1.0),
    };
    let w = num.trim().parse::<f64>().ok()? * k;
    (w.is_finite() && w > 0.0 && w < 500.0).then_some(w)
}

#[cfg(test)]
mod tests {
    use super::{outline_mm, parse_width_m};
    use crate::osm::{ObjKind, OsmGeometry, OsmId, OsmObject};
    use crate::params::{ClassSelect, IngestParams};
    use landscaper_model::{Config, Frame};

    #[test]
    fn widths_parse_as_osm_writes_them() {
        for (v, want) in [("7", Some(7.0)), ("7.5 m", Some(7.5)), ("7.5m", Some(7.5)), ("10'", Some(3.048))] {
            assert_eq!(parse_width_m(v), want, "{v}");
        }
        for v in ["", "wide", "-3", "0", "3;4", "1e9", "NaN"] {
            assert_eq!(parse_width_m(v), None, "{v}");
        }
    }

    /// The default classes (0.8 mm printed minimum, 0.4 mm clearance).
    fn class(name: &str) -> ClassSelect {
        let text = r#"{ "region": { "bbox": [1.5, 42.5, 1.52, 42.51] }, "inputs": { "dem": ["x.tif"] } }"#;
        let cfg = Config::parse(text, std::path::Path::new("m.json")).unwrap();
        IngestParams::from_config(&cfg).classes.into_iter().find(|c| c.name == name).unwrap()
    }

    fn way(tags: &[(&str, &str)]) -> OsmObject {
        let mut tags: Vec<(String, String)> = tags.iter().map(|(k, v)| (k.to_string(), v.to_string())).collect();
        tags.sort();
        OsmObject {
            id: OsmId { kind: ObjKind::Way, id: 1 },
            tags,
            geometry: OsmGeometry::Line(geo_types::LineString::new(Vec::new())),
        }
    }

    fn frame(scale: f64) -> Frame {
        Frame { epsg: 32631, origin: [0.0, 0.0], scale, exaggeration: 1.0, datum_m: 0.0, base_mm: 3.0 }
    }

    #[test]
    fn the_hierarchy_survives_below_the_minimum_and_real_widths_win_above_it() {
        let mut roads = class("roads");
        roads.min_width_factors =
            [("residential", 1.2), ("primary", 2.0), ("motorway", 2.4)].map(|(k, f)| (k.to_string(), f)).into();
        let w = |tags: &[(&str, &str)], scale: f64| outline_mm(&way(tags), "highway", &roads, &frame(scale));
        let near = |a: f64, b: f64| (a - b).abs() < 1e-9;
        // 1:10000: every real width is under the minimum; the factors order them.
        for (value, want) in
            [("service", 0.8 + 0.4), ("residential", 0.96 + 0.4), ("primary", 1.6 + 0.4), ("motorway", 1.92 + 0.4)]
        {
            let got = w(&[("highway", value)], 10000.0);
            assert!(near(got, want), "{value}: {got} mm, not {want}");
        }
        // A width tag wins over the table where it is wider than the minimum.
        assert!(near(w(&[("highway", "residential"), ("width", "30")], 10000.0), 3.0));
        // 1:2000: real widths at scale, from `width`, then `lanes`, then the table.
        assert!(near(w(&[("highway", "primary")], 2000.0), 6.0));
        assert!(near(w(&[("highway", "primary"), ("lanes", "6")], 2000.0), 9.0));
        assert!(near(w(&[("highway", "primary"), ("lanes", "6"), ("width", "40'")], 2000.0), 6.096));
        assert!(near(w(&[("highway", "primary"), ("width", "broad")], 2000.0), 6.0));
        // Paths have no factors: the printed minimum plus the clearance.
        let paths = class("paths");
        assert!(near(outline_mm(&way(&[("highway", "footway")]), "highway", &paths, &frame(10000.0)), 1.2));
    }
}
