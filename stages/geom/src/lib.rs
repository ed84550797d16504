//! The planar geometry kernel every stage shares: one place for each
//! predicate, distance and small algorithm, so no stage keeps its own copy.
//!
//! Points are `[f64; 2]` in whatever unit the caller works in (model mm or
//! map metres); polygons are [`geo_types`]. Where [`geo`] has the algorithm,
//! the function here is a thin wrapper that fixes the conventions the stages
//! rely on.
//!
//! ```
//! use landscaper_geom::{point_segment_distance, SegGrid};
//!
//! let grid = SegGrid::new(vec![[[0.0, 0.0], [10.0, 0.0]], [[0.0, 5.0], [10.0, 5.0]]]);
//! let mut scratch = Vec::new();
//! assert_eq!(grid.distance_within([3.0, 1.0], 2.0, &mut scratch), Some(1.0));
//! assert_eq!(point_segment_distance([13.0, 4.0], &grid.segs[0]), 5.0);
//! ```

#![forbid(unsafe_code)]
#![warn(missing_docs)]

/// A point `[x, y]` in the plane.
pub type Pt = [f64; 2];

mod distance;
mod font;
mod hull;
mod offset;
mod pole;
mod predicates;
mod rotation;
mod segments;

pub use distance::{point_ring_distance, point_segment_distance, point_segment_distance2, segment_distance2};
pub use font::{text_advance, text_outline, text_strokes, text_width};
pub use hull::{convex_hull, edge_angles, enclosing_circle, min_area_rect_angle, rotated_size};
pub use offset::{clearance_style, drop_slivers, fill_pinholes, grow, shrink, SLIVER_MM2};
pub use pole::pole_of_inaccessibility;
pub use predicates::{cross, orient2d, point_in_multipolygon, point_in_ring};
pub use rotation::{transform, Rot};
pub use segments::{bbox, bounds, points_bbox, BoxGrid, Seg, SegGrid};
