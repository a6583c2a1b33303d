//! Each data group's records as one contiguous, uncompressed `##DT` block, made in memory
//! before `mf4-rs` reads the file.
//!
//! Contract:
//! - An MDF4 data group's records may be split over a data list (`##DL`, or `##HL` over
//!   lists), and any piece may be compressed (`##DZ`: deflate, or deflate of the records
//!   transposed byte-column by byte-column). The pieces are one byte stream: a record may
//!   straddle two blocks. `mf4-rs` reads each block alone and drops the straddling
//!   records, shifting every later one, and it reads no `##DZ` at all.
//! - [`flatten_data`] therefore joins, for every data group whose data is not a single
//!   `##DT` (nor a plain list of `##DT` blocks of whole records, which `mf4-rs` reads as
//!   it is), all of its pieces in order (inflated and transposed back as the file says)
//!   into one new `##DT` block appended to the file, and points the data group at it; and
//!   likewise each variable-length channel's signal data into one `##SD` block.
//!   Nothing else of the file changes, so its channels, conversions and names read as
//!   before.
//! - A piece that does not inflate to the length its block declares, a compressed block
//!   of another kind than records, or a block of an unknown kind where records are due is
//!   an error that says which block; the links themselves were checked before
//!   (`mdf::check_block_graph`).

use std::fmt;

/// The common block header: id, reserved, length, link count.
pub(crate) const HEADER: usize = 24;

/// Why a data group's records could not be joined.
#[derive(Debug, Clone, PartialEq)]
pub struct DataError {
    /// Where the block is in the file.
    pub at: u64,
    pub why: &'static str,
}

impl fmt::Display for DataError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "the data block at {:#x} {}", self.at, self.why)
    }
}

pub(crate) fn u64_at(bytes: &[u8], at: usize) -> Option<u64> {
    Some(u64::from_le_bytes(
        bytes.get(at..at.checked_add(8)?)?.try_into().ok()?,
    ))
}

pub(crate) fn u32_at(bytes: &[u8], at: usize) -> Option<u32> {
    Some(u32::from_le_bytes(
        bytes.get(at..at.checked_add(4)?)?.try_into().ok()?,
    ))
}

/// The block header `head` (its first [`HEADER`] bytes, `None` where the file has none
/// there) of the block at `addr` in a file of `size` bytes: its kind, length and link
/// count, checked to lie inside the file with its links. The error says which.
pub(crate) fn checked_header(
    addr: u64,
    head: Option<&[u8]>,
    size: u64,
) -> Result<([u8; 2], u64, u64), String> {
    let outside = || format!("link to {addr:#x}, which is not a block inside the file");
    let head = head.filter(|h| h.len() >= HEADER && h.starts_with(b"##"));
    let head = head.ok_or_else(outside)?;
    let (length, links) = (u64_at(head, 8).unwrap_or(0), u64_at(head, 16).unwrap_or(0));
    let fits = links
        .checked_mul(8)
        .and_then(|l| l.checked_add(HEADER as u64))
        .is_some_and(|need| need <= length)
        && addr.checked_add(length).is_some_and(|e| e <= size);
    if !fits {
        return Err(format!(
            "block at {addr:#x} claims {length} bytes and {links} links, past the end"
        ));
    }
    Ok(([head[2], head[3]], length, links))
}

/// Points link `index` of the block at `holder` to `to` (the block lies in the file).
pub(crate) fn set_link(bytes: &mut [u8], holder: u64, index: usize, to: u64) {
    let at = holder as usize + HEADER + 8 * index;
    bytes[at..at + 8].copy_from_slice(&to.to_le_bytes());
}

/// One channel group's records, as its block describes them.
pub(crate) struct RecordLayout {
    /// The channel group block's address.
    pub group: u64,
    pub record_id: u64,
    /// Where its record count lies in the file.
    pub cycles_at: usize,
    /// Data and invalidation bytes; `None` for a variable-length signal data group
    /// (`cg_flags` bit 0), whose records have a 4-byte length prefix.
    pub length: Option<usize>,
}

/// The channel groups chained from `first` (a data group's second link), in order, at
/// most 65 536.
pub(crate) fn record_layouts(bytes: &[u8], first: u64) -> Vec<RecordLayout> {
    let mut out = Vec::new();
    let mut group = first;
    while group != 0 && out.len() < 1 << 16 {
        let Some((_, _, links)) = block(bytes, group) else {
            break;
        };
        let data = group as usize + HEADER + 8 * links.len();
        let flags = bytes.get(data + 16).copied().unwrap_or(0);
        let length = u32_at(bytes, data + 24).zip(u32_at(bytes, data + 28));
        out.push(RecordLayout {
            group,
            record_id: u64_at(bytes, data).unwrap_or(0),
            cycles_at: data + 8,
            length: length
                .map(|(d, i)| d as usize + i as usize)
                .filter(|_| flags & 1 == 0),
        });
        group = links.first().copied().unwrap_or(0);
    }
    out
}

/// A block's id (`DT`, `DL`, …), length and links; `None` where no block is (a zero link).
pub(crate) fn block(bytes: &[u8], addr: u64) -> Option<(&[u8], usize, Vec<u64>)> {
    let at = usize::try_from(addr).ok().filter(|&a| a != 0)?;
    if bytes.get(at..at + 2)? != b"##" {
        return None;
    }
    let id = bytes.get(at + 2..at + 4)?;
    let length = usize::try_from(u64_at(bytes, at + 8)?).ok()?;
    // The links lie inside the block (the block graph was checked against the file).
    let links = usize::try_from(u64_at(bytes, at + 16)?).ok()?;
    let links = links.min(length.saturating_sub(HEADER) / 8);
    let links = (0..links)
        .map(|i| u64_at(bytes, at + HEADER + 8 * i))
        .collect::<Option<Vec<u64>>>()?;
    Some((id, length, links))
}

/// The file with every data group's records in one `##DT` block; unchanged (the same
/// vector) when each already is.
pub fn flatten_data(mut bytes: Vec<u8>, limit: usize) -> Result<Vec<u8>, DataError> {
    let mut groups = Vec::new();
    // The header block follows the 64-byte identification block; its first link is the
    // first data group, and each data group's first link the next.
    let mut next = block(&bytes, 64)
        .and_then(|(_, _, l)| l.first().copied())
        .unwrap_or(0);
    while next != 0 && groups.len() < 1 << 16 {
        let Some((_, _, links)) = block(&bytes, next) else {
            break;
        };
        groups.push((next, links.get(2).copied().unwrap_or(0)));
        next = links.first().copied().unwrap_or(0);
    }
    // (block holding the link, its link index, the kind its data must become).
    let mut joins = Vec::new();
    for &(group, data) in &groups {
        joins.push((group, 2, data, *b"DT"));
        // Variable-length channels keep their values in signal data (`##SD`), which may
        // be split and compressed the same way: the channel's sixth link.
        for channel in channels(&bytes, group) {
            let data = block(&bytes, channel).and_then(|(_, _, l)| l.get(5).copied());
            joins.push((channel, 5, data.unwrap_or(0), *b"SD"));
        }
    }
    let mut total = 0;
    for (holder, link, data, kind) in joins {
        let found = block(&bytes, data).map(|(id, ..)| [id[0], id[1]]);
        if data == 0 || found == Some(kind) || !matches!(found, Some(k) if JOINED.contains(&k)) {
            continue;
        }
        if kind == *b"DT" && whole_records(&bytes, holder, data) {
            continue; // `mf4-rs` reads a list of whole-record blocks as it is
        }
        let mut joined = Vec::new();
        pieces(&bytes, data, kind, limit.saturating_sub(total), &mut joined)?;
        total += joined.len();
        let at = append_block(&mut bytes, kind, &joined);
        set_link(&mut bytes, holder, link, at);
    }
    Ok(bytes)
}

/// Whether the data of the data group at `group` is a plain list (`##DL`, no compression)
/// of `##DT` blocks that each hold whole records of its one channel group: then no record
/// straddles two blocks and the list needs no joining (nor a copy of its data).
fn whole_records(bytes: &[u8], group: u64, data: u64) -> bool {
    let Some(record) = record_length(bytes, group) else {
        return false;
    };
    let mut list = data;
    let mut lists = 0;
    while list != 0 {
        let Some((b"DL", _, links)) = block(bytes, list) else {
            return false;
        };
        let whole = links.iter().skip(1).filter(|&&p| p != 0).all(|&piece| {
            matches!(block(bytes, piece), Some((b"DT", length, links))
                if links.is_empty() && (length - HEADER) % record == 0)
        });
        lists += 1;
        if !whole || lists > 1 << 20 {
            return false;
        }
        list = links.first().copied().unwrap_or(0);
    }
    true
}

/// The record length of a sorted data group's one channel group (no record id); `None`
/// for any other data group.
fn record_length(bytes: &[u8], group: u64) -> Option<usize> {
    let (_, _, links) = block(bytes, group)?;
    let record_id = *bytes.get(group as usize + HEADER + 8 * links.len())?;
    let layouts = record_layouts(bytes, *links.get(1)?);
    match layouts.as_slice() {
        [only] if record_id == 0 => only.length.filter(|&n| n > 0),
        _ => None,
    }
}

/// The kinds of block that are joined: lists and compressed blocks.
const JOINED: [[u8; 2]; 3] = [*b"DL", *b"HL", *b"DZ"];

/// The channel blocks of data group `group`: every channel group's channels, and the
/// channels they are composed of, each once.
fn channels(bytes: &[u8], group: u64) -> Vec<u64> {
    let link = |addr: u64, i: usize| block(bytes, addr).and_then(|(_, _, l)| l.get(i).copied());
    let mut out = Vec::new();
    let mut seen = std::collections::HashSet::new();
    let mut cg = link(group, 1).unwrap_or(0);
    while cg != 0 && seen.insert(cg) && out.len() < 1 << 20 {
        out.extend(channels_of_group(bytes, cg));
        cg = link(cg, 0).unwrap_or(0);
    }
    out
}

/// The channel blocks of the channel group at `group`, and the channels they are
/// composed of, each once.
pub(crate) fn channels_of_group(bytes: &[u8], group: u64) -> Vec<u64> {
    let link = |addr: u64, i: usize| block(bytes, addr).and_then(|(_, _, l)| l.get(i).copied());
    let mut out = Vec::new();
    let mut seen = std::collections::HashSet::new();
    let mut pending: Vec<u64> = link(group, 1).into_iter().collect();
    while let Some(cn) = pending.pop() {
        let is_channel = block(bytes, cn).is_some_and(|(id, ..)| id == b"CN");
        if cn == 0 || !is_channel || !seen.insert(cn) || out.len() >= 1 << 20 {
            continue;
        }
        out.push(cn);
        pending.extend(link(cn, 0)); // the next channel
        pending.extend(link(cn, 1)); // the channels it is composed of
    }
    out
}

/// Appends the records of the block at `addr` (a data block, a compressed one, or a list
/// of them) to `out`, at most `limit` bytes in all.
fn pieces(
    bytes: &[u8],
    addr: u64,
    kind: [u8; 2],
    limit: usize,
    out: &mut Vec<u8>,
) -> Result<(), DataError> {
    let error = |why| DataError { at: addr, why };
    let (id, length, links) = block(bytes, addr).ok_or(error("is cut off"))?;
    let at = addr as usize;
    let body = bytes
        .get(at + HEADER + 8 * links.len()..at + length)
        .ok_or(error("is cut off"))?;
    match id {
        id if id == kind => out.extend_from_slice(body),
        b"DZ" => inflate(body, kind, limit.saturating_sub(out.len()), out).map_err(error)?,
        b"DL" => {
            let mut list = Some(addr);
            let mut lists = 0;
            while let Some(l) = list.filter(|&l| l != 0) {
                lists += 1;
                if lists > 1 << 20 {
                    return Err(error("starts a chain of data lists that does not end"));
                }
                let (_, _, links) = block(bytes, l).ok_or(error("is cut off"))?;
                for &piece in links.iter().skip(1).filter(|&&p| p != 0) {
                    pieces(bytes, piece, kind, limit, out)?;
                }
                list = links.first().copied();
            }
        }
        b"HL" => {
            let first = links.first().copied().unwrap_or(0);
            if first != 0 {
                pieces(bytes, first, kind, limit, out)?;
            }
        }
        _ => {
            return Err(error(
                "is not of the kind its link wants, a list or a compressed block",
            ))
        }
    }
    if out.len() > limit {
        return Err(error("holds more data than the file may inflate to"));
    }
    Ok(())
}

/// A `##DZ` block's body inflated (and transposed back) onto `out`: its header is the
/// original block's kind, the zip type, the transposition's column count, and the
/// original and compressed lengths.
pub(crate) fn inflate(
    body: &[u8],
    kind: [u8; 2],
    limit: usize,
    out: &mut Vec<u8>,
) -> Result<(), &'static str> {
    let field = |from: usize, to: usize| body.get(from..to).ok_or("is cut off");
    let kind_found = field(0, 2)?;
    let zip_type = field(2, 3)?[0];
    let columns = u32::from_le_bytes(field(4, 8)?.try_into().map_err(|_| "is cut off")?);
    let original = u64::from_le_bytes(field(8, 16)?.try_into().map_err(|_| "is cut off")?);
    let compressed = u64::from_le_bytes(field(16, 24)?.try_into().map_err(|_| "is cut off")?);
    if kind_found != kind {
        return Err("compresses another kind of block than its link wants");
    }
    let original = usize::try_from(original).ok().filter(|&n| n <= limit);
    let original = original.ok_or("inflates to more than the file may hold")?;
    let data = usize::try_from(compressed)
        .ok()
        .and_then(|n| body.get(24..24 + n))
        .ok_or("is cut off")?;
    let plain = miniz_oxide::inflate::decompress_to_vec_zlib_with_limit(data, original)
        .map_err(|_| "does not inflate (a damaged compressed block)")?;
    if plain.len() != original {
        return Err("inflates to another length than it declares");
    }
    match zip_type {
        0 => out.extend_from_slice(&plain),
        1 => untranspose_onto(&plain, columns as usize, out),
        _ => return Err("uses a compression other than deflate"),
    }
    Ok(())
}

/// A transposed block's bytes (each byte column of the records in turn) written back
/// in record order onto the end of `out`; the bytes past the last whole record as they are.
fn untranspose_onto(data: &[u8], columns: usize, out: &mut Vec<u8>) {
    let start = out.len();
    out.resize(start + data.len(), 0);
    let target = &mut out[start..];
    if columns == 0 {
        target.copy_from_slice(data);
        return;
    }
    let rows = data.len() / columns;
    // Row by row: the records are written in order, each gathered from its columns.
    for (r, record) in target.chunks_exact_mut(columns).enumerate().take(rows) {
        for (c, byte) in record.iter_mut().enumerate() {
            *byte = data[c * rows + r];
        }
    }
    target[rows * columns..].copy_from_slice(&data[rows * columns..]);
}

/// Transposed data back in record order: the first `rows × columns` bytes were written
/// column by column (`columns` bytes a record); the rest stays as it is.
#[cfg(test)]
fn untranspose(data: &[u8], columns: usize) -> Vec<u8> {
    let mut out = Vec::new();
    untranspose_onto(data, columns, &mut out);
    out
}

/// Appends a block of `kind` (`DT`, `SD`) holding `data` (8-byte aligned, as blocks are)
/// and gives its address.
pub(crate) fn append_block(bytes: &mut Vec<u8>, kind: [u8; 2], data: &[u8]) -> u64 {
    bytes.resize(bytes.len().div_ceil(8) * 8, 0);
    let at = bytes.len() as u64;
    bytes.extend_from_slice(b"##");
    bytes.extend_from_slice(&kind);
    bytes.extend_from_slice(&[0; 4]);
    bytes.extend_from_slice(&((HEADER + data.len()) as u64).to_le_bytes());
    bytes.extend_from_slice(&0u64.to_le_bytes());
    bytes.extend_from_slice(data);
    at
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn transposed_bytes_come_back_in_record_order() {
        // Three records of two bytes (a1 a2, b1 b2, c1 c2) and one byte left over,
        // written column by column: a1 b1 c1 a2 b2 c2, then the rest.
        let transposed = [1, 3, 5, 2, 4, 6, 9];
        assert_eq!(untranspose(&transposed, 2), [1, 2, 3, 4, 5, 6, 9]);
        assert_eq!(untranspose(&transposed, 0), transposed);
    }

    /// A `##DZ` body: the header fields, then `data`.
    fn dz_body(zip_type: u8, columns: u32, original: usize, data: &[u8]) -> Vec<u8> {
        let mut body = b"DT".to_vec();
        body.extend([zip_type, 0]);
        body.extend(columns.to_le_bytes());
        body.extend((original as u64).to_le_bytes());
        body.extend((data.len() as u64).to_le_bytes());
        body.extend(data);
        body
    }

    #[test]
    fn compressed_records_inflate_and_damage_is_an_error() {
        let records: Vec<u8> = (0..200u8).collect();
        let zipped = miniz_oxide::deflate::compress_to_vec_zlib(&records, 6);
        let mut out = Vec::new();
        inflate(&dz_body(0, 0, 200, &zipped), *b"DT", 1000, &mut out).unwrap();
        assert_eq!(out, records);
        // Cut short, or declaring more than it holds: an error, not a guess.
        let mut out = Vec::new();
        let cut = &zipped[..zipped.len() / 2];
        let dt = *b"DT";
        assert!(inflate(&dz_body(0, 0, 200, cut), dt, 1000, &mut out).is_err());
        assert!(inflate(&dz_body(0, 0, 300, &zipped), dt, 1000, &mut out).is_err());
        assert!(inflate(&dz_body(0, 0, 200, &zipped), dt, 100, &mut out).is_err());
        assert!(inflate(&dz_body(2, 0, 200, &zipped), dt, 1000, &mut out).is_err());
        // Signal data where records are due: the file is inconsistent.
        assert!(inflate(&dz_body(0, 0, 200, &zipped), *b"SD", 1000, &mut out).is_err());
    }
}
