//! Min/max decimation for plotting: about two points per pixel column, no peak lost.
//!
//! Contract: [`min_max`] splits the visible time range into `columns` equal bins and
//! keeps, per bin, the sample with the smallest and the one with the largest value, in
//! time order. So every local extreme of the series at screen resolution survives,
//! as in Rerun's and Grafana's decimation. NaN samples are gaps: they are kept (once
//! per bin) so that a line breaks where the data does. Series shorter than
//! `2 × columns` come back unchanged.
//! - `time` must be non-decreasing (every loaded or simulated log is: the log reader
//!   refuses time that does not increase). The visible range is then found by binary
//!   search, so a zoomed-in redraw costs the samples in view, not the whole log.

use wide::{f64x2, CmpGt, CmpLt, CmpNe};

/// Samples per block of a [`BlockIndex`].
pub const BLOCK: usize = 64;
const NO: u32 = u32::MAX;

/// Per block of [`BLOCK`] samples of a series: where its minimum and maximum are (first
/// occurrence, NaN skipped) and its first NaN. Built once per series; then a column of a
/// redraw costs its full blocks plus at most two partial ones, not all its samples.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct BlockIndex {
    blocks: Vec<[u32; 3]>,
}

/// The extremes of a run of samples, accumulated in time order; the values ride along so
/// that a comparison does not look the series up again.
#[derive(Debug, Clone, Copy)]
struct Extremes {
    min: u32,
    max: u32,
    nan: u32,
    min_value: f64,
    max_value: f64,
}

impl Extremes {
    const EMPTY: Extremes = Extremes {
        min: NO,
        max: NO,
        nan: NO,
        min_value: f64::INFINITY,
        max_value: f64::NEG_INFINITY,
    };

    #[inline]
    fn sample(&mut self, i: usize, v: f64) {
        if v.is_nan() {
            if self.nan == NO {
                self.nan = i as u32;
            }
            return;
        }
        if self.min == NO || v < self.min_value {
            self.min = i as u32;
            self.min_value = v;
        }
        if self.max == NO || v > self.max_value {
            self.max = i as u32;
            self.max_value = v;
        }
    }

    #[inline]
    fn block(&mut self, [min, max, nan]: [u32; 3], value: &impl Fn(usize) -> f64) {
        if nan != NO && self.nan == NO {
            self.nan = nan;
        }
        if min != NO {
            let v = value(min as usize);
            if self.min == NO || v < self.min_value {
                self.min = min;
                self.min_value = v;
            }
        }
        if max != NO {
            let v = value(max as usize);
            if self.max == NO || v > self.max_value {
                self.max = max;
                self.max_value = v;
            }
        }
    }
}

impl BlockIndex {
    /// The index of `values`.
    pub fn new(values: &[f64]) -> Self {
        Self::build::<false>(values)
    }

    /// The index of `values`' magnitudes |v|, without a copy of them.
    pub fn of_magnitudes(values: &[f64]) -> Self {
        Self::build::<true>(values)
    }

    fn build<const MAGNITUDE: bool>(values: &[f64]) -> Self {
        let blocks = values
            .chunks(BLOCK)
            .enumerate()
            .map(|(k, block)| block_extremes::<MAGNITUDE>(block, k * BLOCK))
            .collect();
        Self { blocks }
    }

    /// The same index by one branching pass of `Extremes::sample` per block: the
    /// reference [`BlockIndex::new`] must equal (a test checks it), and the baseline its
    /// benchmark is measured beside.
    pub fn one_pass(len: usize, value: impl Fn(usize) -> f64) -> Self {
        let blocks = (0..len)
            .step_by(BLOCK)
            .map(|start| {
                let mut e = Extremes::EMPTY;
                (start..(start + BLOCK).min(len)).for_each(|i| e.sample(i, value(i)));
                [e.min, e.max, e.nan]
            })
            .collect();
        Self { blocks }
    }

    /// The series' largest value (NaN skipped), from the blocks alone.
    pub fn max(&self, value: impl Fn(usize) -> f64) -> Option<f64> {
        self.blocks
            .iter()
            .filter(|b| b[1] != NO)
            .map(|b| value(b[1] as usize))
            .reduce(f64::max)
    }

    /// The extremes of samples `a..b`.
    fn range(&self, a: usize, b: usize, value: &impl Fn(usize) -> f64) -> Extremes {
        let mut e = Extremes::EMPTY;
        let head_end = b.min(a.next_multiple_of(BLOCK));
        (a..head_end).for_each(|i| e.sample(i, value(i)));
        let tail_start = (b / BLOCK * BLOCK).max(head_end);
        for k in head_end / BLOCK..tail_start / BLOCK {
            if let Some(&block) = self.blocks.get(k) {
                e.block(block, value);
            }
        }
        (tail_start..b).for_each(|i| e.sample(i, value(i)));
        e
    }
}

/// One block's `[min, max, first NaN]` (of |v| with `MAGNITUDE`), its first sample being
/// sample `offset`, as [`Extremes::sample`] over it would give them. Two passes: the
/// extreme values two samples per SIMD vector (`wide`: SSE2 natively, simd128 in wasm)
/// without a branch per sample, then where each first occurs. In wasm it takes 0.39 of
/// the time of one branching pass ([`BlockIndex::one_pass`]), natively 0.67
/// (`docs/benchmarks.md`).
fn block_extremes<const MAGNITUDE: bool>(block: &[f64], offset: usize) -> [u32; 3] {
    let value = |v: f64| if MAGNITUDE { v.abs() } else { v };
    let (mut low, mut high) = (f64x2::splat(f64::INFINITY), f64x2::splat(f64::NEG_INFINITY));
    let mut nan = f64x2::ZERO;
    let pairs = block.chunks_exact(2);
    let last = pairs.remainder().first().copied();
    let mut take = |v: f64x2| {
        let v = if MAGNITUDE { v.abs() } else { v };
        // NaN compares false both ways: it moves neither extreme, and only marks `nan`.
        low = v.cmp_lt(low).blend(v, low);
        high = v.cmp_gt(high).blend(v, high);
        nan |= v.cmp_ne(v);
    };
    for pair in pairs {
        take(f64x2::from([pair[0], pair[1]]));
    }
    if let Some(v) = last {
        take(f64x2::splat(v));
    }
    let [l0, l1] = low.to_array();
    let [h0, h1] = high.to_array();
    let (low, high) = (l0.min(l1), h0.max(h1));
    // The first sample equal to an extreme is the one a strict comparison keeps (0 and −0
    // are equal, so either finds the first of them); ±∞ are found the same way, and a
    // block of NaN alone has neither.
    [
        first_where(block, offset, |v| value(v) == low),
        first_where(block, offset, |v| value(v) == high),
        if nan.any() {
            first_where(block, offset, f64::is_nan)
        } else {
            NO
        },
    ]
}

/// Sample `offset + i` for the first `block[i]` that passes `hit`, or [`NO`].
fn first_where(block: &[f64], offset: usize, hit: impl Fn(f64) -> bool) -> u32 {
    block
        .iter()
        .position(|&v| hit(v))
        .map_or(NO, |i| (offset + i) as u32)
}

/// The samples of each pixel column over `[t0, t1]`, binned exactly as [`min_max`] bins:
/// found once per redraw and shared by every series on that time axis.
#[derive(Debug, Clone, PartialEq)]
pub struct Columns {
    /// Start of each non-empty column's samples, then the end of the last.
    bounds: Vec<usize>,
    /// Few enough samples to draw them all (then `bounds` is `[first, end]`).
    all: bool,
}

impl Columns {
    pub fn new(time: &[f64], t0: f64, t1: f64, columns: usize) -> Self {
        let first = time.partition_point(|&t| t < t0);
        let end = time.partition_point(|&t| t <= t1).max(first);
        let columns = columns.max(1);
        if end - first <= 2 * columns || t1.partial_cmp(&t0) != Some(std::cmp::Ordering::Greater) {
            return Self {
                bounds: vec![first, end],
                all: true,
            };
        }
        let width = (t1 - t0) / columns as f64;
        let column_of = |t: f64| (((t - t0) / width) as usize).min(columns - 1);
        let mut bounds = vec![first];
        let mut a = first;
        while a < end {
            // The first sample of a later column: a binary search, since the column is
            // non-decreasing in time.
            let column = column_of(time[a]);
            a += time[a..end].partition_point(|&t| column_of(t) <= column);
            bounds.push(a);
        }
        Self { bounds, all: false }
    }
}

/// [`min_max`] through a [`BlockIndex`] of the series, over precomputed [`Columns`]: the same
/// points, at the cost of the pixel columns rather than the samples. `value(i)` is the
/// series (so |μ| needs no copy); samples past `len` (a shorter series) are left out.
pub fn min_max_columns(
    time: &[f64],
    value: impl Fn(usize) -> f64,
    len: usize,
    index: &BlockIndex,
    columns: &Columns,
) -> Vec<(f64, f64)> {
    let clamp = |i: usize| i.min(len).min(time.len());
    if columns.all {
        let (a, b) = (clamp(columns.bounds[0]), clamp(columns.bounds[1]));
        return (a..b).map(|i| (time[i], value(i))).collect();
    }
    let mut out = Vec::with_capacity(3 * columns.bounds.len());
    for pair in columns.bounds.windows(2) {
        let (a, b) = (clamp(pair[0]), clamp(pair[1]));
        if a >= b {
            continue;
        }
        let e = index.range(a, b, &value);
        let mut idx = if e.min == NO {
            [a as u32, NO, NO]
        } else {
            [e.min, e.max, e.nan]
        };
        idx.sort_unstable();
        let mut last = NO;
        for i in idx {
            if i != NO && i != last {
                out.push((time[i as usize], value(i as usize)));
                last = i;
            }
        }
    }
    out
}

/// [`min_max_columns`] for one series, its columns found here.
pub fn min_max_indexed(
    time: &[f64],
    value: impl Fn(usize) -> f64,
    index: &BlockIndex,
    t0: f64,
    t1: f64,
    columns: usize,
) -> Vec<(f64, f64)> {
    let bins = Columns::new(time, t0, t1, columns);
    min_max_columns(time, value, time.len(), index, &bins)
}

/// Decimates `(t, y)` over `[t0, t1]` to at most ~2 points per column (plus gaps), by a
/// plain scan of the visible samples: the definition [`min_max_columns`] (what the plot
/// uses) is tested against.
pub fn min_max(time: &[f64], value: &[f64], t0: f64, t1: f64, columns: usize) -> Vec<(f64, f64)> {
    let n = time.len().min(value.len());
    let (first, end) = (
        time[..n].partition_point(|&t| t < t0),
        time[..n].partition_point(|&t| t <= t1),
    );
    let visible = first..end.max(first);
    let n = end.saturating_sub(first);
    if n <= 2 * columns.max(1) || t1.partial_cmp(&t0) != Some(std::cmp::Ordering::Greater) {
        return visible.map(|i| (time[i], value[i])).collect();
    }
    let width = (t1 - t0) / columns as f64;
    let mut out = Vec::with_capacity(3 * columns);
    let mut bin: Option<(usize, usize, usize, Option<usize>)> = None; // (bin, min, max, gap)
    let flush = |out: &mut Vec<(f64, f64)>,
                 (_, lo, hi, gap): (usize, usize, usize, Option<usize>)| {
        let mut idx = vec![lo, hi];
        idx.extend(gap);
        idx.sort_unstable();
        idx.dedup();
        out.extend(idx.into_iter().map(|i| (time[i], value[i])));
    };
    for i in visible {
        let b = (((time[i] - t0) / width) as usize).min(columns - 1);
        let v = value[i];
        match bin.as_mut() {
            Some(cur) if cur.0 == b => {
                if v.is_nan() {
                    cur.3.get_or_insert(i);
                } else {
                    if value[cur.1].is_nan() || v < value[cur.1] {
                        cur.1 = i;
                    }
                    if value[cur.2].is_nan() || v > value[cur.2] {
                        cur.2 = i;
                    }
                }
            }
            _ => {
                if let Some(done) = bin.take() {
                    flush(&mut out, done);
                }
                bin = Some((b, i, i, v.is_nan().then_some(i)));
            }
        }
    }
    if let Some(done) = bin {
        flush(&mut out, done);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keeps_every_peak_and_reduces() {
        let t: Vec<f64> = (0..100_000).map(|i| i as f64 * 1e-3).collect();
        let mut y: Vec<f64> = t.iter().map(|x| (x * 3.0).sin()).collect();
        y[54_321] = 7.0; // a one-sample spike
        y[12_345] = -9.0;
        let d = min_max(&t, &y, 0.0, 100.0, 500);
        assert!(d.len() <= 1000, "{}", d.len());
        assert!(d.contains(&(t[54_321], 7.0)));
        assert!(d.contains(&(t[12_345], -9.0)));
        assert!(d.windows(2).all(|w| w[0].0 < w[1].0), "time order");
    }

    #[test]
    fn short_series_unchanged_and_gaps_kept() {
        let t = [0.0, 1.0, 2.0];
        assert_eq!(
            min_max(&t, &[1.0, 2.0, 3.0], 0.0, 2.0, 10),
            vec![(0.0, 1.0), (1.0, 2.0), (2.0, 3.0)]
        );
        let t: Vec<f64> = (0..1000).map(f64::from).collect();
        let mut y = vec![1.0; 1000];
        y[500] = f64::NAN;
        let d = min_max(&t, &y, 0.0, 999.0, 10);
        assert!(d.iter().any(|p| p.1.is_nan()));
    }

    #[test]
    fn the_block_index_gives_the_same_points() {
        let t: Vec<f64> = (0..100_000).map(|i| i as f64 * 1e-3).collect();
        let mut y: Vec<f64> = t
            .iter()
            .map(|x| (x * 3.0).sin() + (x * 47.0).cos() * 0.1)
            .collect();
        y[54_321] = 7.0;
        y[777] = f64::NAN;
        y[12_345..12_400].iter_mut().for_each(|v| *v = f64::NAN);
        let value = |i: usize| y[i];
        let index = BlockIndex::new(&y);
        for (t0, t1, columns) in [
            (0.0, 100.0, 500),
            (3.3, 41.7, 666),
            (12.0, 12.5, 100),
            (99.0, 120.0, 50),
        ] {
            let (a, b) = (
                min_max_indexed(&t, value, &index, t0, t1, columns),
                min_max(&t, &y, t0, t1, columns),
            );
            assert!(
                same(&a, &b),
                "{t0}..{t1} over {columns}: {} vs {} points",
                a.len(),
                b.len()
            );
        }
    }

    #[test]
    fn the_index_knows_the_maximum() {
        let y = [1.0, f64::NAN, 3.0, -2.0].repeat(100);
        let index = BlockIndex::new(&y);
        assert_eq!(index.max(|i| y[i]), Some(3.0));
        let nan = [f64::NAN; 10];
        assert_eq!(BlockIndex::new(&nan).max(|i| nan[i]), None);
    }

    fn reference_blocks(y: &[f64]) -> Vec<[u32; 3]> {
        BlockIndex::one_pass(y.len(), |i| y[i]).blocks
    }

    #[test]
    fn blocks_equal_one_pass_over_ties_zeros_infinities_and_nan() {
        let (inf, nan) = (f64::INFINITY, f64::NAN);
        // Each pattern repeated past a block and a partial one, and to odd lengths (a
        // last sample without a partner in its vector): ties of the extremes, +0 beside
        // −0 in both orders, infinities as extremes, NaN first, last and alone.
        let patterns: [&[f64]; 7] = [
            &[2.0, 1.0, 2.0, 1.0, 0.5, 3.0, 3.0, 0.5],
            &[0.0, -0.0, 1.0, -0.0, 0.0],
            &[-0.0, 0.0, -1.0, -1.0],
            &[inf, 1.0, -inf, inf, -inf],
            &[inf, inf, inf],
            &[nan, 4.0, nan, -4.0, 7.0],
            &[nan, nan, nan],
        ];
        for pattern in patterns {
            for len in [1, 3, 63, 64, 65, 130, 259] {
                let y: Vec<f64> = pattern.iter().copied().cycle().take(len).collect();
                let index = BlockIndex::new(&y);
                assert_eq!(index.blocks, reference_blocks(&y), "{pattern:?} × {len}");
                let magnitudes = BlockIndex::one_pass(len, |i| y[i].abs());
                assert_eq!(
                    BlockIndex::of_magnitudes(&y),
                    magnitudes,
                    "|{pattern:?}| × {len}"
                );
            }
        }
    }

    /// Point for point, NaN equal to NaN (a gap is a gap).
    fn same(a: &[(f64, f64)], b: &[(f64, f64)]) -> bool {
        a.len() == b.len()
            && a.iter()
                .zip(b)
                .all(|(p, q)| p.0 == q.0 && (p.1 == q.1 || (p.1.is_nan() && q.1.is_nan())))
    }

    #[cfg(not(target_arch = "wasm32"))]
    proptest::proptest! {
        /// Any series, any view: the indexed decimation is the plain one, point for point
        /// (NaN compared by position).
        #[test]
        fn indexed_equals_plain(values in proptest::collection::vec(proptest::option::weighted(0.9, -1e3f64..1e3), 1..3000),
                                from in 0.0f64..1.0, share in 0.0f64..1.0, cols in 1usize..80) {
            let y: Vec<f64> = values.iter().map(|v| v.unwrap_or(f64::NAN)).collect();
            let t: Vec<f64> = (0..y.len()).map(|i| i as f64 * 0.01).collect();
            let t0 = from * y.len() as f64 * 0.01;
            let t1 = t0 + share * y.len() as f64 * 0.01;
            let value = |i: usize| y[i];
            let index = BlockIndex::new(&y);
            let a = min_max_indexed(&t, value, &index, t0, t1, cols);
            let b = min_max(&t, &y, t0, t1, cols);
            proptest::prop_assert!(same(&a, &b));
            proptest::prop_assert_eq!(index.blocks, reference_blocks(&y));
        }

        #[test]
        fn global_extremes_survive(values in proptest::collection::vec(-1e3f64..1e3, 50..2000), cols in 1usize..40) {
            let t: Vec<f64> = (0..values.len()).map(|i| i as f64).collect();
            let d = min_max(&t, &values, 0.0, (values.len() - 1) as f64, cols);
            let max = values.iter().cloned().fold(f64::MIN, f64::max);
            let min = values.iter().cloned().fold(f64::MAX, f64::min);
            proptest::prop_assert!(d.iter().any(|p| p.1 == max));
            proptest::prop_assert!(d.iter().any(|p| p.1 == min));
            proptest::prop_assert!(d.len() <= 2 * cols.max(1) + 2 || values.len() <= 2 * cols);
        }
    }
}
