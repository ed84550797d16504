//! The parameters of the pack stage: the printer, the packing and the
//! constants of the print estimate ([`crate::estimate`]).

use landscaper_model::config::Bed;
use serde::{Deserialize, Serialize};

use crate::PackError;

/// Parameters of the pack stage. Every field has a default ([`Default`]).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PackParams {
    /// The printer's bed: rectangle `[width, depth]` or circle (diameter), mm.
    /// Bed coordinates have their origin at the bed's corner (of the bounding
    /// square, for a circle).
    pub bed: Bed,
    /// Margin kept free along the bed's edge (mm).
    pub margin_mm: f64,
    /// The printer's maximum print height (mm): taller pieces are not placed.
    pub max_height_mm: f64,
    /// Least distance between two pieces of one session (mm).
    pub spacing_mm: f64,
    /// Rotations about z tried for every piece: every `rotation_step_deg`
    /// degrees, plus the angles of the piece's minimum-area bounding rectangle.
    pub rotation_step_deg: f64,
    /// Cell size of the occupancy raster the placement searches (mm). Smaller
    /// packs tighter (pieces lose at most one cell each to the raster) and
    /// takes longer.
    pub grid_mm: f64,
    /// Layer height (mm).
    pub layer_height_mm: f64,
    /// Infill: the filled fraction of a piece's inside (0..1).
    pub infill: f64,
    /// Number of perimeters (walls) around every layer.
    pub perimeters: u32,
    /// Extrusion width of a perimeter (mm).
    pub perimeter_width_mm: f64,
    /// Solid layers on top of a piece.
    pub top_layers: u32,
    /// Solid layers at the bottom of a piece.
    pub bottom_layers: u32,
    /// Skins are this much more than top and bottom layers over the areas
    /// seen from above and below: a slicer adds solid infill where slopes
    /// thin the shell.
    pub skin_factor: f64,
    /// Filled fraction of the room under the faces that get support.
    pub support_density: f64,
    /// Support's sheath: mm³ per mm of footprint boundary and mm of the
    /// supported faces' mean height (support grows out to a coarse grid
    /// around thin strips, so it follows their outline).
    pub support_sheath_mm: f64,
    /// Support's interface and edge: mm³ per mm of footprint boundary.
    pub support_edge_mm2: f64,
    /// Raft under a piece: mm³ per mm² of its footprint.
    pub raft_mm: f64,
    /// Raft along the footprint's boundary (its expansion): mm³ per mm.
    pub raft_edge_mm2: f64,
    /// Average volumetric flow of perimeters (mm³/s), slow outer walls,
    /// acceleration and short moves included.
    pub wall_flow_mm3_s: f64,
    /// Average flow of top, bottom and solid infill (mm³/s).
    pub skin_flow_mm3_s: f64,
    /// Average flow of sparse infill (mm³/s): long straight moves.
    pub infill_flow_mm3_s: f64,
    /// Average flow of support and its interface (mm³/s).
    pub support_flow_mm3_s: f64,
    /// Average flow of the raft (mm³/s): the first layer's speed.
    pub raft_flow_mm3_s: f64,
    /// Time of one layer change of the whole plate (s).
    pub layer_change_s: f64,
    /// Travel and retraction overhead per piece and layer (s).
    pub piece_layer_s: f64,
    /// Filament density (g/cm³); PLA 1.24.
    pub density_g_cm3: f64,
    /// Filament diameter (mm).
    pub filament_diameter_mm: f64,
    /// Longest session by the estimate (minutes): a plate takes no piece
    /// that would make it longer; a piece longer by itself gets its own.
    pub max_session_minutes: f64,
    /// Filament to buy on top of the estimate (fraction).
    pub filament_margin: f64,
    /// Elephant's-foot compensation (mm) the session files ask the slicer
    /// for: each piece's first layer inset by this much. 0: not set.
    pub elephant_foot_mm: f64,
}

impl Default for PackParams {
    /// The paper's MakerGear M2 (200 × 250 mm bed, 5 mm margin, 200 mm high),
    /// 3 mm spacing, rotations every 15°, a 0.5 mm raster, and PLA at 0.2 mm
    /// layers, 15 % infill, two 0.45 mm perimeters, 4 top and 3 bottom layers;
    /// sessions of at most 12 h, 15 % more filament bought than estimated.
    /// The skin, support, raft and time constants are fitted (least squares
    /// on relative error, each kind against its own kind of extrusion in the
    /// G-code) to PrusaSlicer 2.5's slicing of the 59 sessions of the demo
    /// and both examples with these settings; README gives the errors.
    fn default() -> Self {
        PackParams {
            bed: Bed::Rectangle([200.0, 250.0]),
            margin_mm: 5.0,
            max_height_mm: 200.0,
            spacing_mm: 3.0,
            rotation_step_deg: 15.0,
            grid_mm: 0.5,
            layer_height_mm: 0.2,
            infill: 0.15,
            perimeters: 2,
            perimeter_width_mm: 0.45,
            top_layers: 4,
            bottom_layers: 3,
            skin_factor: 1.2,
            support_density: 0.19,
            support_sheath_mm: 0.70,
            support_edge_mm2: 1.39,
            raft_mm: 0.135,
            raft_edge_mm2: 1.06,
            wall_flow_mm3_s: 3.11,
            skin_flow_mm3_s: 1.70,
            infill_flow_mm3_s: 5.43,
            support_flow_mm3_s: 3.10,
            raft_flow_mm3_s: 1.79,
            layer_change_s: 0.0,
            piece_layer_s: 3.31,
            density_g_cm3: 1.24,
            filament_diameter_mm: 1.75,
            max_session_minutes: 720.0,
            filament_margin: 0.15,
            elephant_foot_mm: 0.0,
        }
    }
}
impl PackParams {
    /// The parameters with the printer of a model config.
    pub fn from_printer(printer: &landscaper_model::config::Printer) -> PackParams {
        PackParams {
            bed: printer.bed.clone(),
            margin_mm: printer.margin_mm,
            max_height_mm: printer.max_height_mm,
            elephant_foot_mm: printer.elephant_foot_mm,
            ..PackParams::default()
        }
    }

    /// Checks that every parameter is usable.
    pub(crate) fn validate(&self) -> Result<(), PackError> {
        let bad = |m: String| Err(PackError::BadParams(m));
        let pos = |v: f64| v > 0.0 && v.is_finite();
        let nonneg = |v: f64| v >= 0.0 && v.is_finite();
        if !nonneg(self.margin_mm) {
            return bad(format!("margin_mm must be ≥ 0, not {}", self.margin_mm));
        }
        match self.bed {
            Bed::Rectangle([w, d]) if !(pos(w) && pos(d) && w > 2.0 * self.margin_mm && d > 2.0 * self.margin_mm) => {
                return bad(format!("bed [{w}, {d}] mm leaves no room inside a {} mm margin", self.margin_mm));
            }
            Bed::Circle(dia) if !(pos(dia) && dia > 2.0 * self.margin_mm) => {
                return bad(format!("bed circle {dia} mm leaves no room inside a {} mm margin", self.margin_mm));
            }
            _ => {}
        }
        for (name, v) in [
            ("max_height_mm", self.max_height_mm),
            ("grid_mm", self.grid_mm),
            ("layer_height_mm", self.layer_height_mm),
            ("perimeter_width_mm", self.perimeter_width_mm),
            ("wall_flow_mm3_s", self.wall_flow_mm3_s),
            ("skin_flow_mm3_s", self.skin_flow_mm3_s),
            ("infill_flow_mm3_s", self.infill_flow_mm3_s),
            ("support_flow_mm3_s", self.support_flow_mm3_s),
            ("raft_flow_mm3_s", self.raft_flow_mm3_s),
            ("density_g_cm3", self.density_g_cm3),
            ("filament_diameter_mm", self.filament_diameter_mm),
            ("max_session_minutes", self.max_session_minutes),
        ] {
            if !pos(v) {
                return bad(format!("{name} must be > 0, not {v}"));
            }
        }
        for (name, v) in [
            ("spacing_mm", self.spacing_mm),
            ("skin_factor", self.skin_factor),
            ("support_sheath_mm", self.support_sheath_mm),
            ("support_edge_mm2", self.support_edge_mm2),
            ("raft_mm", self.raft_mm),
            ("raft_edge_mm2", self.raft_edge_mm2),
            ("layer_change_s", self.layer_change_s),
            ("piece_layer_s", self.piece_layer_s),
            ("filament_margin", self.filament_margin),
            ("elephant_foot_mm", self.elephant_foot_mm),
        ] {
            if !nonneg(v) {
                return bad(format!("{name} must be ≥ 0, not {v}"));
            }
        }
        for (name, v) in [("infill", self.infill), ("support_density", self.support_density)] {
            if !(0.0..=1.0).contains(&v) {
                return bad(format!("{name} must be between 0 and 1, not {v}"));
            }
        }
        if !(self.rotation_step_deg > 0.0 && self.rotation_step_deg <= 360.0) {
            return bad(format!("rotation_step_deg must be in (0, 360], not {}", self.rotation_step_deg));
        }
        if self.grid_mm < 0.05 {
            return bad(format!("grid_mm must be at least 0.05 mm (the raster gets too large), not {}", self.grid_mm));
        }
        let (w, d) = self.bed_size();
        if w / self.grid_mm > 20_000.0 || d / self.grid_mm > 20_000.0 {
            return bad(format!(
                "grid_mm {} is too fine for a {w} × {d} mm bed (more than 20000 cells a side)",
                self.grid_mm
            ));
        }
        Ok(())
    }

    /// The bed's outer size `(width, depth)` in mm (a circle's bounding square).
    pub fn bed_size(&self) -> (f64, f64) {
        match self.bed {
            Bed::Rectangle([w, d]) => (w, d),
            Bed::Circle(dia) => (dia, dia),
        }
    }

    /// The bed's area (mm²).
    pub(crate) fn bed_area(&self) -> f64 {
        match self.bed {
            Bed::Rectangle([w, d]) => w * d,
            Bed::Circle(dia) => std::f64::consts::PI * dia * dia / 4.0,
        }
    }
}
