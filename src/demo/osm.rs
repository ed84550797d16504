//! A small OSM XML writer: nodes (deduplicated by location, so that ways
//! meeting at a point share the node, as in real OSM data), ways and
//! multipolygon relations, written in id order.

use std::collections::BTreeMap;
use std::fmt::Write;

/// Degrees of longitude per metre east and of latitude per metre north of
/// the region's south-west corner (WGS84 radii at the region's latitude).
pub(crate) struct LocalFrame {
    /// Longitude of the local origin.
    pub lon0: f64,
    /// Latitude of the local origin.
    pub lat0: f64,
    /// Metres per degree of longitude.
    pub m_per_deg_lon: f64,
    /// Metres per degree of latitude.
    pub m_per_deg_lat: f64,
}

impl LocalFrame {
    /// Longitude and latitude of local point (x, y) in metres.
    pub fn lonlat(&self, [x, y]: [f64; 2]) -> [f64; 2] {
        [self.lon0 + x / self.m_per_deg_lon, self.lat0 + y / self.m_per_deg_lat]
    }

    /// Local metres of a longitude and latitude.
    pub fn local(&self, lon: f64, lat: f64) -> [f64; 2] {
        [(lon - self.lon0) * self.m_per_deg_lon, (lat - self.lat0) * self.m_per_deg_lat]
    }
}

/// A member of a multipolygon relation.
pub(crate) enum Role {
    Outer,
    Inner,
}

/// Tags in the order written.
type Tags = Vec<(String, String)>;

/// OSM data being put together.
pub(crate) struct OsmBuilder<'a> {
    frame: &'a LocalFrame,
    /// Node ids by location in 1e-7 degrees (lon, lat).
    nodes: BTreeMap<(i64, i64), i64>,
    /// Nodes in id order: (lon, lat) in 1e-7 degrees.
    node_list: Vec<(i64, i64)>,
    ways: Vec<(Vec<i64>, Tags)>,
    relations: Vec<(Vec<(i64, Role)>, Tags)>,
}

fn own(tags: &[(&str, &str)]) -> Tags {
    tags.iter().map(|(k, v)| (k.to_string(), v.to_string())).collect()
}

/// 1e-7 degrees as a decimal number with seven places, without floating
/// point formatting.
fn fixed7(v: i64) -> String {
    let sign = if v < 0 { "-" } else { "" };
    let a = v.unsigned_abs();
    format!("{sign}{}.{:07}", a / 10_000_000, a % 10_000_000)
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

impl<'a> OsmBuilder<'a> {
    /// An empty data set in this local frame.
    pub fn new(frame: &'a LocalFrame) -> Self {
        OsmBuilder { frame, nodes: BTreeMap::new(), node_list: Vec::new(), ways: Vec::new(), relations: Vec::new() }
    }

    /// The node at local point `p` (created on first use).
    fn node(&mut self, p: [f64; 2]) -> i64 {
        let [lon, lat] = self.frame.lonlat(p);
        let key = ((lon * 1e7).round() as i64, (lat * 1e7).round() as i64);
        if let Some(id) = self.nodes.get(&key) {
            return *id;
        }
        self.node_list.push(key);
        let id = self.node_list.len() as i64;
        self.nodes.insert(key, id);
        id
    }

    /// Adds a way through the points; returns its id. Consecutive points
    /// that fall on the same node are merged.
    pub fn way(&mut self, points: &[[f64; 2]], tags: &[(&str, &str)]) -> i64 {
        let mut refs: Vec<i64> = Vec::with_capacity(points.len());
        for p in points {
            let n = self.node(*p);
            if refs.last() != Some(&n) {
                refs.push(n);
            }
        }
        self.ways.push((refs, own(tags)));
        self.ways.len() as i64
    }

    /// Adds a closed way around the ring (given without repeating the first
    /// point); returns its id.
    pub fn closed_way(&mut self, ring: &[[f64; 2]], tags: &[(&str, &str)]) -> i64 {
        let mut pts = ring.to_vec();
        pts.push(ring[0]);
        self.way(&pts, tags)
    }

    /// Adds a multipolygon relation of member ways; returns its id.
    pub fn multipolygon(&mut self, members: Vec<(i64, Role)>, tags: &[(&str, &str)]) -> i64 {
        let mut t = vec![("type".to_string(), "multipolygon".to_string())];
        t.extend(own(tags));
        self.relations.push((members, t));
        self.relations.len() as i64
    }

    /// The OSM XML text, with a `<bounds>` element for `bbox`
    /// (`[lon_min, lat_min, lon_max, lat_max]`).
    pub fn to_xml(&self, bbox: [f64; 4]) -> String {
        let mut s = String::new();
        let q = |v: f64| fixed7((v * 1e7).round() as i64);
        s.push_str("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
        s.push_str("<osm version=\"0.6\" generator=\"landscaper demo (synthetic data)\">\n");
        let _ = writeln!(
            s,
            "  <bounds minlat=\"{}\" minlon=\"{}\" maxlat=\"{}\" maxlon=\"{}\"/>",
            q(bbox[1]),
            q(bbox[0]),
            q(bbox[3]),
            q(bbox[2])
        );
        let tags = |s: &mut String, tags: &Tags| {
            for (k, v) in tags {
                let _ = writeln!(s, "    <tag k=\"{}\" v=\"{}\"/>", escape(k), escape(v));
            }
        };
        for (i, (lon, lat)) in self.node_list.iter().enumerate() {
            let _ = writeln!(
                s,
                "  <node id=\"{}\" version=\"1\" lat=\"{}\" lon=\"{}\"/>",
                i + 1,
                fixed7(*lat),
                fixed7(*lon)
            );
        }
        for (i, (refs, t)) in self.ways.iter().enumerate() {
            let _ = writeln!(s, "  <way id=\"{}\" version=\"1\">", i + 1);
            for r in refs {
                let _ = writeln!(s, "    <nd ref=\"{r}\"/>");
            }
            tags(&mut s, t);
            s.push_str("  </way>\n");
        }
        for (i, (members, t)) in self.relations.iter().enumerate() {
            let _ = writeln!(s, "  <relation id=\"{}\" version=\"1\">", i + 1);
            for (r, role) in members {
                let role = match role {
                    Role::Outer => "outer",
                    Role::Inner => "inner",
                };
                let _ = writeln!(s, "    <member type=\"way\" ref=\"{r}\" role=\"{role}\"/>");
            }
            tags(&mut s, t);
            s.push_str("  </relation>\n");
        }
        s.push_str("</osm>\n");
        s
    }
}
