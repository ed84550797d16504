//! ESRI ASCII grids (`.asc`, as France's RGE ALTI and Britain's OS Terrain
//! ship): a header (`ncols`, `nrows`, `xllcorner`/`xllcenter`,
//! `yllcorner`/`yllcenter`, `cellsize` or `dx`/`dy`, optional
//! `NODATA_value`), then the rows from the north. The CRS comes from a
//! `.prj` file beside it (its EPSG authority, or its name matched against
//! the EPSG table), else from the config's `inputs.dem_crs`.

use std::path::Path;

use super::{DemError, GeoTransform, Raster};
use crate::proj::Crs;

/// Reads an ASCII grid; `default_crs` is used when no `.prj` names one.
pub fn read_ascii(path: &Path, default_crs: Option<Crs>) -> Result<Raster, DemError> {
    let io = |source| DemError::Io { path: path.to_path_buf(), source };
    let text = std::fs::read_to_string(path).map_err(io)?;
    let corrupt = |reason: String| DemError::Corrupt { path: path.to_path_buf(), reason };
    let mut words = text.split_ascii_whitespace().peekable();
    let mut header = std::collections::BTreeMap::new();
    while let Some(w) = words.peek() {
        if !w.starts_with(|c: char| c.is_ascii_alphabetic()) {
            break;
        }
        let key = words.next().expect("peeked").to_ascii_lowercase();
        let value = words.next().ok_or_else(|| corrupt(format!("ASCII grid header `{key}` has no value")))?;
        let v: f64 =
            value.parse().map_err(|_| corrupt(format!("ASCII grid header `{key} {value}` is not a number")))?;
        header.insert(key, v);
    }
    let get = |k: &str| header.get(k).copied();
    let need = |k: &str| get(k).ok_or_else(|| corrupt(format!("the ASCII grid header has no `{k}`")));
    let (ncols, nrows) = (need("ncols")?, need("nrows")?);
    if !(ncols >= 1.0 && nrows >= 1.0 && ncols * nrows <= 1e9 && ncols.fract() == 0.0 && nrows.fract() == 0.0) {
        return Err(corrupt(format!("an ASCII grid of {ncols} × {nrows} cells")));
    }
    let (width, height) = (ncols as usize, nrows as usize);
    let (dx, dy) = match (get("cellsize"), get("dx"), get("dy")) {
        (Some(c), _, _) => (c, c),
        (None, Some(dx), Some(dy)) => (dx, dy),
        _ => return Err(corrupt("the ASCII grid header has no `cellsize` (nor `dx` and `dy`)".into())),
    };
    if !(dx > 0.0 && dy > 0.0 && dx.is_finite() && dy.is_finite()) {
        return Err(corrupt(format!("ASCII grid cells of {dx} × {dy}")));
    }
    // The centre of the south-west cell.
    let x0 = match (get("xllcenter"), get("xllcorner")) {
        (Some(c), _) => c,
        (None, Some(c)) => c + dx / 2.0,
        _ => return Err(corrupt("the ASCII grid header has no `xllcorner` or `xllcenter`".into())),
    };
    let y0 = match (get("yllcenter"), get("yllcorner")) {
        (Some(c), _) => c,
        (None, Some(c)) => c + dy / 2.0,
        _ => return Err(corrupt("the ASCII grid header has no `yllcorner` or `yllcenter`".into())),
    };
    let nodata = get("nodata_value");
    let mut data = Vec::with_capacity(width * height);
    for w in words {
        let v: f32 = w.parse().map_err(|_| corrupt(format!("cell {} is `{w}`, not a number", data.len() + 1)))?;
        data.push(if Some(v as f64) == nodata { f32::NAN } else { v });
    }
    if data.len() != width * height {
        return Err(corrupt(format!("{} cells, the header says {width} × {height}", data.len())));
    }
    let crs = prj_crs(path)?.or(default_crs).ok_or_else(|| DemError::UnsupportedCrs {
        path: path.to_path_buf(),
        reason: "an ASCII grid carries no CRS and there is no .prj file beside it; set `inputs.dem_crs` in the \
                 config (e.g. \"EPSG:2154\")"
            .into(),
    })?;
    let transform = GeoTransform { origin_x: x0, origin_y: y0 + (height - 1) as f64 * dy, dx, dy: -dy };
    Ok(Raster { width, height, data, transform, crs, source: path.to_path_buf() })
}

/// The CRS of the `.prj` beside `path`, if there is one.
fn prj_crs(path: &Path) -> Result<Option<Crs>, DemError> {
    let prj = path.with_extension("prj");
    let Ok(wkt) = std::fs::read_to_string(&prj) else { return Ok(None) };
    let unsupported = |reason: String| DemError::UnsupportedCrs { path: path.to_path_buf(), reason };
    // The outermost CRS's authority is the last one in the text.
    if let Some(code) = wkt.rfind("AUTHORITY[\"EPSG\",\"").and_then(|i| {
        let rest = &wkt[i + 18..];
        rest[..rest.find('"')?].parse::<u32>().ok()
    }) {
        return Crs::from_epsg(code).map(Some).map_err(|e| unsupported(format!("{}: {e}", prj.display())));
    }
    let name = wkt.find('"').and_then(|i| wkt[i + 1..].find('"').map(|j| &wkt[i + 1..i + 1 + j]));
    let code = name.and_then(crate::proj::epsg_by_name);
    match code {
        Some(c) => Crs::from_epsg(c).map(Some).map_err(|e| unsupported(format!("{}: {e}", prj.display()))),
        None => Err(unsupported(format!(
            "{} names the CRS {:?}, which has no EPSG code here; set `inputs.dem_crs` in the config (e.g. \
             \"EPSG:2154\")",
            prj.display(),
            name.unwrap_or("")
        ))),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_small_grid() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("t.asc");
        let text = "ncols 3\nnrows 2\nxllcorner 700000\nyllcorner 6600000\ncellsize 5\nNODATA_value -9999\n\
                    1 2 3\n4 -9999 6\n";
        std::fs::write(&p, text).unwrap();
        let e = read_ascii(&p, None).unwrap_err().to_string();
        assert!(e.contains("inputs.dem_crs"), "{e}");
        let r = read_ascii(&p, Some(Crs::from_epsg(2154).unwrap())).unwrap();
        assert_eq!((r.width, r.height), (3, 2));
        assert_eq!(r.transform, GeoTransform { origin_x: 700002.5, origin_y: 6600007.5, dx: 5.0, dy: -5.0 });
        assert_eq!(&r.data[..4], &[1.0, 2.0, 3.0, 4.0]);
        assert!(r.data[4].is_nan());
        // An ESRI .prj names its CRS.
        std::fs::write(dir.path().join("t.prj"), "PROJCS[\"RGF93_Lambert_93\",GEOGCS[\"GCS_RGF_1993\"]]").unwrap();
        assert_eq!(read_ascii(&p, None).unwrap().crs.epsg(), 2154);
        std::fs::write(&p, "ncols 3\nnrows 2\nxllcorner 0\nyllcorner 0\ncellsize 5\n1 2 3\n4 5\n").unwrap();
        assert!(read_ascii(&p, None).unwrap_err().to_string().contains("5 cells, the header says 3 × 2"));
    }
}
