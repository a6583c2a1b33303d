//! Text CAN traces: SocketCAN's `candump -l` logs and Vector's ASCII `.asc` logs, read
//! into raw frames that DBC files decode, as an MDF4 bus-logging group's are.
//!
//! Contract:
//! - [`is_trace`] recognises a candump log (its first line `(1436509052.249713) can0
//!   123#DEADBEEF`) or an ASCII log (a `date` line and `base hex` in its header).
//! - [`frames`] reads every data frame: candump's `ID#DATA` (3 hex digits a standard id,
//!   8 an extended one) and CAN FD's `ID##FDATA` (the flags nibble, then the data);
//!   `.asc`'s classic lines `t channel ID[x] Rx|Tx d DLC bytes…` (an `x` after the id
//!   marks it extended). Remote frames (`ID#R`, ` r `), error frames and every other
//!   line (comments, events, statistics) carry no signals and are passed over. Times are
//!   as the trace writes them (candump: Unix seconds; `.asc`: seconds from the start).
//! - A data line that does not read (a bad hex digit, fewer bytes than its DLC, a time
//!   that is not a number) is an error with its line, never a frame of zeros.
//! - [`read_groups`] gives the trace as the MDF reader's groups: one bus group of frames,
//!   then, with DBC files, one group per decoded message.

use roadid_can::{Database, FrameId, Frames};

use crate::error::LogError;
use crate::mdf::Group;

/// The trace formats read.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    Candump,
    Asc,
}

impl Format {
    fn name(self) -> &'static str {
        match self {
            Format::Candump => "candump frames",
            Format::Asc => "ASC frames",
        }
    }
}

/// Which trace format `bytes` are in, if any.
pub fn is_trace(bytes: &[u8]) -> Option<Format> {
    let head = String::from_utf8_lossy(&bytes[..bytes.len().min(4096)]);
    let mut lines = head.lines().map(str::trim).filter(|l| !l.is_empty());
    let first = lines.next()?;
    if first.starts_with('(') && first.contains(") ") && first.contains('#') {
        return Some(Format::Candump);
    }
    let header: Vec<&str> = std::iter::once(first).chain(lines.take(8)).collect();
    let asc = header.iter().any(|l| l.starts_with("date "))
        && header.iter().any(|l| l.starts_with("base hex"));
    asc.then_some(Format::Asc)
}

fn bad(file: &str, line: usize, message: String) -> LogError {
    LogError::Malformed {
        file: file.to_string(),
        line: line as u64,
        message,
    }
}

/// Hex bytes, two digits each.
fn hex_bytes(text: &str) -> Option<Vec<u8>> {
    if text.len() % 2 != 0 {
        return None;
    }
    (0..text.len())
        .step_by(2)
        .map(|i| u8::from_str_radix(text.get(i..i + 2)?, 16).ok())
        .collect()
}

/// An id in hex: extended when it has more than three digits (candump) or an `x`
/// suffix (`.asc`).
fn hex_id(text: &str, extended_by_length: bool) -> Option<FrameId> {
    let (digits, x) = match text.strip_suffix(['x', 'X']) {
        Some(d) => (d, true),
        None => (text, false),
    };
    let id = u32::from_str_radix(digits, 16).ok()?;
    let extended = x || (extended_by_length && digits.len() > 3);
    (id <= 0x1FFF_FFFF).then_some(FrameId { id, extended })
}

/// One candump line's frame; `None` for a remote frame.
fn candump_line(line: &str) -> Result<Option<(f64, FrameId, Vec<u8>)>, String> {
    let mut parts = line.split_whitespace();
    let time = parts
        .next()
        .and_then(|t| t.strip_prefix('(')?.strip_suffix(')')?.parse::<f64>().ok())
        .ok_or("the time is not (seconds)")?;
    let frame = parts.nth(1).ok_or("there is no ID#DATA")?;
    let (id, data) = frame.split_once('#').ok_or("there is no ID#DATA")?;
    let id = hex_id(id, true).ok_or_else(|| format!("{id:?} is not a CAN id"))?;
    if data.starts_with('R') {
        return Ok(None);
    }
    // CAN FD: `##` and a flags nibble before the data.
    let data = match data.strip_prefix('#') {
        Some(fd) => fd.get(1..).ok_or("a CAN FD frame has no flags")?,
        None => data,
    };
    let bytes = hex_bytes(data).ok_or_else(|| format!("{data:?} is not hex bytes"))?;
    Ok(Some((time, id, bytes)))
}

/// One `.asc` line's classic data frame; `None` for any other line.
fn asc_line(line: &str) -> Result<Option<(f64, FrameId, Vec<u8>)>, String> {
    let parts: Vec<&str> = line.split_whitespace().collect();
    // time channel id dir d dlc bytes…
    let is_frame = parts.len() >= 6
        && parts[0].parse::<f64>().is_ok()
        && parts[1].parse::<u32>().is_ok()
        && matches!(parts[3], "Rx" | "Tx")
        && parts[4] == "d";
    if !is_frame {
        return Ok(None);
    }
    let time = parts[0].parse::<f64>().map_err(|e| e.to_string())?;
    let id = hex_id(parts[2], false).ok_or_else(|| format!("{:?} is not a CAN id", parts[2]))?;
    let dlc: usize = parts[5]
        .parse()
        .map_err(|_| format!("{:?} is not a length", parts[5]))?;
    let hex: Vec<&str> = parts.iter().skip(6).take(dlc).copied().collect();
    let bytes = hex_bytes(&hex.concat())
        .filter(|b| b.len() == dlc)
        .ok_or_else(|| format!("fewer than {dlc} hex bytes"))?;
    Ok(Some((time, id, bytes)))
}

/// Every data frame of the trace.
pub fn frames(bytes: &[u8], format: Format, file: &str) -> Result<Frames, LogError> {
    let text = String::from_utf8_lossy(bytes);
    let mut out = Frames::default();
    for (i, line) in text.lines().enumerate() {
        let line = line.trim();
        if line.is_empty() {
            continue;
        }
        let read = match format {
            Format::Candump => candump_line(line),
            Format::Asc => asc_line(line),
        };
        match read {
            Ok(Some((t, id, payload))) => out.push(t, id, &payload),
            Ok(None) => {}
            Err(why) => return Err(bad(file, i + 1, format!("not a CAN frame: {why}"))),
        }
    }
    Ok(out)
}

/// The trace as groups: its frames (a bus group), then the messages `databases` decode.
pub fn read_groups(
    bytes: &[u8],
    format: Format,
    file: &str,
    databases: &[Database],
) -> Result<Vec<Group>, LogError> {
    crate::csv_log::check_size(bytes.len() as u64, file)?;
    let frames = frames(bytes, format, file)?;
    let bus = Group {
        master: Some(("time".to_string(), frames.time_s.clone())),
        channels: Vec::new(),
        bus: Some(format.name().to_string()),
        frames: Some(frames),
    };
    crate::mdf::with_decoded(vec![bus], databases)
}

#[cfg(test)]
mod tests {
    use super::*;

    const CANDUMP: &str = "(1436509052.249713) can0 1A0#4019000000000000\n\
                           (1436509052.250713) can0 18FEF1FE#00FF\n\
                           (1436509052.251713) can0 123#R\n\
                           (1436509052.252713) can1 1A0##1AABB\n";

    const ASC: &str = "date Sun Dec 20 12:00:00 pm 2026\nbase hex  timestamps absolute\n\
                       internal events logged\nBegin Triggerblock\n\
                       0.000000 Start of measurement\n\
                       1.500000 1  1A0             Rx   d 2 40 19  Length = 0 BitCount = 0\n\
                       1.510000 1  18FEF1FEx       Tx   d 1 07\n\
                       1.520000 1  ErrorFrame\n\
                       End TriggerBlock\n";

    #[test]
    fn candump_frames_standard_extended_fd_and_remote() {
        assert_eq!(is_trace(CANDUMP.as_bytes()), Some(Format::Candump));
        let f = frames(CANDUMP.as_bytes(), Format::Candump, "c.log").unwrap();
        assert_eq!(f.len(), 3, "the remote frame carries no data");
        assert_eq!(
            f.id[0],
            FrameId {
                id: 0x1A0,
                extended: false
            }
        );
        assert_eq!(f.payload(0), [0x40, 0x19, 0, 0, 0, 0, 0, 0]);
        assert_eq!(
            f.id[1],
            FrameId {
                id: 0x18FE_F1FE,
                extended: true
            }
        );
        assert_eq!(f.payload(1), [0x00, 0xFF]);
        // CAN FD: flags nibble 1, then AA BB.
        assert_eq!(f.payload(2), [0xAA, 0xBB]);
        assert_eq!(f.time_s[0], 1_436_509_052.249_713);
    }

    #[test]
    fn asc_data_lines_and_the_rest_passed_over() {
        assert_eq!(is_trace(ASC.as_bytes()), Some(Format::Asc));
        let f = frames(ASC.as_bytes(), Format::Asc, "t.asc").unwrap();
        assert_eq!(f.time_s, [1.5, 1.51]);
        assert_eq!(
            f.id[1],
            FrameId {
                id: 0x18FE_F1FE,
                extended: true
            }
        );
        assert_eq!((f.payload(0), f.payload(1)), (&[0x40, 0x19][..], &[7][..]));
    }

    #[test]
    fn a_bad_data_line_is_an_error_with_its_line() {
        let bad = CANDUMP.replace("18FEF1FE#00FF", "18FEF1FE#0GFF");
        let e = frames(bad.as_bytes(), Format::Candump, "c.log").unwrap_err();
        assert!(e.to_string().starts_with("c.log:2: not a CAN frame"), "{e}");
        let short = ASC.replace("d 2 40 19", "d 3 40 19");
        let e = frames(short.as_bytes(), Format::Asc, "t.asc").unwrap_err();
        assert!(
            e.to_string().contains("t.asc:6") && e.to_string().contains("3 hex"),
            "{e}"
        );
        assert_eq!(is_trace(b"time,vx\n0,1\n"), None);
    }

    #[test]
    fn damaged_traces_are_read_or_refused() {
        let mut state = 0x2545_F491_4F6C_DD1Du64;
        for text in [CANDUMP, ASC] {
            for _ in 0..2000 {
                let mut bytes = text.as_bytes().to_vec();
                for _ in 0..3 {
                    state ^= state << 13;
                    state ^= state >> 7;
                    state ^= state << 17;
                    let at = state as usize % bytes.len();
                    bytes[at] = (state >> 32) as u8;
                }
                if let Some(format) = is_trace(&bytes) {
                    let _ = read_groups(&bytes, format, "f.log", &[]);
                }
            }
        }
    }
}
