//! Every channel of a log as the file holds it, for a person to check what roadid sees
//! against another tool (asammdf, CANape): `roadid channels`.
//!
//! Contract: [`list_channels`] gives, per channel group in the file's order (a CSV file is
//! one group), its master channel first (when it has one), then each numeric channel: its
//! name and unit as written, its sample count, and the least and greatest of its finite
//! values (none when it has none). Nothing is resampled, mapped or converted beyond the
//! file's own conversions; text channels (CSV) are listed with their count only.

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
}

impl ChannelSummary {
    fn of(group: usize, channel: &Channel, master: bool) -> ChannelSummary {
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
        }
    }
}

/// The least and greatest finite values of `values`.
fn finite_range(values: &[f64]) -> Option<(f64, f64)> {
    let mut finite = values.iter().copied().filter(|v| v.is_finite());
    let first = finite.next()?;
    Some(finite.fold((first, first), |(lo, hi), v| (lo.min(v), hi.max(v))))
}

/// The channels of the log in `bytes` (CSV or MDF4); `file` names it in errors.
pub fn list_channels(bytes: Vec<u8>, file: &str) -> Result<Vec<ChannelSummary>, LogError> {
    if crate::mdf::is_mdf(&bytes) {
        let groups = crate::mdf::read_groups(bytes, file)?;
        let mut out = Vec::new();
        for (g, group) in groups.into_iter().enumerate() {
            if let Some((name, time)) = group.master {
                out.push(ChannelSummary::of(
                    g,
                    &Channel::number(name, "s", time),
                    true,
                ));
            }
            out.extend(
                group
                    .channels
                    .iter()
                    .map(|c| ChannelSummary::of(g, c, false)),
            );
        }
        Ok(out)
    } else {
        let csv = crate::csv_log::read_csv(&bytes, file)?;
        let channels = csv.table.channels.iter().enumerate();
        Ok(channels
            .map(|(i, c)| ChannelSummary::of(0, c, i == 0))
            .collect())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_csv_is_one_group_its_first_column_the_master() {
        let csv = b"time,vx [km/h],road\n0,36,dry\n0.5,nan,dry\n1,-3.5,wet\n";
        let list = list_channels(csv.to_vec(), "l.csv").unwrap();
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
