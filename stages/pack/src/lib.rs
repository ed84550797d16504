//! The pack stage (paper §1, §7): pieces packed onto the printer bed, one
//! material per print session.
//!
//! * `params.rs`: [`PackParams`], the printer, the packing and the estimate's constants.
//! * `stage.rs`: the stage function [`pack`]; `types.rs`: what it returns ([`Packed`]).
//! * `geom.rs` (rotations, hulls, enclosing circles), `plate.rs` (the printable
//!   area), `raster.rs` (the occupancy raster), `place.rs` (first fit over
//!   plates, bottom-left over rotations), [`verify`] (the exact checks).
//! * [`estimate`]: filament and print time.
//! * [`files`]: the session 3MF and STL; `svg.rs`: the plates and the assembly
//!   guide; `png.rs`: the guide as a PNG; `preview.rs`: a shaded picture of the
//!   assembled model; [`slicer`]: PrusaSlicer's own estimate.
//! * `font.rs` (the stroke font of the PNGs), `label.rs` (where a code goes).
#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod estimate;
pub mod files;
mod font;
mod index;
mod label;
mod params;
mod place;
mod plate;
mod png;
mod preview;
mod raster;
pub mod slicer;
mod stage;
mod svg;
mod types;
pub mod verify;

pub use files::{session_3mf, session_solids, session_stl};
pub use params::PackParams;
pub use png::{assembly_png, svg_png, ASSEMBLY_MAX_PX, ASSEMBLY_PX, MIN_CAP_PX};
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
