//! The accumulated-cost recurrence of DTW, fast: `D[i][j] = c(i, j) + min(D[i−1][j−1], D[i−1][j],
//! D[i][j−1])` with `c` the squared Euclidean distance between frames, over the band only.
//!
//! Rows are done eight at a time (a block), in two passes:
//! - Costs. The expert is packed in panels of LANES frames, each panel's dimensions one after
//!   the other, so the loop over dimensions reads memory in order; one load of a panel row serves
//!   the block's eight trainee frames, whose sums stay in registers across the dimensions (no
//!   horizontal sums, no per-cell loop over dimensions).
//! - Recurrence, as a wavefront: at step t, block row r does column t − r. Its cell above and the
//!   one above-left are row r − 1's results of the last two steps (in registers), so the eight
//!   rows' min-add chains run side by side instead of one after the other. Costs and results are
//!   stored skewed, cell (r, k) at `(k + r) · ROWS + r`, so each step reads and writes one run of
//!   eight; cells outside a row's band (and before or after it) have an infinite cost, so the loop
//!   has no bounds or branches of its own.
//!
//! Memory: the packed expert (as large as the expert), and a few block-sized buffers (8 rows of
//! the band's width). The same code is compiled for AVX-512, AVX2 + FMA and baseline x86-64 (or
//! any other target) and chosen at run time; only FMA's rounding differs between them.

use crate::band::Band;

/// Rows per block.
const ROWS: usize = 8;
const INF: f64 = f64::INFINITY;

/// Receives each finished row: its index and the accumulated costs of its band.
pub(crate) type RowSink<'a> = Option<&'a mut dyn FnMut(usize, &[f64])>;

/// `D` at the last cell, the squared DTW distance, of `trainee` (rows × dims) against `expert`
/// (cols × dims), both at least one frame, within `band`.
pub(crate) fn accumulate(
    trainee: &[f64],
    expert: &[f64],
    dims: usize,
    band: Band,
    sink: RowSink,
) -> f64 {
    #[cfg(target_arch = "x86_64")]
    {
        if is_x86_feature_detected!("avx512f") && is_x86_feature_detected!("fma") {
            // SAFETY: the CPU has the features the function is compiled for (checked just above).
            return unsafe { accumulate_avx512(trainee, expert, dims, band, sink) };
        }
        if is_x86_feature_detected!("avx2") && is_x86_feature_detected!("fma") {
            // SAFETY: as above.
            return unsafe { accumulate_avx2(trainee, expert, dims, band, sink) };
        }
    }
    accumulate_with::<2, false>(trainee, expert, dims, band, sink)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f,fma")]
fn accumulate_avx512(t: &[f64], e: &[f64], dims: usize, band: Band, sink: RowSink) -> f64 {
    accumulate_with::<8, true>(t, e, dims, band, sink)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
fn accumulate_avx2(t: &[f64], e: &[f64], dims: usize, band: Band, sink: RowSink) -> f64 {
    accumulate_with::<4, true>(t, e, dims, band, sink)
}

/// Buffers shared by the blocks of one run.
struct Work {
    /// Panel p, dimension d: expert frames `p·LANES ..` at `(p·dims + d)·LANES ..` (zero past the
    /// last frame).
    panels: Vec<f64>,
    /// The block's costs, skewed (see the module's comment).
    costs: Vec<f64>,
    /// The block's accumulated costs, skewed.
    values: Vec<f64>,
    /// The row before the block: index k is column `lo − 1 + k`, infinite past its band.
    prev: Vec<f64>,
    /// One row's band, handed to the sink.
    row: Vec<f64>,
}

#[inline(always)]
fn accumulate_with<const LANES: usize, const FMA: bool>(
    trainee: &[f64],
    expert: &[f64],
    dims: usize,
    band: Band,
    mut sink: RowSink,
) -> f64 {
    let (rows, cols) = (band.rows(), band.cols());
    let mut panels = vec![0.0; cols.div_ceil(LANES) * dims * LANES];
    for (j, frame) in expert.chunks_exact(dims).enumerate() {
        let panel = &mut panels[(j / LANES) * dims * LANES..][..dims * LANES];
        for (d, &v) in frame.iter().enumerate() {
            panel[d * LANES + j % LANES] = v;
        }
    }
    let span = band.widest_span(ROWS);
    let mut work = Work {
        panels,
        costs: vec![INF; (span + ROWS) * ROWS],
        values: vec![INF; (span + ROWS) * ROWS],
        prev: vec![INF; span + ROWS + 1],
        row: vec![INF; span],
    };
    // The row before the first: 0 at column −1 (where every path starts), infinite elsewhere.
    work.prev[0] = 0.0;
    let mut first = 0;
    loop {
        let block = if rows - first >= ROWS { ROWS } else { 1 };
        let last = first + block - 1;
        if block == ROWS {
            run_block::<ROWS, LANES, FMA>(trainee, dims, &band, first, &mut work, &mut sink);
        } else {
            run_block::<1, LANES, FMA>(trainee, dims, &band, first, &mut work, &mut sink);
        }
        let (lo, r) = (band.lo(first), block - 1);
        let (last_lo, last_hi) = (band.lo(last), band.hi(last));
        let value_at = |values: &[f64], col: usize| {
            if col >= last_lo && col < last_hi {
                values[(col - lo + r) * block + r]
            } else {
                INF
            }
        };
        if last + 1 == rows {
            return value_at(&work.values, cols - 1);
        }
        // The block's last row becomes the row before the next block (column −1 wraps round to
        // usize::MAX: outside the band).
        let next_lo = band.lo(last + 1);
        for (k, p) in work.prev.iter_mut().enumerate() {
            *p = value_at(&work.values, (next_lo + k).wrapping_sub(1));
        }
        first = last + 1;
    }
}

/// Rows `first .. first + R`: their costs, then their accumulated costs, handed to `sink`.
#[inline(always)]
fn run_block<const R: usize, const LANES: usize, const FMA: bool>(
    trainee: &[f64],
    dims: usize,
    band: &Band,
    first: usize,
    work: &mut Work,
    sink: &mut RowSink,
) {
    let lo = band.lo(first);
    let width = band.hi(first + R - 1) - lo;
    let steps = width + R - 1;
    let frames: [&[f64]; R] = std::array::from_fn(|r| &trainee[(first + r) * dims..][..dims]);
    let bands: [(usize, usize); R] =
        std::array::from_fn(|r| (band.lo(first + r) - lo, band.hi(first + r) - lo));
    work.costs[..steps * R].fill(INF);
    block_costs::<R, LANES, FMA>(frames, bands, &work.panels, &mut work.costs, lo, width);
    block_recurrence::<R>(
        &work.costs[..steps * R],
        &work.prev[..steps + 1],
        &mut work.values[..steps * R],
    );
    if let Some(sink) = sink.as_deref_mut() {
        for (r, &(row_lo, row_hi)) in bands.iter().enumerate() {
            let row = &mut work.row[..row_hi - row_lo];
            for (k, v) in (row_lo..row_hi).zip(row.iter_mut()) {
                *v = work.values[(k + r) * R + r];
            }
            sink(first + r, row);
        }
    }
}

/// The costs of the block's cells within their rows' bands (`bands[r]`, columns relative to
/// `lo`): `Σ_d (trainee[first + r][d] − expert[lo + k][d])²` at `(k + r) · R + r`.
#[inline(always)]
fn block_costs<const R: usize, const LANES: usize, const FMA: bool>(
    frames: [&[f64]; R],
    bands: [(usize, usize); R],
    panels: &[f64],
    costs: &mut [f64],
    lo: usize,
    width: usize,
) {
    let dims = frames[0].len();
    for panel in lo / LANES..(lo + width).div_ceil(LANES) {
        let mut sums = [[0.0f64; LANES]; R];
        for (d, expert) in panels[panel * dims * LANES..][..dims * LANES]
            .chunks_exact(LANES)
            .enumerate()
        {
            for (sum, frame) in sums.iter_mut().zip(&frames) {
                let x = frame[d];
                for (s, &y) in sum.iter_mut().zip(expert) {
                    let diff = x - y;
                    *s = if FMA {
                        diff.mul_add(diff, *s)
                    } else {
                        *s + diff * diff
                    };
                }
            }
        }
        // Columns of this panel, relative to lo (the first panel may start before lo).
        let start = (panel * LANES) as isize - lo as isize;
        for (r, (sum, &(row_lo, row_hi))) in sums.iter().zip(&bands).enumerate() {
            let from = (row_lo as isize - start).clamp(0, LANES as isize) as usize;
            let to = (row_hi as isize - start).clamp(0, LANES as isize) as usize;
            for (l, &s) in sum.iter().enumerate().take(to).skip(from) {
                let k = (start + l as isize) as usize;
                costs[(k + r) * R + r] = s;
            }
        }
    }
}

/// `D[r][k] = cost[r][k] + min(D[r−1][k−1], D[r−1][k], D[r][k−1])` over the skewed block, row −1
/// being `prev` (index k + 1 for column k).
#[inline(always)]
fn block_recurrence<const R: usize>(costs: &[f64], prev: &[f64], values: &mut [f64]) {
    // Each row's results of the last two steps; before a row starts, column −1's: infinite.
    let (mut last, mut before) = ([INF; R], [INF; R]);
    for ((cost, out), above) in costs
        .chunks_exact(R)
        .zip(values.chunks_exact_mut(R))
        .zip(prev.windows(2))
    {
        let here: [f64; R] = std::array::from_fn(|r| {
            let up = if r == 0 {
                min(above[0], above[1])
            } else {
                min(last[r - 1], before[r - 1])
            };
            cost[r] + min(up, last[r])
        });
        out.copy_from_slice(&here);
        before = last;
        last = here;
    }
}

/// The smaller; no NaN can occur (the input is checked), so the plain compare (one `minsd`).
#[inline(always)]
fn min(a: f64, b: f64) -> f64 {
    if a < b {
        a
    } else {
        b
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The recurrence over the whole matrix, one cell at a time.
    fn plain(trainee: &[f64], expert: &[f64], dims: usize, band: Band) -> f64 {
        let (n, m) = (band.rows(), band.cols());
        let mut d = vec![vec![INF; m + 1]; n + 1];
        d[0][0] = 0.0;
        for i in 0..n {
            for j in band.lo(i)..band.hi(i) {
                let cost: f64 = (0..dims)
                    .map(|k| (trainee[i * dims + k] - expert[j * dims + k]).powi(2))
                    .sum();
                d[i + 1][j + 1] = cost + d[i][j].min(d[i][j + 1]).min(d[i + 1][j]);
            }
        }
        d[n][m]
    }

    /// Every variant this CPU can run (not only the one `accumulate` picks), on shapes that
    /// exercise whole and partial blocks, panels and bands, against the plain recurrence; the
    /// rows handed to the sink are the band's.
    #[test]
    fn every_variant_agrees_with_the_plain_recurrence() {
        type Variant = fn(&[f64], &[f64], usize, Band, RowSink) -> f64;
        let mut variants: Vec<(&str, Variant)> = vec![("baseline", |t, e, d, b, s| {
            accumulate_with::<2, false>(t, e, d, b, s)
        })];
        #[cfg(target_arch = "x86_64")]
        {
            if is_x86_feature_detected!("avx2") && is_x86_feature_detected!("fma") {
                // SAFETY: the CPU has the features (checked just above).
                variants.push(("avx2", |t, e, d, b, s| unsafe {
                    accumulate_avx2(t, e, d, b, s)
                }));
            }
            if is_x86_feature_detected!("avx512f") && is_x86_feature_detected!("fma") {
                // SAFETY: as above.
                variants.push(("avx512", |t, e, d, b, s| unsafe {
                    accumulate_avx512(t, e, d, b, s)
                }));
            }
        }
        let mut state = 0x1234_5678_9abc_def1u64;
        let mut value = move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state % 2000) as f64 / 100.0 - 10.0
        };
        for (n, m, dims, window) in [
            (1, 1, 1, None),
            (7, 3, 2, None),
            (8, 8, 3, Some(1)),
            (9, 30, 5, Some(2)),
            (30, 9, 4, Some(3)),
            (17, 17, 54, None),
            (40, 23, 7, Some(5)),
            (23, 40, 7, Some(12)),
            (64, 64, 3, Some(8)),
        ] {
            let trainee: Vec<f64> = (0..n * dims).map(|_| value()).collect();
            let expert: Vec<f64> = (0..m * dims).map(|_| value()).collect();
            let band = Band::new(n, m, window);
            let expected = plain(&trainee, &expert, dims, band);
            for (name, variant) in &variants {
                let mut widths = vec![0; n];
                let mut seen = |row: usize, values: &[f64]| widths[row] = values.len();
                let got = variant(&trainee, &expert, dims, band, Some(&mut seen));
                assert!(
                    (got - expected).abs() <= 1e-12 * expected,
                    "{name}, {n}×{m}×{dims} {window:?}: {got} ≠ {expected}"
                );
                assert!(
                    (0..n).all(|i| widths[i] == band.hi(i) - band.lo(i)),
                    "{name}: rows handed on"
                );
                assert_eq!(
                    variant(&trainee, &expert, dims, band, None),
                    got,
                    "{name}: with or without a sink"
                );
            }
        }
    }
}
