//! The stage function: pieces grouped by material, packed onto plates,
//! estimated.

use std::collections::BTreeSet;

use geo_types::MultiPolygon;
use landscaper_design::{Designed, DesignedPiece, PieceKind};
use landscaper_model::ProgressSink;
use rayon::prelude::*;

use crate::estimate::{self, PieceEstimate};
use crate::files::file_stem;
use crate::place::{pack_material, prepare, Bin, Packing, Prepared};
use crate::plate::Plate;
use crate::types::{MaterialCount, PackSummary, Packed, Placement, Session, ShellSavings, Unplaced};
use crate::{PackError, PackParams};

/// The packing orders tried per material (largest first by each key):
/// footprint area, smallest bounding box area, longest extent.
const ORDERS: [fn(&Prepared) -> f64; 3] = [|p| p.area, |p| p.box_area, |p| p.length];

/// Format version of [`Packed`]; bump when the output changes.
pub const VERSION: u32 = 6;

/// A piece ready to pack: its packing data and its estimate.
type Ready = (Prepared, PieceEstimate);

/// Runs the pack stage: every piece of `designed` that passed the mesh check,
/// fits the height limit and the printable area goes into exactly one
/// session of its material; every other one is in [`Packed::unplaced`] with
/// the reason.
pub fn pack(designed: &Designed, params: &PackParams, progress: &dyn ProgressSink) -> Result<Packed, PackError> {
    params.validate()?;
    let pieces = &designed.pieces;
    unique_codes(pieces)?;
    progress.phase("pack", pieces.len() as u64);
    let plate = Plate::new(params);
    let mut unplaced = Vec::new();
    let ready = ready_pieces(designed, &plate, params, progress, &mut unplaced);
    let footprints: Vec<_> = pieces.iter().map(|p| p.printed().1).collect();
    let run = Run { pieces, ready: &ready, footprints: &footprints, plate: &plate, params, progress };
    let mut sessions = Vec::new();
    let mut per_material = Vec::new();
    for m in materials(pieces) {
        let (bins, failed) = run.best_packing(m);
        for (idx, reason) in failed {
            unplaced.push(Unplaced { code: pieces[idx].code.clone(), reason });
        }
        let first = sessions.len();
        for bin in bins {
            let session = run.session(bin, sessions.len() + 1, m);
            sessions.push(session);
        }
        per_material.push(material_count(m, &sessions[first..], params));
    }
    let mut summary = summarise(&sessions, &unplaced, per_material, shell_savings(designed, params));
    summary.long_pieces = sessions
        .iter()
        .filter(|s| s.print_minutes > params.max_session_minutes + 1e-9)
        .flat_map(|s| s.placements.iter().map(|p| p.code.clone()))
        .collect();
    Ok(Packed { sessions, unplaced, summary })
}

/// Fails on the first piece code that is not unique.
fn unique_codes(pieces: &[DesignedPiece]) -> Result<(), PackError> {
    let mut seen = BTreeSet::new();
    for p in pieces {
        if !seen.insert(p.code.as_str()) {
            return Err(PackError::DuplicateCode(p.code.clone()));
        }
    }
    Ok(())
}

/// Prepares every piece for packing (in parallel, collected in order); the
/// ones that cannot be placed go to `unplaced` with the reason.
fn ready_pieces(
    designed: &Designed,
    plate: &Plate,
    params: &PackParams,
    progress: &dyn ProgressSink,
    unplaced: &mut Vec<Unplaced>,
) -> Vec<Option<Ready>> {
    let pieces = &designed.pieces;
    let prepared: Vec<Result<Ready, String>> =
        pieces.par_iter().enumerate().map(|(i, p)| ready_piece(designed, i, p, plate, params)).collect();
    let mut ready: Vec<Option<Ready>> = Vec::with_capacity(pieces.len());
    for (p, r) in pieces.iter().zip(prepared) {
        match r {
            Ok(x) => ready.push(Some(x)),
            Err(reason) => {
                progress.inc(1);
                unplaced.push(Unplaced { code: p.code.clone(), reason });
                ready.push(None);
            }
        }
    }
    ready
}

/// One piece's packing data and estimate, or why it cannot be placed.
fn ready_piece(
    designed: &Designed,
    i: usize,
    p: &DesignedPiece,
    plate: &Plate,
    params: &PackParams,
) -> Result<Ready, String> {
    if let Some(s) = designed.summary.not_manifold.iter().find(|s| s.code == p.code) {
        return Err(format!(
            "failed the mesh check: {} (a Landscaper bug: please report it with the config; other \
             segmentation.rotations or translations cut the model elsewhere and may avoid it)",
            s.reason
        ));
    }
    let (solid, footprint) = p.printed();
    let (area, perimeter) = area_perimeter(footprint);
    let support = crate::files::needs_support(solid);
    let est = estimate::piece(solid, p.volume_mm3, area, perimeter, support, params);
    if est.height_mm > params.max_height_mm + 1e-9 {
        return Err(format!(
            "{:.1} mm tall; the printer prints at most {:.1} mm (the terrain rises too much within the \
             piece: less vertical exaggeration, or a smaller printer.bed, gives smaller pieces)",
            est.height_mm, params.max_height_mm
        ));
    }
    prepare(i, footprint, plate, params.rotation_step_deg).map(|pr| (pr, est))
}

/// The materials in order of first appearance.
fn materials(pieces: &[DesignedPiece]) -> Vec<&str> {
    let mut materials: Vec<&str> = Vec::new();
    for p in pieces {
        if !materials.contains(&p.material.as_str()) {
            materials.push(&p.material);
        }
    }
    materials
}

/// What packing one material needs: the pieces, their packing data, the plate.
struct Run<'a> {
    pieces: &'a [DesignedPiece],
    ready: &'a [Option<Ready>],
    footprints: &'a [&'a MultiPolygon<f64>],
    plate: &'a Plate,
    params: &'a PackParams,
    progress: &'a dyn ProgressSink,
}

impl Run<'_> {
    /// The best of the packings of material `m` in every order of [`ORDERS`].
    fn best_packing(&self, m: &str) -> Packing {
        let tries = self.tries(m);
        // The fewest pieces left out, then the fewest sessions, then the
        // shortest print time wins (the first of equals).
        let best = (0..tries.len())
            .min_by(|&a, &b| {
                let (x, y) = (&tries[a], &tries[b]);
                (x.1.len(), x.0.len())
                    .cmp(&(y.1.len(), y.0.len()))
                    .then(self.minutes(&x.0).total_cmp(&self.minutes(&y.0)))
                    .then(a.cmp(&b))
            })
            .unwrap_or(0);
        tries.into_iter().nth(best).unwrap_or_default()
    }

    /// The packings of material `m`'s pieces in the three orders, in parallel.
    fn tries(&self, m: &str) -> Vec<Packing> {
        let pieces = self.pieces;
        let mine: Vec<&Prepared> =
            self.ready.iter().flatten().filter(|(pr, _)| pieces[pr.idx].material == m).map(|(pr, _)| pr).collect();
        ORDERS
            .par_iter()
            .enumerate()
            .map(|(k, key)| {
                let mut order: Vec<&Prepared> = mine.clone();
                order.sort_by(|a, b| {
                    key(b).total_cmp(&key(a)).then_with(|| pieces[a.idx].code.cmp(&pieces[b.idx].code))
                });
                let room = |placed: &[crate::place::Placed], idx: usize| {
                    let e: Vec<PieceEstimate> =
                        placed.iter().map(|pl| self.estimate(pl.idx)).chain([self.estimate(idx)]).collect();
                    estimate::session(&e, self.params).2 <= self.params.max_session_minutes + 1e-9
                };
                pack_material(self.plate, &order, self.footprints, room, || {
                    if k == 0 {
                        self.progress.inc(1)
                    }
                })
            })
            .collect()
    }

    /// The estimate of piece `idx` (the default if it was not ready).
    fn estimate(&self, idx: usize) -> PieceEstimate {
        self.ready[idx].as_ref().map(|r| r.1).unwrap_or_default()
    }

    /// The total print time (minutes) of the sessions of some bins.
    fn minutes(&self, bins: &[Bin]) -> f64 {
        bins.iter()
            .map(|b| {
                let e: Vec<PieceEstimate> = b.placed.iter().map(|pl| self.estimate(pl.idx)).collect();
                estimate::session(&e, self.params).2
            })
            .sum()
    }

    /// The print session `index` of material `m` that one bin makes.
    fn session(&self, bin: Bin, index: usize, m: &str) -> Session {
        let params = self.params;
        let mut ests = Vec::new();
        let mut placements = Vec::new();
        let (mut area, mut volume) = (0.0, 0.0);
        for pl in bin.placed {
            let d = &self.pieces[pl.idx];
            let est = self.estimate(pl.idx);
            let z0 = d.printed().0.vertices.iter().map(|v| v[2]).fold(f64::INFINITY, f64::min);
            area += geo::Area::unsigned_area(&pl.footprint);
            volume += d.volume_mm3;
            ests.push(est);
            placements.push(Placement {
                code: d.code.clone(),
                angle_deg: pl.deg,
                translate: [pl.t[0], pl.t[1], if z0.is_finite() { -z0 } else { 0.0 }],
                footprint: pl.footprint,
            });
        }
        let (filament_g, filament_m, print_minutes) = estimate::session(&ests, params);
        let height_mm = ests.iter().map(|e| e.height_mm).fold(0.0, f64::max);
        let color = self.pieces.iter().find(|p| p.material == m).map(|p| p.color).unwrap_or([128; 3]);
        Session {
            index,
            material: m.to_string(),
            color,
            file_stem: file_stem(index, m),
            placements,
            bed_fill: area / params.bed_area(),
            volume_mm3: volume,
            filament_g,
            filament_m,
            print_minutes,
            height_mm,
        }
    }
}

/// The figures of material `m` over its sessions.
fn material_count(m: &str, mine: &[Session], params: &PackParams) -> MaterialCount {
    let filament_g: f64 = mine.iter().map(|s| s.filament_g).sum();
    MaterialCount {
        material: m.to_string(),
        pieces: mine.iter().map(|s| s.placements.len()).sum(),
        sessions: mine.len(),
        first_session: mine.first().map_or(0, |s| s.index),
        filament_g,
        buy_kg: (filament_g * (1.0 + params.filament_margin) / 100.0).ceil() / 10.0,
        print_minutes: mine.iter().map(|s| s.print_minutes).sum(),
    }
}

/// The stage's figures over all sessions.
fn summarise(
    sessions: &[Session],
    unplaced: &[Unplaced],
    per_material: Vec<MaterialCount>,
    shells: Option<ShellSavings>,
) -> PackSummary {
    let placed: usize = sessions.iter().map(|s| s.placements.len()).sum();
    PackSummary {
        sessions: sessions.len(),
        pieces: placed,
        one_piece_per_session: placed,
        session_reduction: if placed > 0 { 1.0 - sessions.len() as f64 / placed as f64 } else { 0.0 },
        unplaced: unplaced.len(),
        filament_g: sessions.iter().map(|s| s.filament_g).sum(),
        filament_m: sessions.iter().map(|s| s.filament_m).sum(),
        print_minutes: sessions.iter().map(|s| s.print_minutes).sum(),
        per_material,
        shells,
        long_pieces: Vec::new(),
    }
}
/// The footprint's area and boundary length (mm², mm).
fn area_perimeter(mp: &geo_types::MultiPolygon<f64>) -> (f64, f64) {
    let perimeter =
        mp.0.iter()
            .flat_map(|q| std::iter::once(q.exterior()).chain(q.interiors()))
            .map(|r| geo::Length::length(&geo::Euclidean, r))
            .sum();
    (geo::Area::unsigned_area(mp), perimeter)
}

/// The estimates of the shells and their pillars against the solid pieces
/// they replace; `None` if there are no shells.
fn shell_savings(designed: &Designed, params: &PackParams) -> Option<ShellSavings> {
    let mut s = ShellSavings::default();
    let est = |d: &landscaper_design::DesignedPiece| {
        let (solid, footprint) = d.printed();
        let (a, l) = area_perimeter(footprint);
        estimate::piece(solid, d.volume_mm3, a, l, crate::files::needs_support(solid), params)
    };
    for d in &designed.pieces {
        match (d.kind, d.replaces) {
            (PieceKind::Shell, Some(r)) => {
                s.shells += 1;
                let (area_mm2, perimeter_mm) = area_perimeter(&d.footprint);
                // The solid base stands on its flat bottom: no support.
                let f = estimate::Footprint { area_mm2, perimeter_mm, needs_support: false };
                let solid = estimate::from_measures(&r.measures, None, r.volume_mm3, &f, params);
                s.solid_g += estimate::piece_grams(&solid, params);
                s.solid_minutes += estimate::piece_seconds(&solid, params) / 60.0;
            }
            (PieceKind::Pillar, _) => s.pillars += 1,
            _ => continue,
        }
        let e = est(d);
        s.shelled_g += estimate::piece_grams(&e, params);
        s.shelled_minutes += estimate::piece_seconds(&e, params) / 60.0;
    }
    (s.shells > 0).then_some(s)
}
