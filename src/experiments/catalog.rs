//! The experiments built into the program: the thesis's four and the sweeps beyond it, as the spec files in `experiments/`.

/// An experiment built into the program: its name (also its command), its spec, and what
/// it is (a command's help).
#[derive(Clone, Copy, Debug)]
pub struct BuiltIn {
    pub name: &'static str,
    pub spec: &'static str,
    /// One sentence: which experiment, where in the thesis, what it compares.
    pub about: &'static str,
}

/// The thesis's four experiments, built into the program (the files in `experiments/`),
/// each a command of its own.
pub const BUILT_IN: [BuiltIn; 4] = [
    BuiltIn {
        name: "dilemma",
        spec: include_str!("../../experiments/dilemma.json"),
        about: "Experiment 1 (§4.2): no sharing vs plain sharing, 8 to 56 goals (Figures 1.1, 1.2)",
    },
    BuiltIn {
        name: "sweep-k",
        spec: include_str!("../../experiments/sweep-k.json"),
        about: "Experiment 2 (§4.2.1): k = 0, 0.5, ..., 4 against k = inf (Figures 1.3, 1.4)",
    },
    BuiltIn {
        name: "sweep-goals",
        spec: include_str!("../../experiments/sweep-goals.json"),
        about: "Experiment 3 (§4.2.3): 8 to 56 goals for k = 0.5, 2, 3.5 against k = inf \
                (Figures 1.5-1.10)",
    },
    BuiltIn {
        name: "sweep-population",
        spec: include_str!("../../experiments/sweep-population.json"),
        about: "Experiment 4 (§4.2.4): 3 to 15 robots for k = 0.5, 2, 3.5 against k = inf \
                (Figures 1.11, 1.12)",
    },
];

/// The sweeps that go beyond the thesis, built in for `reproduce`'s report: the policy
/// comparison (chapter 5's open questions), the sensitivity to open choices, and larger
/// teams on a larger testbed.
pub const EXTENSIONS: [BuiltIn; 10] = [
    BuiltIn {
        name: "policies",
        spec: include_str!("../../experiments/policies.json"),
        about: "The thesis's local rule against its global rules (§3.1) and a probabilistic \
                decision (§5.2), on Experiment 2",
    },
    BuiltIn {
        name: "sensitivity",
        spec: include_str!("../../experiments/sensitivity.json"),
        about: "The effects of k under choices the thesis leaves open: the chunk limit M and \
                the goal order",
    },
    BuiltIn {
        name: "large-teams",
        spec: include_str!("../../experiments/large-teams.json"),
        about: "The effects of k for teams of 15 to 60 on a testbed of four times the area",
    },
    BuiltIn {
        name: "global-goals",
        spec: include_str!("../../experiments/global-goals.json"),
        about: "The local approximation (§5.2): Experiment 3 under the global rules of §3.1, \
                against the local rule",
    },
    BuiltIn {
        name: "global-population",
        spec: include_str!("../../experiments/global-population.json"),
        about: "The local approximation (§5.2): Experiment 4 under the global rules of §3.1, \
                against the local rule",
    },
    BuiltIn {
        name: "subgoals",
        spec: include_str!("../../experiments/subgoals.json"),
        about: "The subgoal ratio (§5.2): the share of RGCs asking for a subgoal across k, \
                under each reading of which goal an RGC asks about",
    },
    BuiltIn {
        name: "directed",
        spec: include_str!("../../experiments/directed.json"),
        about: "Directed search (§5.2): Experiment 2's k sweep under random search and under \
                robots that see their goals at a distance and walk to them",
    },
    BuiltIn {
        name: "malfunction",
        spec: include_str!("../../experiments/malfunction.json"),
        about: "§5.2's utility alarm and downgrade: whether the peers' counters single out a \
                robot with a broken motor, transmitter, memory or sensor, how fast, and at what \
                false-alarm rate",
    },
    BuiltIn {
        name: "changing",
        spec: include_str!("../../experiments/changing.json"),
        about: "A world that changes under the robots (§1.2.2, §5.1) and §5.2's alarm: whether \
                a wall that breaks learnt routes raises false alarms, with and without downgrade",
    },
    BuiltIn {
        name: "rtc",
        spec: include_str!("../../experiments/rtc.json"),
        about: "Task co-operation (§5.2): robots hand each other goals by RTC, off, helpful or \
                hierarchy, and whether the leader's failure is survived",
    },
];

/// The built-in experiment named `name`.
pub fn find(name: &str) -> Option<&'static BuiltIn> {
    BUILT_IN
        .iter()
        .chain(EXTENSIONS.iter())
        .find(|b| b.name == name)
}

/// The spec of the built-in experiment named `name`.
pub fn built_in(name: &str) -> Option<&'static str> {
    find(name).map(|b| b.spec)
}

impl BuiltIn {
    /// The experiment's heading alone, "Experiment 1 (§4.2)", for a list that only names
    /// it (slurm's commands).
    pub fn heading(&self) -> &'static str {
        self.about.split(':').next().unwrap_or(self.about)
    }
}
