//! Unsorted MDF4 data groups sorted in memory: one channel group per data group, every
//! block of the file kept.
//!
//! Contract: [`sort`] takes a file whose data groups each hold one `##DT` block
//! ([`crate::mdf_data::flatten_data`] ran first) and, for every data group that
//! interleaves several channel groups by record id (what loggers such as CANedge write),
//! splits its records by id:
//! - each fixed-length channel group gets its records, without the id, in a new `##DT`
//!   block and a data group of its own (the first keeps the original one), in the file's
//!   order, so group numbers are those asammdf gives;
//! - a variable-length signal data channel group (`cg_flags` bit 0) becomes one `##SD`
//!   block of its records (each a 4-byte length and the bytes), and the channels that
//!   pointed at it point at that block; it is no longer listed as a group;
//! - channels, their compositions (bus-logging structures), names and conversions are not
//!   touched, so they read as before.
//!
//! A record whose id no channel group has, or that runs past the block, is an error that
//! says where. A file with no unsorted group comes back unchanged.

use std::collections::HashMap;

use crate::mdf_data::{block, record_layouts, set_link, u32_at, HEADER};

/// Why an unsorted data group could not be sorted.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("unsorted data group at {group:#x}: {why}")]
pub struct SortError {
    pub group: u64,
    pub why: String,
}

/// One channel group of an unsorted data group.
struct Member {
    addr: u64,
    record_id: u64,
    /// Fixed record length (data and invalidation bytes); `None` for variable length.
    length: Option<usize>,
    records: Vec<u8>,
}

/// The data groups of the file, in order.
fn data_groups(bytes: &[u8]) -> Vec<u64> {
    let mut out = Vec::new();
    let mut next = block(bytes, 64)
        .and_then(|(_, _, l)| l.first().copied())
        .unwrap_or(0);
    while next != 0 && out.len() < 1 << 16 && !out.contains(&next) {
        out.push(next);
        next = block(bytes, next)
            .and_then(|(_, _, l)| l.first().copied())
            .unwrap_or(0);
    }
    out
}

/// The channel groups of the data group at `group`, with their record layout.
fn members(bytes: &[u8], group: u64) -> Vec<Member> {
    let first = block(bytes, group)
        .and_then(|(_, _, l)| l.get(1).copied())
        .unwrap_or(0);
    record_layouts(bytes, first)
        .into_iter()
        .map(|r| Member {
            addr: r.group,
            record_id: r.record_id,
            length: r.length,
            records: Vec::new(),
        })
        .collect()
}

/// The file with every unsorted data group split into sorted ones.
pub fn sort(mut bytes: Vec<u8>) -> Result<Vec<u8>, SortError> {
    for group in data_groups(&bytes) {
        let id_len = usize::from(
            bytes
                .get(group as usize + HEADER + 32)
                .copied()
                .unwrap_or(0),
        );
        let mut members = members(&bytes, group);
        if id_len == 0 || members.len() < 2 {
            continue;
        }
        let data = block(&bytes, group)
            .and_then(|(_, _, l)| l.get(2).copied())
            .unwrap_or(0);
        split_records(&bytes, group, data, id_len, &mut members)?;
        bytes = rebuild(bytes, group, &members);
    }
    Ok(bytes)
}

/// Each member's records, out of the data block at `data`.
fn split_records(
    bytes: &[u8],
    group: u64,
    data: u64,
    id_len: usize,
    members: &mut [Member],
) -> Result<(), SortError> {
    let fail = |why: String| SortError { group, why };
    let Some((id, length, _)) = block(bytes, data) else {
        return Ok(()); // no data: every group is empty
    };
    if id != b"DT" {
        return Err(fail(format!("its data at {data:#x} is not one ##DT block")));
    }
    let by_id: HashMap<u64, usize> = members
        .iter()
        .enumerate()
        .map(|(i, m)| (m.record_id, i))
        .collect();
    let (mut pos, end) = (data as usize + HEADER, data as usize + length);
    while pos < end {
        let id = bytes
            .get(pos..pos + id_len)
            .map(|b| {
                b.iter()
                    .rev()
                    .fold(0u64, |acc, &x| (acc << 8) | u64::from(x))
            })
            .ok_or_else(|| fail(format!("a record id at {pos:#x} is cut off")))?;
        let &m = by_id.get(&id).ok_or_else(|| {
            fail(format!(
                "a record at {pos:#x} has id {id}, which no channel group has"
            ))
        })?;
        let start = pos + id_len;
        let length = match members[m].length {
            Some(n) => n,
            None => u32_at(bytes, start).map_or(usize::MAX, |n| 4 + n as usize),
        };
        let record = start
            .checked_add(length)
            .filter(|&e| e <= end)
            .and_then(|e| bytes.get(start..e))
            .ok_or_else(|| fail(format!("the record at {pos:#x} runs past its block")))?;
        members[m].records.extend_from_slice(record);
        pos = start + length;
    }
    Ok(())
}

/// The data group's members, each fixed-length one in a data group of its own and each
/// variable-length one as signal data of the channels that use it.
fn rebuild(mut bytes: Vec<u8>, group: u64, members: &[Member]) -> Vec<u8> {
    let after = block(&bytes, group)
        .and_then(|(_, _, l)| l.first().copied())
        .unwrap_or(0);
    let group_length = block(&bytes, group).map_or(64, |(_, n, _)| n);
    let template = bytes[group as usize..group as usize + group_length].to_vec();
    // Signal data first: the channels that point at a VLSD group point at its block.
    let mut moved = HashMap::new();
    for m in members.iter().filter(|m| m.length.is_none()) {
        let at = crate::mdf_data::append_block(&mut bytes, *b"SD", &m.records);
        moved.insert(m.addr, at);
    }
    for m in members.iter().filter(|m| m.length.is_some()) {
        for channel in crate::mdf_data::channels_of_group(&bytes, m.addr) {
            let target = block(&bytes, channel).and_then(|(_, _, l)| l.get(5).copied());
            if let Some(&sd) = target.and_then(|t| moved.get(&t)) {
                set_link(&mut bytes, channel, 5, sd);
            }
        }
    }
    let mut previous = None;
    for m in members.iter().filter(|m| m.length.is_some()) {
        let dt = crate::mdf_data::append_block(&mut bytes, *b"DT", &m.records);
        let dg = match previous {
            None => group,
            Some(_) => {
                bytes.resize(bytes.len().div_ceil(8) * 8, 0);
                let at = bytes.len() as u64;
                bytes.extend_from_slice(&template);
                set_link(&mut bytes, at, 3, 0); // the comment stays with the first
                at
            }
        };
        if let Some(p) = previous {
            set_link(&mut bytes, p, 0, dg);
        }
        set_link(&mut bytes, dg, 1, m.addr);
        set_link(&mut bytes, dg, 2, dt);
        set_link(&mut bytes, m.addr, 0, 0);
        bytes[dg as usize + HEADER + 32] = 0; // no record ids any more
        previous = Some(dg);
    }
    if let Some(last) = previous {
        set_link(&mut bytes, last, 0, after);
    }
    bytes
}
