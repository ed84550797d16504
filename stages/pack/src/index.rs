//! The assembly guide's index: every step's panel is divided into lettered
//! columns and numbered rows, like a town map, and the codes of pieces too
//! small to carry a legible code in their panel are listed below the legend
//! by step and square (`Step 6, buildings — C3: BU17 BU18`).

use landscaper_geom::Pt;

/// Squares along the model's longer side.
const SQUARES: f64 = 8.0;

/// The squares over the model's box.
pub(crate) struct Index {
    /// The box: lower-left and upper-right corners (model mm).
    all: [Pt; 2],
    /// A square's side (mm).
    pub side: f64,
    /// Columns (A, B, …) and rows (1, 2, … from the top).
    pub cols: usize,
    /// See `cols`.
    pub rows: usize,
}

impl Index {
    /// The index of the model box `all`.
    pub fn new(all: [Pt; 2]) -> Index {
        let (w, h) = ((all[1][0] - all[0][0]).max(1e-9), (all[1][1] - all[0][1]).max(1e-9));
        let side = w.max(h) / SQUARES;
        let cols = ((w / side - 1e-9).ceil() as usize).max(1);
        let rows = ((h / side - 1e-9).ceil() as usize).max(1);
        Index { all, side, cols, rows }
    }

    /// The letter of column `i`, in lowercase (the picture shows it in
    /// capitals; in the SVG a column is never taken for a one-letter code).
    pub fn column(i: usize) -> char {
        (b'a' + (i % 26) as u8) as char
    }

    /// The square holding model point `p` (`c3`).
    pub fn square(&self, p: Pt) -> String {
        let i = (((p[0] - self.all[0][0]) / self.side).floor().max(0.0) as usize).min(self.cols - 1);
        let j = (((self.all[1][1] - p[1]) / self.side).floor().max(0.0) as usize).min(self.rows - 1);
        format!("{}{}", Index::column(i), j + 1)
    }
}

/// One word of the list and its style.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum Word {
    /// A step's heading.
    Step(String),
    /// A square (`C3:`).
    Square(String),
    /// A piece's code.
    Code(String),
}

impl Word {
    fn text(&self) -> &str {
        match self {
            Word::Step(s) | Word::Square(s) | Word::Code(s) => s,
        }
    }
}

/// The list's lines: each word with its x offset.
pub(crate) type Lines = Vec<Vec<(f64, Word)>>;

/// The small pieces of each step, `(step heading, [(square, code)])`, as
/// lines of words no wider than `width` at `char_w` per character (a step
/// starts a new line); each word with its x offset.
pub(crate) fn lines(steps: &[(String, Vec<(String, String)>)], width: f64, char_w: f64) -> Lines {
    let mut out: Lines = Vec::new();
    for (heading, mut entries) in steps.iter().cloned() {
        if entries.is_empty() {
            continue;
        }
        entries.sort();
        let mut words = vec![Word::Step(heading)];
        let mut last: Option<String> = None;
        for (sq, code) in entries {
            if last.as_ref() != Some(&sq) {
                words.push(Word::Square(format!("{sq}:")));
                last = Some(sq);
            }
            words.push(Word::Code(code));
        }
        let mut line: Vec<(f64, Word)> = Vec::new();
        let mut x = 0.0;
        for w in words {
            let len = (w.text().chars().count() as f64 + 1.0) * char_w;
            if x > 0.0 && x + len > width {
                out.push(std::mem::take(&mut line));
                x = 2.0 * char_w;
            }
            line.push((x, w));
            x += len;
        }
        out.push(line);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn squares_are_lettered_and_numbered_from_the_top_left() {
        let ix = Index::new([[0.0, 0.0], [100.0, 50.0]]);
        assert_eq!((ix.cols, ix.rows), (8, 4));
        assert_eq!(ix.square([1.0, 49.0]), "a1");
        assert_eq!(ix.square([99.0, 1.0]), "h4");
        assert_eq!(ix.square([100.0, 0.0]), "h4");
    }

    #[test]
    fn the_list_wraps_and_groups_by_square() {
        let steps = vec![(
            "Step 2, houses".to_string(),
            vec![("B1".into(), "BU3".into()), ("A1".into(), "BU2".into()), ("A1".into(), "BU1".into())],
        )];
        let l = lines(&steps, 1000.0, 1.0);
        let words: Vec<&str> = l[0].iter().map(|(_, w)| w.text()).collect();
        assert_eq!(words, vec!["Step 2, houses", "A1:", "BU1", "BU2", "B1:", "BU3"]);
        let narrow = lines(&steps, 20.0, 1.0);
        assert!(narrow.len() > 1 && narrow.iter().all(|l| l.iter().all(|(x, w)| *x < 20.0 || w.text().len() > 10)));
    }
}
