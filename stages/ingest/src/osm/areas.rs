//! Which closed ways are areas.

/// Whether a *closed* way with these tags is an area (polygon) rather than a
/// line. Open ways are always lines, whatever their tags.
///
/// The rules, in order:
/// 1. `area=no` → line; `area=yes` → area.
/// 2. Any of these tags → area:
///    `building`, `building:part`, `landuse`, `leisure`, `amenity`, `water`,
///    `place`, `area:highway`, `natural` (except `coastline`, `cliff`,
///    `ridge`, `tree_row`, `arete`, `earth_bank`, `valley`),
///    `waterway=riverbank|dock|boatyard`, `man_made` (except `cutline`,
///    `embankment`, `pipeline`, `breakwater`, `groyne`, `dyke`),
///    `aeroway` (except `runway`, `taxiway`, `parking_position`,
///    `holding_position`, `jet_bridge`), `power=plant|substation|generator`.
/// 3. Anything else (notably closed `highway`, `barrier` and `railway`
///    ways, e.g. roundabouts and fences) → line.
pub fn is_area(tags: &[(&str, &str)]) -> bool {
    for (k, v) in tags {
        if *k == "area" {
            match *v {
                "no" => return false,
                "yes" => return true,
                _ => {}
            }
        }
    }
    tags.iter().any(|(k, v)| area_tag(k, v))
}

fn area_tag(k: &str, v: &str) -> bool {
    match k {
        "building" | "building:part" | "landuse" | "leisure" | "amenity" | "water" | "place" | "area:highway" => {
            v != "no"
        }
        "natural" => {
            !matches!(v, "coastline" | "cliff" | "ridge" | "tree_row" | "arete" | "earth_bank" | "valley" | "no")
        }
        "waterway" => matches!(v, "riverbank" | "dock" | "boatyard"),
        "man_made" => !matches!(v, "cutline" | "embankment" | "pipeline" | "breakwater" | "groyne" | "dyke" | "no"),
        "aeroway" => !matches!(v, "runway" | "taxiway" | "parking_position" | "holding_position" | "jet_bridge" | "no"),
        "power" => matches!(v, "plant" | "substation" | "generator"),
        _ => false,
    }
}

#[cfg(test)]
mod tests {
    use super::is_area;

    #[test]
    fn rules() {
        assert!(is_area(&[("building", "yes")]));
        assert!(is_area(&[("natural", "water")]));
        assert!(!is_area(&[("natural", "coastline")]));
        assert!(!is_area(&[("highway", "residential")]));
        assert!(is_area(&[("area", "yes"), ("highway", "pedestrian")]));
        assert!(!is_area(&[("area", "no"), ("building", "yes")]));
        assert!(!is_area(&[("barrier", "fence")]));
        assert!(is_area(&[("barrier", "fence"), ("landuse", "meadow")]));
        assert!(is_area(&[("waterway", "riverbank")]));
        assert!(!is_area(&[("waterway", "river")]));
        assert!(!is_area(&[("man_made", "embankment")]));
        assert!(is_area(&[("man_made", "wastewater_plant")]));
        assert!(!is_area(&[("aeroway", "taxiway")]));
        assert!(is_area(&[("aeroway", "apron")]));
        assert!(!is_area(&[]));
    }
}
