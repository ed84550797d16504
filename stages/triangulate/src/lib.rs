//! The triangulate stage (paper §4, §4.1.1): one constrained Delaunay
//! triangulation (spade) of the region in model millimetres.
//!
//! * Every ring of every feature and the region outline are constraints,
//!   inserted with splitting at crossings (`constraints.rs`). For every
//!   constraint edge of the final triangulation the stage records which
//!   (feature, direction) boundaries run along it, recovered after all splits
//!   by walking each input segment along the constraint edges (`walk.rs`).
//! * DEM samples fill the interior by greedy error-driven insertion: the worst
//!   grid sample of the worst triangle is inserted until every triangle is
//!   within `max_error_mm` of the DEM's bilinear surface at every grid sample,
//!   after longest-edge bisection has brought every edge under `max_edge_mm`
//!   (`refine.rs`).
//! * The summary measures the final surface against every grid sample inside
//!   the region, and measures what a regular grid would need (`stats.rs`).
//! * [`synthetic`] makes small terrains for the tests and benchmarks of this
//!   and the later stages.
#![forbid(unsafe_code)]
#![warn(missing_docs)]

mod constraints;
mod planar;
mod raster;
mod refine;
mod stats;
pub mod synthetic;
mod walk;

use landscaper_model::{HeightGrid, ProgressSink, Terrain};
use serde::{Deserialize, Serialize};
use spade::{ConstrainedDelaunayTriangulation, Point2, Triangulation};

/// Format version of [`Triangulated`]; bump when the output changes.
pub const VERSION: u32 = 2;

/// The shortest default longest edge (mm): 4 cells of a fine grid (a DEM
/// at `inputs.dem_resolution_mm`, 0.2 mm) would be 0.8 mm, a vertex per
/// half a square millimetre where the error bound asks for far fewer.
pub const MIN_DEFAULT_EDGE_MM: f64 = 2.0;

/// The feature index used for the region outline in [`Boundary::feature`].
pub const REGION: u32 = u32::MAX;

/// The triangulation spade builds for us: plain 2D points in model mm.
pub(crate) type Cdt = ConstrainedDelaunayTriangulation<Point2<f64>>;

/// Parameters of the triangulate stage.
#[derive(Serialize, Deserialize, Clone, Debug, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct TriParams {
    /// Largest allowed vertical distance (mm) between the mesh and the DEM's
    /// bilinear surface at any grid sample inside the region.
    pub max_error_mm: f64,
    /// Longest allowed edge (mm); `None` = 4 × the height grid spacing, at
    /// least [`MIN_DEFAULT_EDGE_MM`].
    pub max_edge_mm: Option<f64>,
}

impl Default for TriParams {
    fn default() -> Self {
        TriParams { max_error_mm: 0.05, max_edge_mm: None }
    }
}

/// The triangle mesh of the region.
#[derive(Serialize, Deserialize, Clone, Debug, PartialEq)]
pub struct Mesh {
    /// Vertex positions in model mm; z is the bilinear height of the DEM grid.
    /// Indexed like the triangulation's vertices (a few may be used by no
    /// triangle, e.g. split points of feature boundaries just outside the region).
    pub vertices: Vec<[f64; 3]>,
    /// Triangles inside the region, counter-clockwise seen from above.
    pub triangles: Vec<[u32; 3]>,
    /// Every constraint edge of the triangulation, sorted by `(a, b)`.
    pub constraints: Vec<ConstraintEdge>,
}

/// A constraint edge and the boundaries that run along it.
#[derive(Serialize, Deserialize, Clone, Debug, PartialEq, Eq)]
pub struct ConstraintEdge {
    /// The smaller vertex index.
    pub a: u32,
    /// The larger vertex index.
    pub b: u32,
    /// The boundaries along this edge, sorted by `(feature, forward)`; a
    /// feature may appear twice (e.g. a ring that doubles back on itself).
    pub boundaries: Vec<Boundary>,
}

/// One feature boundary along a constraint edge.
#[derive(Serialize, Deserialize, Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub struct Boundary {
    /// Index into `Terrain::features`; [`REGION`] (`u32::MAX`) is the region outline.
    pub feature: u32,
    /// True if the feature's ring (outer rings CCW, holes CW) runs from `a` to `b`.
    pub forward: bool,
}

/// Figures about the triangulation.
#[derive(Serialize, Deserialize, Clone, Debug, PartialEq)]
pub struct TriSummary {
    /// Vertices of the mesh.
    pub vertices: usize,
    /// Triangles inside the region.
    pub triangles: usize,
    /// Constraint edges.
    pub constraint_edges: usize,
    /// Largest vertical error (mm) against the DEM grid samples inside the region.
    pub max_error_mm: f64,
    /// RMS vertical error (mm) against the DEM grid samples inside the region.
    pub rms_error_mm: f64,
    /// DEM grid samples inside the region (the samples the errors are measured on).
    pub dem_samples_in_region: usize,
    /// DEM grid samples inserted as vertices by error-driven refinement.
    pub dem_samples_used: usize,
    /// Vertices inserted by longest-edge bisection to respect `max_edge_mm`.
    pub edge_split_vertices: usize,
    /// The longest edge allowed (mm).
    pub max_edge_mm: f64,
    /// Grid samples that would have been inserted but lie on a constraint edge
    /// or vertex (their error is bounded by the boundary profile splitting).
    pub blocked_samples: usize,
    /// The coarsest regular-grid stride (in DEM samples, at most
    /// `max_edge_mm / spacing`) whose triangulated sub-grid has a max error
    /// no larger than this mesh's `max_error_mm`.
    pub regular_grid_stride: usize,
    /// Triangles that regular grid needs to cover the region (2 per cell).
    pub regular_grid_triangles_at_same_error: usize,
    /// Input segments whose chain of constraint edges could not be recovered
    /// after splitting (0 unless the input is pathologically degenerate).
    pub unrecovered_segments: usize,
    /// Constraint insertions spade aborted even after retries (0 unless the
    /// input is pathologically degenerate).
    pub failed_constraints: usize,
    /// How far (mm) the triangulation's boundary edges stray from the input
    /// segments (rounding of split points; ~1e-12 on clean input).
    pub max_boundary_deviation_mm: f64,
}

/// The output of the stage.
#[derive(Serialize, Deserialize, Clone, Debug, PartialEq)]
pub struct Triangulated {
    /// The mesh.
    pub mesh: Mesh,
    /// Its figures.
    pub summary: TriSummary,
}

/// Invalid input to the triangulate stage.
#[derive(Debug, thiserror::Error)]
pub enum TriError {
    /// The region polygon has fewer than 3 distinct points or no area.
    #[error("the region outline is empty or has no area: check the config's region")]
    EmptyRegion,
    /// The height grid is unusable.
    #[error("the height grid is invalid: {0}")]
    BadGrid(String),
    /// A parameter is out of range.
    #[error("invalid triangulate parameter: {0}")]
    BadParams(String),
    /// A coordinate is not finite or too large.
    #[error("feature {feature} has a coordinate spade cannot triangulate: {detail}")]
    BadCoordinate {
        /// The feature (`u32::MAX` = region).
        feature: u32,
        /// What spade said.
        detail: String,
    },
    /// spade gave up on a degenerate configuration of constraints.
    #[error("the triangulation failed on degenerate feature boundaries: {0}")]
    Degenerate(String),
}

/// Triangulates the terrain: constraints first, then DEM samples.
pub fn triangulate(t: &Terrain, p: &TriParams, progress: &dyn ProgressSink) -> Result<Triangulated, TriError> {
    let g = &t.heights;
    let max_edge = check_input(g, p)?;
    let mut rings = constraints::collect_rings(t, max_edge, p.max_error_mm)?;
    planar::split_at_intersections(&mut rings, max_edge);
    let mut cdt = Cdt::new();
    let (pieces, failed_constraints) = constraints::insert(&mut cdt, &rings, progress)?;
    let (bounds, ..) = walk::recover(&cdt, &pieces);
    let inside = walk::inside_faces(&cdt, &bounds);
    let refined = refine::refine(&mut cdt, g, inside, max_edge, p.max_error_mm, progress)?;

    // The final boundaries and inside flags, recomputed from scratch.
    let (bounds, unrecovered, deviation) = walk::recover(&cdt, &pieces);
    let inside = walk::inside_faces(&cdt, &bounds);
    let mesh = build_mesh(&cdt, g, bounds, &inside);
    let st = stats::measure(&mesh, g, max_edge, progress);
    let summary = TriSummary {
        vertices: mesh.vertices.len(),
        triangles: mesh.triangles.len(),
        constraint_edges: mesh.constraints.len(),
        max_error_mm: st.max_error,
        rms_error_mm: st.rms_error,
        dem_samples_in_region: st.samples,
        dem_samples_used: refined.samples_inserted,
        edge_split_vertices: refined.edge_splits,
        max_edge_mm: max_edge,
        blocked_samples: refined.blocked,
        regular_grid_stride: st.grid_stride,
        regular_grid_triangles_at_same_error: st.grid_triangles,
        unrecovered_segments: unrecovered,
        failed_constraints,
        max_boundary_deviation_mm: deviation,
    };
    tracing::debug!(?summary, "triangulated");
    Ok(Triangulated { mesh, summary })
}

/// Checks the height grid and the parameters; returns the longest edge allowed (mm).
fn check_input(g: &HeightGrid, p: &TriParams) -> Result<f64, TriError> {
    if g.nx < 2
        || g.ny < 2
        || g.z.len() != g.nx * g.ny
        || g.spacing.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater)
    {
        return Err(TriError::BadGrid(format!(
            "{}×{} samples with spacing {} ({} values)",
            g.nx,
            g.ny,
            g.spacing,
            g.z.len()
        )));
    }
    if !(p.max_error_mm.is_finite() && p.max_error_mm > 0.0) {
        return Err(TriError::BadParams(format!("max_error_mm must be > 0, got {}", p.max_error_mm)));
    }
    let max_edge = p.max_edge_mm.unwrap_or((4.0 * g.spacing).max(MIN_DEFAULT_EDGE_MM));
    if !(max_edge.is_finite() && max_edge > 0.0) {
        return Err(TriError::BadParams(format!("max_edge_mm must be > 0, got {max_edge}")));
    }
    Ok(max_edge)
}

/// The mesh of the final triangulation: every vertex at the grid's height,
/// the faces `inside` the region, the constraint edges with their boundaries.
fn build_mesh(cdt: &Cdt, g: &HeightGrid, bounds: walk::Bounds, inside: &[bool]) -> Mesh {
    let vertices: Vec<[f64; 3]> = cdt
        .vertices()
        .map(|v| {
            let q = v.position();
            [q.x, q.y, g.height(q.x, q.y)]
        })
        .collect();
    let mut triangles = Vec::new();
    for f in cdt.inner_faces() {
        if inside[f.fix().index()] {
            let [a, b, c] = f.vertices().map(|v| v.fix().index() as u32);
            triangles.push([a, b, c]);
        }
    }
    let constraints: Vec<ConstraintEdge> = bounds
        .into_iter()
        .map(|((a, b), mut boundaries)| {
            boundaries.sort();
            ConstraintEdge { a, b, boundaries }
        })
        .collect();
    Mesh { vertices, triangles, constraints }
}
