//! How likely the thesis's pattern is under each reading: each claim's power at the thesis's own design, the pattern's log-likelihood, and the ceiling beside each tally.
//!
//! For a reading and a set of claims (calibration or held out), from the stage's trials
//! as the pool ([`crate::analysis::claims::power`]):
//! - *power*: the probability that each claim's stated result appears when the thesis's
//!   design is run again (10 trials per point drawn without replacement from the pool,
//!   the figure's confidence, the thesis's rule), and the log-likelihood of the thesis's
//!   whole pattern, Σ log p with p floored at 1/(B + 1); the search ranks readings on the
//!   calibration set's;
//! - *ceiling*: the same claims in a world whose means are exactly what they state, with
//!   the reading's own spread, at 10 trials and at the stage's trials per point.

use super::scoring::{Held, Scored};
use crate::analysis::claims::power::{Outcomes, Pool, DRAWS, THESIS_TRIALS};
use crate::analysis::claims::{ClaimSet, Context};

/// One set's probabilities under one reading.
#[derive(Clone, Debug, PartialEq)]
pub struct SetOdds {
    pub held: Held,
    /// At the thesis's design; `None` when the pool has no more than 10 trials a point.
    pub power: Option<Outcomes>,
    /// A world as the claims say, at 10 trials and at the stage's.
    pub ceiling_thesis: Option<Outcomes>,
    pub ceiling_here: Option<Outcomes>,
}

/// The odds of each of `sets` under the context's reading, from its trials.
pub fn odds(
    cx: &Context<'_>,
    claims: &ClaimSet,
    sets: &[Held],
    trials: usize,
    seed: u64,
) -> Vec<SetOdds> {
    sets.iter()
        .map(|&held| {
            let pool = Pool::new(cx, claims.claims.iter().filter(|c| Held::of(c) == held));
            SetOdds {
                held,
                power: pool.power(THESIS_TRIALS, DRAWS, seed),
                ceiling_thesis: pool.ceiling(THESIS_TRIALS, DRAWS, seed),
                ceiling_here: pool.ceiling(trials, DRAWS, seed),
            }
        })
        .collect()
}

impl Scored {
    /// The odds of one set, if it was scored.
    pub fn odds_of(&self, held: Held) -> Option<&SetOdds> {
        self.odds.iter().find(|o| o.held == held)
    }

    /// The log-likelihood of the thesis's pattern in one set, at the thesis's design.
    pub fn log_likelihood(&self, held: Held) -> Option<f64> {
        Some(self.odds_of(held)?.power.as_ref()?.log_likelihood())
    }
}

/// The header of `likelihood.csv`.
pub fn likelihood_columns() -> Vec<&'static str> {
    vec![
        "stage",
        "reading",
        "set",
        "claims",
        "reproduced",
        "thesis_rule_reproduced",
        "expected_at_thesis",
        "log_likelihood",
        "count_distribution",
        "ceiling_at_thesis",
        "ceiling_trials",
        "ceiling_here",
        "ceiling_here_strict",
    ]
}

/// The rows of `likelihood.csv`: one per reading and set.
pub fn likelihood_records(stage: &str, scored: &[Scored]) -> Vec<Vec<String>> {
    let num = |x: Option<f64>| x.map_or(String::new(), |v| format!("{v:.4}"));
    let mut rows = Vec::new();
    for s in scored {
        for o in &s.odds {
            let t = s.tally(o.held);
            let thesis = s
                .assessments
                .iter()
                .filter(|(h, a)| {
                    *h == o.held && a.thesis == crate::analysis::claims::Verdict::Reproduced
                })
                .count();
            let power = o.power.as_ref();
            rows.push(vec![
                stage.to_string(),
                s.reading.name.clone(),
                o.held.to_string(),
                t.total().to_string(),
                t.reproduced.to_string(),
                thesis.to_string(),
                num(power.map(|p| p.expected().0)),
                num(power.map(Outcomes::log_likelihood)),
                power.map_or(String::new(), |p| distribution(&p.thesis_counts)),
                num(o.ceiling_thesis.as_ref().map(|c| c.expected().0)),
                o.ceiling_here
                    .as_ref()
                    .map_or(String::new(), |c| c.n.to_string()),
                num(o.ceiling_here.as_ref().map(|c| c.expected().0)),
                num(o.ceiling_here.as_ref().map(|c| c.expected().1)),
            ]);
        }
    }
    rows
}

/// "0:3 1:40 2:...": how many replications reproduced each count of claims (counts that
/// no replication gave left out).
fn distribution(counts: &[usize]) -> String {
    counts
        .iter()
        .enumerate()
        .filter(|(_, &n)| n > 0)
        .map(|(c, n)| format!("{c}:{n}"))
        .collect::<Vec<_>>()
        .join(" ")
}
