//! Chosen channels of an MDF4 file, read through a [`Source`] without holding the file:
//! how a 1 GB, 500-channel measurement opens with ten channels in memory.
//!
//! Contract:
//! - [`Catalogue::open`] reads the file's metadata only: every block reachable from the
//!   header except data (`DT DZ DL HL SD RD RV RI DV DI LD`) and attachments, copied into a
//!   small in-memory MDF4 (the skeleton) with its links relocated. [`Catalogue::stub`]
//!   lists the channels as [`crate::mdf::read_mdf`] puts them in its table (names, units,
//!   order, the time base first), without a sample.
//! - [`Catalogue::read`] gives the table [`crate::mdf::read_mdf`] gives, restricted to the
//!   channels named (and the time base), value for value; the others are listed in
//!   [`Table::unread`]. Each data group holding one is read once, in pieces of at most
//!   4 MB (a `##DZ` block whole); each wanted channel's bytes (with the record's
//!   invalidation bytes) are gathered into a column of their own, decoded by `mf4-rs` from
//!   a one-channel MDF4 made of the skeleton and that column, and dropped. Memory holds the
//!   decoded channels, the raw columns not yet decoded, and the skeleton.
//! - Only plain files are read so: finalised MDF 4.x, every data group sorted, fixed-length
//!   records, masters of fixed length (or virtual), no remote master. For another MDF4
//!   file [`Catalogue::open`] gives [`Opened::Whole`] with the reason, and [`Opened::Other`]
//!   for a file that is no finalised MDF4 at all. Of a plain file, the channels of fixed
//!   length (or virtual) with no composition and no signal data are read alone;
//!   [`Catalogue::unreadable`] says why others are not. Where a channel cannot be read
//!   alone, the caller reads the file whole ([`crate::mdf::read_mdf`]).
//! - Errors ([`LogError::Mdf`], saying where): a block outside the file or cut off, a read
//!   that fails, a data block of the wrong kind or one that does not inflate, a channel
//!   group counting more records than the file can hold or than its data holds.

use std::collections::{HashMap, HashSet};

use mf4_rs::api::mdf::MDF;

use crate::error::LogError;
use crate::mdf_data::{append_block, block, checked_header, set_link, u64_at, HEADER};
use crate::source::Source;
use crate::table::{Channel, Table, UnreadChannel, Values};

/// Block kinds that hold data, not metadata: left out of the skeleton, their links zeroed.
const DATA_KINDS: [&[u8; 2]; 12] = [
    b"DT", b"DZ", b"DL", b"HL", b"SD", b"RD", b"RV", b"RI", b"DV", b"DI", b"LD", b"AT",
];
/// The largest metadata block read (an XML comment, a text table, a data list).
const MAX_METADATA_BLOCK: u64 = 16 << 20;
/// The largest skeleton: more metadata than this is not a plain measurement.
const MAX_SKELETON: usize = 64 << 20;
/// The largest piece of a `##DT` block read at once.
const PIECE: u64 = 4 << 20;
/// The largest `##DZ` block (read whole, then inflated).
const MAX_COMPRESSED_BLOCK: u64 = 256 << 20;
/// The most decoded bytes one read may give (8 a sample): a wasm32 page has 4 GB.
pub const MAX_DECODED_BYTES: u64 = 1 << 30;

/// What [`Catalogue::open`] found.
pub enum Opened {
    /// A plain file: its channels can be read one by one.
    Selectable(Box<Catalogue>),
    /// A plain MDF4 file cannot be read so, for this reason: it must be read whole.
    Whole(&'static str),
    /// Not a finalised MDF 4 file (CSV, a CAN trace, MDF 3, an unfinalised MDF4).
    Other,
}

/// A plain MDF4 file's metadata: its channels, where their bytes lie in each record.
pub struct Catalogue {
    file: String,
    skeleton: Vec<u8>,
    groups: Vec<Group>,
    /// The table's columns after its time base, in its order.
    columns: Vec<Column>,
    /// The group whose master is the table's time base.
    base: usize,
}

/// One channel group with a master (one sorted data group) of a plain file.
struct Group {
    /// Its data and channel group blocks in the skeleton.
    dg: u64,
    cg: u64,
    master: Field,
    master_name: String,
    /// Its data link in the file.
    data: u64,
    records: u64,
    record_id: usize,
    data_bytes: usize,
    invalidation_bytes: usize,
}

impl Group {
    fn record(&self) -> usize {
        self.record_id + self.data_bytes + self.invalidation_bytes
    }
}

/// A channel's place in its group's records: its block in the skeleton, its first byte
/// after the record id, and how many bytes it spans (0 for a virtual channel).
#[derive(Clone, Copy)]
struct Field {
    cn: u64,
    offset: usize,
    span: usize,
}

struct Column {
    group: usize,
    field: Field,
    name: String,
    unit: String,
    /// Why the channel cannot be read alone, if it cannot.
    why: Option<&'static str>,
}

fn mdf_error(file: &str, message: impl Into<String>) -> LogError {
    LogError::Mdf {
        file: file.to_string(),
        message: message.into(),
    }
}

/// The links of the block at `addr` of `bytes` (a block the skeleton holds).
fn links(bytes: &[u8], addr: u64) -> Vec<u64> {
    block(bytes, addr).map_or_else(Vec::new, |(_, _, l)| l)
}

/// Where the data section of the block at `addr` starts.
fn data_at(bytes: &[u8], addr: u64) -> usize {
    addr as usize + HEADER + 8 * links(bytes, addr).len()
}

/// The blocks chained from `first` by their link `next`, at most `cap`.
fn chain(bytes: &[u8], first: u64, next: usize, cap: usize) -> Vec<u64> {
    let mut out = Vec::new();
    let mut seen = HashSet::new();
    let mut at = first;
    while at != 0 && seen.insert(at) && out.len() < cap {
        out.push(at);
        at = links(bytes, at).get(next).copied().unwrap_or(0);
    }
    out
}

impl Catalogue {
    /// Reads a file's metadata through `source`; `file` names it in errors.
    pub fn open(source: &dyn Source, file: &str) -> Result<Opened, LogError> {
        if source.size() < 64 {
            return Ok(Opened::Other);
        }
        let id = source
            .read_at(0, 64)
            .map_err(|e| mdf_error(file, e.to_string()))?;
        if !id.starts_with(b"MDF     ") || u16::from_le_bytes([id[28], id[29]]) < 400 {
            return Ok(Opened::Other);
        }
        let skeleton = match Skeleton::read(source, id, file)? {
            Ok(s) => s,
            Err(why) => return Ok(Opened::Whole(why)),
        };
        Ok(match skeleton.catalogue(file)? {
            Ok(c) => Opened::Selectable(Box::new(c)),
            Err(why) => Opened::Whole(why),
        })
    }

    /// The table's channels, with no samples: what a mapping chooses from.
    pub fn stub(&self) -> Table {
        let time = &self.groups[self.base].master_name;
        let mut channels = vec![Channel::number(time.clone(), "s", Vec::new())];
        channels.extend(
            (self.columns.iter())
                .map(|c| Channel::number(c.name.clone(), c.unit.clone(), Vec::new())),
        );
        Table {
            channels,
            time_base: Some(0),
            ..Table::default()
        }
    }

    /// Why the channels `names` names cannot be read one by one, if one of them cannot:
    /// then the file is read whole.
    pub fn unreadable(&self, names: &[String]) -> Option<&'static str> {
        (self.columns.iter())
            .filter(|c| names.iter().any(|n| n.eq_ignore_ascii_case(&c.name)))
            .find_map(|c| c.why)
    }

    /// The table with the time base and the channels `names` names (compared without
    /// regard to ASCII case), read through `source`, the file [`Catalogue::open`] read.
    pub fn read(&self, source: &dyn Source, names: &[String]) -> Result<Table, LogError> {
        let wanted: Vec<bool> = (self.columns.iter())
            .map(|c| names.iter().any(|n| n.eq_ignore_ascii_case(&c.name)))
            .collect();
        if let Some(why) = self.unreadable(names) {
            return Err(mdf_error(
                &self.file,
                format!("a channel cannot be read alone: {why}"),
            ));
        }
        let rows = self.groups[self.base].records;
        let count = 1 + wanted.iter().filter(|&&w| w).count() as u64;
        if rows.saturating_mul(8).saturating_mul(count) > MAX_DECODED_BYTES {
            return Err(mdf_error(
                &self.file,
                format!(
                    "{count} channels of {rows} samples are more than {} MB decoded; \
                     map fewer channels",
                    MAX_DECODED_BYTES >> 20
                ),
            ));
        }
        // The base group first: the others are resampled onto its time.
        let order =
            std::iter::once(self.base).chain((0..self.groups.len()).filter(|&g| g != self.base));
        let mut time = Vec::new();
        let mut read: HashMap<usize, Channel> = HashMap::new();
        for g in order {
            let columns: Vec<usize> = (0..self.columns.len())
                .filter(|&c| wanted[c] && self.columns[c].group == g)
                .collect();
            if columns.is_empty() && g != self.base {
                continue;
            }
            let group = &self.groups[g];
            let mut fields = vec![group.master];
            fields.extend(columns.iter().map(|&c| self.columns[c].field));
            let mut raw = gather(source, group, &fields, &self.file)?.into_iter();
            let master = raw.next().unwrap_or_default();
            let group_time = (self.decode(group, group.master, master)?.master)
                .map(|(_, t)| t)
                .unwrap_or_default();
            for (&c, column) in columns.iter().zip(raw) {
                let decoded = self.decode(group, self.columns[c].field, column)?;
                let Some(mut channel) = decoded.channels.into_iter().next() else {
                    continue;
                };
                if g != self.base {
                    if let Values::Number(v) = &channel.values {
                        channel.values =
                            Values::Number(crate::mdf::resample(&group_time, v, &time));
                    }
                }
                read.insert(c, channel);
            }
            if g == self.base {
                time = group_time;
            }
        }
        if time.is_empty() {
            return Err(LogError::HeaderOnly {
                file: self.file.clone(),
            });
        }
        let mut channels = vec![Channel::number(
            self.groups[self.base].master_name.clone(),
            "s",
            time,
        )];
        let mut unread = Vec::new();
        for (c, column) in self.columns.iter().enumerate() {
            match read.remove(&c) {
                Some(channel) => channels.push(channel),
                None => unread.push(UnreadChannel {
                    name: column.name.clone(),
                    unit: column.unit.clone(),
                    position: c + 1, // after the time base
                }),
            }
        }
        Ok(Table {
            channels,
            time_base: Some(0),
            notes: Vec::new(),
            unread,
        })
    }

    /// One channel of `group` decoded by `mf4-rs` from its raw `column` (its bytes and the
    /// invalidation bytes of each record): a one-group, one-channel MDF4 of the skeleton.
    fn decode(
        &self,
        group: &Group,
        field: Field,
        column: Vec<u8>,
    ) -> Result<crate::mdf::Group, LogError> {
        let mut tiny = self.skeleton.clone();
        let per_record = (field.span + group.invalidation_bytes).max(1);
        set_link(&mut tiny, 64, 0, group.dg); // the header's first data group
        set_link(&mut tiny, group.dg, 0, 0);
        set_link(&mut tiny, group.dg, 1, group.cg);
        let dg_data = data_at(&tiny, group.dg);
        tiny[dg_data] = 0; // no record id
        set_link(&mut tiny, group.cg, 0, 0);
        set_link(&mut tiny, group.cg, 1, field.cn);
        let cg_data = data_at(&tiny, group.cg);
        let records = (column.len() / per_record) as u64;
        tiny[cg_data + 8..cg_data + 16].copy_from_slice(&records.to_le_bytes());
        let data_bytes = (per_record - group.invalidation_bytes) as u32;
        tiny[cg_data + 24..cg_data + 28].copy_from_slice(&data_bytes.to_le_bytes());
        set_link(&mut tiny, field.cn, 0, 0);
        let cn_data = data_at(&tiny, field.cn);
        tiny[cn_data + 4..cn_data + 8].copy_from_slice(&0u32.to_le_bytes());
        let at = append_block(&mut tiny, *b"DT", &column);
        drop(column);
        set_link(&mut tiny, group.dg, 2, at);
        let mdf = MDF::from_bytes(tiny).map_err(|e| mdf_error(&self.file, e.to_string()))?;
        let groups = mdf.channel_groups();
        let one = groups
            .first()
            .ok_or_else(|| mdf_error(&self.file, "a channel group could not be read again"))?;
        crate::mdf::read_group(one, &self.file)
    }
}

/// The raw columns of `fields` of `group`'s records, each field's bytes followed by the
/// record's invalidation bytes (one zero byte where both are none), read in one pass.
fn gather(
    source: &dyn Source,
    group: &Group,
    fields: &[Field],
    file: &str,
) -> Result<Vec<Vec<u8>>, LogError> {
    let records =
        usize::try_from(group.records).map_err(|_| mdf_error(file, "too many records"))?;
    let mut sink = Gatherer {
        group,
        fields,
        columns: fields
            .iter()
            // Reserved up to what the file could hold: a damaged count must not ask for more.
            .map(|f| {
                Vec::with_capacity(
                    (records.saturating_mul((f.span + group.invalidation_bytes).max(1)))
                        .min(usize::try_from(source.size()).unwrap_or(usize::MAX)),
                )
            })
            .collect(),
        carry: Vec::new(),
        taken: 0,
        records: group.records,
    };
    if group.record() == 0 {
        for _ in 0..records {
            sink.take_record(&[]);
        }
    } else {
        pieces(source, group.data, 0, &mut sink, file)?;
    }
    if sink.taken < group.records {
        return Err(mdf_error(
            file,
            format!(
                "a channel group counts {} records; its data holds {}",
                group.records, sink.taken
            ),
        ));
    }
    Ok(sink.columns)
}

/// Splits a data group's byte stream into records (a record may straddle two blocks) and
/// appends each field's bytes to its column.
struct Gatherer<'a> {
    group: &'a Group,
    fields: &'a [Field],
    columns: Vec<Vec<u8>>,
    carry: Vec<u8>,
    taken: u64,
    records: u64,
}

impl Gatherer<'_> {
    fn full(&self) -> bool {
        self.taken >= self.records
    }

    fn push(&mut self, mut chunk: &[u8]) {
        let record = self.group.record();
        if !self.carry.is_empty() {
            let n = (record - self.carry.len()).min(chunk.len());
            self.carry.extend_from_slice(&chunk[..n]);
            chunk = &chunk[n..];
            if self.carry.len() < record {
                return;
            }
            let whole = std::mem::take(&mut self.carry);
            self.take_record(&whole);
        }
        let mut records = chunk.chunks_exact(record);
        for r in records.by_ref() {
            if self.full() {
                return;
            }
            self.take_record(r);
        }
        if !self.full() {
            self.carry.extend_from_slice(records.remainder());
        }
    }

    fn take_record(&mut self, record: &[u8]) {
        if self.full() {
            return;
        }
        let g = self.group;
        let invalidation = g.record_id + g.data_bytes..g.record();
        for (column, f) in self.columns.iter_mut().zip(self.fields) {
            let at = g.record_id + f.offset;
            column.extend_from_slice(&record[at..at + f.span]);
            column.extend_from_slice(&record[invalidation.clone()]);
            if f.span + g.invalidation_bytes == 0 {
                column.push(0);
            }
        }
        self.taken += 1;
    }
}

/// A block's header read through `source`: its kind, length and link count, checked to
/// lie inside the file.
fn header(source: &dyn Source, addr: u64, file: &str) -> Result<([u8; 2], u64, u64), LogError> {
    let head = source.read_at(addr, HEADER).ok();
    checked_header(addr, head.as_deref(), source.size()).map_err(|e| mdf_error(file, e))
}

/// Feeds the records of the data at `addr` (a `##DT`, a `##DZ`, or a list of them) to
/// `sink`, in order, until it is full.
fn pieces(
    source: &dyn Source,
    addr: u64,
    depth: usize,
    sink: &mut Gatherer<'_>,
    file: &str,
) -> Result<(), LogError> {
    if addr == 0 || sink.full() {
        return Ok(());
    }
    let wrong = |why: &str| mdf_error(file, format!("the data block at {addr:#x} {why}"));
    if depth > 3 {
        return Err(wrong("nests data lists too deep"));
    }
    let read = |at: u64, len: u64| {
        let len = usize::try_from(len).map_err(|_| wrong("is too long"))?;
        source
            .read_at(at, len)
            .map_err(|e| mdf_error(file, e.to_string()))
    };
    let (kind, length, link_count) = header(source, addr, file)?;
    let body = addr + HEADER as u64 + 8 * link_count;
    let body_length = length - HEADER as u64 - 8 * link_count;
    match &kind {
        b"DT" => {
            let mut at = 0;
            while at < body_length && !sink.full() {
                let n = PIECE.min(body_length - at);
                sink.push(&read(body + at, n)?);
                at += n;
            }
        }
        b"DZ" => {
            if length > MAX_COMPRESSED_BLOCK {
                return Err(wrong("is a compressed block over 256 MB"));
            }
            let bytes = read(body, body_length)?;
            let limit = usize::try_from(MAX_DECODED_BYTES).unwrap_or(usize::MAX);
            let mut plain = Vec::new();
            crate::mdf_data::inflate(&bytes, *b"DT", limit, &mut plain).map_err(wrong)?;
            sink.push(&plain);
        }
        b"DL" | b"HL" => {
            let mut list = addr;
            let mut lists = 0;
            while list != 0 && !sink.full() {
                lists += 1;
                let (kind_here, length, _) = header(source, list, file)?;
                if lists > 1 << 20 || length > MAX_METADATA_BLOCK || kind_here != kind {
                    return Err(wrong("starts a data list that cannot be followed"));
                }
                let whole = read(list, length)?;
                let count = u64_at(&whole, 16).unwrap_or(0) as usize;
                let links: Vec<u64> = (0..count)
                    .filter_map(|i| u64_at(&whole, HEADER + 8 * i))
                    .collect();
                if kind == *b"HL" {
                    // A header list's first link is its data list.
                    return pieces(
                        source,
                        links.first().copied().unwrap_or(0),
                        depth + 1,
                        sink,
                        file,
                    );
                }
                for &piece in links.iter().skip(1) {
                    pieces(source, piece, depth + 1, sink, file)?;
                }
                list = links.first().copied().unwrap_or(0);
            }
        }
        _ => {
            return Err(wrong(
                "is not a data block, a compressed block or a data list",
            ))
        }
    }
    Ok(())
}

/// A plain file's metadata blocks copied into a small MDF4, links relocated.
struct Skeleton {
    bytes: Vec<u8>,
    /// Each data group's (skeleton address) data link in the file.
    data: HashMap<u64, u64>,
    /// The channels (skeleton addresses) whose signal-data link was set.
    with_data: HashSet<u64>,
}

impl Skeleton {
    /// Every metadata block reachable from the header, read through `source`; `id` is the
    /// identification block. `Err(why)` inside: the file is not plain.
    fn read(
        source: &dyn Source,
        id: Vec<u8>,
        file: &str,
    ) -> Result<Result<Skeleton, &'static str>, LogError> {
        let mut bytes = id;
        let mut placed: HashMap<u64, u64> = HashMap::new();
        let mut skipped = HashSet::new();
        // The header first: it must lie right after the identification block, at 64.
        let mut pending = vec![64u64];
        while let Some(addr) = pending.pop() {
            if addr == 0 || placed.contains_key(&addr) || skipped.contains(&addr) {
                continue;
            }
            let (kind, length, link_count) = header(source, addr, file)?;
            if DATA_KINDS.contains(&&kind) {
                skipped.insert(addr);
                continue;
            }
            if length > MAX_METADATA_BLOCK {
                return Ok(Err("a metadata block is over 16 MB"));
            }
            let block = source
                .read_at(addr, length as usize)
                .map_err(|e| mdf_error(file, e.to_string()))?;
            bytes.resize(bytes.len().div_ceil(8) * 8, 0);
            placed.insert(addr, bytes.len() as u64);
            bytes.extend_from_slice(&block);
            if bytes.len() > MAX_SKELETON {
                return Ok(Err("its metadata is over 64 MB"));
            }
            pending.extend((0..link_count as usize).filter_map(|i| u64_at(&block, HEADER + 8 * i)));
        }
        let mut data = HashMap::new();
        let mut with_data = HashSet::new();
        for &new in placed.values() {
            let at = new as usize;
            let kind = [bytes[at + 2], bytes[at + 3]];
            let link_count = u64_at(&bytes, at + 16).unwrap_or(0) as usize;
            for i in 0..link_count {
                let old = u64_at(&bytes, at + HEADER + 8 * i).unwrap_or(0);
                if kind == *b"DG" && i == 2 {
                    data.insert(new, old);
                }
                if kind == *b"CN" && i == 5 && old != 0 {
                    with_data.insert(new);
                }
                set_link(&mut bytes, new, i, placed.get(&old).copied().unwrap_or(0));
            }
        }
        Ok(Ok(Skeleton {
            bytes: crate::mdf::as_version_4_10(bytes),
            data,
            with_data,
        }))
    }

    /// The catalogue of a skeleton; `Err(why)` inside: the file is not plain.
    fn catalogue(self, file: &str) -> Result<Result<Catalogue, &'static str>, LogError> {
        let bytes = &self.bytes;
        // Each channel group's data group, and how many channel groups each data group has.
        let mut data_group_of = HashMap::new();
        for dg in chain(
            bytes,
            links(bytes, 64).first().copied().unwrap_or(0),
            0,
            1 << 16,
        ) {
            let groups = chain(
                bytes,
                links(bytes, dg).get(1).copied().unwrap_or(0),
                0,
                1 << 16,
            );
            if groups.len() > 1 {
                return Ok(Err("a data group holds several channel groups (unsorted)"));
            }
            data_group_of.extend(groups.into_iter().map(|cg| (cg, dg)));
        }
        let mdf =
            MDF::from_bytes(self.bytes.clone()).map_err(|e| mdf_error(file, e.to_string()))?;
        let mut groups = Vec::new();
        let mut columns: Vec<Column> = Vec::new();
        for g in mdf.channel_groups() {
            let raw = g.raw_channel_group();
            let cg = &raw.block;
            let Some(&dg) = data_group_of.get(&raw.addr) else {
                return Ok(Err("a channel group is not where its data group links"));
            };
            if cg.flags & 1 != 0 {
                return Ok(Err("a channel group has records of variable length"));
            }
            let cns = chain(bytes, cg.first_ch_addr, 0, 1 << 20);
            if cns.len() != raw.raw_channels.len() {
                return Ok(Err("a channel list is not one chain"));
            }
            let record_id = usize::from(g.raw_data_group().block.record_id_len);
            let (data_bytes, invalidation_bytes) = (
                cg.samples_byte_nr as usize,
                cg.invalidation_bytes_nr as usize,
            );
            let mut master = None;
            let mut here = Vec::new();
            for ((&cn, rc), channel) in cns.iter().zip(&raw.raw_channels).zip(g.channels()) {
                let b = &rc.block;
                let span = if matches!(b.channel_type, 3 | 6) {
                    0
                } else {
                    (u64::from(b.bit_offset) + u64::from(b.bit_count)).div_ceil(8) as usize
                };
                let field = Field {
                    cn,
                    offset: b.byte_offset as usize,
                    span,
                };
                let why = if !matches!(b.channel_type, 0 | 2 | 3 | 4 | 6) {
                    Some("a channel is of variable length")
                } else if b.component_addr != 0 {
                    Some("a channel is composed of others (a structure or an array)")
                } else if self.with_data.contains(&cn) {
                    Some("a channel keeps its values in signal data")
                } else if field.offset + span > data_bytes {
                    Some("a channel lies outside its record")
                } else {
                    None
                };
                let name = channel.name().map_err(|e| mdf_error(file, e.to_string()))?;
                if matches!(b.channel_type, 2 | 3) {
                    if let Some(why) = why {
                        return Ok(Err(why));
                    }
                    if master.is_none() {
                        master = Some((field, name.unwrap_or_else(|| "time".into())));
                    }
                    continue;
                }
                let name = name.unwrap_or_default();
                if name.is_empty() {
                    continue;
                }
                let unit = channel.unit().map_err(|e| mdf_error(file, e.to_string()))?;
                here.push((field, name, unit.unwrap_or_default(), why));
            }
            let Some((master, master_name)) = master else {
                if cg.master_cg_addr != 0 {
                    return Ok(Err("a channel group takes its master from another"));
                }
                continue; // no time: the table does not use it
            };
            let index = groups.len();
            groups.push(Group {
                dg,
                cg: raw.addr,
                master,
                master_name,
                data: self.data.get(&dg).copied().unwrap_or(0),
                records: cg.cycles_nr,
                record_id,
                data_bytes,
                invalidation_bytes,
            });
            for (field, name, unit, why) in here {
                columns.push(Column {
                    group: index,
                    field,
                    name,
                    unit,
                    why,
                });
            }
        }
        let base = (groups.iter().enumerate())
            .max_by_key(|(i, g)| (g.records, std::cmp::Reverse(*i)))
            .map(|(i, _)| i)
            .ok_or_else(|| LogError::NoTimeMaster {
                file: file.to_string(),
            })?;
        // As the whole table: a name already taken (without regard to case) is passed over,
        // the base's master first.
        let mut taken = vec![groups[base].master_name.clone()];
        columns.retain(|c| {
            let new = !taken.iter().any(|t| t.eq_ignore_ascii_case(&c.name));
            if new {
                taken.push(c.name.clone());
            }
            new
        });
        Ok(Ok(Catalogue {
            file: file.to_string(),
            skeleton: self.bytes,
            groups,
            columns,
            base,
        }))
    }
}
