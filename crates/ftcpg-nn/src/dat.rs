//! NNEF tensor files (`.dat`): a 128-byte header, then the values little-endian. Only f32,
//! the one type our networks hold.

/// Magic number, version 1.0.
const MAGIC: [u8; 4] = [0x4e, 0xef, 1, 0];
const HEADER_BYTES: usize = 128;
const MAX_RANK: usize = 8;

fn u32_at(bytes: &[u8], at: usize) -> u32 {
    u32::from_le_bytes([bytes[at], bytes[at + 1], bytes[at + 2], bytes[at + 3]])
}

/// The shape and values of an f32 tensor file.
pub(crate) fn read_f32(bytes: &[u8]) -> Result<(Vec<usize>, Vec<f32>), String> {
    if bytes.len() < HEADER_BYTES || bytes[..2] != MAGIC[..2] {
        return Err("not an NNEF tensor file".into());
    }
    let rank = u32_at(bytes, 8) as usize;
    if rank > MAX_RANK {
        return Err(format!("tensor rank {rank} is over {MAX_RANK}"));
    }
    let shape: Vec<usize> = (0..rank)
        .map(|i| u32_at(bytes, 12 + 4 * i) as usize)
        .collect();
    let bits = u32_at(bytes, 44);
    let item_type = u16::from_le_bytes([bytes[48], bytes[49]]);
    let vendor = u16::from_le_bytes([bytes[50], bytes[51]]);
    if (item_type, vendor, bits) != (0, 0, 32) {
        return Err(format!(
            "only f32 tensors are supported (item type {item_type}, vendor {vendor}, {bits} bits)"
        ));
    }
    let len = shape
        .iter()
        .try_fold(1usize, |a, d| a.checked_mul(*d))
        .ok_or("tensor shape overflows")?;
    let data_bytes = u32_at(bytes, 4) as usize;
    let body = &bytes[HEADER_BYTES..];
    if len.checked_mul(4) != Some(data_bytes) || body.len() < data_bytes {
        return Err(format!(
            "tensor of shape {shape:?} needs {len} values, the file holds {} bytes",
            body.len()
        ));
    }
    let data = body[..data_bytes]
        .chunks_exact(4)
        .map(|c| f32::from_le_bytes([c[0], c[1], c[2], c[3]]))
        .collect();
    Ok((shape, data))
}

/// The tensor file of `data` with `shape`.
pub(crate) fn write_f32(data: &[f32], shape: &[usize]) -> Result<Vec<u8>, String> {
    if shape.len() > MAX_RANK || shape.iter().product::<usize>() != data.len() {
        return Err(format!("{} values do not fill shape {shape:?}", data.len()));
    }
    let too_big = |_| "tensor too big for an NNEF file".to_owned();
    let mut out = vec![0u8; HEADER_BYTES];
    out[..4].copy_from_slice(&MAGIC);
    let data_bytes = u32::try_from(data.len() * 4).map_err(too_big)?;
    out[4..8].copy_from_slice(&data_bytes.to_le_bytes());
    out[8..12].copy_from_slice(&(shape.len() as u32).to_le_bytes());
    for (i, d) in shape.iter().enumerate() {
        let d = u32::try_from(*d).map_err(too_big)?;
        out[12 + 4 * i..16 + 4 * i].copy_from_slice(&d.to_le_bytes());
    }
    out[44..48].copy_from_slice(&32u32.to_le_bytes());
    out.extend(data.iter().flat_map(|v| v.to_le_bytes()));
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tensors_round_trip_and_bad_files_are_refused() {
        let data = [1.0, -2.5, 3.25, 0.0, 5.0, 6.0];
        let file = write_f32(&data, &[2, 3]).unwrap();
        assert_eq!(read_f32(&file).unwrap(), (vec![2, 3], data.to_vec()));
        assert!(read_f32(&file[..100]).is_err());
        assert!(read_f32(&file[..file.len() - 4]).is_err());
        let mut f16 = file.clone();
        f16[44] = 16;
        assert!(read_f32(&f16).unwrap_err().contains("only f32"));
        assert!(write_f32(&data, &[4, 2]).is_err());
    }

    #[test]
    fn our_files_are_the_ones_tract_writes() {
        let data: Vec<f32> = (0..12).map(|i| i as f32 * 0.5 - 2.0).collect();
        let tensor = tract_nnef::prelude::Tensor::from_shape(&[3, 4], &data).unwrap();
        let mut theirs = Vec::new();
        tract_nnef::tensors::write_tensor(&mut theirs, &tensor).unwrap();
        assert_eq!(write_f32(&data, &[3, 4]).unwrap(), theirs);
    }
}
