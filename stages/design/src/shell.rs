//! Thin shells on pillars (paper §7.2): where the base is tall, its visible
//! top is printed as a shell a fraction of a millimetre thick under its
//! deepest bed, carried by square pillars standing on the table.
//!
//! The shell is a base solid ([`crate::base::stepped::extrude_base`]) whose
//! underside is the terrain lowered by the deepest indent plus the shell
//! thickness. Under each pillar the underside carries a *boss*: a square
//! ring hanging down by the socket depth, its hole the socket the pillar's
//! head fits into with half the fit offset as clearance on every side (the
//! fit offset is the total play, as everywhere). A pillar is a
//! prism from z = 0 up to the underside itself ([`crate::extrude`]), so its
//! head bears on the socket's ceiling wherever it stands. The code goes onto
//! a plate hanging down from the underside with the letters cut through it.
//!
//! Pillars stand on a lattice of the configured spacing in model
//! coordinates, so the pillars of neighbouring pieces line up; a piece with
//! room for fewer than three pillars (not all in a line) tries half and a
//! quarter of the spacing, and stays solid if that fails too.

use geo::{Area, BoundingRect, Contains, ConvexHull};
use geo_types::{Coord, LineString, MultiPoint, MultiPolygon, Point, Polygon};
use serde::{Deserialize, Serialize};

use crate::base::{extrude_base, Beds, Boss, Under};
use crate::codes::{place, LabelParams};
use crate::kernel::solid::{extrude, ExtrudeOptions, Flat, Offset, Solid};
use crate::kernel::tin::TinSurface;

/// How shells and pillars are built.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PillarParams {
    /// Build tall base pieces as shells on pillars. Pieces taller than the
    /// printer are built so wherever they can be, even when this is off.
    pub enabled: bool,
    /// A base piece becomes a shell only if the shell's underside is at
    /// least this high (mm) everywhere; pillars stand only where their
    /// sockets' bottoms are too.
    pub min_height_mm: f64,
    /// The shell's thickness under its deepest bed (mm); elsewhere it is
    /// thicker by that bed's indent.
    pub shell_mm: f64,
    /// The spacing of the pillar lattice (mm).
    pub spacing_mm: f64,
    /// The smallest side of a (square) pillar (mm). Taller pillars are wider:
    /// a twentieth of the piece's height.
    pub size_mm: f64,
    /// How deep a pillar's head reaches into its socket (mm).
    pub socket_depth_mm: f64,
    /// The thickness of a socket's wall (mm).
    pub wall_mm: f64,
}

impl Default for PillarParams {
    /// Off; shells 0.5 mm thick (the paper's) on 6 mm pillars every 40 mm,
    /// where the shell is at least 20 mm up; 3 mm deep sockets with 1.2 mm
    /// walls (three 0.4 mm lines).
    fn default() -> Self {
        PillarParams {
            enabled: false,
            min_height_mm: 20.0,
            shell_mm: 0.5,
            spacing_mm: 40.0,
            size_mm: 6.0,
            socket_depth_mm: 3.0,
            wall_mm: 1.2,
        }
    }
}

/// An axis-aligned square of half-side `h` about `c`, counter-clockwise.
fn square(c: [f64; 2], h: f64) -> Polygon<f64> {
    let s = crate::kernel::footprint::snap2;
    let pts = [[-h, -h], [h, -h], [h, h], [-h, h], [-h, -h]].map(|d| {
        let p = s([c[0] + d[0], c[1] + d[1]]);
        Coord { x: p[0], y: p[1] }
    });
    Polygon::new(LineString::from(pts.to_vec()), vec![])
}

/// Clearance (mm) between a boss and the piece's edge or the code's box.
const MARGIN_MM: f64 = 1.0;

/// Pillar centres inside `poly` whose bosses (half-side `half`) fit with a
/// margin, where `ok`: the lattice of `spacing`, or of half or a quarter of
/// it if that leaves fewer than three pillars not in a line. Empty if none
/// does.
pub(crate) fn layout(poly: &Polygon<f64>, half: f64, spacing: f64, ok: impl Fn([f64; 2]) -> bool) -> Vec<[f64; 2]> {
    let Some(b) = poly.bounding_rect() else { return Vec::new() };
    for s in [spacing, spacing / 2.0, spacing / 4.0] {
        // Bosses keep a margin between each other too.
        if s < 2.0 * half + MARGIN_MM {
            break;
        }
        let mut out = Vec::new();
        let (i0, i1) = ((b.min().x / s - 0.5).floor() as i64, (b.max().x / s - 0.5).ceil() as i64);
        let (j0, j1) = ((b.min().y / s - 0.5).floor() as i64, (b.max().y / s - 0.5).ceil() as i64);
        for j in j0..=j1 {
            for i in i0..=i1 {
                let c = [(i as f64 + 0.5) * s, (j as f64 + 0.5) * s];
                let room = square(c, half + MARGIN_MM);
                if poly.contains(&room) && ok(c) {
                    out.push(c);
                }
            }
        }
        let spread = MultiPoint::from(out.iter().map(|c| Point::new(c[0], c[1])).collect::<Vec<_>>())
            .convex_hull()
            .unsigned_area();
        if out.len() >= 3 && spread >= s * s / 4.0 {
            return out;
        }
    }
    Vec::new()
}

/// What a shell is built from, besides its footprint.
pub(crate) struct ShellJob<'a> {
    /// The terrain.
    pub tin: &'a TinSurface,
    /// The beds of the feature layers.
    pub beds: &'a Beds<'a>,
    /// The thinnest anything may be (mm).
    pub min_thickness_mm: f64,
    /// The deepest indent of any layer (mm).
    pub max_indent_mm: f64,
    /// The total play between a pillar and its socket (mm): half of it on
    /// each side.
    pub fit_offset_mm: f64,
    /// The shell and pillar parameters.
    pub params: &'a PillarParams,
    /// The printer's height (mm).
    pub max_height_mm: f64,
    /// The longest a pillar may be (mm): it is printed lying down.
    pub max_length_mm: f64,
    /// The shell's lowest point must be at least this high (mm).
    pub floor_mm: f64,
    /// The pillars' side (mm).
    pub side_mm: f64,
}

/// A pillar: its footprint and its solid.
pub(crate) type Pillar = (Polygon<f64>, Solid);

/// One shell island and its pillars (footprint, solid), in lattice order.
pub(crate) struct Shelled {
    /// The shell.
    pub shell: Solid,
    /// The pillars.
    pub pillars: Vec<Pillar>,
}

/// The code plate under `letters`: their convex hull grown by `grow` mm.
fn plate(letters: &MultiPolygon<f64>, grow: f64) -> Polygon<f64> {
    let pts: Vec<Point<f64>> = letters
        .0
        .iter()
        .flat_map(|p| p.exterior().0.iter())
        .flat_map(|c| {
            [[-grow, -grow], [grow, -grow], [grow, grow], [-grow, grow]].map(|d| Point::new(c.x + d[0], c.y + d[1]))
        })
        .collect();
    let hull = MultiPoint::from(pts).convex_hull();
    let ring: Vec<Coord<f64>> = hull
        .exterior()
        .0
        .iter()
        .map(|c| {
            let p = crate::kernel::footprint::snap2([c.x, c.y]);
            Coord { x: p[0], y: p[1] }
        })
        .collect();
    Polygon::new(LineString::from(ring), vec![])
}

/// Builds `poly` as a shell on pillars, with the code `label` on a plate
/// under it where it fits between the sockets. `Err((too low, why))` says
/// why it cannot be (the caller then keeps the solid piece); too low: the
/// shell would come closer to the table than `job.floor_mm`. Also returns
/// the letter height of the code if it is on the plate.
pub(crate) fn build(
    poly: &Polygon<f64>,
    job: &ShellJob,
    label: Option<(&str, &LabelParams)>,
) -> Result<(Shelled, Option<crate::Engraving>), (bool, String)> {
    let p = job.params;
    // (never thinner than anything may be)
    let under_mm = job.max_indent_mm + p.shell_mm.max(job.min_thickness_mm);
    let lowest = job.tin.lowest_in(poly) - under_mm;
    if lowest < job.floor_mm {
        return Err(too_low(lowest, job));
    }
    let half = job.side_mm / 2.0 + job.fit_offset_mm / 2.0 + p.wall_mm;
    // A socket hangs down from the underside: only where it stays above the floor.
    let high = |c: [f64; 2]| job.tin.lowest_in(&square(c, half)) - under_mm - p.socket_depth_mm >= job.floor_mm;
    let centres = layout(poly, half, p.spacing_mm, high);
    if centres.is_empty() {
        return Err(other(format!(
            "no room for three pillars: their sockets are {:.1} mm wide, the lattice is {} mm or finer, and a \
             socket's bottom must be at least {:.1} mm up",
            2.0 * half,
            p.spacing_mm,
            job.floor_mm
        )));
    }
    let under_tin = Offset(job.tin, -under_mm);
    let (shell, lo, code) = shell_with_code(poly, job, &under_tin, &centres, half, label)?;
    let hi = shell.vertices.iter().map(|v| v[2]).fold(f64::NEG_INFINITY, f64::max);
    if lo < job.floor_mm {
        return Err(too_low(lo, job));
    }
    if hi - lo > job.max_height_mm {
        return Err(other(format!(
            "the shell alone is {:.1} mm tall, more than the printer's {} mm",
            hi - lo,
            job.max_height_mm
        )));
    }
    let pillars = pillars(&centres, &under_tin, job)?;
    Ok((Shelled { shell, pillars }, code))
}

/// Why a shell cannot be built that does not say it would be too low.
fn other(why: String) -> (bool, String) {
    (false, why)
}

/// The error for a shell reaching down to `lowest` mm, below the floor.
fn too_low(lowest: f64, job: &ShellJob) -> (bool, String) {
    (
        true,
        format!(
            "the shell would reach down to {lowest:.1} mm, below the {:.1} mm a shell needs under it",
            job.floor_mm
        ),
    )
}

/// The shell over `under_tin` with a socket boss of half-side `half` at
/// every pillar centre and the code `label` on a plate between them where
/// it fits: the shell, its lowest point, and the code's letter height if it
/// is on. The code is a nicety: if its plate spoils the shell (or hangs too
/// low), it is left off.
fn shell_with_code(
    poly: &Polygon<f64>,
    job: &ShellJob,
    under_tin: &Offset,
    centres: &[[f64; 2]],
    half: f64,
    label: Option<(&str, &LabelParams)>,
) -> Result<(Solid, f64, Option<crate::Engraving>), (bool, String)> {
    // The code goes between the sockets: place it in the footprint with them
    // as holes (half the margin round each, so no two holes overlap). The
    // plate grows the letters by at most half the label margin (√2 of that
    // diagonally), so it stays inside the room.
    let code = label.and_then(|(code, lp)| {
        let mut room = poly.clone();
        for &c in centres {
            room.interiors_push(square(c, half + MARGIN_MM / 2.0).exterior().clone());
        }
        let grow = lp.stroke_mm.min(lp.margin_mm / 2.0);
        // (The full margin only: the plate needs it.)
        let lp = LabelParams { min_margin_mm: lp.margin_mm, ..lp.clone() };
        place(code, &room, &lp).ok().map(|l| (plate(&l.letters, grow), l, lp.depth_mm))
    });
    let socket = job.side_mm / 2.0 + job.fit_offset_mm / 2.0;
    let mut bosses: Vec<Boss> = centres
        .iter()
        .map(|&c| Boss {
            area: MultiPolygon(vec![square(c, half)]),
            minus: MultiPolygon(vec![square(c, socket)]),
            depth_mm: job.params.socket_depth_mm,
        })
        .collect();
    if let Some((pl, l, depth)) = &code {
        bosses.push(Boss { area: MultiPolygon(vec![pl.clone()]), minus: l.letters.clone(), depth_mm: *depth });
    }
    let shell_with = |bosses: &[Boss]| {
        let (shell, _) =
            extrude_base(poly, job.tin, job.beds, job.min_thickness_mm, Under::Shell { surface: under_tin, bosses })
                .map_err(|e| other(format!("the shell cannot be built: {e}")))?;
        let lo = shell.vertices.iter().map(|v| v[2]).fold(f64::INFINITY, f64::min);
        Ok((shell, lo))
    };
    let mut code = code;
    let mut built = shell_with(&bosses);
    if code.is_some() && !matches!(&built, Ok((_, lo)) if *lo >= job.floor_mm) {
        bosses.pop();
        code = None;
        built = shell_with(&bosses);
    }
    let (shell, lo) = built?;
    Ok((shell, lo, code.map(|(_, l, _)| l.engraving())))
}

/// The pillars at `centres`: square prisms from the table up to the
/// shell's underside `under_tin`. Errors if one is too long to print lying
/// down.
fn pillars(centres: &[[f64; 2]], under_tin: &Offset, job: &ShellJob) -> Result<Vec<Pillar>, (bool, String)> {
    let opts = ExtrudeOptions { min_thickness_mm: job.min_thickness_mm };
    let mut pillars = Vec::with_capacity(centres.len());
    for &c in centres {
        let foot = square(c, job.side_mm / 2.0);
        let s = extrude(&foot, under_tin, &Flat(0.0), &opts)
            .map_err(|e| other(format!("a pillar cannot be built: {e}")))?;
        let top = s.vertices.iter().map(|v| v[2]).fold(0.0, f64::max);
        if top.hypot(job.side_mm) > job.max_length_mm {
            return Err(other(format!(
                "its pillars would be up to {top:.1} mm long, and lying down on the bed they fit {:.1} mm",
                job.max_length_mm
            )));
        }
        pillars.push((foot, s));
    }
    Ok(pillars)
}
