//! The solid kernel: 2.5D solids closed by construction, and what they are
//! built from.
//!
//! * [`solid`]: a footprint extruded between a bottom and a top [`Surface`]
//!   ([`extrude`]); [`tin`]: the terrain surface ([`TinSurface`]);
//! * [`footprint`] cleans footprint rings, [`cut`] cuts the surfaces'
//!   breaklines at the footprint's boundary, [`planar`] triangulates a
//!   footprint with constraints;
//! * [`weld`] merges coincident vertices, [`check`] is the project's mesh
//!   checker, [`measure`] a solid's measures for print estimates.
//!
//! Every solid the design stage writes is made here or from these parts.

pub mod check;
pub mod cut;
pub mod footprint;
pub mod measure;
pub mod planar;
pub mod sliver;
pub mod solid;
pub mod tin;
pub mod weld;

pub use check::{bad_edges, check, MeshReport};
pub use measure::{measure, sections, Measures, Section, SUPPORT_ANGLE_DEG};
pub use solid::{extrude, ExtrudeOptions, Flat, Offset, Solid, Surface};
pub use tin::TinSurface;
