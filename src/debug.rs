//! `--debug-geojson`: what each stage produced, in WGS84, for a GIS viewer.

use landscaper_ingest::{geojson_multipolygon, Ingested};
use landscaper_mark::Marked;
use landscaper_triangulate::Triangulated;
use serde_json::json;

/// `debug/ingest.geojson`: the classified features.
pub fn ingest(i: &Ingested) -> String {
    landscaper_ingest::geojson(&i.terrain)
}

/// `debug/mark.geojson`: every feature submesh (and the bare base) as the
/// polygons of its boundary loops, with its class, triangle count and the
/// chain of features that contain it.
pub fn mark(i: &Ingested, t: &Triangulated, m: &Marked) -> String {
    let terrain = &i.terrain;
    let features: Vec<_> = m
        .submeshes
        .iter()
        .map(|s| {
            let class = terrain.classes.get(s.class as usize).map(String::as_str).unwrap_or("base");
            let ancestors = if s.feature == u32::MAX { vec![] } else { landscaper_mark::ancestors(m, s.feature) };
            let mp = landscaper_mark::polygons(s, &t.mesh);
            json!({
                "type": "Feature",
                "properties": {
                    "class": class,
                    "feature": if s.feature == u32::MAX { None } else { Some(s.feature) },
                    "triangles": s.triangles.len(),
                    "ancestors": ancestors,
                },
                "geometry": { "type": "MultiPolygon", "coordinates": geojson_multipolygon(&mp, terrain) },
            })
        })
        .collect();
    serde_json::to_string(&json!({ "type": "FeatureCollection", "features": features })).expect("JSON")
}

/// `debug/segment.geojson`: every piece's footprint with its code and layer.
pub fn segment(i: &Ingested, s: &landscaper_segment::SegmentOutput) -> String {
    let features: Vec<_> = landscaper_segment::pieces_as_polygons(&s.layers, &s.segmented)
        .into_iter()
        .map(|(code, layer, mp)| {
            json!({
                "type": "Feature",
                "properties": { "code": code, "layer": layer },
                "geometry": { "type": "MultiPolygon", "coordinates": geojson_multipolygon(&mp, &i.terrain) },
            })
        })
        .collect();
    serde_json::to_string(&json!({ "type": "FeatureCollection", "features": features })).expect("JSON")
}
