//! The parts of a DBC file that decode frames, read from its text.
//!
//! Contract: [`parse`] reads messages (`BO_`) and their signals (`SG_`), value tables
//! (`VAL_`), extended multiplexing (`SG_MUL_VAL_`), float signals (`SIG_VALTYPE_`) and the
//! database's `ProtocolType` attribute (`BA_`); every other statement (comments, nodes,
//! attributes, environment variables, …) is passed over, quoted text spanning lines
//! included. A `BO_` or `SG_` line that does not read is an error with its line and
//! column and what was expected there; so is a message id over 29 bits without the
//! extended flag (bit 31). An id over 11 bits without the flag is read as extended.
//!
//! `can-dbc` parses the whole grammar, and the tests check that this reader gives what it
//! gives on the corpus's DBCs and cantools' 90 test DBCs; it is not used at run time
//! because its parser adds half a megabyte to each wasm (docs/log-input.md).

use crate::frame_id::FrameId;

/// How a signal takes part in multiplexing.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mux {
    Plain,
    /// `M`: the message's multiplexor.
    Multiplexor,
    /// `m3`: present when the multiplexor reads 3.
    Multiplexed(u64),
    /// `m3M`: present when the multiplexor reads 3, and itself a multiplexor.
    Both(u64),
}

/// One `SG_` line.
#[derive(Debug, Clone, PartialEq)]
pub struct Signal {
    pub name: String,
    pub mux: Mux,
    pub start: u64,
    pub size: u64,
    pub big_endian: bool,
    pub signed: bool,
    pub factor: f64,
    pub offset: f64,
    pub unit: String,
}

/// One `BO_` line and its signals.
#[derive(Debug, Clone, PartialEq)]
pub struct Message {
    pub id: FrameId,
    pub name: String,
    pub size: u64,
    pub signals: Vec<Signal>,
}

/// One `SG_MUL_VAL_` statement: the signal, its switch, and the switch's ranges.
#[derive(Debug, Clone, PartialEq)]
pub struct ExtendedMux {
    pub message: FrameId,
    pub signal: String,
    pub switch: String,
    pub ranges: Vec<(u64, u64)>,
}

/// One `VAL_` statement of a signal: its raw values' texts.
#[derive(Debug, Clone, PartialEq)]
pub struct ValueTable {
    pub message: FrameId,
    pub signal: String,
    pub entries: Vec<(i64, String)>,
}

/// What of a DBC file decodes frames.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Dbc {
    pub messages: Vec<Message>,
    pub value_tables: Vec<ValueTable>,
    pub extended_mux: Vec<ExtendedMux>,
    /// `SIG_VALTYPE_`: (message, signal, 1 for IEEE float, 2 for double).
    pub float_signals: Vec<(FrameId, String, u8)>,
    /// The database's `ProtocolType` attribute is "J1939".
    pub j1939: bool,
}

/// Where and why a DBC line does not read.
#[derive(Debug, Clone, PartialEq)]
pub struct SyntaxError {
    pub line: usize,
    pub column: usize,
    pub expected: String,
}

#[derive(Debug, Clone, PartialEq)]
enum Token<'a> {
    Word(&'a str),
    Number(&'a str),
    Text(&'a str),
    Punct(char),
}

/// A statement's tokens, each with its column.
struct Tokens<'a> {
    items: Vec<(Token<'a>, usize)>,
    at: usize,
    line: usize,
    end_column: usize,
}

fn tokenize(text: &str) -> Vec<(Token<'_>, usize)> {
    let bytes = text.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < bytes.len() {
        let c = bytes[i];
        let start = i;
        if c.is_ascii_whitespace() {
            i += 1;
            continue;
        }
        let token = if c == b'"' {
            i += 1;
            while i < bytes.len() && bytes[i] != b'"' {
                i += if bytes[i] == b'\\' { 2 } else { 1 };
            }
            i = (i + 1).min(bytes.len());
            Token::Text(
                text.get(start + 1..i.saturating_sub(1).max(start + 1))
                    .unwrap_or(""),
            )
        } else if c.is_ascii_digit()
            || ((c == b'-' || c == b'+' || c == b'.')
                && bytes
                    .get(i + 1)
                    .is_some_and(|n| n.is_ascii_digit() || *n == b'.'))
        {
            i += 1;
            while i < bytes.len() {
                let d = bytes[i];
                let exponent_sign = (d == b'-' || d == b'+') && matches!(bytes[i - 1], b'e' | b'E');
                if d.is_ascii_digit() || d == b'.' || d == b'e' || d == b'E' || exponent_sign {
                    i += 1;
                } else {
                    break;
                }
            }
            Token::Number(&text[start..i])
        } else if c.is_ascii_alphabetic() || c == b'_' {
            while i < bytes.len() && (bytes[i].is_ascii_alphanumeric() || bytes[i] == b'_') {
                i += 1;
            }
            Token::Word(&text[start..i])
        } else {
            let ch = text[i..].chars().next().unwrap_or(' ');
            i += ch.len_utf8();
            Token::Punct(ch)
        };
        out.push((token, start + 1));
    }
    out
}

impl<'a> Tokens<'a> {
    fn new(text: &'a str, line: usize) -> Tokens<'a> {
        Tokens {
            items: tokenize(text),
            at: 0,
            line,
            end_column: text.len() + 1,
        }
    }

    fn fail<T>(&self, expected: &str) -> Result<T, SyntaxError> {
        let column = self.items.get(self.at).map_or(self.end_column, |t| t.1);
        Err(SyntaxError {
            line: self.line,
            column,
            expected: expected.to_string(),
        })
    }

    fn next(&mut self) -> Option<Token<'a>> {
        let token = self.items.get(self.at).map(|t| t.0.clone());
        self.at += usize::from(token.is_some());
        token
    }

    fn peek(&self) -> Option<&Token<'a>> {
        self.items.get(self.at).map(|t| &t.0)
    }

    /// The next token as `pick` reads it, or an error saying `what` was expected there.
    fn take<T>(
        &mut self,
        what: &str,
        pick: impl FnOnce(&Token<'a>) -> Option<T>,
    ) -> Result<T, SyntaxError> {
        match self.peek().and_then(pick) {
            Some(v) => {
                self.at += 1;
                Ok(v)
            }
            None => self.fail(what),
        }
    }

    fn word(&mut self, what: &str) -> Result<&'a str, SyntaxError> {
        self.take(what, |t| match t {
            Token::Word(w) => Some(*w),
            _ => None,
        })
    }

    fn number<T: std::str::FromStr>(&mut self, what: &str) -> Result<T, SyntaxError> {
        self.take(what, |t| match t {
            Token::Number(n) => n.parse().ok(),
            _ => None,
        })
    }

    fn punct(&mut self, c: char) -> Result<(), SyntaxError> {
        self.take(&format!("'{c}'"), |t| (*t == Token::Punct(c)).then_some(()))
    }

    fn text(&mut self, what: &str) -> Result<&'a str, SyntaxError> {
        self.take(what, |t| match t {
            Token::Text(x) => Some(*x),
            _ => None,
        })
    }
}

/// A DBC message id: bit 31 marks an extended one; so does a number over 11 bits without
/// it (some tools write 29-bit ids so; no standard frame could carry it). Over 29 bits
/// without the flag is no id.
fn message_id(raw: u64) -> Option<FrameId> {
    let raw = u32::try_from(raw).ok()?;
    let (id, extended) = match raw {
        r if r & 0x8000_0000 != 0 => (r & 0x1FFF_FFFF, true),
        0..=0x7FF => (raw, false),
        0x800..=0x1FFF_FFFF => (raw, true),
        _ => return None,
    };
    Some(FrameId { id, extended })
}

fn id(tokens: &mut Tokens<'_>) -> Result<FrameId, SyntaxError> {
    let raw: u64 = tokens.number("a message id")?;
    match message_id(raw) {
        Some(id) => Ok(id),
        None => {
            tokens.at -= 1;
            tokens.fail("a message id of up to 29 bits (bit 31 set for an extended one)")
        }
    }
}

fn message(tokens: &mut Tokens<'_>) -> Result<Message, SyntaxError> {
    let id = id(tokens)?;
    let name = tokens.word("the message's name")?.to_string();
    tokens.punct(':')?;
    let size = tokens.number("the message's size in bytes")?;
    Ok(Message {
        id,
        name,
        size,
        signals: Vec::new(),
    })
}

fn mux(word: &str) -> Option<Mux> {
    if word == "M" {
        return Some(Mux::Multiplexor);
    }
    let rest = word.strip_prefix('m')?;
    if rest.is_empty() {
        return Some(Mux::Plain);
    }
    match rest.strip_suffix('M') {
        Some(value) => value.parse().ok().map(Mux::Both),
        None => rest.parse().ok().map(Mux::Multiplexed),
    }
}

fn signal(tokens: &mut Tokens<'_>) -> Result<Signal, SyntaxError> {
    let name = tokens.word("the signal's name")?.to_string();
    let mux = match tokens.peek() {
        Some(Token::Word(w)) => match mux(w) {
            Some(m) => {
                tokens.at += 1;
                m
            }
            None => return tokens.fail("a multiplex indicator (M, m3 or m3M)"),
        },
        _ => Mux::Plain,
    };
    tokens.punct(':')?;
    let start = tokens.number("the start bit")?;
    tokens.punct('|')?;
    let size = tokens.number("the size in bits")?;
    tokens.punct('@')?;
    let big_endian = tokens.take("the byte order (0 Motorola, 1 Intel)", |t| match t {
        Token::Number("0") => Some(true),
        Token::Number("1") => Some(false),
        _ => None,
    })?;
    let signed = tokens.take("the value type (+ or -)", |t| match t {
        Token::Punct('-') => Some(true),
        Token::Punct('+') => Some(false),
        _ => None,
    })?;
    tokens.punct('(')?;
    let factor = tokens.number("the factor")?;
    tokens.punct(',')?;
    let offset = tokens.number("the offset")?;
    tokens.punct(')')?;
    tokens.punct('[')?;
    tokens.number::<f64>("the minimum")?;
    tokens.punct('|')?;
    tokens.number::<f64>("the maximum")?;
    tokens.punct(']')?;
    let unit = tokens.text("the unit in quotes")?.to_string();
    Ok(Signal {
        name,
        mux,
        start,
        size,
        big_endian,
        signed,
        factor,
        offset,
        unit,
    })
}

/// A statement's message id and signal name, as `VAL_`, `SG_MUL_VAL_` and
/// `SIG_VALTYPE_` begin.
fn message_and_signal<'a>(tokens: &mut Tokens<'a>) -> Option<(FrameId, &'a str)> {
    let Some(Token::Number(raw)) = tokens.next() else {
        return None;
    };
    let id = message_id(raw.parse().ok()?)?;
    match tokens.next() {
        Some(Token::Word(signal)) => Some((id, signal)),
        _ => None,
    }
}

/// `VAL_ id signal (value "text")* ;`; `None` for an environment variable's.
fn value_table(tokens: &mut Tokens<'_>) -> Option<ValueTable> {
    let (id, signal) = message_and_signal(tokens)?;
    let mut entries = Vec::new();
    while let Some(Token::Number(value)) = tokens.peek().cloned() {
        tokens.at += 1;
        let (Ok(value), Some(Token::Text(text))) = (value.parse::<f64>(), tokens.next()) else {
            return None;
        };
        entries.push((value as i64, text.to_string()));
    }
    Some(ValueTable {
        message: id,
        signal: signal.to_string(),
        entries,
    })
}

/// `SG_MUL_VAL_ id signal switch a-b, c-d ;`.
fn extended_mux(tokens: &mut Tokens<'_>) -> Option<ExtendedMux> {
    let (message, signal) = message_and_signal(tokens)?;
    let Some(Token::Word(switch)) = tokens.next() else {
        return None;
    };
    let mut ranges = Vec::new();
    // Ranges read as numbers: `2-4` is the number 2 then the number -4.
    while let Some(Token::Number(low)) = tokens.next() {
        let high = match tokens.next() {
            Some(Token::Number(h)) => h.trim_start_matches('-'),
            _ => return None,
        };
        ranges.push((low.parse().ok()?, high.parse().ok()?));
        if !matches!(tokens.next(), Some(Token::Punct(','))) {
            break;
        }
    }
    Some(ExtendedMux {
        message,
        signal: signal.to_string(),
        switch: switch.to_string(),
        ranges,
    })
}

/// `SIG_VALTYPE_ id signal : n ;`.
fn float_signal(tokens: &mut Tokens<'_>) -> Option<(FrameId, String, u8)> {
    let (id, signal) = message_and_signal(tokens)?;
    if tokens.peek() == Some(&Token::Punct(':')) {
        tokens.at += 1;
    }
    let Some(Token::Number(kind)) = tokens.next() else {
        return None;
    };
    Some((id, signal.to_string(), kind.parse().ok()?))
}

/// The statements of the text, each with its first line: a line, joined with the next
/// ones while a quote is open, and for the statements that end in `;`, until the `;`.
fn statements(text: &str) -> Vec<(usize, String)> {
    let mut out = Vec::new();
    let mut lines = text.lines().enumerate();
    while let Some((i, line)) = lines.next() {
        let mut statement = line.to_string();
        // The statements read here that may run over lines up to their `;` (a keyword
        // alone on its line is one of the `NS_` section's names, not a statement).
        let mut words = statement.split_whitespace();
        let ends_in_semicolon = matches!(
            words.next(),
            Some("VAL_" | "SG_MUL_VAL_" | "SIG_VALTYPE_" | "BA_")
        ) && words.next().is_some();
        loop {
            let open_quote = statement.matches('"').count() % 2 == 1;
            let unterminated = ends_in_semicolon && !outside_quotes_has(&statement, ';');
            if !(open_quote || unterminated) {
                break;
            }
            match lines.next() {
                Some((_, more)) => {
                    statement.push('\n');
                    statement.push_str(more);
                }
                None => break,
            }
        }
        out.push((i + 1, statement));
    }
    out
}

fn outside_quotes_has(text: &str, c: char) -> bool {
    let mut quoted = false;
    text.chars().any(|ch| {
        if ch == '"' {
            quoted = !quoted;
        }
        !quoted && ch == c
    })
}

/// Reads a DBC file's text.
pub fn parse(text: &str) -> Result<Dbc, SyntaxError> {
    let mut dbc = Dbc::default();
    for (line, statement) in statements(text) {
        let mut tokens = Tokens::new(&statement, line);
        let Some(Token::Word(keyword)) = tokens.next() else {
            continue;
        };
        match keyword {
            "BO_" => dbc.messages.push(message(&mut tokens)?),
            "SG_" => {
                let signal = signal(&mut tokens)?;
                match dbc.messages.last_mut() {
                    Some(m) => m.signals.push(signal),
                    None => {
                        tokens.at = 0;
                        return tokens.fail("a BO_ message before its signals");
                    }
                }
            }
            "VAL_" => dbc.value_tables.extend(value_table(&mut tokens)),
            "SG_MUL_VAL_" => dbc.extended_mux.extend(extended_mux(&mut tokens)),
            "SIG_VALTYPE_" => dbc.float_signals.extend(float_signal(&mut tokens)),
            "BA_" => {
                let (name, value) = (tokens.next(), tokens.next());
                if (name, value)
                    == (
                        Some(Token::Text("ProtocolType")),
                        Some(Token::Text("J1939")),
                    )
                {
                    dbc.j1939 = true;
                }
            }
            _ => {}
        }
    }
    Ok(dbc)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_words_texts_and_punctuation() {
        let tokens: Vec<Token<'_>> =
            tokenize(r#"SG_ S m3M : 7|16@0- (1E-006,-1.5) [-90|90] "°C" X"#)
                .into_iter()
                .map(|t| t.0)
                .collect();
        use Token::{Number as N, Punct as P, Word as W};
        assert_eq!(
            tokens,
            [
                W("SG_"),
                W("S"),
                W("m3M"),
                P(':'),
                N("7"),
                P('|'),
                N("16"),
                P('@'),
                N("0"),
                P('-'),
                P('('),
                N("1E-006"),
                P(','),
                N("-1.5"),
                P(')'),
                P('['),
                N("-90"),
                P('|'),
                N("90"),
                P(']'),
                Token::Text("°C"),
                W("X")
            ]
        );
    }

    #[test]
    fn a_comment_over_lines_is_passed_over() {
        let text =
            "CM_ SG_ 1 S \"first line;\nBO_ 2 Not: 8 X\nstill the comment\";\nBO_ 3 Real: 8 X\n";
        let dbc = parse(text).unwrap();
        let names: Vec<&str> = dbc.messages.iter().map(|m| m.name.as_str()).collect();
        assert_eq!(names, ["Real"]);
    }

    #[test]
    fn a_bad_signal_line_says_where() {
        let text = "BO_ 1 M: 8 X\n SG_ S : 0|8@2+ (1,0) [0|1] \"\" X\n";
        let e = parse(text).unwrap_err();
        assert_eq!((e.line, e.column), (2, 14));
        assert!(e.expected.contains("byte order"), "{e:?}");
    }
}
