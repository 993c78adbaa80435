//! The section "Which reading reproduces the thesis?" (READINGS.md): what the search tried, what it chose on the calibration claims, how the chosen readings did on the held-out ones, and what the screening says of each option.

use std::fmt::{self, Write as _};

use super::choices::{CHOICES, SCREENED, SCREENED_M};
use super::design::Design;
use super::scoring::{
    ranked, tally_text, without_effects, Effect, Held, Robustness, Scored, RANKING_RULE,
};
use crate::analysis::claims::ClaimSet;

/// What the section reports.
pub(super) struct Findings<'a> {
    pub(super) trials: u32,
    pub(super) design: &'a Design,
    pub(super) screened: &'a [Scored],
    pub(super) confirmed: &'a [Scored],
    pub(super) effects: &'a [Effect],
    pub(super) robust: &'a [Robustness],
    pub(super) claims: &'a ClaimSet,
    pub(super) alone: usize,
    pub(super) confirm_seed: u64,
    /// Held-out claims that compare a point some calibration claim also compares.
    pub(super) revisited: Vec<u32>,
}

/// The report section "Which reading reproduces the thesis?".
pub(super) fn section(f: &Findings<'_>) -> String {
    let mut w = String::new();
    write_section(&mut w, f).expect("a String takes any text");
    w
}

fn write_section(w: &mut String, f: &Findings<'_>) -> fmt::Result {
    overview(w, f)?;
    robustness(w, f)?;
    screening(w, f)?;
    main_effects(w, f)?;
    options(w)
}

/// How many claims are calibration claims, and how many are held out.
fn sets(claims: &ClaimSet) -> (usize, usize) {
    let calibration = claims
        .claims
        .iter()
        .filter(|c| Held::of(c) == Held::Calibration)
        .count();
    (calibration, claims.claims.len() - calibration)
}

/// What was tried and chosen, and the confirmed readings' tallies.
fn overview(w: &mut String, f: &Findings<'_>) -> fmt::Result {
    let (calibration, validation) = sets(f.claims);
    writeln!(w, "## Which reading reproduces the thesis?\n")?;
    writeln!(
        w,
        "`cooplearn readings`, {} trials per point. The {calibration} claims of Experiments 1 and 2 \
         are the calibration set, the only claims a reading is chosen on; the {validation} claims \
         of Experiments 3 and 4 are held out and only reported. Verdicts are family-wise (Holm).\n",
        f.trials
    )?;
    writeln!(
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
    )?;
    headline(w, f)?;
    writeln!(
        w,
        "Each tally stands beside its ceiling: what a world exactly as the claims say, with \
         the reading's own trial-to-trial spread, would give at these trials (family-wise, \
         the strict rule; `likelihood.csv` has it at 10 trials too). \"Likelihood\" is the \
         log-likelihood of the thesis's pattern at its own design (10 trials per point, its \
         rule; higher is likelier), with the expected number of claims that design would \
         reproduce.\n"
    )?;
    writeln!(
        w,
        "| reading | options off the literal reading | calibration | ceiling | likelihood \
         (expected) | held out | ceiling | censored trials |"
    )?;
    writeln!(w, "|---|---|---|---:|---:|---|---:|---:|")?;
    for s in f.confirmed {
        writeln!(
            w,
            "| {} | {} | {} | {} | {} | {} | {} | {} |",
            s.reading.name,
            s.reading.describe(),
            tally_text(s.tally(Held::Calibration)),
            ceiling(s, Held::Calibration),
            likelihood(s, Held::Calibration),
            tally_text(s.tally(Held::Validation)),
            ceiling(s, Held::Validation),
            s.censored
        )?;
    }
    writeln!(w)?;
    notes(w, f)
}

/// The reading chosen on the calibration claims alone, with its held-out result
/// whatever it is.
fn headline(w: &mut String, f: &Findings<'_>) -> fmt::Result {
    let (calibration, validation) = sets(f.claims);
    writeln!(
        w,
        "The screened readings are ranked by {RANKING_RULE}. That rule was fixed before any \
         held-out claim was scored, and the held-out claims play no part in it.\n"
    )?;
    let Some(chosen) = f.confirmed.get(1) else {
        return Ok(());
    };
    let (c, v) = (
        chosen.tally(Held::Calibration),
        chosen.tally(Held::Validation),
    );
    writeln!(
        w,
        "**The reading chosen: {}** ({}), first of the {} screened readings by that rule. \
         On fresh trials it reproduces {} of {calibration} calibration claims (a world exactly \
         as the thesis says would give {}) and, held out, **{} of {validation}** (that world: \
         {}). The literal reading, s01: {} of {calibration} and {} of {validation}.\n",
        chosen.reading.name,
        chosen.reading.describe(),
        f.screened.len(),
        c.reproduced,
        ceiling(chosen, Held::Calibration),
        v.reproduced,
        ceiling(chosen, Held::Validation),
        f.confirmed[0].tally(Held::Calibration).reproduced,
        f.confirmed[0].tally(Held::Validation).reproduced,
    )?;
    if !f.revisited.is_empty() {
        writeln!(
            w,
            "Held-out claims {} re-measure a configuration that calibration claims also \
             measure (15 robots, 56 goals): on the same trials, they are not wholly independent \
             of the choice.\n",
            f.revisited
                .iter()
                .map(u32::to_string)
                .collect::<Vec<_>>()
                .join(", ")
        )?;
    }
    Ok(())
}

/// A set's ceiling at the stage's trials, family-wise by the strict rule: "5.3".
fn ceiling(s: &Scored, held: Held) -> String {
    s.odds_of(held)
        .and_then(|o| o.ceiling_here.as_ref())
        .map_or("–".to_string(), |c| format!("{:.1}", c.expected().1))
}

/// A set's log-likelihood at the thesis's design and the claims it would reproduce on
/// average: "−14.2 (4.1)".
fn likelihood(s: &Scored, held: Held) -> String {
    s.odds_of(held)
        .and_then(|o| o.power.as_ref())
        .map_or("–".to_string(), |p| {
            format!("{:.1} ({:.1})", p.log_likelihood(), p.expected().0)
        })
}

/// What the search gives without the counter prior, and whether any reading reproduces
/// most claims.
fn notes(w: &mut String, f: &Findings<'_>) -> fmt::Result {
    let (calibration, validation) = sets(f.claims);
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
    // The counter prior is a remedy beyond the thesis, not a reading of it: say what the
    // search gives without it.
    let thesis_own = ranked(f.screened)
        .into_iter()
        .map(|i| &f.screened[i])
        .find(|s| s.reading.value("counter_prior") == "0");
    if let Some(s) = thesis_own {
        writeln!(
            w,
            "`counter_prior` is beyond the thesis, whose counters are \"initially set to 0\" \
             (§3.3.5). The best screened reading that keeps them at 0 is {} ({}): {} of the \
             calibration claims.\n",
            s.reading.name,
            s.reading.describe(),
            tally_text(s.tally(Held::Calibration))
        )?;
    }
    if best_cal * 2 <= calibration || best_val * 2 <= validation {
        writeln!(
            w,
            "No confirmed reading reproduces most claims of both sets: the most any reproduces \
             is {best_cal} of {calibration} calibration and {best_val} of {validation} held out. \
             Those maxima are picked after seeing the held-out claims, so they describe the \
             readings tried, not a result; the result is the chosen reading's above.\n"
        )?;
    }
    Ok(())
}

/// Which claims hold under every confirmed reading, none, or some, and what separates them.
fn robustness(w: &mut String, f: &Findings<'_>) -> fmt::Result {
    writeln!(
        w,
        "### Robustness across the {} confirmed readings\n",
        f.confirmed.len()
    )?;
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
    writeln!(
        w,
        "- Reproduced under every confirmed reading: {}.",
        list(&all)
    )?;
    writeln!(w, "- Reproduced under none: {}.", list(&none))?;
    writeln!(w, "- Reproduced under some:")?;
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
        writeln!(
            w,
            "  - claim {} ({}): under {}; {by}.",
            r.claim,
            r.held,
            r.holds_under.join(", ")
        )?;
    }
    Ok(())
}

/// Every screened run with its tally.
fn screening(w: &mut String, f: &Findings<'_>) -> fmt::Result {
    writeln!(w, "\n### The screening\n")?;
    writeln!(
        w,
        "| run | rank | options off the literal reading | calibration | ceiling | likelihood \
         (expected) | censored trials |"
    )?;
    writeln!(w, "|---|---:|---|---|---:|---:|---:|")?;
    let order = ranked(f.screened);
    for (i, s) in f.screened.iter().enumerate() {
        let rank = order.iter().position(|&j| j == i).map_or(0, |r| r + 1);
        writeln!(
            w,
            "| {} | {rank} | {} | {} | {} | {} | {} |",
            s.reading.name,
            s.reading.describe(),
            tally_text(s.tally(Held::Calibration)),
            ceiling(s, Held::Calibration),
            likelihood(s, Held::Calibration),
            s.censored
        )?;
    }
    Ok(())
}

/// For each calibration claim, the two clearest main effects.
fn main_effects(w: &mut String, f: &Findings<'_>) -> fmt::Result {
    writeln!(w, "\n### Main effects in the screening\n")?;
    let missing = without_effects(f.screened, f.claims);
    if !missing.is_empty() {
        let ids: Vec<String> = missing.iter().map(u32::to_string).collect();
        writeln!(
            w,
            "For claims {} some runs have no statistic (every trial of one of their points \
             censored): their effects are over the other runs, no longer a balanced design, \
             and only approximate (`effects.csv` gives each effect's runs).\n",
            ids.join(", ")
        )?;
    }
    writeln!(
        w,
        "Each option's effect on each calibration claim's statistic (the mean over its checks of \
         the estimate on the claim's side, in units of the claim's δ; positive is towards the \
         claim), high level minus low, with a 95% interval; `effects.csv` has them all. For \
         each claim, the two largest whose interval excludes 0:\n"
    )?;
    writeln!(w, "| claim | option | low → high | effect | 95% interval |")?;
    writeln!(w, "|---:|---|---|---:|---|")?;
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
            writeln!(
                w,
                "| {} | {} | {} → {} | {:+.2} | [{:+.2}, {:+.2}] |",
                e.claim, e.option, e.low, e.high, e.effect, e.ci_low, e.ci_high
            )?;
        }
    }
    Ok(())
}

/// The options the screening varied, at their levels, and every option there is.
fn options(w: &mut String) -> fmt::Result {
    writeln!(
        w,
        "\nOptions, and the values the screening gave them: `{}` {}; {}.",
        SCREENED_M.0,
        SCREENED_M.1.join(" | "),
        SCREENED
            .iter()
            .map(|(o, l, h)| format!("`{o}` {l} | {h}"))
            .collect::<Vec<_>>()
            .join("; ")
    )?;
    writeln!(
        w,
        "Every option of docs/MODEL.md: {}.",
        CHOICES
            .iter()
            .map(|c| format!("`{}`", c.option))
            .collect::<Vec<_>>()
            .join(", ")
    )?;
    Ok(())
}

fn list(ids: &[String]) -> String {
    if ids.is_empty() {
        "none".to_string()
    } else {
        ids.join(", ")
    }
}
