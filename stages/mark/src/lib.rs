//! The mark stage (paper §4.1.2 and "Handling Partial Covering"): which
//! features contain each triangle, the containment tree T, one visible
//! feature per triangle, and the feature submeshes.
//!
//! Marking is region growing over the triangle adjacency
//! ([`winding_numbers`]), not a ray per triangle: one exact ray per connected component seeds the winding
//! numbers, and crossing a constraint edge changes the winding number of each
//! feature whose boundary runs along it. Coinciding boundaries, holes touching
//! outer rings and identical features of different classes are exact because
//! every boundary on an edge is applied.

#![forbid(unsafe_code)]
#![warn(missing_docs)]

mod adjacency;
mod overlap;
mod submesh;
mod tree;
mod winding;

pub use adjacency::Adjacency;
pub use submesh::polygons;
pub use winding::{grow as winding_numbers, Windings};

use landscaper_model::{ProgressSink, Terrain};
use landscaper_triangulate::{Triangulated, REGION};
use serde::{Deserialize, Serialize};

/// Format version of [`Marked`]; bump when the output changes.
pub const VERSION: u32 = 1;

/// Parameters of the mark stage.
#[derive(Serialize, Deserialize, Clone, Debug, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct MarkParams {
    /// Class indices in priority order, first wins; empty = the longest
    /// shared boundary decides.
    pub priorities: Vec<u16>,
    /// Overlap regions smaller than this (mm²) are dropped: given to the
    /// overlapping feature with the largest submesh.
    pub min_overlap_mm2: f64,
}

impl Default for MarkParams {
    fn default() -> Self {
        MarkParams { priorities: Vec::new(), min_overlap_mm2: 0.5 }
    }
}

/// The triangles of one visible feature (or of the bare base).
#[derive(Serialize, Deserialize, Clone, Debug, PartialEq)]
pub struct Submesh {
    /// Feature index, `u32::MAX` for the base.
    pub feature: u32,
    /// Its class, `u16::MAX` for the base.
    pub class: u16,
    /// Triangle indices, ascending.
    pub triangles: Vec<u32>,
    /// Closed vertex loops (first vertex not repeated): outer CCW, holes CW.
    pub boundary: Vec<Vec<u32>>,
}

/// Figures of one class.
#[derive(Serialize, Deserialize, Clone, Debug, PartialEq)]
pub struct ClassSummary {
    /// Class index.
    pub class: u16,
    /// Class name.
    pub name: String,
    /// Features of the class.
    pub features: usize,
    /// Features with at least one triangle.
    pub nonempty: usize,
    /// Features visible somewhere.
    pub visible_features: usize,
    /// Triangles where the class is visible.
    pub triangles: usize,
    /// Area (mm²) where the class is visible.
    pub area_mm2: f64,
}

/// Figures of the stage.
#[derive(Serialize, Deserialize, Clone, Debug, PartialEq)]
pub struct MarkSummary {
    /// Triangles marked.
    pub triangles: usize,
    /// Per class.
    pub classes: Vec<ClassSummary>,
    /// Triangles of the bare base.
    pub base_triangles: usize,
    /// Area (mm²) of the bare base.
    pub base_area_mm2: f64,
    /// Features with no triangle.
    pub empty_features: usize,
    /// Overlap regions decided by the priority list.
    pub overlaps_by_priority: usize,
    /// Overlap regions decided by the longest boundary.
    pub overlaps_by_boundary: usize,
    /// Overlap regions below `min_overlap_mm2`, dropped.
    pub tiny_overlaps_dropped: usize,
    /// Depth of the containment tree (1 = no nesting).
    pub tree_depth: usize,
    /// Distinct winding states.
    pub states: usize,
    /// Edges where region growing met a different state than expected (0 for
    /// closed boundaries).
    pub inconsistent_crossings: usize,
}

/// The output of the stage.
#[derive(Serialize, Deserialize, Clone, Debug, PartialEq)]
pub struct Marked {
    /// Per triangle: the smallest feature containing it (f_t), `u32::MAX` = none.
    pub smallest: Vec<u32>,
    /// Per triangle: the feature shown after the overlap rules, `u32::MAX` = base.
    pub visible: Vec<u32>,
    /// Per feature: its parent in the containment tree T.
    pub parent: Vec<Option<u32>>,
    /// Features with no triangles.
    pub empty: Vec<u32>,
    /// One per feature visible somewhere, plus the base (last), sorted by feature.
    pub submeshes: Vec<Submesh>,
    /// Figures.
    pub summary: MarkSummary,
}

/// Invalid input to the mark stage.
#[derive(Debug, thiserror::Error)]
pub enum MarkError {
    /// The mesh is malformed.
    #[error("the triangulation is malformed: {0}")]
    BadMesh(String),
    /// The mesh refers to more features than the terrain has.
    #[error("a constraint edge refers to feature {feature}, but the terrain has {features} features: the triangulation is from another terrain")]
    UnknownFeature {
        /// The feature index.
        feature: u32,
        /// How many the terrain has.
        features: usize,
    },
    /// A priority names a class that does not exist.
    #[error("priority class {class} does not exist (there are {classes} classes)")]
    UnknownClass {
        /// The class index.
        class: u16,
        /// How many there are.
        classes: usize,
    },
}

/// Marks every triangle and builds the tree and the submeshes.
pub fn mark(t: &Terrain, tri: &Triangulated, p: &MarkParams, progress: &dyn ProgressSink) -> Result<Marked, MarkError> {
    let m = &tri.mesh;
    let nf = t.features.len();
    check_constraints(t, tri)?;
    let ncls = t.classes.len().max(t.features.iter().map(|f| f.class as usize + 1).max().unwrap_or(0));
    let rank = class_ranks(&p.priorities, ncls)?;
    let n = m.triangles.len();
    progress.phase("mark: adjacency", n as u64);
    let adj = adjacency::Adjacency::new(m)?;
    progress.inc(n as u64);
    progress.phase("mark: winding numbers", n as u64);
    let w = winding::grow(m, &adj);
    progress.inc(n as u64);
    let tri_area: Vec<f64> = m
        .triangles
        .iter()
        .map(|tr| {
            let [a, b, c] = tr.map(|k| m.vertices[k as usize]);
            ((b[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (b[1] - a[1])) / 2.0
        })
        .collect();
    progress.phase("mark: tree and overlaps", n as u64);
    let tree = tree::build(&w, &tri_area, nf);
    let smallest: Vec<u32> = w.of.iter().map(|&s| tree.smallest[s as usize]).collect();
    let class: Vec<u16> = t.features.iter().map(|f| f.class).collect();
    let res = overlap::resolve(m, &adj, &w, &tree, &class, &rank, &tri_area, p.min_overlap_mm2);
    progress.inc(n as u64);
    progress.phase("mark: submeshes", n as u64);
    let submeshes = submesh::build(m, &adj, &res.visible, &class);
    progress.inc(n as u64);

    let empty: Vec<u32> = (0..nf as u32).filter(|&f| tree.count[f as usize] == 0).collect();
    let (classes, base_triangles, base_area_mm2) = class_summaries(t, ncls, &tree, &submeshes, &tri_area);
    let summary = MarkSummary {
        triangles: n,
        classes,
        base_triangles,
        base_area_mm2,
        empty_features: empty.len(),
        overlaps_by_priority: res.by_priority,
        overlaps_by_boundary: res.by_boundary,
        tiny_overlaps_dropped: res.tiny,
        tree_depth: tree.depth,
        states: w.states.len(),
        inconsistent_crossings: w.inconsistent,
    };
    tracing::debug!(?summary, "marked");
    Ok(Marked { smallest, visible: res.visible, parent: tree.parent, empty, submeshes, summary })
}

/// Checks that every constraint edge is a valid vertex pair and names only
/// features of the terrain.
fn check_constraints(t: &Terrain, tri: &Triangulated) -> Result<(), MarkError> {
    let m = &tri.mesh;
    let nf = t.features.len();
    for c in &m.constraints {
        if c.a >= c.b || c.b as usize >= m.vertices.len() {
            return Err(MarkError::BadMesh(format!("constraint edge ({}, {}) is invalid", c.a, c.b)));
        }
        if let Some(b) = c.boundaries.iter().find(|b| b.feature != REGION && b.feature as usize >= nf) {
            return Err(MarkError::UnknownFeature { feature: b.feature, features: nf });
        }
    }
    Ok(())
}

/// Per class (of `ncls`): its position in `priorities` (the first if it is
/// listed twice), `usize::MAX` if unlisted.
fn class_ranks(priorities: &[u16], ncls: usize) -> Result<Vec<usize>, MarkError> {
    let mut rank = vec![usize::MAX; ncls];
    for (k, &c) in priorities.iter().enumerate() {
        if c as usize >= ncls {
            return Err(MarkError::UnknownClass { class: c, classes: ncls });
        }
        if rank[c as usize] == usize::MAX {
            rank[c as usize] = k;
        }
    }
    Ok(rank)
}

/// The figures of every class, and the triangles and area of the bare base.
fn class_summaries(
    t: &Terrain,
    ncls: usize,
    tree: &tree::Tree,
    submeshes: &[Submesh],
    tri_area: &[f64],
) -> (Vec<ClassSummary>, usize, f64) {
    let mut classes: Vec<ClassSummary> = (0..ncls)
        .map(|c| ClassSummary {
            class: c as u16,
            name: t.classes.get(c).cloned().unwrap_or_default(),
            features: 0,
            nonempty: 0,
            visible_features: 0,
            triangles: 0,
            area_mm2: 0.0,
        })
        .collect();
    for (f, feat) in t.features.iter().enumerate() {
        let cs = &mut classes[feat.class as usize];
        cs.features += 1;
        cs.nonempty += usize::from(tree.count[f] > 0);
    }
    let (mut base_triangles, mut base_area_mm2) = (0, 0.0);
    for s in submeshes {
        let area: f64 = s.triangles.iter().map(|&k| tri_area[k as usize]).sum();
        if s.feature == u32::MAX {
            base_triangles = s.triangles.len();
            base_area_mm2 = area;
        } else {
            let cs = &mut classes[s.class as usize];
            cs.visible_features += 1;
            cs.triangles += s.triangles.len();
            cs.area_mm2 += area;
        }
    }
    (classes, base_triangles, base_area_mm2)
}

/// The ancestors of `feature` in T, nearest first, up to the root (the
/// feature itself is not included; unknown features have none).
pub fn ancestors(m: &Marked, feature: u32) -> Vec<u32> {
    let mut out = Vec::new();
    let mut f = feature;
    while let Some(Some(p)) = m.parent.get(f as usize) {
        out.push(*p);
        f = *p;
        if out.len() > m.parent.len() {
            break;
        }
    }
    out
}
