//! Post-processing (paper section 5.2): merging pieces while they still fit
//! the full printable area.
//!
//! Nodes are the pieces of one layer, edges join pieces that share a cut
//! (a stretch of grid line of positive length). In order of highest cost
//! `1/a` (smallest piece first), a piece absorbs its neighbours, smallest
//! first, as long as the union still fits the bed less margin with rotation
//! allowed; then the next unprocessed piece is taken. Smallest-first makes
//! pieces below the minimum area merge whenever some neighbour allows it.
//!
//! Only pieces that share a cut merge, so every merged piece is one body;
//! what is small afterwards has no neighbour it can join (a whole small
//! feature, a tooth cut off at a corner) and stays a piece of its own.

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
pub(crate) fn merge(pieces: &[RawPiece], adj: &[(usize, usize)], area: Printable) -> Vec<Vec<usize>> {
    let mut g = groups(pieces, adj);
    merge_neighbours(&mut g, area);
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
