//! Base pieces (paper §4.1, §6): the terrain from a flat bottom (or a
//! shell's underside) up to a top that steps down into the beds of the
//! feature layers.
//!
//! * [`beds`]: where each layer's bed is and how deep ([`Beds`]);
//! * [`stepped`]: the base solid with its step walls ([`extrude_base`]);
//! * `underside`: what is under the top: a flat bottom with a code cut into
//!   it, or a shell's underside with its bosses;
//! * `pinch`: the extra vertex copies where a level meets itself at a point.

mod beds;
mod pinch;
mod stepped;
mod underside;

pub(crate) use beds::{Bed, Beds};
pub(crate) use stepped::{extrude_base, extrude_stepped_labelled};
pub(crate) use underside::{Boss, Under};
