//! The design stage (paper §4.1, §6, §7): printable solids from pieces.
//!
//! [`design`] turns every piece of the segment stage into closed, printable
//! solids ([`Designed`]). The crate is built as rooms, one per kind of solid:
//!
//! * `kernel/`: 2.5D solids closed by construction ([`extrude`] a footprint
//!   between a bottom and a top [`Surface`]: [`Flat`], [`Offset`], the
//!   terrain [`TinSurface`]), footprint cleaning, breakline cutting, the
//!   footprint's constrained triangulation, welding, the mesh checker
//!   ([`check()`]) and a solid's measures ([`measure()`]);
//! * `base/`: base pieces whose top steps down into the beds of the feature
//!   layers, over a flat bottom or a shell's underside;
//! * `shell.rs`: thin shells on pillars for tall base pieces (§7.2,
//!   [`PillarParams`]);
//! * `codes/`: placing a piece's code and cutting it into the bottom
//!   ([`LabelParams`]);
//! * [`offset`]: the fit offsets; `piece.rs`: one segment piece made into
//!   its solids; `stage.rs`: the stage;
//! * `plate.rs`: the title plate, flat-topped with its text engraved
//!   ([`TitlePlate`]);
//! * [`stl`] and [`threemf`]: the output formats.
//!
//! * `trees.rs`: the vegetation stage's crowns as cones on the forest
//!   layers' tops ([`TreeStyle`], [`Crown`]).
//!
//! * `roofs.rs`: the roofs node's walls and roofs as the top of the
//!   building layers' pieces ([`RoofStyle`]).
//!
//! Stencils (design part 2) get a room of their own beside `base/` and
//! `shell.rs`.

#![forbid(unsafe_code)]
#![warn(missing_docs)]

mod base;
mod codes;
mod kernel;
pub mod offset;
mod piece;
mod plate;
mod roofs;
mod shell;
mod stage;
pub mod stl;
pub mod threemf;
mod trees;
mod types;

pub use codes::LabelParams;
pub use kernel::{
    bad_edges, check, extrude, measure, sections, solid, ExtrudeOptions, Flat, Measures, MeshReport, Offset, Section,
    Solid, Surface, TinSurface, SUPPORT_ANGLE_DEG,
};
pub use roofs::RoofStyle;
pub use shell::PillarParams;
pub use stage::{design, design_with, design_with_trees, Extras, VERSION};
pub use trees::{Crown, TreeStyle};
pub use types::{
    DesignParams, DesignSummary, Designed, DesignedPiece, Engraving, LayerStyle, Lying, PieceKind, Replaced,
    SkippedPiece, TitlePlate, PILLAR_LAYER,
};

/// Why a solid could not be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DesignError {
    /// The footprint polygon is unusable (empty, not finite, self-touching).
    #[error("invalid piece footprint: {0}")]
    BadFootprint(String),
    /// The top is not at least the minimum thickness above the bottom somewhere.
    #[error(
        "the piece is too thin at ({x:.3}, {y:.3}) mm: top {top:.4} mm, bottom {bottom:.4} mm, \
         minimum thickness {min:.4} mm"
    )]
    TooThin {
        /// Model x (mm) of the offending vertex.
        x: f64,
        /// Model y (mm) of the offending vertex.
        y: f64,
        /// Top height there (mm).
        top: f64,
        /// Bottom height there (mm).
        bottom: f64,
        /// The required minimum thickness (mm).
        min: f64,
    },
    /// A bed floor is less than the minimum thickness above the base's bottom.
    #[error(
        "the bed of layer {layer} is deeper than the base under it at ({x:.3}, {y:.3}) mm: floor at \
         {floor:.4} mm, minimum thickness {min:.4} mm (lower the layer's indent or raise the base thickness)"
    )]
    BedTooDeep {
        /// The layer whose bed it is.
        layer: String,
        /// Model x (mm).
        x: f64,
        /// Model y (mm).
        y: f64,
        /// The bed floor's height there (mm).
        floor: f64,
        /// The required minimum thickness (mm).
        min: f64,
    },
    /// A layer has no style in the parameters.
    #[error("no style (material, colour, thickness, indent) is given for layer {0}")]
    NoStyle(String),
    /// The parameters are unusable.
    #[error("invalid design parameters: {0}")]
    BadParams(String),
    /// The 2D triangulation failed (degenerate input the cleaning did not catch).
    #[error("triangulating the piece footprint failed: {0}")]
    Triangulation(String),
}
