//! Raw frames decoded into signals, one time series per message and multiplex case.
//!
//! Contract: [`decode`] takes a log's [`Frames`] (time, identifier, payload) and one or
//! more [`Database`]s, and gives a [`Decoded`] group per message that some frame carries,
//! in the databases' order, each with its frames' timestamps and one channel per signal,
//! in the DBC's unit:
//! - frames are matched by identifier and frame format (standard or extended); the first
//!   database that defines an identifier decodes it; a J1939 database's messages also
//!   match extended frames of their parameter group number from any source address and
//!   at any priority (as asammdf and CANape decode J1939);
//! - the plain signals of a message share its group; the multiplexed ones are grouped by
//!   the switch ranges they need (`Brakes [Mux=1]`), whose timestamps are those of the
//!   frames that carry them;
//! - a frame shorter than a signal's bits gives no sample of that group (never zeros):
//!   [`Decoding::short_frames`] counts them;
//! - identifiers that no database defines are counted, not guessed at.
//!
//! A group's samples are in the frames' order; nothing is resampled here.

use std::collections::{BTreeMap, HashMap};

use crate::database::{Database, MessagePlan, Requirement, SignalPlan};
use crate::frame_id::FrameId;

/// A log's raw frames, column by column. Payloads are stored end to end.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Frames {
    pub time_s: Vec<f64>,
    pub id: Vec<FrameId>,
    payload_end: Vec<usize>,
    payloads: Vec<u8>,
}

impl Frames {
    pub fn with_capacity(frames: usize) -> Frames {
        Frames {
            time_s: Vec::with_capacity(frames),
            id: Vec::with_capacity(frames),
            payload_end: Vec::with_capacity(frames),
            payloads: Vec::with_capacity(frames * 8),
        }
    }

    pub fn push(&mut self, time_s: f64, id: FrameId, payload: &[u8]) {
        self.time_s.push(time_s);
        self.id.push(id);
        self.payloads.extend_from_slice(payload);
        self.payload_end.push(self.payloads.len());
    }

    pub fn len(&self) -> usize {
        self.time_s.len()
    }

    pub fn is_empty(&self) -> bool {
        self.time_s.is_empty()
    }

    /// Frame `i`'s payload.
    pub fn payload(&self, i: usize) -> &[u8] {
        let start = if i == 0 { 0 } else { self.payload_end[i - 1] };
        &self.payloads[start..self.payload_end[i]]
    }
}

/// One decoded signal.
#[derive(Debug, Clone, PartialEq)]
pub struct SignalSeries {
    pub name: String,
    pub unit: String,
    pub values: Vec<f64>,
    pub value_table: Vec<(i64, String)>,
}

/// The signals one message (or one multiplex case of it) carries, on its frames' times.
#[derive(Debug, Clone, PartialEq)]
pub struct Decoded {
    /// The message's name, with the multiplex case for multiplexed signals.
    pub name: String,
    pub id: FrameId,
    pub time_s: Vec<f64>,
    pub signals: Vec<SignalSeries>,
}

/// What [`decode`] made of a log's frames.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Decoding {
    pub groups: Vec<Decoded>,
    /// Frames per identifier that no database defines.
    pub undefined: BTreeMap<FrameId, usize>,
    /// Frames too short for some of their message's signals.
    pub short_frames: usize,
}

/// A group being filled: which signals of its message, and under which condition.
struct Case<'a> {
    message: &'a MessagePlan,
    requires: &'a [Requirement],
    signals: Vec<&'a SignalPlan>,
    /// The payload bytes its signals need.
    bytes_needed: usize,
    out: Decoded,
}

impl<'a> Case<'a> {
    fn new(message: &'a MessagePlan, requires: &'a [Requirement]) -> Case<'a> {
        let name = if requires.is_empty() {
            message.name.clone()
        } else {
            format!("{} [{}]", message.name, case_name(message, requires))
        };
        Case {
            message,
            requires,
            signals: Vec::new(),
            bytes_needed: 0,
            out: Decoded {
                name,
                id: message.id,
                time_s: Vec::new(),
                signals: Vec::new(),
            },
        }
    }

    /// Whether the frame carries this case: per switch, one of its ranges holds.
    fn holds(&self, payload: &[u8]) -> bool {
        self.requires.iter().all(|r| {
            let Some(value) = self.message.signals[r.switch].layout.raw(payload) else {
                return false;
            };
            self.requires
                .iter()
                .filter(|o| o.switch == r.switch)
                .any(|o| (o.min..=o.max).contains(&value))
        })
    }

    /// Adds the frame's samples; false when the payload is too short for them.
    fn take(&mut self, time_s: f64, payload: &[u8]) -> bool {
        if payload.len() < self.bytes_needed {
            return false;
        }
        self.out.time_s.push(time_s);
        for (series, signal) in self.out.signals.iter_mut().zip(&self.signals) {
            // Always a value: the payload holds every signal's bytes.
            series
                .values
                .push(signal.layout.value(payload).unwrap_or(f64::NAN));
        }
        true
    }
}

/// `Mux=1` or `Mux=1..3`, for each switch of a case.
fn case_name(message: &MessagePlan, requires: &[Requirement]) -> String {
    let parts: Vec<String> = requires
        .iter()
        .map(|r| {
            let switch = &message.signals[r.switch].name;
            if r.min == r.max {
                format!("{switch}={}", r.min)
            } else {
                format!("{switch}={}..{}", r.min, r.max)
            }
        })
        .collect();
    parts.join(", ")
}

/// A message's cases: one per distinct set of requirements, in the signals' order.
fn cases(message: &MessagePlan) -> Vec<Case<'_>> {
    let mut cases: Vec<Case<'_>> = Vec::new();
    for signal in &message.signals {
        let at = match cases
            .iter()
            .position(|c| c.requires == signal.requires.as_slice())
        {
            Some(at) => at,
            None => {
                cases.push(Case::new(message, &signal.requires));
                cases.len() - 1
            }
        };
        let case = &mut cases[at];
        case.signals.push(signal);
        case.bytes_needed = case.bytes_needed.max(signal.layout.bytes_needed());
        case.out.signals.push(SignalSeries {
            name: signal.name.clone(),
            unit: signal.unit.clone(),
            values: Vec::new(),
            value_table: signal.value_table.clone(),
        });
    }
    cases
}

/// Decodes `frames` with `databases`.
pub fn decode(frames: &Frames, databases: &[Database]) -> Decoding {
    let mut messages: Vec<Vec<Case<'_>>> = Vec::new();
    let mut by_id: HashMap<FrameId, usize> = HashMap::new();
    let mut by_pgn: HashMap<u32, usize> = HashMap::new();
    for database in databases {
        for message in &database.messages {
            if by_id.contains_key(&message.id) {
                continue;
            }
            by_id.insert(message.id, messages.len());
            if let Some(pgn) = message.id.pgn().filter(|_| database.j1939) {
                by_pgn.entry(pgn).or_insert(messages.len());
            }
            messages.push(cases(message));
        }
    }
    let mut decoding = Decoding::default();
    for i in 0..frames.len() {
        let id = frames.id[i];
        let found = by_id
            .get(&id)
            .or_else(|| id.pgn().and_then(|pgn| by_pgn.get(&pgn)));
        let Some(&at) = found else {
            *decoding.undefined.entry(id).or_default() += 1;
            continue;
        };
        let payload = frames.payload(i);
        let mut short = false;
        for case in &mut messages[at] {
            if case.holds(payload) && !case.take(frames.time_s[i], payload) {
                short = true;
            }
        }
        decoding.short_frames += usize::from(short);
    }
    decoding.groups = messages
        .into_iter()
        .flatten()
        .map(|c| c.out)
        .filter(|g| !g.time_s.is_empty() && !g.signals.is_empty())
        .collect();
    decoding
}

#[cfg(test)]
mod tests {
    use super::*;

    const DBC: &str = r#"VERSION ""

BO_ 291 Brakes: 4 ECU
 SG_ Mux M : 0|8@1+ (1,0) [0|255] "" Vector__XXX
 SG_ PressureFront m1 : 8|16@1+ (0.01,0) [0|250] "bar" Vector__XXX
 SG_ PressureRear m2 : 8|16@1+ (0.01,0) [0|250] "bar" Vector__XXX
 SG_ Counter : 31|4@0+ (1,0) [0|15] "" Vector__XXX

BO_ 2364540158 EEC1: 8 Vector__XXX
 SG_ EngineSpeed : 24|16@1+ (0.125,0) [0|8031.875] "rpm" Vector__XXX
"#;

    fn database() -> Database {
        Database::parse(DBC.as_bytes(), "t.dbc").unwrap()
    }

    const BRAKES: FrameId = FrameId {
        id: 291,
        extended: false,
    };
    const EEC1: FrameId = FrameId {
        id: 0x0CF0_04FE,
        extended: true,
    };

    #[test]
    fn plain_multiplexed_and_extended_frames() {
        let mut frames = Frames::default();
        // Mux 1, front pressure 1234 · 0.01 = 12.34 bar, counter (byte 3's high nibble) 5.
        frames.push(0.0, BRAKES, &[1, 0xD2, 0x04, 0x50]);
        // Mux 2, rear pressure 0x0100 · 0.01 = 2.56 bar, counter 6.
        frames.push(0.01, BRAKES, &[2, 0x00, 0x01, 0x60]);
        // 8000 · 0.125 = 1000 rpm in bytes 3..5.
        frames.push(0.02, EEC1, &[0, 0, 0, 0x40, 0x1F, 0, 0, 0]);
        // The same number as a standard id is another frame: not EEC1.
        frames.push(
            0.03,
            FrameId {
                id: 0x0CF0_04FE & 0x7FF,
                extended: false,
            },
            &[0; 8],
        );
        let decoding = decode(&frames, &[database()]);
        let names: Vec<&str> = decoding.groups.iter().map(|g| g.name.as_str()).collect();
        assert_eq!(
            names,
            ["Brakes", "Brakes [Mux=1]", "Brakes [Mux=2]", "EEC1"]
        );
        let plain = &decoding.groups[0];
        assert_eq!(plain.time_s, [0.0, 0.01]);
        assert_eq!(plain.signals[0].values, [1.0, 2.0]);
        assert_eq!(plain.signals[1].name, "Counter");
        assert_eq!(plain.signals[1].values, [5.0, 6.0]);
        let front = &decoding.groups[1];
        assert_eq!(
            (front.time_s.as_slice(), front.signals[0].unit.as_str()),
            (&[0.0][..], "bar")
        );
        assert!((front.signals[0].values[0] - 12.34).abs() < 1e-12);
        assert!((decoding.groups[2].signals[0].values[0] - 2.56).abs() < 1e-12);
        assert_eq!(decoding.groups[3].signals[0].values, [1000.0]);
        assert_eq!(decoding.undefined.values().sum::<usize>(), 1);
        assert_eq!(decoding.short_frames, 0);
    }

    #[test]
    fn j1939_messages_match_by_parameter_group() {
        let dbc =
            format!("{DBC}\nBA_DEF_  \"ProtocolType\" STRING ;\nBA_ \"ProtocolType\" \"J1939\";\n");
        let db = Database::parse(dbc.as_bytes(), "j1939.dbc").unwrap();
        assert!(db.j1939);
        // EEC1 (PGN 0xF004) from source 0x00 at priority 3: 0x0CF00400.
        let from_engine = FrameId {
            id: 0x0CF0_0400,
            extended: true,
        };
        assert_eq!(from_engine.pgn(), Some(0xF004));
        // PDU1 (format 0xEA < 240): the destination byte is not part of the PGN.
        assert_eq!(
            FrameId {
                id: 0x18EA_00FE,
                extended: true
            }
            .pgn(),
            Some(0xEA00)
        );
        let mut frames = Frames::default();
        frames.push(0.5, from_engine, &[0, 0, 0, 0x40, 0x1F, 0, 0, 0]);
        let decoding = decode(&frames, &[db]);
        assert_eq!(decoding.groups[0].name, "EEC1");
        assert_eq!(decoding.groups[0].signals[0].values, [1000.0]);
        // Without the attribute, only the exact id matches.
        let plain = decode(&frames, &[database()]);
        assert!(plain.groups.is_empty() && plain.undefined.len() == 1);
    }

    #[test]
    fn a_short_frame_gives_no_sample() {
        let mut frames = Frames::default();
        frames.push(0.0, BRAKES, &[1, 0xD2]);
        let decoding = decode(&frames, &[database()]);
        assert_eq!(decoding.short_frames, 1);
        // Mux alone fits in one byte: the plain group still has Counter, which does not.
        assert!(decoding.groups.is_empty(), "{:?}", decoding.groups);
    }

    #[test]
    fn extended_multiplexing_ranges_and_cascades() {
        let dbc = r#"VERSION ""

BO_ 100 Diag: 8 ECU
 SG_ Service M : 0|8@1+ (1,0) [0|255] "" Vector__XXX
 SG_ Sub m1M : 8|8@1+ (1,0) [0|255] "" Vector__XXX
 SG_ Value m2 : 16|16@1+ (1,0) [0|65535] "" Vector__XXX

SG_MUL_VAL_ 100 Sub Service 1-1;
SG_MUL_VAL_ 100 Value Sub 2-4, 9-9;
"#;
        let db = Database::parse(dbc.as_bytes(), "x.dbc").unwrap();
        let id = FrameId {
            id: 100,
            extended: false,
        };
        let mut frames = Frames::default();
        frames.push(0.0, id, &[1, 3, 7, 0, 0, 0, 0, 0]); // Service 1, Sub 3: Value 7
        frames.push(1.0, id, &[1, 9, 8, 0, 0, 0, 0, 0]); // Sub 9 is in range too
        frames.push(2.0, id, &[1, 5, 9, 0, 0, 0, 0, 0]); // Sub 5 is not
        frames.push(3.0, id, &[2, 3, 6, 0, 0, 0, 0, 0]); // Service 2: no Sub, no Value
        let decoding = decode(&frames, &[db]);
        let value = decoding
            .groups
            .iter()
            .find(|g| g.signals[0].name == "Value")
            .unwrap();
        assert_eq!(value.time_s, [0.0, 1.0]);
        assert_eq!(value.signals[0].values, [7.0, 8.0]);
        let sub = decoding
            .groups
            .iter()
            .find(|g| g.signals[0].name == "Sub")
            .unwrap();
        assert_eq!(sub.time_s, [0.0, 1.0, 2.0]);
    }
}
