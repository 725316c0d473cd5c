//! The GLB container: a 12-byte header, a JSON chunk padded with spaces, a BIN chunk padded
//! with zeros.

/// `glTF` as a little-endian u32.
pub const GLB_MAGIC: u32 = 0x4654_6C67;
/// Chunk type of the JSON chunk (`JSON`).
pub const CHUNK_JSON: u32 = 0x4E4F_534A;
/// Chunk type of the binary chunk (`BIN\0`).
pub const CHUNK_BIN: u32 = 0x004E_4942;

/// Appends one chunk, padded with `pad` to a multiple of 4 bytes.
fn chunk(out: &mut Vec<u8>, kind: u32, data: &[u8], pad: u8) {
    let padded = data.len().next_multiple_of(4);
    out.extend_from_slice(&(padded as u32).to_le_bytes());
    out.extend_from_slice(&kind.to_le_bytes());
    out.extend_from_slice(data);
    out.resize(out.len() + padded - data.len(), pad);
}

/// A GLB file of the given JSON text and binary buffer (the BIN chunk is left out when `bin`
/// is empty).
pub(crate) fn write(json: &[u8], bin: &[u8]) -> Vec<u8> {
    let mut out = Vec::with_capacity(12 + 8 + json.len() + 8 + bin.len() + 6);
    out.extend_from_slice(&GLB_MAGIC.to_le_bytes());
    out.extend_from_slice(&2u32.to_le_bytes());
    out.extend_from_slice(&0u32.to_le_bytes());
    chunk(&mut out, CHUNK_JSON, json, b' ');
    if !bin.is_empty() {
        chunk(&mut out, CHUNK_BIN, bin, 0);
    }
    let total = out.len() as u32;
    out[8..12].copy_from_slice(&total.to_le_bytes());
    out
}
