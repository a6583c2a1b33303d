//! The benchmark MDF4 files, shared by the native and the wasm benchmark: 20 channels of
//! 10 minutes at 1 kHz, as 8-byte floats.

pub const SECONDS: usize = 600;
pub const RATE_HZ: usize = 1000;

/// In one `##DT` block (roadid's writer): ≈ 101 MB.
pub fn big_mf4() -> Vec<u8> {
    use roadid_io::mdf_write::{write_mf4, Column, ColumnGroup};
    let n = SECONDS * RATE_HZ;
    let time_s: Vec<f64> = (0..n).map(|k| k as f64 / RATE_HZ as f64).collect();
    let columns = (0..20)
        .map(|c| Column {
            name: format!("ch{c:02}"),
            unit: "m/s".into(),
            values: time_s
                .iter()
                .map(|t| (t * (c + 1) as f64).sin() * 30.0)
                .collect(),
            ..Column::default()
        })
        .collect();
    write_mf4(&[ColumnGroup {
        name: "bench".into(),
        time_s,
        columns,
    }])
}

/// [`big_mf4`] with its `##DT` block replaced by a `##DZ` of the records transposed and
/// deflated (zip type 1), as asammdf and CANape compress: ≈ 40 MB.
pub fn big_mf4_dz() -> Vec<u8> {
    let mut bytes = big_mf4();
    let dt = bytes
        .windows(4)
        .rposition(|w| w == b"##DT")
        .expect("a ##DT block");
    let length = u64::from_le_bytes(bytes[dt + 8..dt + 16].try_into().unwrap()) as usize;
    let records = bytes[dt + 24..dt + length].to_vec();
    let record = 8 * 21;
    let rows = records.len() / record;
    let mut transposed = vec![0u8; records.len()];
    for r in 0..rows {
        for c in 0..record {
            transposed[c * rows + r] = records[r * record + c];
        }
    }
    let deflated = miniz_oxide::deflate::compress_to_vec_zlib(&transposed, 1);
    let mut dz = Vec::new();
    dz.extend_from_slice(b"##DZ\0\0\0\0");
    dz.extend_from_slice(&((24 + 24 + deflated.len()) as u64).to_le_bytes());
    dz.extend_from_slice(&0u64.to_le_bytes());
    dz.extend_from_slice(b"DT");
    dz.push(1); // transposed deflate
    dz.push(0);
    dz.extend_from_slice(&(record as u32).to_le_bytes());
    dz.extend_from_slice(&(records.len() as u64).to_le_bytes());
    dz.extend_from_slice(&(deflated.len() as u64).to_le_bytes());
    dz.extend_from_slice(&deflated);
    // The DZ goes where the DT was, then the data group (which followed it), linked to
    // it, and the header linked to the data group.
    let dg_at = dt + length.div_ceil(8) * 8;
    let mut dg = bytes[dg_at..dg_at + 64].to_vec();
    dg[24 + 16..24 + 24].copy_from_slice(&(dt as u64).to_le_bytes());
    bytes.truncate(dt);
    bytes.extend_from_slice(&dz);
    bytes.resize(bytes.len().div_ceil(8) * 8, 0);
    let new_dg = bytes.len() as u64;
    bytes.extend_from_slice(&dg);
    bytes[64 + 24..64 + 32].copy_from_slice(&new_dg.to_le_bytes());
    bytes
}
