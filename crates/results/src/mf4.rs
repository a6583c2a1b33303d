//! The identification as an MDF 4.10 file (`roadid identify LOG --out result.mf4`, and
//! `roadid batch --format mf4`), to open beside the measurement in asammdf or CANape.
//!
//! Contract: one channel group on the log's time, with per wheel (`_fl`, `_fr`, `_rl`,
//! `_rr`) the columns of the CSV output that are numbers, in [`MF4_COLUMNS`] order:
//! `slip`, `mu`, `fx` \[N\], `fz` \[N\], `road` (the road's index in the table, with a
//! value-to-text conversion to its name; "not identified" where none is), `mu_max`,
//! `s_op`, `confidence`, the band `mu_max_lo` and `mu_max_hi`, `mu_seen`, `mu_sliding`, and `flags`
//! (the quality flags' bits, `roadid_core::SampleFlags`). A sample without a value is NaN,
//! each number as [`ResultColumn::number`] gives it (the CSV's and Parquet's too). With
//! truth marked on the log, each wheel also has `road_true` (the table's index, with the
//! names as text; "none" where no mark covers the sample or its road is not the table's)
//! and `mu_max_true`.

use roadid_core::{Config, Log, Wheel, WheelEstimate};
use roadid_io::mdf_write::{write_mf4, Column, ColumnGroup};
use roadid_io::Truth;

use crate::columns::Column as ResultColumn;

/// The result columns an MF4 file holds per wheel, in its order.
pub const MF4_COLUMNS: [ResultColumn; 13] = [
    ResultColumn::Slip,
    ResultColumn::Mu,
    ResultColumn::Fx,
    ResultColumn::Fz,
    ResultColumn::Road,
    ResultColumn::MuMax,
    ResultColumn::SOp,
    ResultColumn::Confidence,
    ResultColumn::MuMaxLo,
    ResultColumn::MuMaxHi,
    ResultColumn::MuSeen,
    ResultColumn::MuSliding,
    ResultColumn::Flags,
];

/// One wheel's [`MF4_COLUMNS`], filled sample by sample.
struct WheelColumns([Vec<f64>; MF4_COLUMNS.len()]);

impl Default for WheelColumns {
    fn default() -> Self {
        Self(std::array::from_fn(|_| Vec::new()))
    }
}

/// A column's value in an estimate, as the MF4 file holds it.
fn mf4_value(column: ResultColumn, e: &WheelEstimate) -> f64 {
    match column {
        ResultColumn::Road => e.identification.map_or(f64::NAN, |d| d.road as f64),
        ResultColumn::Flags => f64::from(e.flags.bits()),
        number => number.number(e).unwrap_or(f64::NAN),
    }
}

impl WheelColumns {
    fn push(&mut self, e: &WheelEstimate) {
        for (values, column) in self.0.iter_mut().zip(MF4_COLUMNS) {
            values.push(mf4_value(column, e));
        }
    }

    fn columns(self, wheel: Wheel, roads: &[(i64, String)]) -> Vec<Column> {
        let c = wheel.code();
        (MF4_COLUMNS.into_iter().zip(self.0))
            .map(|(column, values)| {
                let unit = match column {
                    ResultColumn::Fx | ResultColumn::Fz => "N",
                    _ => "",
                };
                let plain = Column {
                    name: format!("{}_{c}", column.name()),
                    unit: unit.to_string(),
                    values,
                    ..Column::default()
                };
                if column == ResultColumn::Road {
                    Column {
                        labels: roads.to_vec(),
                        default: "not identified".into(),
                        ..plain
                    }
                } else {
                    plain
                }
            })
            .collect()
    }
}

/// Wheel `w`'s truth columns over `samples` samples: `road_true_w` as the table's index,
/// `mu_max_true_w`; NaN where the truth says nothing.
fn truth_columns(truth: &Truth, w: Wheel, roads: &[(i64, String)], samples: usize) -> Vec<Column> {
    let labels = truth.road[w.index()].as_ref();
    // Each distinct label's index in the table, looked up once; then a sample is its code's.
    let table_index: Vec<f64> = (labels.map_or(&[][..], |l| l.labels()).iter())
        .map(|label| {
            let k = roads
                .iter()
                .find(|(_, name)| name == label)
                .map(|(k, _)| *k);
            k.map_or(f64::NAN, |k| k as f64)
        })
        .collect();
    let codes = labels.map_or(&[][..], |l| l.codes());
    let index_of = |i: usize| {
        let code = *codes.get(i)? as usize;
        table_index.get(code).copied()
    };
    let mu = truth.mu_max[w.index()].as_deref().unwrap_or(&[]);
    let c = w.code();
    vec![
        Column {
            name: format!("road_true_{c}"),
            values: (0..samples)
                .map(|i| index_of(i).unwrap_or(f64::NAN))
                .collect(),
            labels: roads.to_vec(),
            default: "none".into(),
            ..Column::default()
        },
        Column {
            name: format!("mu_max_true_{c}"),
            values: (0..samples)
                .map(|i| mu.get(i).copied().unwrap_or(f64::NAN))
                .collect(),
            ..Column::default()
        },
    ]
}

/// The identification of `log` as an MF4 file's bytes, with the marked `truth` if any,
/// each sample's estimates also shown to `observe`, and the estimator (its flag counts).
pub fn identification_mf4(
    log: &Log,
    config: &Config,
    truth: Option<&Truth>,
    observe: &mut dyn FnMut(usize, &[WheelEstimate; 4]),
) -> Result<(Vec<u8>, roadid_core::Estimator), roadid_core::ConfigError> {
    let mut wheels: [WheelColumns; 4] = Default::default();
    let estimator = roadid_core::identify_log(log, config, |i, estimates| {
        observe(i, estimates);
        for (columns, e) in wheels.iter_mut().zip(estimates) {
            columns.push(e);
        }
    })?;
    let roads: Vec<(i64, String)> = (config.roads.iter().enumerate())
        .map(|(i, r)| (i as i64, r.name.clone()))
        .collect();
    let columns = Wheel::ALL
        .into_iter()
        .zip(wheels)
        .flat_map(|(w, c)| {
            let marked = truth.map(|t| truth_columns(t, w, &roads, log.len()));
            c.columns(w, &roads)
                .into_iter()
                .chain(marked.into_iter().flatten())
        })
        .collect();
    let group = ColumnGroup {
        name: "roadid identification".into(),
        time_s: log.time_s.clone(),
        columns,
    };
    Ok((write_mf4(&[group]), estimator))
}
