//! The columns of an identification result, by name.
//!
//! Contract:
//! - [`Column::ALL`] is every column in the order the CSV output writes them by default;
//!   its first nine are roadid's result contract, the rest are extras.
//! - [`Column::TRUTH`] (`road_true`, `mu_max_true`) are the truth the engineer marked on
//!   the log, written only with it ([`crate::OutputOptions::with_truth`]).
//! - [`parse_columns`] reads a `--columns a,b,c` list: the named columns in that order,
//!   each once. An unknown or repeated name, or an empty list, is an error that names it
//!   and lists the known columns.

use roadid_core::WheelEstimate;

use crate::error::ResultsError;

/// One column of an identification result (one row per sample and wheel).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Column {
    /// The sample's time \[s\].
    Time,
    /// `fl`, `fr`, `rl` or `rr`.
    Wheel,
    /// Longitudinal slip ratio.
    Slip,
    /// Utilised friction, Fx/Fz.
    Mu,
    /// Estimated longitudinal tyre force \[N\].
    Fx,
    /// Normal load \[N\].
    Fz,
    /// The recognised road's name.
    Road,
    /// The identified maximum friction coefficient.
    MuMax,
    /// The slip at μmax.
    SOp,
    /// The identification's confidence, 0 to 1.
    Confidence,
    /// The lowest μmax the window's samples allow: the identification's band, or the
    /// largest |μ| seen where nothing is identified.
    MuMaxLo,
    /// The highest μmax the window's samples allow (identified only).
    MuMaxHi,
    /// The largest |μ| in the recognition window: the certain lower bound on μmax.
    MuSeen,
    /// The locked wheels' sliding friction from the deceleration (locked wheels only).
    MuSliding,
    /// μmax of the recognised road in the table.
    MuMaxTable,
    /// The fitted scale of the road's curve.
    Scale,
    /// The scale's standard error.
    ScaleStd,
    /// The slip a controller should aim at.
    TargetSlip,
    /// The sample's quality flags, joined by `|`.
    Flags,
    /// The road the truth marks give the sample (empty where no mark covers it).
    RoadTrue,
    /// The μmax the truth marks give the sample: the marked value, or the marked road's.
    MuMaxTrue,
}

impl Column {
    /// Every column, in the default order.
    pub const ALL: [Column; 19] = [
        Column::Time,
        Column::Wheel,
        Column::Slip,
        Column::Mu,
        Column::Fx,
        Column::Fz,
        Column::Road,
        Column::MuMax,
        Column::SOp,
        Column::Confidence,
        Column::MuMaxLo,
        Column::MuMaxHi,
        Column::MuSeen,
        Column::MuSliding,
        Column::MuMaxTable,
        Column::Scale,
        Column::ScaleStd,
        Column::TargetSlip,
        Column::Flags,
    ];

    /// The truth's columns, after [`Column::ALL`] where a log has marks.
    pub const TRUTH: [Column; 2] = [Column::RoadTrue, Column::MuMaxTrue];

    /// The column's name in the CSV header.
    pub fn name(self) -> &'static str {
        match self {
            Column::Time => "time",
            Column::Wheel => "wheel",
            Column::Slip => "slip",
            Column::Mu => "mu",
            Column::Fx => "fx",
            Column::Fz => "fz",
            Column::Road => "road",
            Column::MuMax => "mu_max",
            Column::SOp => "s_op",
            Column::Confidence => "confidence",
            Column::MuMaxLo => "mu_max_lo",
            Column::MuMaxHi => "mu_max_hi",
            Column::MuSeen => "mu_seen",
            Column::MuSliding => "mu_sliding",
            Column::MuMaxTable => "mu_max_table",
            Column::Scale => "scale",
            Column::ScaleStd => "scale_std",
            Column::TargetSlip => "target_slip",
            Column::Flags => "flags",
            Column::RoadTrue => "road_true",
            Column::MuMaxTrue => "mu_max_true",
        }
    }

    /// Whether the column is an estimate's number ([`Column::number`]); `time`, `wheel`,
    /// `road`, `flags` and the truth's are not.
    pub fn is_number(self) -> bool {
        !matches!(
            self,
            Column::Time
                | Column::Wheel
                | Column::Road
                | Column::Flags
                | Column::RoadTrue
                | Column::MuMaxTrue
        )
    }

    /// The column's number in an estimate: `None` where the estimate has none (no
    /// identification yet, not finite) and for the columns that are not an estimate's
    /// number (`time`, `wheel`, `road`, `flags`). Every writer reads its numbers here.
    pub fn number(self, e: &WheelEstimate) -> Option<f64> {
        let id = e.identification;
        let v = match self {
            Column::Slip => e.slip,
            Column::Mu => e.mu,
            Column::Fx => e.fx_n,
            Column::Fz => e.fz_n,
            Column::MuMax => id.map(|d| d.mu_max),
            Column::SOp => id.map(|d| d.optimal_slip),
            Column::Confidence => id.map(|d| d.confidence),
            Column::MuMaxLo => id.map(|d| d.mu_max_lo).or(e.mu_seen),
            Column::MuMaxHi => id.map(|d| d.mu_max_hi),
            Column::MuSeen => e.mu_seen,
            Column::MuSliding => e.mu_sliding,
            Column::MuMaxTable => id.map(|d| d.mu_max_table),
            Column::Scale => id.map(|d| d.scale),
            Column::ScaleStd => id.map(|d| d.scale_std()),
            Column::TargetSlip => Some(e.target_slip),
            Column::Time
            | Column::Wheel
            | Column::Road
            | Column::Flags
            | Column::RoadTrue
            | Column::MuMaxTrue => None,
        };
        v.filter(|v| v.is_finite())
    }

    /// The column named `name` (as in the header, any case).
    pub fn from_name(name: &str) -> Option<Column> {
        (Column::ALL.into_iter().chain(Column::TRUTH)).find(|c| c.name().eq_ignore_ascii_case(name))
    }
}

/// The header line's names of every column, the truth's last, joined by commas.
pub fn all_names() -> String {
    let all = Column::ALL.into_iter().chain(Column::TRUTH);
    all.map(Column::name).collect::<Vec<_>>().join(",")
}

/// The columns a `--columns` list names, in its order.
pub fn parse_columns(list: &str) -> Result<Vec<Column>, ResultsError> {
    let mut columns = Vec::new();
    for name in list.split(',').map(str::trim) {
        let column = Column::from_name(name).ok_or_else(|| ResultsError::UnknownColumn {
            name: name.to_string(),
            known: all_names(),
        })?;
        if columns.contains(&column) {
            return Err(ResultsError::RepeatedColumn {
                name: column.name(),
            });
        }
        columns.push(column);
    }
    Ok(columns)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_read_back_and_lists_keep_their_order() {
        for c in Column::ALL.into_iter().chain(Column::TRUTH) {
            assert_eq!(Column::from_name(c.name()), Some(c));
        }
        assert_eq!(
            parse_columns("road, TIME,wheel").unwrap(),
            [Column::Road, Column::Time, Column::Wheel]
        );
    }

    #[test]
    fn unknown_repeated_and_empty_names_are_errors() {
        let unknown = parse_columns("time,mux").unwrap_err().to_string();
        assert!(
            unknown.contains("mux") && unknown.contains("mu_max_table"),
            "{unknown}"
        );
        let twice = parse_columns("road,road").unwrap_err().to_string();
        assert!(twice.contains("road"), "{twice}");
        assert!(parse_columns("").is_err());
    }
}
