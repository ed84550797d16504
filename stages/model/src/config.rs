//! The model config: one JSON file per model.
//!
//! Every field has a default, so a config can be as short as
//!
//! ```json
//! { "region": { "bbox": [1.56, 42.50, 1.62, 42.55] },
//!   "inputs": { "dem": ["andorra.tif"], "osm": ["andorra.osm.pbf"] } }
//! ```
//!
//! Unknown fields are rejected. [`Config::load`] resolves relative input paths
//! against the config file's directory and reports errors with file, line,
//! column and the path of the offending field.

use std::path::{Path, PathBuf};

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use crate::classes::{default_feature_classes, FeatureClass};
use crate::fields::check_name;
pub use crate::printer::{Bed, Printer};
pub use crate::region::Region;

/// A whole model description.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Config {
    /// The file this config was read from (empty if parsed from text).
    #[serde(skip)]
    #[schemars(skip)]
    pub path: PathBuf,
    /// A name for the model, used in output file names. Defaults to the config file's stem.
    #[serde(default)]
    pub name: Option<String>,
    /// The piece of the Earth to model.
    pub region: Region,
    /// The map CRS the model is built in, e.g. `"EPSG:32631"`. Default: the UTM
    /// zone of the region's centre.
    #[serde(default)]
    pub crs: Option<String>,
    /// The scale denominator N of 1:N (10000 means 1 mm on the model is 10 m);
    /// the model may be at most 10 m on a side.
    #[serde(default = "d_scale")]
    pub scale: f64,
    /// The model's east–west extent in mm, instead of `scale`: the scale is
    /// then the region's width in the model CRS over this (ingest reports
    /// it; here it is estimated on a sphere).
    #[serde(default)]
    #[schemars(range(min = 1.0))]
    pub model_width_mm: Option<f64>,
    /// Vertical exaggeration: heights are multiplied by this on top of the scale.
    #[serde(default = "d_one")]
    pub vertical_exaggeration: f64,
    /// Thickness of the base below the lowest point of the terrain, in mm.
    #[serde(default = "d_base")]
    pub base_thickness_mm: f64,
    /// The printer the pieces must fit.
    #[serde(default)]
    pub printer: Printer,
    /// The input files.
    pub inputs: Inputs,
    /// The feature classes; omitted means the default set (water, forest,
    /// grass, residential, buildings, roads, paths, waterways, railways).
    #[serde(default = "default_feature_classes")]
    pub features: Vec<FeatureClass>,
    /// Class names in order of precedence where features of different classes
    /// overlap (first wins). Empty: those of water, waterways, railways,
    /// roads, paths, sea, buildings, residential, grass, forest that exist, in
    /// this order (water keeps its lakes whole, a thin river whose area
    /// cannot be printed shows as its waterway, roads and paths stay
    /// continuous through the areas they cross). Among classes not listed,
    /// the one with the longest boundary along the overlap wins.
    #[serde(default)]
    pub priorities: Vec<String>,
    /// Overlaps between features of different classes smaller than this (mm²)
    /// are dropped rather than decided by the priority rules.
    #[serde(default = "d_min_overlap")]
    pub min_overlap_mm2: f64,
    /// Total clearance between two parts that meet, in mm (paper section 7):
    /// a layer piece and its bed wall, two pieces of one layer, two base
    /// pieces at a cut, a pillar and its socket. Each of the two gives up
    /// half (0.4 mm: 0.2 mm a side). The paper's "0.4 mm for the boundary of
    /// each piece" is 0.8 here. A class may set its own.
    #[serde(default = "d_offset")]
    pub fit_offset_mm: f64,
    /// How far inland (m) the land is eased down to the sea at 0 m (a DEM
    /// puts the coastline metres above the sea: SRTM a median 6.5 m); 0
    /// leaves a step at the shore.
    #[serde(default = "d_coast_band")]
    pub coast_band_m: f64,
    /// The thinnest wall of base (mm) kept between two neighbouring beds at
    /// the terrain; beds closer than that merge into one bed.
    #[serde(default = "d_min_bed_wall")]
    pub min_bed_wall_mm: f64,
    /// Triangulation parameters.
    #[serde(default)]
    pub triangulation: Triangulation,
    /// Segmentation search parameters (paper section 5).
    #[serde(default)]
    pub segmentation: Segmentation,
    /// Piece codes engraved into the pieces' bottoms.
    #[serde(default)]
    pub labels: Labels,
    /// Packing pieces into print sessions, and the print estimates.
    #[serde(default)]
    pub pack: Pack,
    /// Thin shells on pillars for tall base pieces (paper section 7.2).
    #[serde(default)]
    pub pillars: Pillars,
    /// A title plate: the name, scale, north arrow and attribution.
    #[serde(default)]
    pub title: Title,
    /// Trees in the forests (paper section 6.2).
    #[serde(default)]
    pub vegetation: crate::vegetation::Vegetation,
    /// Buildings at their heights, with roofs (paper section 6.3.2).
    #[serde(default)]
    pub buildings: crate::buildings::Buildings,
    /// Where and what to write.
    #[serde(default)]
    pub output: Output,
}

/// The precedence of the default classes where they overlap.
pub const DEFAULT_PRIORITIES: [&str; 10] =
    ["water", "waterways", "railways", "roads", "paths", "sea", "buildings", "residential", "grass", "forest"];

/// Input files. Relative paths resolve against the config file's directory.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Inputs {
    /// One or several DEM files (GeoTIFF, SRTM `.hgt`, ESRI ASCII `.asc`; more formats with the `gdal`
    /// feature); several are mosaicked.
    pub dem: Vec<PathBuf>,
    /// OpenStreetMap files (`.osm.pbf` or `.osm` XML).
    #[serde(default)]
    pub osm: Vec<PathBuf>,
    /// A DEM sample further than this (m) above the highest or below the
    /// lowest of its neighbours (or twice their spread, if more) is an
    /// isolated spike or pit and is clamped to their median; 0 keeps every
    /// sample. Elevations outside −11000 to 9000 m are an error either way.
    #[serde(default = "d_dem_outlier")]
    #[schemars(range(min = 0.0))]
    pub dem_outlier_m: f64,
    /// The CRS of DEM files that name none (an ESRI ASCII grid without a
    /// `.prj`), e.g. `"EPSG:2154"`.
    #[serde(default)]
    pub dem_crs: Option<String>,
    /// The finest grid the terrain is made from, in mm at model scale: a
    /// DEM finer than that (a 1 m LiDAR tile at 1:10000, where 0.2 mm is
    /// 2 m) is averaged down to it before it is resampled, so it is not
    /// triangulated sample by sample; 0 keeps the DEM's own spacing.
    #[serde(default = "d_dem_resolution")]
    #[schemars(range(min = 0.0))]
    pub dem_resolution_mm: f64,
}

fn d_dem_outlier() -> f64 {
    150.0
}

fn d_dem_resolution() -> f64 {
    0.2
}

/// Triangulation parameters (paper section 4).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Triangulation {
    /// Largest allowed vertical distance between the surface and the DEM, in model mm.
    #[serde(default = "d_max_error")]
    pub max_error_mm: f64,
    /// Longest allowed triangle edge, in model mm (at least 0.5). Default: 4
    /// cells of the height grid, at least 2 mm.
    #[serde(default)]
    #[schemars(range(min = 0.5))]
    pub max_edge_mm: Option<f64>,
}

impl Default for Triangulation {
    fn default() -> Self {
        Triangulation { max_error_mm: d_max_error(), max_edge_mm: None }
    }
}

/// Where segmentation places its grids.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "lowercase")]
pub enum GridMode {
    /// A local grid per feature (paper section 5.1).
    #[default]
    Feature,
    /// One grid per layer.
    Layer,
}

impl GridMode {
    /// The other mode.
    pub fn other(self) -> GridMode {
        match self {
            GridMode::Feature => GridMode::Layer,
            GridMode::Layer => GridMode::Feature,
        }
    }
}

/// Segmentation search parameters (paper section 5.1.2).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Segmentation {
    /// Number of rotations searched in [0°, 90°): one every 90°/rotations
    /// (1 to 90; with the translations at most 50,000 configurations per
    /// grid). The default 18 is every 5°, 30° and 60° included.
    #[serde(default = "d_rotations")]
    #[schemars(range(min = 1, max = 90))]
    pub rotations: u32,
    /// Number of translations searched along each grid axis in [0, 1) (1 to 50).
    #[serde(default = "d_ten")]
    #[schemars(range(min = 1, max = 50))]
    pub translations: u32,
    /// `"feature"`: a local grid per feature (a connected part of a
    /// layer), as the paper; `"layer"`: one grid per layer.
    #[serde(default)]
    pub grid: GridMode,
    /// Also segment in the other grid mode and give its cost and pieces in
    /// report.json (`segment.layers[].other`); about doubles the search.
    #[serde(default)]
    pub compare: bool,
    /// Parts of a layer smaller than this (mm²) cannot be printed and are dropped with a warning.
    #[serde(default = "d_min_printable")]
    pub min_printable_area_mm2: f64,
    /// Islands of layer pieces with less volume than this (mm³) after the
    /// fit offset are crumbs: left out with their beds, and counted. (Islands
    /// smaller than a square of the class's `min_printed_width_mm` are too.)
    #[serde(default = "d_min_volume")]
    pub min_printable_volume_mm3: f64,
}

impl Default for Segmentation {
    fn default() -> Self {
        Segmentation {
            rotations: d_rotations(),
            translations: 10,
            grid: GridMode::Feature,
            compare: false,
            min_printable_area_mm2: d_min_printable(),
            min_printable_volume_mm3: d_min_volume(),
        }
    }
}

pub use crate::labels::Labels;
pub use crate::title::Title;

/// Thin shells on pillars (paper section 7.2): a tall base piece is printed
/// as its visible surface, a thin shell, carried by square pillars that
/// stand on the table and fit sockets under the shell. Pillars are printed
/// lying down. Base pieces taller than the printer become shells wherever
/// they can, even when `enabled` is false.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Pillars {
    /// Build every base piece that is tall enough as a shell on pillars.
    #[serde(default)]
    pub enabled: bool,
    /// Only pieces whose shell's underside is at least this high everywhere,
    /// in mm; pillars stand only where their sockets' bottoms are too.
    #[serde(default = "d_pillar_min_height")]
    pub min_height_mm: f64,
    /// The shell's thickness under its deepest bed in mm (elsewhere thicker by that indent).
    #[serde(default = "d_shell")]
    pub shell_mm: f64,
    /// The spacing of the pillars in mm; pieces with no room for three at it try half and a quarter of it.
    #[serde(default = "d_pillar_spacing")]
    pub spacing_mm: f64,
    /// The smallest side of a square pillar in mm; pillars are at least a twentieth of the piece's height wide.
    #[serde(default = "d_pillar_size")]
    pub size_mm: f64,
    /// How deep a pillar's head goes into its socket in mm.
    #[serde(default = "d_socket_depth")]
    pub socket_depth_mm: f64,
    /// The thickness of a socket's wall in mm.
    #[serde(default = "d_socket_wall")]
    pub wall_mm: f64,
}

fn d_pillar_min_height() -> f64 {
    20.0
}
fn d_shell() -> f64 {
    0.5
}
fn d_pillar_spacing() -> f64 {
    40.0
}
fn d_pillar_size() -> f64 {
    6.0
}
fn d_socket_depth() -> f64 {
    3.0
}
fn d_socket_wall() -> f64 {
    1.2
}

impl Default for Pillars {
    fn default() -> Self {
        Pillars {
            enabled: false,
            min_height_mm: d_pillar_min_height(),
            shell_mm: d_shell(),
            spacing_mm: d_pillar_spacing(),
            size_mm: d_pillar_size(),
            socket_depth_mm: d_socket_depth(),
            wall_mm: d_socket_wall(),
        }
    }
}

/// Packing pieces onto the bed, one material per print session.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Pack {
    /// Least distance between two pieces on the bed in mm.
    #[serde(default = "d_spacing")]
    pub spacing_mm: f64,
    /// Pieces are tried turned about z in steps of this many degrees.
    #[serde(default = "d_rotation_step")]
    pub rotation_step_deg: f64,
    /// Layer height of the print estimate in mm.
    #[serde(default = "d_layer_height")]
    pub layer_height_mm: f64,
    /// Infill fraction (0..1) of the print estimate.
    #[serde(default = "d_infill")]
    pub infill: f64,
    /// Longest print session in hours (by the estimate): packing starts a new
    /// plate rather than go over it. A piece that alone takes longer gets a
    /// session of its own, and the build says so.
    #[serde(default = "d_max_session_hours")]
    pub max_session_hours: f64,
    /// Filament to buy on top of the estimate, as a fraction (0.15: 15 %
    /// more), for purging, failed first layers and the estimate's error.
    #[serde(default = "d_filament_margin")]
    pub filament_margin: f64,
}

fn d_spacing() -> f64 {
    3.0
}
fn d_rotation_step() -> f64 {
    15.0
}
fn d_layer_height() -> f64 {
    0.2
}
fn d_infill() -> f64 {
    0.15
}
fn d_max_session_hours() -> f64 {
    12.0
}
fn d_filament_margin() -> f64 {
    0.15
}

impl Default for Pack {
    fn default() -> Self {
        Pack {
            spacing_mm: d_spacing(),
            rotation_step_deg: d_rotation_step(),
            layer_height_mm: d_layer_height(),
            infill: d_infill(),
            max_session_hours: d_max_session_hours(),
            filament_margin: d_filament_margin(),
        }
    }
}

/// Output location and formats.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Output {
    /// Output directory; relative to the config file. Default `out/<name>`.
    #[serde(default)]
    pub dir: Option<PathBuf>,
    /// File formats for pieces.
    #[serde(default = "d_formats")]
    pub formats: Vec<Format>,
}

impl Default for Output {
    fn default() -> Self {
        Output { dir: None, formats: d_formats() }
    }
}

/// A mesh file format.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "lowercase")]
pub enum Format {
    /// Binary STL, one file per piece.
    Stl,
    /// One 3MF with every piece as a named object.
    #[serde(rename = "3mf")]
    ThreeMf,
}

fn d_scale() -> f64 {
    10000.0
}
fn d_one() -> f64 {
    1.0
}
fn d_base() -> f64 {
    3.0
}
fn d_min_bed_wall() -> f64 {
    1.2
}
fn d_coast_band() -> f64 {
    100.0
}
fn d_offset() -> f64 {
    0.4
}
fn d_max_error() -> f64 {
    0.05
}
fn d_min_overlap() -> f64 {
    0.5
}
fn d_ten() -> u32 {
    10
}
fn d_rotations() -> u32 {
    18
}
fn d_min_printable() -> f64 {
    1.0
}
fn d_min_volume() -> f64 {
    0.5
}
fn d_formats() -> Vec<Format> {
    vec![Format::Stl, Format::ThreeMf]
}

/// A config that could not be read or is not valid.
#[derive(Debug, thiserror::Error)]
pub enum ConfigError {
    /// The file could not be read.
    #[error("{file}: cannot read the config: {source}")]
    Io {
        /// The config file.
        file: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
    /// JSON syntax or a field with a wrong type, value or name.
    #[error("{file}:{line}:{column}: {field}: {message}")]
    Parse {
        /// The config file.
        file: PathBuf,
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// The JSON path of the field (`.` for the document).
        field: String,
        /// What is wrong and what would be valid.
        message: String,
    },
    /// The JSON is well-formed but a value is out of range or inconsistent.
    #[error("{file}: {field}: {message}")]
    Invalid {
        /// The config file.
        file: PathBuf,
        /// The JSON path of the field.
        field: String,
        /// What is wrong and what would be valid.
        message: String,
    },
}

impl Config {
    /// Reads, parses, validates a config file and resolves its relative paths.
    pub fn load(path: &Path) -> Result<Config, ConfigError> {
        let text =
            std::fs::read_to_string(path).map_err(|source| ConfigError::Io { file: path.to_path_buf(), source })?;
        let mut cfg = Config::parse(&text, path)?;
        cfg.path = path.to_path_buf();
        let dir = path.parent().unwrap_or(Path::new("."));
        let resolve = |p: &mut PathBuf| {
            if p.is_relative() {
                *p = dir.join(&*p);
            }
        };
        cfg.inputs.dem.iter_mut().for_each(resolve);
        cfg.inputs.osm.iter_mut().for_each(resolve);
        if let Some(d) = cfg.output.dir.as_mut() {
            resolve(d);
        }
        if cfg.name.is_none() {
            let stem = path.file_stem().and_then(|s| s.to_str()).unwrap_or("model");
            cfg.name = Some(stem.to_string());
        }
        Ok(cfg)
    }

    /// Parses and validates config text; `path` is only used in messages.
    pub fn parse(text: &str, path: &Path) -> Result<Config, ConfigError> {
        let de = &mut serde_json::Deserializer::from_str(text);
        let mut cfg: Config = serde_path_to_error::deserialize(de).map_err(|e| {
            let field = match e.path().to_string() {
                p if p == "." => "(document)".to_string(),
                p => p,
            };
            let inner = e.into_inner();
            let message = inner.to_string();
            // serde_json appends " at line L column C"; keep the message short.
            let message = match message.rfind(" at line ") {
                Some(i) => message[..i].to_string(),
                None => message,
            };
            ConfigError::Parse { file: path.to_path_buf(), line: inner.line(), column: inner.column(), field, message }
        })?;
        if let Some(w) = cfg.model_width_mm {
            let bad = |message: String| ConfigError::Invalid {
                file: path.to_path_buf(),
                field: "model_width_mm".into(),
                message,
            };
            let given = serde_json::from_str::<serde_json::Value>(text).ok().is_some_and(|v| v.get("scale").is_some());
            if given {
                return Err(bad("give `scale` or `model_width_mm`, not both".into()));
            }
            if !(w.is_finite() && w >= 1.0) {
                return Err(bad(format!("must be a width of at least 1 mm, got {w}")));
            }
            cfg.scale = cfg.region.size_m()[0] * 1000.0 / w;
        }
        cfg.validate(path)?;
        if cfg.title.enabled {
            cfg.features.push(cfg.title.class());
        }
        Ok(cfg)
    }

    /// The precedence of classes where features overlap: `priorities`, or
    /// the default order (see the field).
    /// The title plate, when enabled, comes before all.
    pub fn effective_priorities(&self) -> Vec<String> {
        let title = self.title.enabled.then(|| crate::title::TITLE_CLASS.to_string());
        let rest: Vec<String> = if !self.priorities.is_empty() {
            self.priorities.clone()
        } else {
            DEFAULT_PRIORITIES
                .iter()
                .filter(|n| self.features.iter().any(|c| c.name == **n))
                .map(|n| n.to_string())
                .collect()
        };
        title.into_iter().chain(rest).collect()
    }

    /// The model's name (the config file's stem unless set).
    pub fn name(&self) -> &str {
        self.name.as_deref().unwrap_or("model")
    }

    /// Checks every field and their consistency; the first problem found is the error.
    fn validate(&self, path: &Path) -> Result<(), ConfigError> {
        self.check_fields().map_err(|(field, message)| ConfigError::Invalid {
            file: path.to_path_buf(),
            field,
            message,
        })
    }

    /// Runs the checks in a fixed order: a config with several problems
    /// always reports the same one.
    fn check_fields(&self) -> Result<(), FieldError> {
        if let Some(name) = &self.name {
            check_name(name).map_err(|m| bad("name", m))?;
        }
        self.region.check(self.crs.is_some()).map_err(|(field, m)| bad(field, m))?;
        self.check_ranges()?;
        self.check_bed()?;
        self.check_settings()?;
        self.check_work()?;
        self.title.check()?;
        let names: Vec<&str> = self.features.iter().map(|c| c.name.as_str()).collect();
        self.vegetation.check(&names)?;
        self.buildings.check(&names)?;
        if self.title.enabled && self.features.iter().any(|c| c.name == crate::title::TITLE_CLASS) {
            return Err(bad(
                "features",
                "a class is named `title`, the title plate's layer: rename it or set title.enabled to false".into(),
            ));
        }
        self.check_classes()
    }

    /// Checks the numbers that must be positive, or zero or positive.
    fn check_ranges(&self) -> Result<(), FieldError> {
        let positive = [
            ("scale", self.scale),
            ("vertical_exaggeration", self.vertical_exaggeration),
            ("printer.max_height_mm", self.printer.max_height_mm),
            ("printer.nozzle_mm", self.printer.nozzle_mm),
            ("triangulation.max_error_mm", self.triangulation.max_error_mm),
            ("labels.depth_mm", self.labels.depth_mm),
            ("labels.stroke_mm", self.labels.stroke_mm),
            ("labels.min_stroke_mm", self.labels.min_stroke_mm),
            ("labels.min_height_mm", self.labels.min_height_mm),
            ("labels.max_height_mm", self.labels.max_height_mm),
            ("pack.rotation_step_deg", self.pack.rotation_step_deg),
            ("pack.layer_height_mm", self.pack.layer_height_mm),
            ("pack.max_session_hours", self.pack.max_session_hours),
            ("pillars.shell_mm", self.pillars.shell_mm),
            ("pillars.spacing_mm", self.pillars.spacing_mm),
            ("pillars.size_mm", self.pillars.size_mm),
            ("pillars.socket_depth_mm", self.pillars.socket_depth_mm),
            ("pillars.wall_mm", self.pillars.wall_mm),
        ];
        for (field, v) in positive {
            if !(v.is_finite() && v > 0.0) {
                return Err(bad(field, format!("must be a positive number, got {v}")));
            }
        }
        if let Some(e) = self.triangulation.max_edge_mm {
            if !(e.is_finite() && e >= 0.5) {
                return Err(bad(
                    "triangulation.max_edge_mm",
                    format!("must be at least 0.5 mm (finer gives millions of triangles to no visible gain), got {e}"),
                ));
            }
        }
        let non_negative = [
            ("inputs.dem_outlier_m", self.inputs.dem_outlier_m),
            ("inputs.dem_resolution_mm", self.inputs.dem_resolution_mm),
            ("base_thickness_mm", self.base_thickness_mm),
            ("fit_offset_mm", self.fit_offset_mm),
            ("min_bed_wall_mm", self.min_bed_wall_mm),
            ("coast_band_m", self.coast_band_m),
            ("printer.elephant_foot_mm", self.printer.elephant_foot_mm),
            ("min_overlap_mm2", self.min_overlap_mm2),
            ("printer.margin_mm", self.printer.margin_mm),
            ("segmentation.min_printable_area_mm2", self.segmentation.min_printable_area_mm2),
            ("segmentation.min_printable_volume_mm3", self.segmentation.min_printable_volume_mm3),
            ("labels.margin_mm", self.labels.margin_mm),
            ("labels.min_margin_mm", self.labels.min_margin_mm),
            ("pack.spacing_mm", self.pack.spacing_mm),
            ("pack.filament_margin", self.pack.filament_margin),
            ("pillars.min_height_mm", self.pillars.min_height_mm),
        ];
        for (field, v) in non_negative {
            if !(v.is_finite() && v >= 0.0) {
                return Err(bad(field, format!("must be zero or positive, got {v}")));
            }
        }
        Ok(())
    }

    /// Checks that the bed leaves room inside its margin.
    fn check_bed(&self) -> Result<(), FieldError> {
        match self.printer.bed {
            Bed::Rectangle([w, d]) if !(w > 2.0 * self.printer.margin_mm && d > 2.0 * self.printer.margin_mm) => {
                Err(bad(
                    "printer.bed.rectangle",
                    format!("[{w}, {d}] mm leaves no room inside a {} mm margin", self.printer.margin_mm),
                ))
            }
            Bed::Circle(dia) if dia <= 2.0 * self.printer.margin_mm => Err(bad(
                "printer.bed.circle",
                format!("{dia} mm leaves no room inside a {} mm margin", self.printer.margin_mm),
            )),
            _ => Ok(()),
        }
    }

    /// Checks the settings whose valid range depends on another setting or
    /// on what a printer can do.
    fn check_settings(&self) -> Result<(), FieldError> {
        if self.fit_offset_mm > 2.0 {
            return Err(bad(
                "fit_offset_mm",
                format!(
                    "{} mm is more play than any printer needs: it is the total clearance between two pieces that \
                     meet, each giving up half (0.2–0.6 mm is usual; print the fit-test coupon to find yours)",
                    self.fit_offset_mm
                ),
            ));
        }
        if self.printer.elephant_foot_mm > self.printer.nozzle_mm {
            return Err(bad(
                "printer.elephant_foot_mm",
                format!(
                    "{} mm is more than the nozzle ({} mm): the first layer would lose its outline (0.1–0.2 mm is usual)",
                    self.printer.elephant_foot_mm, self.printer.nozzle_mm
                ),
            ));
        }
        if !(0.0..=1.0).contains(&self.pack.infill) {
            return Err(bad("pack.infill", format!("must be between 0 and 1, got {}", self.pack.infill)));
        }
        if self.pillars.shell_mm < self.printer.nozzle_mm {
            return Err(bad(
                "pillars.shell_mm",
                format!(
                    "{} mm is thinner than the nozzle ({} mm), the thinnest anything prints",
                    self.pillars.shell_mm, self.printer.nozzle_mm
                ),
            ));
        }
        if self.labels.min_height_mm > self.labels.max_height_mm {
            return Err(bad("labels.min_height_mm", "must not exceed labels.max_height_mm".into()));
        }
        if self.segmentation.rotations == 0 || self.segmentation.translations == 0 {
            return Err(bad("segmentation", "rotations and translations must be at least 1".into()));
        }
        Ok(())
    }

    /// Checks that the segmentation search stays within [`crate::limits`].
    fn check_work(&self) -> Result<(), FieldError> {
        let cell_mm = match self.printer.bed {
            Bed::Rectangle([w, d]) => w.min(d),
            Bed::Circle(dia) => dia / std::f64::consts::SQRT_2,
        } - 2.0 * self.printer.margin_mm;
        let work = crate::limits::Work {
            rotations: self.segmentation.rotations,
            translations: self.segmentation.translations,
            size_m: self.region.size_m(),
            scale: self.scale,
            cell_mm,
        };
        crate::limits::check(&work).map_err(|(field, m)| bad(field, m))
    }

    /// Checks the inputs, the feature classes and the priorities naming them.
    fn check_classes(&self) -> Result<(), FieldError> {
        if self.inputs.dem.is_empty() {
            return Err(bad("inputs.dem", "name at least one DEM file (GeoTIFF)".into()));
        }
        let mut names = std::collections::BTreeSet::new();
        for (i, c) in self.features.iter().enumerate() {
            c.validate().map_err(|m| bad(&format!("features[{i}]"), m))?;
            if !names.insert(c.name.as_str()) {
                return Err(bad(&format!("features[{i}].name"), format!("class `{}` is defined twice", c.name)));
            }
        }
        for (i, p) in self.priorities.iter().enumerate() {
            if !names.contains(p.as_str()) {
                let known: Vec<_> = names.iter().copied().collect();
                return Err(bad(
                    &format!("priorities[{i}]"),
                    format!("unknown class `{p}`; the classes are: {}", known.join(", ")),
                ));
            }
        }
        Ok(())
    }
}

/// A config field (its JSON path) and what is wrong with it.
type FieldError = (String, String);

/// The error for `field`.
fn bad(field: &str, message: String) -> FieldError {
    (field.to_string(), message)
}
