//! The features of a layer and one feature's local grid (paper §5.1): the
//! search, the cut, the merge and the pieces of one feature, independent of
//! every other feature, so all of them run in parallel.

use i_overlay::core::fill_rule::FillRule;
use i_overlay::core::overlay_rule::OverlayRule;
use i_overlay::float::single::SingleFloatOverlay;
use landscaper_model::ProgressSink;
use rayon::prelude::*;

use crate::fit::{self, Printable};
use crate::geom::{centroid, from_multi, multi_area, rings_area, to_multi, Rings};
use crate::search::{self, Grid};
use crate::{cut, merge, FeatureGrid, GridMode, Layer, Piece, SegError, SegParams};

/// One feature to cut on its own grid.
pub(crate) struct Unit {
    /// Its polygons (model mm): one in [`GridMode::Feature`].
    pub polys: Vec<Rings>,
    /// Whether it fits the bed as it is (and is not cut).
    pub whole: bool,
}

/// What a build of all features shares.
pub(crate) struct Ctx<'a> {
    /// The bed less its margin.
    pub area: Printable,
    /// The cell side, mm.
    pub cell: f64,
    /// The parameters.
    pub p: &'a SegParams,
    /// Where the search reports its configurations.
    pub progress: &'a dyn ProgressSink,
}

/// One feature segmented.
pub(crate) struct Done {
    /// Its pieces, uncoded.
    pub pieces: Vec<Piece>,
    /// Its grid, if it was cut.
    pub grid: Option<FeatureGrid>,
    /// `Σ 1/a_i` before merging, and that of the plain grid.
    pub cost: f64,
    /// See `cost`.
    pub plain: f64,
    /// `⌈A⌉² / A` of the feature.
    pub lower: f64,
    /// Pieces straight from the cut.
    pub raw: usize,
    /// Configurations searched.
    pub configs: usize,
}

/// The layer's polygons as rings, less those below the printable minimum
/// (counted).
pub(crate) fn prepare(l: &Layer, p: &SegParams) -> Result<(Vec<Rings>, usize), SegError> {
    let finite = l.area.0.iter().all(|poly| {
        std::iter::once(poly.exterior())
            .chain(poly.interiors())
            .all(|r| r.0.iter().all(|c| c.x.is_finite() && c.y.is_finite()))
    });
    if !finite {
        return Err(SegError::NonFinite(l.name.clone()));
    }
    let all = from_multi(&l.area);
    let n = all.len();
    let min = p.min_printable_area_mm2.max(0.0);
    let keep: Vec<Rings> = all.into_iter().filter(|r| rings_area(r) >= min && rings_area(r) > 0.0).collect();
    let dropped = n - keep.len();
    Ok((keep, dropped))
}

/// The features of a layer's polygons: each polygon in reading order (top
/// to bottom by centroid, then left to right) in [`GridMode::Feature`], all
/// of them in [`GridMode::Layer`].
pub(crate) fn units(polys: &[Rings], mode: GridMode, area: Printable) -> Vec<Unit> {
    let groups: Vec<Vec<Rings>> = match mode {
        GridMode::Layer if polys.is_empty() => Vec::new(),
        GridMode::Layer => vec![polys.to_vec()],
        GridMode::Feature => {
            let mut keyed: Vec<(landscaper_geom::Pt, &Rings)> = polys.iter().map(|r| (centroid(r), r)).collect();
            keyed.sort_by(|a, b| b.0[1].total_cmp(&a.0[1]).then(a.0[0].total_cmp(&b.0[0])));
            keyed.into_iter().map(|(_, r)| vec![r.clone()]).collect()
        }
    };
    groups
        .into_iter()
        .map(|polys| {
            let h = landscaper_geom::convex_hull(polys.iter().flat_map(|r| r[0].iter().copied()));
            Unit { whole: fit::fits(&h, area), polys }
        })
        .collect()
}

/// The configurations the search of `u` evaluates.
pub(crate) fn configurations(u: &Unit, p: &SegParams) -> u64 {
    if u.whole {
        0
    } else {
        (search::rotations(p.rotations).len() * (p.translations as usize).pow(2)) as u64
    }
}

/// Segments every feature of every layer (`units[layer]`), in parallel;
/// the results per layer, in feature order.
pub(crate) fn run_all(units: &[Vec<Unit>], ctx: &Ctx) -> Result<Vec<Vec<Done>>, SegError> {
    let jobs: Vec<(usize, u32, &Unit)> = units
        .iter()
        .enumerate()
        .flat_map(|(li, us)| us.iter().enumerate().map(move |(k, u)| (li, k as u32 + 1, u)))
        .collect();
    let done: Vec<(usize, Done)> = jobs
        .into_par_iter()
        .map(|(li, feature, u)| one_unit(li, feature, u, ctx).map(|d| (li, d)))
        .collect::<Result<_, _>>()?;
    let mut out: Vec<Vec<Done>> = units.iter().map(|_| Vec::new()).collect();
    for (li, d) in done {
        out[li].push(d);
    }
    Ok(out)
}

/// A feature cut on its grid.
struct UnitCut {
    grid: Grid,
    raw: Vec<cut::RawPiece>,
    cost: f64,
    plain: f64,
    configs: usize,
}

/// Cuts (unless whole) and merges one feature into its pieces.
fn one_unit(li: usize, feature: u32, u: &Unit, ctx: &Ctx) -> Result<Done, SegError> {
    let (cell, p) = (ctx.cell, ctx.p);
    let c = if u.whole {
        uncut(&u.polys, cell)
    } else {
        let best = search::search(&u.polys, cell, p.rotations, p.translations, ctx.progress);
        let raw = cut::cut(&u.polys, &best.grid);
        UnitCut { grid: best.grid, raw, cost: best.cost, plain: best.plain_cost, configs: best.configurations }
    };
    let adj = if u.whole { Vec::new() } else { cut::adjacency(&c.raw, cell) };
    let groups = merge::merge(&c.raw, &adj, ctx.area);
    let first =
        [c.raw.iter().map(|r| r.cell[0]).min().unwrap_or(0), c.raw.iter().map(|r| r.cell[1]).min().unwrap_or(0)];
    let mut pieces = Vec::with_capacity(groups.len());
    for members in &groups {
        pieces.extend(piece(li, feature, u.whole, &c, members, first, ctx)?);
    }
    let a = multi_area(&u.polys) / (cell * cell);
    let lower = if a > 0.0 { a.ceil().powi(2) / a } else { 0.0 };
    let grid = (!u.whole).then_some(FeatureGrid {
        feature,
        area_cells: a,
        rotation: c.grid.rotation,
        translation: c.grid.translation,
        grid_origin: c.grid.origin,
        first_cell: first,
        cost: c.cost,
        plain_cost: c.plain,
        lower_bound: lower,
        pieces_before_merge: c.raw.len(),
        pieces: pieces.len(),
    });
    Ok(Done { pieces, grid, cost: c.cost, plain: c.plain, lower, raw: c.raw.len(), configs: c.configs })
}

/// A feature that fits the bed as it is: every polygon one piece, no search.
fn uncut(polys: &[Rings], cell: f64) -> UnitCut {
    let c2 = cell * cell;
    let grid = Grid { rotation: 0.0, translation: [0.0, 0.0], origin: [0.0, 0.0], cell_mm: cell };
    let raw: Vec<cut::RawPiece> =
        polys.iter().map(|r| cut::RawPiece { cell: [0, 0], rings: r.clone(), area: rings_area(r) }).collect();
    let c: f64 = raw.iter().map(|r| c2 / r.area).sum();
    UnitCut { grid, raw, cost: c, plain: c, configs: 0 }
}

/// The piece of one group of raw pieces (normally one polygon; the parts of
/// a union that is not connected are pieces of their own), at home in the
/// cell of its largest member, counted from `first`; uncoded.
fn piece(
    li: usize,
    feature: u32,
    whole: bool,
    c: &UnitCut,
    members: &[usize],
    first: [i32; 2],
    ctx: &Ctx,
) -> Result<Vec<Piece>, SegError> {
    let raw = &c.raw;
    let big = members
        .iter()
        .copied()
        .max_by(|&a, &b| raw[a].area.total_cmp(&raw[b].area).then(b.cmp(&a)))
        .unwrap_or(members[0]);
    let home = [raw[big].cell[0] - first[0] + 1, raw[big].cell[1] - first[1] + 1];
    let grid = &c.grid;
    let mut cells: Vec<[i32; 2]> = members.iter().map(|&m| raw[m].cell).collect();
    cells.sort_unstable();
    cells.dedup();
    let mut out = Vec::new();
    for shape in union(raw, members) {
        let model: Rings = shape.iter().map(|ring| ring.iter().map(|&q| grid.from_grid(q)).collect()).collect();
        let h = landscaper_geom::convex_hull(model[0].iter().copied());
        let fits = fit::place(&h, ctx.area, ctx.p.margin_mm, &[-grid.rotation, 0.0])
            .ok_or_else(|| SegError::DoesNotFit(format!("feature {feature} of layer {li}")))?;
        let model = [model];
        out.push(Piece {
            code: String::new(),
            layer: li,
            feature,
            home,
            whole,
            cells: cells.clone(),
            area_mm2: multi_area(&model),
            area: to_multi(&model),
            fits,
        });
    }
    Ok(out)
}

/// The union of some raw pieces (grid frame); pieces of one cut share their
/// edges exactly, so the union removes the cuts between them.
fn union(raw: &[cut::RawPiece], members: &[usize]) -> Vec<Rings> {
    if members.len() == 1 {
        return vec![raw[members[0]].rings.clone()];
    }
    let subj: Vec<Rings> = members.iter().map(|&m| raw[m].rings.clone()).collect();
    let none: Vec<Rings> = Vec::new();
    subj.overlay_as::<i64>(&none, OverlayRule::Union, FillRule::NonZero)
}
