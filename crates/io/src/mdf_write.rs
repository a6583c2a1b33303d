//! MDF 4.10 files written block by block: the few blocks a file of plain channels needs,
//! and [`write_mf4`], which writes time-stamped columns (roadid's results) for asammdf or
//! CANape to open beside the measurement.
//!
//! Contract: [`write_mf4`] writes one data group per [`ColumnGroup`], each a channel group
//! of 8-byte little-endian floats: its time (the master, s) then its columns, with their
//! units; a column with labels has a value-to-text conversion (the road: a code per road
//! name, NaN shown as the conversion's default text). Nothing is compressed; records are
//! one `##DT` block per group.

use crate::mdf_data::HEADER;

/// Columns on one time axis, written as one channel group.
#[derive(Debug, Clone, PartialEq)]
pub struct ColumnGroup {
    pub name: String,
    pub time_s: Vec<f64>,
    pub columns: Vec<Column>,
}

/// One column of numbers; `labels` give its values texts (value-to-text), with `default`
/// for any other value.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Column {
    pub name: String,
    pub unit: String,
    pub values: Vec<f64>,
    pub labels: Vec<(i64, String)>,
    pub default: String,
}

/// A block being written: its id, links and data.
pub(crate) struct Block {
    pub id: &'static [u8; 4],
    pub links: Vec<u64>,
    pub data: Vec<u8>,
}

impl Block {
    fn length(&self) -> usize {
        HEADER + 8 * self.links.len() + self.data.len()
    }
}

/// The file being laid out: blocks appended in order, linked by address.
pub(crate) struct File {
    pub bytes: Vec<u8>,
}

impl File {
    /// The address the next block will have.
    fn next(&self) -> u64 {
        self.bytes.len().div_ceil(8) as u64 * 8
    }

    pub fn put(&mut self, block: Block) -> u64 {
        let at = self.next();
        self.bytes.resize(at as usize, 0);
        self.bytes.extend_from_slice(block.id);
        self.bytes.extend_from_slice(&[0; 4]);
        self.bytes
            .extend_from_slice(&(block.length() as u64).to_le_bytes());
        self.bytes
            .extend_from_slice(&(block.links.len() as u64).to_le_bytes());
        for link in &block.links {
            self.bytes.extend_from_slice(&link.to_le_bytes());
        }
        self.bytes.extend_from_slice(&block.data);
        at
    }

    pub fn text(&mut self, text: &str) -> u64 {
        let mut data = text.as_bytes().to_vec();
        data.push(0);
        data.resize(data.len().div_ceil(8) * 8, 0);
        self.put(Block {
            id: b"##TX",
            links: Vec::new(),
            data,
        })
    }
}

/// One channel of the record: where it is and how it reads.
pub(crate) struct Field {
    pub name: String,
    pub kind: u8,
    /// 0 unsigned LE, 4 float LE, 10 byte array.
    pub data_type: u8,
    pub byte: u32,
    pub bit: u8,
    pub bits: u32,
    pub flags: u32,
}

pub(crate) const BUS_EVENT: u32 = 1 << 10;

pub(crate) fn field(name: &str, byte: u32, bit: u8, bits: u32) -> Field {
    Field {
        name: name.to_string(),
        kind: 0,
        data_type: 0,
        byte,
        bit,
        bits,
        flags: 0,
    }
}

/// A channel block's data section (MDF 4.1, 72 bytes).
pub(crate) fn channel_data(f: &Field) -> Vec<u8> {
    let mut d = vec![f.kind, if f.kind == 2 { 1 } else { 0 }, f.data_type, f.bit];
    d.extend_from_slice(&f.byte.to_le_bytes());
    d.extend_from_slice(&f.bits.to_le_bytes());
    d.extend_from_slice(&f.flags.to_le_bytes());
    d.extend_from_slice(&0u32.to_le_bytes()); // invalidation bit
    d.extend_from_slice(&[0, 0, 0, 0]); // precision, reserved, attachments
    d.extend_from_slice(&[0; 48]); // value range and limits
    d
}

impl File {
    /// A new file: the identification block and the header (at 64, where readers look),
    /// whose first link the caller patches to the first data group.
    pub fn start(capacity: usize) -> (File, u64) {
        let mut bytes = Vec::with_capacity(capacity);
        bytes.extend_from_slice(b"MDF     4.10    roadid  ");
        bytes.resize(28, 0);
        bytes.extend_from_slice(&410u16.to_le_bytes());
        bytes.resize(64, 0);
        let mut file = File { bytes };
        let hd = file.put(Block {
            id: b"##HD",
            links: vec![0; 6],
            data: vec![0; 32],
        });
        (file, hd)
    }

    /// Points the link `index` of the block at `holder` to `to`.
    pub fn link(&mut self, holder: u64, index: usize, to: u64) {
        crate::mdf_data::set_link(&mut self.bytes, holder, index, to);
    }

    /// A value-to-text conversion (`cc_type` 7): each label's value and text, then the
    /// default text.
    fn value_to_text(&mut self, labels: &[(i64, String)], default: &str) -> u64 {
        let mut texts: Vec<u64> = labels.iter().map(|(_, t)| self.text(t)).collect();
        texts.push(self.text(default));
        let mut data = vec![7, 0, 0, 0];
        data.extend_from_slice(&(texts.len() as u16).to_le_bytes());
        data.extend_from_slice(&(labels.len() as u16).to_le_bytes());
        data.extend_from_slice(&[0; 16]); // physical range, unused
        for (value, _) in labels {
            data.extend_from_slice(&(*value as f64).to_le_bytes());
        }
        let mut links = vec![0, 0, 0, 0];
        links.extend(texts);
        self.put(Block {
            id: b"##CC",
            links,
            data,
        })
    }
}

/// `groups` as an MDF 4.10 file's bytes.
pub fn write_mf4(groups: &[ColumnGroup]) -> Vec<u8> {
    let size: usize = groups
        .iter()
        .map(|g| g.time_s.len() * 8 * (1 + g.columns.len()))
        .sum();
    let (mut file, hd) = File::start(4096 + size);
    let mut previous = None;
    for group in groups {
        let dg = write_group(&mut file, group);
        match previous {
            None => file.link(hd, 0, dg),
            Some(p) => file.link(p, 0, dg),
        }
        previous = Some(dg);
    }
    file.bytes
}

/// One group's blocks: its channels, channel group, records and data group.
fn write_group(file: &mut File, group: &ColumnGroup) -> u64 {
    let n = group.time_s.len();
    // Channels from the last to the first, so each links the next.
    let mut next = 0;
    for (i, column) in group.columns.iter().enumerate().rev() {
        next = write_column(file, column, 8 * (i as u32 + 1), next);
    }
    let time = Column {
        name: "time".into(),
        unit: "s".into(),
        ..Column::default()
    };
    let first = write_column_as(
        file,
        &time,
        Field {
            kind: 2,
            data_type: 4,
            ..field("time", 0, 0, 64)
        },
        next,
    );
    let record = 8 * (1 + group.columns.len());
    let name = file.text(&group.name);
    let cg = file.put(Block {
        id: b"##CG",
        links: vec![0, first, name, 0, 0, 0],
        data: channel_group_data(n, 0, record),
    });
    let mut records = Vec::with_capacity(n * record);
    for (k, t) in group.time_s.iter().enumerate() {
        records.extend_from_slice(&t.to_le_bytes());
        for column in &group.columns {
            let v = column.values.get(k).copied().unwrap_or(f64::NAN);
            records.extend_from_slice(&v.to_le_bytes());
        }
    }
    data_group(file, cg, records)
}

/// A channel group's data section (MDF 4.1): `cycles` records of `record` bytes with no
/// record id, and its `flags`.
pub(crate) fn channel_group_data(cycles: usize, flags: u16, record: usize) -> Vec<u8> {
    let mut data = Vec::with_capacity(32);
    data.extend_from_slice(&0u64.to_le_bytes()); // record id
    data.extend_from_slice(&(cycles as u64).to_le_bytes());
    data.extend_from_slice(&flags.to_le_bytes());
    data.extend_from_slice(&u16::from(b'.').to_le_bytes()); // path separator
    data.extend_from_slice(&[0; 4]);
    data.extend_from_slice(&(record as u32).to_le_bytes());
    data.extend_from_slice(&0u32.to_le_bytes()); // invalidation bytes
    data
}

/// `records` as a `##DT` block, and the data group of the channel group at `cg` that
/// points at it; the data group's address.
pub(crate) fn data_group(file: &mut File, cg: u64, records: Vec<u8>) -> u64 {
    let dt = file.put(Block {
        id: b"##DT",
        links: Vec::new(),
        data: records,
    });
    file.put(Block {
        id: b"##DG",
        links: vec![0, cg, dt, 0],
        data: vec![0; 8],
    })
}

fn write_column(file: &mut File, column: &Column, byte: u32, next: u64) -> u64 {
    let layout = Field {
        data_type: 4,
        ..field(&column.name, byte, 0, 64)
    };
    write_column_as(file, column, layout, next)
}

/// A channel block for `column` laid out as `layout`, with its unit and conversion.
fn write_column_as(file: &mut File, column: &Column, layout: Field, next: u64) -> u64 {
    let name = file.text(&layout.name);
    let unit = if column.unit.is_empty() {
        0
    } else {
        file.text(&column.unit)
    };
    let conversion = if column.labels.is_empty() {
        0
    } else {
        file.value_to_text(&column.labels, &column.default)
    };
    file.put(Block {
        id: b"##CN",
        links: vec![next, 0, name, 0, conversion, 0, unit, 0],
        data: channel_data(&layout),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn columns_units_and_labels_read_back() {
        let road = Column {
            name: "road_fl".into(),
            values: vec![0.0, 1.0, f64::NAN],
            labels: vec![(0, "dry asphalt".into()), (1, "snow".into())],
            default: "not identified".into(),
            ..Column::default()
        };
        let mu = Column {
            name: "mu_fl".into(),
            values: vec![0.5, -0.25, 1.0],
            ..Column::default()
        };
        let fx = Column {
            name: "fx_fl".into(),
            unit: "N".into(),
            values: vec![1e3, 2e3, 3e3],
            ..Column::default()
        };
        let group = ColumnGroup {
            name: "roadid".into(),
            time_s: vec![0.0, 0.01, 0.02],
            columns: vec![mu, fx, road],
        };
        let bytes = write_mf4(&[group]);
        let groups = crate::mdf::read_groups(bytes, "r.mf4", &[]).unwrap();
        let g = &groups[0];
        assert_eq!(g.master.as_ref().unwrap().1, [0.0, 0.01, 0.02]);
        let names: Vec<(&str, &str)> = g
            .channels
            .iter()
            .map(|c| (c.name.as_str(), c.unit.as_str()))
            .collect();
        assert_eq!(names, [("mu_fl", ""), ("fx_fl", "N"), ("road_fl", "")]);
        assert_eq!(g.channels[0].numbers().unwrap(), [0.5, -0.25, 1.0]);
        assert_eq!(g.channels[1].numbers().unwrap(), [1e3, 2e3, 3e3]);
    }
}
