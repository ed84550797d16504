//! The 3MF writer (3MF core specification 1.x): every piece its own named
//! object with its layer's colour as a base material, all placed in the build.

use std::fmt::Write as _;
use std::io::{Cursor, Write};

use zip::write::SimpleFileOptions;
use zip::{CompressionMethod, DateTime, ZipWriter};

use crate::kernel::solid::Solid;

/// The core namespace of 3MF models.
pub const CORE_NS: &str = "http://schemas.microsoft.com/3dmanufacturing/core/2015/02";

const CONTENT_TYPES: &str = concat!(
    r#"<?xml version="1.0" encoding="UTF-8"?>"#,
    "\n",
    r#"<Types xmlns="http://schemas.openxmlformats.org/package/2006/content-types">"#,
    r#"<Default Extension="rels" ContentType="application/vnd.openxmlformats-package.relationships+xml"/>"#,
    r#"<Default Extension="model" ContentType="application/vnd.ms-package.3dmanufacturing-3dmodel+xml"/>"#,
    "</Types>\n"
);

const RELS: &str = concat!(
    r#"<?xml version="1.0" encoding="UTF-8"?>"#,
    "\n",
    r#"<Relationships xmlns="http://schemas.openxmlformats.org/package/2006/relationships">"#,
    r#"<Relationship Target="/3D/3dmodel.model" Id="rel0" "#,
    r#"Type="http://schemas.microsoft.com/3dmanufacturing/2013/01/3dmodel"/>"#,
    "</Relationships>\n"
);

/// Escapes text for an XML attribute value.
fn escape(s: &str) -> String {
    let mut o = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => o.push_str("&amp;"),
            '<' => o.push_str("&lt;"),
            '>' => o.push_str("&gt;"),
            '"' => o.push_str("&quot;"),
            '\'' => o.push_str("&apos;"),
            c if (c as u32) < 0x20 => o.push(' '),
            c => o.push(c),
        }
    }
    o
}

/// The model XML (`3D/3dmodel.model`) of `objects`: (name, solid, sRGB colour,
/// material name). One base material per distinct (material, colour), in order
/// of first use.
pub fn model_xml(objects: &[(String, &Solid, [u8; 3], String)]) -> String {
    let mut mats: Vec<(&str, [u8; 3])> = Vec::new();
    let mut pindex = Vec::with_capacity(objects.len());
    for (_, _, colour, mat) in objects {
        let key = (mat.as_str(), *colour);
        let i = mats.iter().position(|m| *m == key).unwrap_or_else(|| {
            mats.push(key);
            mats.len() - 1
        });
        pindex.push(i);
    }
    let mut x = String::new();
    x.push_str("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    let _ = writeln!(x, "<model unit=\"millimeter\" xml:lang=\"en-US\" xmlns=\"{CORE_NS}\">");
    x.push_str(" <metadata name=\"Application\">Landscaper</metadata>\n <resources>\n  <basematerials id=\"1\">\n");
    for (name, c) in &mats {
        let _ = writeln!(
            x,
            "   <base name=\"{}\" displaycolor=\"#{:02X}{:02X}{:02X}FF\"/>",
            escape(name),
            c[0],
            c[1],
            c[2]
        );
    }
    x.push_str("  </basematerials>\n");
    for (i, (name, solid, _, _)) in objects.iter().enumerate() {
        let _ = writeln!(
            x,
            "  <object id=\"{}\" type=\"model\" name=\"{}\" pid=\"1\" pindex=\"{}\">\n   <mesh>\n    <vertices>",
            i + 2,
            escape(name),
            pindex[i]
        );
        // Single precision, as readers store it (and design's vertices are):
        // the shortest text that reads back as the same number.
        for v in &solid.vertices {
            let [a, b, c] = v.map(|c| c as f32 + 0.0);
            let _ = writeln!(x, "     <vertex x=\"{a}\" y=\"{b}\" z=\"{c}\"/>");
        }
        x.push_str("    </vertices>\n    <triangles>\n");
        for t in &solid.triangles {
            let _ = writeln!(x, "     <triangle v1=\"{}\" v2=\"{}\" v3=\"{}\"/>", t[0], t[1], t[2]);
        }
        x.push_str("    </triangles>\n   </mesh>\n  </object>\n");
    }
    x.push_str(" </resources>\n <build>\n");
    for i in 0..objects.len() {
        let _ = writeln!(x, "  <item objectid=\"{}\"/>", i + 2);
    }
    x.push_str(" </build>\n</model>\n");
    x
}

/// A 3MF package holding `objects` (see [`model_xml`]), deterministic bytes:
/// fixed entry order, timestamps (1980-01-01) and permissions.
pub fn threemf_bytes(objects: &[(String, &Solid, [u8; 3], String)]) -> Vec<u8> {
    threemf_bytes_with(objects, &[])
}

/// [`threemf_bytes`] with `extra` entries (path in the package, contents)
/// after the model, e.g. a slicer's settings (`Metadata/Slic3r_PE.config`).
pub fn threemf_bytes_with(objects: &[(String, &Solid, [u8; 3], String)], extra: &[(&str, &[u8])]) -> Vec<u8> {
    let opts = SimpleFileOptions::default()
        .compression_method(CompressionMethod::Deflated)
        .compression_level(Some(6))
        .last_modified_time(DateTime::default())
        .unix_permissions(0o644);
    let mut z = ZipWriter::new(Cursor::new(Vec::new()));
    let model = model_xml(objects);
    let entries: [(&str, &[u8]); 3] = [
        ("[Content_Types].xml", CONTENT_TYPES.as_bytes()),
        ("_rels/.rels", RELS.as_bytes()),
        ("3D/3dmodel.model", model.as_bytes()),
    ];
    for (name, data) in entries.into_iter().chain(extra.iter().copied()) {
        // Writing to memory cannot fail but for zip's own invariants.
        z.start_file(name, opts).expect("zip entry in memory");
        z.write_all(data).expect("zip write to memory");
    }
    z.finish().expect("zip finish in memory").into_inner()
}
