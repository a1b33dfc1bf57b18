//! The two ways a document and its buffer become one file.
//!
//! GLB (glTF 2.0 §4.4): a 12-byte header (magic `glTF`, version 2, total length), then the JSON
//! chunk padded with spaces and the BIN chunk padded with zeros, each chunk's length a multiple
//! of 4 and preceded by its length and type. The buffer has no URI: it is the BIN chunk.

use crate::{Container, ExportError};
use base64::Engine as _;
use gltf_json::Root;

const GLB_MAGIC: &[u8; 4] = b"glTF";
const GLB_VERSION: u32 = 2;
const CHUNK_JSON: &[u8; 4] = b"JSON";
const CHUNK_BIN: &[u8; 4] = b"BIN\0";

pub(crate) fn pack(
    mut root: Root,
    binary: Vec<u8>,
    container: Container,
) -> Result<Vec<u8>, ExportError> {
    match container {
        Container::Embedded => {
            if let Some(buffer) = root.buffers.first_mut() {
                buffer.uri = Some(format!(
                    "data:application/octet-stream;base64,{}",
                    base64::engine::general_purpose::STANDARD.encode(&binary)
                ));
            }
            let mut text = root.to_vec_pretty()?;
            text.push(b'\n');
            Ok(text)
        }
        Container::Binary => glb(&root.to_vec()?, &binary),
    }
}

fn glb(json: &[u8], binary: &[u8]) -> Result<Vec<u8>, ExportError> {
    let json_length = json.len().next_multiple_of(4);
    let binary_length = binary.len().next_multiple_of(4);
    let total = 12 + 8 + json_length as u64 + 8 + binary_length as u64;
    let total_u32 = u32::try_from(total).map_err(|_| ExportError::TooLarge(total))?;
    let mut out = Vec::with_capacity(total as usize);
    out.extend_from_slice(GLB_MAGIC);
    out.extend_from_slice(&GLB_VERSION.to_le_bytes());
    out.extend_from_slice(&total_u32.to_le_bytes());
    chunk(&mut out, CHUNK_JSON, json, b' ');
    chunk(&mut out, CHUNK_BIN, binary, 0);
    Ok(out)
}

fn chunk(out: &mut Vec<u8>, kind: &[u8; 4], data: &[u8], pad: u8) {
    let padded = data.len().next_multiple_of(4);
    // Fits: the whole file's length was checked against u32 first.
    out.extend_from_slice(&(padded as u32).to_le_bytes());
    out.extend_from_slice(kind);
    out.extend_from_slice(data);
    out.resize(out.len() + padded - data.len(), pad);
}
