//! Bridges (paper §6.1): a bridge's deck shows over what passes under it.
//!
//! Each way of a path class tagged `bridge` (any value but `no`) is a deck
//! at its `layer` (1 when untagged, as OSM's bridges are). Its outline, as
//! wide as the path prints, is cut out of every feature of another class
//! made from an object on a lower layer (the river, the sea, a railway or
//! road beneath), so the deck runs unbroken where the priorities would
//! otherwise let the water or the lower way win. Buildings are never cut.

use geo::{BooleanOps, BoundingRect, Intersects};
use geo_types::{MultiPolygon, Rect};

use crate::osm::OsmObject;

/// One bridge deck.
pub(crate) struct Deck {
    /// The class it belongs to (never cut by its own class).
    pub class: usize,
    /// Its `layer`.
    pub layer: i32,
    /// Its outline (model mm).
    pub area: MultiPolygon<f64>,
    bbox: Rect<f64>,
}

impl Deck {
    /// A deck of class `class` made of object `o` buffered to `area`.
    pub fn new(class: usize, o: &OsmObject, area: MultiPolygon<f64>) -> Option<Deck> {
        let bbox = area.bounding_rect()?;
        Some(Deck { class, layer: layer(o), area, bbox })
    }
}

/// Whether `o` is a bridge.
pub(crate) fn is_bridge(o: &OsmObject) -> bool {
    o.tag("bridge").is_some_and(|v| v != "no")
}

/// The `layer` of `o`: its tag, else 1 for a bridge, else 0.
pub(crate) fn layer(o: &OsmObject) -> i32 {
    match o.tag("layer").and_then(|v| v.trim().parse::<i32>().ok()) {
        Some(l) => l.clamp(-5, 5),
        None => is_bridge(o) as i32,
    }
}

/// `area` (an object of class `class` on `layer`) less the decks of other
/// classes above it; `None` if no deck touches it.
pub(crate) fn under_decks(
    area: &MultiPolygon<f64>,
    class: usize,
    layer: i32,
    decks: &[Deck],
) -> Option<MultiPolygon<f64>> {
    let b = area.bounding_rect()?;
    let over: Vec<&Deck> =
        decks.iter().filter(|d| d.class != class && d.layer > layer && d.bbox.intersects(&b)).collect();
    if over.is_empty() {
        return None;
    }
    let cut = geo::unary_union(over.iter().flat_map(|d| d.area.0.iter()));
    let out = area.difference(&cut);
    (out != *area).then_some(out)
}
