//! Drives the `cooplearn` binary as a user would: missions, determinism, the golden
//! fixed-seed result, and every kind of bad input.

use std::path::{Path, PathBuf};

mod common;
use common::{check_golden, cooplearn, manifest_dir, ok, scratch, stderr, stdout};

fn run_json(args: &[&str]) -> serde_json::Value {
    let mut all = vec!["run", "--json"];
    all.extend_from_slice(args);
    let o = cooplearn(&all);
    assert!(o.status.success(), "{}", stderr(&o));
    serde_json::from_slice(&o.stdout).unwrap()
}

/// The issue's "done when": a 15-robot, 56-goal mission on the default testbed completes
/// for k = inf, k = 0.5 and no sharing.
#[test]
fn full_missions_complete_on_the_default_testbed() {
    for args in [&["--k", "inf"][..], &["--k", "0.5"], &["--no-sharing"]] {
        let v = run_json(args);
        assert_eq!(v["censored"], false, "{args:?}");
        assert!(v["mission_time"].as_u64().unwrap() > 0);
        assert_eq!(v["robots"].as_array().unwrap().len(), 15);
        assert_eq!(v["config"]["goals"], 56);
        for r in v["robots"].as_array().unwrap() {
            assert_eq!(r["goals_left"], 0);
            assert_eq!(r["goals_achieved"], 56);
            for key in [
                "map_contribution",
                "routes_by_experience",
                "routes_received",
                "subgoal_routes_by_experience",
            ] {
                assert!(r[key].is_u64(), "{key}");
            }
            assert!(r["messages_sent"]["rgc"].is_u64());
        }
        let robot_steps: u64 = v["robots"]
            .as_array()
            .unwrap()
            .iter()
            .map(|r| r["steps"].as_u64().unwrap())
            .sum();
        assert_eq!(v["robot_steps"].as_u64().unwrap(), robot_steps);
    }
    let none = run_json(&["--no-sharing"]);
    assert_eq!(none["messages"]["rgc"], 0);
    assert_eq!(none["config"]["sharing"], false);
    assert_eq!(none["config"]["k"], serde_json::Value::Null);
    let inf = run_json(&["--k", "inf"]);
    assert_eq!(inf["config"]["k"], "inf");
    assert!(inf["messages"]["rgc"].as_u64().unwrap() > 0);
}

#[test]
fn same_seed_gives_identical_output() {
    let args = [
        "run", "--json", "--goals", "24", "--k", "0.5", "--seed", "99",
    ];
    let a = cooplearn(&args);
    let b = cooplearn(&args);
    assert!(a.status.success());
    assert_eq!(a.stdout, b.stdout);
    let c = cooplearn(&[
        "run", "--json", "--goals", "24", "--k", "0.5", "--seed", "100",
    ]);
    assert_ne!(a.stdout, c.stdout);
    // The human-readable summary is deterministic too.
    let h1 = cooplearn(&["run", "--goals", "8", "--seed", "3"]);
    let h2 = cooplearn(&["run", "--goals", "8", "--seed", "3"]);
    assert_eq!(h1.stdout, h2.stdout);
    assert!(stdout(&h1).contains("mission time:"));
}

/// The regression guard on the model: fixed seeds, byte-for-byte.
#[test]
fn golden_fixed_seed_missions() {
    for (name, args) in [
        (
            "run-k-inf-goals16-seed7.json",
            &["--goals", "16", "--seed", "7"][..],
        ),
        (
            "run-k-0.5-goals16-seed7.json",
            &["--goals", "16", "--k", "0.5", "--seed", "7"],
        ),
        (
            "run-no-sharing-robots6-seed7.json",
            &[
                "--robots",
                "6",
                "--goals",
                "16",
                "--no-sharing",
                "--seed",
                "7",
            ],
        ),
    ] {
        let mut all = vec!["run", "--json"];
        all.extend_from_slice(args);
        let o = cooplearn(&all);
        assert!(o.status.success(), "{}", stderr(&o));
        check_golden(name, &o.stdout);
    }
}

fn fixtures() -> Vec<PathBuf> {
    let dir = manifest_dir().join("tests/fixtures/bad-testbeds");
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "txt"))
        .collect();
    files.sort();
    assert!(files.len() >= 10, "the fixtures are there");
    files
}

/// Each malformed testbed fixture states its expected error on its first line
/// (`; expect: LINE:COL: message`); checking it, and running a mission on it, must print
/// exactly that after the file name, exit non-zero and never panic.
#[test]
fn malformed_testbeds_give_one_clear_error() {
    for path in fixtures() {
        // Bytes, not text: some fixtures are not UTF-8, or end their lines with a lone CR.
        let text = String::from_utf8_lossy(&std::fs::read(&path).unwrap()).into_owned();
        let expect = text
            .split(['\n', '\r'])
            .next()
            .and_then(|l| l.strip_prefix("; expect: "))
            .unwrap_or_else(|| panic!("{}: no '; expect:' line", path.display()));
        let shown = path.display().to_string();
        let want = if expect.starts_with(|c: char| c.is_ascii_digit()) {
            format!("error: {shown}:{expect}\n")
        } else {
            format!("error: {shown}: {expect}\n")
        };
        for args in [
            vec!["testbed", "check", shown.as_str()],
            vec!["testbed", "show", shown.as_str()],
            vec!["run", "--testbed", shown.as_str()],
        ] {
            let o = cooplearn(&args);
            assert_eq!(o.status.code(), Some(1), "{args:?}");
            assert_eq!(stderr(&o), want, "{args:?}");
            assert!(o.stdout.is_empty(), "{args:?}: no partial output");
        }
    }
}

#[test]
fn bad_flags_are_clear_errors() {
    let cases: &[(&[&str], &str)] = &[
        (
            &["--robots", "0"],
            "error: --robots: robots must be at least 1\n",
        ),
        (
            &["--robots", "16"],
            "error: --robots: 16 robots but testbed 'kirke1998' has only 15 start cells\n",
        ),
        (&["--goals", "64"], "need cue [P,red]"),
        (
            &["--goals", "0"],
            "error: --goals: goals must be at least 1\n",
        ),
        (
            &["--chunk-limit", "0"],
            "error: --chunk-limit: chunk limit must be at least 2 (a head and one move), not 0\n",
        ),
        (&["--k", "abc"], "'abc' is not a valid k"),
        (&["--k", "nan"], "'nan' is not a valid k"),
        (&["--robots", "x"], "invalid value 'x' for '--robots <N>'"),
        (&["--no-sharing", "--k", "2"], "cannot be used with"),
        (
            &["--max-steps", "0"],
            "error: --max-steps: max steps must be at least 1\n",
        ),
        (
            &["--testbed", "no/such/file.txt"],
            "error: no/such/file.txt: ",
        ),
    ];
    for (args, want) in cases {
        let mut all = vec!["run"];
        all.extend_from_slice(args);
        let o = cooplearn(&all);
        assert!(!o.status.success(), "{args:?}");
        let err = stderr(&o);
        assert!(err.contains(want), "{args:?}: {err}");
        assert!(!err.contains("panicked"), "{args:?}: {err}");
        assert!(o.stdout.is_empty());
    }
}

#[test]
fn testbed_check_summarises_the_default_testbed() {
    let path = manifest_dir().join("testbeds/kirke1998.txt");
    let o = cooplearn(&["testbed", "check", path.to_str().unwrap()]);
    assert!(o.status.success());
    let out = stdout(&o);
    for line in [
        "size:         93 x 33 (3069 cells)",
        "cues:         60 (2.0% of the cells)",
        "start cells:  15",
        "cues unreachable from every start cell: none",
        "cues with more than one approach cell: none",
    ] {
        assert!(out.contains(line), "{line}\n{out}");
    }
    let o = cooplearn(&["testbed", "check", "--json", path.to_str().unwrap()]);
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["cues"], 60);
}

#[test]
fn testbed_show_draws_the_default_without_a_path() {
    let o = cooplearn(&["testbed", "show", "--color", "never"]);
    assert!(o.status.success());
    let out = stdout(&o);
    assert_eq!(out.lines().count(), 33);
    assert!(out.lines().all(|l| l.chars().count() == 93));
    let file = std::fs::read_to_string(manifest_dir().join("testbeds/kirke1998.txt")).unwrap();
    let map: Vec<&str> = file
        .lines()
        .skip_while(|l| *l != "map:")
        .skip(1)
        .take(33)
        .collect();
    assert_eq!(
        out.lines().collect::<Vec<_>>(),
        map,
        "drawn as the file draws it"
    );
    let coloured = cooplearn(&["testbed", "show", "--color", "always"]);
    assert!(stdout(&coloured).contains("\x1b[1;31m"));
}

/// The names under "Commands:" in a help text.
fn commands(help: &str) -> Vec<&str> {
    help.lines()
        .skip_while(|l| *l != "Commands:")
        .skip(1)
        .take_while(|l| !l.is_empty())
        // A long description wraps onto lines indented past the names.
        .filter_map(|l| l.strip_prefix("  ").filter(|rest| !rest.starts_with(' ')))
        .filter_map(|l| l.split_whitespace().next())
        .collect()
}

/// The subcommands `--help` lists, exactly: a command added, dropped or renamed shows here.
#[test]
fn help_lists_every_subcommand() {
    let o = cooplearn(&["--help"]);
    assert!(o.status.success());
    let text = stdout(&o);
    let top = commands(&text);
    assert_eq!(
        top,
        [
            "run",
            "watch",
            "dilemma",
            "sweep-k",
            "sweep-goals",
            "sweep-population",
            "reproduce",
            "readings",
            "race",
            "report",
            "sweep",
            "merge",
            "slurm",
            "replay",
            "verify",
            "plot",
            "testbed",
            "help"
        ],
        "{text}"
    );
    let testbed = stdout(&cooplearn(&["testbed", "--help"]));
    let sub = commands(&testbed);
    assert_eq!(sub, ["check", "show", "help"], "{testbed}");
}

/// The readings of §3.3.2, §4.1 and §4.2.3 and the counter prior are flags of `run`: the
/// JSON names each, the defaults are today's rules (the same mission as no flag), a
/// reading changes the mission, and a bad value is one message naming the flag.
#[test]
fn reading_flags() {
    // On the dotted testbed, so that replayed routes meet mismatches at all.
    let base = [
        "--testbed",
        "kirke1998-dotted",
        "--goals",
        "8",
        "--robots",
        "6",
        "--k",
        "0.5",
        "--seed",
        "2",
    ];
    let plain = run_json(&base);
    let mut defaults = base.to_vec();
    defaults.extend([
        "--mismatch",
        "babble",
        "--blocked",
        "retry",
        "--start-cells",
        "first",
        "--goal-list",
        "letters",
        "--counter-prior",
        "0",
    ]);
    assert_eq!(run_json(&defaults), plain);
    for (flag, value, key, json) in [
        ("--mismatch", "follow", "mismatch", "follow"),
        ("--blocked", "cease", "blocked", "cease"),
        ("--start-cells", "spread", "start_cells", "spread"),
        ("--goal-list", "colours", "goal_list", "colours"),
        ("--counter-prior", "1", "counter_prior", "1.0"),
    ] {
        let mut args = base.to_vec();
        args.extend([flag, value]);
        let v = run_json(&args);
        assert_eq!(
            v["config"][key].to_string().trim_matches('"'),
            json,
            "{flag}"
        );
        assert_ne!(
            v["robot_steps"], plain["robot_steps"],
            "{flag} changes the mission"
        );
    }
    let cases: &[(&[&str], &str)] = &[
        (&["--mismatch", "x"], "'x' is not a mismatch rule"),
        (&["--blocked", "x"], "'x' is not a blocked-robot rule"),
        (&["--start-cells", "x"], "'x' is not a start-cells rule"),
        (&["--goal-list", "x"], "'x' is not a goal list"),
        (
            &["--counter-prior", "-1"],
            "--counter-prior <X>': must be a number of at least 0, not -1",
        ),
    ];
    for (args, want) in cases {
        let mut all = vec!["run"];
        all.extend_from_slice(args);
        let o = cooplearn(&all);
        assert!(!o.status.success(), "{args:?}");
        assert!(stderr(&o).contains(want), "{args:?}: {}", stderr(&o));
    }
}

/// §5.2's directed search is `--search directed` with `--sense-radius R`: without either
/// flag the JSON has neither key and the mission is today's; `--search random` is the
/// same mission, naming both keys (the radius 0, as it has no effect); directed search
/// changes the mission and the text says so; a bad value is one message naming the
/// flag, with no output.
#[test]
fn search_flags() {
    let base = [
        "--goals", "16", "--robots", "6", "--k", "0.5", "--seed", "3",
    ];
    let plain = run_json(&base);
    assert!(plain["config"].get("search").is_none(), "{plain}");
    assert!(plain["config"].get("sense_radius").is_none());
    let with = |extra: &[&'static str]| {
        let mut args = base.to_vec();
        args.extend_from_slice(extra);
        run_json(&args)
    };
    let random = with(&["--search", "random"]);
    assert_eq!(random["config"]["search"], "random");
    assert_eq!(random["config"]["sense_radius"], 0);
    assert_eq!(random["robots"], plain["robots"], "the same mission");
    assert_eq!(random["robot_steps"], plain["robot_steps"]);
    let directed = with(&["--search", "directed"]);
    assert_eq!(directed["config"]["sense_radius"], 10, "the default radius");
    assert_ne!(directed["robot_steps"], plain["robot_steps"]);
    let near = with(&["--search", "directed", "--sense-radius", "2"]);
    assert_eq!(near["config"]["sense_radius"], 2);
    assert_ne!(near["robot_steps"], directed["robot_steps"]);
    let mut text = vec!["run"];
    text.extend_from_slice(&base);
    text.extend(["--search", "directed", "--sense-radius", "2"]);
    let o = cooplearn(&text);
    ok(&o);
    assert!(
        stdout(&o).contains(", directed search (sense radius 2),"),
        "{}",
        stdout(&o)
    );
    let cases: &[(&[&str], &str)] = &[
        (
            &["--search", "foo"],
            "invalid value 'foo' for '--search <SEARCH>': 'foo' is not a search: expected \
             'random' or 'directed'",
        ),
        (
            &["--search", "directed", "--sense-radius", "0"],
            "invalid value '0' for '--sense-radius <R>': must be at least 1 cell",
        ),
        (
            &["--search", "directed", "--sense-radius", "x"],
            "invalid value 'x' for '--sense-radius <R>': 'x' is not a number of cells",
        ),
        (&["--sense-radius", "3"], "--search <SEARCH>"),
    ];
    for (args, want) in cases {
        let mut all = vec!["run", "--json"];
        all.extend_from_slice(args);
        let o = cooplearn(&all);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        assert!(stderr(&o).contains(want), "{args:?}: {}", stderr(&o));
        assert!(o.stdout.is_empty(), "{args:?}: no output");
        assert!(!stderr(&o).contains("panicked"), "{args:?}");
    }
}

/// `--rtc` (§5.2's task co-operation): not named, `run --json` has no RTC field; under
/// `hierarchy` goals move, the measures and each robot's goals taken on and handed over
/// agree with each other, and a transferred goal is not counted as achieved by the robot
/// that handed it over; a bad rule names the flag.
#[test]
fn rtc_flags() {
    let base = ["--goals", "24", "--robots", "8", "--k", "1", "--seed", "4"];
    let plain = run_json(&base);
    assert!(plain["config"].get("rtc").is_none(), "{plain}");
    assert!(plain.get("tasks_transferred").is_none());
    assert!(plain["messages"].get("rtc").is_none());
    let with = |rule: &'static str| {
        let mut args = base.to_vec();
        args.extend_from_slice(&["--rtc", rule]);
        run_json(&args)
    };
    let off = with("off");
    assert_eq!(off["config"]["rtc"], "off");
    assert_eq!(
        off["robots"], plain["robots"],
        "off is the mission without RTC"
    );
    assert_eq!(off["tasks_transferred"], 0);
    assert_eq!(off["goal_gini"], 0.0, "every robot achieved every goal");
    let h = with("hierarchy");
    let moved = h["tasks_transferred"].as_u64().unwrap();
    assert!(moved > 0, "{h}");
    assert_eq!(
        h["rrtc_messages"].as_u64().unwrap(),
        moved,
        "one rRTC per transfer"
    );
    assert!(h["rtc_messages"].as_u64().unwrap() >= moved);
    assert_eq!(h["messages"]["rtc"], h["rtc_messages"]);
    let sum = |key: &str| -> u64 {
        h["tasks"][key]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_u64().unwrap())
            .sum()
    };
    assert_eq!((sum("taken"), sum("given")), (moved, moved));
    let leader = h["leader"].as_u64().unwrap() as usize;
    let taken = h["tasks"]["taken"].as_array().unwrap();
    assert_eq!(
        taken[leader].as_u64(),
        taken.iter().map(|x| x.as_u64().unwrap()).max(),
        "the leader took on the most"
    );
    assert!(h["goal_gini"].as_f64().unwrap() > 0.0);
    for (r, robot) in h["robots"].as_array().unwrap().iter().enumerate() {
        let given = h["tasks"]["given"][r].as_u64().unwrap();
        if given > 0 && taken[r].as_u64() == Some(0) {
            assert!(
                robot["goals_achieved"].as_u64().unwrap() <= 24 - given,
                "robot {r}"
            );
        }
    }
    let o = cooplearn(&["run", "--json", "--rtc", "sideways"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains(
            "invalid value 'sideways' for '--rtc <RULE>': 'sideways' is not an RTC rule: \
             expected 'off', 'helpful' or 'hierarchy'"
        ),
        "{}",
        stderr(&o)
    );
    assert!(o.stdout.is_empty() && !stderr(&o).contains("panicked"));
}

/// The co-operation policies, credit readings and goal orders are flags of `run`, and the
/// JSON names them.
#[test]
fn policy_flags() {
    for (policy, credit_in_json) in [
        ("local", true),
        ("global-c", false),
        ("global-rg", false),
        ("probabilistic", true),
    ] {
        let v = run_json(&[
            "--policy",
            policy,
            "--k",
            "0.5",
            "--goals",
            "8",
            "--credit",
            "overheard",
        ]);
        assert_eq!(v["config"]["policy"], policy);
        assert_eq!(v["censored"], false);
        assert_eq!(
            v["config"]["credit"] == "overheard",
            credit_in_json,
            "{policy}"
        );
        assert_eq!(v["config"]["tau"].is_number(), policy == "probabilistic");
        let counts = v["messages"]["count"].as_u64().unwrap();
        assert_eq!(
            counts > 0,
            policy.starts_with("global"),
            "{policy}: {counts}"
        );
    }
    let v = run_json(&["--goals", "8", "--goal-order", "shuffled"]);
    assert_eq!(v["config"]["goal_order"], "shuffled");
    let v = run_json(&["--policy", "none", "--goals", "8"]);
    assert_eq!(
        (
            v["config"]["sharing"].as_bool(),
            v["config"]["policy"].as_str()
        ),
        (Some(false), Some("none"))
    );
    let cases: &[(&[&str], &str)] = &[
        (&["--policy", "greedy"], "'greedy' is not a policy"),
        (&["--credit", "all"], "'all' is not a credit rule"),
        (&["--goal-order", "random"], "'random' is not a goal order"),
        (
            &["--policy", "probabilistic", "--tau", "0"],
            "error: --tau: must be a positive number, not 0\n",
        ),
        (
            &["--no-sharing", "--policy", "local"],
            "cannot be used with",
        ),
    ];
    for (args, want) in cases {
        let mut all = vec!["run"];
        all.extend_from_slice(args);
        let o = cooplearn(&all);
        assert!(!o.status.success(), "{args:?}");
        assert!(stderr(&o).contains(want), "{args:?}: {}", stderr(&o));
    }
}

/// The readings of the exchange are flags of `run`: each value is named in the JSON and
/// in the text, a default given explicitly changes nothing, and a bad value is one error.
#[test]
fn exchange_reading_flags() {
    let base = ["--robots", "3", "--goals", "4", "--k", "0.5", "--seed", "3"];
    let plain = cooplearn(&[&["run"][..], &base].concat());
    ok(&plain);
    let readings = [
        (
            "--rgc-goal",
            "rgc_goal",
            "first",
            "newest",
            "newest RGC goal",
        ),
        (
            "--rgc-when",
            "rgc_when",
            "every",
            "new-cue",
            "new-cue RGC timing",
        ),
        (
            "--own-route",
            "own_route",
            "any",
            "asked",
            "asked own route",
        ),
        (
            "--credit-for",
            "credit_for",
            "answer",
            "route",
            "route credit basis",
        ),
        (
            "--finished-answer",
            "finished_answer",
            "yes",
            "no",
            "no answering when finished",
        ),
        (
            "--known-offer",
            "known_offer",
            "drop",
            "remember",
            "remember known offers",
        ),
        (
            "--regenerate",
            "regenerate",
            "add",
            "learn",
            "learn goal regeneration",
        ),
    ];
    for (flag, key, default, other, words) in readings {
        let same = cooplearn(&[&["run"][..], &base, &[flag, default]].concat());
        assert_eq!(same.stdout, plain.stdout, "{flag} {default}");
        let v = run_json(&[&base[..], &[flag, other]].concat());
        assert_eq!(v["config"][key], other, "{flag}");
        assert_eq!(v["censored"], false, "{flag}");
        let text = stdout(&cooplearn(&[&["run"][..], &base, &[flag, other]].concat()));
        assert!(text.contains(&format!(", {words}")), "{flag}: {text}");
    }
    let o = cooplearn(&["run", "--rgc-goal", "last"]);
    assert!(!o.status.success());
    assert!(
        stderr(&o).contains("'last' is not an RGC goal: expected 'first', 'newest' or 'unknown'")
    );
}

/// The dotted testbed is built in and checks clean: every cue reachable and faceable,
/// each with more than one approach cell; a mission on it relearns routes.
#[test]
fn dotted_testbed_by_name() {
    let o = cooplearn(&["testbed", "check", "kirke1998-dotted"]);
    assert!(o.status.success());
    let out = stdout(&o);
    for line in [
        "size:         93 x 33",
        "cues:         60 (2.0% of the cells)",
        "start cells:  15",
        "cues unreachable from every start cell: none",
        "cues with no free neighbour: none",
        "cues with more than one approach cell: 60",
    ] {
        assert!(out.contains(line), "{line}: {out}");
    }
    let v = run_json(&[
        "--testbed",
        "kirke1998-dotted",
        "--goals",
        "8",
        "--robots",
        "3",
    ]);
    let mismatches: u64 = v["robots"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| r["mismatches"].as_u64().unwrap())
        .sum();
    assert!(mismatches > 0);
}

/// The larger testbed is built in: a team of 60 runs on it by name, from any folder.
#[test]
fn larger_testbed_by_name() {
    let v = run_json(&[
        "--testbed",
        "kirke1998-x4",
        "--robots",
        "60",
        "--goals",
        "8",
    ]);
    assert_eq!(v["config"]["testbed"], "kirke1998-x4");
    assert_eq!(v["config"]["robots"], 60);
    assert_eq!(
        v["robots"].as_array().map(Vec::len),
        Some(60),
        "one entry per robot"
    );
    assert_eq!(v["censored"], false);
    let o = cooplearn(&["testbed", "check", "kirke1998-x4"]);
    assert!(o.status.success());
    let out = stdout(&o);
    assert!(out.contains("size:         186 x 66"), "{out}");
    assert!(out.contains("start cells:  62"), "{out}");
    assert!(
        out.contains("cues with more than one approach cell: none"),
        "{out}"
    );
}

/// A file of `bytes` named `name` in the scratch folder `dir`.
fn scratch_file(dir: &Path, name: &str, bytes: &[u8]) -> PathBuf {
    let path = dir.join(name);
    std::fs::write(&path, bytes).unwrap();
    path
}

/// Testbed files are never read whole: an endless stream, a line past the side limit and
/// a file past the stated size stop where the limit is passed, with one message.
#[test]
fn huge_testbeds_stop_at_the_first_limit() {
    let line_cap = cooplearn::model::testbed::MAX_LINE_BYTES;
    let long_line = format!("map:\nv{}\n", ".".repeat(line_cap + 10));
    let dir = scratch("huge-testbeds");
    let long = scratch_file(&dir, "long-line.txt", long_line.as_bytes());
    // A sparse file as large as the issue's 600 MB map, which takes no disk.
    let sparse = scratch_file(&dir, "sparse.txt", b"map:\n");
    std::fs::OpenOptions::new()
        .write(true)
        .open(&sparse)
        .unwrap()
        .set_len(600_000_000)
        .unwrap();
    let mut cases = vec![
        (
            long.display().to_string(),
            format!(
                "2: line longer than {line_cap} bytes: no testbed line is (a map row has at most \
                 4096 cells)"
            ),
        ),
        (
            sparse.display().to_string(),
            " the file is larger than 64 MiB, the largest testbed file accepted".to_string(),
        ),
    ];
    if std::path::Path::new("/dev/zero").exists() {
        cases.push((
            "/dev/zero".to_string(),
            format!("1: line longer than {line_cap} bytes: no testbed line is (a map row has at most 4096 cells)"),
        ));
    }
    for (path, want) in cases {
        let o = cooplearn(&["testbed", "check", &path]);
        assert_eq!(o.status.code(), Some(1), "{path}");
        assert_eq!(stderr(&o), format!("error: {path}:{want}\n"));
    }
}

/// A byte-order mark and every kind of line ending read as the plain file does, and name
/// the same testbed (its hash).
#[test]
fn bom_and_line_endings_read_alike() {
    let plain = "name: alike\nmap:\n#####\n#v.A#\n#####\ncolours:\n.....\n...r.\n.....\n";
    let dir = scratch("line-endings");
    let check = |bytes: &[u8], name: &str| {
        let path = scratch_file(&dir, name, bytes);
        let o = cooplearn(&["testbed", "check", "--json", path.to_str().unwrap()]);
        assert!(o.status.success(), "{name}: {}", stderr(&o));
        let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        let p = path.display().to_string();
        let r = cooplearn(&[
            "run",
            "--json",
            "--testbed",
            &p,
            "--robots",
            "1",
            "--goals",
            "1",
        ]);
        assert!(r.status.success(), "{name}: {}", stderr(&r));
        let run: serde_json::Value = serde_json::from_slice(&r.stdout).unwrap();
        (v, run)
    };
    let want = check(plain.as_bytes(), "lf.txt");
    assert_eq!(want.0["name"], "alike");
    let mut bom = b"\xEF\xBB\xBF".to_vec();
    bom.extend_from_slice(plain.as_bytes());
    for (bytes, name) in [
        (bom, "bom.txt"),
        (plain.replace('\n', "\r\n").into_bytes(), "crlf.txt"),
        (plain.replace('\n', "\r").into_bytes(), "cr.txt"),
    ] {
        assert_eq!(check(&bytes, name), want, "{name}");
    }
}

/// `testbed check` warns of a cue no start can reach; a mission with it among its goals
/// is refused at once rather than run to its step limit.
#[test]
fn unreachable_goals_warn_in_check_and_stop_a_run() {
    let walled = manifest_dir().join("tests/fixtures/bad-specs/walled.testbed");
    let w = walled.display().to_string();
    let o = cooplearn(&["testbed", "check", &w]);
    assert!(
        o.status.success(),
        "a testbed with such a cue is still a testbed"
    );
    assert_eq!(
        stderr(&o),
        format!(
            "warning: {w}: cue [C,yellow] at (3, 5) can never be faced: no start cell has a \
             free path to a cell beside it; a mission with it among its goals cannot finish\n"
        )
    );
    assert!(stdout(&o).contains("cues unreachable from every start cell: 1"));
    // Robot 1 starts in the room of [B,green], walled off from the first goal, [A,red].
    let o = cooplearn(&["run", "--testbed", &w, "--robots", "2", "--goals", "1"]);
    assert_eq!(o.status.code(), Some(1));
    assert_eq!(
        stderr(&o),
        "error: --testbed: goal [A,red] (goal 1 of 1) can never be faced by robot 1, which \
         starts at (1, 3) on testbed 'walled': no free path leads from there to a cell beside \
         the cue\n"
    );
    assert!(o.stdout.is_empty());
    let o = cooplearn(&[
        "run",
        "--testbed",
        &w,
        "--robots",
        "1",
        "--goals",
        "1",
        "--json",
    ]);
    assert!(
        o.status.success(),
        "robot 0 reaches its goal: {}",
        stderr(&o)
    );
}

/// An option set away from its default that the mission does not use is named: a
/// warning with sharing, an error without it (as `--no-sharing` refuses the same flags).
#[test]
fn options_without_effect_are_named() {
    let small = ["--robots", "2", "--goals", "4"];
    let run = |extra: &[&str]| {
        let mut args = vec!["run"];
        args.extend_from_slice(&small);
        args.extend_from_slice(extra);
        cooplearn(&args)
    };
    let o = run(&["--policy", "global-c", "--credit", "overheard"]);
    assert!(o.status.success());
    let plain = "at k = inf every policy always answers, so the mission is plain map sharing \
                 (the thesis's k = inf); give --k to use it";
    assert_eq!(
        stderr(&o),
        format!(
            "warning: --policy global-c has no effect: {plain}\nwarning: --credit overheard has \
             no effect: {plain}\n"
        )
    );
    assert!(stdout(&o).contains("local policy, k = inf"));
    assert_eq!(stdout(&o), stdout(&run(&[])), "it is plain sharing");
    let o = run(&[
        "--policy",
        "global-c",
        "--credit",
        "overheard",
        "--k",
        "0.5",
    ]);
    assert_eq!(
        stderr(&o),
        "warning: --credit overheard has no effect: the global-c policy keeps no peer counters \
         to credit\n"
    );
    let o = run(&["--tau", "3", "--k", "0.5"]);
    assert_eq!(
        stderr(&o),
        "warning: --tau 3 has no effect: tau belongs to the probabilistic policy\n"
    );
    assert!(stderr(&run(&["--k", "0.5"])).is_empty(), "nothing to say");
    // Without sharing, --policy none refuses --k as --no-sharing does.
    let none = run(&["--policy", "none", "--k", "0.5"]);
    assert_eq!(none.status.code(), Some(1));
    assert_eq!(
        stderr(&none),
        "error: --policy: none is no sharing, which --k has no part in (as with --no-sharing); \
         leave --k out\n"
    );
    assert!(none.stdout.is_empty());
    let no_sharing = run(&["--no-sharing", "--k", "0.5"]);
    assert_eq!(no_sharing.status.code(), Some(2), "clap's usage error");
    assert!(stderr(&no_sharing).contains("cannot be used with '--k"));
    assert!(run(&["--policy", "none"]).status.success());
}

/// `run --json` carries every team-level measure of `trials.csv`, by the same names and
/// with the same values as the row of the same mission and seed.
#[test]
fn run_json_has_the_trial_row_measures() {
    let dir = scratch("json-row");
    let spec = dir.join("one.json");
    std::fs::write(
        &spec,
        r#"{"name": "one", "trials": 1, "base": {"robots": 3, "goals": 8, "k": 0.5}}"#,
    )
    .unwrap();
    let out = dir.join("out");
    let o = cooplearn(&[
        "sweep",
        "--spec",
        spec.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let mut rows = csv::Reader::from_path(out.join("trials.csv")).unwrap();
    let header = rows.headers().unwrap().clone();
    let row = rows.records().next().unwrap().unwrap();
    let column = |name: &str| {
        row.get(header.iter().position(|h| h == name).unwrap())
            .unwrap()
    };
    let seed = column("seed").to_string();
    let o = cooplearn(&[
        "run", "--json", "--robots", "3", "--goals", "8", "--k", "0.5", "--seed", &seed,
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    // The printed text, not serde_json's reading of it, whose floats may be an ulp off:
    // the configuration (no object inside it), then the measures before the robots.
    let raw = stdout(&o);
    let (head, _) = raw.split_once(",\"robots\":[").unwrap();
    let (config, measures_text) = head.split_at(head.find('}').unwrap());
    let printed = |text: &str, name: &str| -> Option<String> {
        let after = text.split(&format!("\"{name}\":")).nth(1)?;
        let value = &after[..after.find([',', '}']).unwrap_or(after.len())];
        Some(value.trim_matches('"').replace("null", ""))
    };
    let same = |a: &str, b: &str| match (a.parse::<f64>(), b.parse::<f64>()) {
        (Ok(x), Ok(y)) => x == y,
        _ => a == b,
    };
    let mut measures = 0;
    for name in header.iter().filter(|&n| n != "trial") {
        let json = match printed(config, name) {
            Some(c) => c,
            None => {
                measures += 1;
                printed(measures_text, name).unwrap_or_else(|| panic!("run --json lacks {name}"))
            }
        };
        let csv = column(name);
        assert!(
            same(&json, csv),
            "{name}: run --json {json}, trials.csv {csv}"
        );
    }
    assert!(measures >= 30, "{measures}");
    for name in [
        "refusals_at_zero",
        "robots_refusing",
        "mean_first_refusal",
        "abstentions",
    ] {
        assert!(v.get(name).is_some(), "{name}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Help says what each default is and what every argument is, and the flags every
/// command should share are there.
#[test]
fn help_shows_defaults_and_shared_flags() {
    let help = |args: &[&str]| {
        let mut all = args.to_vec();
        all.push("--help");
        let o = cooplearn(&all);
        assert!(o.status.success(), "{args:?}");
        stdout(&o)
    };
    let run = help(&["run"]);
    assert!(run.contains("[default: 1]"), "{run}");
    let seed = cooplearn::experiments::DEFAULT_SEED.to_string();
    for command in ["sweep-k", "reproduce", "sweep"] {
        let text = help(&[command]);
        let line = text.lines().find(|l| l.contains("--seed")).unwrap();
        // clap wraps a flag's help to the widest flag's column: read it as one line.
        let flat = text.split_whitespace().collect::<Vec<_>>().join(" ");
        assert!(
            flat.contains(&format!("{seed} for the thesis's experiments")),
            "{line}"
        );
    }
    let show = help(&["testbed", "show"]);
    assert!(
        show.contains("[FILE]  The testbed file, or a built-in name (default: kirke1998"),
        "{show}"
    );
    let merge = help(&["merge"]);
    let plot = help(&["plot"]);
    for (text, flags) in [
        (&merge, &["--quiet", "--pooled"][..]),
        (&plot, &["--pooled"]),
    ] {
        for flag in flags {
            assert!(text.contains(flag), "{flag}\n{text}");
        }
    }
}

/// Two outputs on one path are refused before the mission runs, however the path is
/// spelled, and nothing is written.
#[test]
fn two_outputs_on_one_path_are_refused() {
    let dir = scratch("one-path");
    let a = dir.join("a.out");
    let same = dir.join(".").join("a.out");
    let (a, same) = (a.display().to_string(), same.display().to_string());
    for (args, flag, earlier, path) in [
        (
            vec!["run", "--goals", "1", "--trace", &a, "--series", &a],
            "series",
            "trace",
            &a,
        ),
        (
            vec!["run", "--goals", "1", "--trace", &a, "--series", &same],
            "series",
            "trace",
            &same,
        ),
        (
            vec!["watch", "--goals", "1", "--series", &a, "--out", &same],
            "out",
            "series",
            &same,
        ),
    ] {
        let o = cooplearn(&args);
        assert_eq!(o.status.code(), Some(1), "{args:?}");
        assert_eq!(
            stderr(&o),
            format!(
                "error: --{flag}: {path} is also the --{earlier} output; give each output a \
                 path of its own\n"
            ),
            "{args:?}"
        );
        assert!(!dir.join("a.out").exists(), "{args:?}: nothing written");
    }
}

/// A misspelled built-in testbed name says so and lists the built-in names, rather than
/// only that no such file exists.
#[test]
fn a_misspelled_testbed_name_lists_the_built_in_ones() {
    let o = cooplearn(&["run", "--testbed", "kirke1998x4"]);
    assert_eq!(o.status.code(), Some(1));
    assert_eq!(
        stderr(&o),
        "error: 'kirke1998x4' is neither a file nor a built-in testbed (kirke1998, \
         kirke1998-dotted, kirke1998-x4)\n"
    );
}

/// `watch` refuses a testbed too large to draw before it runs the mission (which on a
/// 1001 × 1000 world with one robot would take many seconds), and writes nothing.
#[test]
fn watch_refuses_a_testbed_too_large_to_draw_before_running() {
    let dir = scratch("huge-watch");
    let (w, h) = (1001, 1000);
    let mut map = vec!["#".repeat(w), format!("#v{}#", ".".repeat(w - 3))];
    map.extend((0..h - 3).map(|_| format!("#{}#", ".".repeat(w - 2))));
    map.push(format!(
        "{}A{}",
        "#".repeat(w / 2),
        "#".repeat(w - w / 2 - 1)
    ));
    let mut colours: Vec<String> = (0..h - 1).map(|_| ".".repeat(w)).collect();
    colours.push(format!(
        "{}r{}",
        ".".repeat(w / 2),
        ".".repeat(w - w / 2 - 1)
    ));
    let text = format!(
        "map:\n{}\ncolours:\n{}\n",
        map.join("\n"),
        colours.join("\n")
    );
    let testbed = dir.join("huge.txt");
    std::fs::write(&testbed, text).unwrap();
    let page = dir.join("page.html");
    let start = std::time::Instant::now();
    let o = cooplearn(&[
        "watch",
        "--testbed",
        &testbed.display().to_string(),
        "--robots",
        "1",
        "--goals",
        "1",
        "--out",
        &page.display().to_string(),
    ]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("1001 x 1000 cells is too large to draw"),
        "{}",
        stderr(&o)
    );
    assert!(
        start.elapsed() < std::time::Duration::from_secs(3),
        "refused before the mission"
    );
    assert!(!page.exists());
}
