#![warn(missing_docs)]
//! The pack stage (paper §1, §7): pieces packed onto the printer bed, one
//! material per print session.
//!
//! * [`params`]: [`PackParams`], the printer, the packing and the estimate's constants.
//! * [`stage`]: the stage function [`pack`]; [`types`]: what it returns ([`Packed`]).
//! * [`geom`] (rotations, hulls, enclosing circles), [`raster`] (the occupancy
//!   raster), [`place`] (first fit over plates, bottom-left over rotations).
//! * [`estimate`]: filament and print time.
//! * [`files`]: the session 3MF and STL; [`svg`]: the plates and the assembly
//!   guide; [`png`]: the guide as a PNG; [`preview`]: a shaded picture of the
//!   assembled model; [`slicer`]: PrusaSlicer's own estimate.

pub mod estimate;
pub mod files;
pub mod font;
pub mod geom;
pub mod label;
pub mod params;
pub mod place;
pub mod png;
pub mod preview;
pub mod raster;
pub mod slicer;
pub mod stage;
pub mod svg;
pub mod types;
pub mod verify;

pub use files::{session_3mf, session_solids, session_stl, slug};
pub use params::PackParams;
pub use png::assembly_png;
pub use preview::{preview_png, PREVIEW_PX};
pub use stage::{pack, VERSION};
pub use svg::{assembly_svg, sessions_svg};
pub use types::{MaterialCount, PackSummary, Packed, Placement, Session, ShellSavings, Unplaced};

/// Why the pack stage could not run.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PackError {
    /// The parameters are unusable.
    #[error("invalid pack parameters: {0}")]
    BadParams(String),
    /// Two pieces have the same code.
    #[error("two pieces have the code {0}: piece codes must be unique")]
    DuplicateCode(String),
    /// Rendering the PNG failed.
    #[error("rendering the PNG failed: {0}")]
    Render(String),
    /// Running the slicer failed.
    #[error("slicer: {0}")]
    Slicer(String),
}
