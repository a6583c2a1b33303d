//! A DBC file, parsed ([`crate::dbc`]) and laid out for decoding.
//!
//! Contract: [`Database::parse`] takes a DBC file's bytes (UTF-8, or Windows-1252 as many
//! tools write them) and gives, per message, its identifier (standard or extended), its
//! name, and each signal with its [`Layout`], unit, value table, and the condition under
//! which a frame carries it:
//! - a plain signal is in every frame of its message;
//! - a multiplexed signal (`m3`) is in the frames whose multiplexor (`M`) reads 3;
//! - extended multiplexing (`SG_MUL_VAL_`) gives the switch by name and value ranges, and
//!   a multiplexed multiplexor (`m3M`) cascades: a signal is present only when each
//!   switch up its chain is present and in range.
//!
//! Errors name the file: a syntax error with its line and column, a signal whose bits
//! cannot be read (its message and name), a multiplexor chain that loops.

use std::collections::HashMap;

use crate::dbc::{Dbc, Message, Mux, Signal};
use crate::error::DbcError;
pub use crate::frame_id::FrameId;
use crate::layout::{Kind, Layout};

/// A switch value range a multiplexed signal needs, on the signal at `switch`.
#[derive(Debug, Clone, PartialEq)]
pub struct Requirement {
    pub switch: usize,
    pub min: u64,
    pub max: u64,
}

/// One signal of a message, ready to decode.
#[derive(Debug, Clone, PartialEq)]
pub struct SignalPlan {
    pub name: String,
    pub unit: String,
    pub layout: Layout,
    /// Every switch range that must hold for a frame to carry the signal; empty for a
    /// plain signal.
    pub requires: Vec<Requirement>,
    /// The DBC's value table (`VAL_`): raw value and its text.
    pub value_table: Vec<(i64, String)>,
}

/// One message of a DBC, ready to decode.
#[derive(Debug, Clone, PartialEq)]
pub struct MessagePlan {
    pub id: FrameId,
    pub name: String,
    pub signals: Vec<SignalPlan>,
}

/// A parsed DBC file.
#[derive(Debug, Clone, PartialEq)]
pub struct Database {
    /// The file's name, for messages.
    pub file: String,
    pub messages: Vec<MessagePlan>,
    /// An SAE J1939 database (`BA_ "ProtocolType" "J1939"`): its extended messages match
    /// frames by parameter group number, whatever their priority and source address.
    pub j1939: bool,
}

/// The DBC text: UTF-8 as it is, else Windows-1252.
fn text(bytes: &[u8]) -> std::borrow::Cow<'_, str> {
    match std::str::from_utf8(bytes) {
        Ok(text) => std::borrow::Cow::Borrowed(text),
        Err(_) => std::borrow::Cow::Owned(windows_1252(bytes)),
    }
}

/// Windows-1252 text: Latin-1 but for 0x80-0x9F, where it has typographic signs.
fn windows_1252(bytes: &[u8]) -> String {
    const HIGH: [char; 32] = [
        '€', '\u{81}', '‚', 'ƒ', '„', '…', '†', '‡', 'ˆ', '‰', 'Š', '‹', 'Œ', '\u{8d}', 'Ž',
        '\u{8f}', '\u{90}', '‘', '’', '“', '”', '•', '–', '—', '˜', '™', 'š', '›', 'œ', '\u{9d}',
        'ž', 'Ÿ',
    ];
    bytes
        .iter()
        .map(|&b| match b {
            0x80..=0x9F => HIGH[usize::from(b - 0x80)],
            _ => char::from(b),
        })
        .collect()
}

impl Database {
    /// Parses a DBC file; `file` names it in errors.
    pub fn parse(bytes: &[u8], file: &str) -> Result<Database, DbcError> {
        let text = text(bytes);
        let dbc = crate::dbc::parse(&text).map_err(|e| DbcError::Syntax {
            file: file.to_string(),
            line: e.line,
            column: e.column,
            expected: format!("expected {}", e.expected),
        })?;
        Database::plan(&dbc, file)
    }

    /// The database of a parsed DBC: each signal laid out, with its conditions.
    pub fn plan(dbc: &Dbc, file: &str) -> Result<Database, DbcError> {
        let messages = dbc
            .messages
            .iter()
            .map(|m| plan_message(dbc, m, file))
            .collect::<Result<_, _>>()?;
        Ok(Database {
            file: file.to_string(),
            messages,
            j1939: dbc.j1939,
        })
    }

    /// The identifiers of its messages, in the file's order.
    pub fn ids(&self) -> impl Iterator<Item = FrameId> + '_ {
        self.messages.iter().map(|m| m.id)
    }
}

fn kind(dbc: &Dbc, id: FrameId, signal: &Signal) -> Kind {
    let float = dbc
        .float_signals
        .iter()
        .find(|(m, s, _)| *m == id && *s == signal.name)
        .map(|f| f.2);
    match (float, signal.signed) {
        (Some(1), _) => Kind::Float32,
        (Some(2), _) => Kind::Float64,
        (_, true) => Kind::Signed,
        (_, false) => Kind::Unsigned,
    }
}

fn value_table(dbc: &Dbc, id: FrameId, name: &str) -> Vec<(i64, String)> {
    dbc.value_tables
        .iter()
        .find(|v| v.message == id && v.signal == name)
        .map(|v| v.entries.clone())
        .unwrap_or_default()
}

fn plan_message(dbc: &Dbc, message: &Message, file: &str) -> Result<MessagePlan, DbcError> {
    let signals = &message.signals;
    let index: HashMap<&str, usize> = signals
        .iter()
        .enumerate()
        .map(|(i, s)| (s.name.as_str(), i))
        .collect();
    // Each signal's own switch and ranges: SG_MUL_VAL_ where the DBC has it, else the
    // message's multiplexor and the signal's `m` value.
    let multiplexor = signals.iter().position(|s| s.mux == Mux::Multiplexor);
    let own: Vec<Option<Vec<Requirement>>> = signals
        .iter()
        .map(|s| own_requirements(dbc, message, s, &index, multiplexor))
        .collect();
    let mut plans = Vec::with_capacity(signals.len());
    for (i, signal) in signals.iter().enumerate() {
        let problem = |reason: String| DbcError::Signal {
            file: file.to_string(),
            message: message.name.clone(),
            signal: signal.name.clone(),
            reason,
        };
        let layout = Layout::new(
            signal.start,
            signal.size,
            signal.big_endian,
            kind(dbc, message.id, signal),
            signal.factor,
            signal.offset,
        )
        .map_err(|e| problem(e.to_string()))?;
        let requires = chain(&own, i).ok_or_else(|| problem("its multiplexors loop".into()))?;
        plans.push(SignalPlan {
            name: signal.name.clone(),
            unit: signal.unit.clone(),
            layout,
            requires,
            value_table: value_table(dbc, message.id, &signal.name),
        });
    }
    Ok(MessagePlan {
        id: message.id,
        name: message.name.clone(),
        signals: plans,
    })
}

/// A signal's own switch requirements, without its switch's; `None` for a multiplexed
/// signal whose switch is missing from its message (it can never be decoded, so it is
/// given an unsatisfiable range).
fn own_requirements(
    dbc: &Dbc,
    message: &Message,
    signal: &Signal,
    index: &HashMap<&str, usize>,
    multiplexor: Option<usize>,
) -> Option<Vec<Requirement>> {
    let extended: Vec<Requirement> = dbc
        .extended_mux
        .iter()
        .filter(|e| e.message == message.id && e.signal == signal.name)
        .flat_map(|e| {
            let switch = index.get(e.switch.as_str()).copied();
            e.ranges.iter().map(move |&(min, max)| (switch, min, max))
        })
        .filter_map(|(switch, min, max)| {
            Some(Requirement {
                switch: switch?,
                min,
                max,
            })
        })
        .collect();
    if !extended.is_empty() {
        return Some(extended);
    }
    match signal.mux {
        Mux::Multiplexed(v) | Mux::Both(v) => Some(vec![Requirement {
            switch: multiplexor?,
            min: v,
            max: v,
        }]),
        _ => Some(Vec::new()),
    }
}

/// The requirements of signal `i` and of each switch up its chain, or `None` when the
/// chain loops. Several ranges on one switch are alternatives (any holds); ranges on
/// different switches must all hold.
fn chain(own: &[Option<Vec<Requirement>>], i: usize) -> Option<Vec<Requirement>> {
    let mut all = Vec::new();
    let mut at = i;
    for _ in 0..=own.len() {
        let Some(requirements) = &own[at] else {
            // The switch is missing: a range no value lies in.
            all.push(Requirement {
                switch: i,
                min: 1,
                max: 0,
            });
            return Some(all);
        };
        let Some(next) = requirements.first().map(|r| r.switch) else {
            return Some(all);
        };
        all.extend(requirements.iter().cloned());
        at = next;
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    const DBC: &str = r#"VERSION ""

BO_ 291 Brakes: 8 ECU
 SG_ Mux M : 0|8@1+ (1,0) [0|255] "" Vector__XXX
 SG_ PressureFront m1 : 8|16@1+ (0.01,0) [0|250] "bar" Vector__XXX
 SG_ PressureRear m2 : 8|16@1+ (0.01,0) [0|250] "bar" Vector__XXX
 SG_ Valid : 63|1@1+ (1,0) [0|1] "" Vector__XXX

BO_ 2364540158 EEC1: 8 Vector__XXX
 SG_ EngineSpeed : 24|16@1+ (0.125,0) [0|8031.875] "rpm" Vector__XXX

VAL_ 291 Valid 0 "Invalid" 1 "Valid" ;
"#;

    #[test]
    fn messages_ids_and_multiplexing() {
        let db = Database::parse(DBC.as_bytes(), "brakes.dbc").unwrap();
        let ids: Vec<FrameId> = db.ids().collect();
        // 2364540158 = 0x8CF004FE: bit 31 marks an extended id, 0x0CF004FE.
        assert_eq!(
            ids,
            [
                FrameId {
                    id: 291,
                    extended: false
                },
                FrameId {
                    id: 0x0CF0_04FE,
                    extended: true
                }
            ]
        );
        let brakes = &db.messages[0];
        let requires: Vec<&[Requirement]> = brakes
            .signals
            .iter()
            .map(|s| s.requires.as_slice())
            .collect();
        let on_mux = |v| {
            vec![Requirement {
                switch: 0,
                min: v,
                max: v,
            }]
        };
        assert_eq!(requires[0], &[] as &[Requirement]);
        assert_eq!(requires[1], on_mux(1).as_slice());
        assert_eq!(requires[2], on_mux(2).as_slice());
        assert_eq!(brakes.signals[1].unit, "bar");
        assert_eq!(
            brakes.signals[3].value_table,
            [(0, "Invalid".to_string()), (1, "Valid".to_string())]
        );
        assert_eq!(ids[1].to_string(), "0x0CF004FEx");
    }

    #[test]
    fn a_syntax_error_names_its_line() {
        let broken = DBC.replace(" SG_ Valid : 63|1@1+", " SG_ Valid : 63|1@1+ (1,0 [0|1]");
        let message = Database::parse(broken.as_bytes(), "broken.dbc")
            .unwrap_err()
            .to_string();
        assert!(message.starts_with("broken.dbc: line 7"), "{message}");
    }

    #[test]
    fn a_signal_that_cannot_be_read_is_named() {
        let wide = DBC.replace("24|16@1+ (0.125", "24|72@1+ (0.125");
        let message = Database::parse(wide.as_bytes(), "wide.dbc")
            .unwrap_err()
            .to_string();
        assert!(
            message.contains("EEC1") && message.contains("EngineSpeed"),
            "{message}"
        );
        assert!(message.contains("72 bits"), "{message}");
    }

    #[test]
    fn windows_1252_text_is_read() {
        let mut bytes = DBC.replace("\"bar\"", "\"\u{b0}C\"").into_bytes();
        // "°" is 0xC2 0xB0 in UTF-8 and 0xB0 in Windows-1252.
        let at = bytes.windows(2).position(|w| w == [0xC2, 0xB0]).unwrap();
        bytes.remove(at);
        let db = Database::parse(&bytes, "latin.dbc").unwrap();
        assert_eq!(db.messages[0].signals[1].unit, "\u{b0}C");
    }
}
