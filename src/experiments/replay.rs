//! Replaying the trials of a result folder: a row of `trials.csv` run again with its exact configuration, testbed and seed, and every measure compared with the row.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use crate::experiments::faults::run_point;
use crate::experiments::run_error::RunError;
use crate::experiments::trials::TrialRecord;
use crate::experiments::{Point, Seeding};
use crate::model::mission::MissionResult;
use crate::model::testbed::Testbed;

/// A field whose value in the row is not what the replay gives.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Difference {
    /// The column of `trials.csv`.
    pub field: String,
    pub row: String,
    pub replay: String,
}

/// One row run again.
#[derive(Clone, Debug)]
pub struct Replayed {
    pub point: Point,
    pub seed: u64,
    pub result: MissionResult,
    /// Empty when the replay agrees with the row in every field.
    pub differences: Vec<Difference>,
}

/// The fields of a record as `trials.csv` writes them, by column.
fn fields(r: &TrialRecord) -> Vec<(String, String)> {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.serialize(r).expect("records serialise");
    let bytes = w.into_inner().expect("writes to memory");
    let mut rd = csv::Reader::from_reader(bytes.as_slice());
    let header = rd.headers().expect("a header").clone();
    let row = rd.records().next().expect("one row").expect("valid csv");
    header
        .iter()
        .zip(row.iter())
        .map(|(h, v)| (h.to_string(), v.to_string()))
        .collect()
}

/// The fields in which `row` and `replay` differ, as `trials.csv` would write them.
pub fn differences(row: &TrialRecord, replay: &TrialRecord) -> Vec<Difference> {
    fields(row)
        .into_iter()
        .zip(fields(replay))
        .filter(|((_, a), (_, b))| a != b)
        .map(|((field, row), (_, replay))| Difference { field, row, replay })
        .collect()
}

/// Runs the trial of `row` again on `testbed` and compares it with the row. With the
/// folder's base seed, the row's seed is checked too: it must be the one its plan
/// gives the trial, or the row is not the trial it claims to be.
pub fn replay(
    row: &TrialRecord,
    testbed: &Testbed,
    base_seed: Option<(u64, Seeding)>,
) -> Result<Replayed, RunError> {
    let point = row.point();
    let result = run_point(testbed, &point, row.seed)?;
    let mut differences = Vec::new();
    if let Some((base, seeding)) = base_seed {
        let seed = seeding.trial_seed(base, &point, row.trial);
        if seed != row.seed {
            differences.push(Difference {
                field: "seed".to_string(),
                row: row.seed.to_string(),
                replay: format!("{seed} (the plan's seed of trial {})", row.trial),
            });
        }
    }
    differences.extend(self::differences(
        row,
        &TrialRecord::new(&point, row.trial, row.seed, &result),
    ));
    Ok(Replayed {
        point,
        seed: row.seed,
        result,
        differences,
    })
}

/// `amount` distinct row indices of `rows` (all of them if fewer), chosen by `seed`
/// and sorted: the same sample for the same folder and seed, on any machine.
pub fn sample(rows: usize, amount: usize, seed: u64) -> Vec<usize> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut chosen = rand::seq::index::sample(&mut rng, rows, amount.min(rows)).into_vec();
    chosen.sort_unstable();
    chosen
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::mission::{Mission, MissionConfig};

    fn trial() -> (Testbed, TrialRecord) {
        let testbed = Testbed::kirke1998();
        let point = Point {
            testbed: testbed.name().to_string(),
            testbed_hash: testbed.content_hash_hex(),
            robots: 3,
            goals: 8,
            sharing: true,
            policy: crate::model::policy::PolicyKind::Local,
            k: Some(crate::model::policy::K::Finite(2.0)),
            tau: None,
            credit: None,
            goal_order: crate::model::mission::GoalOrder::Same,
            chunk_limit: MissionConfig::default().chunk_limit,
            max_steps: 400_000,
            ..Point::unset()
        }
        .normalised();
        let seed = crate::experiments::trial_seed(7, &point, 1);
        let result = Mission::new(&testbed, point.config(), seed).unwrap().run();
        (testbed, TrialRecord::new(&point, 1, seed, &result))
    }

    #[test]
    fn a_true_row_replays_to_itself() {
        let (testbed, row) = trial();
        let r = replay(&row, &testbed, Some((7, Seeding::Configuration))).unwrap();
        assert_eq!(r.differences, []);
        assert_eq!(r.seed, row.seed);
    }

    #[test]
    fn an_altered_row_is_caught_field_by_field() {
        let (testbed, row) = trial();
        let altered = TrialRecord {
            robot_steps: row.robot_steps + 1,
            rgc: row.rgc + 5,
            ..row.clone()
        };
        let r = replay(&altered, &testbed, Some((7, Seeding::Configuration))).unwrap();
        let fields: Vec<&str> = r.differences.iter().map(|d| d.field.as_str()).collect();
        assert_eq!(fields, ["robot_steps", "rgc"]);
        assert_eq!(r.differences[0].row, (row.robot_steps + 1).to_string());
        assert_eq!(r.differences[0].replay, row.robot_steps.to_string());
        // A row under another base seed is not its plan's trial.
        let r = replay(&row, &testbed, Some((8, Seeding::Configuration))).unwrap();
        assert_eq!(r.differences[0].field, "seed");
    }

    #[test]
    fn samples_are_distinct_sorted_and_fixed_by_seed() {
        let s = sample(100, 20, 1);
        assert_eq!(s.len(), 20);
        assert!(s.windows(2).all(|w| w[0] < w[1]), "{s:?}");
        assert!(s.iter().all(|&i| i < 100));
        assert_eq!(s, sample(100, 20, 1));
        assert_ne!(s, sample(100, 20, 2));
        assert_eq!(sample(5, 20, 1), [0, 1, 2, 3, 4]);
    }
}
