//! REPORT.md: each claim of the thesis's chapter 4 against what was measured, with the figures, the measures of its explanations, and the runs that go beyond it.
//!
//! Every sentence that states a result is built from the trials it reports on; what is
//! fixed prose only defines terms or names the files.

use std::fmt::Write as _;

use crate::analysis::claims::{
    assess_all, base_point, k_claims, kf, Assessment, Check, Claim, Context, Expect, Verdict,
    CLAIMS, K_CONFIDENCE, MC, TIME,
};
use crate::experiments::runner::Manifest;
use crate::experiments::tables::Samples;
use crate::experiments::trials::TrialRecord;
use crate::experiments::{Figure, Metric, Point};
use crate::model::mission::GoalOrder;
use crate::model::policy::{Credit, PolicyKind, K};
use crate::model::testbed::KIRKE1998_NAME;
use crate::stats;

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

/// The PNG a figure is drawn to, beside its table.
pub fn picture(f: &Figure) -> String {
    f.file_name().replace(".csv", ".png")
}

/// A whole number with thousands separated by commas, and a true minus sign.
fn thousands(x: f64) -> String {
    let r = x.round() as i64;
    let digits = r.unsigned_abs().to_string();
    let mut out = String::new();
    for (i, ch) in digits.chars().enumerate() {
        if i > 0 && (digits.len() - i) % 3 == 0 {
            out.push(',');
        }
        out.push(ch);
    }
    format!("{}{out}", if r < 0 { "−" } else { "" })
}

/// A value of `metric` as the report prints it: steps whole, routes to two places.
fn fmt_num(x: f64, metric: Metric) -> String {
    match metric {
        Metric::MissionTime | Metric::RobotSteps | Metric::Messages => thousands(x),
        _ => format!("{}{:.2}", if x < 0.0 { "−" } else { "" }, x.abs()),
    }
}

fn fmt_signed(x: f64, metric: Metric) -> String {
    if x >= 0.0 {
        format!("+{}", fmt_num(x, metric))
    } else {
        fmt_num(x, metric)
    }
}

fn fmt_check(c: &Check) -> String {
    match (c.estimate, c.interval) {
        (Some(e), Some(i)) => format!(
            "{} [{}, {}]",
            fmt_signed(e, c.metric),
            fmt_signed(i.low, c.metric),
            fmt_signed(i.high, c.metric)
        ),
        (Some(e), None) => format!("{} (no interval)", fmt_signed(e, c.metric)),
        _ => "no trials".to_string(),
    }
}

fn fmt_p(p: Option<f64>) -> String {
    match p {
        None => "–".to_string(),
        Some(p) if p < 0.0001 => "< 0.0001".to_string(),
        Some(p) => format!("{p:.4}"),
    }
}

fn pct(x: Option<f64>) -> String {
    x.map_or("–".to_string(), |v| format!("{:.0}%", 100.0 * v))
}

fn count(x: Option<f64>) -> String {
    x.map_or("–".to_string(), thousands)
}

fn two(x: Option<f64>) -> String {
    x.map_or("–".to_string(), |v| format!("{v:.2}"))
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

/// The measures of the thesis's explanations at one point.
struct Explanations {
    refusals: Option<f64>,
    at_zero: Option<f64>,
    when_finished: Option<f64>,
    first_refusal: Option<f64>,
    subgoal_rgc: Option<f64>,
    subgoals_added: Option<f64>,
}

fn explanations(samples: &Samples<'_>, p: &Point) -> Explanations {
    let m = |metric| stats::mean(&samples.values(p, metric).0);
    Explanations {
        refusals: m(Metric::Refusals),
        at_zero: m(Metric::RefusalShareAtZero),
        when_finished: m(Metric::RefusalShareWhenFinished),
        first_refusal: m(Metric::MeanFirstRefusal),
        subgoal_rgc: m(Metric::RgcSubgoalShare),
        subgoals_added: m(Metric::MeanSubgoalsAdded),
    }
}

/// The lock-out explanation of a claim about k that did not come out, stated only when
/// the trials bear it out: k = 2 still raises `metric` significantly, and most of its
/// refusals are of peers whose counter is still 0.
fn lock_out(cx: &Context<'_>, metric: Metric) -> Option<String> {
    let base = cx.point(15, 56, Some(K::Infinite));
    let at2 = cx.increase(base.robots, base.goals, 2.0, metric, Expect::Rise);
    let at05 = cx.increase(base.robots, base.goals, 0.5, metric, Expect::Rise);
    let share = explanations(
        cx.samples(),
        &cx.point(base.robots, base.goals, Some(kf(2.0))),
    )
    .at_zero?;
    let rises = at2.interval.is_some_and(|i| i.low > 0.0);
    (rises && share >= 0.5).then(|| {
        format!(
            "At k = 2 the increase in {} is {}, against {} at k = 0.5, and {} of the \
             refusals that withheld a route at k = 2 were of peers whose counter was still 0. \
             Under the literal rule (§3.3.5) such a peer is ignored by every finite k as soon \
             as the responder has itself been helped (k · 0 < E(c)). So k = 2 withholds routes \
             from most peers, much as k = 0.5 does.",
            metric.label(),
            fmt_check(&at2),
            fmt_check(&at05),
            pct(Some(share))
        )
    })
}

/// Why a claim that did not come out may differ: what failed, in numbers, and what the
/// trials say about the likeliest cause.
fn reason(claim: &Claim, a: &Assessment, cx: &Context<'_>) -> String {
    let failing: Vec<String> = a
        .checks
        .iter()
        .filter(|c| c.verdict != Verdict::Reproduced)
        .take(3)
        .map(|c| format!("{} {} ({})", c.label, fmt_check(c), c.verdict))
        .collect();
    let mut why = format!(
        "{} of {} checks do not hold, e.g. {}.",
        a.checks
            .iter()
            .filter(|c| c.verdict != Verdict::Reproduced)
            .count(),
        a.checks.len(),
        failing.join("; ")
    );
    let samples = cx.samples();
    let extra = match claim.id {
        2 => {
            let none = cx.point(15, 56, None);
            let shared = cx.point(15, 56, Some(K::Infinite));
            let m = |p: &Point, metric| stats::mean(&samples.values(p, metric).0);
            let (mc_n, mc_s) = (m(&none, MC), m(&shared, MC));
            let (r_n, r_s) = (
                m(&none, Metric::MeanRoutesByExperience),
                m(&shared, Metric::MeanRoutesByExperience),
            );
            let relative = mc_n.zip(mc_s).map(|(n, s)| (s - n) / n);
            Some(format!(
                "At 56 goals sharing cuts the routes each robot learns by experience from {} to \
                 {}, more than it cuts the routes by which robots find their goals ({} to {}), \
                 so the share of goal-ending routes rises. Read instead as the relative change \
                 in map contribution, sharing lowers it by {} at 56 goals. Which of the two the \
                 thesis's Figure 1.2 plotted, its text does not say.",
                two(r_n),
                two(r_s),
                two(mc_n),
                two(mc_s),
                relative.map_or("–".to_string(), |x| format!("{:.0}%", -100.0 * x))
            ))
        }
        4 | 9 | 12 | 13 => lock_out(cx, MC),
        6 | 7 | 11 => lock_out(cx, TIME),
        10 => {
            let b = stats::mean(&samples.values(&cx.point(15, 8, Some(K::Infinite)), TIME).0);
            Some(format!(
                "The claim turns on absolute steps, which depend on the testbed's layout and on \
                 the chunk limit M, neither of which the thesis gives (our testbed is redrawn). \
                 The k = ∞ missions here take {} steps at 8 goals.",
                count(b)
            ))
        }
        _ => None,
    };
    if let Some(extra) = extra {
        why.push(' ');
        why.push_str(&extra);
    }
    why
}

fn thesis_context<'a>(run: &'a RunData<'a>, samples: &'a Samples<'a>) -> Option<Context<'a>> {
    let plan = &run.manifest.plan;
    Some(Context::new(samples, base_point(plan)?, plan.test))
}

/// `REPORT.md` for `input`.
pub fn markdown(input: &ReportInput<'_>) -> String {
    let mut w = String::new();
    let run = &input.thesis;
    let samples = run.samples();
    header(&mut w, input);
    let Some(cx) = thesis_context(run, &samples) else {
        let _ = writeln!(
            w,
            "This run does not hold the thesis's base configuration (15 robots, 56 goals, \
             k = ∞), so the claims cannot be tested."
        );
        return w;
    };
    let assessments = assess_all(&cx);
    let recheck_samples = input.recheck.as_ref().map(|r| r.samples());
    let recheck: Option<(u32, Vec<Assessment>)> = match (&input.recheck, &recheck_samples) {
        (Some(r), Some(s)) => {
            thesis_context(r, s).map(|c| (r.manifest.plan.trials, assess_all(&c)))
        }
        _ => None,
    };
    verdicts(&mut w, input, &cx, &assessments, recheck.as_ref());
    rules(&mut w);
    figures(&mut w, input);
    claim_by_claim(&mut w, &cx, &assessments, recheck.as_ref());
    explained(&mut w, &cx);
    if let Some(pr) = &input.policies {
        policies(&mut w, pr);
    }
    if let Some(sr) = &input.sensitivity {
        sensitivity(&mut w, sr);
    }
    if let Some(lr) = &input.large_teams {
        large_teams(&mut w, lr);
    }
    choices(&mut w);
    reproduce(&mut w, input);
    w
}

fn header(w: &mut String, input: &ReportInput<'_>) {
    let m = input.thesis.manifest;
    let _ = writeln!(w, "# Does cooplearn reproduce Kirke (1998)?\n");
    let _ = writeln!(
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
    );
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
    let _ = writeln!(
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
    );
    if !input.left_out.is_empty() {
        let _ = writeln!(
            w,
            "**Left out of this report**, as they belong to another run: {}.\n",
            input.left_out.join("; ")
        );
    }
}

fn verdicts(
    w: &mut String,
    input: &ReportInput<'_>,
    cx: &Context<'_>,
    assessments: &[Assessment],
    recheck: Option<&(u32, Vec<Assessment>)>,
) {
    let tally = |a: &[Assessment]| {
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
    };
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
    let _ = writeln!(w, "## Verdicts\n");
    let _ = writeln!(
        w,
        "Of the 14 claims, with {trials} trials per point: **{}**.{}\n",
        tally(assessments),
        recheck.map_or(String::new(), |(n, a)| format!(
            " With {n} trials per point: {}.",
            tally(a)
        ))
    );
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
    let _ = writeln!(
        w,
        "In short: reproduced, claims {}; not reproduced, claims {}; inconclusive, claims \
         {}.{}\n",
        ids(Verdict::Reproduced),
        ids(Verdict::NotReproduced),
        ids(Verdict::Inconclusive),
        changed.unwrap_or_default()
    );
    let at2 = explanations(cx.samples(), &cx.point(15, 56, Some(kf(2.0))));
    if at2.at_zero.is_some() {
        let _ = writeln!(
            w,
            "At k = 2, {} of the refusals that withheld a route were of peers whose counter was \
             still 0.{}\n",
            pct(at2.at_zero),
            if input.policies.is_some() {
                " The readings and policies in \"Co-operation policies\" below differ in that share."
            } else {
                ""
            }
        );
    }
    let _ = write!(
        w,
        "| # | Claim | Figure | Measured (treatment − baseline, interval) | Verdict |"
    );
    if let Some((n, _)) = recheck {
        let _ = write!(w, " {n} trials |");
    }
    let _ = write!(w, "\n|---|---|---|---|---|");
    if recheck.is_some() {
        let _ = write!(w, "---|");
    }
    let _ = writeln!(w);
    for (i, a) in assessments.iter().enumerate() {
        let c = &CLAIMS[i];
        let _ = write!(
            w,
            "| {} | {} | {} | {} | **{}** |",
            c.id,
            c.text,
            c.figures.join(", "),
            measured(a),
            a.verdict
        );
        if let Some((_, r)) = recheck {
            let _ = write!(w, " {} |", r[i].verdict);
        }
        let _ = writeln!(w);
    }
    let _ = writeln!(
        w,
        "\nClaims 1 and 2 compare sharing with no sharing at 99%; the others compare with \
         k = ∞ at {:.0}%, with {} two-sample t intervals.\n",
        100.0 * K_CONFIDENCE,
        match input.thesis.manifest.plan.test {
            crate::stats::TTest::Welch => "Welch's",
            crate::stats::TTest::Pooled => "Student's pooled-variance",
        }
    );
}

fn rules(w: &mut String) {
    let _ = writeln!(w, "## How the verdicts are reached\n");
    let _ = writeln!(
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
    );
}

fn figures(w: &mut String, input: &ReportInput<'_>) {
    if input.pictures.is_empty() {
        return;
    }
    let m = input.thesis.manifest;
    let _ = writeln!(w, "## Figures\n");
    if input.pictures.iter().any(|p| p == "testbed.png") {
        for t in &m.testbeds {
            let redrawn = if t.name == KIRKE1998_NAME {
                " It is the thesis's testbed (§4.1, Figure 1.0), redrawn: the thesis's picture is lost."
            } else {
                ""
            };
            let _ = writeln!(
                w,
                "The testbed {}: {} × {} cells, {} cues, {} start cells.{redrawn}\n",
                t.name, t.width, t.height, t.cues, t.start_cells
            );
        }
        let _ = writeln!(w, "![The testbed](testbed.png)\n");
    }
    for part in m.plan.table_plans() {
        for f in &part.figures {
            let png = picture(f);
            if input.pictures.contains(&png) {
                let _ = writeln!(w, "![Figure {}: {}]({png})\n", f.id, f.caption);
            }
        }
    }
}

fn check_table(w: &mut String, checks: &[Check]) {
    let _ = writeln!(
        w,
        "| where | measure | expected | estimate [interval] | p | n | verdict |\n\
         |---|---|---|---|---|---|---|"
    );
    for ch in checks {
        let _ = writeln!(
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
        );
    }
    let _ = writeln!(w);
}

fn claim_by_claim(
    w: &mut String,
    cx: &Context<'_>,
    assessments: &[Assessment],
    recheck: Option<&(u32, Vec<Assessment>)>,
) {
    let _ = writeln!(w, "## Claim by claim\n");
    for (i, a) in assessments.iter().enumerate() {
        let c = &CLAIMS[i];
        let _ = writeln!(w, "### Claim {}: {}\n", c.id, c.text);
        let _ = writeln!(w, "> {}\n", c.thesis);
        check_table(w, &a.checks);
        let _ = write!(w, "**Verdict: {}.**", a.verdict);
        if let Some((n, r)) = recheck {
            let _ = write!(w, " With {n} trials per point: {}.", r[i].verdict);
        }
        let _ = writeln!(w);
        if let Some(alt) = &c.alternative {
            let b = alt.assess(cx);
            let _ = writeln!(w, "\n*Another reading:* {}\n", alt.reading);
            check_table(w, &b.checks);
            let _ = writeln!(w, "Under that reading: {}.", b.verdict);
        }
        if a.verdict != Verdict::Reproduced {
            let _ = writeln!(w, "\n*Why it may differ:* {}", reason(c, a, cx));
        }
        let _ = writeln!(w, "\n*Model choices that could move it:* {}\n", c.moved_by);
    }
}

fn explained(w: &mut String, cx: &Context<'_>) {
    let _ = writeln!(w, "## The thesis's explanations, measured\n");
    let _ = writeln!(
        w,
        "The thesis explains the effects of k with hypotheses it calls untested (§4.2.1, \
         §5.2). Every trial records what they turn on. At 15 robots and 56 goals (Experiment \
         2, means over its trials):\n"
    );
    let _ = writeln!(
        w,
        "| k | refusals per mission | of peers with counter 0 | by robots that had finished | \
         first refusal (step) | RGCs for subgoals | subgoals added per robot |\n\
         |---|---|---|---|---|---|---|"
    );
    for k in [0.0, 0.5, 1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0] {
        let e = explanations(cx.samples(), &cx.point(15, 56, Some(kf(k))));
        let _ = writeln!(
            w,
            "| {k} | {} | {} | {} | {} | {} | {} |",
            count(e.refusals),
            pct(e.at_zero),
            pct(e.when_finished),
            count(e.first_refusal),
            pct(e.subgoal_rgc),
            two(e.subgoals_added)
        );
    }
    let _ = writeln!(
        w,
        "\nA refusal is an RGC a peer ignored while it held a route it could have offered.\n\n\
         - **The initial 0 threshold and lock-out** (§4.2.1, §2.7.9): the share of refusals \
         aimed at peers whose counter was 0 measures how much of the refusing is the zero \
         threshold rather than k.\n\
         - **The \"for free\" period** (§4.2.1) ends at a robot's first refusal; the step it \
         comes at is the length of the free period.\n\
         - **\"I'm alright Jack\"** (§4.2.1): refusals by robots that had finished their own \
         goals.\n\
         - **Requests for subgoals** (§5.2): the thesis explains the [1.5, 2] asymmetry by \
         \"robots spending the majority of the mission time requesting subgoals\". Under the \
         literal rule an RGC asks for the robot's first goal, which is always auto-rooted \
         (docs/MODEL.md, \"What an RGC asks for\"), so RGCs for subgoals are 0 by \
         construction: routes from subgoals are asked for by CM instead. The literal model \
         cannot test this hypothesis as the thesis states it.\n"
    );
}

/// The distinct (policy, credit) variants of a plan's points with finite k.
fn variants(points: &[Point]) -> Vec<(PolicyKind, Option<Credit>)> {
    let mut out = Vec::new();
    for p in points {
        if p.sharing && p.k != Some(K::Infinite) && !out.contains(&(p.policy, p.credit)) {
            out.push((p.policy, p.credit));
        }
    }
    out
}

fn links(w: &mut String, run: &RunData<'_>) {
    for f in &run.manifest.plan.figures {
        let _ = writeln!(
            w,
            "![Figure {}: {}]({}/{})\n",
            f.id,
            f.caption,
            run.folder,
            picture(f)
        );
    }
}

fn policies(w: &mut String, pr: &RunData<'_>) {
    let samples = pr.samples();
    let plan = &pr.manifest.plan;
    let Some(base) = base_point(plan) else {
        return;
    };
    let variants = variants(&plan.points);
    let _ = writeln!(w, "## Co-operation policies\n");
    let _ = writeln!(
        w,
        "Chapter 5 asks how the local approximation compares with the global rules it \
         approximates (§3.1), and proposes a probabilistic decision (§5.2). Neither was tried \
         in the thesis. `experiments/policies.json` runs Experiment 2's k sweep under each \
         ({} trials per point, folder `{}`), against plain sharing. The Experiment 2 claims \
         under each policy and credit reading:\n",
        plan.trials, pr.folder
    );
    let _ = write!(w, "| policy | credit |");
    for c in k_claims() {
        let _ = write!(w, " claim {} |", c.id);
    }
    let _ = write!(w, "\n|---|---|");
    for _ in k_claims() {
        let _ = write!(w, "---|");
    }
    let _ = writeln!(w);
    for &(policy, credit) in &variants {
        let cx = Context::new(&samples, base.clone(), plan.test).under(policy, credit);
        let thesis = policy == PolicyKind::Local && credit == Some(Credit::Own);
        let _ = write!(
            w,
            "| {}{} | {} |",
            policy.name(),
            if thesis { " (the thesis's)" } else { "" },
            credit.map_or("–", |c| c.name())
        );
        for c in k_claims() {
            let _ = write!(w, " {} |", c.assess(&cx).verdict);
        }
        let _ = writeln!(w);
    }
    let _ = writeln!(
        w,
        "\nThe measures of the thesis's explanations at k = 0.5 and k = 2 under each:\n\n\
         | policy | credit | k | refusals per mission | of peers with counter 0 | by finished \
         robots | first refusal (step) |\n|---|---|---|---|---|---|---|"
    );
    for &(policy, credit) in &variants {
        let cx = Context::new(&samples, base.clone(), plan.test).under(policy, credit);
        for k in [0.5, 2.0] {
            let e = explanations(&samples, &cx.point(15, 56, Some(kf(k))));
            let _ = writeln!(
                w,
                "| {} | {} | {k} | {} | {} | {} | {} |",
                policy.name(),
                credit.map_or("–", |c| c.name()),
                count(e.refusals),
                pct(e.at_zero),
                pct(e.when_finished),
                count(e.first_refusal)
            );
        }
    }
    let _ = writeln!(w);
    links(w, pr);
}

/// The increase over k = ∞ at k = 0.5 and k = 2, in both measures, for one base point.
fn increases_row(cx: &Context<'_>, p: &Point) -> String {
    let cell = |k: f64, metric| fmt_check(&cx.increase(p.robots, p.goals, k, metric, Expect::Rise));
    format!(
        "{} | {} | {} | {}",
        cell(0.5, MC),
        cell(2.0, MC),
        cell(0.5, TIME),
        cell(2.0, TIME)
    )
}

fn sensitivity(w: &mut String, sr: &RunData<'_>) {
    let samples = sr.samples();
    let plan = &sr.manifest.plan;
    let Some(base) = sr.plain_sharing() else {
        return;
    };
    let mut seen: Vec<(usize, GoalOrder)> = Vec::new();
    for p in &plan.points {
        if !seen.contains(&(p.chunk_limit, p.goal_order)) {
            seen.push((p.chunk_limit, p.goal_order));
        }
    }
    let _ = writeln!(w, "## Sensitivity to the chunk limit and the goal order\n");
    let _ = writeln!(
        w,
        "`experiments/sensitivity.json` ({} trials per point, folder `{}`) repeats \
         Experiment 2's comparison at k = 0.5 and k = 2 for other values of two choices the \
         thesis leaves open: the chunk limit M, and whether every robot lists its goals in \
         the same order. The increase over k = ∞ at each, with its 90% interval:\n\n\
         | M | goal order | map contribution, k = 0.5 | map contribution, k = 2 | mission \
         time, k = 0.5 | mission time, k = 2 |\n|---|---|---|---|---|---|",
        plan.trials, sr.folder
    );
    for (m, order) in seen {
        let mut b = base.clone();
        b.chunk_limit = m;
        b.goal_order = order;
        let cx = Context::new(&samples, b.clone(), plan.test);
        let _ = writeln!(w, "| {m} | {} | {} |", order.name(), increases_row(&cx, &b));
    }
    let _ = writeln!(
        w,
        "\nWhere k = 2 raises both measures about as much as k = 0.5, the zero-counter \
         lock-out, not k, sets the effect. Where k = 2's increases vanish, the thesis's graded \
         effect of k appears.\n"
    );
    links(w, sr);
}

fn large_teams(w: &mut String, lr: &RunData<'_>) {
    let samples = lr.samples();
    let plan = &lr.manifest.plan;
    let Some(base) = lr.plain_sharing() else {
        return;
    };
    let mut robots: Vec<usize> = plan.points.iter().map(|p| p.robots).collect();
    robots.sort_unstable();
    robots.dedup();
    let testbed = lr.manifest.testbeds.first().map_or(String::new(), |t| {
        format!(
            "{} ({} × {} cells, {} cues)",
            t.name, t.width, t.height, t.cues
        )
    });
    let _ = writeln!(w, "## Larger teams on a larger testbed\n");
    let _ = writeln!(
        w,
        "`experiments/large-teams.json` ({} trials per point, folder `{}`) asks \
         Experiment 4's question at team sizes the thesis could not run, on testbed {}. The \
         increase over k = ∞ with its 90% interval:\n\n\
         | robots | map contribution, k = 0.5 | map contribution, k = 2 | mission time, \
         k = 0.5 | mission time, k = 2 |\n|---|---|---|---|---|",
        plan.trials, lr.folder, testbed
    );
    let cx = Context::new(&samples, base.clone(), plan.test);
    for r in robots {
        let p = Point {
            robots: r,
            ..base.clone()
        };
        let _ = writeln!(w, "| {r} | {} |", increases_row(&cx, &p));
    }
    let _ = writeln!(w);
    links(w, lr);
}

fn choices(w: &mut String) {
    let _ = writeln!(w, "## Choices that could move the results\n");
    let _ = writeln!(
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
    );
}

fn reproduce(w: &mut String, input: &ReportInput<'_>) {
    let _ = writeln!(w, "## Reproduce this report\n");
    let _ = writeln!(
        w,
        "```sh\n\
         cargo run --release -- reproduce                # the thesis's design, the runs beyond it, this report\n\
         cargo run --release -- reproduce --thesis-only  # the thesis's design alone\n\
         cargo run --release -- report results/reproduce # rewrite this report from its folder\n\
         ```\n"
    );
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
        let _ = writeln!(
            w,
            "The subfolders reported on are {}. Each is an ordinary result folder with its own \
             tables, figures and manifest.\n",
            described.join(", ")
        );
    }
}
