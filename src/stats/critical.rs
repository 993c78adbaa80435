//! Critical values of Student's t on a grid of degrees of freedom, for judging many intervals without computing each one's quantile.

use std::sync::OnceLock;

use super::{around, assert_confidence, t_quantile, Estimate, Interval};

/// The critical values `t_{1-(1-c)/2, df}` of one confidence on a grid of degrees of
/// freedom, each computed the first time it is asked for, so that a bootstrap judging
/// hundreds of thousands of intervals (the report's ceiling and power, docs/PERFORMANCE.md,
/// "What the ceiling and the power cost") calls statrs's inverse t CDF (a Newton
/// iteration over the incomplete beta, half of a replication's cost) a few hundred
/// times instead of once per interval.
///
/// The quantile falls as df grows, so on a cell `[dfᵢ, dfᵢ + STEP]` it lies between the
/// quantiles at the cell's two ends; widened by the relative `MARGIN` (statrs finds a
/// quantile to about 1e-13, and `(df − 1)/STEP` may round across a cell's edge), they
/// bracket what [`t_quantile`] gives at any df of the cell. An interval at the low end of
/// the bracket lies inside the exact one, which lies inside the one at the high end.
pub struct Criticals {
    confidence: f64,
    cells: Vec<OnceLock<f64>>,
}

impl Criticals {
    /// The grid's spacing in degrees of freedom, from df = 1.
    const STEP: f64 = 1.0 / 16.0;
    /// The bracket's relative widening on either side.
    const MARGIN: f64 = 1e-6;

    /// The grid at `confidence` for degrees of freedom from 1 to `max_df`; others are
    /// computed exactly each time.
    ///
    /// # Panics
    ///
    /// If `confidence` is not strictly between 0 and 1.
    pub fn new(confidence: f64, max_df: f64) -> Criticals {
        assert_confidence(confidence);
        let cells = ((max_df - 1.0).max(0.0) / Self::STEP).ceil() as usize + 2;
        Criticals {
            confidence,
            cells: (0..cells).map(|_| OnceLock::new()).collect(),
        }
    }

    /// The confidence of the critical values.
    pub fn confidence(&self) -> f64 {
        self.confidence
    }

    /// The quantile at grid point `i`.
    fn at(&self, i: usize) -> f64 {
        *self.cells[i].get_or_init(|| t_quantile(1.0 + i as f64 * Self::STEP, self.confidence))
    }

    /// Critical values certainly below and above `t_quantile(df, confidence)`, or `None`
    /// off the grid (df below 1, NaN, or beyond `max_df`).
    fn bracket(&self, df: f64) -> Option<(f64, f64)> {
        let x = (df - 1.0) / Self::STEP;
        if !(x >= 0.0 && x < (self.cells.len() - 1) as f64) {
            return None;
        }
        let i = x as usize;
        Some((
            self.at(i + 1) * (1.0 - Self::MARGIN),
            self.at(i) * (1.0 + Self::MARGIN),
        ))
    }

    /// `verdict(estimate.interval(confidence))`, mostly without computing the interval's
    /// critical value: `verdict` is asked of the intervals at both ends of the bracket and,
    /// when they agree, so does the exact one, which lies between them; otherwise (or off
    /// the grid) the exact interval is computed. This needs `verdict` to be *convex* in
    /// the interval: of three nested intervals, the middle one's verdict is the outer
    /// ones' when they agree (true of every rule that asks whether an end lies beyond a
    /// bound, or a combination of them taken in order, as the claims' rules do).
    pub fn judge<V: PartialEq>(
        &self,
        estimate: &Estimate,
        verdict: impl Fn(Option<Interval>) -> V,
    ) -> V {
        if let Some((e, se, df)) = estimate.parts().filter(|p| p.1 > 0.0) {
            if let Some((low, high)) = self.bracket(df) {
                if let (Some(inner), Some(outer)) = (around(e, se, low), around(e, se, high)) {
                    let v = verdict(Some(inner));
                    if v == verdict(Some(outer)) {
                        return v;
                    }
                }
            }
        }
        verdict(estimate.interval(self.confidence))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A small deterministic generator of uniforms in [0, 1).
    fn uniforms(mut state: u64) -> impl FnMut() -> f64 {
        move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64
        }
    }

    /// The grid's bracket holds statrs's quantile at every df of a cell, the grid points
    /// and the df just beside them included.
    #[test]
    fn the_grid_brackets_the_exact_quantile() {
        let mut next = uniforms(0x9E37_79B9_7F4A_7C15);
        for confidence in [0.5, 0.8, 0.9, 0.95, 0.99, 0.999] {
            let grid = Criticals::new(confidence, 120.0);
            let mut dfs: Vec<f64> = (0..2000).map(|_| 1.0 + 119.0 * next()).collect();
            for i in 0..200 {
                let at = 1.0 + i as f64 * Criticals::STEP;
                dfs.extend([at, at.next_down(), at.next_up()]);
            }
            for df in dfs {
                let exact = t_quantile(df, confidence);
                if let Some((low, high)) = grid.bracket(df) {
                    assert!(
                        low <= exact && exact <= high,
                        "{confidence} {df}: {low} {exact} {high}"
                    );
                    if df >= 5.0 {
                        assert!(high - low < 0.02 * exact, "{confidence} {df}: {low} {high}");
                    }
                } else {
                    assert!(df < 1.0, "{df} is on the grid");
                }
            }
            assert_eq!(grid.bracket(0.99), None);
            assert_eq!(grid.bracket(f64::NAN), None);
            assert_eq!(grid.bracket(500.0), None);
        }
    }

    /// [`Criticals::judge`] gives the verdict of the exact interval, for a verdict that
    /// asks on which side of a bound each end lies, with bounds exactly at the exact
    /// interval's ends and just beside them, where the bracket cannot decide.
    #[test]
    fn the_grid_judges_as_the_exact_interval() {
        let mut next = uniforms(0x2545_F491_4F6C_DD1D);
        let mut fallbacks = [0usize; 2];
        for round in 0..20_000 {
            let confidence = [0.8, 0.9, 0.95, 0.99][round % 4];
            let grid = Criticals::new(confidence, 40.0);
            // Mostly on the grid; some below 1 and beyond 40 (exact every time).
            let df = 0.5 + 45.0 * next();
            let (centre, se) = (10.0 * next() - 5.0, 0.01 + 3.0 * next());
            let est = Estimate {
                estimate: Some(centre),
                se: Some(se),
                df: Some(df),
            };
            let exact = est.interval(confidence).unwrap();
            let bound = match round % 6 {
                0 => exact.low,
                1 => exact.high,
                2 => exact.low.next_up(),
                3 => exact.high.next_down(),
                4 => exact.low + se * 1e-4 * (next() - 0.5),
                _ => 10.0 * next() - 5.0,
            };
            let sides = |i: Option<Interval>| {
                i.map(|i| (i.low.partial_cmp(&bound), i.high.partial_cmp(&bound)))
            };
            let calls = std::cell::Cell::new(0);
            let got = grid.judge(&est, |i| {
                calls.set(calls.get() + 1);
                sides(i)
            });
            assert_eq!(
                got,
                sides(Some(exact)),
                "{confidence} df={df} {centre}±{se} at {bound}"
            );
            fallbacks[usize::from(calls.get() == 3)] += 1;
        }
        // Both paths are taken (bounds at or beside the ends mostly need the exact one).
        assert!(fallbacks[0] > 3000 && fallbacks[1] > 3000, "{fallbacks:?}");
        // No spread: the point, as the exact interval.
        let point = Estimate {
            estimate: Some(2.0),
            se: Some(0.0),
            df: Some(9.0),
        };
        let grid = Criticals::new(0.9, 40.0);
        assert_eq!(grid.judge(&point, |i| i), point.interval(0.9));
        assert_eq!(grid.judge(&Estimate::NONE, |i| i), None);
    }
}
