//! docs/MODEL.md, "Long missions under overheard credit", held to the mission it was
//! traced on: Experiment 2 (§4.2.1: 15 robots, 56 goals) at k = 2 under overheard
//! credit, seed 1, where robot 13 finishes 45,711 steps after everyone else.

use cooplearn::model::mission::{Mission, MissionConfig};
use cooplearn::model::policy::{Credit, Policy, K};
use cooplearn::model::record::{Event, Recording};
use cooplearn::model::testbed::Testbed;

/// §3.3.5's rule under overheard credit: every robot's counter of robot i is i's
/// answer count, so k·a_13 below every peer's mean refuses robot 13 team-wide; once
/// the others have finished nobody asks, the counts freeze, and robot 13 searches
/// alone, every RGC refused and none answered.
#[test]
fn overheard_credit_locks_the_last_robot_out_for_good() {
    let t = Testbed::kirke1998();
    let c = MissionConfig {
        policy: Policy::Local { k: K::Finite(2.0) },
        credit: Credit::Overheard,
        ..MissionConfig::default()
    };
    let mission = Mission::recorded(&t, c, 1, Recording::new(false)).unwrap();
    let (result, recording) = mission.run_recorded();
    assert_eq!(result.mission_time, Some(112_900));
    let finished: Vec<u64> = result
        .robots
        .iter()
        .map(|r| r.finished_at.unwrap())
        .collect();
    let others = (0..15)
        .filter(|&r| r != 13)
        .map(|r| finished[r])
        .max()
        .unwrap();
    assert_eq!((finished[13], others), (112_900, 67_189));

    // Every counter c[j][i] holds i's answers so far, whoever j is: one count per
    // robot, the team's.
    let mut answers = [0u32; 15];
    for &(_, e) in recording.events() {
        match e {
            Event::RRgc {
                robot, first: true, ..
            } => answers[robot] += 1,
            Event::Counter { peer, credits, .. } => assert_eq!(credits, answers[peer]),
            _ => {}
        }
    }
    let a: Vec<f64> = result
        .robots
        .iter()
        .map(|r| r.tally.rgc_answered as f64)
        .collect();
    assert_eq!(a[13], 323.0);
    let total: f64 = a.iter().sum();
    for j in (0..15).filter(|&j| j != 13) {
        // k·c[j][13] < E(c[j][·]): every peer refuses robot 13 at the end.
        assert!(
            2.0 * a[13] < (total - a[j]) / 14.0,
            "robot {j} would answer"
        );
    }

    // Robot 13 alone: every RGC it sends is refused, none answered.
    let (mut rgcs, mut refused) = (0, std::collections::BTreeSet::new());
    for &(step, e) in recording.events().iter().filter(|(s, _)| *s > others) {
        match e {
            Event::Rgc { robot: 13, .. } => rgcs += 1,
            Event::Refuse { to: 13, .. } => {
                refused.insert(step);
            }
            Event::RRgc { to, .. } | Event::Sas { to, .. } => assert_ne!(to, 13, "step {step}"),
            _ => {}
        }
    }
    assert!(rgcs > 250, "robot 13 asked {rgcs} times alone");
    assert_eq!(
        refused.len(),
        rgcs,
        "every lone RGC met a holder that refused"
    );
}
