//! How often a claim's stated result comes out: at the thesis's own sample size under a reading (its power), and in a world exactly as the claims say (the ceiling).
//!
//! A [`Pool`] holds, for every check of every claim, the values of each point it
//! compares, by trial index. A *replication* draws trial indices once (the same indices
//! for every point, as the thesis ran one set of trials per experiment) and judges every
//! check on the drawn trials by both rules; a claim comes out when all its checks do
//! (the thesis's rule) or family-wise (the strict rule, with Holm's correction).
//!
//! - **Power** ([`Pool::power`]): draws of n trials *without* replacement from a larger
//!   pool, as if the thesis's design (10 trials per point) had been run again under this
//!   reading. A claim's probability is the share of draws in which it comes out.
//! - **Ceiling** ([`Pool::ceiling`]): draws of n trials *with* replacement (a bootstrap
//!   of the reading's own trial-to-trial spread), each check's estimate and interval
//!   moved by the same amount so that its centre is what the claim states: 0 for "no
//!   change"; the reading's own effect for a change where it has the stated sign, else
//!   the smallest effect that matters (δ, or v for "at least v"); for "no rise" the
//!   reading's effect if it is a fall, else 0. Each check is moved by itself, so a point
//!   two claims speak of in opposite directions is as each claim says, in turn. That is
//!   the best any reading could score at that sample size, since its claims are then
//!   true: the share of draws in which a claim still does not come out is the price of
//!   the sample size and of the rule.
//!
//! Every replication's generator is ChaCha8 seeded from the caller's seed with the
//! replication's index as its stream, so the result does not depend on the thread count.

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;

use super::{family, judge, judge_thesis, Assessment, Claim, Compared, Context, Expect, Verdict};
use crate::experiments::Point;
use crate::stats::{self, Criticals, Estimate, Interval, Moments, TTest};

/// Replications behind every probability the report and the search give: a share's
/// Monte Carlo standard error is then at most 1.1 points.
pub const DRAWS: usize = 2000;

/// The thesis's trials per point (§4.1), at which its power is judged.
pub const THESIS_TRIALS: usize = 10;

/// One point's values of a check's metric, by trial index (`None`: censored or absent).
type ByTrial = Vec<Option<f64>>;

/// One check, ready to be judged on drawn trials.
#[derive(Clone, Debug)]
struct PooledCheck {
    judged: Expect,
    delta: f64,
    /// Index of the check's confidence in [`Pool::confidences`].
    confidence: usize,
    /// Coefficient and values (an index into [`Pool::series`]) of each mean in the
    /// estimate: treatment and baseline, or the four of a growth's contrast.
    terms: Vec<(f64, usize)>,
    /// The estimate on every trial of the pool, where the ceiling's shift starts from.
    full: Option<f64>,
}

/// One claim's checks.
#[derive(Clone, Debug)]
struct PooledClaim {
    claim: u32,
    confidence: f64,
    checks: Vec<PooledCheck>,
}

/// How often one claim came out over the replications.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Odds {
    pub claim: u32,
    /// Share of replications reproducing it by the thesis's rule.
    pub thesis: f64,
    /// Share reproducing it family-wise by the strict rule.
    pub strict: f64,
    pub draws: usize,
}

impl Odds {
    /// The thesis's-rule probability's 95% Wilson interval over the replications.
    pub fn thesis_interval(&self) -> Interval {
        wilson(self.thesis, self.draws)
    }

    /// The probability floored at 1/(B + 1), as the log-likelihood takes it.
    pub fn floored(&self) -> f64 {
        self.thesis.max(1.0 / (self.draws as f64 + 1.0))
    }
}

/// The replications' results for a set of claims.
#[derive(Clone, Debug, PartialEq)]
pub struct Outcomes {
    /// Trials per point in each replication.
    pub n: usize,
    pub odds: Vec<Odds>,
    /// `thesis_counts[c]`: replications in which exactly c claims came out by the
    /// thesis's rule; `strict_counts` the same family-wise by the strict rule.
    pub thesis_counts: Vec<usize>,
    pub strict_counts: Vec<usize>,
}

impl Outcomes {
    /// The expected number of claims reproduced by the thesis's rule, and by the strict
    /// rule family-wise.
    pub fn expected(&self) -> (f64, f64) {
        (
            self.odds.iter().map(|o| o.thesis).sum(),
            self.odds.iter().map(|o| o.strict).sum(),
        )
    }

    /// The log-likelihood of the thesis's pattern: Σ log p over the claims, by the
    /// thesis's rule, p floored at 1/(B + 1).
    pub fn log_likelihood(&self) -> f64 {
        self.odds.iter().map(|o| o.floored().ln()).sum()
    }

    /// The odds of one claim, if it was pooled.
    pub fn of(&self, claim: u32) -> Option<&Odds> {
        self.odds.iter().find(|o| o.claim == claim)
    }
}

/// The checks of a set of claims with their values by trial, from which replications are
/// drawn.
#[derive(Clone, Debug)]
pub struct Pool {
    claims: Vec<PooledClaim>,
    /// Trial indices 0..trials exist at every point.
    trials: usize,
    test: TTest,
    /// The checks' distinct confidences, each with its own grid of critical values.
    confidences: Vec<f64>,
    /// The distinct values by trial that the checks compare (a baseline point's serves
    /// many checks), so that a replication computes each one's moments once.
    series: Vec<ByTrial>,
}

impl Pool {
    /// The claims of `claims` that have data in `cx`'s trials (a claim lacking trials
    /// at any point is left out), with `cx`'s t-test.
    pub fn new<'c>(cx: &Context<'_>, claims: impl IntoIterator<Item = &'c Claim>) -> Pool {
        let mut pooled = Vec::new();
        let (mut confidences, mut series) = (Vec::new(), Vec::new());
        let mut of = |p: &Point, c: &super::Check| index_of(&mut series, by_trial(cx, p, c));
        for claim in claims {
            let a: Assessment = cx.assess(claim);
            if a.verdict == Verdict::NoData {
                continue;
            }
            let checks = a
                .checks
                .iter()
                .map(|c| {
                    let terms = match &c.compared {
                        Compared::Difference {
                            treatment,
                            baseline,
                        } => vec![(1.0, of(treatment, c)), (-1.0, of(baseline, c))],
                        Compared::Growth { to, from } => vec![
                            (1.0, of(&to.0, c)),
                            (-1.0, of(&to.1, c)),
                            (-1.0, of(&from.0, c)),
                            (1.0, of(&from.1, c)),
                        ],
                    };
                    PooledCheck {
                        judged: c.judged,
                        delta: c.delta,
                        confidence: index_of(&mut confidences, c.confidence),
                        terms,
                        full: c.estimate,
                    }
                })
                .collect();
            pooled.push(PooledClaim {
                claim: claim.id,
                confidence: claim.confidence,
                checks,
            });
        }
        Pool {
            claims: pooled,
            trials: series.iter().map(Vec::len).max().unwrap_or(0),
            test: cx.test,
            confidences,
            series,
        }
    }

    /// Trials per point in the pool.
    pub fn trials(&self) -> usize {
        self.trials
    }

    /// Whether the pool holds any claim.
    pub fn is_empty(&self) -> bool {
        self.claims.is_empty()
    }

    /// The thesis's design run again `draws` times under the pool's reading: `n` trials
    /// per point drawn without replacement (`None` when the pool has no more than `n`,
    /// so every draw would be the pool itself).
    pub fn power(&self, n: usize, draws: usize, seed: u64) -> Option<Outcomes> {
        (n >= 2 && self.trials > n).then(|| self.replicate(n, draws, seed, Draw::Without))
    }

    /// A world exactly as the claims say, with the pool's spread: `n` trials per point
    /// drawn with replacement, each check moved to the claim's value.
    pub fn ceiling(&self, n: usize, draws: usize, seed: u64) -> Option<Outcomes> {
        (n >= 2 && self.trials >= 2).then(|| self.replicate(n, draws, seed, Draw::Bootstrap))
    }

    fn replicate(&self, n: usize, draws: usize, seed: u64, how: Draw) -> Outcomes {
        // A contrast of four means of n values has at most 4(n − 1) degrees of freedom, a
        // difference of two 2(n − 1).
        self.replicate_on(n, draws, seed, how, 4.0 * n as f64)
    }

    /// [`Pool::replicate`] with critical values on a grid up to `max_df` degrees of
    /// freedom (beyond it each is computed exactly: the tests compare the two).
    fn replicate_on(&self, n: usize, draws: usize, seed: u64, how: Draw, max_df: f64) -> Outcomes {
        let criticals: Vec<Criticals> = self
            .confidences
            .iter()
            .map(|&c| Criticals::new(c, max_df))
            .collect();
        let on = Drawn {
            test: self.test,
            shift: how == Draw::Bootstrap,
            criticals: &criticals,
        };
        let results: Vec<Vec<(bool, bool)>> = (0..draws)
            .into_par_iter()
            .map_init(Vec::new, |values: &mut Vec<f64>, r| {
                let mut rng = ChaCha8Rng::seed_from_u64(seed);
                rng.set_stream(r as u64);
                let picked: Vec<usize> = match how {
                    Draw::Without => rand::seq::index::sample(&mut rng, self.trials, n).into_vec(),
                    Draw::Bootstrap => (0..n).map(|_| rng.random_range(0..self.trials)).collect(),
                };
                let moments: Vec<Moments> = self
                    .series
                    .iter()
                    .map(|by_trial| {
                        values.clear();
                        values.extend(
                            picked
                                .iter()
                                .filter_map(|&t| by_trial.get(t).copied().flatten()),
                        );
                        Moments::of(values)
                    })
                    .collect();
                self.claims
                    .iter()
                    .map(|c| c.outcome(&moments, &on))
                    .collect()
            })
            .collect();
        let m = self.claims.len();
        let mut thesis_counts = vec![0; m + 1];
        let mut strict_counts = vec![0; m + 1];
        for r in &results {
            thesis_counts[r.iter().filter(|o| o.0).count()] += 1;
            strict_counts[r.iter().filter(|o| o.1).count()] += 1;
        }
        let odds = self
            .claims
            .iter()
            .enumerate()
            .map(|(i, c)| {
                let share = |f: fn(&(bool, bool)) -> bool| {
                    results.iter().filter(|r| f(&r[i])).count() as f64 / draws.max(1) as f64
                };
                Odds {
                    claim: c.claim,
                    thesis: share(|o| o.0),
                    strict: share(|o| o.1),
                    draws,
                }
            })
            .collect();
        Outcomes {
            n,
            odds,
            thesis_counts,
            strict_counts,
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Draw {
    Without,
    Bootstrap,
}

/// What every check of a replication is judged with.
struct Drawn<'a> {
    test: TTest,
    /// Whether each check is moved to the claim's value (the ceiling).
    shift: bool,
    /// The critical values of each of [`Pool::confidences`].
    criticals: &'a [Criticals],
}

/// One check's verdicts on drawn trials.
struct Judged {
    /// By the thesis's rule.
    thesis: Verdict,
    /// By the strict rule.
    strict: Verdict,
    /// The (moved) estimate, its standard error and degrees of freedom, from which the
    /// p-value of a strict failure comes.
    parts: Option<(f64, f64, f64)>,
}

impl PooledClaim {
    /// Whether the claim comes out on the drawn trials, given the moments of each of
    /// [`Pool::series`] on them: by the thesis's rule, and family-wise by the strict rule.
    fn outcome(&self, moments: &[Moments], on: &Drawn<'_>) -> (bool, bool) {
        let judged: Vec<(Judged, &PooledCheck)> = self
            .checks
            .iter()
            .map(|c| (c.judge(moments, on), c))
            .collect();
        let thesis = judged.iter().all(|(j, _)| j.thesis == Verdict::Reproduced);
        let strict = judged.iter().map(|(j, _)| j.strict);
        // Holm's correction only turns failures into inconclusives: without a failure the
        // family's verdict is the checks' own, and no p-value (a t CDF each) is needed.
        if !strict.clone().any(|v| v == Verdict::NotReproduced) {
            return (thesis, Verdict::all(strict) == Verdict::Reproduced);
        }
        let alpha = 1.0 - self.confidence;
        let (ps, index): (Vec<f64>, Vec<usize>) = judged
            .iter()
            .enumerate()
            .filter_map(|(i, (j, c))| {
                let p = family::failure_p_of(c.judged, j.strict, j.parts?, c.delta);
                Some((p, i))
            })
            .unzip();
        let mut held = vec![None; judged.len()];
        for (i, adjusted) in index.into_iter().zip(stats::holm(&ps)) {
            held[i] = Some(adjusted);
        }
        let family = Verdict::all(strict.zip(&held).map(|(v, h)| match (v, h) {
            (Verdict::NotReproduced, Some(h)) if *h >= alpha => Verdict::Inconclusive,
            (v, _) => v,
        }));
        (thesis, family == Verdict::Reproduced)
    }
}

impl PooledCheck {
    /// The check's verdicts on the drawn trials, moved to the claim's value when
    /// `on.shift`. The interval's critical value comes from `on`'s grid
    /// ([`Criticals::judge`]: the same verdicts as the exact interval, mostly without it).
    fn judge(&self, moments: &[Moments], on: &Drawn<'_>) -> Judged {
        let estimate = self.estimate(moments, on.test);
        let by = match (on.shift, self.full) {
            (true, Some(full)) => self.target(full) - full,
            _ => 0.0,
        };
        let moved = estimate.estimate.map(|e| e + by);
        let (thesis, strict) = on.criticals[self.confidence].judge(&estimate, |interval| {
            let interval = interval.map(|i| Interval {
                low: i.low + by,
                high: i.high + by,
            });
            (
                judge_thesis(self.judged, moved, interval),
                judge(self.judged, interval, self.delta),
            )
        });
        Judged {
            thesis,
            strict,
            parts: estimate.parts().map(|(e, se, df)| (e + by, se, df)),
        }
    }

    /// The check's estimate on the drawn trials (unmoved), from the moments of each of
    /// [`Pool::series`] on them.
    fn estimate(&self, moments: &[Moments], test: TTest) -> Estimate {
        match self.terms[..] {
            [(_, treatment), (_, baseline)] => {
                stats::difference_of(&moments[baseline], &moments[treatment], test)
            }
            _ => {
                let terms: Vec<(f64, Moments)> =
                    self.terms.iter().map(|&(k, i)| (k, moments[i])).collect();
                stats::contrast_of(&terms)
            }
        }
    }

    /// Where the ceiling's world puts this check's estimate (the module's documentation).
    fn target(&self, full: f64) -> f64 {
        match self.judged {
            Expect::Rise if full > 0.0 => full,
            Expect::Rise => self.delta,
            Expect::Fall if full < 0.0 => full,
            Expect::Fall => -self.delta,
            Expect::NoChange => 0.0,
            Expect::NoRise => full.min(0.0),
            Expect::AtLeast(v) => full.max(v),
        }
    }
}

/// The index of `x` in `list`, where it is put if it is not there yet.
fn index_of<T: PartialEq>(list: &mut Vec<T>, x: T) -> usize {
    list.iter().position(|y| *y == x).unwrap_or_else(|| {
        list.push(x);
        list.len() - 1
    })
}

/// A point's values of the check's metric, by trial index.
fn by_trial(cx: &Context<'_>, p: &Point, c: &super::Check) -> ByTrial {
    let mut out = ByTrial::new();
    for (trial, v) in cx.samples().indexed(p, c.metric) {
        let t = trial as usize;
        if out.len() <= t {
            out.resize(t + 1, None);
        }
        out[t] = Some(v);
    }
    out
}

/// The 95% Wilson score interval of a share `p` of `n` draws.
fn wilson(p: f64, n: usize) -> Interval {
    let (n, z) = (n.max(1) as f64, 1.959_963_984_540_054);
    let centre = (p + z * z / (2.0 * n)) / (1.0 + z * z / n);
    let half = z / (1.0 + z * z / n) * (p * (1.0 - p) / n + z * z / (4.0 * n * n)).sqrt();
    Interval {
        low: (centre - half).max(0.0),
        high: (centre + half).min(1.0),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::claims::ClaimSet;
    use crate::experiments::tables::Samples;
    use crate::experiments::trials::TrialRecord;
    use crate::experiments::{Experiment, Overrides};
    use crate::model::policy::K;

    /// Two claims at k = 2 against k = ∞: mission time rises, map contribution does not
    /// change.
    const CLAIMS: &str = r#"{"claims": [
      {"id": 1, "experiment": 2, "section": "4.2.2", "summary": "rise", "quote": "q",
       "confidence": 0.9, "tests": [{"metric": "mission_time", "expect": "rise", "at": {"k": [2]}}]},
      {"id": 2, "experiment": 2, "section": "4.2.2", "summary": "none", "quote": "q",
       "confidence": 0.9, "tests": [{"metric": "mean_map_contribution", "expect": "no change", "at": {"k": [2]}}]}
    ]}"#;

    /// `trials` trials of every sweep-k point: mission time 50,000 + `time_rise` at
    /// k = 2 (sd 10,000), map contribution 10 + `mc_rise` at k = 2 (sd 1).
    fn world(trials: u32, time_rise: f64, mc_rise: f64) -> (Experiment, Vec<TrialRecord>) {
        let exp = Experiment::built_in("sweep-k", &Overrides::default()).unwrap();
        let mut rng = ChaCha8Rng::seed_from_u64(11);
        let mut normal = move || {
            let (u, v): (f64, f64) = (rng.random(), rng.random());
            (-2.0 * (1.0 - u).ln()).sqrt() * (std::f64::consts::TAU * v).cos()
        };
        let mut records = Vec::new();
        for p in &exp.plan.points {
            let at2 = p.k == Some(K::Finite(2.0));
            for trial in 0..trials {
                let time = 50_000.0 + if at2 { time_rise } else { 0.0 } + 10_000.0 * normal();
                let mc = 10.0 + if at2 { mc_rise } else { 0.0 } + normal();
                records.push(TrialRecord {
                    mission_time: Some(time as u64),
                    steps_run: time as u64,
                    mean_map_contribution: mc,
                    ..TrialRecord::blank(p, trial, 0)
                });
            }
        }
        (exp, records)
    }

    fn pool(exp: &Experiment, records: &[TrialRecord]) -> Pool {
        let samples = Samples::new(records, false);
        let base = super::super::base_point(&exp.plan).unwrap();
        let cx = Context::new(&samples, base, TTest::Welch);
        let set = ClaimSet::parse("test", CLAIMS).unwrap();
        Pool::new(&cx, &set.claims)
    }

    #[test]
    fn power_is_the_share_of_thesis_sized_draws_that_show_the_claim() {
        let (exp, records) = world(100, 30_000.0, 0.0);
        let pool = pool(&exp, &records);
        assert_eq!(pool.trials(), 100);
        let out = pool.power(10, 2000, 7).unwrap();
        let (rise, none) = (out.of(1).unwrap(), out.of(2).unwrap());
        // A rise of 3 sd at 10 trials a side is significant almost always.
        assert!(rise.thesis > 0.97, "{rise:?}");
        // Under no effect, "not significant at 90%" comes out about 90% of the time.
        assert!((none.thesis - 0.9).abs() < 0.04, "{none:?}");
        let iv = none.thesis_interval();
        assert!(iv.low < none.thesis && none.thesis < iv.high && iv.high - iv.low < 0.05);
        assert_eq!(out.thesis_counts.iter().sum::<usize>(), 2000);
        let (expected, _) = out.expected();
        assert!((expected - rise.thesis - none.thesis).abs() < 1e-12);
        let ll = out.log_likelihood();
        assert!((ll - (rise.floored().ln() + none.floored().ln())).abs() < 1e-12);
        // Reproducible, and the pool itself is not a draw.
        assert_eq!(pool.power(10, 2000, 7), Some(out));
        assert_eq!(pool.power(100, 10, 7), None);
    }

    #[test]
    fn the_ceiling_is_the_world_the_claims_describe() {
        // Map contribution rises by 5 sd at k = 2 and mission time falls: under this
        // reading neither claim holds, but in the ceiling's world both do as often as the
        // sample size allows.
        let (exp, records) = world(30, -30_000.0, 5.0);
        let pool = pool(&exp, &records);
        let power = pool.power(10, 1000, 3).unwrap();
        assert!(power.of(1).unwrap().thesis < 0.01);
        assert!(power.of(2).unwrap().thesis < 0.01);
        let ceiling = pool.ceiling(10, 1000, 3).unwrap();
        let (rise, none) = (ceiling.of(1).unwrap(), ceiling.of(2).unwrap());
        // The rise is put at δ = 10,000 steps, 1 sd: at 10 trials a side, a 90% test sees
        // it about half the time (power of a one-sided test at d = 1 about 0.6-0.7).
        assert!(rise.thesis > 0.4 && rise.thesis < 0.85, "{rise:?}");
        // No change comes out about 90% of the time by the thesis's rule; the strict rule
        // needs the interval inside ±1 route at 10 trials, which 1 sd rarely allows.
        assert!((none.thesis - 0.9).abs() < 0.06, "{none:?}");
        assert!(none.strict < none.thesis, "{none:?}");
        // More trials, a higher ceiling.
        let more = pool.ceiling(30, 1000, 3).unwrap();
        assert!(more.of(1).unwrap().thesis > rise.thesis + 0.1);
        assert!(more.of(2).unwrap().strict > none.strict);
    }

    #[test]
    fn no_thread_count_changes_the_draws() {
        let (exp, records) = world(40, 10_000.0, 0.5);
        let pool = pool(&exp, &records);
        let one = rayon::ThreadPoolBuilder::new()
            .num_threads(1)
            .build()
            .unwrap();
        let a = one.install(|| pool.power(10, 300, 5));
        let b = pool.power(10, 300, 5);
        assert_eq!(a, b);
        assert_ne!(pool.power(10, 300, 6), b, "another seed, other draws");
    }

    #[test]
    fn wilson_intervals() {
        let iv = wilson(0.5, 100);
        assert!((iv.low - 0.4038).abs() < 1e-3 && (iv.high - 0.5962).abs() < 1e-3);
        let iv = wilson(0.0, 50);
        assert_eq!(iv.low, 0.0);
        assert!(iv.high > 0.05 && iv.high < 0.08);
    }

    /// The fast path ([`Criticals::judge`]) decides each interval as the exact one does:
    /// replications with the grid and with every critical value computed exactly agree,
    /// for the ceiling and the power, Welch's and the pooled test.
    #[test]
    fn the_grid_of_critical_values_changes_no_outcome() {
        let (exp, records) = world(30, 8_000.0, 0.3);
        let mut pool = pool(&exp, &records);
        for test in [TTest::Welch, TTest::Pooled] {
            pool.test = test;
            for (n, how) in [
                (10, Draw::Without),
                (10, Draw::Bootstrap),
                (30, Draw::Bootstrap),
            ] {
                let fast = pool.replicate(n, 400, 9, how);
                let exact = pool.replicate_on(n, 400, 9, how, 0.0);
                assert_eq!(fast, exact, "{test} n={n} {how:?}");
            }
        }
    }

    /// [`Criticals::judge`] needs each rule's verdicts convex in the interval: as an
    /// interval widens about its centre, a verdict once left never comes back. Every rule,
    /// strict and the thesis's, on centres and bounds at and beside the interval's ends.
    #[test]
    fn the_rules_are_convex_in_the_interval() {
        let rules = [
            Expect::Rise,
            Expect::Fall,
            Expect::NoChange,
            Expect::NoRise,
            Expect::AtLeast(0.5),
            Expect::AtLeast(-0.5),
        ];
        let widths: Vec<f64> = (0..=60).map(|i| i as f64 * 0.05).collect();
        for expect in rules {
            for c in -40..=40 {
                let centre = c as f64 * 0.05;
                let verdicts: Vec<(Verdict, Verdict)> = widths
                    .iter()
                    .map(|&w| {
                        let iv = Some(Interval {
                            low: centre - w,
                            high: centre + w,
                        });
                        (
                            judge(expect, iv, 1.0),
                            judge_thesis(expect, Some(centre), iv),
                        )
                    })
                    .collect();
                let mut left = Vec::new();
                for pair in verdicts.windows(2) {
                    if pair[0] != pair[1] {
                        left.push(pair[0]);
                        assert!(
                            !left.contains(&pair[1]),
                            "{expect} at {centre}: {verdicts:?}"
                        );
                    }
                }
            }
        }
    }
}
