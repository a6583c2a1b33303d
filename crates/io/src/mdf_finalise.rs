//! Unfinalised MDF4 files (`UnFinMF ` instead of `MDF     `), finalised in memory as
//! asammdf does, from the data itself.
//!
//! Contract:
//! - A logger writes the blocks first and their counts only when it closes the file; a
//!   file whose logging stopped (a CANedge logger's, until it is closed) says which counts
//!   are stale in its identification block's flags. [`finalise`] makes such a file one
//!   that `mf4-rs` reads: the last data block's length becomes what the file holds, each
//!   channel group's record count is counted from the records themselves (each record's
//!   id, then its fixed length, or a length prefix for variable-length signal data), and
//!   the identification says `MDF     ` with no flags.
//! - A record cut off at the end of the file (logging stopped mid-write) is not counted.
//! - Finalising needs what asammdf needs: one data block per data group. A data group with
//!   an unknown record id, or whose data is not one `##DT`, is an error saying so.

use std::collections::HashMap;

use crate::mdf_data::{block, record_layouts, u32_at, u64_at, RecordLayout, HEADER};

/// The identification of an unfinalised file.
pub const UNFINALISED: &[u8; 8] = b"UnFinMF ";

/// What the log's summary says of a file that was finalised here.
pub const NOTE: &str = "the file was unfinalised (UnFinMF, a logger's that was not \
    closed): its record counts were taken from its data, as asammdf does";

/// Why an unfinalised file could not be finalised.
#[derive(Debug, Clone, PartialEq)]
pub struct FinaliseError(pub String);

impl std::fmt::Display for FinaliseError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "unfinalised file, and it cannot be finalised: {}",
            self.0
        )
    }
}

pub fn is_unfinalised(bytes: &[u8]) -> bool {
    bytes.starts_with(UNFINALISED)
}

/// A block's links and where its data section starts ([`crate::mdf_data`]'s reading of a
/// block).
fn links(bytes: &[u8], addr: u64) -> Option<(Vec<u64>, usize)> {
    let (_, _, links) = block(bytes, addr)?;
    let data = usize::try_from(addr).ok()? + HEADER + 8 * links.len();
    Some((links, data))
}

/// The file finalised: counts taken from the data, the identification made `MDF     `.
pub fn finalise(mut bytes: Vec<u8>) -> Result<Vec<u8>, FinaliseError> {
    let fail = |why: String| FinaliseError(why);
    let first = links(&bytes, 64)
        .and_then(|(l, _)| l.first().copied())
        .unwrap_or(0);
    let mut group = first;
    let mut groups = 0;
    while group != 0 {
        groups += 1;
        if groups > 1 << 16 {
            return Err(fail("the chain of data groups does not end".into()));
        }
        let (group_links, data_at) = links(&bytes, group)
            .ok_or_else(|| fail(format!("data group at {group:#x} is cut off")))?;
        let id_len = usize::from(*bytes.get(data_at).unwrap_or(&0));
        let records = records_of(&bytes, group_links.get(1).copied().unwrap_or(0));
        let data = group_links.get(2).copied().unwrap_or(0);
        if data != 0 {
            count_records(&mut bytes, data, id_len, &records)?;
        }
        group = group_links.first().copied().unwrap_or(0);
    }
    bytes[..8].copy_from_slice(b"MDF     ");
    // The standard and custom "unfinalised" flags.
    bytes[60..64].fill(0);
    Ok(bytes)
}

/// The channel groups of a data group, by record id.
fn records_of(bytes: &[u8], first: u64) -> HashMap<u64, RecordLayout> {
    record_layouts(bytes, first)
        .into_iter()
        .map(|r| (r.record_id, r))
        .collect()
}

/// Sets the data block's length to what the file holds, and each channel group's record
/// count to the records found in it.
fn count_records(
    bytes: &mut [u8],
    data: u64,
    id_len: usize,
    records: &HashMap<u64, RecordLayout>,
) -> Result<(), FinaliseError> {
    let at = usize::try_from(data).map_err(|_| FinaliseError("a data link past the end".into()))?;
    if bytes.get(at..at + 4) != Some(b"##DT") {
        return Err(FinaliseError(format!(
            "the data at {data:#x} is not one ##DT block"
        )));
    }
    // The last data block runs to the end of the file: its length was not written.
    let end = bytes.len();
    bytes[at + 8..at + 16].copy_from_slice(&((end - at) as u64).to_le_bytes());
    let mut counts: HashMap<u64, u64> = HashMap::new();
    let mut pos = at + HEADER;
    while pos + id_len <= end {
        let id = match id_len {
            0 => 0,
            1 => u64::from(bytes[pos]),
            2 => u64::from(u16::from_le_bytes([bytes[pos], bytes[pos + 1]])),
            4 => u64::from(u32_at(bytes, pos).unwrap_or(0)),
            _ => u64_at(bytes, pos).unwrap_or(0),
        };
        // A sorted data group (no record ids) holds one channel group, whatever its id.
        let only = (id_len == 0 && records.len() == 1)
            .then(|| records.values().next())
            .flatten();
        let record = only.or_else(|| records.get(&id)).ok_or_else(|| {
            FinaliseError(format!(
                "a record with id {id} at {pos:#x}, which no channel group has"
            ))
        })?;
        let length = match record.length {
            Some(n) => n,
            None => u32_at(bytes, pos + id_len).map_or(usize::MAX, |n| 4 + n as usize),
        };
        let Some(next) = (pos + id_len).checked_add(length).filter(|&n| n <= end) else {
            break; // cut off mid-record
        };
        *counts
            .entry(if only.is_some() { u64::MAX } else { id })
            .or_default() += 1;
        pos = next;
    }
    for (id, record) in records {
        let key = if id_len == 0 && records.len() == 1 {
            u64::MAX
        } else {
            *id
        };
        let n = counts.get(&key).copied().unwrap_or(0);
        bytes[record.cycles_at..record.cycles_at + 8].copy_from_slice(&n.to_le_bytes());
    }
    Ok(())
}
