//! The section "Which reading reproduces the thesis?" (READINGS.md): what the search tried, what it chose on the calibration claims, how the chosen readings did on the held-out ones, and what the screening says of each option.

use std::fmt::{self, Write as _};

use super::choices::{CHOICES, SCREENED, SCREENED_M};
use super::design::Design;
use super::scoring::{ranked, tally_text, without_effects, Effect, Held, Robustness, Scored};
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
    writeln!(
        w,
        "| reading | options off the literal reading | calibration | held out | censored trials |"
    )?;
    writeln!(w, "|---|---|---|---|---:|")?;
    for s in f.confirmed {
        writeln!(
            w,
            "| {} | {} | {} | {} | {} |",
            s.reading.name,
            s.reading.describe(),
            tally_text(s.tally(Held::Calibration)),
            tally_text(s.tally(Held::Validation)),
            s.censored
        )?;
    }
    writeln!(w)?;
    notes(w, f)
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
            "No confirmed reading reproduces most claims of both sets (best: {best_cal} of \
             {calibration} calibration, {best_val} of {validation} held out). That is a finding: \
             no combination of the documented readings tried here reproduces most of chapter 4.\n"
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
        "| run | options off the literal reading | calibration | censored trials |"
    )?;
    writeln!(w, "|---|---|---|---:|")?;
    for s in f.screened {
        writeln!(
            w,
            "| {} | {} | {} | {} |",
            s.reading.name,
            s.reading.describe(),
            tally_text(s.tally(Held::Calibration)),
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
