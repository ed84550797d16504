//! A minimal GeoTIFF writer: one band of Float32 samples, uncompressed, in
//! one strip, little-endian, georeferenced in EPSG:4326 (WGS 84) with
//! ModelPixelScale + ModelTiepoint and a GeoKey directory (geographic model,
//! PixelIsArea). The bytes depend only on the arguments.

/// TIFF field types.
const SHORT: u16 = 3;
const LONG: u16 = 4;
const DOUBLE: u16 = 12;

/// One IFD entry: tag, type, values (inline or at an offset).
struct Entry {
    tag: u16,
    ty: u16,
    count: u32,
    bytes: Vec<u8>,
}

fn shorts(tag: u16, v: &[u16]) -> Entry {
    Entry { tag, ty: SHORT, count: v.len() as u32, bytes: v.iter().flat_map(|x| x.to_le_bytes()).collect() }
}

fn long(tag: u16, v: u32) -> Entry {
    Entry { tag, ty: LONG, count: 1, bytes: v.to_le_bytes().to_vec() }
}

fn doubles(tag: u16, v: &[f64]) -> Entry {
    Entry { tag, ty: DOUBLE, count: v.len() as u32, bytes: v.iter().flat_map(|x| x.to_le_bytes()).collect() }
}

/// Encodes a north-up geographic raster as a GeoTIFF.
///
/// `data` holds `width * height` elevations, row-major from the northern
/// row; `west`/`north` are the outer edges of the north-west pixel (the
/// raster is PixelIsArea) and `step` the pixel size in degrees.
pub(crate) fn encode_geographic_f32(
    width: u32,
    height: u32,
    data: &[f32],
    west: f64,
    north: f64,
    step: f64,
) -> Vec<u8> {
    assert_eq!(data.len(), width as usize * height as usize, "sample count");
    let strip_bytes = data.len() as u32 * 4;
    // GeoKey directory: version 1.1.0, then (key, location 0, count 1, value).
    let geokeys = [
        1, 1, 0, 4, // header: 4 keys
        1024, 0, 1, 2, // GTModelTypeGeoKey = ModelTypeGeographic
        1025, 0, 1, 1, // GTRasterTypeGeoKey = RasterPixelIsArea
        2048, 0, 1, 4326, // GeographicTypeGeoKey = WGS 84
        2054, 0, 1, 9102, // GeogAngularUnitsGeoKey = degree
    ];
    let mut entries = vec![
        long(256, width),
        long(257, height),
        shorts(258, &[32]),
        shorts(259, &[1]), // no compression
        shorts(262, &[1]), // BlackIsZero
        long(273, 0),      // StripOffsets: patched below
        shorts(277, &[1]), // one sample per pixel
        long(278, height), // one strip
        long(279, strip_bytes),
        shorts(284, &[1]), // chunky
        shorts(339, &[3]), // IEEE float
        doubles(33550, &[step, step, 0.0]),
        doubles(33922, &[0.0, 0.0, 0.0, west, north, 0.0]),
        shorts(34735, &geokeys),
    ];
    let ifd_len = 2 + 12 * entries.len() + 4;
    let mut extra_at = 8 + ifd_len;
    let extra_len: usize = entries.iter().filter(|e| e.bytes.len() > 4).map(|e| e.bytes.len()).sum();
    let strip_at = (8 + ifd_len + extra_len).next_multiple_of(8);
    entries[5] = long(273, strip_at as u32);

    let mut out = Vec::with_capacity(strip_at + strip_bytes as usize);
    out.extend_from_slice(b"II");
    out.extend_from_slice(&42u16.to_le_bytes());
    out.extend_from_slice(&8u32.to_le_bytes());
    out.extend_from_slice(&(entries.len() as u16).to_le_bytes());
    let mut extra = Vec::with_capacity(extra_len);
    for e in &entries {
        out.extend_from_slice(&e.tag.to_le_bytes());
        out.extend_from_slice(&e.ty.to_le_bytes());
        out.extend_from_slice(&e.count.to_le_bytes());
        if e.bytes.len() <= 4 {
            let mut inline = [0u8; 4];
            inline[..e.bytes.len()].copy_from_slice(&e.bytes);
            out.extend_from_slice(&inline);
        } else {
            out.extend_from_slice(&(extra_at as u32).to_le_bytes());
            extra.extend_from_slice(&e.bytes);
            extra_at += e.bytes.len();
        }
    }
    out.extend_from_slice(&0u32.to_le_bytes()); // no next IFD
    out.extend_from_slice(&extra);
    out.resize(strip_at, 0);
    for v in data {
        out.extend_from_slice(&v.to_le_bytes());
    }
    out
}
