//! The accumulated-cost recurrence of DTW, fast: `D[i][j] = c(i, j) + min(D[i−1][j−1], D[i−1][j],
//! D[i][j−1])` with `c` the squared Euclidean distance between frames, over the band only.
//!
//! Rows are done four at a time. Their costs come first, for the block's whole span of columns:
//! the expert is transposed (dims × frames) so that, for each dimension, one load of consecutive
//! expert frames serves four trainee frames, with the sums kept in registers across dimensions (no
//! horizontal sums). Cells of the span outside a row's band get an infinite cost, so the
//! recurrence that follows needs no bounds of its own; it runs as a wavefront over the four rows,
//! four independent min-add chains instead of one. Memory: the transposed expert, and
//! (4 + 1) rows of the band's width for the costs and the accumulated costs.
//!
//! The same code is compiled for AVX-512, AVX2 + FMA and baseline x86-64 (or any other target)
//! and chosen at run time; only the rounding of FMA differs between them.

use crate::band::Band;

/// Rows per block.
const ROWS: usize = 4;
/// Widest vector of columns any variant loads (AVX-512: 2 × 8).
const MAX_LANES: usize = 16;
const INF: f64 = f64::INFINITY;

/// `D` at the last cell, the squared DTW distance, of `trainee` (rows × dims) against `expert`
/// (cols × dims); both have at least one frame. `sink` receives each finished row: its index and
/// the accumulated costs of its band.
pub(crate) fn accumulate<S: FnMut(usize, &[f64])>(
    trainee: &[f64],
    expert: &[f64],
    dims: usize,
    band: Band,
    sink: S,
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
    accumulate_with::<S, 4, false>(trainee, expert, dims, band, sink)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f,fma")]
fn accumulate_avx512<S: FnMut(usize, &[f64])>(t: &[f64], e: &[f64], dims: usize, band: Band, sink: S) -> f64 {
    accumulate_with::<S, 16, true>(t, e, dims, band, sink)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
fn accumulate_avx2<S: FnMut(usize, &[f64])>(t: &[f64], e: &[f64], dims: usize, band: Band, sink: S) -> f64 {
    accumulate_with::<S, 8, true>(t, e, dims, band, sink)
}

/// Scratch rows shared by the blocks of one run.
struct Work {
    /// The expert transposed: dimension d's frames at `d * stride ..`, zero-padded at the end.
    expert_t: Vec<f64>,
    stride: usize,
    /// `ROWS` rows of costs, `cost_stride` apart, column `k` = band column `first + k`.
    cost: Vec<f64>,
    cost_stride: usize,
    /// `ROWS + 1` rows of accumulated costs, `acc_stride` apart: row 0 is the row before the
    /// block, index `k` = band column `first + k − 1`.
    acc: Vec<f64>,
    acc_stride: usize,
}

#[inline(always)]
fn accumulate_with<S: FnMut(usize, &[f64]), const LANES: usize, const FMA: bool>(
    trainee: &[f64],
    expert: &[f64],
    dims: usize,
    band: Band,
    mut sink: S,
) -> f64 {
    let (rows, cols) = (band.rows(), band.cols());
    let stride = cols + MAX_LANES;
    let mut expert_t = vec![0.0; dims * stride];
    for (j, frame) in expert.chunks_exact(dims).enumerate() {
        for (d, &v) in frame.iter().enumerate() {
            expert_t[d * stride + j] = v;
        }
    }
    let span = band.widest_span(ROWS);
    let mut work = Work {
        expert_t,
        stride,
        cost: vec![0.0; ROWS * (span + MAX_LANES)],
        cost_stride: span + MAX_LANES,
        acc: vec![INF; (ROWS + 1) * (span + 1)],
        acc_stride: span + 1,
    };
    // The row before the first: 0 at column −1 (where every path starts), infinite elsewhere.
    work.acc[0] = 0.0;
    let mut first = 0;
    loop {
        let block = if rows - first >= ROWS { ROWS } else { 1 };
        if block == ROWS {
            run_block::<S, ROWS, LANES, FMA>(trainee, dims, &band, first, &mut work, &mut sink);
        } else {
            run_block::<S, 1, LANES, FMA>(trainee, dims, &band, first, &mut work, &mut sink);
        }
        let (lo, last) = (band.lo(first), first + block - 1);
        let last_row = &work.acc[block * work.acc_stride..][..work.acc_stride];
        if last + 1 == rows {
            return last_row[cols - lo];
        }
        // The block's last row becomes the row before the next block, moved to its first column.
        let shift = band.lo(last + 1) - lo;
        let end = band.hi(last) - lo + 1;
        work.acc.copy_within(block * work.acc_stride + shift..block * work.acc_stride + end, 0);
        work.acc[end - shift..work.acc_stride].fill(INF);
        first = last + 1;
    }
}

/// Rows `first .. first + R`: their costs, then their accumulated costs, handed to `sink`.
#[inline(always)]
fn run_block<S: FnMut(usize, &[f64]), const R: usize, const LANES: usize, const FMA: bool>(
    trainee: &[f64],
    dims: usize,
    band: &Band,
    first: usize,
    work: &mut Work,
    sink: &mut S,
) {
    let lo = band.lo(first);
    let width = band.hi(first + R - 1) - lo;
    let frames: [&[f64]; R] = std::array::from_fn(|r| &trainee[(first + r) * dims..][..dims]);
    block_costs::<R, LANES, FMA>(frames, work, lo, width);
    for r in 0..R {
        let row = &mut work.cost[r * work.cost_stride..][..width];
        row[..band.lo(first + r) - lo].fill(INF);
        row[band.hi(first + r) - lo..].fill(INF);
    }
    block_recurrence::<R>(work, width);
    for r in 0..R {
        let (row_lo, row_hi) = (band.lo(first + r), band.hi(first + r));
        let acc = &work.acc[(r + 1) * work.acc_stride..];
        sink(first + r, &acc[row_lo - lo + 1..row_hi - lo + 1]);
    }
}

/// `cost[r][k] = Σ_d (trainee[first + r][d] − expert[lo + k][d])²` for `k < width` (and a few
/// columns past it, which nobody reads).
#[inline(always)]
fn block_costs<const R: usize, const LANES: usize, const FMA: bool>(
    frames: [&[f64]; R],
    work: &mut Work,
    lo: usize,
    width: usize,
) {
    let dims = frames[0].len();
    for k in (0..width).step_by(LANES) {
        let mut sums = [[0.0f64; LANES]; R];
        for d in 0..dims {
            let expert: &[f64; LANES] = work.expert_t[d * work.stride + lo + k..]
                .first_chunk()
                .expect("the transposed expert is padded by MAX_LANES");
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
        for (r, sum) in sums.iter().enumerate() {
            work.cost[r * work.cost_stride + k..][..LANES].copy_from_slice(sum);
        }
    }
}

/// `acc[r + 1][k + 1] = cost[r][k] + min(acc[r][k], acc[r][k + 1], acc[r + 1][k])`, as a
/// wavefront: at step t row r does column t − r, so the R rows' chains run side by side.
#[inline(always)]
fn block_recurrence<const R: usize>(work: &mut Work, width: usize) {
    let (cs, st) = (work.cost_stride, work.acc_stride);
    let cost = &work.cost[..R * cs];
    let acc = &mut work.acc[..(R + 1) * st];
    let mut left = [INF; R];
    for r in 1..=R {
        acc[r * st] = INF;
    }
    for t in 0..width + R - 1 {
        for r in 0..R {
            let Some(k) = t.checked_sub(r).filter(|&k| k < width) else {
                continue;
            };
            let up = acc[r * st + k].min(acc[r * st + k + 1]);
            let here = cost[r * cs + k] + up.min(left[r]);
            acc[(r + 1) * st + k + 1] = here;
            left[r] = here;
        }
    }
}
