//! REPORT.md: each claim of the thesis's chapter 4 against what was measured, with the figures, the measures of its explanations, and the runs that go beyond it.
//!
//! Every sentence that states a result is built from the trials it reports on; what is
//! fixed prose only defines terms or names the files.

use std::fmt::{self, Write as _};

use crate::analysis::claims::{
    assess_all, base_point, kf, Assessment, Check, Context, Verdict, CLAIMS, K_CONFIDENCE,
};
use crate::experiments::folder::Manifest;
use crate::experiments::tables::Samples;
use crate::experiments::trials::TrialRecord;
use crate::experiments::{Figure, Point};
use crate::model::policy::K;
use crate::model::testbed::KIRKE1998_NAME;

mod beyond;
mod explained;
mod numbers;

use beyond::{large_teams, policies, sensitivity};
use explained::{explained, explanations, reason};
use numbers::{fmt_check, fmt_p, pct, thousands};

/// A finished run the report draws on: its manifest, trials and folder (relative to
/// the report, for links to figures).
pub struct RunData<'a> {
    pub manifest: &'a Manifest,
    pub records: &'a [TrialRecord],
    pub folder: &'a str,
}

impl<'a> RunData<'a> {
    /// The run's trials by point, censored ones let in as its manifest says.
    fn samples(&self) -> Samples<'a> {
        Samples::new(self.records, self.manifest.include_censored)
    }

    /// The run's plain-sharing (k = ∞) point, the baseline of its comparisons.
    fn plain_sharing(&self) -> Option<&'a Point> {
        let points = &self.manifest.plan.points;
        points
            .iter()
            .find(|p| p.sharing && p.k == Some(K::Infinite))
    }
}

/// Everything `REPORT.md` is written from: the thesis's design, and the runs beyond it
/// that belong to the same run of `reproduce`.
pub struct ReportInput<'a> {
    pub thesis: RunData<'a>,
    pub recheck: Option<RunData<'a>>,
    pub policies: Option<RunData<'a>>,
    pub sensitivity: Option<RunData<'a>>,
    pub large_teams: Option<RunData<'a>>,
    /// Figure pictures that exist, as paths relative to the report.
    pub pictures: Vec<String>,
    /// Subfolders left out because they belong to another run, and why.
    pub left_out: Vec<String>,
}

impl ReportInput<'_> {
    /// The runs beyond the thesis's design in this report.
    fn extensions(&self) -> impl Iterator<Item = &RunData<'_>> {
        [
            &self.recheck,
            &self.policies,
            &self.sensitivity,
            &self.large_teams,
        ]
        .into_iter()
        .flatten()
    }
}

/// Why a run beside the thesis's (`sub`) belongs to another run of `reproduce` than
/// `thesis`, and is left out of its report; `None` if it belongs. It belongs when the same
/// build wrote it with the same base seed, and, for the recheck (`extends`), when it holds
/// the same points with more trials.
pub fn foreign(thesis: &Manifest, sub: &Manifest, extends: bool) -> Option<String> {
    if sub.version != thesis.version || sub.git_commit != thesis.git_commit {
        Some(format!(
            "was written by another build ({} {})",
            sub.version,
            sub.git_commit.as_deref().unwrap_or("unknown commit")
        ))
    } else if sub.plan.seed != thesis.plan.seed {
        Some(format!(
            "has base seed {}, this run {}",
            sub.plan.seed, thesis.plan.seed
        ))
    } else if extends
        && (sub.fingerprint != thesis.fingerprint || sub.plan.trials <= thesis.plan.trials)
    {
        Some("does not extend this run's trials".to_string())
    } else {
        None
    }
}

/// The PNG a figure is drawn to, beside its table.
pub fn picture(f: &Figure) -> String {
    f.file_name().replace(".csv", ".png")
}

/// One line for a claim's verdict: how many checks held, and the one that decided it.
fn measured(a: &Assessment) -> String {
    let held = a
        .checks
        .iter()
        .filter(|c| c.verdict == Verdict::Reproduced)
        .count();
    let decisive = a
        .checks
        .iter()
        .find(|c| c.verdict == Verdict::NotReproduced)
        .or_else(|| a.checks.iter().find(|c| c.verdict != Verdict::Reproduced))
        .or_else(|| a.checks.first());
    match decisive {
        None => "–".to_string(),
        Some(c) if a.checks.len() == 1 => format!("{}: {}", c.label, fmt_check(c)),
        Some(c) => format!(
            "{held} of {} checks hold; {}: {}",
            a.checks.len(),
            c.label,
            fmt_check(c)
        ),
    }
}

fn thesis_context<'a>(run: &'a RunData<'a>, samples: &'a Samples<'a>) -> Option<Context<'a>> {
    let plan = &run.manifest.plan;
    Some(Context::new(samples, base_point(plan)?, plan.test))
}

/// `REPORT.md` for `input`.
pub fn markdown(input: &ReportInput<'_>) -> String {
    let mut w = String::new();
    sections(&mut w, input).expect("a String takes any text");
    w
}

/// Every section of the report, in order.
fn sections(w: &mut String, input: &ReportInput<'_>) -> fmt::Result {
    let run = &input.thesis;
    let samples = run.samples();
    header(w, input)?;
    let Some(cx) = thesis_context(run, &samples) else {
        writeln!(
            w,
            "This run does not hold the thesis's base configuration (15 robots, 56 goals, \
             k = ∞), so the claims cannot be tested."
        )?;
        return Ok(());
    };
    let assessments = assess_all(&cx);
    let recheck_samples = input.recheck.as_ref().map(|r| r.samples());
    let recheck: Option<(u32, Vec<Assessment>)> = match (&input.recheck, &recheck_samples) {
        (Some(r), Some(s)) => {
            thesis_context(r, s).map(|c| (r.manifest.plan.trials, assess_all(&c)))
        }
        _ => None,
    };
    verdicts(w, input, &cx, &assessments, recheck.as_ref())?;
    rules(w)?;
    figures(w, input)?;
    claim_by_claim(w, &cx, &assessments, recheck.as_ref())?;
    explained(w, &cx)?;
    if let Some(pr) = &input.policies {
        policies(w, pr)?;
    }
    if let Some(sr) = &input.sensitivity {
        sensitivity(w, sr)?;
    }
    if let Some(lr) = &input.large_teams {
        large_teams(w, lr)?;
    }
    choices(w)?;
    reproduce(w, input)
}

fn header(w: &mut String, input: &ReportInput<'_>) -> fmt::Result {
    let m = input.thesis.manifest;
    writeln!(w, "# Does cooplearn reproduce Kirke (1998)?\n")?;
    writeln!(
        w,
        "This report holds each claim of chapter 4 of A. J. Kirke, *Learning and Co-operation \
         in Mobile Multi-Robot Systems* (University of Plymouth, 1998), against what \
         `cooplearn` measured. `cooplearn reproduce` wrote it, and every number in it comes \
         from the `trials.csv` files of this folder{}.\n",
        if input.extensions().next().is_some() {
            " and its subfolders"
        } else {
            ""
        }
    )?;
    let testbeds: Vec<String> = m
        .testbeds
        .iter()
        .map(|t| {
            format!(
                "{} ({} × {} cells, {} cues, {} start cells; hash {})",
                t.name, t.width, t.height, t.cues, t.start_cells, t.hash
            )
        })
        .collect();
    let as_thesis = if m.plan.trials == 10 {
        ", as in the thesis"
    } else {
        ""
    };
    let total: f64 = m.wall_seconds
        + input
            .extensions()
            .map(|r| r.manifest.wall_seconds)
            .sum::<f64>();
    writeln!(
        w,
        "**Run:** {} trials ({} configurations × {} trials per point{as_thesis}), base seed \
         {}, {} threads, {:.1} s; with the runs beyond the thesis below, {} trials in {:.1} s. \
         cooplearn {}{}. Testbed {}.{}\n",
        m.trials_done,
        m.plan.points.len(),
        m.plan.trials,
        m.plan.seed,
        m.threads,
        m.wall_seconds,
        thousands(
            (m.trials_done
                + input
                    .extensions()
                    .map(|r| r.manifest.trials_done)
                    .sum::<usize>()) as f64
        ),
        total,
        m.version,
        m.git_commit
            .as_deref()
            .map_or(String::new(), |c| format!(" (commit {c})")),
        testbeds.join(", "),
        if m.censored > 0 {
            format!(
                " **{} trials were censored** (hit the step limit) and are excluded from every \
                 mean.",
                m.censored
            )
        } else {
            " No trial was censored.".to_string()
        }
    )?;
    if !input.left_out.is_empty() {
        writeln!(
            w,
            "**Left out of this report**, as they belong to another run: {}.\n",
            input.left_out.join("; ")
        )?;
    }
    Ok(())
}

/// How many claims came out each way: "9 reproduced, 3 not reproduced, 2 inconclusive".
fn tally(a: &[Assessment]) -> String {
    let n = |v| a.iter().filter(|x| x.verdict == v).count();
    let no_data = n(Verdict::NoData);
    format!(
        "{} reproduced, {} not reproduced, {} inconclusive{}",
        n(Verdict::Reproduced),
        n(Verdict::NotReproduced),
        n(Verdict::Inconclusive),
        if no_data > 0 {
            format!(", {no_data} without the trials they need")
        } else {
            String::new()
        }
    )
}

fn verdicts(
    w: &mut String,
    input: &ReportInput<'_>,
    cx: &Context<'_>,
    assessments: &[Assessment],
    recheck: Option<&(u32, Vec<Assessment>)>,
) -> fmt::Result {
    let ids = |v: Verdict| -> String {
        let list: Vec<String> = assessments
            .iter()
            .filter(|x| x.verdict == v)
            .map(|x| x.claim.to_string())
            .collect();
        if list.is_empty() {
            "none".to_string()
        } else {
            list.join(", ")
        }
    };
    let trials = input.thesis.manifest.plan.trials;
    writeln!(w, "## Verdicts\n")?;
    writeln!(
        w,
        "Of the {} claims, with {trials} trials per point: **{}**.{}\n",
        assessments.len(),
        tally(assessments),
        recheck.map_or(String::new(), |(n, a)| format!(
            " With {n} trials per point: {}.",
            tally(a)
        ))
    )?;
    let changed = recheck.map(|(n, a)| {
        let moved: Vec<String> = assessments
            .iter()
            .zip(a)
            .filter(|(x, y)| x.verdict != y.verdict)
            .map(|(x, y)| format!("claim {} becomes {}", x.claim, y.verdict))
            .collect();
        if moved.is_empty() {
            format!(" With {n} trials per point no verdict changes.")
        } else {
            format!(" With {n} trials per point {}.", moved.join(", "))
        }
    });
    writeln!(
        w,
        "In short: reproduced, claims {}; not reproduced, claims {}; inconclusive, claims \
         {}.{}\n",
        ids(Verdict::Reproduced),
        ids(Verdict::NotReproduced),
        ids(Verdict::Inconclusive),
        changed.unwrap_or_default()
    )?;
    let at2 = explanations(cx.samples(), &cx.point(15, 56, Some(kf(2.0))));
    if at2.at_zero.is_some() {
        writeln!(
            w,
            "At k = 2, {} of the refusals that withheld a route were of peers whose counter was \
             still 0.{}\n",
            pct(at2.at_zero),
            if input.policies.is_some() {
                " The readings and policies in \"Co-operation policies\" below differ in that share."
            } else {
                ""
            }
        )?;
    }
    verdict_table(w, input, assessments, recheck)
}

/// The table of every claim's verdict, with the check that decided it.
fn verdict_table(
    w: &mut String,
    input: &ReportInput<'_>,
    assessments: &[Assessment],
    recheck: Option<&(u32, Vec<Assessment>)>,
) -> fmt::Result {
    write!(
        w,
        "| # | Claim | Figure | Measured (treatment − baseline, interval) | Verdict |"
    )?;
    if let Some((n, _)) = recheck {
        write!(w, " {n} trials |")?;
    }
    write!(w, "\n|---|---|---|---|---|")?;
    if recheck.is_some() {
        write!(w, "---|")?;
    }
    writeln!(w)?;
    for (i, a) in assessments.iter().enumerate() {
        let c = &CLAIMS[i];
        write!(
            w,
            "| {} | {} | {} | {} | **{}** |",
            c.id,
            c.text,
            c.figures.join(", "),
            measured(a),
            a.verdict
        )?;
        if let Some((_, r)) = recheck {
            write!(w, " {} |", r[i].verdict)?;
        }
        writeln!(w)?;
    }
    writeln!(
        w,
        "\nClaims 1 and 2 compare sharing with no sharing at 99%; the others compare with \
         k = ∞ at {:.0}%, with {} two-sample t intervals.\n",
        100.0 * K_CONFIDENCE,
        match input.thesis.manifest.plan.test {
            crate::stats::TTest::Welch => "Welch's",
            crate::stats::TTest::Pooled => "Student's pooled-variance",
        }
    )?;
    Ok(())
}

fn rules(w: &mut String) -> fmt::Result {
    writeln!(w, "## How the verdicts are reached\n")?;
    writeln!(
        w,
        "Each claim is tested on the raw trials at the thesis's confidence level.\n\n\
         - A claimed **rise** (or fall) is *reproduced* when the interval excludes 0 on the \
         claimed side. It is *not reproduced* when the interval excludes 0 on the other side, \
         or holds 0 and lies within ±δ (any effect is smaller than the smallest that matters). \
         Otherwise it is *inconclusive*.\n\
         - A claimed **absence of change** is *reproduced* when the interval holds 0 and lies \
         within ±δ. It is *not reproduced* when the change is significant, and *inconclusive* \
         when the interval is too wide to tell.\n\
         - A claimed **absence of rise** is reproduced when the interval's top is below δ and \
         not reproduced when the rise is significant.\n\
         - A claimed **rise of at least v** is reproduced when the interval's bottom is at least \
         v, and not reproduced when its top is below v.\n\
         - A claim made at several points (every goal count, every team) holds when it holds at \
         all of them. It fails when it fails at any of them.\n\
         - \"The rise grows\" compares two increases: (T₁ − B₁) − (T₂ − B₂), with a Welch \
         interval over the four samples.\n\n\
         δ, the smallest effect of interest, is a third of the smallest effect the thesis \
         itself reports: 1 route per robot for map contribution (it reports rises \"by at \
         least 3\"), 10,000 steps for mission time (rises \"of at least 35,000\"), and 2 \
         percentage points for Figure 1.2's percentage.\n"
    )?;
    Ok(())
}

fn figures(w: &mut String, input: &ReportInput<'_>) -> fmt::Result {
    if input.pictures.is_empty() {
        return Ok(());
    }
    let m = input.thesis.manifest;
    writeln!(w, "## Figures\n")?;
    if input.pictures.iter().any(|p| p == "testbed.png") {
        for t in &m.testbeds {
            let redrawn = if t.name == KIRKE1998_NAME {
                " It is the thesis's testbed (§4.1, Figure 1.0), redrawn: the thesis's picture is lost."
            } else {
                ""
            };
            writeln!(
                w,
                "The testbed {}: {} × {} cells, {} cues, {} start cells.{redrawn}\n",
                t.name, t.width, t.height, t.cues, t.start_cells
            )?;
        }
        writeln!(w, "![The testbed](testbed.png)\n")?;
    }
    for part in m.plan.table_plans() {
        for f in &part.figures {
            let png = picture(f);
            if input.pictures.contains(&png) {
                writeln!(w, "![Figure {}: {}]({png})\n", f.id, f.caption)?;
            }
        }
    }
    Ok(())
}

fn check_table(w: &mut String, checks: &[Check]) -> fmt::Result {
    writeln!(
        w,
        "| where | measure | expected | estimate [interval] | p | n | verdict |\n\
         |---|---|---|---|---|---|---|"
    )?;
    for ch in checks {
        writeln!(
            w,
            "| {} | {} | {} | {} | {} | {}/{} | {} |",
            ch.label,
            ch.metric.name(),
            ch.expect,
            fmt_check(ch),
            fmt_p(ch.p_value),
            ch.n.0,
            ch.n.1,
            ch.verdict
        )?;
    }
    writeln!(w)?;
    Ok(())
}

fn claim_by_claim(
    w: &mut String,
    cx: &Context<'_>,
    assessments: &[Assessment],
    recheck: Option<&(u32, Vec<Assessment>)>,
) -> fmt::Result {
    writeln!(w, "## Claim by claim\n")?;
    for (i, a) in assessments.iter().enumerate() {
        let c = &CLAIMS[i];
        writeln!(w, "### Claim {}: {}\n", c.id, c.text)?;
        writeln!(w, "> {}\n", c.thesis)?;
        check_table(w, &a.checks)?;
        write!(w, "**Verdict: {}.**", a.verdict)?;
        if let Some((n, r)) = recheck {
            write!(w, " With {n} trials per point: {}.", r[i].verdict)?;
        }
        writeln!(w)?;
        if let Some(alt) = &c.alternative {
            let b = alt.assess(cx);
            writeln!(w, "\n*Another reading:* {}\n", alt.reading)?;
            check_table(w, &b.checks)?;
            writeln!(w, "Under that reading: {}.", b.verdict)?;
        }
        if a.verdict != Verdict::Reproduced {
            writeln!(w, "\n*Why it may differ:* {}", reason(c, a, cx))?;
        }
        writeln!(w, "\n*Model choices that could move it:* {}\n", c.moved_by)?;
    }
    Ok(())
}

fn choices(w: &mut String) -> fmt::Result {
    writeln!(w, "## Choices that could move the results\n")?;
    writeln!(
        w,
        "Every decision the thesis leaves open is in `docs/MODEL.md` with its reason. These \
         are the ones the results above turn on:\n\n\
         - **Who credits an answer** (\"Who credits an answer\"): the literal reading, where \
         only the requester credits, against \"overheard\", where every robot that hears the \
         rRGC does.\n\
         - **What an RGC asks for, and when** (\"What an RGC asks for, and when\"): an RGC \
         asks for the first goal at every arrival, so helpful robots are credited again and \
         again.\n\
         - **The goal order** (\"The goal list\", \"Goal order\"): every robot has the same \
         order, so the whole team asks for the same first goal at the same time.\n\
         - **Map contribution** (\"Map contribution\"): which routes count.\n\
         - **The chunk limit M** and **the testbed** (\"The chunk limit M\", \
         `docs/testbed-format.md`): they set how many walks become routes and how long \
         missions take.\n"
    )?;
    Ok(())
}

fn reproduce(w: &mut String, input: &ReportInput<'_>) -> fmt::Result {
    writeln!(w, "## Reproduce this report\n")?;
    writeln!(
        w,
        "```sh\n\
         cargo run --release -- reproduce                # the thesis's design, the runs beyond it, this report\n\
         cargo run --release -- reproduce --thesis-only  # the thesis's design alone\n\
         cargo run --release -- report results/reproduce # rewrite this report from its folder\n\
         ```\n"
    )?;
    let described: Vec<String> = [
        (&input.recheck, "the thesis's design with more trials; each point's first trials are the very trials above, since a trial's seed depends on its index"),
        (&input.policies, "`experiments/policies.json`"),
        (&input.sensitivity, "`experiments/sensitivity.json`"),
        (&input.large_teams, "`experiments/large-teams.json`"),
    ]
    .into_iter()
    .filter_map(|(run, what)| run.as_ref().map(|r| format!("`{}/` ({what})", r.folder)))
    .collect();
    if !described.is_empty() {
        writeln!(
            w,
            "The subfolders reported on are {}. Each is an ordinary result folder with its own \
             tables, figures and manifest.\n",
            described.join(", ")
        )?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::claims::MC;
    use crate::experiments::{Experiment, Overrides, Plan, BUILT_IN};
    use crate::stats::{Interval, TTest};

    /// The thesis's four experiments as one plan, as `reproduce` runs them.
    fn thesis_plan() -> Plan {
        let parts: Vec<Experiment> = BUILT_IN
            .iter()
            .map(|(n, _)| Experiment::built_in(n, &Overrides::default()).unwrap())
            .collect();
        Experiment::union("reproduce", "t", &parts).unwrap().plan
    }

    /// A manifest of `plan` from a known build, none of its trials run.
    fn manifest(plan: &Plan) -> Manifest {
        let mut m = Manifest::new(plan, Vec::new(), None, 0, false, 2);
        m.version = "0.1.0".to_string();
        m.git_commit = Some("abc".to_string());
        m
    }

    fn input<'a>(m: &'a Manifest, left_out: Vec<String>) -> ReportInput<'a> {
        ReportInput {
            thesis: RunData {
                manifest: m,
                records: &[],
                folder: ".",
            },
            recheck: None,
            policies: None,
            sensitivity: None,
            large_teams: None,
            pictures: Vec::new(),
            left_out,
        }
    }

    fn check(label: &str, estimate: f64, low: f64, high: f64, verdict: Verdict) -> Check {
        Check {
            label: label.to_string(),
            metric: MC,
            expect: "rise".to_string(),
            estimate: Some(estimate),
            interval: Some(Interval { low, high }),
            p_value: None,
            n: (10, 10),
            verdict,
        }
    }

    fn assessment(claim: u8, verdict: Verdict) -> Assessment {
        Assessment {
            claim,
            verdict,
            checks: Vec::new(),
        }
    }

    #[test]
    fn a_subfolder_of_another_run_is_named_with_the_reason() {
        let plan = thesis_plan();
        let thesis = manifest(&plan);
        assert_eq!(foreign(&thesis, &thesis.clone(), false), None);
        let mut seed = thesis.clone();
        seed.plan.seed = 3;
        assert_eq!(
            foreign(&thesis, &seed, false).as_deref(),
            Some("has base seed 3, this run 1998")
        );
        let mut build = thesis.clone();
        build.git_commit = None;
        assert_eq!(
            foreign(&thesis, &build, false).as_deref(),
            Some("was written by another build (0.1.0 unknown commit)")
        );
        // A recheck must have more trials of the same points; another subfolder need not.
        assert_eq!(
            foreign(&thesis, &thesis.clone(), true).as_deref(),
            Some("does not extend this run's trials")
        );
        let mut more = thesis.clone();
        more.plan.trials = 50;
        assert_eq!(foreign(&thesis, &more, true), None);
    }

    #[test]
    fn a_claims_line_counts_the_checks_that_hold_and_names_the_decisive_one() {
        let held = check("k=0.5", 3.0, 1.0, 5.0, Verdict::Reproduced);
        let failed = check("k=2", -0.5, -0.9, 0.2, Verdict::NotReproduced);
        let two = Assessment {
            claim: 4,
            verdict: Verdict::NotReproduced,
            checks: vec![held.clone(), failed],
        };
        assert_eq!(
            measured(&two),
            "1 of 2 checks hold; k=2: −0.50 [−0.90, +0.20]"
        );
        let one = Assessment {
            claim: 3,
            verdict: Verdict::Reproduced,
            checks: vec![held],
        };
        assert_eq!(measured(&one), "k=0.5: +3.00 [+1.00, +5.00]");
        assert_eq!(measured(&assessment(5, Verdict::NoData)), "–");
    }

    #[test]
    fn the_verdicts_section_counts_and_lists_the_claims() {
        let plan = thesis_plan();
        let m = manifest(&plan);
        let input = input(&m, Vec::new());
        let samples = Samples::new(&[], false);
        let cx = Context::new(&samples, base_point(&plan).unwrap(), TTest::Welch);
        let assessments = [
            assessment(1, Verdict::Reproduced),
            assessment(2, Verdict::NotReproduced),
            assessment(3, Verdict::Inconclusive),
            assessment(4, Verdict::NoData),
        ];
        let recheck = (
            50,
            vec![
                assessment(1, Verdict::Reproduced),
                assessment(2, Verdict::Reproduced),
                assessment(3, Verdict::Inconclusive),
                assessment(4, Verdict::NoData),
            ],
        );
        let mut w = String::new();
        verdicts(&mut w, &input, &cx, &assessments, Some(&recheck)).unwrap();
        assert!(
            w.contains(
                "Of the 4 claims, with 10 trials per point: **1 reproduced, 1 not reproduced, \
                 1 inconclusive, 1 without the trials they need**. With 50 trials per point: \
                 2 reproduced, 0 not reproduced, 1 inconclusive, 1 without the trials they \
                 need.\n"
            ),
            "{w}"
        );
        assert!(
            w.contains(
                "In short: reproduced, claims 1; not reproduced, claims 2; inconclusive, claims \
                 3. With 50 trials per point claim 2 becomes reproduced.\n"
            ),
            "{w}"
        );
        assert!(w.contains("| 2 | "), "{w}");
        assert!(w.contains(" | **not reproduced** | reproduced |\n"), "{w}");
    }

    #[test]
    fn the_header_states_the_run_and_what_was_left_out() {
        let plan = thesis_plan();
        let mut m = manifest(&plan);
        m.censored = 2;
        let left = vec!["`recheck/` has base seed 3, this run 1998".to_string()];
        let text = markdown(&input(&m, left));
        assert!(
            text.contains(
                "**Left out of this report**, as they belong to another run: `recheck/` has \
                 base seed 3, this run 1998.\n\n"
            ),
            "{text}"
        );
        assert!(
            text.contains(
                "**Run:** 0 trials (57 configurations × 10 trials per point, as in the thesis), \
                 base seed 1998, 2 threads, 0.0 s; with the runs beyond the thesis below, 0 \
                 trials in 0.0 s. cooplearn 0.1.0 (commit abc). Testbed . **2 trials were \
                 censored** (hit the step limit) and are excluded from every mean.\n"
            ),
            "{text}"
        );
        // With no trials, every claim lacks the trials it needs.
        assert!(
            text.contains(
                "**0 reproduced, 0 not reproduced, 0 inconclusive, 14 without the trials they \
                 need**"
            ),
            "{text}"
        );
        assert!(!markdown(&input(&m, Vec::new())).contains("Left out"));
    }

    #[test]
    fn a_run_without_the_base_configuration_says_so() {
        let mut plan = thesis_plan();
        plan.points.retain(|p| p.goals != 56);
        let m = manifest(&plan);
        let text = markdown(&input(&m, Vec::new()));
        assert!(text.ends_with(
            "This run does not hold the thesis's base configuration (15 robots, 56 goals, \
             k = ∞), so the claims cannot be tested.\n"
        ));
    }

    #[test]
    fn numbers_are_printed_with_thousands_and_true_minus_signs() {
        assert_eq!(thousands(1_234_567.4), "1,234,567");
        assert_eq!(thousands(-999.6), "−1,000");
        assert_eq!(thousands(12.0), "12");
    }
}
