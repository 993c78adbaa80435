//! REPORT.md: each claim of the thesis's chapter 4 against what was measured, with the figures, the measures of its explanations, and the runs that go beyond it.
//!
//! Every sentence that states a result is built from the trials it reports on; what is
//! fixed prose only defines terms or names the files.

use std::fmt::{self, Write as _};

use crate::analysis::claims::{ClaimSet, Context};
use crate::experiments::folder::Manifest;
use crate::experiments::tables::Samples;
use crate::experiments::trials::TrialRecord;
use crate::experiments::{Figure, Point};
use crate::model::policy::K;
use crate::model::testbed::KIRKE1998_NAME;

mod beyond;
mod changing;
mod chapter5;
mod claimed;
mod explained;
mod malfunction;
mod numbers;
mod stages;
mod tasks;

use claimed::{claim_by_claim, inventory, rules, verdicts, Assessed};
use explained::explained;
use numbers::thousands;
pub use stages::{Section, Stage, StageInfo, STAGES};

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
    /// The claims to score.
    pub claims: &'a ClaimSet,
    /// Whether `cooplearn reproduce` wrote the folder (else it holds some other run).
    pub reproduce_folder: bool,
    pub thesis: RunData<'a>,
    /// The runs of the stages beyond it, in the order of [`STAGES`].
    pub beyond: [Option<RunData<'a>>; STAGES.len()],
    /// Figure pictures that exist, as paths relative to the report.
    pub pictures: Vec<String>,
    /// Subfolders left out because they belong to another run, and why.
    pub left_out: Vec<String>,
}

impl ReportInput<'_> {
    /// The runs beyond the thesis's design in this report.
    fn extensions(&self) -> impl Iterator<Item = &RunData<'_>> {
        self.beyond.iter().flatten()
    }

    /// The run of `stage`, if the report has it.
    pub fn run(&self, stage: Stage) -> Option<&RunData<'_>> {
        self.beyond[stage as usize].as_ref()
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

fn thesis_context<'a>(
    run: &'a RunData<'a>,
    samples: &'a Samples<'a>,
    set: &ClaimSet,
) -> Option<Context<'a>> {
    let plan = &run.manifest.plan;
    let base = set.base_point(&plan.points)?.clone();
    // A claim's unnamed parameters take the folder's: a folder run under another
    // reading (overheard credit, say) is scored under it.
    Some(Context::new(samples, base, plan.test).reading(plan.reading()))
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
    let set = input.claims;
    header(w, input)?;
    let Some(cx) = thesis_context(run, &samples, set) else {
        writeln!(
            w,
            "This run does not hold the claims' base configuration ({}), so the claims of \
             `{}` cannot be tested.",
            set.base.label(),
            set.origin
        )?;
        return Ok(());
    };
    let main = Assessed::new(&cx, set, &run.manifest.plan);
    let recheck_run = input.run(Stage::Recheck);
    let recheck_samples = recheck_run.map(|r| r.samples());
    let recheck: Option<Assessed<'_>> = match (recheck_run, &recheck_samples) {
        (Some(r), Some(s)) => {
            thesis_context(r, s, set).map(|c| Assessed::new(&c, set, &r.manifest.plan))
        }
        _ => None,
    };
    verdicts(w, input, &cx, &main, recheck.as_ref())?;
    rules(w)?;
    inventory(w, set)?;
    figures(w, input)?;
    claim_by_claim(w, &cx, &main, recheck.as_ref())?;
    explained(w, &cx)?;
    for (stage, run) in STAGES.iter().zip(&input.beyond) {
        if let (Some(section), Some(run)) = (stage.section, run) {
            section(w, run, set)?;
        }
    }
    choices(w)?;
    reproduce(w, input)
}

fn header(w: &mut String, input: &ReportInput<'_>) -> fmt::Result {
    let m = input.thesis.manifest;
    let extended = input.extensions().next().is_some();
    writeln!(w, "# Does cooplearn reproduce Kirke (1998)?\n")?;
    let who = if input.reproduce_folder {
        "`cooplearn reproduce` wrote it".to_string()
    } else {
        format!(
            "`cooplearn report` wrote it from a folder of the run `{}` ({})",
            m.plan.name, m.plan.title
        )
    };
    writeln!(
        w,
        "This report holds the claims of `{}`, from chapter 4 of A. J. Kirke, *Learning and \
         Co-operation in Mobile Multi-Robot Systems* (University of Plymouth, 1998), against \
         what `cooplearn` measured. {who}, and every number in it comes from the \
         `trials.csv` {} of this folder{}.\n",
        input.claims.origin,
        if extended { "files" } else { "file" },
        if extended { " and its subfolders" } else { "" }
    )?;
    run_line(w, input)?;
    if !input.left_out.is_empty() {
        writeln!(
            w,
            "**Left out of this report**, as they belong to another run: {}.\n",
            input.left_out.join("; ")
        )?;
    }
    Ok(())
}

/// The header's account of the run: its trials, seed, threads, time, build, testbeds
/// and censored trials.
fn run_line(w: &mut String, input: &ReportInput<'_>) -> fmt::Result {
    let m = input.thesis.manifest;
    let extended = input.extensions().next().is_some();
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
    let beyond = if extended {
        format!(
            "; with the runs beyond the thesis below, {} trials in {total:.1} s",
            thousands(
                (m.trials_done
                    + input
                        .extensions()
                        .map(|r| r.manifest.trials_done)
                        .sum::<usize>()) as f64
            )
        )
    } else {
        String::new()
    };
    writeln!(
        w,
        "**Run:** {} trials ({} configurations × {} trials per point{as_thesis}), base seed \
         {}, {} threads, {:.1} s{beyond}. cooplearn {}{}. Testbed {}.{}\n",
        m.trials_done,
        m.plan.points.len(),
        m.plan.trials,
        m.plan.seed,
        m.threads,
        m.wall_seconds,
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
    if input.reproduce_folder {
        writeln!(
            w,
            "```sh\n\
             cargo run --release -- reproduce                # the thesis's design, the runs beyond it, this report\n\
             cargo run --release -- reproduce --thesis-only  # the thesis's design alone\n\
             cargo run --release -- report results/reproduce # rewrite this report from its folder\n\
             ```\n"
        )?;
    } else {
        writeln!(
            w,
            "This folder holds the run `{}`, seed {}, {} trials per point (its \
             `manifest.json` has the whole plan). Run it again with the same plan and seed, \
             then `cooplearn report DIR` (with `--claims FILE` for claims of your own) \
             rewrites this report from the folder.\n",
            input.thesis.manifest.plan.name,
            input.thesis.manifest.plan.seed,
            input.thesis.manifest.plan.trials
        )?;
    }
    let described: Vec<String> = STAGES
        .iter()
        .zip(&input.beyond)
        .filter_map(|(stage, run)| {
            run.as_ref()
                .map(|r| format!("`{}/` ({})", r.folder, stage.holds))
        })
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
pub(crate) mod tests {
    use super::*;
    use crate::experiments::{Experiment, Overrides, Plan, BUILT_IN};

    /// The thesis's four experiments as one plan, as `reproduce` runs them.
    pub(crate) fn thesis_plan() -> Plan {
        let parts: Vec<Experiment> = BUILT_IN
            .iter()
            .map(|b| Experiment::built_in(b.name, &Overrides::default()).unwrap())
            .collect();
        Experiment::union("reproduce", "t", &parts).unwrap().plan
    }

    /// A manifest of `plan` from a known build, none of its trials run.
    pub(crate) fn manifest(plan: &Plan) -> Manifest {
        let mut m = Manifest::new(plan, Vec::new(), None, 0, false, 2);
        m.version = "0.1.0".to_string();
        m.git_commit = Some("abc".to_string());
        m
    }

    pub(crate) fn input<'a>(
        m: &'a Manifest,
        claims: &'a ClaimSet,
        left_out: Vec<String>,
    ) -> ReportInput<'a> {
        ReportInput {
            claims,
            reproduce_folder: m.plan.name == "reproduce",
            thesis: RunData {
                manifest: m,
                records: &[],
                folder: ".",
            },
            beyond: std::array::from_fn(|_| None),
            pictures: Vec::new(),
            left_out,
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
    fn the_header_states_the_run_and_what_was_left_out() {
        let plan = thesis_plan();
        let mut m = manifest(&plan);
        m.censored = 2;
        let set = ClaimSet::thesis();
        let left = vec!["`recheck/` has base seed 3, this run 1998".to_string()];
        let text = markdown(&input(&m, &set, left));
        assert!(
            text.contains(
                "**Left out of this report**, as they belong to another run: `recheck/` has \
                 base seed 3, this run 1998.\n\n"
            ),
            "{text}"
        );
        assert!(
            text.contains(
                "`cooplearn reproduce` wrote it, and every number in it comes from the \
                 `trials.csv` file of this folder.\n"
            ),
            "{text}"
        );
        assert!(
            text.contains(
                "**Run:** 0 trials (57 configurations × 10 trials per point, as in the thesis), \
                 base seed 1998, 2 threads, 0.0 s. cooplearn 0.1.0 (commit abc). Testbed . **2 \
                 trials were censored** (hit the step limit) and are excluded from every mean.\n"
            ),
            "{text}"
        );
        // With no trials, no claim is scored, and the report says so.
        assert!(
            text.contains(
                "Of the 35 claims of `experiments/claims.json`, 0 have the trials they need in \
                 this folder."
            ),
            "{text}"
        );
        assert!(!text.contains("## Claim by claim\n\n###"), "{text}");
        assert!(!markdown(&input(&m, &set, Vec::new())).contains("Left out of this report"));
    }

    #[test]
    fn a_run_without_the_base_configuration_says_so() {
        let mut plan = thesis_plan();
        plan.points.retain(|p| p.goals != 56);
        let m = manifest(&plan);
        let set = ClaimSet::thesis();
        let text = markdown(&input(&m, &set, Vec::new()));
        assert!(
            text.ends_with(
                "This run does not hold the claims' base configuration (robots=15, goals=56, \
                 k=inf), so the claims of `experiments/claims.json` cannot be tested.\n"
            ),
            "{text}"
        );
    }

    #[test]
    fn numbers_are_printed_with_thousands_and_true_minus_signs() {
        assert_eq!(thousands(1_234_567.4), "1,234,567");
        assert_eq!(thousands(-999.6), "−1,000");
        assert_eq!(thousands(12.0), "12");
        assert_eq!(thousands(-0.3), "0");
        // Rounded as the terminal's tables round ({:.0}, half to even), so both print
        // the same whole number.
        assert_eq!(thousands(43_552.5), "43,552");
        assert_eq!(format!("{:+.0}", 43_552.5_f64), "+43552");
        assert_eq!(thousands(43_553.5), "43,554");
    }
}
