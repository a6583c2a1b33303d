//! Raw CAN frames written as an MDF 4.10 bus-logging file, laid out as a CANedge logger
//! lays out its sorted files.
//!
//! Contract: [`write_can_mf4`] writes one data group with one channel group (flagged a
//! bus event, its source a CAN bus) of 23-byte records: `Timestamp` (the master, f64 s),
//! then the `CAN_DataFrame` structure (bus event, composed of `BusChannel`, `ID` (29
//! bits), `IDE`, `DLC`, `DataLength` and 8 `DataBytes`). Payloads longer than 8 bytes are
//! cut to 8 (classic CAN); shorter ones are zero-padded with their `DataLength` kept.
//! asammdf reads the file and decodes it with a DBC (`scripts/make-can-fixtures.py`
//! checks that), and so does roadid ([`crate::bus`]).

use roadid_can::Frames;

use crate::mdf_write::{
    channel_data, channel_group_data, data_group, field, Block, Field, File, BUS_EVENT,
};

/// The record: 8 bytes of time, then the frame's 15.
const RECORD: usize = 23;

/// Writes the channels of `fields` as a chain (each linking the next, the first's
/// address returned); `composed` gives the children of the channel at that index.
fn channels(file: &mut File, fields: &[Field], composed: Option<(usize, u64)>) -> u64 {
    // Written last to first, so each block knows its successor's address.
    let mut next = 0;
    for (i, f) in fields.iter().enumerate().rev() {
        let name = file.text(&f.name);
        let composition = composed.filter(|(at, _)| *at == i).map_or(0, |(_, c)| c);
        next = file.put(Block {
            id: b"##CN",
            links: vec![next, composition, name, 0, 0, 0, 0, 0],
            data: channel_data(f),
        });
    }
    next
}

/// The frames' records, each frame's time then its CAN fields.
fn records(frames: &Frames) -> Vec<u8> {
    let mut out = Vec::with_capacity(frames.len() * RECORD);
    for i in 0..frames.len() {
        let payload = frames.payload(i);
        let n = payload.len().min(8);
        let id = frames.id[i];
        out.extend_from_slice(&frames.time_s[i].to_le_bytes());
        out.push(1); // bus channel 1
        let ide = u32::from(id.extended) << 29;
        out.extend_from_slice(&((id.id & 0x1FFF_FFFF) | ide).to_le_bytes());
        out.push(n as u8); // DLC: up to 8 bytes, the length itself
        out.push(n as u8);
        let mut data = [0u8; 8];
        data[..n].copy_from_slice(&payload[..n]);
        out.extend_from_slice(&data);
    }
    out
}

/// The frames as an MDF 4.10 file's bytes.
pub fn write_can_mf4(frames: &Frames) -> Vec<u8> {
    let (mut file, hd) = File::start(1024 + frames.len() * RECORD);
    let children = [
        field("CAN_DataFrame.BusChannel", 8, 0, 8),
        field("CAN_DataFrame.ID", 9, 0, 29),
        field("CAN_DataFrame.IDE", 12, 5, 1),
        field("CAN_DataFrame.DLC", 13, 0, 4),
        field("CAN_DataFrame.DataLength", 14, 0, 8),
        Field {
            data_type: 10,
            ..field("CAN_DataFrame.DataBytes", 15, 0, 64)
        },
    ];
    let first_child = channels(&mut file, &children, None);
    let top = [
        Field {
            kind: 2,
            data_type: 4,
            ..field("Timestamp", 0, 0, 64)
        },
        Field {
            data_type: 10,
            flags: BUS_EVENT,
            ..field("CAN_DataFrame", 8, 0, 15 * 8)
        },
    ];
    let first = channels(&mut file, &top, Some((1, first_child)));
    let bus_name = file.text("CAN");
    // Source: a bus (type 2), CAN (bus type 2).
    let source = file.put(Block {
        id: b"##SI",
        links: vec![bus_name, 0, 0],
        data: vec![2, 2, 0, 0, 0, 0, 0, 0],
    });
    let cg_name = file.text("CAN_DataFrame");
    // Flags: a bus event, on a plain bus.
    let cg = file.put(Block {
        id: b"##CG",
        links: vec![0, first, cg_name, source, 0, 0],
        data: channel_group_data(frames.len(), 0x0002 | 0x0004, RECORD),
    });
    let dg = data_group(&mut file, cg, records(frames));
    file.link(hd, 0, dg);
    file.bytes
}

#[cfg(test)]
mod tests {
    use roadid_can::FrameId;

    use super::*;

    #[test]
    fn frames_come_back_as_written() {
        let mut frames = Frames::default();
        let standard = FrameId {
            id: 0x1A0,
            extended: false,
        };
        let extended = FrameId {
            id: 0x18FE_F1FE,
            extended: true,
        };
        frames.push(0.5, standard, &[1, 2, 3, 4, 5, 6, 7, 8]);
        frames.push(0.75, extended, &[9, 10, 11]);
        let bytes = write_can_mf4(&frames);
        let groups = crate::mdf::read_groups(bytes, "w.mf4", &[]).unwrap();
        assert_eq!(groups.len(), 1);
        assert_eq!(groups[0].bus.as_deref(), Some("CAN_DataFrame"));
        let read = groups[0].frames.as_ref().unwrap();
        assert_eq!(read.time_s, [0.5, 0.75]);
        assert_eq!(read.id, [standard, extended]);
        assert_eq!(read.payload(0), [1, 2, 3, 4, 5, 6, 7, 8]);
        assert_eq!(read.payload(1), [9, 10, 11]);
    }
}
