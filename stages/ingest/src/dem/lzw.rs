//! Our own strip/tile assembly for LZW-compressed TIFFs.
//!
//! `tiff` 0.11.3 decodes LZW through a streaming reader that fails with
//! "no lzw end code found" on some valid files: when a tile is padded (the
//! right or bottom edge of the image) it reads each row's data and padding
//! separately, and if the LZW stream ends without an end-of-information
//! code exactly as the last read fills up, the reader reports an error
//! although every byte was decoded (`andorra_srtm3_tiled_lzw.tif`, which
//! GDAL reads fine, hits this). libtiff tolerates a missing end code, and so
//! does this module: it reads the raw chunks itself, decodes them with
//! `weezl` into a buffer of exactly the expected size, undoes the predictor
//! (1, 2 or 3) and copies band 1 of each chunk into the image.

use std::io::Cursor;

use tiff::decoder::{Decoder, DecodingResult};
use tiff::tags::{ByteOrder, Tag};
use tiff::TiffError;
use weezl::{decode::Decoder as LzwDecoder, BitOrder, LzwStatus};

/// Why decoding failed; mapped to a [`super::DemError`] by the caller.
pub(super) enum LzwFail {
    /// An error of the `tiff` crate (reading tags).
    Tiff(TiffError),
    /// Inconsistent or truncated data.
    Corrupt(String),
    /// A valid but unsupported layout.
    Unsupported(String),
}

impl From<TiffError> for LzwFail {
    fn from(e: TiffError) -> Self {
        LzwFail::Tiff(e)
    }
}

/// Decodes band 1 of the current image of an LZW-compressed TIFF.
pub(super) fn read_lzw_band1(
    dec: &mut Decoder<Cursor<&[u8]>>,
    bytes: &[u8],
    width: usize,
    height: usize,
) -> Result<DecodingResult, LzwFail> {
    let s = read_samples(dec)?;
    let c = read_chunks(dec, width, height)?;
    let row_bytes = c.cw * s.cspp * s.bps;
    let mut out = image_buffer(width, height, &s, &c, row_bytes)?;
    let mut buf = Vec::new();
    for (k, (&off, &count)) in c.offsets.iter().zip(&c.counts).take(c.count).enumerate() {
        let (cx, cy) = ((k % c.across) * c.cw, (k / c.across) * c.ch);
        let data_w = c.cw.min(width - cx);
        let data_h = c.ch.min(height - cy);
        // Strips hold only their data rows; tiles are always full.
        let rows = if c.tiled { c.ch } else { data_h };
        let start = usize::try_from(off).unwrap_or(usize::MAX);
        let end = start.saturating_add(usize::try_from(count).unwrap_or(usize::MAX));
        let src = bytes
            .get(start..end.min(bytes.len()))
            .ok_or_else(|| LzwFail::Corrupt(format!("chunk {k} lies outside the file")))?;
        buf.clear();
        buf.resize(row_bytes * rows, 0);
        decode_lzw(src, &mut buf[..row_bytes * data_h]).map_err(|e| LzwFail::Corrupt(format!("chunk {k}: {e}")))?;
        for (r, row) in buf.chunks_exact_mut(row_bytes).take(data_h).enumerate() {
            let be = undo_predictor(row, &s)?;
            copy_band1(row, be, &s, &mut out, (cy + r) * width + cx, data_w);
        }
    }
    typed(out, s.format, s.bits)
}

/// How the samples of the image are stored.
struct Samples {
    /// Bits per sample.
    bits: u16,
    /// The TIFF SampleFormat (1 unsigned, 2 signed, 3 floating point).
    format: u16,
    /// Bytes per sample.
    bps: usize,
    /// Samples per pixel inside one chunk.
    cspp: usize,
    /// The TIFF Predictor (1 none, 2 horizontal, 3 floating point).
    predictor: u16,
    /// Whether the file is big-endian.
    big_endian: bool,
}

/// How the image is cut into strips or tiles.
struct Chunks {
    /// Tiles, not strips.
    tiled: bool,
    /// Chunk width in pixels.
    cw: usize,
    /// Chunk height in pixels.
    ch: usize,
    /// Where each chunk starts in the file.
    offsets: Vec<u64>,
    /// How many bytes each chunk has.
    counts: Vec<u64>,
    /// Chunks across the image.
    across: usize,
    /// Chunks in the image.
    count: usize,
}

/// Reads the sample layout tags; unsupported sample sizes are an error.
fn read_samples(dec: &mut Decoder<Cursor<&[u8]>>) -> Result<Samples, LzwFail> {
    let bits: u16 = dec.find_tag_unsigned_vec::<u16>(Tag::BitsPerSample)?.and_then(|v| v.first().copied()).unwrap_or(1);
    let format: u16 =
        dec.find_tag_unsigned_vec::<u16>(Tag::SampleFormat)?.and_then(|v| v.first().copied()).unwrap_or(1);
    let spp = dec.find_tag_unsigned::<u16>(Tag::SamplesPerPixel)?.unwrap_or(1).max(1) as usize;
    let planar = dec.find_tag_unsigned::<u16>(Tag::PlanarConfiguration)?.unwrap_or(1);
    let predictor = dec.find_tag_unsigned::<u16>(Tag::Predictor)?.unwrap_or(1);
    let big_endian = matches!(dec.byte_order(), ByteOrder::BigEndian);
    let bps = match bits {
        8 | 16 | 32 | 64 => bits as usize / 8,
        b => return Err(LzwFail::Unsupported(format!("{b}-bit samples with LZW"))),
    };
    let cspp = if planar == 2 { 1 } else { spp };
    Ok(Samples { bits, format, bps, cspp, predictor, big_endian })
}

/// Reads the strip or tile layout tags and checks them against the image size.
fn read_chunks(dec: &mut Decoder<Cursor<&[u8]>>, width: usize, height: usize) -> Result<Chunks, LzwFail> {
    let tiled = dec.find_tag(Tag::TileWidth)?.is_some();
    let (cw, ch, offsets, counts) = if tiled {
        let tw = dec.find_tag_unsigned::<u32>(Tag::TileWidth)?.unwrap_or(0) as usize;
        let th = dec.find_tag_unsigned::<u32>(Tag::TileLength)?.unwrap_or(0) as usize;
        let o = dec.find_tag_unsigned_vec::<u64>(Tag::TileOffsets)?;
        let c = dec.find_tag_unsigned_vec::<u64>(Tag::TileByteCounts)?;
        (tw, th, o, c)
    } else {
        let rps = dec.find_tag_unsigned::<u32>(Tag::RowsPerStrip)?.map(|r| r as usize).unwrap_or(height);
        let rps = if rps == 0 { height } else { rps.min(height) };
        let o = dec.find_tag_unsigned_vec::<u64>(Tag::StripOffsets)?;
        let c = dec.find_tag_unsigned_vec::<u64>(Tag::StripByteCounts)?;
        (width, rps, o, c)
    };
    let (Some(offsets), Some(counts)) = (offsets, counts) else {
        return Err(LzwFail::Corrupt("missing strip/tile offsets or byte counts".into()));
    };
    if cw == 0 || ch == 0 || cw > 1 << 24 || ch > 1 << 24 {
        return Err(LzwFail::Corrupt(format!("invalid chunk size {cw}x{ch}")));
    }
    let across = width.div_ceil(cw);
    let down = height.div_ceil(ch);
    let nchunks = across * down;
    if offsets.len() < nchunks || counts.len() < nchunks {
        return Err(LzwFail::Corrupt(format!(
            "{} chunk offsets and {} byte counts for {nchunks} chunks",
            offsets.len(),
            counts.len()
        )));
    }
    Ok(Chunks { tiled, cw, ch, offsets, counts, across, count: nchunks })
}

/// The zeroed output image (band 1), unless it or one chunk would be
/// implausibly large.
fn image_buffer(width: usize, height: usize, s: &Samples, c: &Chunks, row_bytes: usize) -> Result<Vec<u8>, LzwFail> {
    let (bps, cw, ch) = (s.bps, c.cw, c.ch);
    const MAX_BYTES: usize = 4 << 30;
    let total = width.checked_mul(height).and_then(|n| n.checked_mul(bps)).filter(|&n| n <= MAX_BYTES);
    let chunk_total = row_bytes.checked_mul(ch).filter(|&n| n <= MAX_BYTES / 4);
    let (Some(total), Some(_)) = (total, chunk_total) else {
        return Err(LzwFail::Corrupt(format!("image {width}x{height} with {cw}x{ch} chunks is implausibly large")));
    };
    Ok(vec![0u8; total])
}

/// Undoes the predictor on one decoded row in place; returns whether the
/// row's samples are now big-endian.
fn undo_predictor(row: &mut [u8], s: &Samples) -> Result<bool, LzwFail> {
    Ok(match s.predictor {
        1 => s.big_endian,
        2 => {
            horizontal(row, s.bps, s.cspp, s.big_endian);
            s.big_endian
        }
        3 if s.format == 3 => {
            floating_point(row, s.bps, s.cspp);
            true
        }
        p => return Err(LzwFail::Unsupported(format!("predictor {p}"))),
    })
}

/// Copies band 1 of the first `data_w` pixels of a row (`be`: its samples
/// are big-endian) into `out` at pixel `dst_row`, native-endian.
fn copy_band1(row: &[u8], be: bool, s: &Samples, out: &mut [u8], dst_row: usize, data_w: usize) {
    let (bps, cspp) = (s.bps, s.cspp);
    for c in 0..data_w {
        let s = &row[c * cspp * bps..c * cspp * bps + bps];
        let d = &mut out[(dst_row + c) * bps..(dst_row + c + 1) * bps];
        // Store native-endian.
        if be == cfg!(target_endian = "big") {
            d.copy_from_slice(s);
        } else {
            for (di, si) in d.iter_mut().zip(s.iter().rev()) {
                *di = *si;
            }
        }
    }
}

/// Decodes one LZW chunk into exactly `out.len()` bytes (a missing end code
/// is accepted; data beyond what is needed is ignored).
fn decode_lzw(src: &[u8], out: &mut [u8]) -> Result<(), String> {
    // Old-style (pre-TIFF 6, LSB-first, no early change) streams start with
    // the clear code 256 written LSB first.
    let mut d = if src.len() >= 2 && src[0] == 0 && src[1] & 1 == 1 {
        LzwDecoder::new(BitOrder::Lsb, 8)
    } else {
        LzwDecoder::with_tiff_size_switch(BitOrder::Msb, 8)
    };
    let mut inp = src;
    let mut filled = 0;
    while filled < out.len() {
        let r = d.decode_bytes(inp, &mut out[filled..]);
        inp = &inp[r.consumed_in..];
        filled += r.consumed_out;
        match r.status {
            Ok(LzwStatus::Ok) if r.consumed_in > 0 || r.consumed_out > 0 => {}
            Ok(_) => break,
            Err(e) => return Err(format!("invalid LZW data ({e})")),
        }
    }
    if filled < out.len() {
        return Err(format!("LZW data ends after {filled} of {} bytes (truncated file?)", out.len()));
    }
    Ok(())
}

/// Undoes predictor 2 (horizontal differencing) on one row in place.
fn horizontal(row: &mut [u8], bps: usize, spp: usize, big_endian: bool) {
    let stride = bps * spp;
    let read = |b: &[u8]| -> u64 {
        let mut v = 0u64;
        if big_endian {
            for &x in b {
                v = (v << 8) | x as u64;
            }
        } else {
            for &x in b.iter().rev() {
                v = (v << 8) | x as u64;
            }
        }
        v
    };
    let write = |b: &mut [u8], mut v: u64| {
        if big_endian {
            for x in b.iter_mut().rev() {
                *x = v as u8;
                v >>= 8;
            }
        } else {
            for x in b.iter_mut() {
                *x = v as u8;
                v >>= 8;
            }
        }
    };
    let mut i = stride;
    while i + bps <= row.len() {
        let prev = read(&row[i - stride..i - stride + bps]);
        let cur = read(&row[i..i + bps]);
        write(&mut row[i..i + bps], cur.wrapping_add(prev));
        i += bps;
    }
}

/// Undoes predictor 3 (floating point) on one row in place; the result is
/// big-endian.
fn floating_point(row: &mut [u8], bps: usize, spp: usize) {
    for i in spp..row.len() {
        row[i] = row[i].wrapping_add(row[i - spp]);
    }
    let n = row.len() / bps;
    let tmp = row.to_vec();
    for k in 0..n {
        for j in 0..bps {
            row[k * bps + j] = tmp[j * n + k];
        }
    }
}

/// Native-endian bytes to the typed decoding result.
fn typed(b: Vec<u8>, format: u16, bits: u16) -> Result<DecodingResult, LzwFail> {
    macro_rules! conv {
        ($t:ty, $n:expr, $variant:ident) => {
            DecodingResult::$variant(
                b.chunks_exact($n).map(|c| <$t>::from_ne_bytes(c.try_into().unwrap_or([0; $n]))).collect(),
            )
        };
    }
    Ok(match (format, bits) {
        (1, 8) => DecodingResult::U8(b),
        (2, 8) => DecodingResult::I8(b.into_iter().map(|x| x as i8).collect()),
        (1, 16) => conv!(u16, 2, U16),
        (2, 16) => conv!(i16, 2, I16),
        (1, 32) => conv!(u32, 4, U32),
        (2, 32) => conv!(i32, 4, I32),
        (3, 32) => conv!(f32, 4, F32),
        (3, 64) => conv!(f64, 8, F64),
        (f, b) => {
            return Err(LzwFail::Unsupported(format!("SampleFormat {f} with {b} bits per sample in an LZW file")))
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The floating-point predictor's encoder (TIFF Technical Note 3).
    fn fp_encode(values: &[f32], spp: usize) -> Vec<u8> {
        let n = values.len();
        let mut planes = vec![0u8; n * 4];
        for (k, v) in values.iter().enumerate() {
            for (j, b) in v.to_be_bytes().iter().enumerate() {
                planes[j * n + k] = *b;
            }
        }
        for i in (spp..planes.len()).rev() {
            planes[i] = planes[i].wrapping_sub(planes[i - spp]);
        }
        planes
    }

    #[test]
    fn floating_point_predictor() {
        let values: Vec<f32> = (0..30).map(|i| (i as f32 * 0.7).sin() * 1000.0).collect();
        for spp in [1, 2, 3] {
            let mut row = fp_encode(&values, spp);
            floating_point(&mut row, 4, spp);
            let got: Vec<f32> = row.chunks_exact(4).map(|c| f32::from_be_bytes([c[0], c[1], c[2], c[3]])).collect();
            assert_eq!(got, values, "spp {spp}");
        }
    }

    #[test]
    fn horizontal_predictor() {
        // 16-bit little-endian, 2 samples per pixel.
        let values: [u16; 8] = [1, 60000, 3, 2, 65535, 7, 0, 0];
        let mut enc = values;
        for i in (2..8).rev() {
            enc[i] = enc[i].wrapping_sub(enc[i - 2]);
        }
        for be in [false, true] {
            let mut row: Vec<u8> =
                enc.iter().flat_map(|v| if be { v.to_be_bytes() } else { v.to_le_bytes() }).collect();
            horizontal(&mut row, 2, 2, be);
            let got: Vec<u16> = row
                .chunks_exact(2)
                .map(|c| if be { u16::from_be_bytes([c[0], c[1]]) } else { u16::from_le_bytes([c[0], c[1]]) })
                .collect();
            assert_eq!(got, values);
        }
    }

    #[test]
    fn lzw_round_trip_and_truncation() {
        let data: Vec<u8> = (0..5000u32).map(|i| (i * i % 251) as u8).collect();
        let enc = weezl::encode::Encoder::with_tiff_size_switch(BitOrder::Msb, 8).encode(&data).unwrap();
        let mut out = vec![0u8; data.len()];
        decode_lzw(&enc, &mut out).unwrap();
        assert_eq!(out, data);
        // Asking for less than the stream holds is fine.
        let mut short = vec![0u8; 100];
        decode_lzw(&enc, &mut short).unwrap();
        assert_eq!(short, data[..100]);
        // A truncated stream is an error, not a panic.
        let mut out = vec![0u8; data.len()];
        assert!(decode_lzw(&enc[..enc.len() / 2], &mut out).is_err());
        assert!(decode_lzw(&[], &mut out).is_err());
    }
}
