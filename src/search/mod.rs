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

use std::io::Write;
use std::path::Path;

use self::choices::{one_at_a_time, one_at_a_time_point, screening, union, Reading, SCREENED};
use self::design::Design;
use self::pictures::{MainEffect, VerdictCell};
use self::scoring::{
    main_effects, ranked, reading_columns, reading_records, robustness, Effect, Held, Scored,
};
use self::section::{section, Findings};
use crate::analysis::claims::ClaimSet;
use crate::experiments::folder::{self, TRIALS};
use crate::experiments::progress::Stage;
use crate::experiments::run_error::RunError;
use crate::experiments::run_options::RunOptions;
use crate::experiments::tables::Samples;
use crate::experiments::{trials, Experiment, Metric, Overrides, Seeding, BUILT_IN};
use crate::files;
use crate::reproduce::{self, Print, ReproduceError};
use crate::stats::{self, TTest};

pub mod choices;
pub mod design;
pub mod interactions;
pub mod likelihood;
pub mod pictures;
pub mod race;
pub mod scoring;
mod section;

/// The search's stages, in order, each the name of its folder.
pub const STAGES: [&str; 3] = ["alone", "screening", "confirmation"];

/// The search's first stage, planned as `readings` plans it: what a cluster job's
/// tasks first split.
pub fn first_stage(s: &Search) -> Result<Experiment, ReproduceError> {
    Ok(Plans::new(s)?.alone)
}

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
    /// Seed every stage by common random numbers ([`Seeding::Common`]): trial t of a
    /// point has the same seed under every reading.
    pub common_seeds: bool,
    /// Run the follow-up of two-factor interactions ([`interactions`]) after the
    /// confirmation, as a fourth stage.
    pub interactions: bool,
    pub quiet: bool,
}

/// The follow-up's stage and folder.
pub const FOLLOW_UP: &str = "interactions";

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

/// The search's first two stages, planned before anything runs, and the sizes the
/// progress needs for the time left overall.
struct Plans {
    alone: Experiment,
    design: Design,
    /// The screening's runs, each a reading.
    runs: Vec<Reading>,
    screening: Experiment,
    /// Trials of the screening, and (estimated) of the confirmation.
    screen_size: usize,
    confirm_size: usize,
}

impl Plans {
    fn new(s: &Search) -> Result<Plans, ReproduceError> {
        let trials = s.overrides.trials.unwrap_or(30) as usize;
        let alone = union(
            "readings-alone",
            &one_at_a_time(),
            &["sweep-k"],
            &s.overrides,
            one_at_a_time_point,
        )?;
        let design = Design::mixed(SCREENED.len()).map_err(spec_error)?;
        let runs = screening(&design);
        let screen = union(
            "readings-screening",
            &runs,
            &["dilemma", "sweep-k"],
            &s.overrides,
            |_| true,
        )?;
        // The confirmation's readings are chosen later; its size, for the time left
        // overall, is taken as that many copies of the literal reading's four experiments.
        let literal = union("size", &[Reading::literal()], &four(), &s.overrides, |_| {
            true
        })?;
        Ok(Plans {
            alone,
            design,
            runs,
            screen_size: screen.plan.points.len() * trials,
            confirm_size: literal.plan.points.len() * trials * (s.confirm + 1),
            screening: screen,
        })
    }
}

/// The thesis's four experiments, which the confirmation runs.
fn four() -> [&'static str; 4] {
    BUILT_IN.map(|b| b.name)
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
    let plans = Plans::new(s)?;
    let sizes = (plans.screen_size + plans.confirm_size, plans.confirm_size);
    let Some(alone) = stage(s, (1, STAGES[0], sizes.0), plans.alone, out, err)? else {
        return Ok(());
    };
    write_rows(&dir.join("alone.csv"), &alone_rows(&alone))?;

    let Some(screen) = stage(s, (2, STAGES[1], sizes.1), plans.screening, out, err)? else {
        return Ok(());
    };
    let screened = screen.score(&plans.runs, &claims, &[Held::Calibration]);
    let effects = main_effects(&plans.design, &screened, &claims);
    write_rows(&dir.join("effects.csv"), &effects)?;
    write_readings_csv(dir, &[("screening", &screened)])?;

    let chosen = chosen(&plans.runs, &screened, s.confirm);
    let fresh = Overrides {
        seed: Some(confirmation_seed(&s.overrides)),
        ..s.overrides.clone()
    };
    let confirm_exp = union("readings-confirmation", &chosen, &four(), &fresh, |_| true)?;
    let Some(confirmation) = stage(s, (3, STAGES[2], 0), confirm_exp, out, err)? else {
        return Ok(());
    };
    let confirmed = confirmation.score(&chosen, &claims, &[Held::Calibration, Held::Validation]);
    write_readings_csv(
        dir,
        &[("screening", &screened), ("confirmation", &confirmed)],
    )?;
    let pictures = write_pictures(dir, &screened, &confirmed, &effects)?;
    let follow_up = if s.interactions {
        match follow_up(s, &claims, out, err)? {
            Some(text) => text,
            None => return Ok(()),
        }
    } else {
        String::new()
    };
    let robust = robustness(&confirmed, &claims);
    let mut text = section(&Findings {
        trials: screen.exp.plan.trials,
        design: &plans.design,
        screened: &screened,
        confirmed: &confirmed,
        effects: &effects,
        robust: &robust,
        claims: &claims,
        alone: alone.exp.plan.parts.len(),
        confirm_seed: confirmation_seed(&s.overrides),
        revisited: scoring::revisited(&confirmed),
    });
    text.push_str(&follow_up);
    let path = dir.join(SECTION);
    files::write_atomically(&path, text.as_bytes()).map_err(|source| io_error(&path, source))?;
    if !s.quiet {
        writeln!(
            out,
            "wrote {} (readings.csv, likelihood.csv, effects.csv, alone.csv and {pictures} pictures beside it)",
            path.display()
        )?;
    }
    Ok(())
}

/// The follow-up of two-factor interactions, run as the fourth stage and scored on the
/// calibration claims: writes `interactions.csv` and a picture of each interaction
/// [`interactions::to_draw`] picks, and returns READINGS.md's paragraph; `None` when a
/// shard has run its part.
fn follow_up(
    s: &Search,
    claims: &ClaimSet,
    out: &mut dyn Write,
    err: &mut dyn Write,
) -> Result<Option<String>, ReproduceError> {
    let dir = &s.run.out;
    let design = interactions::design();
    let runs = interactions::readings(&design);
    let exp = union(
        "readings-interactions",
        &runs,
        &["dilemma", "sweep-k"],
        &s.overrides,
        |_| true,
    )?;
    let trials = exp.plan.trials;
    let Some(data) = stage(s, (4, FOLLOW_UP, 0), exp, out, err)? else {
        return Ok(None);
    };
    let scored = data.score(&runs, claims, &[Held::Calibration]);
    let effects = interactions::effects(&design, &scored, claims);
    write_rows(&dir.join("interactions.csv"), &effects)?;
    let mut drawn = Vec::new();
    for (n, (claim, (i, j))) in interactions::to_draw(&effects).into_iter().enumerate() {
        let id = format!("I{}", n + 1);
        let rows = interactions::picture_rows(&id, (&design, &scored), claim, (i, j));
        let info = crate::pictures::FigureInfo {
            id: id.clone(),
            title: format!(
                "{} × {} on claim {claim}: the mean over the follow-up's runs at each pair \
                 of levels (n counts runs)",
                interactions::FOLLOWED[i].0,
                interactions::FOLLOWED[j].0
            ),
            kind: crate::experiments::FigureKind::Means,
            x_label: interactions::x_label(j),
            y_label: format!("claim {claim}'s statistic (towards the claim, in δ)"),
            marks: None,
        };
        let file = |ext: &str| dir.join(format!("fig{id}.{ext}"));
        let draw = |e: String| io_error(&file("svg"), std::io::Error::other(e));
        write_rows(&file("csv"), &rows)?;
        let svg = crate::pictures::figure_svg(&info, &rows).map_err(draw)?;
        let png = crate::pictures::figure_png(&info, &rows).map_err(draw)?;
        for (path, bytes) in [(file("svg"), svg.into_bytes()), (file("png"), png)] {
            files::write_atomically(&path, &bytes).map_err(|source| io_error(&path, source))?;
        }
        drawn.push(format!(
            "`fig{id}` ({} × {}, claim {claim})",
            interactions::FOLLOWED[i].0,
            interactions::FOLLOWED[j].0
        ));
    }
    Ok(Some(interactions::text(&effects, trials, &drawn)))
}

/// The readings to confirm: the literal one, and the `confirm` best screened ones,
/// chosen on the calibration claims of the screening alone (run 1, the literal reading,
/// is confirmed anyway). The confirmation draws fresh trials, from the next base seed,
/// so no screening trial is scored again.
fn chosen(runs: &[Reading], screened: &[Scored], confirm: usize) -> Vec<Reading> {
    let literal = Reading::literal();
    let mut chosen = vec![literal.clone()];
    chosen.extend(
        ranked(screened)
            .into_iter()
            .filter(|&i| runs[i].set != literal.set)
            .take(confirm)
            .map(|i| runs[i].clone()),
    );
    chosen
}

/// Runs one stage into its subfolder (or, for a shard, into `<stage>.shard-I-of-N`) and
/// reads back its trials; `None` when a shard has run its part and the stage's shards
/// must be merged before the search can go on. A stage whose folder already holds all
/// its trials (finished earlier, or merged from shards) is not run again, unless
/// `--force` asks.
fn stage(
    s: &Search,
    (index, name, trials_after): (usize, &'static str, usize),
    mut exp: Experiment,
    out: &mut dyn Write,
    err: &mut dyn Write,
) -> Result<Option<StageData>, ReproduceError> {
    if s.common_seeds {
        exp.plan.seeding = Seeding::Common;
    }
    let print = if s.quiet {
        Print::Quiet
    } else {
        Print::Brief(name)
    };
    let stage = Stage {
        index,
        count: 3 + usize::from(s.interactions),
        name: name.to_string(),
        trials_after,
    };
    run_stage(&s.run, stage, print, exp, out, err)
}

/// [`stage`] for any search: runs `exp` into `run.out/<stage name>`, or reads it back
/// when that folder already holds all its trials.
fn run_stage(
    run: &RunOptions,
    stage: Stage,
    print: Print,
    exp: Experiment,
    out: &mut dyn Write,
    err: &mut dyn Write,
) -> Result<Option<StageData>, ReproduceError> {
    let name = stage.name.clone();
    let whole = run.out.join(&name);
    if run.force || !folder::holds_complete(&whole, &exp.plan, None)? {
        let sub = match run.shard {
            None => whole.clone(),
            Some(sh) => run
                .out
                .join(format!("{name}.shard-{}-of-{}", sh.index, sh.count)),
        };
        let opts = RunOptions {
            out: sub.clone(),
            stage: Some(stage),
            ..run.clone()
        };
        let (opts, _) = reproduce::again(&exp, &opts)?;
        reproduce::sweep(&exp, &opts, print, out, err)?;
        if let Some(sh) = run.shard {
            writeln!(
                out,
                "readings: shard {sh} of stage '{name}' is in {}; when every shard has run, \
                 `cooplearn merge {}/{name}.shard-*-of-{} --out {}` and run `cooplearn readings` \
                 again to go on",
                sub.display(),
                run.out.display(),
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

/// `readings.csv` (each reading's verdict on each claim, with its power and ceiling) and
/// `likelihood.csv` (each reading's odds per set of claims), for the stages so far.
fn write_readings_csv(
    dir: &Path,
    stages: &[(&'static str, &[Scored])],
) -> Result<(), ReproduceError> {
    let header = |h: Vec<&str>| vec![h.into_iter().map(String::from).collect::<Vec<_>>()];
    let mut rows = header(reading_columns());
    let mut odds = header(likelihood::likelihood_columns());
    for (stage, scored) in stages {
        rows.extend(reading_records(stage, scored));
        odds.extend(likelihood::likelihood_records(stage, scored));
    }
    write_rows(&dir.join("readings.csv"), &rows)?;
    write_rows(&dir.join("likelihood.csv"), &odds)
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

/// The base seed of the confirmation's trials: the next after the search's.
fn confirmation_seed(o: &Overrides) -> u64 {
    o.seed
        .unwrap_or(crate::experiments::DEFAULT_SEED)
        .wrapping_add(1)
}
