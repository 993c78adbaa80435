//! Two-level fractional factorial designs of resolution IV: which level each factor takes in each run of a screening.
//!
//! A design in 2^b runs is built from b base factors run as a full factorial; every
//! factor's column is the product of an odd number of base columns (a base factor is a
//! product of one). The product of two odd-weight columns has even weight, so it is
//! never a factor's column: no main effect is aliased with a two-factor interaction,
//! which is resolution IV. There are 2^(b−1) odd-weight columns, so 2^b runs hold up to
//! 2^(b−1) factors (16 runs 8, 32 runs 16): the smallest resolution IV designs for that
//! many factors (Box, Hunter & Hunter, "Statistics for Experimenters", 2nd ed., §6.13,
//! the fold-over of a saturated resolution III design).

/// A resolution IV two-level design: `runs` runs of `columns.len()` factors.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Design {
    /// The base factors (b of them, for 2^b runs).
    base: u32,
    /// For each factor, the base factors whose product is its column (a bit mask).
    columns: Vec<u32>,
}

impl Design {
    /// The smallest resolution IV design for `factors` factors (at least 1): columns of
    /// weight 1 (the base factors), then 3, then 5, ..., each weight in increasing order.
    pub fn resolution_iv(factors: usize) -> Result<Design, String> {
        if factors == 0 {
            return Err("a design needs at least one factor".to_string());
        }
        let mut base = 1;
        while 1usize << (base - 1) < factors {
            base += 1;
            if base > 20 {
                return Err(format!(
                    "{factors} factors is too many for a screening design"
                ));
            }
        }
        let mut masks: Vec<u32> = (1..1u32 << base)
            .filter(|m| m.count_ones() % 2 == 1)
            .collect();
        masks.sort_by_key(|m| (m.count_ones(), *m));
        masks.truncate(factors);
        Ok(Design {
            base,
            columns: masks,
        })
    }

    pub fn runs(&self) -> usize {
        1 << self.base
    }

    pub fn factors(&self) -> usize {
        self.columns.len()
    }

    /// Whether `factor` is at its high level in `run`: its column's sign, +1 when an even
    /// number of its base factors are low. Run 0 has every base factor low, so every
    /// factor low (all columns have odd weight): the all-default reading is run 0.
    pub fn high(&self, run: usize, factor: usize) -> bool {
        let mask = self.columns[factor];
        let low_letters = mask.count_ones() - (run as u32 & mask).count_ones();
        low_letters.is_multiple_of(2)
    }

    /// The sign (+1 high, −1 low) of `factor` in `run`.
    pub fn sign(&self, run: usize, factor: usize) -> f64 {
        if self.high(run, factor) {
            1.0
        } else {
            -1.0
        }
    }

    /// The design's generators in the usual notation, base factors named A, B, ...:
    /// "F = ABC" for each factor beyond the base ones.
    pub fn generators(&self) -> Vec<String> {
        let word = |m: u32| -> String {
            (0..self.base)
                .filter(|i| m >> i & 1 == 1)
                .map(|i| char::from(b'A' + i as u8))
                .collect()
        };
        self.columns
            .iter()
            .enumerate()
            .filter(|(_, m)| m.count_ones() > 1)
            .map(|(j, &m)| format!("{} = {}", factor_letter(j), word(m)))
            .collect()
    }
}

/// The letter a factor goes by in [`Design::generators`]: A–Z, then A1, B1, ...
fn factor_letter(j: usize) -> String {
    let letter = char::from(b'A' + (j % 26) as u8);
    match j / 26 {
        0 => letter.to_string(),
        n => format!("{letter}{n}"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn column(d: &Design, f: usize) -> Vec<f64> {
        (0..d.runs()).map(|r| d.sign(r, f)).collect()
    }

    fn dot(a: &[f64], b: &[f64]) -> f64 {
        a.iter().zip(b).map(|(x, y)| x * y).sum()
    }

    /// Every column is balanced and orthogonal to every other and to every product of
    /// two others: main effects are estimated clear of each other and of two-factor
    /// interactions, which is what resolution IV means.
    #[test]
    fn fifteen_factors_in_32_runs_at_resolution_iv() {
        let d = Design::resolution_iv(15).unwrap();
        assert_eq!(d.runs(), 32);
        let cols: Vec<Vec<f64>> = (0..15).map(|f| column(&d, f)).collect();
        for (i, a) in cols.iter().enumerate() {
            assert_eq!(a.iter().sum::<f64>(), 0.0, "factor {i} unbalanced");
            for (j, b) in cols.iter().enumerate() {
                if i != j {
                    assert_eq!(dot(a, b), 0.0, "factors {i} and {j}");
                }
                for (k, c) in cols.iter().enumerate() {
                    if k != i && k != j && j < k {
                        let bc: Vec<f64> = b.iter().zip(c).map(|(x, y)| x * y).collect();
                        assert_eq!(dot(a, &bc), 0.0, "{i} aliased with {j}×{k}");
                    }
                }
            }
        }
        assert!((0..15).all(|f| !d.high(0, f)), "run 0 is all low");
        // No two runs are the same reading.
        let mut rows: Vec<Vec<bool>> = (0..32)
            .map(|r| (0..15).map(|f| d.high(r, f)).collect())
            .collect();
        rows.sort();
        rows.dedup();
        assert_eq!(rows.len(), 32);
    }

    /// A design of resolution III would alias a main effect with an interaction: the
    /// test above would catch that, as it does for a column of even weight.
    #[test]
    fn an_even_column_would_be_aliased() {
        let mut d = Design::resolution_iv(4).unwrap();
        d.columns[3] = 0b011; // AB: even weight
        let (a, b, ab) = (column(&d, 0), column(&d, 1), column(&d, 3));
        let prod: Vec<f64> = a.iter().zip(&b).map(|(x, y)| x * y).collect();
        assert_eq!(dot(&ab, &prod).abs(), d.runs() as f64);
    }

    #[test]
    fn sizes_and_generators() {
        assert_eq!(Design::resolution_iv(1).unwrap().runs(), 2);
        assert_eq!(Design::resolution_iv(4).unwrap().runs(), 8);
        assert_eq!(Design::resolution_iv(8).unwrap().runs(), 16);
        assert_eq!(Design::resolution_iv(9).unwrap().runs(), 32);
        assert_eq!(Design::resolution_iv(16).unwrap().runs(), 32);
        assert_eq!(Design::resolution_iv(17).unwrap().runs(), 64);
        assert!(Design::resolution_iv(0).is_err());
        let g = Design::resolution_iv(6).unwrap().generators();
        assert_eq!(g, vec!["E = ABC", "F = ABD"]);
    }
}
