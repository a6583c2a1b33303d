//! Which samples and columns a result file holds, whatever its format.
//!
//! Contract:
//! - [`OutputOptions`]: the columns in order, the precision of numbers, the rows, and the
//!   truth marked on the log, if any ([`OutputOptions::with_truth`]): its columns are
//!   written from it, a sample no mark covers left empty.
//! - [`Rows::Every`]`(n)` keeps samples 0, n, 2n, …. [`Rows::Changes`] keeps, per wheel,
//!   the first sample, every sample whose identification as written differs from the
//!   wheel's last kept row (road, μmax, s_op and flags, μmax and s_op at the options'
//!   precision), and the last sample, so that each row holds until the next.
//! - [`RowFilter::keep`] says, sample by sample, which wheels' rows are kept.

use std::sync::Arc;

use roadid_core::WheelEstimate;
use roadid_io::Truth;

use crate::columns::Column;
use crate::error::ResultsError;
use crate::number::{push_number, Precision};

/// Which samples get rows.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Rows {
    All,
    /// Every nth sample (n ≥ 1).
    Every(usize),
    /// Where the identification changes (and the first and last samples).
    Changes,
}

impl Rows {
    /// `--every n`, checked.
    pub fn every(n: usize) -> Result<Rows, ResultsError> {
        if n == 0 {
            return Err(ResultsError::ZeroEvery { every: n });
        }
        Ok(if n == 1 { Rows::All } else { Rows::Every(n) })
    }
}

/// What a result file holds.
#[derive(Debug, Clone, PartialEq)]
pub struct OutputOptions {
    pub columns: Vec<Column>,
    pub precision: Precision,
    pub rows: Rows,
    /// The truth marked on the log, written in [`Column::TRUTH`].
    pub truth: Option<Arc<Truth>>,
}

impl Default for OutputOptions {
    fn default() -> Self {
        OutputOptions {
            columns: Column::ALL.to_vec(),
            precision: Precision::DEFAULT,
            rows: Rows::All,
            truth: None,
        }
    }
}

impl OutputOptions {
    /// These options with the marked `truth`; the default columns gain the truth's.
    pub fn with_truth(mut self, truth: Arc<Truth>) -> OutputOptions {
        if self.columns == Column::ALL {
            self.columns.extend(Column::TRUTH);
        }
        self.truth = Some(truth);
        self
    }

    /// A truth column chosen without truth to write it from.
    pub fn check_truth(&self) -> Result<(), ResultsError> {
        let asked = self.columns.iter().find(|c| Column::TRUTH.contains(c));
        match (asked, &self.truth) {
            (Some(c), None) => Err(ResultsError::NoTruth { column: c.name() }),
            _ => Ok(()),
        }
    }

    /// The marked road of `wheel` at sample `i`; `None` where no mark covers it.
    pub fn road_true(&self, wheel: usize, i: usize) -> Option<&str> {
        let road = self.truth.as_ref()?.road.get(wheel)?.as_ref()?.get(i)?;
        (!road.is_empty()).then_some(road)
    }

    /// The marked μmax of `wheel` at sample `i`; `None` where no mark covers it.
    pub fn mu_max_true(&self, wheel: usize, i: usize) -> Option<f64> {
        let mu = self
            .truth
            .as_ref()?
            .mu_max
            .get(wheel)?
            .as_ref()?
            .get(i)
            .copied()?;
        mu.is_finite().then_some(mu)
    }
}

/// The row selection, wheel by wheel, as samples arrive.
pub struct RowFilter {
    rows: Rows,
    precision: Precision,
    samples: usize,
    roads: Vec<String>,
    /// Per wheel, its last kept row's identification as text ([`Rows::Changes`]).
    last: [Option<Vec<u8>>; 4],
    key: Vec<u8>,
}

impl RowFilter {
    /// The filter for a log of `samples` samples identified against `roads`.
    pub fn new(options: &OutputOptions, roads: &[String], samples: usize) -> RowFilter {
        RowFilter {
            rows: options.rows,
            precision: options.precision,
            samples,
            roads: roads.to_vec(),
            last: Default::default(),
            key: Vec::with_capacity(64),
        }
    }

    /// Which of sample `i`'s four wheels' rows are kept.
    pub fn keep(&mut self, i: usize, estimates: &[WheelEstimate; 4]) -> [bool; 4] {
        match self.rows {
            Rows::All => [true; 4],
            Rows::Every(n) => [i.is_multiple_of(n); 4],
            Rows::Changes => std::array::from_fn(|k| self.changed(k, i, &estimates[k])),
        }
    }

    /// Whether wheel `k`'s identification at sample `i` differs from its last kept row
    /// (and remembers it if so); the first and last samples always count as changes.
    fn changed(&mut self, k: usize, i: usize, e: &WheelEstimate) -> bool {
        self.key.clear();
        if let Some(id) = e.identification {
            let road = self.roads.get(id.road).map_or("", String::as_str);
            self.key.extend_from_slice(road.as_bytes());
            self.key.push(b',');
            push_number(&mut self.key, id.mu_max, self.precision);
            self.key.push(b',');
            push_number(&mut self.key, id.optimal_slip, self.precision);
        }
        self.key.push(b',');
        self.key.extend_from_slice(&e.flags.bits().to_le_bytes());
        let same = self.last[k].as_deref() == Some(self.key.as_slice());
        if same && i + 1 != self.samples {
            return false;
        }
        let last = self.last[k].get_or_insert_with(Vec::new);
        last.clear();
        last.extend_from_slice(&self.key);
        true
    }
}
