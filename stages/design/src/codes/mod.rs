//! Piece codes (paper §1, coding): where a piece's code goes ([`place`]) and
//! how it is cut into the piece's bottom (`pocket`).

mod place;
mod pocket;

pub use place::{place, Label, LabelParams};
pub(crate) use pocket::{engraved_bottom, extrude_with_pockets};
