//! The ingest stage as a pure function: [`IngestParams`] → [`Ingested`].

use geo::{BoundingRect, Orient};
use geo_types::{Coord, LineString, Polygon};
use landscaper_model::{Frame, HeightGrid, ProgressSink, Terrain};
use rayon::prelude::*;

use crate::classify::{classify, read_osm};
use crate::dem::{self, Raster};
use crate::error::IngestError;
use crate::output::{IngestSummary, Ingested};
use crate::params::IngestParams;
use crate::proj::Crs;

/// Bumped when ingest's output changes for the same inputs and parameters.
pub const VERSION: u32 = 8;

/// Reads every DEM file (in parallel, each checked against the Earth's
/// range) and mosaics them into one raster: tiles of one grid side by
/// side, tiles of different CRSs or resolutions resampled onto the finest
/// ([`dem::warp_together`]).
fn read_rasters(p: &IngestParams, progress: &dyn ProgressSink) -> Result<Raster, IngestError> {
    progress.phase("reading DEM", p.dem.len() as u64);
    let dem_crs = match &p.dem_crs {
        Some(s) => Some(Crs::parse(s).map_err(|e| IngestError::Region(format!("config `inputs.dem_crs`: {e}")))?),
        None => None,
    };
    let rasters: Vec<Raster> = p
        .dem
        .par_iter()
        .map(|f| {
            let r = dem::read_dem_with(f, dem_crs).and_then(|r| dem::check_range(&r).map(|_| r));
            progress.inc(1);
            r
        })
        .collect::<Result<_, _>>()?;
    if rasters.len() == 1 {
        return Ok(rasters.into_iter().next().expect("one"));
    }
    match dem::mosaic(rasters.clone()) {
        Err(dem::DemError::MosaicMismatch { reason, .. }) => dem::warp_together(&rasters).ok_or_else(|| {
            IngestError::Region(format!(
                "the DEM files do not share a grid ({reason}) and, resampled onto the finest of them, would \
                 exceed 400 million samples: give tiles of one grid, or fewer"
            ))
        }),
        other => Ok(other?),
    }
}

/// Runs ingest.
pub fn run(p: &IngestParams, progress: &dyn ProgressSink) -> Result<Ingested, IngestError> {
    let (raster, dem) = read_dem(p, progress)?;
    let (crs, region_map, rb, scale) = region_and_scale(p)?;
    let grid = model_grid(raster, crs, &rb, p.dem_resolution_mm * scale / 1000.0, progress);
    let elevation_m = check_coverage(p, &grid, &region_map, &dem.names)?;
    // The datum is the lowest sample of the whole grid (margin included), so
    // that no interpolated height inside the region drops below the base.
    let datum = grid.data.data.iter().filter(|v| !v.is_nan()).fold(f64::INFINITY, |m, v| m.min(*v as f64));
    let mut frame = Frame {
        epsg: crs.epsg(),
        origin: [rb.min().x, rb.min().y],
        scale,
        exaggeration: p.exaggeration,
        datum_m: datum,
        base_mm: p.base_mm,
    };
    let region = to_model_polygon(&region_map, &frame);

    let (objects, osm_counts, mut osm_issues) = read_osm(p, progress)?;
    progress.phase("classifying", objects.len() as u64);
    // A region no coastline touches is sea if the DEM is at sea level throughout.
    let all_sea = elevation_m[1] <= 0.0;
    let c = classify(p, &objects, (crs, &frame), &region, all_sea, progress);
    let (mut features, mut classes) = (c.features, c.summaries);
    if features.iter().any(|f| p.classes[f.class as usize].coastline) {
        // The sea lies at 0 m, which must not be below the base.
        frame.datum_m = frame.datum_m.min(0.0);
    }
    if c.open_coast > 0 {
        tracing::warn!(
            chains = c.open_coast,
            "OSM: coastline that ends inside the region (an extract that cuts it, or a broken coastline) \
             was left out; the sea it bounds is modelled as land"
        );
        osm_issues.insert("skipped: coastline ending inside the region".into(), c.open_coast);
    }
    let mut heights = height_grid(&grid.data, &frame, grid.x0, grid.y1, grid.spacing);
    progress.phase("levelling water", 1);
    let levelled = crate::water::level_water(&mut heights, &features, &p.classes, &c.coast, (&frame, p.coast_band_m));
    if let Some(size) = p.title_plate_mm {
        add_title(p, &mut features, &mut classes, &region, &heights, size)?;
    }
    let model_size_mm = [frame.mm(rb.max().x - rb.min().x), frame.mm(rb.max().y - rb.min().y)];
    let max_z_mm = heights.z.iter().fold(f64::NEG_INFINITY, |m, z| m.max(*z as f64));
    let summary = IngestSummary {
        dem_files: p.dem.len(),
        dem_size: dem.size,
        dem_crs: grid.source.crs.to_string(),
        dem_bounds: grid.dem_bounds,
        region_lon_lat: lon_lat_box(&p.region),
        crs: crs.to_string(),
        dem_spacing_m: grid.dem_spacing,
        spacing_m: grid.spacing,
        grid: [grid.nx, grid.ny],
        elevation_m,
        voids_filled: dem.voids_filled,
        outliers_clamped: dem.outliers_clamped,
        scale,
        model_size_mm,
        max_z_mm,
        osm: osm_counts,
        osm_issues,
        levelled,
        classes,
    };
    let terrain =
        Terrain { frame, region, heights, classes: p.classes.iter().map(|c| c.name.clone()).collect(), features };
    Ok(Ingested { terrain, summary })
}

/// The model CRS, the region in it (map metres), its bounds and the scale
/// denominator: what places the model frame, without the DEM.
pub(crate) fn region_and_scale(p: &IngestParams) -> Result<(Crs, Polygon<f64>, geo::Rect<f64>, f64), IngestError> {
    let crs = model_crs(p)?;
    let region_map = match p.rect {
        Some([x0, y0, x1, y1]) => geo::Rect::new(Coord { x: x0, y: y0 }, Coord { x: x1, y: y1 }).to_polygon(),
        None => project_ring(&p.region, crs),
    };
    let rb = region_map.bounding_rect().expect("the region has points");
    let scale = p.model_width_mm.map_or(p.scale, |w| (rb.max().x - rb.min().x) * 1000.0 / w);
    Ok((crs, region_map, rb, scale))
}

/// Adds the title plate to `features` (and its figures to `classes`).
fn add_title(
    p: &IngestParams,
    features: &mut Vec<landscaper_model::Feature>,
    classes: &mut std::collections::BTreeMap<String, crate::output::ClassSummary>,
    region: &Polygon<f64>,
    heights: &landscaper_model::HeightGrid,
    size: [f64; 2],
) -> Result<(), IngestError> {
    let name = landscaper_model::title::TITLE_CLASS;
    let class = p.classes.iter().position(|c| c.name == name).expect("the title class is in the config") as u16;
    let plate = crate::title::plate(region, heights, size, class)?;
    let s = classes.entry(name.to_string()).or_default();
    s.areas += 1;
    s.area_mm2 += geo::Area::unsigned_area(&plate.area);
    // (features stay sorted by class: the title's class is the last)
    features.push(plate);
    Ok(())
}

/// What reading the DEM found, for messages and the summary.
struct DemFigures {
    /// The (mosaicked) source DEM's size in pixels.
    size: [usize; 2],
    /// The DEM files, for messages.
    names: String,
    /// Isolated spikes and pits clamped.
    outliers_clamped: usize,
    /// Void pixels filled.
    voids_filled: usize,
}

/// Reads the DEM files into one raster, its outliers clamped and its
/// enclosed voids filled; an error if it holds no valid sample.
fn read_dem(p: &IngestParams, progress: &dyn ProgressSink) -> Result<(Raster, DemFigures), IngestError> {
    let mut raster = read_rasters(p, progress)?;
    let size = [raster.width, raster.height];
    let names = p.dem.iter().map(|f| f.display().to_string()).collect::<Vec<_>>().join(", ");
    if raster.nodata_count() == raster.data.len() {
        return Err(IngestError::Region(format!("{names}: the DEM holds no valid elevation (every sample is nodata)")));
    }
    let (outliers_clamped, jump) = dem::clamp_outliers(&mut raster, p.dem_outlier_m);
    if outliers_clamped > 0 {
        tracing::warn!(
            samples = outliers_clamped,
            largest_m = format!("{jump:.0}"),
            "{names}: clamped isolated spikes or pits to their neighbours (inputs.dem_outlier_m sets how far off \
             a sample may be; 0 keeps them)"
        );
    }
    progress.phase("filling voids", 1);
    let voids_filled = dem::fill_voids(&mut raster);
    Ok((raster, DemFigures { size, names, outliers_clamped, voids_filled }))
}

/// The model CRS: the config's, or the UTM zone of the region's centre;
/// an error unless it is projected in metres.
fn model_crs(p: &IngestParams) -> Result<Crs, IngestError> {
    let center = ring_center(&p.region);
    let crs = match &p.crs {
        Some(s) => Crs::parse(s)?,
        None => Crs::utm_for(center[0], center[1]),
    };
    if !crs.is_metric() {
        return Err(IngestError::Region(format!(
            "config `crs`: the model CRS must be projected in metres (a UTM zone such as EPSG:32631, or a \
             national grid such as EPSG:2154), not {crs}, which is {}",
            if crs.is_geographic() { "geographic" } else { "in feet" }
        )));
    }
    Ok(crs)
}

/// The DEM resampled onto a grid in the model CRS covering the region and
/// a margin of two samples.
struct Grid {
    /// The resampled raster (row 0 north, metres).
    data: Raster,
    /// The DEM it was resampled from (averaged down where finer than needed).
    source: Raster,
    /// The source DEM's pixel centres' extent in its CRS, before averaging down.
    dem_bounds: [f64; 4],
    /// The source DEM's own spacing (m).
    dem_spacing: f64,
    /// The grid spacing (m).
    spacing: f64,
    /// The x of the grid's first column (m).
    x0: f64,
    /// The y of the grid's first (northmost) row (m).
    y1: f64,
    /// Columns.
    nx: usize,
    /// Rows.
    ny: usize,
}

/// Lays the grid over the region's bounds `rb` at the DEM's spacing, or
/// `finest_m` where that is coarser, and resamples the DEM onto it.
fn model_grid(raster: Raster, crs: Crs, rb: &geo::Rect<f64>, finest_m: f64, progress: &dyn ProgressSink) -> Grid {
    let dem_bounds = raster.bounds();
    let (raster, dem_spacing, spacing) = coarsen(raster, finest_m);
    let margin = 2.0 * spacing;
    let x0 = ((rb.min().x - margin) / spacing).floor() * spacing;
    let y1 = ((rb.max().y + margin) / spacing).ceil() * spacing;
    let nx = ((rb.max().x + margin - x0) / spacing).ceil() as usize + 1;
    let ny = ((y1 - (rb.min().y - margin)) / spacing).ceil() as usize + 1;
    progress.phase("resampling DEM", 1);
    let data = dem::resample(&raster, crs, x0, y1, spacing, nx, ny);
    Grid { data, source: raster, dem_bounds, dem_spacing, spacing, x0, y1, nx, ny }
}

/// The lowest and highest valid elevation of the grid inside the region;
/// an error unless valid DEM samples cover the whole region.
fn check_coverage(p: &IngestParams, g: &Grid, region_map: &Polygon<f64>, names: &str) -> Result<[f64; 2], IngestError> {
    let (mut inside, mut missing) = (0usize, 0usize);
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for j in 0..g.ny {
        let y = g.y1 - j as f64 * g.spacing;
        for i in row_inside(region_map, y, g.x0, g.spacing, g.nx) {
            {
                inside += 1;
                let v = g.data.data[j * g.nx + i];
                if v.is_nan() {
                    missing += 1;
                } else {
                    lo = lo.min(v as f64);
                    hi = hi.max(v as f64);
                }
            }
        }
    }
    if inside == 0 || missing == inside {
        return Err(outside_dem(p, &g.source, names));
    }
    if missing > 0 {
        return Err(IngestError::Region(format!(
            "only {:.1} % of the region is covered by valid elevations of {names} ({missing} of {inside} samples are outside the DEM or in voids that touch its edge); shrink the region or add DEM tiles",
            100.0 * (inside - missing) as f64 / inside as f64
        )));
    }
    Ok([lo, hi])
}

/// The error for a region that lies outside the DEM `raster`, with a hint
/// if the bbox has longitude and latitude swapped.
fn outside_dem(p: &IngestParams, raster: &Raster, names: &str) -> IngestError {
    let b = raster.bounds();
    let r = lon_lat_box(&p.region);
    // A bbox written as [lat, lon, …] is a valid region elsewhere on Earth.
    let swapped = raster.crs.is_geographic() && r[1] >= b[0] && r[3] <= b[2] && r[0] >= b[1] && r[2] <= b[3];
    IngestError::Region(format!(
        "the region (lon {:.4}..{:.4}, lat {:.4}..{:.4}) lies outside the DEM {names} (DEM bounds {:.4} {:.4} {:.4} {:.4} in {}); {}",
        r[0], r[2], r[1], r[3], b[0], b[1], b[2], b[3], raster.crs,
        if swapped {
            "with longitude and latitude swapped it lies inside the DEM: write the bbox as [lon_min, lat_min, lon_max, lat_max]"
        } else {
            "choose a region inside it or give a DEM that covers it"
        }
    ))
}

/// The DEM averaged down to `finest_m` (`inputs.dem_resolution_mm` at
/// scale) where it is finer by a factor of 2 or more, its own spacing and
/// the grid spacing (m): the coarser of the two.
fn coarsen(raster: Raster, finest_m: f64) -> (Raster, f64, f64) {
    let native = dem::native_spacing_m(&raster);
    let spacing = native.max(finest_m);
    let factor = (spacing / native * (1.0 + 1e-9)).floor();
    if factor < 2.0 {
        return (raster, native, spacing);
    }
    tracing::info!(
        from_m = format!("{native:.2}"),
        to_m = format!("{spacing:.2}"),
        "the DEM is finer than the model needs (inputs.dem_resolution_mm): averaged over {factor} × {factor} samples"
    );
    (dem::average(&raster, factor as usize), native, spacing)
}

/// The columns `i` of a grid row at `y` whose points `x0 + i * spacing` lie
/// inside the polygon (even-odd rule over all rings, half-open in y), found
/// by scanline crossings: linear in the row and the ring length.
fn row_inside(poly: &Polygon<f64>, y: f64, x0: f64, spacing: f64, nx: usize) -> impl Iterator<Item = usize> {
    let mut xs: Vec<f64> = Vec::new();
    for ring in std::iter::once(poly.exterior()).chain(poly.interiors()) {
        for l in ring.lines() {
            let (a, b) = (l.start, l.end);
            if (a.y <= y) != (b.y <= y) {
                xs.push(a.x + (y - a.y) * (b.x - a.x) / (b.y - a.y));
            }
        }
    }
    xs.sort_by(f64::total_cmp);
    let mut cols = Vec::new();
    for pair in xs.chunks_exact(2) {
        let first = ((pair[0] - x0) / spacing).ceil().max(0.0) as usize;
        let last = ((pair[1] - x0) / spacing).floor();
        if last >= 0.0 {
            cols.extend(first..=(last as usize).min(nx.saturating_sub(1)));
        }
    }
    cols.into_iter()
}

/// The lon/lat bounding box of a region ring: `[lon_min, lat_min, lon_max, lat_max]`.
fn lon_lat_box(ring: &[[f64; 2]]) -> [f64; 4] {
    ring.iter().fold([f64::INFINITY, f64::INFINITY, f64::NEG_INFINITY, f64::NEG_INFINITY], |b, q| {
        [b[0].min(q[0]), b[1].min(q[1]), b[2].max(q[0]), b[3].max(q[1])]
    })
}

fn ring_center(ring: &[[f64; 2]]) -> [f64; 2] {
    let n = ring.len() as f64;
    let (x, y) = ring.iter().fold((0.0, 0.0), |(x, y), p| (x + p[0], y + p[1]));
    [x / n, y / n]
}

/// Projects a lon/lat ring to map coordinates, densified so that curved
/// edges (a parallel is curved in UTM) stay within centimetres.
fn project_ring(ring: &[[f64; 2]], crs: Crs) -> Polygon<f64> {
    let mut pts = Vec::new();
    for (k, a) in ring.iter().enumerate() {
        let b = ring[(k + 1) % ring.len()];
        let steps = (((b[0] - a[0]).abs().max((b[1] - a[1]).abs())) / 0.001).ceil().max(1.0) as usize;
        for s in 0..steps {
            let t = s as f64 / steps as f64;
            let (x, y) = crs.from_lonlat(a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]));
            pts.push(Coord { x, y });
        }
    }
    let mut poly = Polygon::new(LineString::new(pts), vec![]);
    poly.exterior_mut(|r| r.close());
    poly.orient(geo::orient::Direction::Default)
}

pub(crate) fn to_model_polygon(p: &Polygon<f64>, frame: &Frame) -> Polygon<f64> {
    let map = |ls: &LineString<f64>| {
        LineString::new(
            ls.coords()
                .map(|c| {
                    let [x, y] = frame.to_model(c.x, c.y);
                    Coord { x, y }
                })
                .collect(),
        )
    };
    Polygon::new(map(p.exterior()), p.interiors().iter().map(map).collect())
}

/// The resampled raster (row 0 north, metres) as a height grid in model mm
/// (row 0 south). Samples outside valid data (only in the margin) take the
/// nearest valid value along their row or column.
fn height_grid(r: &Raster, frame: &Frame, x0: f64, y1: f64, spacing: f64) -> HeightGrid {
    let (nx, ny) = (r.width, r.height);
    let mut z: Vec<f32> = Vec::with_capacity(nx * ny);
    for j in (0..ny).rev() {
        for i in 0..nx {
            let v = r.data[j * nx + i];
            z.push(if v.is_nan() { f32::NAN } else { frame.z_mm(v as f64) as f32 });
        }
    }
    fill_margin(&mut z, nx, ny);
    let [ox, oy] = frame.to_model(x0, y1 - (ny - 1) as f64 * spacing);
    HeightGrid { origin: [ox, oy], spacing: frame.mm(spacing), nx, ny, z }
}

/// Fills NaN samples by repeatedly copying from valid 4-neighbours (in a
/// fixed order, so the result is deterministic).
fn fill_margin(z: &mut [f32], nx: usize, ny: usize) {
    loop {
        let mut changed = false;
        let snapshot = z.to_vec();
        for j in 0..ny {
            for i in 0..nx {
                if !snapshot[j * nx + i].is_nan() {
                    continue;
                }
                let mut n = [(i.wrapping_sub(1), j), (i + 1, j), (i, j.wrapping_sub(1)), (i, j + 1)]
                    .into_iter()
                    .filter(|&(a, b)| a < nx && b < ny)
                    .map(|(a, b)| snapshot[b * nx + a])
                    .filter(|v| !v.is_nan());
                if let Some(v) = n.next() {
                    z[j * nx + i] = v;
                    changed = true;
                }
            }
        }
        if !changed {
            break;
        }
    }
}
