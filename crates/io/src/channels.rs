//! Every channel of a log as the file holds it, for a person to check what roadid sees
//! against another tool (asammdf, CANape): `roadid channels`.
//!
//! Contract: [`list_channels`] gives, per channel group in the file's order (a CSV file is
//! one group), its master channel first (when it has one), then each numeric channel: its
//! name and unit as written, its sample count, and the least and greatest of its finite
//! values (none when it has none), and whether the group logs raw bus frames (then its
//! channels are the frames' fields; with DBC files, the decoded messages follow as groups
//! of their own). Nothing is resampled, mapped or converted beyond the
//! file's own conversions; text channels (CSV) are listed with their count only.

use roadid_can::Database;

use crate::error::LogError;
use crate::table::{Channel, Values};

/// One channel of a log, summarised.
#[derive(Debug, Clone, PartialEq)]
pub struct ChannelSummary {
    /// The channel group's index in the file (0 for CSV).
    pub group: usize,
    pub name: String,
    pub unit: String,
    pub samples: usize,
    /// The least and greatest finite values, if there are any.
    pub range: Option<(f64, f64)>,
    /// Whether it is its group's master (time) channel.
    pub master: bool,
    /// Whether its group logs raw bus frames (its channels are frame fields, which a DBC
    /// decodes into signals).
    pub bus: bool,
}

impl ChannelSummary {
    fn of(group: usize, channel: &Channel, master: bool, bus: bool) -> ChannelSummary {
        let range = match &channel.values {
            Values::Number(v) => finite_range(v),
            Values::Text(_) => None,
        };
        ChannelSummary {
            group,
            name: channel.name.clone(),
            unit: channel.unit.clone(),
            samples: channel.len(),
            range,
            master,
            bus,
        }
    }
}

/// The least and greatest finite values of `values`.
fn finite_range(values: &[f64]) -> Option<(f64, f64)> {
    let mut finite = values.iter().copied().filter(|v| v.is_finite());
    let first = finite.next()?;
    Some(finite.fold((first, first), |(lo, hi), v| (lo.min(v), hi.max(v))))
}

/// The channels of the log in `bytes` (CSV or MDF); `file` names it in errors. With
/// `databases`, the signals decoded from an MDF4 file's bus frames follow the file's own
/// groups, one group per message.
pub fn list_channels(
    bytes: Vec<u8>,
    file: &str,
    databases: &[Database],
) -> Result<Vec<ChannelSummary>, LogError> {
    let trace = crate::can_trace::is_trace(&bytes);
    if crate::mdf::is_mdf(&bytes) || trace.is_some() {
        let groups = match trace {
            Some(format) => crate::can_trace::read_groups(&bytes, format, file, databases)?,
            None => crate::mdf::read_groups(bytes, file, databases)?,
        };
        let mut out = Vec::new();
        for (g, group) in groups.into_iter().enumerate() {
            let bus = group.bus.is_some();
            if let Some((name, time)) = group.master {
                let master = Channel::number(name, "s", time);
                out.push(ChannelSummary::of(g, &master, true, bus));
            }
            out.extend(
                group
                    .channels
                    .iter()
                    .map(|c| ChannelSummary::of(g, c, false, bus)),
            );
        }
        Ok(out)
    } else {
        let csv = crate::csv_log::read_csv(&bytes, file)?;
        let channels = csv.table.channels.iter().enumerate();
        Ok(channels
            .map(|(i, c)| ChannelSummary::of(0, c, i == 0, false))
            .collect())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_csv_is_one_group_its_first_column_the_master() {
        let csv = b"time,vx [km/h],road\n0,36,dry\n0.5,nan,dry\n1,-3.5,wet\n";
        let list = list_channels(csv.to_vec(), "l.csv", &[]).unwrap();
        fn line(c: &ChannelSummary) -> (&str, &str, usize, Option<(f64, f64)>, bool) {
            (&c.name, &c.unit, c.samples, c.range, c.master)
        }
        assert_eq!(line(&list[0]), ("time", "", 3, Some((0.0, 1.0)), true));
        // NaN is no value: the range is of the finite ones.
        assert_eq!(line(&list[1]), ("vx", "km/h", 3, Some((-3.5, 36.0)), false));
        assert_eq!(line(&list[2]), ("road", "", 3, None, false));
        assert!(list.iter().all(|c| c.group == 0));
    }

    #[test]
    fn no_finite_value_is_no_range() {
        assert_eq!(finite_range(&[f64::NAN, f64::INFINITY]), None);
        assert_eq!(finite_range(&[]), None);
        assert_eq!(finite_range(&[2.0, -1.0, 7.0]), Some((-1.0, 7.0)));
    }
}
