//! A format-neutral table of named channels: what every log format reads into and writes from.
//!
//! Contract: every channel has [`Table::rows`] values; numeric channels keep NaN as
//! NaN (the estimator skips and counts such samples); text channels hold labels
//! such as `road_true`.

#[derive(Debug, Clone, PartialEq)]
pub enum Values {
    Number(Vec<f64>),
    Text(Vec<String>),
}

impl Values {
    /// No values, of the same kind, with room for `capacity`.
    pub(crate) fn empty_like(&self, capacity: usize) -> Values {
        match self {
            Values::Number(_) => Values::Number(Vec::with_capacity(capacity)),
            Values::Text(_) => Values::Text(Vec::with_capacity(capacity)),
        }
    }

    /// How many values there are.
    pub(crate) fn len(&self) -> usize {
        match self {
            Values::Number(v) => v.len(),
            Values::Text(v) => v.len(),
        }
    }

    /// `more` appended, where it is of the same kind.
    pub(crate) fn append(&mut self, more: Values) {
        match (self, more) {
            (Values::Number(v), Values::Number(m)) => v.extend(m),
            (Values::Text(v), Values::Text(m)) => v.extend(m),
            _ => {}
        }
    }

    /// Room for `more` values beyond those there.
    pub(crate) fn reserve(&mut self, more: usize) {
        match self {
            Values::Number(v) => v.reserve_exact(more),
            Values::Text(v) => v.reserve_exact(more),
        }
    }
}

#[derive(Debug, Clone, PartialEq)]
pub struct Channel {
    pub name: String,
    /// The unit as written in the header (`[km/h]`), empty when none was given.
    pub unit: String,
    pub values: Values,
}

impl Channel {
    pub fn number(name: impl Into<String>, unit: impl Into<String>, values: Vec<f64>) -> Self {
        Self {
            name: name.into(),
            unit: unit.into(),
            values: Values::Number(values),
        }
    }

    pub fn text(name: impl Into<String>, values: Vec<String>) -> Self {
        Self {
            name: name.into(),
            unit: String::new(),
            values: Values::Text(values),
        }
    }

    pub fn len(&self) -> usize {
        match &self.values {
            Values::Number(v) => v.len(),
            Values::Text(v) => v.len(),
        }
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    pub fn numbers(&self) -> Option<&[f64]> {
        match &self.values {
            Values::Number(v) => Some(v),
            Values::Text(_) => None,
        }
    }
}

#[derive(Debug, Clone, Default, PartialEq)]
pub struct Table {
    pub channels: Vec<Channel>,
    /// The channel the file itself says is time (an MDF master channel, found by its
    /// channel type, whatever its name), if the file says.
    pub time_base: Option<usize>,
    /// What reading the file did beyond parsing it, one line each for a person (an
    /// unfinalised MDF4 finalised in memory).
    pub notes: Vec<String>,
    /// The file's channels that were not read (a big file is read only in the channels
    /// its mapping uses: [`crate::mdf_select`]), in the file's order.
    pub unread: Vec<UnreadChannel>,
}

/// A channel the file has and the table does not hold: its name, unit, and place among
/// all of the file's channels (as the whole table would list them).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct UnreadChannel {
    pub name: String,
    pub unit: String,
    pub position: usize,
}

impl Table {
    pub fn rows(&self) -> usize {
        self.channels.first().map_or(0, Channel::len)
    }

    /// The channel of that name, compared without regard to ASCII case.
    pub fn channel(&self, name: &str) -> Option<&Channel> {
        self.channels
            .iter()
            .find(|c| c.name.eq_ignore_ascii_case(name))
    }

    /// Every channel's name, the unread ones too, in the file's order.
    pub fn names(&self) -> Vec<&str> {
        let mut names = Vec::with_capacity(self.channels.len() + self.unread.len());
        let mut read = self.channels.iter().map(|c| c.name.as_str());
        for u in &self.unread {
            while names.len() < u.position {
                match read.next() {
                    Some(name) => names.push(name),
                    None => break,
                }
            }
            names.push(u.name.as_str());
        }
        names.extend(read);
        names
    }
}
