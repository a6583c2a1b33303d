//! Raw bus logging in MDF4 (ASAM MDF bus logging): CAN, CAN FD and LIN frames, as
//! CANedge, CANape, python-can and asammdf write them.
//!
//! Contract:
//! - A bus-logging group is one whose channel carries the bus-event flag (`cn_flags` bit
//!   10) and is a structure (`CAN_DataFrame`, `LIN_Frame`, `CAN_ErrorFrame`…): its
//!   fields are child channels (`CAN_DataFrame.ID`, `.IDE`, `.DLC`, `.DataLength`,
//!   `.DataBytes`, …). [`fields`] lists every numeric field as a channel named as asammdf
//!   names it, so `roadid channels` shows what the frames are.
//! - [`frames`] reads the data frames (`CAN_DataFrame`, `LIN_Frame`) of such a group: each
//!   frame's time (the group's master), identifier (29 bits with `IDE`, or bit 31 of `ID`
//!   set, is extended), and its first `DataLength` bytes of `DataBytes` (in the record,
//!   or variable-length in a signal-data block). Error and remote frames carry no
//!   signals and give none.
//! - A frame whose fields cannot be read is an error naming the file and field, never a
//!   frame of zeros.

use mf4_rs::api::channel::Channel as MdfChannel;
use mf4_rs::api::channel_group::ChannelGroup;
use mf4_rs::blocks::channel_block::ChannelBlock;
use mf4_rs::blocks::common::BlockParse;
use mf4_rs::error::MdfError;
use mf4_rs::parsing::decoder::DecodedValue;
use mf4_rs::parsing::raw_channel::RawChannel;
use roadid_can::{FrameId, Frames};

use crate::error::LogError;
use crate::table::Channel;

/// `cn_flags` bit 10: the channel is a bus event.
const BUS_EVENT: u32 = 1 << 10;

/// The structures whose frames carry signals.
const DATA_FRAMES: [&str; 2] = ["CAN_DataFrame", "LIN_Frame"];

/// A bus-logging structure of a channel group: its name and its fields' blocks.
pub struct BusStructure {
    pub name: String,
    children: Vec<ChannelBlock>,
}

impl BusStructure {
    /// Whether its frames are data frames (and so carry signals).
    pub fn carries_signals(&self) -> bool {
        DATA_FRAMES.contains(&self.name.as_str())
    }

    fn child(&self, field: &str) -> Option<&ChannelBlock> {
        self.children.iter().find(|c| {
            c.name
                .as_deref()
                .and_then(|n| n.rsplit('.').next())
                .is_some_and(|n| n == field)
        })
    }
}

fn mdf_error(file: &str, e: MdfError) -> LogError {
    LogError::Mdf {
        file: file.to_string(),
        message: e.to_string(),
    }
}

/// The bus structure of `channel`, if it is one: its children, read from the file.
pub fn structure(
    channel: &MdfChannel<'_>,
    name: &str,
    mmap: &[u8],
    file: &str,
) -> Result<Option<BusStructure>, LogError> {
    let block = channel.block();
    if block.flags & BUS_EVENT == 0 || block.component_addr == 0 {
        return Ok(None);
    }
    let mut children = Vec::new();
    let mut at = block.component_addr;
    while at != 0 && children.len() < 256 {
        let bytes = usize::try_from(at).ok().and_then(|a| mmap.get(a..));
        let Some(bytes) = bytes.filter(|b| b.starts_with(b"##CN")) else {
            // A composition of arrays (##CA) or a damaged link: not a bus structure.
            return Ok(None);
        };
        let mut child = ChannelBlock::from_bytes(bytes).map_err(|e| mdf_error(file, e))?;
        child.resolve_name(mmap).map_err(|e| mdf_error(file, e))?;
        child
            .resolve_conversion(mmap)
            .map_err(|e| mdf_error(file, e))?;
        at = child.next_ch_addr;
        children.push(child);
    }
    Ok(Some(BusStructure {
        name: name.to_string(),
        children,
    }))
}

fn child_channel<'a>(
    group: &'a ChannelGroup<'a>,
    block: &'a ChannelBlock,
    raw: &'a RawChannel,
) -> MdfChannel<'a> {
    MdfChannel::new(
        block,
        group.raw_data_group(),
        group.raw_channel_group(),
        raw,
        group.mmap(),
    )
}

/// The structure's numeric fields, one channel each, named `CAN_DataFrame.ID` and so on.
pub fn fields(
    group: &ChannelGroup<'_>,
    bus: &BusStructure,
    file: &str,
) -> Result<Vec<Channel>, LogError> {
    let mut out = Vec::new();
    for block in &bus.children {
        let raw = RawChannel {
            block: block.clone(),
        };
        let values = child_channel(group, block, &raw)
            .values_as_f64()
            .map_err(|e| mdf_error(file, e))?;
        let name = block.name.clone().unwrap_or_default();
        let name = if name.contains('.') {
            name
        } else {
            format!("{}.{name}", bus.name)
        };
        out.push(Channel::number(name, "", values));
    }
    Ok(out)
}

/// A field's values as integers; `None` when the structure has no such field.
fn integers(
    group: &ChannelGroup<'_>,
    bus: &BusStructure,
    field: &str,
    file: &str,
) -> Result<Option<Vec<f64>>, LogError> {
    let Some(block) = bus.child(field) else {
        return Ok(None);
    };
    let raw = RawChannel {
        block: block.clone(),
    };
    child_channel(group, block, &raw)
        .values_as_f64()
        .map(Some)
        .map_err(|e| mdf_error(file, e))
}

/// Each frame's payload bytes (all that the record or signal-data block holds).
fn payloads(
    group: &ChannelGroup<'_>,
    bus: &BusStructure,
    file: &str,
) -> Result<Vec<Vec<u8>>, LogError> {
    let missing = || LogError::Mdf {
        file: file.to_string(),
        message: format!("the bus structure {} has no DataBytes field", bus.name),
    };
    let block = bus.child("DataBytes").ok_or_else(missing)?;
    let raw = RawChannel {
        block: block.clone(),
    };
    let values = child_channel(group, block, &raw)
        .values()
        .map_err(|e| mdf_error(file, e))?;
    Ok(values
        .into_iter()
        .map(|v| match v {
            Some(DecodedValue::ByteArray(bytes)) => bytes,
            _ => Vec::new(),
        })
        .collect())
}

/// The data frames of a bus-logging group, on its master's times.
pub fn frames(
    group: &ChannelGroup<'_>,
    bus: &BusStructure,
    time_s: &[f64],
    file: &str,
) -> Result<Frames, LogError> {
    let ids = integers(group, bus, "ID", file)?.ok_or_else(|| LogError::Mdf {
        file: file.to_string(),
        message: format!("the bus structure {} has no ID field", bus.name),
    })?;
    let ide = integers(group, bus, "IDE", file)?;
    let length = integers(group, bus, "DataLength", file)?;
    let payloads = payloads(group, bus, file)?;
    let mut frames = Frames::with_capacity(ids.len());
    for (i, (&id, payload)) in ids.iter().zip(&payloads).enumerate() {
        let (Some(&t), true) = (time_s.get(i), id.is_finite()) else {
            continue;
        };
        let raw = id as u32;
        let extended = raw & 0x8000_0000 != 0 || ide.as_ref().is_some_and(|e| e[i] == 1.0);
        let id = FrameId {
            id: raw & 0x1FFF_FFFF,
            extended,
        };
        let n = length
            .as_ref()
            .and_then(|l| l.get(i))
            .filter(|l| l.is_finite())
            .map_or(payload.len(), |&l| (l as usize).min(payload.len()));
        frames.push(t, id, &payload[..n]);
    }
    Ok(frames)
}
