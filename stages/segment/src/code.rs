//! One body per piece, and the pieces' codes (paper §1: "feature number and
//! grid location").

use geo::{Area, BoundingRect};
use geo_types::MultiPolygon;

use crate::fit::{self, Printable};
use crate::{Layer, Piece, SegError};

/// Splits every piece of several polygons into one piece per polygon (the
/// largest keeps its place first); the new pieces are placed on the bed
/// anew. Codes are left to [`assign`].
pub(crate) fn split_bodies(pieces: Vec<Piece>, area: Printable, margin: f64) -> Result<Vec<Piece>, SegError> {
    let mut out = Vec::with_capacity(pieces.len());
    for p in pieces {
        if p.area.0.len() <= 1 {
            out.push(p);
            continue;
        }
        let mut polys = p.area.0.clone();
        polys.sort_by(|a, b| b.unsigned_area().total_cmp(&a.unsigned_area()));
        for poly in polys {
            let hull = landscaper_geom::convex_hull(poly.exterior().0.iter().map(|c| [c.x, c.y]));
            let fits = fit::place(&hull, area, margin, &[p.fits.rotation, 0.0])
                .ok_or_else(|| SegError::DoesNotFit(p.code.clone()))?;
            let area_mm2 = poly.unsigned_area();
            out.push(Piece { area: MultiPolygon(vec![poly]), area_mm2, fits, ..p.clone() });
        }
    }
    Ok(out)
}

/// Sorts the pieces by layer, feature, home cell and decreasing area, and
/// gives each its code (see [`Piece::code`]). `features[layer]` is the
/// number of features of each layer.
pub(crate) fn assign(pieces: &mut [Piece], layers: &[Layer], features: &[usize]) {
    let corner = |p: &Piece| p.area.bounding_rect().map_or([0.0; 2], |r| [r.min().x, r.min().y]);
    pieces.sort_by(|a, b| {
        (a.layer, a.feature, a.home)
            .cmp(&(b.layer, b.feature, b.home))
            .then(b.area_mm2.total_cmp(&a.area_mm2))
            .then_with(|| {
                let (ca, cb) = (corner(a), corner(b));
                ca[0].total_cmp(&cb[0]).then(ca[1].total_cmp(&cb[1]))
            })
    });
    let mut i = 0;
    while i < pieces.len() {
        let key = (pieces[i].layer, pieces[i].feature);
        let n = pieces[i..].iter().take_while(|p| (p.layer, p.feature) == key).count();
        let l = &layers[key.0];
        let mut prefix = l.code.clone();
        // (Layer codes hold no digits, so the number cannot run into them.)
        if features.get(key.0).copied().unwrap_or(1) > 1 {
            prefix.push_str(&key.1.to_string());
        }
        let mut k = 0;
        for j in i..i + n {
            let p = &pieces[j];
            k = if j > i && pieces[j - 1].home == p.home { k + 1 } else { 0 };
            let code = if p.whole && n == 1 {
                prefix.clone()
            } else {
                let suffix = if k == 0 { String::new() } else { letters(k) };
                format!("{prefix}-C{}R{}{suffix}", p.home[0], p.home[1])
            };
            pieces[j].code = code;
        }
        i += n;
    }
}

/// Suffix letters: 0 → "a", 1 → "b", 25 → "z", 26 → "aa", …
pub(crate) fn letters(mut k: usize) -> String {
    let mut s = Vec::new();
    loop {
        s.push(b'a' + (k % 26) as u8);
        if k < 26 {
            break;
        }
        k = k / 26 - 1;
    }
    s.reverse();
    String::from_utf8(s).unwrap_or_default()
}

#[cfg(test)]
mod tests {
    use super::letters;

    #[test]
    fn suffix_letters() {
        assert_eq!(letters(1), "b");
        assert_eq!(letters(25), "z");
        assert_eq!(letters(26), "aa");
    }
}
