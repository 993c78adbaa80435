//! The experiments built into the program: the thesis's four and the sweeps beyond it, as the spec files in `experiments/`.

/// The thesis's four experiments, built into the program (the files in `experiments/`).
pub const BUILT_IN: [(&str, &str); 4] = [
    ("dilemma", include_str!("../../experiments/dilemma.json")),
    ("sweep-k", include_str!("../../experiments/sweep-k.json")),
    (
        "sweep-goals",
        include_str!("../../experiments/sweep-goals.json"),
    ),
    (
        "sweep-population",
        include_str!("../../experiments/sweep-population.json"),
    ),
];

/// The sweeps that go beyond the thesis, built in for `reproduce`'s report: the policy
/// comparison (chapter 5's open questions), the sensitivity to open choices, and larger
/// teams on a larger testbed.
pub const EXTENSIONS: [(&str, &str); 3] = [
    ("policies", include_str!("../../experiments/policies.json")),
    (
        "sensitivity",
        include_str!("../../experiments/sensitivity.json"),
    ),
    (
        "large-teams",
        include_str!("../../experiments/large-teams.json"),
    ),
];

/// The built-in spec named `name`.
pub fn built_in(name: &str) -> Option<&'static str> {
    BUILT_IN
        .iter()
        .chain(EXTENSIONS.iter())
        .find(|(n, _)| *n == name)
        .map(|(_, s)| *s)
}
