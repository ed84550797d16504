//! Post-processing (paper section 5.2): merging pieces while they still fit
//! the full printable area, then grouping the small leftovers of a cell.
//!
//! Nodes are the pieces of one layer, edges join pieces that share a cut
//! (a stretch of grid line of positive length). In order of highest cost
//! `1/a` (smallest piece first), a piece absorbs its neighbours, smallest
//! first, as long as the union still fits the bed less margin with rotation
//! allowed; then the next unprocessed piece is taken. Smallest-first makes
//! pieces below the minimum area merge whenever some neighbour allows it.
//!
//! What is still below the minimum area afterwards has no neighbour it can
//! join, typically a whole small feature (a building, a pond). Those of one
//! cell are grouped into one piece, a print object of several islands, as long
//! as the group fits; the choice keeps a layer of a thousand buildings from
//! becoming a thousand pieces while large separate components stay separate.
//! A group that is still too small joins the nearest piece of its own or a
//! neighbouring cell that it fits with (a cut-off tooth that touches its main
//! piece only at a point, say).

use crate::cut::RawPiece;
use crate::fit::{fits, Printable};
use crate::geom::Pt;
use landscaper_geom::convex_hull;
use std::collections::BTreeSet;

struct Group {
    members: Vec<usize>,
    hull: Vec<Pt>,
    area: f64,
    nbrs: BTreeSet<usize>,
    alive: bool,
    done: bool,
}

/// The merged pieces as lists of raw piece indices (each sorted), ordered by
/// the home cell (the cell of the largest member), then by decreasing area.
pub(crate) fn merge(
    pieces: &[RawPiece],
    adj: &[(usize, usize)],
    area: Printable,
    min_piece_mm2: f64,
) -> Vec<Vec<usize>> {
    let mut g = groups(pieces, adj);
    merge_neighbours(&mut g, area);
    group_small(&mut g, pieces, area, min_piece_mm2);
    join_nearest(&mut g, pieces, area, min_piece_mm2);
    let mut out: Vec<(usize, [i32; 2])> =
        (0..g.len()).filter(|&i| g[i].alive).map(|i| (i, home(&g[i], pieces))).collect();
    out.sort_by(|a, b| a.1.cmp(&b.1).then(g[b.0].area.total_cmp(&g[a.0].area)).then(a.0.cmp(&b.0)));
    out.into_iter()
        .map(|(i, _)| {
            let mut m = g[i].members.clone();
            m.sort_unstable();
            m
        })
        .collect()
}

/// One group per raw piece, joined to the pieces it shares a cut with.
fn groups(pieces: &[RawPiece], adj: &[(usize, usize)]) -> Vec<Group> {
    let mut g: Vec<Group> = pieces
        .iter()
        .enumerate()
        .map(|(i, p)| Group {
            members: vec![i],
            hull: convex_hull(p.rings[0].iter().copied()),
            area: p.area,
            nbrs: BTreeSet::new(),
            alive: true,
            done: false,
        })
        .collect();
    for &(a, b) in adj {
        g[a].nbrs.insert(b);
        g[b].nbrs.insert(a);
    }
    g
}

/// Smallest piece first, each absorbs its neighbours, smallest first, while
/// the union fits.
fn merge_neighbours(g: &mut [Group], area: Printable) {
    loop {
        let next = (0..g.len())
            .filter(|&i| g[i].alive && !g[i].done)
            .min_by(|&a, &b| g[a].area.total_cmp(&g[b].area).then(a.cmp(&b)));
        let Some(x) = next else { break };
        loop {
            let mut cand: Vec<usize> = g[x].nbrs.iter().copied().collect();
            cand.sort_by(|&a, &b| g[a].area.total_cmp(&g[b].area).then(a.cmp(&b)));
            let mut absorbed = false;
            for y in cand {
                let h = convex_hull(g[x].hull.iter().chain(&g[y].hull).copied());
                if fits(&h, area) {
                    absorb(g, x, y, h);
                    absorbed = true;
                    break;
                }
            }
            if !absorbed {
                break;
            }
        }
        g[x].done = true;
    }
}

/// The home cell of a group: the cell of its largest member.
fn home(grp: &Group, pieces: &[RawPiece]) -> [i32; 2] {
    let big = grp
        .members
        .iter()
        .copied()
        .max_by(|&a, &b| pieces[a].area.total_cmp(&pieces[b].area).then(b.cmp(&a)))
        .unwrap_or(0);
    pieces[big].cell
}

/// Groups the small leftovers per home cell, smallest first, while the
/// group fits.
fn group_small(g: &mut [Group], pieces: &[RawPiece], area: Printable, min_piece_mm2: f64) {
    let mut small: Vec<usize> = (0..g.len()).filter(|&i| g[i].alive && g[i].area < min_piece_mm2).collect();
    small.sort_by(|&a, &b| {
        home(&g[a], pieces).cmp(&home(&g[b], pieces)).then(g[a].area.total_cmp(&g[b].area)).then(a.cmp(&b))
    });
    let mut open: Option<usize> = None;
    for &y in &small {
        if let Some(x) = open.filter(|&x| home(&g[x], pieces) == home(&g[y], pieces)) {
            let h = convex_hull(g[x].hull.iter().chain(&g[y].hull).copied());
            if fits(&h, area) {
                absorb(g, x, y, h);
                continue;
            }
        }
        open = Some(y);
    }
}

/// Still small (no fitting neighbour across a cut, no small companions):
/// joins the nearest piece of the same or a neighbouring cell that fits.
fn join_nearest(g: &mut [Group], pieces: &[RawPiece], area: Printable, min_piece_mm2: f64) {
    let mut left: Vec<usize> = (0..g.len()).filter(|&i| g[i].alive && g[i].area < min_piece_mm2).collect();
    left.sort_by(|&a, &b| g[a].area.total_cmp(&g[b].area).then(a.cmp(&b)));
    for y in left {
        if !g[y].alive || g[y].area >= min_piece_mm2 {
            continue;
        }
        let cells: Vec<[i32; 2]> = g[y].members.iter().map(|&m| pieces[m].cell).collect();
        let near = |grp: &Group| {
            grp.members.iter().any(|&m| {
                let c = pieces[m].cell;
                cells.iter().any(|d| (c[0] - d[0]).abs() <= 1 && (c[1] - d[1]).abs() <= 1)
            })
        };
        let mut cand: Vec<(f64, usize)> = (0..g.len())
            .filter(|&x| x != y && g[x].alive && near(&g[x]))
            .map(|x| (hull_gap(&g[x].hull, &g[y].hull), x))
            .collect();
        cand.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        for (_, x) in cand {
            let h = convex_hull(g[x].hull.iter().chain(&g[y].hull).copied());
            if fits(&h, area) {
                absorb(g, x, y, h);
                break;
            }
        }
    }
}

/// Distance between the bounding boxes of two point sets (0 when they overlap).
fn hull_gap(a: &[Pt], b: &[Pt]) -> f64 {
    let (Some(p), Some(q)) =
        (landscaper_geom::points_bbox(a.iter().copied()), landscaper_geom::points_bbox(b.iter().copied()))
    else {
        return f64::INFINITY;
    };
    let dx = (q[0][0] - p[1][0]).max(p[0][0] - q[1][0]).max(0.0);
    let dy = (q[0][1] - p[1][1]).max(p[0][1] - q[1][1]).max(0.0);
    dx.hypot(dy)
}

fn absorb(g: &mut [Group], x: usize, y: usize, h: Vec<Pt>) {
    let ym = std::mem::take(&mut g[y].members);
    let yn = std::mem::take(&mut g[y].nbrs);
    g[y].alive = false;
    g[x].members.extend(ym);
    g[x].hull = h;
    g[x].area += g[y].area;
    for n in yn {
        if n != x {
            g[n].nbrs.remove(&y);
            g[n].nbrs.insert(x);
            g[x].nbrs.insert(n);
        }
    }
    g[x].nbrs.remove(&y);
}
