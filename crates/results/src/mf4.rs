//! The identification as an MDF 4.10 file (`roadid identify LOG --out result.mf4`, and
//! `roadid batch --format mf4`), to open beside the measurement in asammdf or CANape.
//!
//! Contract: one channel group on the log's time, with per wheel (`_fl`, `_fr`, `_rl`,
//! `_rr`) the columns of the CSV output that are numbers: `slip`, `mu`, `fx` \[N\], `fz`
//! \[N\], `road` (the road's index in the table, with a value-to-text conversion to its
//! name; "not identified" where none is), `mu_max`, `s_op`, `confidence`, and `flags` (the
//! quality flags' bits, `roadid_core::SampleFlags`). A sample without a value is NaN.

use roadid_core::{Config, Log, Wheel, WheelEstimate};
use roadid_io::mdf_write::{write_mf4, Column, ColumnGroup};

use crate::columns::Column as ResultColumn;

/// The numeric columns of one wheel, filled sample by sample.
#[derive(Default)]
struct WheelColumns {
    slip: Vec<f64>,
    mu: Vec<f64>,
    fx: Vec<f64>,
    fz: Vec<f64>,
    road: Vec<f64>,
    mu_max: Vec<f64>,
    s_op: Vec<f64>,
    confidence: Vec<f64>,
    flags: Vec<f64>,
}

impl WheelColumns {
    fn push(&mut self, e: &WheelEstimate) {
        let nan = |column: ResultColumn| column.number(e).unwrap_or(f64::NAN);
        self.slip.push(nan(ResultColumn::Slip));
        self.mu.push(nan(ResultColumn::Mu));
        self.fx.push(nan(ResultColumn::Fx));
        self.fz.push(nan(ResultColumn::Fz));
        let road = e.identification.map(|d| d.road as f64);
        self.road.push(road.unwrap_or(f64::NAN));
        self.mu_max.push(nan(ResultColumn::MuMax));
        self.s_op.push(nan(ResultColumn::SOp));
        self.confidence.push(nan(ResultColumn::Confidence));
        self.flags.push(f64::from(e.flags.bits()));
    }

    fn columns(self, wheel: Wheel, roads: &[(i64, String)]) -> Vec<Column> {
        let c = wheel.code();
        let plain = |name: &str, unit: &str, values: Vec<f64>| Column {
            name: format!("{name}_{c}"),
            unit: unit.to_string(),
            values,
            ..Column::default()
        };
        vec![
            plain("slip", "", self.slip),
            plain("mu", "", self.mu),
            plain("fx", "N", self.fx),
            plain("fz", "N", self.fz),
            Column {
                labels: roads.to_vec(),
                default: "not identified".into(),
                ..plain("road", "", self.road)
            },
            plain("mu_max", "", self.mu_max),
            plain("s_op", "", self.s_op),
            plain("confidence", "", self.confidence),
            plain("flags", "", self.flags),
        ]
    }
}

/// The identification of `log` as an MF4 file's bytes, each sample's estimates also
/// shown to `observe`, and the estimator (its flag counts).
pub fn identification_mf4(
    log: &Log,
    config: &Config,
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
        .flat_map(|(w, c)| c.columns(w, &roads))
        .collect();
    let group = ColumnGroup {
        name: "roadid identification".into(),
        time_s: log.time_s.clone(),
        columns,
    };
    Ok((write_mf4(&[group]), estimator))
}
