//! An optional second opinion: PrusaSlicer slices a session's 3MF and its
//! G-code comments give the estimated time and filament. Nothing else in the
//! crate needs PrusaSlicer.

use std::path::Path;
use std::process::Command;

use landscaper_model::config::Bed;

use crate::{PackError, PackParams};

/// PrusaSlicer's estimate of one plate.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SlicerEstimate {
    /// `; estimated printing time (normal mode)`, in minutes.
    pub print_minutes: f64,
    /// `; filament used [g]`.
    pub filament_g: Option<f64>,
    /// `; filament used [mm]`, in metres.
    pub filament_m: Option<f64>,
    /// `; filament used [cm3]`, in mm³.
    pub filament_mm3: Option<f64>,
}

/// Minutes of a PrusaSlicer duration such as `1d 2h 3m 4s` or `12m 5s`.
fn parse_duration(s: &str) -> Option<f64> {
    let mut minutes = 0.0;
    let mut any = false;
    for part in s.split_whitespace() {
        let (num, unit) = part.split_at(part.find(|c: char| c.is_ascii_alphabetic())?);
        let v: f64 = num.parse().ok()?;
        minutes += v * match unit {
            "d" => 1440.0,
            "h" => 60.0,
            "m" => 1.0,
            "s" => 1.0 / 60.0,
            _ => return None,
        };
        any = true;
    }
    any.then_some(minutes)
}

/// The estimate in a G-code's comments, if it has the printing time.
fn parse_gcode(gcode: &str) -> Option<SlicerEstimate> {
    let mut e = SlicerEstimate::default();
    let mut time = None;
    for line in gcode.lines().filter(|l| l.starts_with(';')) {
        let Some((key, value)) = line[1..].split_once('=') else { continue };
        let (key, value) = (key.trim(), value.trim());
        // Several extruders give comma-separated lists: add them up.
        let sum = || value.split(',').map(|v| v.trim().parse::<f64>().ok()).sum::<Option<f64>>();
        match key {
            "estimated printing time (normal mode)" => time = parse_duration(value),
            "filament used [g]" => e.filament_g = sum(),
            "filament used [mm]" => e.filament_m = sum().map(|v| v / 1000.0),
            "filament used [cm3]" => e.filament_mm3 = sum().map(|v| v * 1000.0),
            _ => {}
        }
    }
    e.print_minutes = time?;
    Some(e)
}

/// The `--bed-shape` of the bed (a circle as a 64-gon).
pub(crate) fn bed_shape(bed: &Bed) -> String {
    match bed {
        Bed::Rectangle([w, d]) => format!("0x0,{w}x0,{w}x{d},0x{d}"),
        Bed::Circle(dia) => (0..64)
            .map(|k| {
                let a = k as f64 / 64.0 * std::f64::consts::TAU;
                format!("{:.3}x{:.3}", dia / 2.0 * (1.0 + a.cos()), dia / 2.0 * (1.0 + a.sin()))
            })
            .collect::<Vec<_>>()
            .join(","),
    }
}

/// Slices `threemf` with `prusa-slicer --export-gcode` (the printer and print
/// settings from `params`, support and raft as the file's settings say, no
/// skirt, `--dont-arrange` so the objects stay where the file puts them)
/// into `gcode`, and reads the estimate back. `QT_QPA_PLATFORM=offscreen` is
/// set so no display is needed.
pub fn slice(threemf: &Path, gcode: &Path, params: &PackParams) -> Result<SlicerEstimate, PackError> {
    let out = Command::new("prusa-slicer")
        .env("QT_QPA_PLATFORM", "offscreen")
        .arg("--export-gcode")
        .arg("--dont-arrange")
        .args(["--bed-shape", &bed_shape(&params.bed)])
        .args(["--max-print-height", &params.max_height_mm.to_string()])
        .args(["--layer-height", &params.layer_height_mm.to_string()])
        .args(["--first-layer-height", &params.layer_height_mm.to_string()])
        .args(["--fill-density", &format!("{}%", (params.infill * 100.0).round())])
        .args(["--perimeters", &params.perimeters.to_string()])
        .args(["--top-solid-layers", &params.top_layers.to_string()])
        .args(["--bottom-solid-layers", &params.bottom_layers.to_string()])
        .args(["--filament-diameter", &params.filament_diameter_mm.to_string()])
        .args(["--filament-density", &params.density_g_cm3.to_string()])
        // The margin is the user's: no skirt around it (it could leave the bed).
        .args(["--skirts", "0"])
        .arg("--output")
        .arg(gcode)
        .arg(threemf)
        .output()
        .map_err(|e| PackError::Slicer(format!("cannot run prusa-slicer: {e}; is it installed and on PATH?")))?;
    if !out.status.success() {
        let err = String::from_utf8_lossy(&out.stderr);
        let tail: Vec<&str> = err.lines().rev().take(5).collect();
        return Err(PackError::Slicer(format!(
            "prusa-slicer failed ({}): {}",
            out.status,
            tail.into_iter().rev().collect::<Vec<_>>().join(" / ")
        )));
    }
    let text = std::fs::read_to_string(gcode)
        .map_err(|e| PackError::Slicer(format!("cannot read the G-code {}: {e}", gcode.display())))?;
    parse_gcode(&text).ok_or_else(|| PackError::Slicer("the G-code has no estimated printing time".into()))
}

/// One session's estimate against PrusaSlicer's.
#[derive(Clone, Debug, PartialEq)]
pub struct Comparison {
    /// The session file's stem (e.g. `04-forest`).
    pub session: String,
    /// Our filament (g) and print time (minutes).
    pub ours: (f64, f64),
    /// PrusaSlicer's: filament (g, from its volume and `params`' density:
    /// a 3MF carries no density) and print time (minutes).
    pub slicer: (f64, f64),
}

impl Comparison {
    /// Relative errors (ours / slicer − 1) of filament and time.
    pub fn errors(&self) -> (f64, f64) {
        (self.ours.0 / self.slicer.0 - 1.0, self.ours.1 / self.slicer.1 - 1.0)
    }
}

impl std::fmt::Display for Comparison {
    /// One table row: both estimates and the errors in per cent.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let (g, t) = self.errors();
        write!(
            f,
            "{:>16}: ours {:8.1} g {:8.1} min, PrusaSlicer {:8.1} g {:8.1} min ({:+4.0} %, {:+4.0} %)",
            self.session,
            self.ours.0,
            self.ours.1,
            self.slicer.0,
            self.slicer.1,
            g * 100.0,
            t * 100.0
        )
    }
}

/// Slices every session file (a 3MF, with our filament in g and print
/// minutes for it) in parallel, G-code into `scratch`, and compares.
pub fn compare(
    sessions: &[(std::path::PathBuf, f64, f64)],
    scratch: &Path,
    params: &PackParams,
) -> Result<Vec<Comparison>, PackError> {
    use rayon::prelude::*;
    sessions
        .par_iter()
        .map(|(mf, grams, minutes)| {
            let stem = mf.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
            let e = slice(mf, &scratch.join(format!("{stem}.gcode")), params)?;
            let mm3 = e.filament_mm3.ok_or_else(|| PackError::Slicer("the G-code has no filament volume".into()))?;
            Ok(Comparison {
                session: stem,
                ours: (*grams, *minutes),
                slicer: (mm3 / 1000.0 * params.density_g_cm3, e.print_minutes),
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_comments() {
        assert_eq!(parse_duration("1h 2m 3s"), Some(62.05));
        assert_eq!(parse_duration("1d 0h 0m 30s"), Some(1440.5));
        assert_eq!(parse_duration("soon"), None);
        let g = "G1 X1\n; filament used [mm] = 1234.5\n; filament used [cm3] = 2.97\n; filament used [g] = 3.68\n\
                 ; estimated printing time (normal mode) = 1h 2m 3s\n";
        let e = parse_gcode(g).unwrap();
        assert_eq!(e.print_minutes, 62.05);
        assert_eq!(e.filament_g, Some(3.68));
        assert_eq!(e.filament_m, Some(1.2345));
        assert!((e.filament_mm3.unwrap() - 2970.0).abs() < 1e-9);
    }
}
