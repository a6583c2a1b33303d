//! Measurement cursors' figures on a sampled signal: its value at a cursor, and its
//! statistics between two, as CANape's, INCA's and asammdf's cursor tables give them.
//!
//! Contract:
//! - `time_s` is non-decreasing; `values` has a value per time (NaN: none).
//! - [`value_at`] is the value of the last sample at or before the cursor (a logged
//!   value holds until the next one); `None` before the first sample or where that
//!   sample is NaN.
//! - [`Stats::between`] takes the samples with a time in [from, to] (either order), NaN
//!   left out: their minimum, maximum, mean and root mean square, each sample weighing
//!   the same; `None` where no sample has a value.

/// A signal's statistics over a time range.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stats {
    pub samples: usize,
    pub min: f64,
    pub max: f64,
    pub mean: f64,
    pub rms: f64,
}

/// The value at `cursor_s`; see the module docs.
pub fn value_at(time_s: &[f64], values: &[f64], cursor_s: f64) -> Option<f64> {
    let n = time_s.len().min(values.len());
    let i = time_s[..n]
        .partition_point(|&t| t <= cursor_s)
        .checked_sub(1)?;
    Some(values[i]).filter(|v| !v.is_nan())
}

impl Stats {
    /// The statistics of the samples in [from, to]; see the module docs.
    pub fn between(time_s: &[f64], values: &[f64], from_s: f64, to_s: f64) -> Option<Stats> {
        let (from_s, to_s) = (from_s.min(to_s), from_s.max(to_s));
        let n = time_s.len().min(values.len());
        let first = time_s[..n].partition_point(|&t| t < from_s);
        let end = time_s[..n].partition_point(|&t| t <= to_s).max(first);
        let mut stats = Stats {
            samples: 0,
            min: f64::INFINITY,
            max: f64::NEG_INFINITY,
            mean: 0.0,
            rms: 0.0,
        };
        let (mut sum, mut squares) = (0.0, 0.0);
        for &v in values[first..end].iter().filter(|v| !v.is_nan()) {
            stats.samples += 1;
            stats.min = stats.min.min(v);
            stats.max = stats.max.max(v);
            sum += v;
            squares += v * v;
        }
        let n = stats.samples as f64;
        (stats.samples > 0).then(|| Stats {
            mean: sum / n,
            rms: (squares / n).sqrt(),
            ..stats
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use wasm_bindgen_test::wasm_bindgen_test;

    const NAN: f64 = f64::NAN;

    #[wasm_bindgen_test(unsupported = test)]
    fn the_value_holds_from_its_sample_to_the_next() {
        let t = [0.0, 1.0, 2.0, 3.0];
        let v = [10.0, 20.0, NAN, 40.0];
        assert_eq!(value_at(&t, &v, -0.5), None);
        assert_eq!(value_at(&t, &v, 0.0), Some(10.0));
        assert_eq!(value_at(&t, &v, 1.999), Some(20.0));
        assert_eq!(value_at(&t, &v, 2.5), None);
        assert_eq!(value_at(&t, &v, 9.0), Some(40.0));
    }

    #[wasm_bindgen_test(unsupported = test)]
    fn statistics_by_hand() {
        let t = [0.0, 1.0, 2.0, 3.0, 4.0];
        let v = [3.0, -4.0, NAN, 0.0, 100.0];
        // [0.5, 3.5] holds −4, NaN and 0: min −4, max 0, mean −2, RMS √(16/2) = √8.
        let s = Stats::between(&t, &v, 3.5, 0.5).unwrap();
        assert_eq!((s.samples, s.min, s.max, s.mean), (2, -4.0, 0.0, -2.0));
        assert!((s.rms - 8f64.sqrt()).abs() < 1e-15);
        // The ends count: [0, 1] holds 3 and −4.
        let s = Stats::between(&t, &v, 0.0, 1.0).unwrap();
        assert_eq!((s.samples, s.mean), (2, -0.5));
        assert!((s.rms - 12.5f64.sqrt()).abs() < 1e-15);
        assert_eq!(Stats::between(&t, &v, 1.5, 2.5), None);
        assert_eq!(Stats::between(&[], &[], 0.0, 1.0), None);
    }
}
