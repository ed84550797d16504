//! `--debug-geojson`: the classified features in WGS84, for any GIS viewer.

use geo_types::{LineString, MultiPolygon};
use landscaper_model::Terrain;
use serde_json::{json, Value};

use crate::proj::Crs;

fn ring(ls: &LineString<f64>, t: &Terrain, crs: Crs) -> Value {
    Value::Array(
        ls.coords()
            .map(|c| {
                let [x, y] = t.frame.to_map(c.x, c.y);
                let (lon, lat) = crs.to_lonlat(x, y);
                json!([(lon * 1e8).round() / 1e8, (lat * 1e8).round() / 1e8])
            })
            .collect(),
    )
}

/// A MultiPolygon in model mm as GeoJSON coordinates in lon/lat.
pub fn multipolygon(mp: &MultiPolygon<f64>, t: &Terrain) -> Value {
    let crs = Crs::from_epsg(t.frame.epsg).expect("the frame's CRS was parsed from an EPSG code");
    Value::Array(
        mp.0.iter()
            .map(|p| {
                let mut rings = vec![ring(p.exterior(), t, crs)];
                rings.extend(p.interiors().iter().map(|r| ring(r, t, crs)));
                Value::Array(rings)
            })
            .collect(),
    )
}

/// The terrain's features (and its region) as a GeoJSON FeatureCollection.
pub fn geojson(t: &Terrain) -> String {
    let mut features = vec![json!({
        "type": "Feature",
        "properties": { "class": "region" },
        "geometry": { "type": "MultiPolygon", "coordinates": multipolygon(&MultiPolygon(vec![t.region.clone()]), t) },
    })];
    for f in &t.features {
        let sources: Vec<String> = f.sources.iter().map(|s| format!("{}/{}", s.kind, s.id)).collect();
        features.push(json!({
            "type": "Feature",
            "properties": { "class": t.classes[f.class as usize], "sources": sources, "attrs": f.attrs },
            "geometry": { "type": "MultiPolygon", "coordinates": multipolygon(&f.area, t) },
        }));
    }
    serde_json::to_string(&json!({ "type": "FeatureCollection", "features": features })).expect("JSON")
}
