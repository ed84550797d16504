//! One piece of the segment stage made into its solids: the footprint's
//! islands extruded (base pieces with their beds, layer pieces draped on the
//! terrain), the code engraved, the mesh finished and checked, and a tall
//! base piece turned into a shell on pillars.

use geo::Area;
use geo_types::{MultiPolygon, Polygon};
use landscaper_segment::Piece;

use crate::base::extrude_stepped_labelled;
use crate::base::Beds;
use crate::codes::extrude_with_pockets;
use crate::codes::{place, Label, LabelParams};
use crate::kernel::measure::measure;
use crate::kernel::solid::{ExtrudeOptions, Offset, Solid, Surface};
use crate::kernel::tin::TinSurface;
use crate::offset::shrink;
use crate::shell::ShellJob;
use crate::types::{DesignParams, DesignedPiece, LayerStyle, Lying, PieceKind, Replaced, SkippedPiece, PILLAR_LAYER};
use crate::DesignError;

/// A print layer (mm), the unit of the engraving depth of thin pieces.
const LAYER_MM: f64 = 0.2;

/// How far a footprint island whose boundary touches itself is shrunk, in
/// turn, so that the pinch opens (mm): each far below print resolution and
/// within the clearance's tolerance (+20 µm).
const PINCH_SHRINK_MM: [f64; 3] = [0.002, 0.01, 0.02];

/// A part a pinch parts off an island smaller than this many squares of the
/// layer's minimum width is a crumb (left out and counted).
const PARTED_CRUMB_WIDTHS: f64 = 4.0;

/// What every piece of one build shares.
pub(crate) struct Ctx<'a> {
    /// The terrain.
    pub tin: &'a TinSurface,
    /// The beds of the feature layers.
    pub beds: &'a Beds<'a>,
    /// The parameters.
    pub p: &'a DesignParams,
    /// The style of each segment layer.
    pub styles: &'a [&'a LayerStyle],
    /// The name of each segment layer.
    pub layer_names: &'a [String],
    /// The bed's diagonal (mm).
    pub diag: f64,
    /// The deepest indent of any layer (mm).
    pub max_indent_mm: f64,
    /// The crowns of each segment layer that carries trees.
    pub crowns: &'a [Option<crate::trees::Crowns>],
    /// The roofs of each segment layer of buildings.
    pub roofs: &'a [Option<&'a crate::roofs::Roofs<'a>>],
}

/// The index of the largest polygon of `mp`.
fn largest(mp: &MultiPolygon<f64>) -> Option<usize> {
    mp.0.iter().enumerate().max_by(|a, b| a.1.unsigned_area().total_cmp(&b.1.unsigned_area())).map(|(i, _)| i)
}

/// The code placed in `island` and how deep it is cut, or why it is not.
fn label_for(ctx: &Ctx, piece: &Piece, island: Option<&Polygon<f64>>) -> (Result<Option<Label>, String>, f64) {
    let (p, style) = (ctx.p, ctx.styles[piece.layer]);
    let label = match (&p.labels, island) {
        (None, _) | (_, None) => Ok(None),
        (Some(lp), Some(i)) => place(&piece.code, i, lp).map(Some),
    };
    // Layer pieces are thin: leave the minimum thickness and a layer more above the code.
    let depth = p.labels.as_ref().map_or(0.0, |l| {
        if piece.layer == 0 {
            l.depth_mm
        } else {
            l.depth_mm.min(style.thickness_mm - p.min_thickness_mm - LAYER_MM)
        }
    });
    if depth < LAYER_MM / 2.0 && label.as_ref().is_ok_and(|l| l.is_some()) {
        return (Err(format!("the piece is too thin ({} mm) for an engraving", style.thickness_mm)), depth);
    }
    (label, depth)
}

/// The islands of one footprint extruded into one solid.
struct Extruded {
    solid: Solid,
    /// What was actually extruded.
    islands: Vec<Polygon<f64>>,
    /// The most any island was shrunk to open a pinch (mm).
    shrunk_mm: f64,
    /// Why islands were left out.
    left_out: Vec<String>,
    /// Small parts a pinch parted off an island, left out as crumbs.
    crumbs: usize,
    /// Whether the code was cut.
    cut_label: bool,
    /// Trees printed, shrunk to fit, left out.
    trees: [usize; 4],
}

/// A solid with no trees printed.
fn treeless((s, cut): (Solid, bool)) -> (Solid, bool, [usize; 4]) {
    (s, cut, [0; 4])
}

fn add_trees(acc: &mut [usize; 4], t: [usize; 4]) {
    for (a, t) in acc.iter_mut().zip(t) {
        *a += t;
    }
}

/// Extrudes every island of `footprint`, the code (`letters`, depth) into
/// the largest; an island whose boundary touches itself (a pinch left by
/// the boolean operations) is shrunk by a few micrometres until it opens.
fn extrude_islands(
    ctx: &Ctx,
    piece: &Piece,
    footprint: &MultiPolygon<f64>,
    letters: Option<(&MultiPolygon<f64>, f64)>,
) -> Result<Extruded, DesignError> {
    let style = ctx.styles[piece.layer];
    let mut out = Extruded {
        solid: Solid { vertices: Vec::new(), triangles: Vec::new() },
        islands: Vec::with_capacity(footprint.0.len()),
        shrunk_mm: 0.0,
        left_out: Vec::new(),
        crumbs: 0,
        cut_label: false,
        trees: [0; 4],
    };
    let plate = ctx.p.title.as_ref().filter(|t| t.layer == ctx.layer_names[piece.layer]);
    let one = |poly: &Polygon<f64>, want: Option<(&MultiPolygon<f64>, f64)>| {
        if let Some(t) = plate {
            let opts = ExtrudeOptions { min_thickness_mm: ctx.p.min_thickness_mm };
            crate::plate::plate(poly, ctx.tin, style, t, &opts).map(treeless)
        } else if piece.layer == 0 {
            extrude_stepped_labelled(poly, ctx.tin, ctx.beds, ctx.p.min_thickness_mm, want).map(treeless)
        } else {
            layer_solid(ctx, piece, poly, want)
        }
    };
    let big = largest(footprint);
    for (k, poly) in footprint.0.iter().enumerate() {
        match one(poly, letters.filter(|_| Some(k) == big)) {
            Ok((s, cut, t)) => {
                out.cut_label |= cut;
                add_trees(&mut out.trees, t);
                append(&mut out.solid, s);
                out.islands.push(poly.clone());
            }
            Err(DesignError::BadFootprint(why)) => {
                let mut left = vec![poly.clone()];
                let first = out.islands.len();
                for d in PINCH_SHRINK_MM {
                    let mut still = Vec::new();
                    let mut parts = shrink(&MultiPolygon(left), d).0;
                    parts.sort_by(|a, b| b.unsigned_area().total_cmp(&a.unsigned_area()));
                    if parts.len() > 1 {
                        let a: Vec<String> = parts.iter().map(|q| format!("{:.3}", q.unsigned_area())).collect();
                        tracing::debug!(piece = %piece.code, parts = %a.join(" "), "a pinch parts the island");
                    }
                    for part in parts {
                        // A pinch parted off this part: a second body, dropped as a crumb if it is one.
                        if out.islands.len() > first
                            && part.unsigned_area() < PARTED_CRUMB_WIDTHS * style.min_width_mm.powi(2)
                        {
                            out.crumbs += 1;
                            continue;
                        }
                        match one(&part, None) {
                            Ok((s, _, t)) => {
                                add_trees(&mut out.trees, t);
                                append(&mut out.solid, s);
                                out.islands.push(part);
                                out.shrunk_mm = out.shrunk_mm.max(d);
                            }
                            Err(DesignError::BadFootprint(_)) => still.push(part),
                            Err(e) => return Err(e),
                        }
                    }
                    left = still;
                    if left.is_empty() {
                        break;
                    }
                }
                if !left.is_empty() {
                    out.left_out.push(why.clone());
                }
            }
            Err(e) => return Err(e),
        }
    }
    Ok(out)
}

/// One island of a layer piece: draped on the terrain, with the trees of
/// its layer on top if it has any; and the trees printed, shrunk and left
/// out. A piece whose trees cannot be built prints flat (said, and counted).
fn layer_solid(
    ctx: &Ctx,
    piece: &Piece,
    poly: &Polygon<f64>,
    want: Option<(&MultiPolygon<f64>, f64)>,
) -> Result<(Solid, bool, [usize; 4]), DesignError> {
    let style = ctx.styles[piece.layer];
    let top = Offset(ctx.tin, style.thickness_mm - style.indent_mm);
    let bottom = Offset(ctx.tin, -style.indent_mm);
    let opts = ExtrudeOptions { min_thickness_mm: ctx.p.min_thickness_mm };
    if let Some(roofs) = ctx.roofs[piece.layer] {
        return roof_solid(ctx, poly, roofs, (&top, &bottom), want);
    }
    let placed =
        ctx.crowns[piece.layer].as_ref().zip(ctx.p.trees.as_ref()).map(|(c, t)| crate::trees::cones_in(poly, c, t));
    match placed {
        Some(p) if !p.cones.is_empty() => {
            let counts = [p.cones.len(), p.shrunk, p.left_out, 0];
            let canopy = crate::trees::Canopy::new(&top, p.cones);
            match extrude_with_pockets(poly, &canopy, &bottom, &opts, want) {
                Err(e) if !matches!(e, DesignError::BadFootprint(_)) => {
                    tracing::warn!(piece = %piece.code, "its trees could not be built ({e}); it is printed flat");
                    extrude_with_pockets(poly, &top, &bottom, &opts, want)
                        .map(|(s, cut)| (s, cut, [0, 0, counts[0] + counts[2], 0]))
                }
                r => r.map(|(s, cut)| (s, cut, counts)),
            }
        }
        p => extrude_with_pockets(poly, &top, &bottom, &opts, want)
            .map(|(s, cut)| (s, cut, [0, 0, p.map_or(0, |p| p.left_out), 0])),
    }
}

/// One island of a building piece: its buildings' walls and roofs on top
/// ([`crate::roofs`]), the layer's flat top where none is near; the last
/// count is 1 if it stands at its buildings' heights.
fn roof_solid(
    ctx: &Ctx,
    poly: &Polygon<f64>,
    roofs: &crate::roofs::Roofs,
    (top, bottom): (&dyn Surface, &dyn Surface),
    want: Option<(&MultiPolygon<f64>, f64)>,
) -> Result<(Solid, bool, [usize; 4]), DesignError> {
    let opts = ExtrudeOptions { min_thickness_mm: ctx.p.min_thickness_mm };
    match crate::roofs::RoofTop::new(poly, roofs, top) {
        Some(roof) => extrude_with_pockets(poly, &roof, bottom, &opts, want).map(|(s, cut)| (s, cut, [0, 0, 0, 1])),
        None => extrude_with_pockets(poly, top, bottom, &opts, want).map(|(s, cut)| (s, cut, [0; 4])),
    }
}

/// Builds one segment piece from its `footprint`: its solid (or a shell and
/// its pillars), each with its mesh problem if it has one.
pub(crate) fn build(ctx: &Ctx, piece: &Piece, footprint: &MultiPolygon<f64>) -> Result<Built, DesignError> {
    let (p, style) = (ctx.p, ctx.styles[piece.layer]);
    let plate = p.title.as_ref().is_some_and(|t| t.layer == ctx.layer_names[piece.layer]);
    let (label, depth) = match plate {
        // (the plate's text is its label)
        true => (Ok(None), 0.0),
        false => label_for(ctx, piece, largest(footprint).map(|i| &footprint.0[i])),
    };
    let letters = label.as_ref().ok().and_then(|l| l.as_ref()).map(|l| (&l.letters, depth));
    let ex = extrude_islands(ctx, piece, footprint, letters)?;
    if ex.solid.triangles.is_empty() {
        return Ok(Built::default());
    }
    if piece.layer > 0 && !plate && ex.islands.len() > 1 {
        return build_apart(ctx, piece, ex.islands, ex.crumbs);
    }
    let (solid, r, mut problem) = finish(ex.solid);
    if !ex.left_out.is_empty() {
        let note = format!("{} island(s) left out: {}", ex.left_out.len(), ex.left_out.join("; "));
        problem = Some(problem.map_or(note.clone(), |p| format!("{p}; {note}")));
    }
    let size_mm = [0, 1, 2].map(|k| r.bbox[1][k] - r.bbox[0][k]);
    let label_note = match &label {
        Err(why) => Some(why.clone()),
        Ok(Some(_)) if !ex.cut_label => Some(format!(
            "the piece is thinner than the {depth} mm engraving plus the minimum thickness where the code would go"
        )),
        Ok(_) => None,
    };
    let placed = label.as_ref().ok().and_then(|l| l.as_ref());
    let d = DesignedPiece {
        code: piece.code.clone(),
        layer: ctx.layer_names[piece.layer].clone(),
        material: style.material.clone(),
        color: style.color,
        solid,
        size_mm,
        volume_mm3: r.volume_mm3,
        footprint: MultiPolygon(ex.islands),
        pinch_shrink_mm: ex.shrunk_mm,
        label: placed.filter(|_| ex.cut_label).map(|l| l.engraving()),
        kind: PieceKind::Solid,
        replaces: None,
        lying: None,
    };
    let too_tall = size_mm[2] > p.max_height_mm;
    let mut not_shelled = None;
    if piece.layer == 0 && (p.pillars.enabled || too_tall) && problem.is_none() {
        match shell_of(ctx, &d, too_tall) {
            Ok(b) => return Ok(b),
            // Too low to be worth a shell is the usual case: said only if it had to be one.
            Err((low, why)) => not_shelled = (too_tall || !low).then_some(why),
        }
    }
    let not_engraved = label_note.map(|n| SkippedPiece { code: d.code.clone(), reason: n }).into_iter().collect();
    Ok(Built { pieces: vec![(d, problem)], not_engraved, not_shelled, crumbs: ex.crumbs, trees: ex.trees })
}

/// A layer piece whose footprint fell into several bodies where segment
/// did not foresee it (the offset or a pinch parted it): one piece per body,
/// the largest keeping the code, the others `CODE-2`, `CODE-3`, … in
/// order of area, each engraved on its own, as a piece is one body.
fn build_apart(ctx: &Ctx, piece: &Piece, mut islands: Vec<Polygon<f64>>, crumbs: usize) -> Result<Built, DesignError> {
    islands.sort_by(|a, b| b.unsigned_area().total_cmp(&a.unsigned_area()));
    let areas: Vec<String> = islands.iter().map(|q| format!("{:.3}", q.unsigned_area())).collect();
    tracing::debug!(piece = %piece.code, bodies = %areas.join(" "), "one piece per body");
    let mut all = Built { crumbs, ..Built::default() };
    for (k, island) in islands.into_iter().enumerate() {
        let mut one = piece.clone();
        if k > 0 {
            one.code = format!("{}-{}", piece.code, k + 1);
        }
        let b = build(ctx, &one, &MultiPolygon(vec![island]))?;
        all.pieces.extend(b.pieces);
        all.not_engraved.extend(b.not_engraved);
        all.crumbs += b.crumbs;
        add_trees(&mut all.trees, b.trees);
    }
    Ok(all)
}

/// The solid base piece `d` as a shell on its pillars, with the notes on
/// what is not engraved; `Err((too low, why))` if it cannot be.
fn shell_of(ctx: &Ctx, d: &DesignedPiece, too_tall: bool) -> Result<Built, (bool, String)> {
    let p = ctx.p;
    let job = ShellJob {
        tin: ctx.tin,
        beds: ctx.beds,
        min_thickness_mm: p.min_thickness_mm,
        max_indent_mm: ctx.max_indent_mm,
        fit_offset_mm: p.fit_offset_mm,
        params: &p.pillars,
        max_height_mm: p.max_height_mm,
        max_length_mm: ctx.diag,
        floor_mm: if too_tall { SHELL_FLOOR_MM } else { p.pillars.min_height_mm.max(SHELL_FLOOR_MM) },
        side_mm: p.pillars.size_mm.max(d.size_mm[2] * PILLAR_SLENDERNESS),
    };
    let pieces = shelled(d, &job, p.labels.as_ref())?;
    let mut not_engraved: Vec<SkippedPiece> = pieces[1..]
        .iter()
        .map(|pillar| SkippedPiece {
            code: pillar.code.clone(),
            reason: format!(
                "a pillar is too narrow for its code; it stands in the socket of {} that the assembly guide shows",
                d.code
            ),
        })
        .collect();
    if pieces[0].label.is_none() && p.labels.is_some() {
        not_engraved.push(SkippedPiece {
            code: d.code.clone(),
            reason: "no room for the code between the pillar sockets under the shell".into(),
        });
    }
    Ok(Built {
        pieces: pieces.into_iter().map(|d| (d, None)).collect(),
        not_engraved,
        not_shelled: None,
        crumbs: 0,
        trees: [0; 4],
    })
}

/// `s` (a pillar) turned about the y axis to lie on its +x face: (x, y, z)
/// → (z, y, x_max − x), a proper rotation, so the orientation of the
/// triangles is kept.
fn lie_down(s: &Solid) -> Lying {
    let face = s.vertices.iter().map(|v| v[0]).fold(f64::NEG_INFINITY, f64::max);
    let vertices: Vec<[f64; 3]> = s.vertices.iter().map(|v| [v[2], v[1], face - v[0]]).collect();
    let shadow = geo::ConvexHull::convex_hull(&geo_types::MultiPoint::from(
        vertices.iter().map(|v| geo_types::Point::new(v[0], v[1])).collect::<Vec<_>>(),
    ));
    Lying { solid: Solid { vertices, triangles: s.triangles.clone() }, footprint: MultiPolygon(vec![shadow]) }
}

/// The pillars' side is at least this fraction of the piece's height.
const PILLAR_SLENDERNESS: f64 = 1.0 / 20.0;

/// A shell's lowest point (its sockets' bottoms) is at least this high (mm).
const SHELL_FLOOR_MM: f64 = 1.0;

/// What one segment piece became.
#[derive(Default)]
pub(crate) struct Built {
    /// Its pieces (one, or a shell and its pillars; none if nothing was
    /// left after the offset), each with its mesh problem if it has one.
    pub pieces: Vec<(DesignedPiece, Option<String>)>,
    /// Pieces whose code is not engraved, and why.
    pub not_engraved: Vec<SkippedPiece>,
    /// Why it was to be a shell but is not.
    pub not_shelled: Option<String>,
    /// Small parts a pinch parted off, left out as crumbs.
    pub crumbs: usize,
    /// Trees printed, shrunk to fit, left out.
    pub trees: [usize; 4],
}

/// Welds what a print file cannot tell apart (it stores single precision),
/// rounds to what it stores, flips away the slivers that leaves
/// ([`crate::kernel::sliver`]), and checks exactly that: the solid, the
/// checker's report, and the mesh problem if there is one.
fn finish(solid: Solid) -> (Solid, crate::MeshReport, Option<String>) {
    let mut solid = crate::kernel::weld::weld(&solid, crate::kernel::weld::WELD_MM);
    for v in &mut solid.vertices {
        *v = v.map(|c| c as f32 as f64);
    }
    let flips = crate::kernel::sliver::flip_slivers(&mut solid);
    if flips > 0 {
        tracing::debug!(flips, "flipped slivers the rounding to single precision left");
    }
    let r = crate::kernel::check::check(&solid);
    let closed = r.boundary_edges + r.non_manifold_edges + r.inconsistent_edges + r.degenerate_triangles == 0;
    if closed && r.bodies > 1 {
        return (solid, r.clone(), Some(format!("{} separate bodies", r.bodies)));
    }
    let problem = (!closed).then(|| {
        for (a, b, n) in crate::kernel::check::bad_edges(&solid).into_iter().take(8) {
            tracing::debug!(
                "bad edge ({:.4}, {:.4}, {:.4}) – ({:.4}, {:.4}, {:.4}), {n} triangles",
                a[0],
                a[1],
                a[2],
                b[0],
                b[1],
                b[2]
            );
        }
        format!(
            "{} boundary, {} non-manifold, {} inconsistent edges, {} degenerate triangles",
            r.boundary_edges, r.non_manifold_edges, r.inconsistent_edges, r.degenerate_triangles
        )
    });
    (solid, r, problem)
}

/// The solid base piece `d` as a shell on pillars: the shell (with its code
/// on a plate where it fits, if `labels`) first, then its pillars.
/// `Err((too low, why))` if it cannot be, every piece closed and manifold.
fn shelled(
    d: &DesignedPiece,
    job: &ShellJob,
    labels: Option<&LabelParams>,
) -> Result<Vec<DesignedPiece>, (bool, String)> {
    let mut shell = Solid { vertices: Vec::new(), triangles: Vec::new() };
    let mut feet = Vec::new();
    let mut engraved = None;
    // The code goes under the largest island.
    let big = largest(&d.footprint);
    for (i, poly) in d.footprint.0.iter().enumerate() {
        let label = labels.filter(|_| Some(i) == big).map(|lp| (d.code.as_str(), lp));
        let n = d.footprint.0.len();
        let (s, h) = crate::shell::build(poly, job, label)
            .map_err(|(low, why)| (low, if n > 1 { format!("island {} of {n}: {why}", i + 1) } else { why }))?;
        engraved = engraved.or(h);
        append(&mut shell, s.shell);
        feet.extend(s.pillars);
    }
    let (shell, r, problem) = finish(shell);
    if let Some(p) = problem {
        return Err((false, format!("the shell is not closed and manifold: {p}")));
    }
    let size = |r: &crate::MeshReport| [0, 1, 2].map(|k| r.bbox[1][k] - r.bbox[0][k]);
    let mut out = vec![DesignedPiece {
        solid: shell,
        size_mm: size(&r),
        volume_mm3: r.volume_mm3,
        kind: PieceKind::Shell,
        replaces: Some(Replaced { volume_mm3: d.volume_mm3, measures: measure(&d.solid) }),
        label: engraved,
        lying: None,
        ..d.clone()
    }];
    for (k, (foot, s)) in feet.into_iter().enumerate() {
        let (solid, r, problem) = finish(s);
        if let Some(p) = problem {
            return Err((false, format!("a pillar is not closed and manifold: {p}")));
        }
        let lying = Some(Box::new(lie_down(&solid)));
        out.push(DesignedPiece {
            lying,
            code: format!("{}-P{}", d.code, k + 1),
            layer: PILLAR_LAYER.to_string(),
            material: d.material.clone(),
            color: d.color,
            size_mm: size(&r),
            volume_mm3: r.volume_mm3,
            solid,
            footprint: MultiPolygon(vec![foot]),
            pinch_shrink_mm: 0.0,
            label: None,
            kind: PieceKind::Pillar,
            replaces: None,
        });
    }
    Ok(out)
}

/// Appends `s` to `acc` as another shell.
fn append(acc: &mut Solid, s: Solid) {
    let off = acc.vertices.len() as u32;
    acc.vertices.extend(s.vertices);
    acc.triangles.extend(s.triangles.into_iter().map(|t| t.map(|v| v + off)));
}
