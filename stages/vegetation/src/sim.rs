//! One stand's simulation, after Lane and Prusinkiewicz (2002), "Generating
//! spatial distributions for multilevel models of plant communities": a
//! local-to-global model in which every tree is a circle (its crown) that
//! grows each step. A tree overlapped by one at least as large (the
//! dominance rule of Deussen et al. 1998: d < α (r_i + r_j)) is dominated:
//! it stops growing and dies unless it survives in the shade (self-thinning);
//! a tree at its full size dies with the senescence probability; new seeds
//! recruit where there is room. Dominance is found for all trees at once on
//! a uniform grid of cells two maximum crowns wide, O(N) a step.
//!
//! The printed stand is its canopy at the last step: the trees no larger
//! tree overlaps whose crown is at least the canopy threshold, so no two
//! printed crowns overlap.

use crate::domain::Domain;
use crate::rng::Rng;

/// A stand's parameters, lengths in model mm.
pub(crate) struct Stand {
    /// A seed's crown radius.
    pub r_seed: f64,
    /// Growth of the radius per step.
    pub growth: f64,
    /// The range a tree's full radius is drawn from.
    pub r_full: [f64; 2],
    /// The smallest radius of a canopy (printed) tree.
    pub r_canopy: f64,
    /// α of the interaction rule.
    pub alpha: f64,
    /// The chance a dominated tree survives a step.
    pub shade: f64,
    /// The chance a full-grown tree dies in a step.
    pub senescence: f64,
    /// Seeds tried per step over the domain's bounding box.
    pub seeds: usize,
}

/// A tree of the simulation.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Sapling {
    pub p: [f64; 2],
    pub r: f64,
    r_full: f64,
    dominated: bool,
}

/// Runs `steps` steps; the canopy (see the module) and how many trees were
/// recruited in all.
pub(crate) fn run(domain: &Domain, stand: &Stand, steps: u32, rng: &mut Rng) -> (Vec<Sapling>, usize) {
    let mut trees: Vec<Sapling> = Vec::new();
    let mut recruited = 0;
    let mut scratch = Vec::new();
    for _ in 0..steps {
        recruited += recruit(domain, stand, rng, &mut trees, &mut scratch);
        let room = dominance(&mut trees, stand.alpha, stand.r_full[1]);
        for (t, room) in trees.iter_mut().zip(room).filter(|(t, _)| !t.dominated) {
            t.r = (t.r + stand.growth.min(room)).min(t.r_full);
        }
        trees.retain(|t| {
            let dies = if t.dominated {
                rng.next_f64() >= stand.shade
            } else {
                t.r >= t.r_full && rng.next_f64() < stand.senescence
            };
            !dies
        });
    }
    dominance(&mut trees, stand.alpha, stand.r_full[1]);
    trees.retain(|t| !t.dominated && t.r >= stand.r_canopy);
    (trees, recruited)
}

/// Seeds of one step: those in open cells with room for a canopy crown.
fn recruit(domain: &Domain, stand: &Stand, rng: &mut Rng, trees: &mut Vec<Sapling>, scratch: &mut Vec<u32>) -> usize {
    let span = [domain.size[0] as f64 * domain.cell, domain.size[1] as f64 * domain.cell];
    let mut n = 0;
    for _ in 0..stand.seeds {
        let p = [domain.origin[0] + rng.next_f64() * span[0], domain.origin[1] + rng.next_f64() * span[1]];
        let full = stand.r_full[0] + rng.next_f64() * (stand.r_full[1] - stand.r_full[0]);
        if !domain.is_open(p) {
            continue;
        }
        let room = domain.room(p, stand.r_full[1], scratch);
        if room < stand.r_canopy {
            continue;
        }
        let r_full = full.min(room);
        trees.push(Sapling { p, r: stand.r_seed.min(r_full), r_full, dominated: false });
        n += 1;
    }
    n
}

/// Marks every tree overlapped by one at least as large (ties: the earlier
/// tree wins) as dominated, the others not; and returns how far each tree
/// may grow without overlapping a neighbour that is not dominated: half the
/// gap to the nearest (crowns grow into the room they have, so a stand
/// closes its canopy instead of thinning itself to a sparse one).
fn dominance(trees: &mut [Sapling], alpha: f64, r_max: f64) -> Vec<f64> {
    if trees.is_empty() {
        return Vec::new();
    }
    let cell = 2.0 * alpha * r_max;
    let (lo, hi) = landscaper_geom::bounds(trees.iter().map(|t| t.p));
    let nx = ((hi[0] - lo[0]) / cell) as usize + 1;
    let ny = ((hi[1] - lo[1]) / cell) as usize + 1;
    let cell_of = |p: [f64; 2]| (((p[0] - lo[0]) / cell) as usize, ((p[1] - lo[1]) / cell) as usize);
    // A counting sort of the trees into cells.
    let mut start = vec![0usize; nx * ny + 1];
    for t in trees.iter() {
        let (i, j) = cell_of(t.p);
        start[j * nx + i + 1] += 1;
    }
    for c in 0..nx * ny {
        start[c + 1] += start[c];
    }
    let mut fill = start.clone();
    let mut items = vec![0u32; trees.len()];
    for (k, t) in trees.iter().enumerate() {
        let (i, j) = cell_of(t.p);
        items[fill[j * nx + i]] = k as u32;
        fill[j * nx + i] += 1;
    }
    let found: Vec<(bool, f64)> = (0..trees.len())
        .map(|k| {
            let t = trees[k];
            let (i, j) = cell_of(t.p);
            let (mut over, mut room) = (false, f64::INFINITY);
            for jj in j.saturating_sub(1)..(j + 2).min(ny) {
                for ii in i.saturating_sub(1)..(i + 2).min(nx) {
                    let c = jj * nx + ii;
                    for &o in &items[start[c]..start[c + 1]] {
                        let (o, u) = (o as usize, &trees[o as usize]);
                        if o == k {
                            continue;
                        }
                        let d = ((u.p[0] - t.p[0]).powi(2) + (u.p[1] - t.p[1]).powi(2)).sqrt();
                        let gap = d / alpha - t.r - u.r;
                        if gap < 0.0 {
                            over |= u.r > t.r || (u.r == t.r && o < k);
                        } else if !u.dominated {
                            room = room.min(gap / 2.0);
                        }
                    }
                }
            }
            (over, room)
        })
        .collect();
    for (t, (d, _)) in trees.iter_mut().zip(&found) {
        t.dominated = *d;
    }
    found.into_iter().map(|(_, r)| r).collect()
}
