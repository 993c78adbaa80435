//! A mission in a world that changes under the robots (§2, §5.1: "the world is constantly changing"; issue 22 item 4): each change applied once, at its step, between two runs of the ordinary step loop, so a mission without changes runs the loop it ran before.
//!
//! At a change's step, before any robot acts in it, the mission's testbed becomes the
//! change's stage ([`World`]); a robot standing in a new obstacle is moved to the
//! nearest free cell ([`Testbed::nearest_free`]), keeping its heading and its memory. A
//! route learnt through the changed cells then fails as any wrong route does: the robot
//! senses the new cells, so the replayed SAP mismatches (docs/MODEL.md, "Worlds that
//! change").

use crate::model::record::{Event, Recorder};
use crate::model::testbed::{Stage, Testbed, World};

use super::Mission;

/// The changes still to come in a running mission.
#[derive(Clone, Debug)]
pub(super) struct Changing<'t> {
    stages: &'t [Stage],
    next: usize,
}

impl<'t, R: Recorder> Mission<'t, R> {
    /// Gives the mission a world that changes, before its first step. The world must
    /// have been built for the mission's testbed ([`World::new`]).
    pub fn set_world(&mut self, world: &'t World) {
        self.changing = (!world.stages().is_empty()).then_some(Changing {
            stages: world.stages(),
            next: 0,
        });
    }

    /// The step of the next change, if one is still to come.
    fn next_change(&self) -> Option<u64> {
        let c = self.changing.as_ref()?;
        c.stages.get(c.next).map(|s| s.step)
    }

    /// Steps until the mission is over or has taken `limit` steps, applying each change
    /// when the step before it has been taken: the ordinary loop runs between changes.
    pub(super) fn run_changing_until(&mut self, limit: u64) {
        while let Some(step) = self.next_change().filter(|&s| s <= limit) {
            self.run_until(step - 1);
            if self.is_over() {
                return;
            }
            self.apply_change();
        }
        self.run_until(limit);
    }

    /// Steps until the mission is over or has taken `limit` steps, through the changes
    /// of its world if it has any.
    pub(super) fn run_through(&mut self, limit: u64) {
        if self.changing.is_some() {
            self.run_changing_until(limit);
        } else {
            self.run_until(limit);
        }
    }

    /// Applies the change due at the coming step, if one is: for [`Mission::step`].
    pub(super) fn apply_due_change(&mut self) {
        if self.next_change() == Some(self.time + 1) {
            self.apply_change();
        }
    }

    /// The next change happens now: the testbed becomes its stage, and each robot in a
    /// cell that is no longer free moves to the nearest free one.
    fn apply_change(&mut self) {
        let c = self.changing.as_mut().expect("a change to apply");
        let stage: &'t Stage = &c.stages[c.next];
        c.next += 1;
        let index = c.next;
        self.testbed = &stage.testbed;
        let testbed: &Testbed = self.testbed;
        self.tell(|_| Event::Change {
            robot: 0,
            stage: index,
        });
        for r in 0..self.team.len() {
            let m = &mut self.team[r];
            if !testbed.cell(m.pose.cell).is_free() {
                if let Some(free) = testbed.nearest_free(m.pose.cell) {
                    m.pose.cell = free;
                    let (x, y) = testbed.coords(free);
                    self.tell(|_| Event::Displace { robot: r, x, y });
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::tests::{config, corridor, pose, red, route_b_to_a, FACING_B};
    use super::super::{Mission, MissionConfig};
    use crate::model::policy::{Policy, K};
    use crate::model::record::{Event, Recording};
    use crate::model::testbed::{Change, Changes, Heading, Rect, Testbed, World};

    /// A world whose cells in `rect` become obstacles at `step`.
    fn wall_at(t: &Testbed, step: u64, rect: Rect) -> World {
        let c = Change {
            step,
            obstacle: vec![rect],
            free: vec![],
        };
        World::new(t, &Changes(vec![c]), 100_000).unwrap()
    }

    const CELL_3_3: Rect = Rect {
        x: 3,
        y: 3,
        width: 1,
        height: 1,
    };

    /// A change at step S holds from step S on, not from S - 1, by the run loop and by
    /// single steps alike.
    #[test]
    fn a_cell_becomes_an_obstacle_at_exactly_its_step() {
        let t = corridor();
        let world = wall_at(&t, 7, CELL_3_3);
        let at = t.index(3, 3);
        let mut run = Mission::new(&t, config(1, 1, Policy::NoSharing), 5).unwrap();
        run.set_world(&world);
        run.run_through(6);
        assert_eq!(run.time(), 6);
        assert!(run.testbed().cell(at).is_free(), "free through step 6");
        run.run_through(7);
        assert!(!run.testbed().cell(at).is_free(), "an obstacle in step 7");
        let mut stepped = Mission::new(&t, config(1, 1, Policy::NoSharing), 5).unwrap();
        stepped.set_world(&world);
        for _ in 0..6 {
            stepped.step();
        }
        assert!(stepped.testbed().cell(at).is_free());
        stepped.step();
        assert!(!stepped.testbed().cell(at).is_free());
        assert_eq!(stepped.team()[0].pose(), run.team()[0].pose());
    }

    /// A robot inside a new obstacle moves to the nearest free cell, keeping its
    /// heading: above it before beside it, then the left before the right.
    #[test]
    fn a_buried_robot_moves_to_the_nearest_free_cell() {
        let t = corridor();
        for (rect, to) in [
            (CELL_3_3, (3, 2)),
            (
                Rect {
                    x: 3,
                    y: 2,
                    width: 1,
                    height: 2,
                },
                (2, 3),
            ),
        ] {
            let world = wall_at(&t, 1, rect);
            let mut m = Mission::new(&t, config(1, 1, Policy::NoSharing), 5).unwrap();
            m.set_world(&world);
            m.place(0, pose(&t, (3, 3, Heading::East)));
            m.apply_due_change();
            assert_eq!(
                m.team()[0].pose(),
                pose(&t, (to.0, to.1, Heading::East)),
                "{rect:?}"
            );
        }
    }

    /// A route learnt before the change replays until it senses a changed cell, then
    /// mismatches, as a wrong route does; in the unchanged world it replays to its tail.
    #[test]
    fn a_route_through_the_change_mismatches_afterwards() {
        let t = corridor();
        let world = wall_at(&t, 3, CELL_3_3);
        let replay = |world: Option<&World>| {
            let mut m = Mission::new(&t, config(2, 1, Policy::NoSharing), 5).unwrap();
            if let Some(w) = world {
                m.set_world(w);
            }
            m.place(0, pose(&t, FACING_B));
            m.learn(0, route_b_to_a(&t));
            m.arrive(0, red(&t, 'B'));
            for _ in 0..4 {
                m.step();
            }
            m.team()[0].memory().mismatches()
        };
        assert_eq!(replay(None), 0, "B→A replays in the world it was learnt in");
        assert_eq!(
            replay(Some(&world)),
            1,
            "the fourth SAP senses the new obstacle"
        );
    }

    /// With no change a mission is the same, event for event and action for action; and
    /// a change that changes no cell leaves it so too, though its loop runs in two parts.
    #[test]
    fn no_change_is_the_same_mission() {
        let t = Testbed::kirke1998();
        let c = MissionConfig {
            goals: 16,
            policy: Policy::Local { k: K::Finite(0.5) },
            ..MissionConfig::default()
        };
        let run = |world: Option<&World>| {
            let mut m = Mission::recorded(&t, c, 4, Recording::new(true)).unwrap();
            if let Some(w) = world {
                m.set_world(w);
            }
            m.run_recorded()
        };
        let (plain, rec) = run(None);
        let empty = World::new(&t, &Changes::default(), c.max_steps).unwrap();
        let border = Rect {
            x: 0,
            y: 0,
            width: 5,
            height: 1,
        };
        let nothing = wall_at(&t, 2_000, border);
        for (world, told) in [(&empty, 0), (&nothing, 1)] {
            let (result, again) = run(Some(world));
            assert_eq!(result, plain);
            // The mission tells each change it applies, and nothing else differs.
            type Told<'a> = Vec<&'a (u64, Event)>;
            let (changes, events): (Told, Told) = again
                .events()
                .iter()
                .partition(|(_, e)| matches!(e, Event::Change { .. }));
            assert_eq!(changes.len(), told);
            assert_eq!(events, rec.events().iter().collect::<Vec<_>>());
            assert_eq!(again.actions(), rec.actions());
        }
        assert!(
            plain.steps_run > 2_000,
            "the change falls inside the mission"
        );
    }

    /// A sampled mission goes through the changes as a plain run does, so a sweep's
    /// `--series-every` leaves its trials as they were.
    #[test]
    fn a_sampled_mission_changes_as_a_run_does() {
        let t = Testbed::kirke1998();
        let c = MissionConfig {
            goals: 16,
            policy: Policy::Local { k: K::Finite(0.5) },
            ..MissionConfig::default()
        };
        let wall = Rect {
            x: 47,
            y: 4,
            width: 1,
            height: 28,
        };
        let world = wall_at(&t, 3_000, wall);
        let mut plain = Mission::new(&t, c, 4).unwrap();
        plain.set_world(&world);
        let mut sampled = Mission::new(&t, c, 4).unwrap();
        sampled.set_world(&world);
        let mut rows = 0;
        let result = sampled.run_sampled(1_000, |s| rows += s.len());
        assert_eq!(result, plain.run());
        assert!(rows > 0);
        let unchanged = Mission::new(&t, c, 4).unwrap().run();
        assert_ne!(result, unchanged, "the wall changes the mission");
    }
}
