//! A DBC file, parsed by `can-dbc` and laid out for decoding.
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

use can_dbc::{
    ByteOrder, Dbc, MessageId, MultiplexIndicator, SignalExtendedValueType, ValueDescription,
    ValueType,
};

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

fn frame_id(id: MessageId) -> FrameId {
    match id {
        MessageId::Standard(id) => FrameId {
            id: u32::from(id),
            extended: false,
        },
        MessageId::Extended(id) => FrameId { id, extended: true },
    }
}

/// The DBC text: UTF-8 as it is, else Windows-1252.
fn text(bytes: &[u8]) -> std::borrow::Cow<'_, str> {
    match std::str::from_utf8(bytes) {
        Ok(text) => std::borrow::Cow::Borrowed(text),
        Err(_) => can_dbc::encodings::WINDOWS_1252.decode(bytes).0,
    }
}

impl Database {
    /// Parses a DBC file; `file` names it in errors.
    pub fn parse(bytes: &[u8], file: &str) -> Result<Database, DbcError> {
        let text = text(bytes);
        let dbc = Dbc::try_from(text.as_ref()).map_err(|e| DbcError::from_parser(file, e))?;
        let messages = dbc
            .messages
            .iter()
            .map(|m| plan_message(&dbc, m, file))
            .collect::<Result<_, _>>()?;
        let j1939 = dbc.attribute_values_database.iter().any(|a| {
            a.name == "ProtocolType"
                && matches!(&a.value, can_dbc::AttributeValue::String(p) if p == "J1939")
        });
        Ok(Database {
            file: file.to_string(),
            messages,
            j1939,
        })
    }

    /// The identifiers of its messages, in the file's order.
    pub fn ids(&self) -> impl Iterator<Item = FrameId> + '_ {
        self.messages.iter().map(|m| m.id)
    }
}

fn kind(dbc: &Dbc, id: MessageId, signal: &can_dbc::Signal) -> Kind {
    let float = dbc
        .signal_extended_value_type_list
        .iter()
        .find(|t| t.message_id == id && t.signal_name == signal.name)
        .map(|t| t.signal_extended_value_type);
    match (float, signal.value_type) {
        (Some(SignalExtendedValueType::IEEEfloat32Bit), _) => Kind::Float32,
        (Some(SignalExtendedValueType::IEEEdouble64bit), _) => Kind::Float64,
        (_, ValueType::Signed) => Kind::Signed,
        (_, ValueType::Unsigned) => Kind::Unsigned,
    }
}

fn value_table(dbc: &Dbc, id: MessageId, name: &str) -> Vec<(i64, String)> {
    dbc.value_descriptions
        .iter()
        .find_map(|v| match v {
            ValueDescription::Signal {
                message_id,
                name: signal,
                value_descriptions,
            } if *message_id == id && signal == name => Some(
                value_descriptions
                    .iter()
                    .map(|d| (d.id, d.description.clone()))
                    .collect(),
            ),
            _ => None,
        })
        .unwrap_or_default()
}

fn plan_message(
    dbc: &Dbc,
    message: &can_dbc::Message,
    file: &str,
) -> Result<MessagePlan, DbcError> {
    let signals = &message.signals;
    let index: HashMap<&str, usize> = signals
        .iter()
        .enumerate()
        .map(|(i, s)| (s.name.as_str(), i))
        .collect();
    // Each signal's own switch and ranges: SG_MUL_VAL_ where the DBC has it, else the
    // message's multiplexor and the signal's `m` value.
    let multiplexor = signals
        .iter()
        .position(|s| s.multiplexer_indicator == MultiplexIndicator::Multiplexor);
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
            signal.start_bit,
            signal.size,
            signal.byte_order == ByteOrder::BigEndian,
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
        id: frame_id(message.id),
        name: message.name.clone(),
        signals: plans,
    })
}

/// A signal's own switch requirements, without its switch's; `None` for a multiplexed
/// signal whose switch is missing from its message (it can never be decoded, so it is
/// given an unsatisfiable range).
fn own_requirements(
    dbc: &Dbc,
    message: &can_dbc::Message,
    signal: &can_dbc::Signal,
    index: &HashMap<&str, usize>,
    multiplexor: Option<usize>,
) -> Option<Vec<Requirement>> {
    let extended: Vec<Requirement> = dbc
        .extended_multiplex
        .iter()
        .filter(|e| e.message_id == message.id && e.signal_name == signal.name)
        .flat_map(|e| {
            let switch = index.get(e.multiplexor_signal_name.as_str()).copied();
            e.mappings
                .iter()
                .map(move |m| (switch, m.min_value, m.max_value))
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
    match signal.multiplexer_indicator {
        MultiplexIndicator::MultiplexedSignal(v)
        | MultiplexIndicator::MultiplexorAndMultiplexedSignal(v) => Some(vec![Requirement {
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
