//! Packing one material's pieces onto plates: first fit over the plates in
//! order, bottom-left over the rotations within a plate.
//!
//! Every piece is prepared once ([`prepare`]): the rotations that fit the
//! printable area, each rasterized ([`crate::raster`]) with half the spacing
//! around it. A piece goes to the first plate where one of its rotations
//! finds a free offset; among its rotations the one whose top edge ends
//! lowest, then leftmost, wins. A candidate is accepted only after the exact
//! checks (inside a circular bed; the spacing to every neighbour on the exact
//! polygons), so the raster can only cost space, never correctness.

use geo::{Area, BoundingRect};
use geo_types::MultiPolygon;

use crate::plate::{Plate, Printable, TOL};
use crate::raster::{rasterize, Grid, Shape};
use landscaper_geom::{
    convex_hull, edge_angles, enclosing_circle, min_area_rect_angle, points_bbox, rotated_size, transform, Pt, Rot,
};

/// A piece at one rotation.
#[derive(Clone, Debug)]
pub(crate) struct Orient {
    /// Rotation (degrees).
    pub deg: f64,
    /// The rotation.
    pub rot: Rot,
    /// Translation after the rotation that puts the exact bounding box's
    /// corner at `(r, r)`: the raster's frame.
    pub t0: Pt,
    /// The cells.
    pub shape: Shape,
    /// The convex hull in the raster's frame.
    pub hull: Vec<Pt>,
    /// Largest column and row offsets that keep the box in the printable extent.
    pub max: [u32; 2],
}

/// A piece ready to pack.
#[derive(Clone, Debug)]
pub(crate) struct Prepared {
    /// Index into the design output's pieces.
    pub idx: usize,
    /// Footprint area (mm²).
    pub area: f64,
    /// Area of its smallest bounding box over the rotations tried (mm²).
    pub box_area: f64,
    /// Its longest extent over the rotations tried (mm).
    pub length: f64,
    /// The rotations that fit the printable area, in increasing angle.
    pub orients: Vec<Orient>,
}

/// Prepares a piece, or says why it fits no plate.
pub(crate) fn prepare(idx: usize, fp: &MultiPolygon<f64>, plate: &Plate, step_deg: f64) -> Result<Prepared, String> {
    let h = convex_hull(outer_points(fp));
    if h.len() < 3 || fp.unsigned_area() <= 0.0 {
        return Err("its footprint is empty".into());
    }
    let span = plate.span();
    let fits = |a: f64| {
        let s = rotated_size(&h, Rot::degrees(a));
        (s[0] <= span[0] + TOL && s[1] <= span[1] + TOL).then(|| (span[0] - s[0]).min(span[1] - s[1]))
    };
    if let Printable::Circle(_, _, rad) = plate.area {
        let (_, mr) = enclosing_circle(&h);
        if mr > rad + TOL {
            return Err(format!(
                "its footprint needs a circle of {:.1} mm diameter; the printable circle is {:.1} mm",
                2.0 * mr,
                2.0 * rad
            ));
        }
    }
    let n = (360.0 / step_deg).round().max(1.0) as usize;
    let mabr = min_area_rect_angle(&h);
    let mut angles: Vec<f64> = (0..n).map(|k| k as f64 * step_deg).filter(|&a| a < 360.0 - 1e-9).collect();
    angles.extend((0..4).map(|k| mabr + 90.0 * k as f64));
    let mut ok: Vec<f64> = angles.iter().copied().filter(|&a| fits(a).is_some()).collect();
    if ok.is_empty() {
        // A tight piece: the hull's edge directions and every half degree.
        let mut tight: Vec<(f64, f64)> = edge_angles(&h)
            .into_iter()
            .flat_map(|a| (0..4).map(move |k| a + 90.0 * k as f64))
            .chain((0..720).map(|k| k as f64 * 0.5))
            .filter_map(|a| fits(a).map(|s| (s, a)))
            .collect();
        tight.sort_by(|x, y| y.0.total_cmp(&x.0).then(x.1.total_cmp(&y.1)));
        ok = tight.into_iter().take(8).map(|t| t.1).collect();
    }
    if ok.is_empty() {
        let best = (0..720)
            .map(|k| rotated_size(&h, Rot::degrees(k as f64 * 0.5)))
            .min_by(|a, b| (a[0] * a[1]).total_cmp(&(b[0] * b[1])))
            .unwrap_or([0.0, 0.0]);
        return Err(format!(
            "its footprint ({:.1} × {:.1} mm at its smallest box) fits the printable {:.1} × {:.1} mm at no rotation",
            best[0], best[1], span[0], span[1]
        ));
    }
    ok.iter_mut().for_each(|a| *a = a.rem_euclid(360.0));
    ok.sort_by(f64::total_cmp);
    ok.dedup_by(|a, b| (*a - *b).abs() < 1e-9);
    let orients: Vec<Orient> = ok
        .into_iter()
        .map(|deg| {
            let rot = Rot::degrees(deg);
            let rh: Vec<Pt> = h.iter().map(|&p| rot.apply(p)).collect();
            let b = points_bbox(rh.iter().copied()).unwrap_or([[0.0; 2]; 2]);
            let t0 = [plate.r - b[0][0], plate.r - b[0][1]];
            let size = [b[1][0] - b[0][0], b[1][1] - b[0][1]];
            let local = transform(fp, rot, t0);
            let shape = rasterize(&local, plate.r, plate.c, [size[0] + 2.0 * plate.r, size[1] + 2.0 * plate.r]);
            let max = [0, 1].map(|k| ((span[k] - size[k]).max(0.0) / plate.c + 1e-9).floor() as u32);
            let hull = rh.iter().map(|p| [p[0] + t0[0], p[1] + t0[1]]).collect();
            Orient { deg, rot, t0, shape, hull, max }
        })
        .collect();
    let sizes: Vec<Pt> = orients.iter().map(|o| rotated_size(&h, o.rot)).collect();
    let box_area = sizes.iter().map(|s| s[0] * s[1]).fold(f64::INFINITY, f64::min);
    let length = sizes.iter().map(|s| s[0].max(s[1])).fold(0.0, f64::max);
    Ok(Prepared { idx, area: fp.unsigned_area(), box_area, length, orients })
}

/// A piece on a plate.
#[derive(Clone, Debug)]
pub(crate) struct Placed {
    /// Index into the design output's pieces.
    pub idx: usize,
    /// Rotation (degrees).
    pub deg: f64,
    /// Translation after the rotation (mm, xy).
    pub t: Pt,
    /// The footprint on the bed.
    pub footprint: MultiPolygon<f64>,
    /// Its bounding box.
    pub bbox: [Pt; 2],
}

/// One plate being filled.
#[derive(Clone, Debug)]
pub(crate) struct Bin {
    /// The occupancy.
    pub grid: Grid,
    /// The pieces on it.
    pub placed: Vec<Placed>,
}

/// The bounding box of a multipolygon.
fn mp_bbox(mp: &MultiPolygon<f64>) -> [Pt; 2] {
    mp.bounding_rect().map(|r| [[r.min().x, r.min().y], [r.max().x, r.max().y]]).unwrap_or([[0.0; 2]; 2])
}

/// Whether the exact footprint `fp` (bed coordinates) keeps the spacing to
/// every piece of `placed`.
fn clear_of(fp: &MultiPolygon<f64>, placed: &[Placed], spacing: f64) -> bool {
    let b = mp_bbox(fp);
    placed.iter().all(|q| {
        let far = (0..2).any(|k| q.bbox[0][k] > b[1][k] + spacing || b[0][k] > q.bbox[1][k] + spacing);
        far || crate::verify::apart(fp, &q.footprint, (spacing - 1e-6).max(0.0))
    })
}

/// The translation (bed, after the rotation) of `o` at raster offset `(dx, dy)`.
fn translation(plate: &Plate, o: &Orient, dx: u32, dy: u32) -> Pt {
    [o.t0[0] + plate.g0[0] + dx as f64 * plate.c, o.t0[1] + plate.g0[1] + dy as f64 * plate.c]
}

/// Whether `o` translated by `t` (after its own `t0`) lies in a circular printable area.
fn in_circle(plate: &Plate, o: &Orient, t: Pt) -> bool {
    match plate.area {
        Printable::Rect(..) => true,
        Printable::Circle(cx, cy, rad) => {
            o.hull.iter().all(|p| (p[0] - o.t0[0] + t[0] - cx).hypot(p[1] - o.t0[1] + t[1] - cy) <= rad + TOL)
        }
    }
}

/// Finds the best spot for `piece` on `bin`: (orientation, translation, footprint).
fn find(
    plate: &Plate,
    bin: &Bin,
    piece: &Prepared,
    fp: &MultiPolygon<f64>,
) -> Option<(usize, u32, u32, Pt, MultiPolygon<f64>)> {
    let mut best: Option<(u32, u32, usize, u32, Pt, MultiPolygon<f64>)> = None;
    for (k, o) in piece.orients.iter().enumerate() {
        let h = o.shape.h();
        let dy_max = match &best {
            Some(b) if b.0 < h => continue,
            Some(b) => o.max[1].min(b.0 - h),
            None => o.max[1],
        };
        let mut hit = None;
        let found = bin.grid.search(&o.shape, o.max[0], dy_max, |dx, dy| {
            let t = translation(plate, o, dx, dy);
            if !in_circle(plate, o, t) {
                return false;
            }
            let on_bed = transform(fp, o.rot, t);
            if !clear_of(&on_bed, &bin.placed, plate.spacing) {
                return false;
            }
            hit = Some((t, on_bed));
            true
        });
        if let (Some((dx, dy)), Some((t, on_bed))) = (found, hit) {
            let key = (dy + h, dx);
            if best.as_ref().is_none_or(|b| key < (b.0, b.1)) {
                best = Some((key.0, key.1, k, dy, t, on_bed));
            }
        }
    }
    best.map(|b| (b.2, b.1, b.3, b.4, b.5))
}

/// Puts a piece on a bin.
fn put(bin: &mut Bin, piece: &Prepared, k: usize, cell: [u32; 2], t: Pt, footprint: MultiPolygon<f64>) {
    let o = &piece.orients[k];
    bin.grid.put(&o.shape, cell[0], cell[1]);
    let bbox = mp_bbox(&footprint);
    bin.placed.push(Placed { idx: piece.idx, deg: o.deg, t, footprint, bbox });
}

/// Places `piece` alone at the centre of a circular plate (its minimum
/// enclosing circle on the bed's centre), when the raster finds no offset.
fn centred(plate: &Plate, bin: &mut Bin, piece: &Prepared, fp: &MultiPolygon<f64>) -> bool {
    let Printable::Circle(cx, cy, _) = plate.area else { return false };
    let Some(o) = piece.orients.first() else { return false };
    let (m, _) = enclosing_circle(&o.hull);
    let t = [o.t0[0] + cx - m[0], o.t0[1] + cy - m[1]];
    if !in_circle(plate, o, t) {
        return false;
    }
    // Mark the shape at the four cell offsets around the fractional one.
    let f = [0, 1].map(|k| ((t[k] - o.t0[k] - plate.g0[k]) / plate.c).max(0.0));
    for (i, j) in [(0, 0), (1, 0), (0, 1), (1, 1)] {
        bin.grid.put(&o.shape, f[0].floor() as u32 + i, f[1].floor() as u32 + j);
    }
    let footprint = transform(fp, o.rot, t);
    let bbox = mp_bbox(&footprint);
    bin.placed.push(Placed { idx: piece.idx, deg: o.deg, t, footprint, bbox });
    true
}

/// The bins of a packing, and the pieces (index) no empty plate could take, with why.
pub(crate) type Packing = (Vec<Bin>, Vec<(usize, String)>);

/// Packs `pieces` (already in packing order) into bins. A piece goes onto a
/// bin only if `room(bin's pieces, piece)` says the session stays short
/// enough; an empty plate takes any piece.
pub(crate) fn pack_material(
    plate: &Plate,
    pieces: &[&Prepared],
    footprints: &[&MultiPolygon<f64>],
    room: impl Fn(&[Placed], usize) -> bool,
    mut tick: impl FnMut(),
) -> Packing {
    let mut bins: Vec<Bin> = Vec::new();
    let mut failed = Vec::new();
    for piece in pieces {
        let fp = footprints[piece.idx];
        let mut done = false;
        for bin in bins.iter_mut().filter(|b| room(&b.placed, piece.idx)) {
            if let Some((k, dx, dy, t, on_bed)) = find(plate, bin, piece, fp) {
                put(bin, piece, k, [dx, dy], t, on_bed);
                done = true;
                break;
            }
        }
        if !done {
            let mut bin = Bin { grid: plate.grid(), placed: Vec::new() };
            if let Some((k, dx, dy, t, on_bed)) = find(plate, &bin, piece, fp) {
                put(&mut bin, piece, k, [dx, dy], t, on_bed);
                bins.push(bin);
            } else if centred(plate, &mut bin, piece, fp) {
                bins.push(bin);
            } else {
                failed.push((piece.idx, "it found no place even on an empty plate".to_string()));
            }
        }
        tick();
    }
    (bins, failed)
}

/// The exterior points of every polygon of `mp`.
fn outer_points(mp: &MultiPolygon<f64>) -> Vec<Pt> {
    mp.0.iter().flat_map(|p| p.exterior().0.iter().map(|c| [c.x, c.y])).collect()
}
