//! MDF 3.x files (INCA's `.dat` and `.mdf`, and other tools'), read by hand: no crate
//! that builds for wasm reads them.
//!
//! Contract:
//! - [`read_groups`] gives each channel group of each data group, in the file's order, as
//!   [`crate::mdf::Group`]s: the master (the channel of type 1, time) and every numeric
//!   channel, its values converted to physical ones. Records may carry record ids (one
//!   byte before, and after, each record), so sorted and unsorted files both read.
//! - Numbers: unsigned and signed integers of 1 to 64 bits at any bit offset, IEEE floats
//!   of 32 and 64 bits, in the file's default byte order or an explicit one. Conversions:
//!   none (1:1), linear (`p1 + p2·x`) and polynomial-free rational ones are the common
//!   cases; linear and 1:1 are read. Text and byte-array channels are not numbers and are
//!   passed over.
//! - What is not read is an error that names it, never a raw value taken as physical: a
//!   conversion other than linear or 1:1 (naming the channel and the type), a big-endian
//!   default byte order, VAX floats, a block or a record outside the file.

use crate::error::LogError;
use crate::mdf::Group;
use crate::table::Channel;

/// What about the file is not read, or is damaged.
fn unsupported(file: &str, what: String) -> LogError {
    LogError::Mdf {
        file: file.to_string(),
        message: format!("MDF 3: {what}"),
    }
}

struct Reader<'a> {
    bytes: &'a [u8],
    file: &'a str,
}

impl Reader<'_> {
    fn get(&self, at: usize, len: usize) -> Result<&[u8], LogError> {
        (self.bytes.get(at..at.saturating_add(len)))
            .ok_or_else(|| unsupported(self.file, format!("a block at {at:#x} runs past the end")))
    }

    fn u16(&self, at: usize) -> Result<u16, LogError> {
        Ok(u16::from_le_bytes(
            self.get(at, 2)?.try_into().unwrap_or_default(),
        ))
    }

    fn u32(&self, at: usize) -> Result<usize, LogError> {
        Ok(u32::from_le_bytes(self.get(at, 4)?.try_into().unwrap_or_default()) as usize)
    }

    fn f64(&self, at: usize) -> Result<f64, LogError> {
        Ok(f64::from_le_bytes(
            self.get(at, 8)?.try_into().unwrap_or_default(),
        ))
    }

    /// The block of kind `id` at `at`.
    fn block(&self, at: usize, id: &[u8; 2]) -> Result<usize, LogError> {
        if self.get(at, 2)? != id {
            let id = String::from_utf8_lossy(id);
            return Err(unsupported(self.file, format!("no {id} block at {at:#x}")));
        }
        Ok(at)
    }

    /// A NUL-padded text field.
    fn text(&self, at: usize, len: usize) -> Result<String, LogError> {
        let raw = self.get(at, len)?;
        let end = raw.iter().position(|&b| b == 0).unwrap_or(raw.len());
        Ok(String::from_utf8_lossy(&raw[..end]).trim().to_string())
    }

    /// The text of a `TX` block.
    fn tx(&self, at: usize) -> Result<String, LogError> {
        self.block(at, b"TX")?;
        let size = usize::from(self.u16(at + 2)?);
        self.text(at + 4, size.saturating_sub(4))
    }
}

/// One channel's place in its record and how to read it.
struct Cn {
    name: String,
    unit: String,
    master: bool,
    bit: usize,
    bits: usize,
    kind: Kind,
    /// `(p1, p2)`: physical = p1 + p2 · raw.
    linear: (f64, f64),
}

#[derive(Clone, Copy)]
enum Kind {
    Unsigned { big: bool },
    Signed { big: bool },
    Float { big: bool },
}

/// Every channel group of an MDF 3 file, as [`crate::mdf::read_groups`] gives them.
pub fn read_groups(bytes: &[u8], file: &str) -> Result<Vec<Group>, LogError> {
    let r = Reader { bytes, file };
    if r.u16(24)? != 0 {
        return Err(unsupported(
            file,
            "a big-endian default byte order is not read".into(),
        ));
    }
    let version = r.u16(28)?;
    let header = r.block(64, b"HD")?;
    let mut dg = r.u32(header + 4)?;
    let mut out = Vec::new();
    let mut seen = 0;
    while dg != 0 {
        seen += 1;
        if seen > 1 << 16 {
            return Err(unsupported(
                file,
                "the chain of data groups does not end".into(),
            ));
        }
        r.block(dg, b"DG")?;
        let (first_cg, data, ids) = (r.u32(dg + 8)?, r.u32(dg + 16)?, r.u16(dg + 22)?);
        out.extend(data_group(&r, first_cg, data, usize::from(ids), version)?);
        dg = r.u32(dg + 4)?;
    }
    Ok(out)
}

/// The channel groups of one data group, their records read from `data`.
fn data_group(
    r: &Reader,
    mut cg: usize,
    data: usize,
    ids: usize,
    version: u16,
) -> Result<Vec<Group>, LogError> {
    // (record id, record size, records, channels)
    let mut groups = Vec::new();
    while cg != 0 && groups.len() < 1 << 16 {
        r.block(cg, b"CG")?;
        let (id, size, count) = (
            r.u16(cg + 16)?,
            usize::from(r.u16(cg + 20)?),
            r.u32(cg + 22)?,
        );
        if size == 0 && count > 0 {
            return Err(unsupported(
                r.file,
                format!("the channel group at {cg:#x} has records of no bytes"),
            ));
        }
        let channels = channels(r, r.u32(cg + 8)?, version)?;
        groups.push((id, size, count, channels));
        cg = r.u32(cg + 4)?;
    }
    // The records, in order: each group's bytes, gathered by record id.
    let mut records: Vec<Vec<u8>> = vec![Vec::new(); groups.len()];
    let mut pos = data;
    let total: usize = groups.iter().map(|g| g.2.saturating_mul(g.1 + ids)).sum();
    if total > 0 && (data == 0 || pos.saturating_add(total) > r.bytes.len()) {
        return Err(unsupported(
            r.file,
            format!("records past the end of the file (at {data:#x})"),
        ));
    }
    let expected: usize = groups.iter().map(|g| g.2).sum();
    for _ in 0..expected {
        let g = if ids == 0 {
            0
        } else {
            let id = u16::from(r.get(pos, 1)?[0]);
            pos += 1;
            (groups.iter().position(|g| g.0 == id)).ok_or_else(|| {
                unsupported(
                    r.file,
                    format!("a record of id {id}, which no channel group has"),
                )
            })?
        };
        let size = groups[g].1;
        records[g].extend_from_slice(r.get(pos, size)?);
        pos += size + if ids == 2 { 1 } else { 0 };
    }
    groups
        .into_iter()
        .zip(records)
        .map(|((_, size, _, channels), bytes)| Ok(group(&channels, &bytes, size)))
        .collect()
}

/// The channels of a channel group.
fn channels(r: &Reader, mut cn: usize, version: u16) -> Result<Vec<Cn>, LogError> {
    let mut out = Vec::new();
    while cn != 0 && out.len() < 1 << 16 {
        r.block(cn, b"CN")?;
        let short = r.text(cn + 26, 32)?;
        let long = if version >= 212 { r.u32(cn + 218)? } else { 0 };
        let name = if long != 0 { r.tx(long)? } else { short };
        let extra_bytes = if version >= 300 {
            usize::from(r.u16(cn + 226)?)
        } else {
            0
        };
        let bit = usize::from(r.u16(cn + 186)?) + 8 * extra_bytes;
        let bits = usize::from(r.u16(cn + 188)?);
        let kind = match r.u16(cn + 190)? {
            0 | 13 => Some(Kind::Unsigned { big: false }),
            1 | 14 => Some(Kind::Signed { big: false }),
            2 | 3 | 15 | 16 => Some(Kind::Float { big: false }),
            9 => Some(Kind::Unsigned { big: true }),
            10 => Some(Kind::Signed { big: true }),
            11 | 12 => Some(Kind::Float { big: true }),
            4 | 5 => {
                return Err(unsupported(
                    r.file,
                    format!("channel {name:?} holds VAX floats, which are not read"),
                ))
            }
            _ => None, // text, bytes: not numbers
        };
        let (unit, linear) = conversion(r, r.u32(cn + 8)?, &name)?;
        if let Some(kind) = kind.filter(|k| {
            bits > 0 && bits <= 64 && (!matches!(k, Kind::Float { .. }) || bits == 32 || bits == 64)
        }) {
            let master = r.u16(cn + 24)? == 1;
            out.push(Cn {
                name,
                unit,
                master,
                bit,
                bits,
                kind,
                linear,
            });
        }
        cn = r.u32(cn + 4)?;
    }
    Ok(out)
}

/// A channel's unit and linear conversion: 1:1 without one.
fn conversion(r: &Reader, cc: usize, channel: &str) -> Result<(String, (f64, f64)), LogError> {
    if cc == 0 {
        return Ok((String::new(), (0.0, 1.0)));
    }
    r.block(cc, b"CC")?;
    let unit = r.text(cc + 22, 20)?;
    match r.u16(cc + 42)? {
        0 => Ok((unit, (r.f64(cc + 46)?, r.f64(cc + 54)?))),
        65535 => Ok((unit, (0.0, 1.0))),
        other => Err(unsupported(
            r.file,
            format!(
                "channel {channel:?} has conversion type {other}; only linear and 1:1 are read"
            ),
        )),
    }
}

/// A channel group's master and channels from its records (`size` bytes each).
fn group(channels: &[Cn], records: &[u8], size: usize) -> Group {
    let count = records.len() / size.max(1);
    let column = |cn: &Cn| -> Vec<f64> {
        (0..count)
            .map(|k| {
                let raw = value(&records[k * size..(k + 1) * size], cn);
                raw.map_or(f64::NAN, |x| cn.linear.0 + cn.linear.1 * x)
            })
            .collect()
    };
    let master = channels
        .iter()
        .find(|c| c.master)
        .map(|c| (c.name.clone(), column(c)));
    let numbers = channels.iter().filter(|c| !c.master);
    let channels = numbers.map(|c| Channel::number(c.name.clone(), c.unit.clone(), column(c)));
    Group {
        master,
        channels: channels.collect(),
        bus: None,
        frames: None,
    }
}

/// One channel's raw value in a record, if the record holds it.
fn value(record: &[u8], cn: &Cn) -> Option<f64> {
    let (first, last) = (cn.bit / 8, (cn.bit + cn.bits).div_ceil(8));
    let mut raw = record.get(first..last)?.to_vec();
    let big = match cn.kind {
        Kind::Unsigned { big } | Kind::Signed { big } | Kind::Float { big } => big,
    };
    if big {
        raw.reverse();
    }
    let mut word = [0u8; 16];
    word[..raw.len()].copy_from_slice(&raw);
    let bits = u128::from_le_bytes(word) >> (cn.bit % 8);
    let mask = if cn.bits == 64 {
        u64::MAX
    } else {
        (1u64 << cn.bits) - 1
    };
    let x = (bits as u64) & mask;
    Some(match cn.kind {
        Kind::Unsigned { .. } => x as f64,
        Kind::Signed { .. } => {
            let shift = 64 - cn.bits;
            (((x << shift) as i64) >> shift) as f64
        }
        Kind::Float { .. } if cn.bits == 32 => f64::from(f32::from_bits(x as u32)),
        Kind::Float { .. } => f64::from_bits(x),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cn(bit: usize, bits: usize, kind: Kind) -> Cn {
        Cn {
            name: "x".into(),
            unit: String::new(),
            master: false,
            bit,
            bits,
            kind,
            linear: (0.0, 1.0),
        }
    }

    #[test]
    fn values_at_any_bit_offset_by_hand() {
        // 0b1011_0110 0b0000_0011: bits 1..=9 are 1_1011_011 = 0x1DB (475); as 9-bit
        // signed, −37.
        let record = [0b1011_0110, 0b0000_0011];
        let unsigned = cn(1, 9, Kind::Unsigned { big: false });
        assert_eq!(value(&record, &unsigned), Some(475.0));
        let signed = cn(1, 9, Kind::Signed { big: false });
        assert_eq!(value(&record, &signed), Some(475.0 - 512.0));
        // A big-endian 16-bit word 0x0102 is 258.
        assert_eq!(
            value(&[1, 2], &cn(0, 16, Kind::Unsigned { big: true })),
            Some(258.0)
        );
        let f = 1.5f32.to_le_bytes();
        assert_eq!(value(&f, &cn(0, 32, Kind::Float { big: false })), Some(1.5));
        // Past the record: no value.
        assert_eq!(value(&[0], &cn(0, 16, Kind::Unsigned { big: false })), None);
    }
}
