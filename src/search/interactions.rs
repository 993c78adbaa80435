//! The search's follow-up (issue 20 item 5): seven options in a 64-run half fraction of resolution VI, so that each two-factor interaction on each calibration claim is measured clear of every main effect and of every other interaction, which the screening's resolution IV cannot do.
//!
//! The screening's 32 runs alias each two-factor interaction with seven others, and one
//! of them decides: with counter prior 1 own credit reproduces 9 of 10 Experiment-2 cells
//! and overheard credit 5, and with prior 0 the credit effect turns round. The follow-up
//! takes the options the screening and the one-at-a-time table found acting on the
//! counters and the exchange, and M, each at its screening levels (M at 150, the
//! thesis's, and 300), on the thesis's own testbed, and scores every run on the
//! calibration claims only, as the screening does; it chooses nothing.

use super::choices::{Reading, SCREENED, SCREENED_M};
use super::design::Design;
use super::scoring::{calibration, contrast, run_statistics, Effect, Scored};
use crate::analysis::claims::ClaimSet;
use crate::experiments::tables::{series_means_row, FigureRow};
use crate::experiments::Param;

/// The follow-up's options, low level (the literal reading's) first.
pub const FOLLOWED: [(&str, &str, &str); 7] = [
    screened(Param::Credit.name()),
    screened(Param::CreditFor.name()),
    screened(Param::CounterPrior.name()),
    screened(Param::RgcGoal.name()),
    screened(Param::RgcWhen.name()),
    screened(Param::Regenerate.name()),
    (SCREENED_M.0, SCREENED_M.1[0], SCREENED_M.1[2]),
];

/// The screening's two levels of `option`, found at compile time.
const fn screened(option: &str) -> (&'static str, &'static str, &'static str) {
    let mut i = 0;
    while i < SCREENED.len() {
        if same(SCREENED[i].0, option) {
            return SCREENED[i];
        }
        i += 1;
    }
    panic!("a followed option must be screened");
}

const fn same(a: &str, b: &str) -> bool {
    let (a, b) = (a.as_bytes(), b.as_bytes());
    if a.len() != b.len() {
        return false;
    }
    let mut i = 0;
    while i < a.len() {
        if a[i] != b[i] {
            return false;
        }
        i += 1;
    }
    true
}

/// The follow-up's design: [`FOLLOWED`] in 64 runs.
pub fn design() -> Design {
    Design::half_fraction(FOLLOWED.len()).expect("seven factors make a half fraction")
}

/// The follow-up's runs, each a reading: `f01` (every option literal) to `f64`.
pub fn readings(design: &Design) -> Vec<Reading> {
    (0..design.runs())
        .map(|run| {
            let values: Vec<(&str, &str)> = FOLLOWED
                .iter()
                .enumerate()
                .map(|(f, &(o, low, high))| (o, if design.high(run, f) { high } else { low }))
                .collect();
            Reading::new(format!("f{:02}", run + 1), &values)
        })
        .collect()
}

/// Every pair of the follow-up's options, by index, each once.
fn pairs() -> impl Iterator<Item = (usize, usize)> {
    (0..FOLLOWED.len()).flat_map(|i| (i + 1..FOLLOWED.len()).map(move |j| (i, j)))
}

/// An interaction's name in `interactions.csv`: `credit×counter_prior`.
fn pair_name(i: usize, j: usize) -> String {
    format!("{}×{}", FOLLOWED[i].0, FOLLOWED[j].0)
}

/// The two levels of an interaction's contrast: the runs whose two options are at the
/// same level (both low or both high) against those where they differ.
pub const UNLIKE: &str = "unlike";
pub const ALIKE: &str = "alike";

/// Every main effect and two-factor interaction of the follow-up on every calibration
/// claim's statistic, with 95% intervals: `interactions.csv`'s rows. An interaction's
/// effect is the mean over the runs where its two options are alike less the mean where
/// they are unlike, the usual estimate (half the change in one option's effect when the
/// other goes from low to high).
pub fn effects(design: &Design, runs: &[Scored], claims: &ClaimSet) -> Vec<Effect> {
    let mut effects = Vec::new();
    for c in calibration(claims) {
        let stats = run_statistics(runs, c.id);
        let mut push = |option: String, low, high, hi: &dyn Fn(usize) -> bool| {
            if let Some(e) = contrast(&stats, hi, &|r| !hi(r)) {
                effects.push(Effect::new((option, low, high), c.id, e, stats.len()));
            }
        };
        for (f, &(option, low, high)) in FOLLOWED.iter().enumerate() {
            push(option.to_string(), low, high, &|r| design.high(r, f));
        }
        for (i, j) in pairs() {
            push(pair_name(i, j), UNLIKE, ALIKE, &|r| {
                design.high(r, i) == design.high(r, j)
            });
        }
    }
    effects
}

/// The picture of the interaction of options `i` and `j` on `claim`, as figure
/// `id`'s table: one series per level of `i`, x 0 and 1 for `j`'s low and high level,
/// each point the mean statistic over the runs at those levels with its 95% t interval
/// over them. Parallel lines are no interaction; crossing ones are the screening's blind
/// spot.
pub fn picture_rows(
    id: &str,
    (design, runs): (&Design, &[Scored]),
    claim: u32,
    (i, j): (usize, usize),
) -> Vec<FigureRow> {
    let stats = run_statistics(runs, claim);
    let metric = format!("statistic of claim {claim}");
    let mut rows = Vec::new();
    for a in [false, true] {
        let level = if a { FOLLOWED[i].2 } else { FOLLOWED[i].1 };
        for b in [false, true] {
            let at: Vec<f64> = stats
                .iter()
                .filter(|(r, _, _)| design.high(*r, i) == a && design.high(*r, j) == b)
                .map(|&(_, v, _)| v)
                .collect();
            rows.push(series_means_row(
                (id, 0.95),
                (FOLLOWED[j].0, u8::from(b).to_string()),
                (&metric, format!("{}={level}", FOLLOWED[i].0)),
                &at,
            ));
        }
    }
    rows
}

/// The x axis of an interaction's picture: option `j`'s two levels as 0 and 1.
pub fn x_label(j: usize) -> String {
    format!(
        "{} (0: {}, 1: {})",
        FOLLOWED[j].0, FOLLOWED[j].1, FOLLOWED[j].2
    )
}

/// The pairs to draw: credit × counter prior (the interaction the screening could not
/// see), and the interaction of largest |effect| against its standard error on any
/// claim, with the claim each is drawn for (the one where it is largest).
pub fn to_draw(effects: &[Effect]) -> Vec<(u32, (usize, usize))> {
    let pair_of = |name: &str| pairs().find(|&(i, j)| pair_name(i, j) == name);
    let strength = |e: &Effect| {
        let se = (e.ci_high - e.ci_low) / 2.0;
        if se > 0.0 {
            e.effect.abs() / se
        } else {
            e.effect.abs()
        }
    };
    let strongest = |name: Option<&str>| {
        effects
            .iter()
            .filter(|e| e.high == ALIKE && name.is_none_or(|n| e.option == n))
            .max_by(|a, b| strength(a).total_cmp(&strength(b)))
    };
    let credit_prior = format!("{}×{}", Param::Credit.name(), Param::CounterPrior.name());
    let mut out = Vec::new();
    for e in [strongest(Some(&credit_prior)), strongest(None)]
        .into_iter()
        .flatten()
    {
        if let Some(pair) = pair_of(&e.option) {
            if !out.contains(&(e.claim, pair)) {
                out.push((e.claim, pair));
            }
        }
    }
    out
}

/// The follow-up's paragraph of READINGS.md: what it ran, how many of its interactions'
/// intervals exclude 0 on how many claims, and the largest of them.
pub fn text(effects: &[Effect], trials: u32, drawn: &[String]) -> String {
    let interactions: Vec<&Effect> = effects.iter().filter(|e| e.high == ALIKE).collect();
    let clear = |e: &&Effect| e.ci_low > 0.0 || e.ci_high < 0.0;
    let mut strong: Vec<&Effect> = interactions.iter().copied().filter(clear).collect();
    strong.sort_by(|a, b| b.effect.abs().total_cmp(&a.effect.abs()));
    let mut w = format!(
        "\n## The follow-up: two-factor interactions\n\nThe screening's resolution IV aliases \
         each two-factor interaction with others, so it cannot say whether one option's \
         effect depends on another's level. `readings --interactions` ran a 64-run half \
         fraction of resolution VI on {} (each at its screening levels, the literal one \
         low; M at 150 and 300) on Experiments 1 and 2 at {trials} trials a point, on the \
         thesis's testbed, scored on the calibration claims only; it chooses nothing. \
         `interactions.csv` has every main effect and two-factor interaction on each \
         claim's statistic (the same statistic as `effects.csv`), with 95% intervals; an \
         interaction's effect is the mean over the runs where its two options are alike \
         less the mean where they are unlike.\n\n{} of {} interactions (21 pairs × the \
         claims with a statistic) have intervals that exclude 0, against about {:.0} a \
         world without interactions would give at 95%.",
        FOLLOWED
            .iter()
            .map(|f| format!("`{}`", f.0))
            .collect::<Vec<_>>()
            .join(", "),
        strong.len(),
        interactions.len(),
        0.05 * interactions.len() as f64,
    );
    if !strong.is_empty() {
        w.push_str(
            " The largest:\n\n| claim | interaction | effect | 95% interval |\n|---|---|---|---|\n",
        );
        for e in strong.iter().take(8) {
            w.push_str(&format!(
                "| {} | {} | {:+.3} | [{:+.3}, {:+.3}] |\n",
                e.claim, e.option, e.effect, e.ci_low, e.ci_high
            ));
        }
    } else {
        w.push('\n');
    }
    if !drawn.is_empty() {
        w.push_str(&format!("\nDrawn: {}.\n", drawn.join(", ")));
    }
    w
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::search::scoring::tests::scored as run;

    /// A planted credit × counter-prior interaction and an M main effect come back
    /// exactly, and every other effect and interaction is 0: the design keeps them apart.
    #[test]
    fn planted_interactions_come_back_alone() {
        let d = design();
        assert_eq!(d.runs(), 64);
        let claims = ClaimSet::thesis();
        let target = calibration(&claims).next().unwrap().id;
        assert_eq!(
            (FOLLOWED[0].0, FOLLOWED[2].0, FOLLOWED[6].0),
            ("credit", "counter_prior", "chunk_limit")
        );
        let runs: Vec<Scored> = (0..d.runs())
            .map(|r| {
                let alike = d.high(r, 0) == d.high(r, 2);
                let s = 1.0 + if alike { 1.5 } else { -1.5 } + if d.high(r, 6) { 2.0 } else { 0.0 };
                run(target, s)
            })
            .collect();
        let effects = effects(&d, &runs, &claims);
        assert_eq!(effects.len(), 7 + 21);
        for e in &effects {
            let want = match e.option.as_str() {
                "credit×counter_prior" => 3.0,
                "chunk_limit" => 2.0,
                _ => 0.0,
            };
            assert!(
                (e.effect - want).abs() < 1e-12,
                "{}: {}",
                e.option,
                e.effect
            );
            assert_eq!(e.runs, 64);
        }
        assert_eq!(to_draw(&effects), [(target, (0, 2))]);
        let rows = picture_rows("I1", (&d, &runs), target, (0, 2));
        let got: Vec<(&str, &str, usize, Option<f64>)> = rows
            .iter()
            .map(|r| (r.series.as_str(), r.x.as_str(), r.n, r.mean))
            .collect();
        // Alike cells are high by the plant, unlike low; M is balanced in each.
        assert_eq!(
            got,
            [
                ("credit=own", "0", 16, Some(3.5)),
                ("credit=own", "1", 16, Some(0.5)),
                ("credit=overheard", "0", 16, Some(0.5)),
                ("credit=overheard", "1", 16, Some(3.5)),
            ]
        );
        assert_eq!(x_label(2), "counter_prior (0: 0, 1: 1)");
    }

    /// The readings are the design's runs: f01 is the literal reading, and each option
    /// takes its two levels in half the runs.
    #[test]
    fn the_runs_are_readings_of_the_seven_options() {
        let d = design();
        let r = readings(&d);
        assert_eq!(r.len(), 64);
        assert_eq!(r[0].set, Reading::literal().set);
        assert_eq!(r[0].name, "f01");
        for &(o, _, high) in &FOLLOWED {
            assert_eq!(r.iter().filter(|x| x.value(o) == high).count(), 32, "{o}");
        }
    }
}
