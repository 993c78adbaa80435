//! `cooplearn race`: an iterated race over every reading, in the manner of irace: readings sampled from distributions that move toward the elites, raced on blocks of common random numbers, dropped by Friedman's test on the calibration claims.
//!
//! The screening ([`super::design`]) sees main effects at two levels of 14 options; the
//! race searches the whole space of [`CHOICES`] (every level of every option, M and the
//! testbed too), as López-Ibáñez et al.'s irace does for algorithm configuration:
//!
//! - **An instance is a block**: one run of the thesis's own design of Experiments 1 and
//!   2 (every point, [`BLOCK_TRIALS`] trials each, the thesis's ten), seeded by common
//!   random numbers ([`Seeding::Common`]): trial t of a point in block b has the same
//!   seed under every reading, so readings are compared on the same random streams.
//! - **A reading's cost on a block** is the number of calibration claims (Experiments 1
//!   and 2) that block does not reproduce by the thesis's rule. A block is one
//!   replication of the thesis's design, so the fraction of blocks reproducing a claim
//!   estimates item 2's p for it, and the cost is the log-likelihood of one replication
//!   up to a constant (each claim missed costs log(B + 1) at the floor 1/(B + 1)).
//! - **Elimination**: from the [`FIRST_TEST`]-th block on, after every block, Friedman's
//!   test over the readings still racing (α = [`ALPHA`]); when it rejects, every reading
//!   whose rank sum exceeds the best's by more than Conover's difference is dropped
//!   (irace's F-race). A race stops when [`SURVIVORS`] or fewer remain or its share of
//!   the budget is spent.
//! - **Iterations**: [`ITERATIONS`] = 2 + log₂(16 options) races. The first samples
//!   readings uniformly (with the literal reading among them); each later one keeps the
//!   elites (the best survivors, at most [`SURVIVORS`]) and samples new readings from
//!   them: a parent by rank (weight N_e − r + 1), each option's level from the parent's
//!   own distribution, which after iteration j moves toward the parent's own level by
//!   j/[`ITERATIONS`] of the way (irace's update for categorical parameters), the child
//!   inheriting it. Iteration j gets
//!   (budget left)/(iterations left) trials and as many new readings as that buys at
//!   [`FIRST_TEST`] + min(5, j) blocks each.
//!
//! Every block a race runs is a sweep folder `race/i<j>-b<b>` of the race's folder,
//! written as it goes and resumed after a kill like any sweep; the race itself is
//! deterministic given its seed, so running it again reads back every finished block and
//! goes on. `race.csv` is rewritten after every block.

use std::collections::{BTreeMap, HashSet};
use std::io::Write;
use std::path::Path;

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::choices::{union, Reading, CHOICES};
use super::scoring::{points_of, Held};
use super::{run_stage, write_rows, StageData};
use crate::analysis::claims::{ClaimSet, Context, Verdict};
use crate::experiments::progress::Stage;
use crate::experiments::run_options::RunOptions;
use crate::experiments::{Overrides, Seeding};
use crate::reproduce::{Print, ReproduceError};
use crate::stats::{self, TTest};

/// Trials per point in a block: the thesis's ten.
pub const BLOCK_TRIALS: u32 = 10;
/// Blocks a reading runs before it can first be dropped. irace waits for 5 instances;
/// a block here is a whole replication of the thesis's design (about 230 missions), so
/// the race tests after 2.
pub const FIRST_TEST: usize = 2;
/// The level of Friedman's test and of Conover's comparison.
pub const ALPHA: f64 = 0.05;
/// irace's number of iterations, 2 + log₂(number of parameters), for the 16 options.
pub const ITERATIONS: usize = 6;
/// A race ends with at most this many readings left, and keeps them as elites
/// (2 + log₂(16), irace's minimum survivors).
pub const SURVIVORS: usize = 6;
/// The experiments a block runs: the calibration set's.
const EXPERIMENTS: [&str; 2] = ["dilemma", "sweep-k"];

/// What `cooplearn race` is to do.
#[derive(Clone, Debug)]
pub struct Race {
    /// The race's total number of trials (every block of every reading, shared points
    /// counted once a block).
    pub budget: usize,
    pub seed: u64,
    pub max_steps: Option<u64>,
    /// The race's folder (its blocks in `race/`), threads, resume, force.
    pub run: RunOptions,
    pub quiet: bool,
}

/// One reading in the race.
#[derive(Clone, Debug)]
struct Candidate {
    reading: Reading,
    /// The level of each choice, by index into its levels.
    levels: Vec<usize>,
    /// Its sampling distribution over each choice's levels (irace's per-elite model).
    model: Vec<Vec<f64>>,
    born: usize,
    parent: Option<usize>,
    /// By block: whether each calibration claim was reproduced there.
    blocks: BTreeMap<usize, Vec<bool>>,
    /// Its censored trials over its blocks (left out of the claims' means).
    censored: usize,
    /// The iteration and block after which it was dropped.
    dropped: Option<(usize, usize)>,
}

impl Candidate {
    fn new(id: usize, levels: Vec<usize>, model: Vec<Vec<f64>>, born: usize) -> Candidate {
        let values: Vec<(&'static str, &'static str)> = CHOICES
            .iter()
            .zip(&levels)
            .map(|(c, &l)| (c.option, c.levels[l]))
            .collect();
        Candidate {
            reading: Reading::new(format!("r{id:03}"), &values),
            levels,
            model,
            born,
            parent: None,
            blocks: BTreeMap::new(),
            censored: 0,
            dropped: None,
        }
    }

    /// irace's update after iteration `j`: each option's distribution moves
    /// j/[`ITERATIONS`] of the way toward the reading's own level.
    fn move_model(&mut self, j: usize) {
        let w = j as f64 / ITERATIONS as f64;
        for (p, &level) in self.model.iter_mut().zip(&self.levels) {
            for (l, q) in p.iter_mut().enumerate() {
                *q = *q * (1.0 - w) + if l == level { w } else { 0.0 };
            }
        }
    }

    fn cost(&self, block: usize) -> f64 {
        self.blocks[&block].iter().filter(|&&r| !r).count() as f64
    }

    /// Claims reproduced per block, on average.
    fn mean_reproduced(&self) -> Option<f64> {
        let n = self.blocks.len();
        (n > 0).then(|| {
            self.blocks
                .values()
                .map(|b| b.iter().filter(|&&r| r).count())
                .sum::<usize>() as f64
                / n as f64
        })
    }

    /// Σ over the calibration claims of log p̂, p̂ the fraction of its blocks that
    /// reproduced the claim, floored at 1/(n + 1) for n blocks (item 2's floor).
    fn log_likelihood(&self) -> Option<f64> {
        let n = self.blocks.len();
        let claims = self.blocks.values().next()?.len();
        let floor = 1.0 / (n as f64 + 1.0);
        Some(
            (0..claims)
                .map(|c| {
                    let hits = self.blocks.values().filter(|b| b[c]).count();
                    (hits as f64 / n as f64).max(floor).ln()
                })
                .sum(),
        )
    }
}

/// Runs the race and writes `race.csv`; returns the winner's reading.
pub fn race(r: &Race, out: &mut dyn Write) -> Result<Option<Reading>, ReproduceError> {
    std::fs::create_dir_all(&r.run.out).map_err(|source| super::io_error(&r.run.out, source))?;
    let claims = ClaimSet::thesis();
    let mut rng = ChaCha8Rng::seed_from_u64(r.seed ^ 0x7261_6365); // "race"
    let mut all: Vec<Candidate> = Vec::new();
    let mut seen: HashSet<Vec<usize>> = HashSet::new();
    let mut elites: Vec<usize> = Vec::new();
    let mut used = 0usize;
    let block_cost = block_size(r)?;
    for j in 1..=ITERATIONS {
        let share = r.budget.saturating_sub(used) / (ITERATIONS - j + 1);
        let per_reading = block_cost * (FIRST_TEST + j.min(5));
        let wanted = share / per_reading.max(1);
        // At least one new reading while the share buys its first test.
        let fresh = wanted
            .saturating_sub(elites.len())
            .max(usize::from(share >= block_cost * FIRST_TEST));
        if fresh == 0 {
            break;
        }
        let mut alive = elites.clone();
        for _ in 0..fresh {
            let Some(c) = sample(&all, &elites, j, &mut seen, &mut rng) else {
                break;
            };
            alive.push(all.len());
            all.push(c);
        }
        let mut spent = 0usize;
        let mut block = 0usize;
        loop {
            let todo: Vec<usize> = alive
                .iter()
                .copied()
                .filter(|&i| !all[i].blocks.contains_key(&block))
                .collect();
            if !todo.is_empty() {
                let data = run_block(r, j, block, &all, &todo, out)?;
                spent += data.records.len();
                for &i in &todo {
                    let (reproduced, censored) = reproduced(&data, &all[i].reading, &claims);
                    all[i].blocks.insert(block, reproduced);
                    all[i].censored += censored;
                }
            }
            block += 1;
            if block >= FIRST_TEST {
                drop_worse(&mut all, &mut alive, block, j);
            }
            write_race_csv(&r.run.out, &all, &elites)?;
            if (block >= FIRST_TEST && alive.len() <= SURVIVORS) || spent >= share {
                break;
            }
        }
        used += spent;
        alive.sort_by(|&a, &b| rank_key(&all[a], block).total_cmp(&rank_key(&all[b], block)));
        alive.truncate(SURVIVORS);
        elites = alive;
        for &e in &elites {
            all[e].move_model(j);
        }
    }
    write_race_csv(&r.run.out, &all, &elites)?;
    let winner = elites.first().map(|&i| all[i].reading.clone());
    if !r.quiet {
        writeln!(
            out,
            "race: {} readings raced in {used} trials; best on the calibration claims: {} ({})",
            all.len(),
            winner.as_ref().map_or("none", |w| w.name.as_str()),
            winner.as_ref().map_or(String::new(), |w| w.describe())
        )?;
    }
    Ok(winner)
}

/// Trials of one reading's block: the two experiments' points at [`BLOCK_TRIALS`] each.
fn block_size(r: &Race) -> Result<usize, ReproduceError> {
    let exp = union(
        "size",
        &[Reading::literal()],
        &EXPERIMENTS,
        &overrides(r, 0),
        |_| true,
    )?;
    Ok(exp.plan.points.len() * BLOCK_TRIALS as usize)
}

/// Block `b`'s trials: [`BLOCK_TRIALS`] a point, from a base seed of the block's own.
fn overrides(r: &Race, block: usize) -> Overrides {
    Overrides {
        trials: Some(BLOCK_TRIALS),
        seed: Some(r.seed.wrapping_add(1_000 + block as u64)),
        max_steps: r.max_steps,
        ..Overrides::default()
    }
}

/// Runs block `block` for the readings `todo` of iteration `j`.
fn run_block(
    r: &Race,
    j: usize,
    block: usize,
    all: &[Candidate],
    todo: &[usize],
    out: &mut dyn Write,
) -> Result<StageData, ReproduceError> {
    let readings: Vec<Reading> = todo.iter().map(|&i| all[i].reading.clone()).collect();
    let name = format!("race/i{j}-b{block}");
    let mut exp = union(&name, &readings, &EXPERIMENTS, &overrides(r, block), |_| {
        true
    })?;
    exp.plan.seeding = Seeding::Common;
    let stage = Stage {
        index: j,
        count: ITERATIONS,
        name: name.clone(),
        trials_after: 0,
    };
    let run = RunOptions {
        shard: None,
        ..r.run.clone()
    };
    // A block's censored trials are counted in race.csv, not warned of block by block.
    let data = run_stage(&run, stage, Print::Quiet, exp, out, &mut std::io::sink())?
        .expect("a race runs no shards");
    if !r.quiet {
        writeln!(
            out,
            "race: iteration {j}, block {block}: {} readings, {} trials ({})",
            todo.len(),
            data.records.len(),
            r.run.out.join(&name).display()
        )?;
    }
    Ok(data)
}

/// Whether each calibration claim was reproduced by `reading`'s trials of a block, by
/// the thesis's rule (a claim with no data is not), and how many of them were censored.
fn reproduced(data: &StageData, reading: &Reading, claims: &ClaimSet) -> (Vec<bool>, usize) {
    let samples = data.samples();
    let points = points_of(reading, &data.exp.plan);
    let censored = points.iter().map(|p| samples.censored(p)).sum();
    let calibration = claims
        .claims
        .iter()
        .filter(|c| Held::of(c) == Held::Calibration);
    let reproduced = match claims.base_point(&points) {
        Some(base) => {
            let cx = Context::new(&samples, base.clone(), TTest::Welch).reading(reading.values());
            calibration
                .map(|c| cx.assess(c).thesis == Verdict::Reproduced)
                .collect()
        }
        None => calibration.map(|_| false).collect(),
    };
    (reproduced, censored)
}

/// Friedman's test over the blocks `0..blocks` of the readings `alive`; drops (marks
/// and removes) those Conover's comparison finds worse than the best.
fn drop_worse(all: &mut [Candidate], alive: &mut Vec<usize>, blocks: usize, j: usize) {
    let costs: Vec<Vec<f64>> = alive
        .iter()
        .map(|&i| (0..blocks).map(|b| all[i].cost(b)).collect())
        .collect();
    let Some(f) = stats::friedman(&costs, ALPHA) else {
        return;
    };
    if f.p >= ALPHA {
        return;
    }
    let best = f.rank_sums.iter().copied().fold(f64::INFINITY, f64::min);
    let mut kept = Vec::new();
    for (&i, &rank) in alive.iter().zip(&f.rank_sums) {
        if rank - best > f.critical {
            all[i].dropped = Some((j, blocks - 1));
        } else {
            kept.push(i);
        }
    }
    *alive = kept;
}

/// How the survivors are ranked at the end of a race: mean cost over their first
/// `blocks` blocks (every survivor has them), then the order they were made in.
fn rank_key(c: &Candidate, blocks: usize) -> f64 {
    (0..blocks).map(|b| c.cost(b)).sum::<f64>() / blocks as f64
}

/// A new reading for iteration `j`: uniform in the first (the literal reading first of
/// all), else from an elite chosen by rank; `None` when 100 draws gave only readings
/// already raced.
fn sample(
    all: &[Candidate],
    elites: &[usize],
    j: usize,
    seen: &mut HashSet<Vec<usize>>,
    rng: &mut ChaCha8Rng,
) -> Option<Candidate> {
    let uniform: Vec<Vec<f64>> = CHOICES
        .iter()
        .map(|c| vec![1.0 / c.levels.len() as f64; c.levels.len()])
        .collect();
    if all.is_empty() {
        let levels = vec![0; CHOICES.len()];
        seen.insert(levels.clone());
        return Some(Candidate::new(0, levels, uniform, j));
    }
    for _ in 0..100 {
        let (model, parent) = if elites.is_empty() {
            (uniform.clone(), None)
        } else {
            let n = elites.len();
            let total = (n * (n + 1) / 2) as u32;
            let mut pick = rng.random_range(0..total);
            let mut r = 0;
            while pick >= (n - r) as u32 {
                pick -= (n - r) as u32;
                r += 1;
            }
            (all[elites[r]].model.clone(), Some(elites[r]))
        };
        let levels: Vec<usize> = model.iter().map(|p| draw(p, rng)).collect();
        if seen.insert(levels.clone()) {
            let mut c = Candidate::new(all.len(), levels, model, j);
            c.parent = parent;
            return Some(c);
        }
    }
    None
}

/// A level drawn with the probabilities `p`.
fn draw(p: &[f64], rng: &mut ChaCha8Rng) -> usize {
    let u: f64 = rng.random::<f64>() * p.iter().sum::<f64>();
    let mut acc = 0.0;
    for (l, q) in p.iter().enumerate() {
        acc += q;
        if u < acc {
            return l;
        }
    }
    p.len() - 1
}

/// `race.csv`: every reading raced, its options, when it was made and from which, the
/// blocks and trials it was given, its censored trials, its claims reproduced per block, its calibration
/// log-likelihood, and when it was dropped (empty for a survivor; `elite` marks the
/// current elites, the first the best).
fn write_race_csv(dir: &Path, all: &[Candidate], elites: &[usize]) -> Result<(), ReproduceError> {
    let mut header: Vec<String> = ["reading", "iteration", "parent"]
        .map(String::from)
        .to_vec();
    header.extend(CHOICES.iter().map(|c| c.option.to_string()));
    header.extend(
        [
            "blocks",
            "trials_per_point",
            "censored",
            "mean_reproduced",
            "log_likelihood",
            "dropped_iteration",
            "dropped_after_block",
            "elite",
        ]
        .map(String::from),
    );
    let mut rows = vec![header];
    let num = |x: Option<f64>| x.map_or(String::new(), |v| format!("{v:.4}"));
    for (i, c) in all.iter().enumerate() {
        let mut row = vec![
            c.reading.name.clone(),
            c.born.to_string(),
            c.parent
                .map_or(String::new(), |p| all[p].reading.name.clone()),
        ];
        row.extend(
            CHOICES
                .iter()
                .zip(&c.levels)
                .map(|(ch, &l)| ch.levels[l].to_string()),
        );
        row.extend([
            c.blocks.len().to_string(),
            (c.blocks.len() * BLOCK_TRIALS as usize).to_string(),
            c.censored.to_string(),
            num(c.mean_reproduced()),
            num(c.log_likelihood()),
            c.dropped.map_or(String::new(), |d| d.0.to_string()),
            c.dropped.map_or(String::new(), |d| d.1.to_string()),
            elites
                .iter()
                .position(|&e| e == i)
                .map_or(String::new(), |r| (r + 1).to_string()),
        ]);
        rows.push(row);
    }
    write_rows(&dir.join("race.csv"), &rows)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn candidate(blocks: &[&[bool]]) -> Candidate {
        let mut c = Candidate::new(1, vec![0; CHOICES.len()], Vec::new(), 1);
        for (b, r) in blocks.iter().enumerate() {
            c.blocks.insert(b, r.to_vec());
        }
        c
    }

    /// A block's cost counts the claims it missed; the likelihood is Σ log p̂ with p̂
    /// floored at 1/(n + 1).
    #[test]
    fn costs_and_likelihood_count_the_blocks() {
        let c = candidate(&[&[true, false, true], &[true, false, false]]);
        assert_eq!(c.cost(0), 1.0);
        assert_eq!(c.cost(1), 2.0);
        assert_eq!(c.mean_reproduced(), Some(1.5));
        let expected = 1f64.ln() + (1.0f64 / 3.0).ln() + 0.5f64.ln();
        assert!((c.log_likelihood().unwrap() - expected).abs() < 1e-12);
    }

    /// A reading that misses every claim on every block is dropped beside readings that
    /// reproduce them; readings that tie are kept.
    #[test]
    fn the_race_drops_what_friedman_and_conover_find_worse() {
        let good: &[bool] = &[true; 13];
        let bad: &[bool] = &[false; 13];
        let mut all: Vec<Candidate> = (0..4).map(|_| candidate(&[good; 6])).collect();
        all.push(candidate(&[bad; 6]));
        let mut alive: Vec<usize> = (0..5).collect();
        drop_worse(&mut all, &mut alive, 6, 2);
        assert_eq!(alive, vec![0, 1, 2, 3]);
        assert_eq!(all[4].dropped, Some((2, 5)));
        let mut same: Vec<Candidate> = (0..4).map(|_| candidate(&[good; 6])).collect();
        let mut alive: Vec<usize> = (0..4).collect();
        drop_worse(&mut same, &mut alive, 6, 2);
        assert_eq!(alive.len(), 4);
    }

    /// The first reading is the literal one, every reading is new, and a child's levels
    /// come from its parent's model: a model certain of one level gives only it.
    #[test]
    fn sampling_starts_literal_and_follows_the_elites() {
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        let mut seen = HashSet::new();
        let mut all = vec![sample(&[], &[], 1, &mut seen, &mut rng).unwrap()];
        assert!(all[0].reading.set.is_empty());
        for _ in 0..50 {
            let c = sample(&all, &[], 1, &mut seen, &mut rng).unwrap();
            all.push(c);
        }
        assert_eq!(seen.len(), 51);
        let mut certain = all[3].clone();
        certain.model = certain
            .levels
            .iter()
            .zip(CHOICES.iter())
            .map(|(&l, c)| (0..c.levels.len()).map(|x| f64::from(x == l)).collect())
            .collect();
        all.push(certain.clone());
        let e = all.len() - 1;
        // Every draw from a certain model repeats the parent, already seen: none new.
        assert!(sample(&all, &[e], 2, &mut seen, &mut rng).is_none());
    }
}
