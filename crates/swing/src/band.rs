//! The Sakoe–Chiba band with dtaidistance's `window` semantics: cell (i, j) (trainee frame i,
//! expert frame j) is allowed when `i − j < window + max(0, n − m)` and
//! `j − i < window + max(0, m − n)` for n trainee and m expert frames. So window 1 is the
//! diagonal alone for equal lengths, and the band is widened by the length difference on the side
//! of the longer series, which keeps the last cell reachable.

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Band {
    rows: usize,
    cols: usize,
    /// Cells allowed below the diagonal (i > j) plus the diagonal itself.
    below: usize,
    /// Cells allowed above the diagonal (j > i) plus the diagonal itself.
    above: usize,
}

impl Band {
    /// `window` ≥ 1, or `None` for no band.
    pub(crate) fn new(rows: usize, cols: usize, window: Option<usize>) -> Band {
        let window = window.unwrap_or(rows.max(cols));
        Band {
            rows,
            cols,
            below: window + rows.saturating_sub(cols),
            above: window + cols.saturating_sub(rows),
        }
    }

    pub(crate) fn rows(&self) -> usize {
        self.rows
    }

    pub(crate) fn cols(&self) -> usize {
        self.cols
    }

    /// First allowed column of row `i`.
    pub(crate) fn lo(&self, i: usize) -> usize {
        (i + 1).saturating_sub(self.below)
    }

    /// One past the last allowed column of row `i`.
    pub(crate) fn hi(&self, i: usize) -> usize {
        (i + self.above).min(self.cols)
    }

    pub(crate) fn contains(&self, i: usize, j: usize) -> bool {
        i < self.rows && j >= self.lo(i) && j < self.hi(i)
    }

    /// The widest span of columns that `rows` consecutive rows touch together.
    pub(crate) fn widest_span(&self, rows: usize) -> usize {
        (self.below + self.above + rows)
            .saturating_sub(2)
            .min(self.cols)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn window_one_is_the_diagonal_and_length_difference_widens_one_side() {
        let square = Band::new(4, 4, Some(1));
        for i in 0..4 {
            assert_eq!((square.lo(i), square.hi(i)), (i, i + 1));
        }
        // 5 trainee frames against 3 expert frames, window 1: i − j < 3, j − i < 1.
        let tall = Band::new(5, 3, Some(1));
        let spans: Vec<_> = (0..5).map(|i| (tall.lo(i), tall.hi(i))).collect();
        assert_eq!(spans, [(0, 1), (0, 2), (0, 3), (1, 3), (2, 3)]);
        let wide = Band::new(3, 5, Some(1));
        let spans: Vec<_> = (0..3).map(|i| (wide.lo(i), wide.hi(i))).collect();
        assert_eq!(spans, [(0, 3), (1, 4), (2, 5)]);
        let none = Band::new(3, 5, None);
        assert!((0..3).all(|i| none.lo(i) == 0 && none.hi(i) == 5));
    }

    #[test]
    fn widest_span_bounds_every_block_of_rows() {
        for (rows, cols, window) in [
            (9, 4, Some(2)),
            (4, 9, Some(3)),
            (7, 7, None),
            (6, 6, Some(1)),
        ] {
            let band = Band::new(rows, cols, window);
            for block in 1..=4 {
                for first in 0..rows {
                    let last = (first + block - 1).min(rows - 1);
                    assert!(band.hi(last) - band.lo(first) <= band.widest_span(block));
                }
            }
        }
    }
}
