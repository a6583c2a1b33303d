//! ASAM MDF4 (`.mf4`) logs, read from bytes with the `mf4-rs` crate (so it runs in wasm).
//!
//! Contract:
//! - [`is_mdf`] recognises the identification block (`"MDF     "` in the first 8 bytes).
//! - [`read_mdf`] gives a [`Table`]: its first channel is the time base, named as the
//!   file's master channel, then every numeric channel of every channel group, with its
//!   unit and with the file's conversions (linear, formula, tables) applied by `mf4-rs`.
//!   Invalid samples are NaN. A value-to-text conversion whose every result is a text
//!   makes a text channel (its samples' texts).
//! - The time base is the master of the group with the most records. Channels of other
//!   groups are resampled onto it by linear interpolation (NaN outside their own time
//!   range); a channel name that appears in two groups is taken from the first.
//! - Each data group's records are first joined into one uncompressed block
//!   ([`crate::mdf_data`]: data lists, `##DZ` compression, records straddling blocks).
//!   Unsorted files (several channel groups in one data group, told apart by record ids)
//!   are then rewritten in memory as column-oriented MDF 4.2 by `mf4-rs`, which reads
//!   them. The data joined and inflated is held to the log readers' size limit. An MDF
//!   4.00 file is read as the 4.10 file it also is; MDF 3.x by [`crate::mdf3`].
//! - Before `mf4-rs` parses anything, every block reachable from the header is checked to
//!   lie inside the file with its links; damaged links are an error, not a crash.
//! - A data list that names one data block twice is refused: each mention would be read
//!   and held again (a 0.5 MB file could ask for gigabytes).
//! - An algebraic conversion is parsed once per channel; one that does not parse is an
//!   error naming the channel ([`LogError::MdfFormula`]), never raw values read as
//!   physical ones.
//! - A channel group that claims more records than the file's bytes can hold is refused
//!   as corrupt before any sample is decoded (a damaged count would otherwise ask for
//!   terabytes of memory).
//! - Errors: a truncated or corrupt file ([`LogError::Mdf`]), no channel group with a
//!   master channel ([`LogError::NoTimeMaster`]).

use mf4_rs::api::channel::Channel as MdfChannel;
use mf4_rs::api::channel_group::ChannelGroup;
use mf4_rs::api::mdf::MDF;
use mf4_rs::blocks::conversion::{ConversionBlock, ConversionType};
use mf4_rs::error::MdfError;
use mf4_rs::parsing::decoder::DecodedValue;
use mf4_rs::parsing::raw_channel::RawChannel;
use roadid_can::{Database, DbcError, Frames};

use crate::error::LogError;
use crate::table::{Channel, Table, Values};

/// Does `bytes` start like an MDF file (finalised or not)?
pub fn is_mdf(bytes: &[u8]) -> bool {
    bytes.starts_with(b"MDF     ") || crate::mdf_finalise::is_unfinalised(bytes)
}

fn mdf_error(file: &str, e: MdfError) -> LogError {
    LogError::Mdf {
        file: file.to_string(),
        message: e.to_string(),
    }
}

/// One channel group of a file: its time axis (the master channel, if it has one), named
/// as in the file, and its numeric channels.
pub struct Group {
    pub master: Option<(String, Vec<f64>)>,
    pub channels: Vec<Channel>,
    /// For a raw bus-logging group, its structure's name (`CAN_DataFrame`): its channels
    /// are frame fields, not signals.
    pub bus: Option<String>,
    /// A bus group's data frames, when it has them.
    pub frames: Option<Frames>,
}

/// A group claiming more records than the file has bytes for is corrupt: refuse it
/// before `mf4-rs` allocates room for them.
fn check_record_count(group: &ChannelGroup<'_>, file: &str) -> Result<(), LogError> {
    let cg = &group.raw_channel_group().block;
    let record = u64::from(group.raw_data_group().block.record_id_len)
        + u64::from(cg.samples_byte_nr)
        + u64::from(cg.invalidation_bytes_nr);
    let room = group.mmap().len() as u64 / record.max(1);
    if cg.cycles_nr > room {
        return Err(LogError::Mdf {
            file: file.to_string(),
            message: format!(
                "a channel group claims {} records of {record} bytes, more than the file's {} bytes hold",
                cg.cycles_nr,
                group.mmap().len()
            ),
        });
    }
    Ok(())
}

pub(crate) fn read_group(group: &ChannelGroup<'_>, file: &str) -> Result<Group, LogError> {
    check_record_count(group, file)?;
    let master = match group.master_channel() {
        Some(m) => {
            let name = m.name().map_err(|e| mdf_error(file, e))?;
            let time_s = m.values_as_f64().map_err(|e| mdf_error(file, e))?;
            Some((name.unwrap_or_else(|| "time".into()), time_s))
        }
        None => None,
    };
    let records = group.raw_channel_group().block.cycles_nr;
    let mut channels = Vec::new();
    let (mut bus, mut frames) = (None, None);
    for channel in group.channels() {
        let block = channel.block();
        if matches!(block.channel_type, 2 | 3) {
            continue; // the master itself
        }
        let name = channel
            .name()
            .map_err(|e| mdf_error(file, e))?
            .unwrap_or_default();
        let unit = channel
            .unit()
            .map_err(|e| mdf_error(file, e))?
            .unwrap_or_default();
        let conversion = channel.conversion().map_err(|e| mdf_error(file, e))?;
        if let Some(texts) = texts(&channel, conversion.as_ref(), file)? {
            if !name.is_empty() && texts.len() as u64 == records {
                channels.push(Channel::text(name, texts));
            }
            continue;
        }
        let values = match formula(conversion, &name, file)? {
            Some(convert) => raw_values(group, &channel)
                .map_err(|e| mdf_error(file, e))?
                .into_iter()
                .map(convert)
                .collect(),
            None => channel.values_as_f64().map_err(|e| mdf_error(file, e))?,
        };
        if name.is_empty() || values.len() as u64 != records {
            continue;
        }
        let structure = crate::bus::structure(&channel, &name, group.mmap(), file)?;
        channels.push(Channel::number(name, unit, values));
        if let Some(structure) = structure {
            channels.extend(crate::bus::fields(group, &structure, file)?);
            if structure.carries_signals() {
                let time = master.as_ref().map_or(&[][..], |m| m.1.as_slice());
                frames = Some(crate::bus::frames(group, &structure, time, file)?);
            }
            bus = Some(structure.name);
        }
    }
    Ok(Group {
        master,
        channels,
        bus,
        frames,
    })
}

/// A channel whose value-to-text conversion gives every sample a text (a road, a gear
/// state), as those texts (empty where a sample is invalid); `None` for any other channel,
/// and for a value-to-text conversion that also gives numbers (text and scale).
fn texts(
    channel: &MdfChannel<'_>,
    conversion: Option<&ConversionBlock>,
    file: &str,
) -> Result<Option<Vec<String>>, LogError> {
    if !conversion.is_some_and(|c| c.cc_type == ConversionType::ValueToText) {
        return Ok(None);
    }
    let values = channel.values().map_err(|e| mdf_error(file, e))?;
    Ok(values
        .into_iter()
        .map(|v| match v {
            Some(DecodedValue::String(text)) => Some(text),
            None => Some(String::new()),
            Some(_) => None,
        })
        .collect())
}

/// A parsed conversion: raw value to physical value.
type Conversion = Box<dyn Fn(f64) -> f64>;

/// A channel's algebraic conversion (a text formula in `X`), parsed once: `None` for any
/// other conversion, an error naming the channel for a formula that does not parse.
/// (`mf4-rs` parses it again for every sample and, where it does not parse, silently
/// returns the raw value.)
fn formula(
    conversion: Option<ConversionBlock>,
    name: &str,
    file: &str,
) -> Result<Option<Conversion>, LogError> {
    let Some(text) = conversion
        .filter(|c| c.cc_type == ConversionType::Algebraic)
        .and_then(|c| c.formula)
    else {
        return Ok(None);
    };
    // Files converted from MDF 3 name the variable X1, as asammdf and mf4-rs accept.
    let parsed = text
        .replace("X1", "X")
        .parse::<meval::Expr>()
        .and_then(|expr| expr.bind("X"));
    match parsed {
        Ok(f) => Ok(Some(Box::new(f))),
        Err(e) => Err(LogError::MdfFormula {
            file: file.to_string(),
            channel: name.to_string(),
            formula: text,
            message: e.to_string(),
        }),
    }
}

/// A channel's raw values (before its conversion), NaN where invalid.
fn raw_values(group: &ChannelGroup<'_>, channel: &MdfChannel<'_>) -> Result<Vec<f64>, MdfError> {
    let mut raw = RawChannel {
        block: channel.block().clone(),
    };
    raw.block.conversion = None;
    MdfChannel::new(
        &raw.block,
        group.raw_data_group(),
        group.raw_channel_group(),
        &raw,
        group.mmap(),
    )
    .values_as_f64()
}

/// `values` sampled at `from` times, linearly interpolated at `to` times.
pub(crate) fn resample(from: &[f64], values: &[f64], to: &[f64]) -> Vec<f64> {
    let mut k = 0;
    to.iter()
        .map(|&t| {
            if from.is_empty() || t < from[0] || t > from[from.len() - 1] {
                return f64::NAN;
            }
            // At a sample time, that sample itself (w = 0), not its neighbour's
            // interpolation to w = 1, which may round differently.
            while k + 1 < from.len() && from[k + 1] <= t {
                k += 1;
            }
            match (from.get(k), from.get(k + 1)) {
                (Some(&t0), Some(&t1)) if t1 > t0 => {
                    let w = (t - t0) / (t1 - t0);
                    values[k] + w * (values[k + 1] - values[k])
                }
                _ => values[k],
            }
        })
        .collect()
}

/// Every block reachable from the header must lie inside the file, with its links.
///
/// `mf4-rs` follows links without checking all of them (a damaged link can make it index
/// out of bounds, which in wasm aborts the app), so the block graph is walked once here
/// first: headers and link tables only, O(blocks).
fn check_block_graph(bytes: &[u8]) -> Result<(), String> {
    use crate::mdf_data::HEADER;
    let read_u64 = |at: usize| crate::mdf_data::u64_at(bytes, at);
    let mut pending = vec![64u64]; // the HD block follows the 64-byte ID block
    let mut seen = std::collections::HashSet::new();
    let mut listed = std::collections::HashSet::new();
    while let Some(addr) = pending.pop() {
        if addr == 0 || !seen.insert(addr) {
            continue;
        }
        let at = usize::try_from(addr).ok();
        let head = at.and_then(|at| bytes.get(at..at.checked_add(HEADER)?));
        let (kind, _, links) = crate::mdf_data::checked_header(addr, head, bytes.len() as u64)?;
        let at = at.unwrap_or_default(); // the header read there
        let is_list = kind == *b"DL";
        for i in 0..links as usize {
            let Some(link) = read_u64(at + HEADER + 8 * i) else {
                continue;
            };
            // A data list's links after the first (the next list) are its data blocks,
            // each of which a valid file lists once: one listed twice would be read (and
            // held in memory) once per mention.
            if is_list && i > 0 && link != 0 && !listed.insert(link) {
                return Err(format!(
                    "data list at {addr:#x} names the data block at {link:#x} again; \
                     a data block is listed once"
                ));
            }
            pending.push(link);
        }
    }
    // Distinct listed blocks may still overlap in a crafted file: together they must fit
    // in it, or their data would be held more than once.
    let listed_bytes = listed
        .iter()
        .filter_map(|&at| read_u64(usize::try_from(at).ok()?.checked_add(8)?))
        .fold(0u64, u64::saturating_add);
    if listed_bytes > bytes.len() as u64 {
        return Err(format!(
            "the data lists name {listed_bytes} bytes of data blocks, more than the file's {}",
            bytes.len()
        ));
    }
    Ok(())
}

/// Every channel group of an MDF4 file, in the file's order, each with its master and
/// numeric channels as read (not resampled), then, when `databases` are given, one group
/// per message decoded from the bus frames. `file` names the source in error messages.
pub fn read_groups(
    bytes: Vec<u8>,
    file: &str,
    databases: &[Database],
) -> Result<Vec<Group>, LogError> {
    with_decoded(read_file_groups(bytes, file)?, databases)
}

/// `groups` followed by the messages `databases` decode from their bus frames (none
/// without databases).
pub(crate) fn with_decoded(
    mut groups: Vec<Group>,
    databases: &[Database],
) -> Result<Vec<Group>, LogError> {
    if !databases.is_empty() {
        let decoded = decoded_groups(&groups, databases)?;
        groups.extend(decoded);
    }
    Ok(groups)
}

fn read_file_groups(bytes: Vec<u8>, file: &str) -> Result<Vec<Group>, LogError> {
    crate::csv_log::check_size(bytes.len() as u64, file)?;
    let unreadable = |message: String| LogError::Mdf {
        file: file.to_string(),
        message,
    };
    if version(&bytes) < 400 {
        return crate::mdf3::read_groups(&bytes, file);
    }
    check_block_graph(&bytes).map_err(&unreadable)?;
    let bytes = if crate::mdf_finalise::is_unfinalised(&bytes) {
        crate::mdf_finalise::finalise(bytes).map_err(|e| unreadable(e.to_string()))?
    } else {
        bytes
    };
    let bytes = crate::mdf_data::flatten_data(bytes, crate::csv_log::MAX_LOG_BYTES as usize)
        .map_err(|e| unreadable(e.to_string()))?;
    let bytes =
        crate::mdf_sort::sort(as_version_4_10(bytes)).map_err(|e| unreadable(e.to_string()))?;
    let mdf = MDF::from_bytes(bytes).map_err(|e| mdf_error(file, e))?;
    mdf.channel_groups()
        .iter()
        .map(|g| read_group(g, file))
        .collect()
}

/// The bus groups' data frames, in time order, decoded with `databases`: one group per
/// message (and multiplex case), its master named `time`. An error when frames exist and
/// not one has an identifier the databases define.
fn decoded_groups(groups: &[Group], databases: &[Database]) -> Result<Vec<Group>, LogError> {
    let buses: Vec<&Frames> = groups.iter().filter_map(|g| g.frames.as_ref()).collect();
    let frames = match buses.as_slice() {
        [] => return Ok(Vec::new()),
        [one] => std::borrow::Cow::Borrowed(*one),
        many => std::borrow::Cow::Owned(merged(many)),
    };
    let decoding = roadid_can::decode(&frames, databases);
    if decoding.groups.is_empty() && !frames.is_empty() {
        let files: Vec<&str> = databases.iter().map(|d| d.file.as_str()).collect();
        return Err(DbcError::no_matching_frame(
            &files,
            decoding.undefined.keys().copied(),
            databases.iter().flat_map(Database::ids),
        )
        .into());
    }
    Ok(decoding
        .groups
        .into_iter()
        .map(|g| Group {
            master: Some(("time".to_string(), g.time_s)),
            channels: g
                .signals
                .into_iter()
                .map(|s| Channel::number(s.name, s.unit, s.values))
                .collect(),
            bus: None,
            frames: None,
        })
        .collect())
}

/// Several groups' frames as one stream in time order (stable: equal times keep their
/// groups' order).
fn merged(buses: &[&Frames]) -> Frames {
    let mut order: Vec<(usize, usize)> = buses
        .iter()
        .enumerate()
        .flat_map(|(b, f)| (0..f.len()).map(move |i| (b, i)))
        .collect();
    order.sort_by(|x, y| buses[x.0].time_s[x.1].total_cmp(&buses[y.0].time_s[y.1]));
    let mut out = Frames::with_capacity(order.len());
    for (b, i) in order {
        out.push(buses[b].time_s[i], buses[b].id[i], buses[b].payload(i));
    }
    out
}

/// The identification block's version number (`320` for 3.20, `410` for 4.10); 0 if the
/// file is too short to have one.
fn version(bytes: &[u8]) -> u16 {
    bytes
        .get(28..30)
        .map_or(0, |v| u16::from_le_bytes([v[0], v[1]]))
}

/// An MDF 4.00 file as 4.10, which `mf4-rs` reads: 4.10 gave meaning to fields 4.00 left
/// reserved (zero) and added blocks (`##DZ`, joined beforehand), but moved none of the
/// blocks' fields, so a 4.00 file is a valid 4.10 one.
pub(crate) fn as_version_4_10(mut bytes: Vec<u8>) -> Vec<u8> {
    if (400..410).contains(&version(&bytes)) {
        bytes[8..16].copy_from_slice(b"4.10    ");
        bytes[28..30].copy_from_slice(&410u16.to_le_bytes());
    }
    bytes
}

/// Parses an MDF4 log into one table on one time base. `file` names the source in error
/// messages.
pub fn read_mdf(bytes: Vec<u8>, file: &str, databases: &[Database]) -> Result<Table, LogError> {
    let notes = if crate::mdf_finalise::is_unfinalised(&bytes) {
        vec![crate::mdf_finalise::NOTE.to_string()]
    } else {
        Vec::new()
    };
    let groups = read_groups(bytes, file, databases)?;
    groups_table(groups, file, databases, notes)
}

/// Groups (an MDF file's, or a CAN trace's) as one table on one time base, as
/// [`read_mdf`] describes; `notes` are carried into it.
pub(crate) fn groups_table(
    groups: Vec<Group>,
    file: &str,
    databases: &[Database],
    mut notes: Vec<String>,
) -> Result<Table, LogError> {
    let raw_buses = bus_structures(&groups, databases);
    // Bus groups hold frames, not signals: they give no channel (and no time base).
    let timed: Vec<(String, Vec<f64>, Vec<Channel>)> = groups
        .into_iter()
        .filter(|g| g.bus.is_none())
        .filter_map(|g| g.master.map(|(name, time)| (name, time, g.channels)))
        .collect();
    if let Some(structures) = raw_buses {
        if timed.is_empty() {
            return Err(LogError::NeedsDbc {
                file: file.to_string(),
                structures,
            });
        }
        notes.push(format!(
            "raw bus frames ({structures}) are not decoded: a DBC file decodes them"
        ));
    }
    let base = timed
        .iter()
        .enumerate()
        .max_by_key(|(i, g)| (g.1.len(), std::cmp::Reverse(*i)))
        .map(|(i, _)| i)
        .ok_or_else(|| LogError::NoTimeMaster {
            file: file.to_string(),
        })?;
    let time = timed[base].1.clone();
    let mut channels = vec![Channel::number(timed[base].0.clone(), "s", time.clone())];
    for (i, (_, group_time, group_channels)) in timed.into_iter().enumerate() {
        for mut channel in group_channels {
            if channels
                .iter()
                .any(|c| c.name.eq_ignore_ascii_case(&channel.name))
            {
                continue;
            }
            if i != base {
                if let Values::Number(v) = &channel.values {
                    channel.values = Values::Number(resample(&group_time, v, &time));
                }
            }
            channels.push(channel);
        }
    }
    if time.is_empty() {
        return Err(LogError::HeaderOnly {
            file: file.to_string(),
        });
    }
    // The first channel is the base group's master, found by its type.
    Ok(Table {
        channels,
        time_base: Some(0),
        notes,
        unread: Vec::new(),
    })
}

/// A channel sampled on its own time axis, as a measurement library holds it (asammdf's
/// `Signal`): its name, unit, times \[s\] and values.
#[derive(Debug, Clone, PartialEq)]
pub struct Signal {
    pub name: String,
    pub unit: String,
    pub time_s: Vec<f64>,
    pub values: Vec<f64>,
}

/// Signals each on its own time axis as one table, as an MDF file's groups are
/// ([`read_mdf`]): on the time axis of the signal with the most samples, the others
/// interpolated onto it. A signal whose times and values differ in length is an error.
pub fn signals_table(signals: Vec<Signal>, file: &str) -> Result<Table, LogError> {
    let mut groups = Vec::with_capacity(signals.len());
    for s in signals {
        if s.time_s.len() != s.values.len() {
            return Err(LogError::Mdf {
                file: file.to_string(),
                message: format!(
                    "signal {:?} has {} times and {} values",
                    s.name,
                    s.time_s.len(),
                    s.values.len()
                ),
            });
        }
        groups.push(Group {
            master: Some(("time".to_string(), s.time_s)),
            channels: vec![Channel::number(s.name, s.unit, s.values)],
            bus: None,
            frames: None,
        });
    }
    groups_table(groups, file, &[], Vec::new())
}

/// The names of the bus structures with data frames that no database decodes, listed
/// for a person (`CAN_DataFrame in group 0`); `None` when there are none.
fn bus_structures(groups: &[Group], databases: &[Database]) -> Option<String> {
    if !databases.is_empty() {
        return None;
    }
    let raw: Vec<String> = groups
        .iter()
        .enumerate()
        .filter(|(_, g)| g.frames.as_ref().is_some_and(|f| !f.is_empty()))
        .filter_map(|(i, g)| Some(format!("{} in group {i}", g.bus.as_ref()?)))
        .collect();
    (!raw.is_empty()).then(|| raw.join(", "))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn resampling_by_hand() {
        let from = [0.0, 1.0, 2.0];
        let values = [0.0, 10.0, 30.0];
        let got = resample(&from, &values, &[-0.5, 0.0, 0.25, 1.5, 2.0, 2.5]);
        assert!(got[0].is_nan() && got[5].is_nan());
        assert_eq!(&got[1..5], &[0.0, 2.5, 20.0, 30.0]);
        // At its own sample times a signal is its samples, bit for bit (0.2 + (0.9 - 0.2)
        // is not 0.9 in f64).
        let (times, values) = ([0.1, 0.2, 0.3], [0.2, 0.9, 0.3]);
        assert_eq!(resample(&times, &values, &times), values);
    }

    #[test]
    fn text_and_garbage_are_not_mdf() {
        assert!(!is_mdf(b"time,vx\n"));
        assert!(matches!(
            read_mdf(b"MDF     4.10    garbage".to_vec(), "g.mf4", &[]),
            Err(LogError::Mdf { .. })
        ));
    }
}
