//! The report's sections on the claims: the verdicts, how they are reached, how the claims were chosen, and each claim with its checks.

use std::fmt::{self, Write as _};

use super::explained::{explanations, reason};
use super::numbers::{fmt_check, fmt_p, pct, plural};
use super::{ReportInput, Stage};
use crate::analysis::claims::family::chance;
use crate::analysis::claims::power::{Outcomes, Pool, DRAWS, THESIS_TRIALS};
use crate::analysis::claims::{
    assess_all, kf, Assessment, Check, Claim, ClaimSet, Context, Verdict,
};
use crate::experiments::Plan;
use crate::stats::TTest;

/// A run's claims assessed, beside the claims they assess.
pub(super) struct Assessed<'a> {
    pub(super) set: &'a ClaimSet,
    pub(super) trials: u32,
    pub(super) all: Vec<Assessment>,
    /// A world exactly as the claims say, at this run's trials per point.
    pub(super) ceiling: Option<Outcomes>,
    /// Under this run's model, the thesis's design (10 trials per point) run again, when
    /// the run has more trials than that.
    pub(super) power: Option<Outcomes>,
}

impl<'a> Assessed<'a> {
    pub(super) fn new(cx: &Context<'_>, set: &'a ClaimSet, plan: &Plan) -> Assessed<'a> {
        let pool = Pool::new(cx, &set.claims);
        Assessed {
            set,
            trials: plan.trials,
            all: assess_all(cx, set),
            ceiling: pool.ceiling(plan.trials as usize, DRAWS, plan.seed),
            power: pool.power(THESIS_TRIALS, DRAWS, plan.seed),
        }
    }

    /// The claims with the trials they need, and their assessments.
    fn scored(&self) -> impl Iterator<Item = (&Claim, &Assessment)> {
        self.set
            .claims
            .iter()
            .zip(&self.all)
            .filter(|(_, a)| a.verdict != Verdict::NoData)
    }

    fn of(&self, id: u32) -> Option<&Assessment> {
        self.all.iter().find(|a| a.claim == id)
    }
}

/// One line for a claim's verdict: how many checks held, and the one that decided it.
pub(super) fn measured(a: &Assessment) -> String {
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
            "{held} of {} {} {}; {}: {}",
            a.checks.len(),
            plural(a.checks.len(), "check", "checks"),
            plural(held, "holds", "hold"),
            c.label,
            fmt_check(c)
        ),
    }
}

/// How many claims came out each way: "9 reproduced, 3 not reproduced, 2 inconclusive".
pub(super) fn tally(verdicts: impl Iterator<Item = Verdict> + Clone) -> String {
    let n = |v| verdicts.clone().filter(|&x| x == v).count();
    format!(
        "{} reproduced, {} not reproduced, {} inconclusive",
        n(Verdict::Reproduced),
        n(Verdict::NotReproduced),
        n(Verdict::Inconclusive)
    )
}

/// "1, 2, 5" or "none".
fn ids<'a>(list: impl Iterator<Item = &'a Assessment>) -> String {
    let list: Vec<String> = list.map(|a| a.claim.to_string()).collect();
    if list.is_empty() {
        "none".to_string()
    } else {
        list.join(", ")
    }
}

/// The claims without the trials they need, those with some of them named with how many.
fn without_data(a: &Assessed<'_>) -> Option<String> {
    let missing: Vec<String> = a
        .all
        .iter()
        .filter(|x| x.verdict == Verdict::NoData)
        .map(|x| match x.with_data() {
            0 => x.claim.to_string(),
            n => format!("{} ({n} of its {} checks)", x.claim, x.checks.len()),
        })
        .collect();
    (!missing.is_empty()).then(|| missing.join(", "))
}

pub(super) fn verdicts(
    w: &mut String,
    input: &ReportInput<'_>,
    cx: &Context<'_>,
    main: &Assessed<'_>,
    recheck: Option<&Assessed<'_>>,
) -> fmt::Result {
    let scored: Vec<&Assessment> = main.scored().map(|(_, a)| a).collect();
    writeln!(w, "## Verdicts\n")?;
    opening(w, main, &scored, recheck)?;
    in_short(w, &scored, recheck)?;
    within_chance(w, &scored)?;
    if let Some(groups) = main.set.conflicts() {
        writeln!(
            w,
            "Some claims exclude each other: where they meet they expect opposite things of \
             the same configuration, on the same trials, so at most one side can hold ({groups}; \
             each claim's section says why). No reading can reproduce all of them.\n"
        )?;
    }
    if let Some(missing) = without_data(main) {
        writeln!(
            w,
            "Not scored, as this folder lacks trials they need: claims {missing}.\n"
        )?;
    }
    let at2 = explanations(cx.samples(), &cx.point(15, 56, Some(kf(2.0))));
    if at2.at_zero.is_some() {
        writeln!(
            w,
            "At k = 2, {} of the refusals that withheld a route were of peers whose counter was \
             still 0.{}\n",
            pct(at2.at_zero),
            if input.run(Stage::Policies).is_some() {
                " The options and policies in \"Co-operation policies\" below differ in that share."
            } else {
                ""
            }
        )?;
    }
    if scored.is_empty() {
        return Ok(());
    }
    verdict_table(w, input, main, recheck)
}

/// The verdicts' opening: how many claims were scored, and the tallies per point and
/// family-wise, at this folder's trials and at a recheck's.
fn opening(
    w: &mut String,
    main: &Assessed<'_>,
    scored: &[&Assessment],
    recheck: Option<&Assessed<'_>>,
) -> fmt::Result {
    let per_point = || scored.iter().map(|a| a.verdict);
    let family = || scored.iter().map(|a| a.family);
    let thesis = || scored.iter().map(|a| a.thesis);
    writeln!(
        w,
        "Of the {} {} of `{}`, {} {} the trials {} {} in this folder. With {} trials per \
         point, by the strict rule: **{}**; family-wise (Holm), {}. By the thesis's rule \
         (significance at the figure's confidence, as Kirke read his figures): **{} of \
         {}** reproduced.{}{}\n",
        main.all.len(),
        plural(main.all.len(), "claim", "claims"),
        main.set.origin,
        scored.len(),
        plural(scored.len(), "has", "have"),
        plural(scored.len(), "it", "they"),
        plural(scored.len(), "needs", "need"),
        main.trials,
        tally(per_point()),
        tally(family()),
        thesis().filter(|&v| v == Verdict::Reproduced).count(),
        scored.len(),
        ceiling_sentence(main),
        recheck.map_or(String::new(), |r| {
            let s: Vec<&Assessment> = r.scored().map(|(_, a)| a).collect();
            format!(
                " With {} trials per point: {}; family-wise, {}; by the thesis's rule, {} \
                 reproduced.{}",
                r.trials,
                tally(s.iter().map(|a| a.verdict)),
                tally(s.iter().map(|a| a.family)),
                s.iter().filter(|a| a.thesis == Verdict::Reproduced).count(),
                ceiling_sentence(r)
            )
        })
    )
}

/// What a world exactly as the claims say would score at these trials, and what the
/// thesis's own design would give under this run's model.
fn ceiling_sentence(a: &Assessed<'_>) -> String {
    let mut s = String::new();
    if let Some(c) = &a.ceiling {
        let (thesis, strict) = c.expected();
        s.push_str(&format!(
            " A world exactly as the claims say, with this run's trial-to-trial spread, \
             would give {thesis:.1} by the thesis's rule and {strict:.1} family-wise by the \
             strict rule at {} trials per point (the ceiling: {DRAWS} bootstrap draws, see \
             \"How the verdicts are reached\").",
            c.n
        ));
    }
    if let Some(p) = &a.power {
        let (thesis, _) = p.expected();
        s.push_str(&format!(
            " Under this run's model, the thesis's own design ({} trials per point) would \
             reproduce {thesis:.1} claims by its rule on average.",
            p.n
        ));
    }
    s
}

/// "In short": the claims of each verdict, and those a recheck moves.
fn in_short(w: &mut String, scored: &[&Assessment], recheck: Option<&Assessed<'_>>) -> fmt::Result {
    let with = |v: Verdict| scored.iter().copied().filter(move |a| a.verdict == v);
    let changed = recheck.map(|r| {
        let moved: Vec<String> = scored
            .iter()
            .filter_map(|x| {
                let y = r.of(x.claim)?;
                (y.verdict != x.verdict).then(|| format!("claim {} becomes {}", x.claim, y.verdict))
            })
            .collect();
        if moved.is_empty() {
            format!(" With {} trials per point no verdict changes.", r.trials)
        } else {
            format!(" With {} trials per point {}.", r.trials, moved.join(", "))
        }
    });
    writeln!(
        w,
        "In short: reproduced, claims {}; not reproduced, claims {}; inconclusive, claims \
         {}.{}\n",
        ids(with(Verdict::Reproduced)),
        ids(with(Verdict::NotReproduced)),
        ids(with(Verdict::Inconclusive)),
        changed.unwrap_or_default()
    )
}

/// The claims whose failures Holm's correction puts within chance, if any.
fn within_chance(w: &mut String, scored: &[&Assessment]) -> fmt::Result {
    let within_chance: Vec<&Assessment> = scored
        .iter()
        .copied()
        .filter(|a| a.verdict == Verdict::NotReproduced && a.family != Verdict::NotReproduced)
        .collect();
    if !within_chance.is_empty() {
        writeln!(
            w,
            "The failures of {} {} are within what chance alone gives for {} number of checks: \
             after Holm's correction {} {}.\n",
            plural(within_chance.len(), "claim", "claims"),
            ids(within_chance.iter().copied()),
            plural(within_chance.len(), "its", "their"),
            plural(within_chance.len(), "it is", "they are"),
            within_chance[0].family
        )?;
    }
    Ok(())
}

/// "0.70 (52%)": the checks expected to miss by chance, and the chance any does.
fn by_chance(a: &Assessment) -> String {
    let (misses, any) = chance(a.checks.len(), a.confidence);
    format!("{misses:.2} ({})", pct(Some(any)))
}

/// The table of every scored claim's verdict, with the check that decided it.
fn verdict_table(
    w: &mut String,
    input: &ReportInput<'_>,
    main: &Assessed<'_>,
    recheck: Option<&Assessed<'_>>,
) -> fmt::Result {
    write!(
        w,
        "| # | § | Claim | Figure | Measured (treatment − baseline, interval) | Checks | \
         Misses by chance (P ≥ 1) | Verdict | Family-wise (Holm) | Thesis's rule | Ceiling |"
    )?;
    if let Some(r) = recheck {
        write!(w, " {} trials |", r.trials)?;
    }
    write!(w, "\n|---|---|---|---|---|---|---|---|---|---|---|")?;
    if recheck.is_some() {
        write!(w, "---|")?;
    }
    writeln!(w)?;
    for (c, a) in main.scored() {
        let figures = if c.figures.is_empty() {
            "–".to_string()
        } else {
            c.figures.join(", ")
        };
        write!(
            w,
            "| {} | {} | {} | {figures} | {} | {} | {} | **{}** | {} | {} | {} |",
            c.id,
            c.section,
            c.summary,
            measured(a),
            a.checks.len(),
            by_chance(a),
            a.verdict,
            a.family,
            a.thesis,
            main.ceiling
                .as_ref()
                .and_then(|o| o.of(c.id))
                .map_or("–".to_string(), |o| format!("{:.2}", o.thesis)),
        )?;
        if let Some(r) = recheck {
            let v = r.of(c.id).map_or(Verdict::NoData, |x| x.verdict);
            write!(w, " {v} |")?;
        }
        writeln!(w)?;
    }
    writeln!(
        w,
        "\nEach claim is tested at its own confidence level ({}), with {} two-sample t \
         intervals.\n",
        levels(main),
        match input.thesis.manifest.plan.test {
            TTest::Welch => "Welch's",
            TTest::Pooled => "Student's pooled-variance",
        }
    )?;
    Ok(())
}

/// "99% for claims 1, 2; 90% for claims 3, 4": the scored claims by confidence level.
fn levels(a: &Assessed<'_>) -> String {
    let mut groups: Vec<(f64, Vec<String>)> = Vec::new();
    for (c, _) in a.scored() {
        match groups.iter_mut().find(|(level, _)| *level == c.confidence) {
            Some((_, ids)) => ids.push(c.id.to_string()),
            None => groups.push((c.confidence, vec![c.id.to_string()])),
        }
    }
    groups
        .iter()
        .map(|(level, ids)| {
            format!(
                "{} for {} {}",
                pct(Some(*level)),
                plural(ids.len(), "claim", "claims"),
                ids.join(", ")
            )
        })
        .collect::<Vec<_>>()
        .join("; ")
}

pub(super) fn rules(w: &mut String) -> fmt::Result {
    writeln!(w, "## How the verdicts are reached\n")?;
    writeln!(
        w,
        "Each claim is tested on the raw trials at its confidence level, by two rules.\n\n\
         **The thesis's rule** is how Kirke read his figures (§4.1, a t-test at the figure's \
         confidence): a claimed change is *reproduced* when the difference is significant on \
         the claimed side; a claimed absence of change (or of rise) when the difference is not \
         significant (or not a significant rise); a rise of at least v when the rise is \
         significant and its estimate is at least v. Anything else is *not reproduced*.\n\n\
         **The strict rule** asks the interval to settle the question against δ, the \
         smallest effect of interest:\n\n\
         - A claimed **rise** (or fall) is *reproduced* when the interval excludes 0 on the \
         claimed side. It is *not reproduced* when the interval excludes 0 on the other side, \
         or lies within ±δ (any effect is smaller than the smallest that matters). \
         Otherwise it is *inconclusive*.\n\
         - A claimed **absence of change** is *reproduced* when the interval lies within ±δ, \
         an equivalence test: a significant but negligible change is no change. It is *not \
         reproduced* when the interval lies wholly beyond δ or −δ, and *inconclusive* when it \
         is too wide to tell.\n\
         - A claimed **absence of rise** is reproduced when the interval's top is at most δ and \
         not reproduced when its bottom is above δ.\n\
         - A claimed **rise of at least v** is reproduced when the interval's bottom is at least \
         v, and not reproduced when its top is below v.\n\
         - \"The rise grows\" compares two increases: (T₁ − B₁) − (T₂ − B₂), with a Welch \
         interval over the four samples. \"Rises only at\" some points is a rise there and no \
         rise at the others.\n\
         - A claim made at several points (every goal count, every team) holds when it holds at \
         all of them. It fails when it fails at any of them. A claim any of whose checks lacks \
         trials is not scored.\n\
         - **Family-wise (Holm).** A claim checked at m points at confidence c has m intervals, \
         each missing the true value with probability 1 − c, so about m(1 − c) of them miss \
         by chance alone. Each failure has a p-value: the level at which its interval would \
         just reach the bound it fails (0, ±δ or v). Holm's step-down correction adjusts \
         these p-values for the claim's m checks; family-wise, a failure counts only if its \
         adjusted p-value is below 1 − c, and a failure that does not is inconclusive.\n\n\
         δ, the smallest effect of interest, is a third of the smallest effect the thesis \
         itself reports: 1 route per robot for map contribution (it reports rises \"by at \
         least 3\"), 10,000 steps for mission time (rises \"of at least 35,000\"), and 2 \
         percentage points for Figure 1.2's percentage.\n\n\
         **The ceiling.** A tally depends on the sample size: even a model whose true means \
         are exactly what the claims say fails some claims at 10 trials. The ceiling is that \
         model's score: {DRAWS} bootstrap draws of this run's trials (the same trial indices \
         at every point), each check's estimate and interval moved so that its centre is what \
         the claim states (0 for no change; this run's own effect for a change where it has \
         the stated sign, else δ or v; for no rise, this run's effect if it is a fall, else \
         0). The share of draws in which a claim comes out is its ceiling, and their sum the \
         tally a world exactly as the thesis says would give.\n\n\
         **Heavy tails.** Each check's table gives, beside the t-test's p, the two-sided p of \
         the rank-sum (Wilcoxon–Mann–Whitney) test of the same samples, and the strict \
         verdicts at δ/2 and 2δ. Where the two p-values disagree, a few very long missions \
         carry the difference: under overheard credit at k = 2, for one, a robot the whole \
         team refuses finishes alone (docs/MODEL.md, \"Long missions under overheard \
         credit\"), and one such mission moves a 10-trial mean by about 7%.\n"
    )?;
    Ok(())
}

/// How the claims were chosen, and the sentences deliberately left out.
pub(super) fn inventory(w: &mut String, set: &ClaimSet) -> fmt::Result {
    if set.selection.is_none() && set.left_out.is_empty() {
        return Ok(());
    }
    writeln!(w, "## How the claims were chosen\n")?;
    if let Some(s) = &set.selection {
        writeln!(w, "{s}\n")?;
    }
    if !set.left_out.is_empty() {
        writeln!(w, "Left out, with why:\n")?;
        for l in &set.left_out {
            writeln!(w, "- §{}: \"{}\": {}.", l.section, l.quote, l.why)?;
        }
        writeln!(w)?;
    }
    Ok(())
}

fn check_table(w: &mut String, checks: &[Check]) -> fmt::Result {
    writeln!(
        w,
        "| where | measure | expected | estimate [interval] | p | rank-sum p | n | verdict | \
         at δ/2, 2δ | thesis's rule | failure p, Holm |\n\
         |---|---|---|---|---|---|---|---|---|---|---|"
    )?;
    for ch in checks {
        writeln!(
            w,
            "| {} | {} | {} | {} | {} | {} | {}/{} | {} | {}, {} | {} | {} |",
            ch.label,
            ch.metric.name(),
            ch.expect,
            fmt_check(ch),
            fmt_p(ch.p_value),
            ch.rank_p.map_or("–".to_string(), |p| fmt_p(Some(p))),
            ch.n.0,
            ch.n.1,
            ch.verdict,
            ch.at_half_delta,
            ch.at_double_delta,
            ch.thesis,
            // A check that holds has no failure to adjust.
            if ch.verdict == Verdict::Reproduced {
                "–".to_string()
            } else {
                fmt_p(ch.holm)
            }
        )?;
    }
    writeln!(w)?;
    Ok(())
}

/// What chance alone gives for a claim's checks, and whether its failures exceed it.
pub(super) fn multiplicity(a: &Assessment) -> String {
    let m = a.checks.len();
    let (misses, any) = chance(m, a.confidence);
    let failed = a
        .checks
        .iter()
        .filter(|c| c.verdict == Verdict::NotReproduced)
        .count();
    let alpha = 1.0 - a.confidence;
    let standing = a
        .checks
        .iter()
        .filter(|c| c.verdict == Verdict::NotReproduced && c.holm.is_some_and(|h| h < alpha))
        .count();
    let mut s = format!(
        "{m} {} at {}: by chance alone about {misses:.2} of {} intervals would miss the true \
         value, and at least one would {} of the time.",
        plural(m, "check", "checks"),
        pct(Some(a.confidence)),
        plural(m, "its", "their"),
        pct(Some(any))
    );
    if failed > 0 {
        write!(
            s,
            " Holm's correction sustains {standing} of its {failed} {}.",
            plural(failed, "failure", "failures")
        )
        .expect("a String takes any text");
    }
    s
}

pub(super) fn claim_by_claim(
    w: &mut String,
    cx: &Context<'_>,
    main: &Assessed<'_>,
    recheck: Option<&Assessed<'_>>,
) -> fmt::Result {
    writeln!(w, "## Claim by claim\n")?;
    for (c, a) in main.scored() {
        writeln!(w, "### Claim {} (§{}): {}\n", c.id, c.section, c.summary)?;
        writeln!(w, "> \"{}\" (§{})\n", c.quote, c.section)?;
        check_table(w, &a.checks)?;
        write!(
            w,
            "**Verdict: {}.** Family-wise (Holm): {}.",
            a.verdict, a.family
        )?;
        if let Some(r) = recheck.and_then(|r| r.of(c.id).map(|x| (r.trials, x))) {
            write!(w, " With {} trials per point: {}.", r.0, r.1.verdict)?;
        }
        writeln!(w, " {}", multiplicity(a))?;
        for id in &c.see_also {
            if let (Some(other), Some(b)) = (main.set.claim(*id), main.of(*id)) {
                writeln!(
                    w,
                    "\n*Another reading:* claim {id} reads §{} \"{}\" instead: {}.",
                    other.section, other.quote, b.verdict
                )?;
            }
        }
        if !c.conflicts.is_empty() {
            let ids: Vec<String> = c.conflicts.iter().map(u32::to_string).collect();
            writeln!(
                w,
                "\n*Excludes:* claims {}: where they meet, on the same trials, at most one \
                 side can hold.",
                ids.join(", ")
            )?;
        }
        if let Some(note) = &c.note {
            writeln!(w, "\n*Note:* {note}")?;
        }
        if a.verdict != Verdict::Reproduced {
            writeln!(w, "\n*Why it may differ:* {}", reason(a, cx))?;
        }
        if let Some(moved) = &c.moved_by {
            writeln!(w, "\n*Model choices that could move it:* {moved}")?;
        }
        writeln!(w)?;
    }
    Ok(())
}

/// A §5.2 claim's heading in its stage's section: its id, section and summary, the
/// thesis's words quoted, and the note on how they are read.
pub(super) fn family_heading(
    w: &mut String,
    (id, section, summary): (u32, &str, &str),
    quote: &str,
    note: Option<&str>,
) -> fmt::Result {
    writeln!(w, "### Claim {id} (§{section}): {summary}\n")?;
    writeln!(w, "> {quote}\n")?;
    if let Some(note) = note {
        writeln!(w, "{note}\n")?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::claims::Compared;
    use crate::analysis::report::tests::{input, manifest, thesis_plan};
    use crate::experiments::tables::Samples;
    use crate::experiments::Metric;
    use crate::stats::Interval;

    fn check(label: &str, estimate: f64, low: f64, high: f64, verdict: Verdict) -> Check {
        let p = thesis_plan().points[0].clone();
        Check {
            label: label.to_string(),
            metric: Metric::MeanMapContribution,
            expect: "rise".to_string(),
            judged: crate::analysis::claims::Expect::Rise,
            estimate: Some(estimate),
            interval: Some(Interval { low, high }),
            p_value: None,
            rank_p: None,
            se: None,
            df: None,
            delta: 1.0,
            confidence: 0.9,
            n: (10, 10),
            verdict,
            thesis: verdict,
            at_half_delta: verdict,
            at_double_delta: verdict,
            holm: None,
            compared: Compared::Difference {
                treatment: p.clone(),
                baseline: p,
            },
        }
    }

    fn assessment(claim: u32, verdict: Verdict, family: Verdict, checks: Vec<Check>) -> Assessment {
        Assessment {
            claim,
            confidence: 0.9,
            verdict,
            family,
            thesis: verdict,
            checks,
        }
    }

    /// Three claims of a user's file: made at one point, two and two.
    fn three() -> ClaimSet {
        let claim = |id: u32| {
            format!(
                r#"{{"id": {id}, "experiment": 2, "section": "4.2.1", "summary": "claim {id}",
                "quote": "q", "confidence": 0.9, "tests": [{{"metric": "mission_time",
                "expect": "rise", "at": {{"k": [1]}}}}]}}"#
            )
        };
        ClaimSet::parse(
            "t.json",
            &format!(
                r#"{{"claims": [{}, {}, {}]}}"#,
                claim(1),
                claim(2),
                claim(3)
            ),
        )
        .unwrap()
    }

    #[test]
    fn a_claims_line_counts_the_checks_that_hold_and_names_the_decisive_one() {
        let held = check("k=0.5", 3.0, 1.0, 5.0, Verdict::Reproduced);
        let failed = check("k=2", -0.5, -0.9, 0.2, Verdict::NotReproduced);
        let two = assessment(
            4,
            Verdict::NotReproduced,
            Verdict::NotReproduced,
            vec![held.clone(), failed.clone()],
        );
        assert_eq!(
            measured(&two),
            "1 of 2 checks holds; k=2: −0.50 [−0.90, +0.20]"
        );
        let none = assessment(
            4,
            Verdict::NotReproduced,
            Verdict::NotReproduced,
            vec![failed.clone(), failed],
        );
        assert_eq!(
            measured(&none),
            "0 of 2 checks hold; k=2: −0.50 [−0.90, +0.20]"
        );
        let one = assessment(3, Verdict::Reproduced, Verdict::Reproduced, vec![held]);
        assert_eq!(measured(&one), "k=0.5: +3.00 [+1.00, +5.00]");
        assert_eq!(
            measured(&assessment(5, Verdict::NoData, Verdict::NoData, Vec::new())),
            "–"
        );
    }

    #[test]
    fn the_verdicts_section_scores_only_claims_with_data() {
        let plan = thesis_plan();
        let m = manifest(&plan);
        let set = three();
        let input = input(&m, &set, Vec::new());
        let samples = Samples::new(&[], false);
        let base = set.base_point(&plan.points).unwrap().clone();
        let cx = Context::new(&samples, base, TTest::Welch);
        let ok = check("k=1", 3.0, 1.0, 5.0, Verdict::Reproduced);
        let bad = check("k=1", -0.5, -0.9, 0.2, Verdict::NotReproduced);
        let mut missing = ok.clone();
        missing.verdict = Verdict::NoData;
        let main = Assessed {
            set: &set,
            trials: 10,
            all: vec![
                assessment(
                    1,
                    Verdict::Reproduced,
                    Verdict::Reproduced,
                    vec![ok.clone()],
                ),
                assessment(
                    2,
                    Verdict::NotReproduced,
                    Verdict::Inconclusive,
                    vec![bad, ok.clone()],
                ),
                assessment(3, Verdict::NoData, Verdict::NoData, vec![ok, missing]),
            ],
            ceiling: None,
            power: None,
        };
        let mut w = String::new();
        verdicts(&mut w, &input, &cx, &main, None).unwrap();
        let expected = [
            "Of the 3 claims of `t.json`, 2 have the trials they need in this folder. With 10 \
             trials per point, by the strict rule: **1 reproduced, 1 not reproduced, 0 \
             inconclusive**; family-wise (Holm), 1 reproduced, 0 not reproduced, 1 \
             inconclusive. By the thesis's rule (significance at the figure's confidence, as \
             Kirke read his figures): **1 of 2** reproduced.\n",
            "In short: reproduced, claims 1; not reproduced, claims 2; inconclusive, claims \
             none.\n",
            "The failures of claim 2 are within what chance alone gives for its number of \
             checks: after Holm's correction it is inconclusive.\n",
            "Not scored, as this folder lacks trials they need: claims 3 (1 of its 2 checks).\n",
            "| 1 | 4.2.1 | claim 1 | – | k=1: +3.00 [+1.00, +5.00] | 1 | 0.10 (10%) | \
             **reproduced** | reproduced | reproduced | – |\n",
            "Each claim is tested at its own confidence level (90% for claims 1, 2), with \
             Welch's two-sample t intervals.\n",
        ];
        for e in expected {
            assert!(w.contains(e), "{e}\nnot in\n{w}");
        }
        assert!(!w.contains("| 3 |"), "{w}");
    }

    #[test]
    fn multiplicity_is_stated_with_its_numbers() {
        let ok = check("k=1", 3.0, 1.0, 5.0, Verdict::Reproduced);
        let mut bad = check("k=2", -0.5, -0.9, 0.2, Verdict::NotReproduced);
        bad.holm = Some(0.4);
        let a = assessment(
            7,
            Verdict::NotReproduced,
            Verdict::Inconclusive,
            vec![ok.clone(), bad.clone(), ok.clone()],
        );
        assert_eq!(
            multiplicity(&a),
            "3 checks at 90%: by chance alone about 0.30 of their intervals would miss the true \
             value, and at least one would 27% of the time. Holm's correction sustains 0 of its 1 \
             failure."
        );
        bad.holm = Some(0.01);
        let a = assessment(7, Verdict::NotReproduced, Verdict::NotReproduced, vec![bad]);
        assert_eq!(
            multiplicity(&a),
            "1 check at 90%: by chance alone about 0.10 of its intervals would miss the true \
             value, and at least one would 10% of the time. Holm's correction sustains 1 of its 1 \
             failure."
        );
    }
}
