//! `cooplearn readings`: which reading of the thesis's model reproduces its results, by a search that chooses on Experiments 1 and 2 and is judged on 3 and 4.
//!
//! Three stages, each its own sweep folder inside the search's folder, written as it
//! finishes and resumable like any sweep, then the verdicts:
//! 1. *alone*: each option's other values one at a time on Experiment 2 at k = 0.5, 2
//!    and ∞ (docs/MODEL.md's one-at-a-time table); chooses nothing.
//! 2. *screening*: a 32-run design, M at three levels and the 14 options of
//!    [`SCREENED`] at two (resolution IV among them), on Experiments 1 and 2, each run
//!    scored on the calibration claims; the main effect of each option on each claim.
//! 3. *confirmation*: the literal reading and the best screened readings (by the
//!    calibration claims only) on all four experiments, with fresh trials.
//! 4. *validation and robustness*: the held-out claims of Experiments 3 and 4 reported
//!    for every confirmed reading, and which claims hold under all, none or some.

use std::fmt::Write as _;
use std::io::Write;
use std::path::Path;

use self::choices::{
    one_at_a_time, one_at_a_time_point, screening, union, Reading, CHOICES, SCREENED, SCREENED_M,
};
use self::design::Design;
use self::pictures::{MainEffect, VerdictCell};
use self::scoring::{
    main_effects, ranked, reading_columns, reading_records, robustness, tally_text,
    without_effects, Effect, Held, Robustness, Scored,
};
use crate::analysis::claims::ClaimSet;
use crate::experiments::folder::{self, TRIALS};
use crate::experiments::progress::Stage;
use crate::experiments::run_error::RunError;
use crate::experiments::run_options::RunOptions;
use crate::experiments::tables::Samples;
use crate::experiments::{trials, Experiment, Metric, Overrides, BUILT_IN};
use crate::files;
use crate::reproduce::{self, Print, ReproduceError};
use crate::stats::{self, TTest};

pub mod choices;
pub mod design;
pub mod pictures;
pub mod scoring;

/// The search's name, and its folder's under `results/`.
pub const NAME: &str = "readings";
/// The section the search writes, which a report includes with `--readings DIR`.
pub const SECTION: &str = reproduce::READINGS;

/// What `cooplearn readings` is to do.
#[derive(Clone, Debug)]
pub struct Search {
    /// Trials per point and the base seed.
    pub overrides: Overrides,
    /// The search's folder (each stage a subfolder), threads, resume, shard.
    pub run: RunOptions,
    /// How many screened readings beside the literal one are confirmed.
    pub confirm: usize,
    pub quiet: bool,
}

/// One stage's trials, ready to score.
struct StageData {
    exp: Experiment,
    records: Vec<trials::TrialRecord>,
}

impl StageData {
    fn samples(&self) -> Samples<'_> {
        Samples::new(&self.records, false)
    }

    /// Each of `readings` scored on the claims of `sets` from this stage's trials.
    fn score(&self, readings: &[Reading], claims: &ClaimSet, sets: &[Held]) -> Vec<Scored> {
        let samples = self.samples();
        readings
            .iter()
            .map(|r| scoring::score(r, &self.exp.plan, &samples, claims, sets, TTest::Welch))
            .collect()
    }
}

/// Runs the search, stage by stage, writing each stage's tables as it finishes.
pub fn readings(
    s: &Search,
    out: &mut dyn Write,
    err: &mut dyn Write,
) -> Result<(), ReproduceError> {
    let dir = &s.run.out;
    std::fs::create_dir_all(dir).map_err(|source| io_error(dir, source))?;
    let claims = ClaimSet::thesis();
    let trials = s.overrides.trials.unwrap_or(30) as usize;
    let alone_exp = union(
        "readings-alone",
        &one_at_a_time(),
        &["sweep-k"],
        &s.overrides,
        one_at_a_time_point,
    )?;
    let design = Design::mixed(SCREENED.len()).map_err(spec_error)?;
    let runs = screening(&design);
    let screen_exp = union(
        "readings-screening",
        &runs,
        &["dilemma", "sweep-k"],
        &s.overrides,
        |_| true,
    )?;
    // The confirmation's readings are chosen later; its size, for the time left overall,
    // is taken as that many copies of the literal reading's four experiments.
    let four = BUILT_IN.map(|(n, _)| n);
    let confirm_size = union("size", &[Reading::literal()], &four, &s.overrides, |_| true)?
        .plan
        .points
        .len()
        * trials
        * (s.confirm + 1);
    let screen_size = screen_exp.plan.points.len() * trials;

    let Some(alone) = stage(
        s,
        (1, "alone", screen_size + confirm_size),
        alone_exp,
        out,
        err,
    )?
    else {
        return Ok(());
    };
    write_rows(&dir.join("alone.csv"), &alone_rows(&alone))?;

    let Some(screen) = stage(s, (2, "screening", confirm_size), screen_exp, out, err)? else {
        return Ok(());
    };
    let screened = screen.score(&runs, &claims, &[Held::Calibration]);
    let effects = main_effects(&design, &screened, &claims);
    write_rows(&dir.join("effects.csv"), &effects)?;
    write_readings_csv(dir, &[("screening", &screened)])?;

    // Chosen on the calibration claims of the screening alone (run 1, the literal
    // reading, is confirmed anyway). The confirmation draws fresh trials, from the next
    // base seed, so no screening trial is scored again.
    let literal = Reading::literal();
    let mut chosen = vec![literal.clone()];
    chosen.extend(
        ranked(&screened)
            .into_iter()
            .filter(|&i| runs[i].set != literal.set)
            .take(s.confirm)
            .map(|i| runs[i].clone()),
    );
    let fresh = Overrides {
        seed: Some(confirmation_seed(&s.overrides)),
        ..s.overrides.clone()
    };
    let confirm_exp = union("readings-confirmation", &chosen, &four, &fresh, |_| true)?;
    let Some(confirmation) = stage(s, (3, "confirmation", 0), confirm_exp, out, err)? else {
        return Ok(());
    };
    let confirmed = confirmation.score(&chosen, &claims, &[Held::Calibration, Held::Validation]);
    write_readings_csv(
        dir,
        &[("screening", &screened), ("confirmation", &confirmed)],
    )?;
    let pictures = write_pictures(dir, &screened, &confirmed, &effects)?;
    let robust = robustness(&confirmed, &claims);
    let text = section(&Findings {
        trials: screen.exp.plan.trials,
        design: &design,
        screened: &screened,
        confirmed: &confirmed,
        effects: &effects,
        robust: &robust,
        claims: &claims,
        alone: alone.exp.plan.parts.len(),
        confirm_seed: confirmation_seed(&s.overrides),
    });
    let path = dir.join(SECTION);
    files::write_atomically(&path, text.as_bytes()).map_err(|source| io_error(&path, source))?;
    if !s.quiet {
        writeln!(
            out,
            "wrote {} (readings.csv, effects.csv, alone.csv and {pictures} pictures beside it)",
            path.display()
        )?;
    }
    Ok(())
}

/// Runs one stage into its subfolder (or, for a shard, into `<stage>.shard-I-of-N`) and
/// reads back its trials; `None` when a shard has run its part and the stage's shards
/// must be merged before the search can go on. A stage whose folder already holds all
/// its trials (finished earlier, or merged from shards) is not run again, unless
/// `--force` asks.
fn stage(
    s: &Search,
    (index, name, trials_after): (usize, &'static str, usize),
    exp: Experiment,
    out: &mut dyn Write,
    err: &mut dyn Write,
) -> Result<Option<StageData>, ReproduceError> {
    let whole = s.run.out.join(name);
    if s.run.force || !folder::holds_complete(&whole, &exp.plan, None)? {
        let sub = match s.run.shard {
            None => whole.clone(),
            Some(sh) => s
                .run
                .out
                .join(format!("{name}.shard-{}-of-{}", sh.index, sh.count)),
        };
        let opts = RunOptions {
            out: sub.clone(),
            stage: Some(Stage {
                index,
                count: 3,
                name: name.to_string(),
                trials_after,
            }),
            ..s.run.clone()
        };
        let (opts, _) = reproduce::again(&exp, &opts)?;
        let print = if s.quiet {
            Print::Quiet
        } else {
            Print::Brief(name)
        };
        reproduce::sweep(&exp, &opts, print, out, err)?;
        if let Some(sh) = s.run.shard {
            writeln!(
                out,
                "readings: shard {sh} of stage '{name}' is in {}; when every shard has run, \
                 `cooplearn merge {}/{name}.shard-*-of-{} --out {}` and run `cooplearn readings` \
                 again to go on",
                sub.display(),
                s.run.out.display(),
                sh.count,
                whole.display()
            )?;
            return Ok(None);
        }
    }
    let records = trials::read(&whole.join(TRIALS)).map_err(RunError::from)?;
    Ok(Some(StageData { exp, records }))
}

/// Rows of `alone.csv`: for each one-at-a-time reading and k, mission time and map
/// contribution with their 95% intervals, and the difference from the literal reading
/// at the same k with its Welch interval.
fn alone_rows(alone: &StageData) -> Vec<Vec<String>> {
    let samples = alone.samples();
    let plan = &alone.exp.plan;
    let literal = &plan.parts[0];
    let mut rows = vec![[
        "reading",
        "option",
        "value",
        "k",
        "metric",
        "n",
        "censored",
        "mean",
        "ci_low",
        "ci_high",
        "difference",
        "difference_low",
        "difference_high",
    ]
    .map(String::from)
    .to_vec()];
    let num = |x: Option<f64>| x.map_or(String::new(), |v| format!("{v:.3}"));
    for (reading, part) in one_at_a_time().iter().zip(&plan.parts) {
        let (option, value) = reading.set.first().copied().unwrap_or(("", ""));
        for p in &part.points {
            let same_k = literal.points.iter().find(|q| q.k == p.k);
            for metric in [Metric::MissionTime, Metric::MeanMapContribution] {
                let (xs, _) = samples.values(p, metric);
                let sum = stats::summarise(&xs, 0.95);
                let base = same_k
                    .map(|q| samples.values(q, metric).0)
                    .unwrap_or_default();
                let diff = stats::compare(&base, &xs, 0.95, TTest::Welch);
                rows.push(vec![
                    reading.name.clone(),
                    option.to_string(),
                    value.to_string(),
                    p.k.map_or("none".to_string(), |k| k.to_string()),
                    metric.name().to_string(),
                    sum.n.to_string(),
                    samples.censored(p).to_string(),
                    num(sum.mean),
                    num(sum.interval.map(|i| i.low)),
                    num(sum.interval.map(|i| i.high)),
                    num(diff.difference),
                    num(diff.interval.map(|i| i.low)),
                    num(diff.interval.map(|i| i.high)),
                ]);
            }
        }
    }
    rows
}

/// The heat map (the confirmed readings on every claim, then each screened reading on
/// the calibration claims) and the main-effects chart; how many files were written.
fn write_pictures(
    dir: &Path,
    screened: &[Scored],
    confirmed: &[Scored],
    effects: &[Effect],
) -> Result<usize, ReproduceError> {
    let mut cells = Vec::new();
    for (prefix, set) in [("confirmed ", confirmed), ("", screened)] {
        for s in set {
            for (held, a) in &s.assessments {
                cells.push(VerdictCell {
                    reading: format!("{prefix}{}", s.reading.name),
                    claim: a.claim.to_string(),
                    held: *held,
                    verdict: a.family,
                });
            }
        }
    }
    let effects: Vec<MainEffect> = effects
        .iter()
        .map(|e| MainEffect {
            option: format!("{} {}→{}", e.option, e.low, e.high),
            claim: e.claim.to_string(),
            effect: e.effect,
            low: e.ci_low,
            high: e.ci_high,
        })
        .collect();
    if cells.is_empty() || effects.is_empty() {
        return Ok(0);
    }
    Ok(pictures::write_readings_pictures(dir, &cells, &effects)?.len())
}

fn write_readings_csv(
    dir: &Path,
    stages: &[(&'static str, &[Scored])],
) -> Result<(), ReproduceError> {
    let mut rows = vec![reading_columns()
        .into_iter()
        .map(String::from)
        .collect::<Vec<_>>()];
    for (stage, scored) in stages {
        rows.extend(reading_records(stage, scored));
    }
    write_rows(&dir.join("readings.csv"), &rows)
}

/// Writes `rows` as CSV, whole or not at all: a struct's fields give the header, a
/// `Vec<String>` row is written as it is.
fn write_rows<T: serde::Serialize>(path: &Path, rows: &[T]) -> Result<(), ReproduceError> {
    let mut w = csv::Writer::from_writer(Vec::new());
    for r in rows {
        w.serialize(r).map_err(|e| io_error(path, e.into()))?;
    }
    let bytes = w.into_inner().map_err(|e| io_error(path, e.into_error()))?;
    files::write_atomically(path, &bytes).map_err(|source| io_error(path, source))
}

fn io_error(path: &Path, source: std::io::Error) -> ReproduceError {
    ReproduceError::Io {
        path: path.to_path_buf(),
        source,
    }
}

fn spec_error(message: String) -> ReproduceError {
    ReproduceError::Spec(crate::experiments::SpecError {
        origin: NAME.to_string(),
        position: None,
        key: None,
        message,
    })
}

/// What the section reports.
struct Findings<'a> {
    trials: u32,
    design: &'a Design,
    screened: &'a [Scored],
    confirmed: &'a [Scored],
    effects: &'a [Effect],
    robust: &'a [Robustness],
    claims: &'a ClaimSet,
    alone: usize,
    confirm_seed: u64,
}

/// The report section "Which reading reproduces the thesis?".
fn section(f: &Findings<'_>) -> String {
    let mut w = String::new();
    let calibration = f
        .claims
        .claims
        .iter()
        .filter(|c| Held::of(c) == Held::Calibration)
        .count();
    let validation = f.claims.claims.len() - calibration;
    let _ = writeln!(w, "## Which reading reproduces the thesis?\n");
    let _ = writeln!(
        w,
        "`cooplearn readings`, {} trials per point. The {calibration} claims of Experiments 1 and 2 \
         are the calibration set, the only claims a reading is chosen on; the {validation} claims \
         of Experiments 3 and 4 are held out and only reported. Verdicts are family-wise (Holm).\n",
        f.trials
    );
    let _ = writeln!(
        w,
        "**Readings tried: {}**, the runs of a fractional factorial design: M at three levels on \
         base factors A and B, and {} two-level options on columns {} (resolution IV among \
         them), each run on Experiments 1 and 2; run s01 is the literal reading. Then the \
         literal reading and the {} best by calibration claims on all four experiments, with \
         fresh trials (base seed {}), so no screening trial is scored again. (The \
         one-at-a-time stage ran {} readings of Experiment 2 for docs/MODEL.md and chose \
         nothing.)\n",
        f.screened.len(),
        f.design.factors(),
        f.design.columns().join(", "),
        f.confirmed.len() - 1,
        f.confirm_seed,
        f.alone
    );
    let _ = writeln!(
        w,
        "| reading | options off the literal reading | calibration | held out | censored trials |"
    );
    let _ = writeln!(w, "|---|---|---|---|---:|");
    for s in f.confirmed {
        let _ = writeln!(
            w,
            "| {} | {} | {} | {} | {} |",
            s.reading.name,
            s.reading.describe(),
            tally_text(s.tally(Held::Calibration)),
            tally_text(s.tally(Held::Validation)),
            s.censored
        );
    }
    let best_cal = f
        .confirmed
        .iter()
        .map(|s| s.tally(Held::Calibration).reproduced)
        .max()
        .unwrap_or(0);
    let best_val = f
        .confirmed
        .iter()
        .map(|s| s.tally(Held::Validation).reproduced)
        .max()
        .unwrap_or(0);
    let _ = writeln!(w);
    // The counter prior is a remedy beyond the thesis, not a reading of it: say what the
    // search gives without it.
    let thesis_own = ranked(f.screened)
        .into_iter()
        .map(|i| &f.screened[i])
        .find(|s| s.reading.value("counter_prior") == "0");
    if let Some(s) = thesis_own {
        let _ = writeln!(
            w,
            "`counter_prior` is beyond the thesis, whose counters are \"initially set to 0\" \
             (§3.3.5). The best screened reading that keeps them at 0 is {} ({}): {} of the \
             calibration claims.\n",
            s.reading.name,
            s.reading.describe(),
            tally_text(s.tally(Held::Calibration))
        );
    }
    if best_cal * 2 <= calibration || best_val * 2 <= validation {
        let _ = writeln!(
            w,
            "No confirmed reading reproduces most claims of both sets (best: {best_cal} of \
             {calibration} calibration, {best_val} of {validation} held out). That is a finding: \
             no combination of the documented readings tried here reproduces most of chapter 4.\n"
        );
    }
    let _ = writeln!(
        w,
        "### Robustness across the {} confirmed readings\n",
        f.confirmed.len()
    );
    let all: Vec<String> = f
        .robust
        .iter()
        .filter(|r| r.holds_under.len() == r.of)
        .map(|r| r.claim.to_string())
        .collect();
    let none: Vec<String> = f
        .robust
        .iter()
        .filter(|r| r.holds_under.is_empty())
        .map(|r| r.claim.to_string())
        .collect();
    let _ = writeln!(
        w,
        "- Reproduced under every confirmed reading: {}.",
        list(&all)
    );
    let _ = writeln!(w, "- Reproduced under none: {}.", list(&none));
    let _ = writeln!(w, "- Reproduced under some:");
    for r in f
        .robust
        .iter()
        .filter(|r| !r.holds_under.is_empty() && r.holds_under.len() < r.of)
    {
        let by = if r.decided_by.is_empty() {
            "no single option separates them".to_string()
        } else {
            format!(
                "exactly those with {} (which may differ from the rest in other options too)",
                r.decided_by.join(" or ")
            )
        };
        let _ = writeln!(
            w,
            "  - claim {} ({}): under {}; {by}.",
            r.claim,
            r.held,
            r.holds_under.join(", ")
        );
    }
    let _ = writeln!(w, "\n### The screening\n");
    let _ = writeln!(
        w,
        "| run | options off the literal reading | calibration | censored trials |"
    );
    let _ = writeln!(w, "|---|---|---|---:|");
    for s in f.screened {
        let _ = writeln!(
            w,
            "| {} | {} | {} | {} |",
            s.reading.name,
            s.reading.describe(),
            tally_text(s.tally(Held::Calibration)),
            s.censored
        );
    }
    let _ = writeln!(w, "\n### Main effects in the screening\n");
    let missing = without_effects(f.screened, f.claims);
    if !missing.is_empty() {
        let ids: Vec<String> = missing.iter().map(u32::to_string).collect();
        let _ = writeln!(
            w,
            "For claims {} some runs have no statistic (every trial of one of their points \
             censored): their effects are over the other runs, no longer a balanced design, \
             and only approximate (`effects.csv` gives each effect's runs).\n",
            ids.join(", ")
        );
    }
    let _ = writeln!(
        w,
        "Each option's effect on each calibration claim's statistic (the mean over its checks of \
         the estimate on the claim's side, in units of the claim's δ; positive is towards the \
         claim), high level minus low, with a 95% interval; `effects.csv` has them all. For \
         each claim, the two largest whose interval excludes 0:\n"
    );
    let _ = writeln!(w, "| claim | option | low → high | effect | 95% interval |");
    let _ = writeln!(w, "|---:|---|---|---:|---|");
    for c in f
        .claims
        .claims
        .iter()
        .filter(|c| Held::of(c) == Held::Calibration)
    {
        let mut clear: Vec<&Effect> = f
            .effects
            .iter()
            .filter(|e| e.claim == c.id && (e.ci_low > 0.0 || e.ci_high < 0.0))
            .collect();
        clear.sort_by(|a, b| b.effect.abs().total_cmp(&a.effect.abs()));
        for e in clear.iter().take(2) {
            let _ = writeln!(
                w,
                "| {} | {} | {} → {} | {:+.2} | [{:+.2}, {:+.2}] |",
                e.claim, e.option, e.low, e.high, e.effect, e.ci_low, e.ci_high
            );
        }
    }
    let _ = writeln!(
        w,
        "\nOptions, and the values the screening gave them: `{}` {}; {}.",
        SCREENED_M.0,
        SCREENED_M.1.join(" | "),
        SCREENED
            .iter()
            .map(|(o, l, h)| format!("`{o}` {l} | {h}"))
            .collect::<Vec<_>>()
            .join("; ")
    );
    let _ = writeln!(
        w,
        "Every option of docs/MODEL.md: {}.",
        CHOICES
            .iter()
            .map(|c| format!("`{}`", c.option))
            .collect::<Vec<_>>()
            .join(", ")
    );
    w
}

fn list(ids: &[String]) -> String {
    if ids.is_empty() {
        "none".to_string()
    } else {
        ids.join(", ")
    }
}

/// The base seed of the confirmation's trials: the next after the search's.
fn confirmation_seed(o: &Overrides) -> u64 {
    o.seed
        .unwrap_or(crate::experiments::DEFAULT_SEED)
        .wrapping_add(1)
}
