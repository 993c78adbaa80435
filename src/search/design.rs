//! Two-level fractional factorial designs: which level each factor takes in each run of a screening (resolution IV) or of its follow-up (a half fraction of resolution V or more).
//!
//! A design in 2^b runs is built from b base factors run as a full factorial; every
//! factor's column is the product of an odd number of base columns (a base factor is a
//! product of one). The product of two odd-weight columns has even weight, so it is
//! never a factor's column: no main effect is aliased with a two-factor interaction,
//! which is resolution IV. There are 2^(b−1) odd-weight columns, so 2^b runs hold up to
//! 2^(b−1) factors (16 runs 8, 32 runs 16): the smallest resolution IV designs for that
//! many factors (Box, Hunter & Hunter, "Statistics for Experimenters", 2nd ed., §6.13,
//! the fold-over of a saturated resolution III design).

/// A resolution IV two-level design: `runs` runs of `columns.len()` factors, and
/// optionally one three-level factor on the first two base factors.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Design {
    /// The base factors (b of them, for 2^b runs).
    base: u32,
    /// For each two-level factor, the base factors whose product is its column (a bit
    /// mask).
    columns: Vec<u32>,
    /// Whether base factors A and B carry a three-level factor (see [`Design::mixed`]).
    three_level: bool,
}

impl Design {
    /// The smallest resolution IV design for `factors` factors (at least 1): columns of
    /// weight 1 (the base factors), then 3, then 5, ..., each weight in increasing order.
    /// The search screens with [`Design::mixed`]; this plain design is the tests' check
    /// of the column rule the two share.
    #[cfg(test)]
    fn resolution_iv(factors: usize) -> Result<Design, String> {
        if factors == 0 {
            return Err("a design needs at least one factor".to_string());
        }
        Design::odd_columns(factors, false)
    }

    /// One three-level factor and `factors` two-level ones. The three-level factor takes
    /// its level from base factors A and B: level 0 where they agree (half the runs),
    /// level 1 where A alone is high, level 2 where B alone is (a quarter each). The
    /// two-level factors take odd-weight columns other than A and B, so within each of
    /// the three levels every two-level factor is balanced (its column is none of 1,
    /// A, B, AB) and each level's mean is clear of their main effects, and theirs clear
    /// of its. Their main effects stay clear of interactions among themselves; the AB
    /// part of the three-level factor is aliased with some of its interactions with
    /// them (AB·C = ABC), the price of a third level in as many runs.
    pub fn mixed(factors: usize) -> Result<Design, String> {
        Design::odd_columns(factors, true)
    }

    /// A half fraction for a follow-up of `factors` two-level factors (3 to 21): a full
    /// factorial on the first `factors − 1` as base factors, and the last on the
    /// product of the largest odd number of them (all when that number is odd, all but
    /// the last when it is even), so that run 0 is every factor low, as in the
    /// screening. The defining word has `factors` or `factors − 1` letters: resolution
    /// VI for 7 factors in 64 runs, where every two-factor interaction is clear of every
    /// main effect and of every other two-factor interaction (Box, Hunter & Hunter,
    /// §6.7), which the screening's resolution IV is not.
    pub fn half_fraction(factors: usize) -> Result<Design, String> {
        if !(3..=21).contains(&factors) {
            return Err(format!(
                "a follow-up design takes 3 to 21 factors, not {factors}"
            ));
        }
        let base = factors as u32 - 1;
        let odd = if base % 2 == 1 { base } else { base - 1 };
        let mut columns: Vec<u32> = (0..base).map(|i| 1 << i).collect();
        columns.push((1 << odd) - 1);
        Ok(Design {
            base,
            columns,
            three_level: false,
        })
    }

    /// The fewest base factors whose odd-weight columns (less A and B when they carry a
    /// three-level factor) number at least `factors`, and the first `factors` of those
    /// columns by weight, then by mask.
    fn odd_columns(factors: usize, three_level: bool) -> Result<Design, String> {
        let reserved: &[u32] = if three_level { &[0b01, 0b10] } else { &[] };
        let usable = |b: u32| (1usize << (b - 1)) - reserved.len();
        let mut base = if three_level { 2 } else { 1 };
        while usable(base) < factors {
            base += 1;
            if base > 20 {
                return Err(format!(
                    "{factors} factors is too many for a screening design"
                ));
            }
        }
        let mut masks: Vec<u32> = (1..1u32 << base)
            .filter(|m| m.count_ones() % 2 == 1 && !reserved.contains(m))
            .collect();
        masks.sort_by_key(|m| (m.count_ones(), *m));
        masks.truncate(factors);
        Ok(Design {
            base,
            columns: masks,
            three_level,
        })
    }

    /// The three-level factor's level in `run` (0, 1 or 2); 0 when the design has none.
    pub fn level(&self, run: usize) -> usize {
        if !self.three_level {
            return 0;
        }
        match (run & 1 == 1, run & 2 == 2) {
            (true, false) => 1,
            (false, true) => 2,
            _ => 0,
        }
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

    /// Each two-level factor's column as a word in the base factors A, B, ...: "C",
    /// "ABC", ... (the three-level factor of a mixed design is on A and B).
    pub fn columns(&self) -> Vec<String> {
        self.columns
            .iter()
            .map(|&m| {
                (0..self.base)
                    .filter(|i| m >> i & 1 == 1)
                    .map(|i| char::from(b'A' + i as u8))
                    .collect()
            })
            .collect()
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

    /// The mixed design: 14 two-level factors and one of three levels in 32 runs; every
    /// two-level column balanced within each level, orthogonal to the others and to
    /// their products; run 0 has everything low and level 0.
    #[test]
    fn fourteen_factors_and_a_three_level_one_in_32_runs() {
        let d = Design::mixed(14).unwrap();
        assert_eq!(d.runs(), 32);
        let levels: Vec<usize> = (0..32).map(|r| d.level(r)).collect();
        assert_eq!(levels.iter().filter(|&&l| l == 0).count(), 16);
        assert_eq!(levels.iter().filter(|&&l| l == 1).count(), 8);
        assert_eq!(levels.iter().filter(|&&l| l == 2).count(), 8);
        assert_eq!(d.level(0), 0);
        assert!((0..14).all(|f| !d.high(0, f)));
        let cols: Vec<Vec<f64>> = (0..14).map(|f| column(&d, f)).collect();
        for (i, a) in cols.iter().enumerate() {
            for level in 0..3 {
                let within: f64 = (0..32).filter(|&r| levels[r] == level).map(|r| a[r]).sum();
                assert_eq!(within, 0.0, "factor {i} unbalanced at level {level}");
            }
            for (j, b) in cols.iter().enumerate() {
                if j != i {
                    assert_eq!(dot(a, b), 0.0, "factors {i} and {j}");
                }
                for (k, c) in cols.iter().enumerate().skip(j + 1) {
                    if i != j && i != k {
                        let bc: Vec<f64> = b.iter().zip(c).map(|(x, y)| x * y).collect();
                        assert_eq!(dot(a, &bc), 0.0, "{i} aliased with {j}×{k}");
                    }
                }
            }
        }
        assert!(Design::mixed(15).unwrap().runs() == 64);
        assert_eq!(Design::resolution_iv(3).unwrap().level(3), 0);
    }

    /// The follow-up's 7 factors in 64 runs: every main effect and every two-factor
    /// interaction is orthogonal to every other (resolution V or more), run 0 is all
    /// low, and each factor is balanced.
    #[test]
    fn the_follow_up_separates_every_two_factor_interaction() {
        let d = Design::half_fraction(7).unwrap();
        assert_eq!((d.runs(), d.factors()), (64, 7));
        assert_eq!(d.columns().last().unwrap(), "ABCDE");
        let mut words: Vec<Vec<f64>> = (0..7).map(|f| column(&d, f)).collect();
        for i in 0..7 {
            for j in i + 1..7 {
                let (a, b) = (column(&d, i), column(&d, j));
                words.push(a.iter().zip(&b).map(|(x, y)| x * y).collect());
            }
        }
        assert_eq!(words.len(), 7 + 21);
        for (i, a) in words.iter().enumerate() {
            assert_eq!(a.iter().sum::<f64>(), 0.0, "word {i} is balanced");
            for b in &words[i + 1..] {
                assert_eq!(dot(a, b), 0.0);
            }
        }
        assert!((0..7).all(|f| !d.high(0, f)));
        // Resolution IV would not do: in the screening's 16-run design for 8 factors
        // some two-factor interactions are aliased with each other.
        let iv = Design::resolution_iv(8).unwrap();
        let ab: Vec<f64> = (0..16).map(|r| iv.sign(r, 0) * iv.sign(r, 1)).collect();
        let aliased = (0..8)
            .flat_map(|i| (i + 1..8).map(move |j| (i, j)))
            .any(|(i, j)| {
                (i, j) != (0, 1)
                    && dot(
                        &ab,
                        &(0..16)
                            .map(|r| iv.sign(r, i) * iv.sign(r, j))
                            .collect::<Vec<_>>(),
                    ) != 0.0
            });
        assert!(aliased);
        assert!(Design::half_fraction(2).is_err() && Design::half_fraction(22).is_err());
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
        let g = Design::resolution_iv(6).unwrap().columns();
        assert_eq!(g, vec!["A", "B", "C", "D", "ABC", "ABD"]);
        let m = Design::mixed(4).unwrap().columns();
        assert_eq!(m, vec!["C", "D", "ABC", "ABD"]);
    }
}
