//! The region of a model: a lon/lat box or polygon, or a rectangle in the
//! model's CRS, with its checks.

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use crate::fields::check_simple;

/// The region: a lon/lat bounding box or polygon, or a rectangle in the
/// model's CRS.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields, rename_all = "snake_case")]
pub enum Region {
    /// `[lon_min, lat_min, lon_max, lat_max]` in degrees (WGS84).
    Bbox([f64; 4]),
    /// A closed ring of `[lon, lat]` points (WGS84); the last point may repeat the first.
    Polygon(Vec<[f64; 2]>),
    /// `[x_min, y_min, x_max, y_max]` in metres in the model's `crs` (which
    /// must be given): the model is exactly this rectangle at scale (a lon/lat
    /// box comes out skewed by the meridians' convergence).
    Rect([f64; 4]),
}

impl Region {
    /// The region's outline as a ring of points (not repeated at the end):
    /// lon/lat, or for a `rect` metres in the model's CRS.
    pub fn ring(&self) -> Vec<[f64; 2]> {
        match self {
            Region::Rect([x0, y0, x1, y1]) | Region::Bbox([x0, y0, x1, y1]) => {
                vec![[*x0, *y0], [*x1, *y0], [*x1, *y1], [*x0, *y1]]
            }
            Region::Polygon(p) => {
                let mut p = p.clone();
                if p.len() > 1 && p.first() == p.last() {
                    p.pop();
                }
                p
            }
        }
    }

    /// The region's extent east–west and north–south, metres: exact for a
    /// `rect`, on a sphere for a lon/lat region (good to a fraction of a
    /// per cent).
    pub fn size_m(&self) -> [f64; 2] {
        match self {
            Region::Rect([x0, y0, x1, y1]) => [x1 - x0, y1 - y0],
            _ => crate::limits::model_size_mm(self.bbox(), 1000.0),
        }
    }

    /// `[min, min, max, max]` of the region's [`ring`](Region::ring).
    pub fn bbox(&self) -> [f64; 4] {
        let r = self.ring();
        let mut b = [f64::INFINITY, f64::INFINITY, f64::NEG_INFINITY, f64::NEG_INFINITY];
        for [x, y] in r {
            b = [b[0].min(x), b[1].min(y), b[2].max(x), b[3].max(y)];
        }
        b
    }

    /// Checks the region (`has_crs`: the config names the model CRS a
    /// `rect` needs), as (field, message).
    pub fn check(&self, has_crs: bool) -> Result<(), (&'static str, String)> {
        if let Region::Rect([x0, y0, x1, y1]) = *self {
            if !has_crs {
                return Err((
                    "region.rect",
                    "is in metres of the model CRS: set `crs` too (e.g. \"EPSG:2154\")".into(),
                ));
            }
            if !(x0 < x1 && y0 < y1) {
                return Err(("region.rect", "must be [x_min, y_min, x_max, y_max] with min < max".into()));
            }
            return Ok(());
        }
        let ring = self.ring();
        if ring.len() < 3 {
            return Err(("region.polygon", "needs at least 3 distinct points".into()));
        }
        for [lon, lat] in &ring {
            if !(-180.0..=180.0).contains(lon) || !(-84.0..=84.0).contains(lat) {
                return Err((
                    "region",
                    format!("point ({lon}, {lat}) is outside lon -180..180, lat -84..84 (UTM range)"),
                ));
            }
        }
        if let Region::Polygon(_) = self {
            check_simple(&ring).map_err(|m| ("region.polygon", m))?;
        }
        if let Region::Bbox([x0, y0, x1, y1]) = *self {
            if x0 >= x1 || y0 >= y1 {
                return Err(("region.bbox", "must be [lon_min, lat_min, lon_max, lat_max] with min < max".into()));
            }
        }
        Ok(())
    }
}
