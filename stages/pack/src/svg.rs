//! The pictures: every session's plate ([`sessions_svg`]) and the assembly
//! guide ([`assembly_svg`]). Deterministic text; coordinates in mm, y up in
//! the model and on the bed, so flipped for SVG.

use std::collections::BTreeSet;
use std::fmt::Write as _;

use geo_types::MultiPolygon;
use landscaper_design::Designed;
use landscaper_model::config::Bed;

use crate::index::{Index, Lines, Word};
use crate::label::label_point;
use crate::types::Session;
use crate::{PackParams, Packed};
use landscaper_geom::{points_bbox, Pt};

/// Escapes text for XML.
fn escape(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

/// `#rrggbb`.
fn hex(c: [u8; 3]) -> String {
    format!("#{:02x}{:02x}{:02x}", c[0], c[1], c[2])
}

/// A darker shade for outlines (so white and pale materials show).
fn dark(c: [u8; 3]) -> [u8; 3] {
    c.map(|v| (v as f64 * 0.55) as u8)
}

/// A number for SVG: two decimals, no trailing zeros, no `-0`.
fn n(v: f64) -> String {
    let s = format!("{:.2}", v);
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" {
        "0".into()
    } else {
        s.into()
    }
}

/// A path `d` of a multipolygon mapped by `f` (even-odd fill keeps holes open).
fn path_d(mp: &MultiPolygon<f64>, f: &dyn Fn(f64, f64) -> Pt) -> String {
    let mut d = String::new();
    for p in &mp.0 {
        for ring in std::iter::once(p.exterior()).chain(p.interiors()) {
            let pts = &ring.0;
            let m = pts.len().saturating_sub(1).max(1).min(pts.len());
            for (i, c) in pts[..m].iter().enumerate() {
                let q = f(c.x, c.y);
                let _ = write!(d, "{}{} {}", if i == 0 { "M" } else { "L" }, n(q[0]), n(q[1]));
            }
            d.push('Z');
        }
    }
    d
}

/// A faint grey line from `a` to `b`, `width` wide.
fn faint_line(o: &mut String, a: Pt, b: Pt, width: f64) {
    let _ = writeln!(
        o,
        r##"<line x1="{}" y1="{}" x2="{}" y2="{}" stroke="#c8c8c8" stroke-width="{}"/>"##,
        n(a[0]),
        n(a[1]),
        n(b[0]),
        n(b[1]),
        n(width)
    );
}

/// A label's font size so that `text` fits in a circle of radius `r`
/// (average glyph width 0.6 em), clamped to `[lo, hi]`.
fn font_size(text: &str, r: f64, lo: f64, hi: f64) -> f64 {
    let len = text.chars().count().max(1) as f64;
    (r / ((0.3 * len).powi(2) + 0.25).sqrt()).clamp(lo, hi)
}

/// A `<text>` element centred at `p`.
fn text(out: &mut String, p: Pt, size: f64, fill: &str, s: &str) {
    let _ = writeln!(
        out,
        r#"<text x="{}" y="{}" font-size="{}" text-anchor="middle" dominant-baseline="central" fill="{fill}">{}</text>"#,
        n(p[0]),
        n(p[1]),
        n(size),
        escape(s)
    );
}

/// A `<text>` element starting at `p` (left aligned, baseline at `p`).
fn text_left(out: &mut String, p: Pt, size: f64, fill: &str, s: &str) {
    let _ = writeln!(
        out,
        r#"<text x="{}" y="{}" font-size="{}" fill="{fill}">{}</text>"#,
        n(p[0]),
        n(p[1]),
        n(size),
        escape(s)
    );
}

const HEAD: &str = r#"font-family="DejaVu Sans, Arial, Helvetica, sans-serif""#;

/// Every session's plate in a grid (at most four a row): the bed, its
/// margin (dashed), the pieces in the session's colour with their codes,
/// and a title with the session's figures.
pub fn sessions_svg(packed: &Packed, params: &PackParams) -> String {
    let (bw, bd) = params.bed_size();
    let (gap, title) = (10.0, 14.0);
    let cols = packed.sessions.len().clamp(1, 4);
    let rows = packed.sessions.len().div_ceil(cols).max(1);
    let (cw, ch) = (bw + gap, bd + gap + title);
    let plan = print_plan(packed, params);
    let top = PLAN_LINE * plan.len() as f64;
    let (w, h) = (cols as f64 * cw + gap, rows as f64 * ch + gap + top);
    let mut o = String::new();
    let _ = writeln!(
        o,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{}mm" height="{}mm" viewBox="0 0 {} {}" {HEAD}>"#,
        n(w),
        n(h),
        n(w),
        n(h)
    );
    let _ = writeln!(o, r#"<rect width="{}" height="{}" fill="white"/>"#, n(w), n(h));
    for (k, line) in plan.iter().enumerate() {
        text_left(&mut o, [gap, gap + PLAN_LINE * (k as f64 + 0.7)], 6.0, "black", line);
    }
    for (k, s) in packed.sessions.iter().enumerate() {
        let (ox, oy) = (gap + (k % cols) as f64 * cw, gap + (k / cols) as f64 * ch + title + top);
        plate_panel(&mut o, s, params, [ox, oy]);
    }
    o.push_str("</svg>\n");
    o
}

/// Line height of the print plan above the plates (mm).
const PLAN_LINE: f64 = 9.0;

/// The print plan: per material in the order to print, its sessions, the
/// filament it takes and the filament to buy, then the pieces that alone
/// take longer than a session may.
fn print_plan(packed: &Packed, params: &PackParams) -> Vec<String> {
    let mut lines = vec![format!(
        "Print in this order ({} sessions, {:.1} h, at most {:.1} h a session):",
        packed.summary.sessions,
        packed.summary.print_minutes / 60.0,
        params.max_session_minutes / 60.0
    )];
    for m in &packed.summary.per_material {
        let last = m.first_session + m.sessions.saturating_sub(1);
        let which =
            if m.sessions == 1 { format!("session {last}") } else { format!("sessions {}–{last}", m.first_session) };
        lines.push(format!(
            "{}: {which} · {} · {:.2} kg, buy {:.1} kg · {:.1} h",
            m.material,
            pieces(m.pieces),
            m.filament_g / 1000.0,
            m.buy_kg,
            m.print_minutes / 60.0
        ));
    }
    if !packed.summary.long_pieces.is_empty() {
        lines.push(format!("Longer than a session alone: {}", packed.summary.long_pieces.join(" ")));
    }
    lines
}

/// "1 piece", "2 pieces".
fn pieces(n: usize) -> String {
    if n == 1 {
        "1 piece".into()
    } else {
        format!("{n} pieces")
    }
}

/// One session's plate with its top left corner at `at`: the title, the
/// bed, the pieces and their codes.
fn plate_panel(o: &mut String, s: &Session, params: &PackParams, at: Pt) {
    let (bw, bd) = params.bed_size();
    let [ox, oy] = at;
    let f = move |x: f64, y: f64| [ox + x, oy + bd - y];
    let _ = writeln!(o, r#"<g id="session-{}">"#, s.index);
    text_left(
        o,
        [ox, oy - 4.0],
        5.0,
        "black",
        &format!(
            "{} · {} · {:.0} % · {:.0} g · {:.1} h{}",
            s.file_stem,
            pieces(s.placements.len()),
            100.0 * s.bed_fill,
            s.filament_g,
            s.print_minutes / 60.0,
            if s.print_minutes > params.max_session_minutes + 1e-9 { " · over the cap: one long piece" } else { "" }
        ),
    );
    bed_outline(o, params, at, [bw, bd], &f);
    for p in &s.placements {
        let _ = writeln!(
            o,
            r#"<path d="{}" fill="{}" fill-opacity="0.7" fill-rule="evenodd" stroke="{}" stroke-width="0.4"/>"#,
            path_d(&p.footprint, &f),
            hex(s.color),
            hex(dark(s.color))
        );
    }
    for p in &s.placements {
        let (c, r) = label_point(&p.footprint);
        text(o, f(c[0], c[1]), font_size(&p.code, r, 1.5, 8.0), "black", &p.code);
    }
    o.push_str("</g>\n");
}

/// The bed of size `[bw, bd]` with its corner at `at` (`f` maps bed
/// coordinates into the picture), and its margin dashed.
fn bed_outline(o: &mut String, params: &PackParams, at: Pt, [bw, bd]: Pt, f: &dyn Fn(f64, f64) -> Pt) {
    let [ox, oy] = at;
    let m = params.margin_mm;
    match params.bed {
        Bed::Rectangle(_) => {
            let _ = writeln!(
                o,
                r##"<rect x="{}" y="{}" width="{}" height="{}" fill="#f4f4f4" stroke="#333" stroke-width="0.6"/>"##,
                n(ox),
                n(oy),
                n(bw),
                n(bd)
            );
            let _ = writeln!(
                o,
                r##"<rect x="{}" y="{}" width="{}" height="{}" fill="none" stroke="#999" stroke-width="0.3" stroke-dasharray="2 2"/>"##,
                n(ox + m),
                n(oy + m),
                n(bw - 2.0 * m),
                n(bd - 2.0 * m)
            );
        }
        Bed::Circle(dia) => {
            let c = f(dia / 2.0, dia / 2.0);
            let _ = writeln!(
                o,
                r##"<circle cx="{}" cy="{}" r="{}" fill="#f4f4f4" stroke="#333" stroke-width="0.6"/>"##,
                n(c[0]),
                n(c[1]),
                n(dia / 2.0)
            );
            let _ = writeln!(
                o,
                r##"<circle cx="{}" cy="{}" r="{}" fill="none" stroke="#999" stroke-width="0.3" stroke-dasharray="2 2"/>"##,
                n(c[0]),
                n(c[1]),
                n(dia / 2.0 - m)
            );
        }
    }
}

/// The layers of `designed` in the order to place them: the pillars (if
/// any base piece is a shell), the base, then the others in order of first
/// appearance.
fn layer_order(designed: &Designed) -> Vec<String> {
    let mut order: Vec<String> = Vec::new();
    for p in &designed.pieces {
        if !order.contains(&p.layer) {
            order.push(p.layer.clone());
        }
    }
    for first in ["base", landscaper_design::PILLAR_LAYER] {
        if let Some(i) = order.iter().position(|l| l == first) {
            let b = order.remove(i);
            order.insert(0, b);
        }
    }
    order
}

/// The assembly guide: the model from above, one panel per step (the base
/// first, then the layers in the design output's order). A step's pieces are
/// outlined in their material's colour with their code at their pole of
/// inaccessibility, or where it would be too small to read, a dot there and
/// the code in the list below the legend by its square of the panels' index
/// (lettered columns, numbered rows); what earlier steps placed is shown
/// grey. Pieces not in any session are dashed. A legend lists the steps:
/// colour, layer, material, pieces. Every piece's code is one `<text>`
/// element. The `credits` (the data's attribution) close the picture.
pub fn assembly_svg(designed: &Designed, packed: &Packed, credits: &[String]) -> String {
    let layers = layer_order(designed);
    let printed: BTreeSet<&str> =
        packed.sessions.iter().flat_map(|s| s.placements.iter().map(|p| p.code.as_str())).collect();
    let g0 = Guide::new(designed, layers.len(), 0, credits.len());
    let (small, list) = small_codes(designed, &layers, &g0);
    let g = Guide::new(designed, layers.len(), list.len(), credits.len());
    let mut o = String::new();
    let _ = writeln!(
        o,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{}" height="{}" viewBox="0 0 {} {}" {HEAD}>"#,
        n(1200.0 * g.w / g.w.max(g.h)),
        n(1200.0 * g.h / g.w.max(g.h)),
        n(g.w),
        n(g.h)
    );
    let _ = writeln!(o, r#"<rect width="{}" height="{}" fill="white"/>"#, n(g.w), n(g.h));
    // A panel's frame: the model's box corner at (0, 0), y down.
    let all = g.all;
    let f = move |x: f64, y: f64| [x - all[0][0], all[1][1] - y];
    placed_defs(&mut o, designed, &layers, &g, &f);
    let guide = Steps { designed, printed: &printed, g: &g, f: &f, small: &small };
    for (k, layer) in layers.iter().enumerate() {
        guide.step(&mut o, k, layer);
    }
    guide.legend(&mut o, &layers);
    guide.list(&mut o, &layers, &list);
    let _ = writeln!(o, r#"<g id="credits">"#);
    for (k, line) in credits.iter().enumerate() {
        let y = g.h - g.gap / 2.0 - (credits.len() - 1 - k) as f64 * LIST_LINE * g.unit;
        text_left(&mut o, [g.gap, y], LIST_FONT * g.unit, "#404040", line);
    }
    o.push_str("</g>\n</svg>\n");
    o
}

/// The assembly guide's layout (model mm).
struct Guide {
    /// The bounding box of all footprints.
    all: [Pt; 2],
    /// The model's width and depth.
    mw: f64,
    /// 1 % of the model's size, for strokes and text.
    unit: f64,
    /// The space between panels and a panel's title height.
    gap: f64,
    /// See `gap`.
    title: f64,
    /// Panels a row, and rows.
    cols: usize,
    /// See `cols`.
    rows: usize,
    /// A panel's width and height with its gap and title.
    cw: f64,
    /// See `cw`.
    ch: f64,
    /// The picture's width and height.
    w: f64,
    /// See `w`.
    h: f64,
    /// The stroke width and the title font size.
    sw: f64,
    /// See `sw`.
    fs_title: f64,
}

impl Guide {
    /// The layout of `designed`'s guide in `steps` panels (at most three a
    /// row) above the legend, the list of `list_lines` and `credits` lines.
    fn new(designed: &Designed, steps: usize, list_lines: usize, credits: usize) -> Guide {
        let all = points_bbox(designed.pieces.iter().flat_map(|p| {
            p.footprint.0.iter().flat_map(|q| q.exterior().0.iter().map(|c| [c.x, c.y])).collect::<Vec<_>>()
        }))
        .unwrap_or([[0.0, 0.0], [100.0, 100.0]]);
        let (mw, mh) = ((all[1][0] - all[0][0]).max(1.0), (all[1][1] - all[0][1]).max(1.0));
        let unit = mw.max(mh) / 100.0;
        let (gap, title) = (6.0 * unit, 7.0 * unit);
        let cols = steps.clamp(1, 3);
        let rows = steps.div_ceil(cols).max(1);
        let (cw, ch) = (mw + gap, mh + gap + title);
        let list_h = if list_lines == 0 { 0.0 } else { (list_lines as f64 + 2.0) * LIST_LINE * unit };
        let legend_h = (steps as f64 + 1.5) * 6.0 * unit + gap + list_h + credits as f64 * LIST_LINE * unit;
        let (w, h) = (cols as f64 * cw + gap, rows as f64 * ch + gap + legend_h);
        let (sw, fs_title) = (0.25 * unit, 4.0 * unit);
        Guide { all, mw, unit, gap, title, cols, rows, cw, ch, w, h, sw, fs_title }
    }
}

/// The smallest font size (in guide units, 1 % of the model) a code is
/// drawn at in its piece; smaller ones go to the list.
const LEGIBLE: f64 = 2.0;
/// The list's font size and line height (guide units).
const LIST_FONT: f64 = 3.0;
/// See `LIST_FONT`.
const LIST_LINE: f64 = 4.5;

/// The codes too small to read in their pieces, and the list's lines.
fn small_codes<'a>(designed: &'a Designed, layers: &[String], g: &Guide) -> (BTreeSet<&'a str>, Lines) {
    let index = Index::new(g.all);
    let mut small = BTreeSet::new();
    let mut steps = Vec::new();
    for (k, layer) in layers.iter().enumerate() {
        let mut entries = Vec::new();
        for p in designed.pieces.iter().filter(|p| &p.layer == layer) {
            let (c, r) = label_point(&p.footprint);
            if font_size(&p.code, r, 0.0, 4.0 * g.unit) < LEGIBLE * g.unit {
                small.insert(p.code.as_str());
                entries.push((index.square(c), p.code.clone()));
            }
        }
        steps.push((format!("Step {}, {layer}:", k + 1), entries));
    }
    let width = g.w - 2.0 * g.gap;
    (small, crate::index::lines(&steps, width, LIST_FONT * g.unit * 0.7))
}

/// Every layer but the last once in grey, for the later panels to show as placed.
fn placed_defs(o: &mut String, designed: &Designed, layers: &[String], g: &Guide, f: &dyn Fn(f64, f64) -> Pt) {
    o.push_str("<defs>\n");
    for (k, layer) in layers.iter().enumerate().take(layers.len().saturating_sub(1)) {
        let _ =
            writeln!(o, r##"<g id="placed-{}" fill="#e6e6e6" stroke="#bbbbbb" stroke-width="{}">"##, k + 1, n(g.sw));
        for p in designed.pieces.iter().filter(|p| &p.layer == layer) {
            let _ = writeln!(o, r#"<path d="{}" fill-rule="evenodd"/>"#, path_d(&p.footprint, f));
        }
        o.push_str("</g>\n");
    }
    o.push_str("</defs>\n");
}

/// What drawing the guide's steps needs.
struct Steps<'a> {
    designed: &'a Designed,
    /// The codes of the pieces in some session.
    printed: &'a BTreeSet<&'a str>,
    g: &'a Guide,
    /// Model mm to a panel's frame.
    f: &'a dyn Fn(f64, f64) -> Pt,
    /// The codes too small to draw in their pieces (in the list).
    small: &'a BTreeSet<&'a str>,
}

impl Steps<'_> {
    /// The panel of step `k + 1`, placing `layer`: its title, the steps
    /// before in grey, the layer's pieces and their codes.
    fn step(&self, o: &mut String, k: usize, layer: &str) {
        let (g, f) = (self.g, self.f);
        let unit = g.unit;
        let (ox, oy) = (g.gap + (k % g.cols) as f64 * g.cw, g.gap + (k / g.cols) as f64 * g.ch + g.title);
        let mine: Vec<_> = self.designed.pieces.iter().filter(|p| p.layer == layer).collect();
        let _ = writeln!(o, r#"<g id="step-{}" transform="translate({} {})">"#, k + 1, n(ox), n(oy));
        let material = mine.first().map(|p| p.material.as_str()).unwrap_or("");
        let head = if material == layer {
            format!("Step {}: {layer}", k + 1)
        } else {
            format!("Step {}: {layer} ({material})", k + 1)
        };
        let fit = (g.mw / (0.62 * head.chars().count() as f64)).min(g.fs_title);
        text_left(o, [0.0, -1.5 * unit], fit, "black", &head);
        for j in 0..k {
            let _ = writeln!(o, r##"<use href="#placed-{}"/>"##, j + 1);
        }
        if layer == landscaper_design::PILLAR_LAYER {
            self.shell_outlines(o);
        }
        for p in &mine {
            let dash = if self.printed.contains(p.code.as_str()) {
                String::new()
            } else {
                format!(r#" stroke-dasharray="{} {}""#, n(unit), n(unit))
            };
            let _ = writeln!(
                o,
                r#"<path d="{}" fill="{}" fill-opacity="0.55" fill-rule="evenodd" stroke="{}" stroke-width="{}"{dash}/>"#,
                path_d(&p.footprint, f),
                hex(p.color),
                hex(dark(p.color)),
                n(g.sw * 2.0)
            );
        }
        // The index under the codes, which its lines would cut; the dots
        // before the codes, so that no dot lies on a code's halo.
        self.index(o);
        for p in mine.iter().filter(|p| self.small.contains(p.code.as_str())) {
            let q = label_point(&p.footprint).0;
            let q = f(q[0], q[1]);
            let _ = writeln!(o, r#"<circle cx="{}" cy="{}" r="{}" fill="black"/>"#, n(q[0]), n(q[1]), n(0.4 * unit));
        }
        for p in mine.iter().filter(|p| !self.small.contains(p.code.as_str())) {
            let (c, r) = label_point(&p.footprint);
            text(o, f(c[0], c[1]), font_size(&p.code, r, LEGIBLE * unit, 4.0 * unit), "black", &p.code);
        }
        o.push_str("</g>\n");
    }

    /// The panel's index: faint square lines, columns lettered below the
    /// panel, rows numbered left of it.
    fn index(&self, o: &mut String) {
        let (g, f) = (self.g, self.f);
        let ix = Index::new(g.all);
        let (x0, y1) = (g.all[0][0], g.all[1][1]);
        let [w, h] = [g.all[1][0] - x0, y1 - g.all[0][1]];
        let fs = 2.2 * g.unit;
        for i in 0..ix.cols {
            let x = x0 + i as f64 * ix.side;
            if i > 0 {
                faint_line(o, f(x, y1), f(x, y1 - h), g.sw / 2.0);
            }
            let c = f((x + ix.side / 2.0).min(x0 + w), y1 - h);
            text(o, [c[0], c[1] + 2.0 * g.unit], fs, "#707070", &Index::column(i).to_string());
        }
        for j in 0..ix.rows {
            let y = y1 - j as f64 * ix.side;
            if j > 0 {
                faint_line(o, f(x0, y), f(x0 + w, y), g.sw / 2.0);
            }
            let c = f(x0, (y - ix.side / 2.0).max(y1 - h));
            text(o, [c[0] - 2.0 * g.unit, c[1]], fs, "#707070", &(j + 1).to_string());
        }
    }

    /// The codes too small to draw in their pieces, by step and square.
    fn list(&self, o: &mut String, layers: &[String], lines: &Lines) {
        if lines.is_empty() {
            return;
        }
        let g = self.g;
        let top = g.gap + g.rows as f64 * g.ch + (layers.len() as f64 + 2.5) * 6.0 * g.unit;
        let _ = writeln!(o, r#"<g id="small-pieces">"#);
        let head = "Pieces too small for their code above, each a dot there, by step and square:";
        text_left(o, [g.gap, top], LIST_FONT * g.unit, "black", head);
        for (k, line) in lines.iter().enumerate() {
            let y = top + (k as f64 + 1.5) * LIST_LINE * g.unit;
            for (x, w) in line {
                let (fill, s) = match w {
                    Word::Step(s) => ("black", s),
                    Word::Square(s) => ("#707070", s),
                    Word::Code(s) => ("black", s),
                };
                text_left(o, [g.gap + x, y], LIST_FONT * g.unit, fill, s);
            }
        }
        o.push_str("</g>\n");
    }

    /// The shells' outlines, dashed: the pillars stand where they will go.
    fn shell_outlines(&self, o: &mut String) {
        let (g, f) = (self.g, self.f);
        for p in self.designed.pieces.iter().filter(|p| p.kind == landscaper_design::PieceKind::Shell) {
            let _ = writeln!(
                o,
                r##"<path d="{}" fill="none" fill-rule="evenodd" stroke="#999999" stroke-width="{}" stroke-dasharray="{} {}"/>"##,
                path_d(&p.footprint, f),
                n(g.sw),
                n(g.unit),
                n(g.unit)
            );
        }
    }

    /// The legend below the panels: per step its colour, layer, material
    /// and pieces.
    fn legend(&self, o: &mut String, layers: &[String]) {
        let g = self.g;
        let (gap, unit) = (g.gap, g.unit);
        let ly = gap + g.rows as f64 * g.ch;
        let _ = writeln!(o, r#"<g id="legend">"#);
        text_left(o, [gap, ly + 4.0 * unit], g.fs_title, "black", "Assembly: place the steps in order");
        for (k, layer) in layers.iter().enumerate() {
            let mine: Vec<_> = self.designed.pieces.iter().filter(|p| &p.layer == layer).collect();
            let Some(first) = mine.first() else { continue };
            let y = ly + (k as f64 + 1.5) * 6.0 * unit;
            let _ = writeln!(
                o,
                // (drawn as the pieces are, so the legend shows their colour)
                r#"<rect x="{}" y="{}" width="{}" height="{}" fill="{}" fill-opacity="0.55" stroke="{}" stroke-width="{}"/>"#,
                n(gap),
                n(y),
                n(4.0 * unit),
                n(4.0 * unit),
                hex(first.color),
                hex(dark(first.color)),
                n(g.sw)
            );
            let left_out = mine.iter().filter(|p| !self.printed.contains(p.code.as_str())).count();
            let note = if left_out > 0 { format!(", {left_out} not printed (dashed)") } else { String::new() };
            text_left(
                o,
                [gap + 6.0 * unit, y + 3.3 * unit],
                3.5 * unit,
                "black",
                &format!("{}. {layer}: {}, {}{note}", k + 1, first.material, pieces(mine.len())),
            );
        }
        o.push_str("</g>\n");
    }
}
