//! `cooplearn watch`, `run --trace` and `run --series` as a user meets them: the page is
//! self-contained and reproducible, a real browser (headless Chromium) replays it to what
//! `run --json` reports and to the engine's own final counters and goal lists under every
//! value of every option, and the trace and series hold the run's counts. Where Chromium
//! is missing the browser tests are built ignored (`cfg(no_chromium)`,
//! tests/common/tools.rs).

use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;
use std::time::{Duration, Instant};

use cooplearn::experiments::Point;
use cooplearn::model::mission::Mission;
use cooplearn::model::testbed::Testbed;

mod common;
use common::tools::{self, CHROMIUM};
use common::{cooplearn, ok, scratch, stderr, stdout};

fn run_json(args: &[&str]) -> serde_json::Value {
    let mut all = vec!["run", "--json"];
    all.extend_from_slice(args);
    let o = cooplearn(&all);
    ok(&o);
    serde_json::from_slice(&o.stdout).unwrap()
}

/// Writes the page of the mission `args` describes to `dir/name`.
fn watch(dir: &Path, name: &str, args: &[&str]) -> PathBuf {
    let page = dir.join(name);
    let out = page.display().to_string();
    let mut all = vec!["watch", "--out", out.as_str()];
    all.extend_from_slice(args);
    let o = cooplearn(&all);
    ok(&o);
    assert!(stdout(&o).contains("wrote "), "{}", stdout(&o));
    page
}

/// The page opens offline and can be mailed: nothing in it names a place to fetch from.
#[test]
fn the_page_is_self_contained_reproducible_and_small() {
    let dir = scratch("watch-page");
    let a = fs::read_to_string(watch(&dir, "a.html", &["--seed", "3"])).unwrap();
    let b = fs::read_to_string(watch(&dir, "b.html", &["--seed", "3"])).unwrap();
    assert!(a == b, "the same seed gives the same page, byte for byte");
    let c = fs::read_to_string(watch(&dir, "c.html", &["--seed", "4"])).unwrap();
    assert_ne!(a, c);
    let lower = a.to_lowercase();
    for needle in [
        "http:",
        "https:",
        "src=",
        "<link",
        "@import",
        "url(",
        "fetch(",
        "xmlhttprequest",
        "//cdn",
    ] {
        assert!(!lower.contains(needle), "the page contains '{needle}'");
    }
    assert!(
        a.len() <= 3_000_000,
        "a default mission's page is {} bytes",
        a.len()
    );
    assert!(a.contains("<svg") && a.contains("id=\"mission-data\""));
    // It says how big the mission was.
    let run = run_json(&["--seed", "3"]);
    let steps = run["mission_time"].as_u64().unwrap();
    let with_commas = steps
        .to_string()
        .as_bytes()
        .rchunks(3)
        .rev()
        .map(|c| std::str::from_utf8(c).unwrap())
        .collect::<Vec<_>>()
        .join(",");
    assert!(
        a.contains(&format!("Mission time {with_commas} steps")),
        "no mission size in the page"
    );
    assert!(a.contains("15 robots, 56 goals each"));
}

#[test]
fn watch_takes_the_flags_of_run_and_fails_cleanly() {
    let dir = scratch("watch-flags");
    let page = dir.join("m.html");
    let out = page.display().to_string();
    let o = cooplearn(&["watch", "--robots", "99", "--out", out.as_str()]);
    assert!(!o.status.success());
    assert!(stderr(&o).contains("--robots"), "{}", stderr(&o));
    assert!(!page.exists(), "no partial output");
    let o = cooplearn(&[
        "watch",
        "--goals",
        "8",
        "--robots",
        "3",
        "--json",
        "--out",
        out.as_str(),
    ]);
    ok(&o);
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["config"]["robots"], 3);
    assert!(
        stderr(&o).contains("wrote "),
        "the note goes beside the JSON"
    );
    assert!(page.exists());
}

/// `run --trace`: one JSON object per event, whose counts are the run's; `run --series`:
/// a tidy CSV ending at the run's totals.
#[test]
fn trace_and_series_hold_the_runs_counts() {
    let dir = scratch("trace-series");
    let trace = dir.join("events.jsonl").display().to_string();
    let series = dir.join("series.csv").display().to_string();
    let args = ["--seed", "5", "--goals", "16", "--k", "2"];
    let run = run_json(&args);
    let mut all = vec![
        "run",
        "--json",
        "--trace",
        trace.as_str(),
        "--series",
        series.as_str(),
        "--every",
        "500",
    ];
    all.extend_from_slice(&args);
    let o = cooplearn(&all);
    ok(&o);
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v, run, "recording changes nothing the run reports");

    let text = fs::read_to_string(&trace).unwrap();
    let mut kinds = std::collections::BTreeMap::<String, u64>::new();
    let mut last_step = 0;
    for line in text.lines() {
        let e: serde_json::Value = serde_json::from_str(line).unwrap();
        let step = e["step"].as_u64().unwrap();
        assert!(step >= last_step, "events in order");
        last_step = step;
        assert!(e["robot"].is_u64(), "{line}");
        *kinds
            .entry(e["kind"].as_str().unwrap().to_string())
            .or_default() += 1;
    }
    for kind in ["rgc", "rrgc", "cm", "sas"] {
        assert_eq!(
            kinds.get(kind).copied().unwrap_or(0),
            run["messages"][kind].as_u64().unwrap(),
            "{kind}"
        );
    }
    let robots = run["robots"].as_array().unwrap();
    let total = |key: &str| robots.iter().map(|r| r[key].as_u64().unwrap()).sum::<u64>();
    assert_eq!(
        kinds["refuse"],
        total("refusals_at_zero") + total("refusals_above_zero")
    );
    assert!(kinds["refuse"] > 0, "k = 2 refuses");
    assert_eq!(kinds["learn"], total("routes_by_experience"));
    assert_eq!(kinds["arrive"], total("cues_found"));
    assert_eq!(kinds["finish"], 15);

    let mut reader = csv::Reader::from_path(&series).unwrap();
    let header: Vec<String> = reader.headers().unwrap().iter().map(String::from).collect();
    assert_eq!(header[0], "step");
    let rows: Vec<Vec<u64>> = reader
        .records()
        .map(|r| r.unwrap().iter().map(|x| x.parse().unwrap()).collect())
        .collect();
    let steps_run = run["steps_run"].as_u64().unwrap();
    assert_eq!(rows.len() as u64, steps_run.div_ceil(500) + 1);
    assert_eq!(rows[1][0], 500);
    let last = rows.last().unwrap();
    assert_eq!(last[0], steps_run);
    let col = |name: &str| header.iter().position(|h| h == name).unwrap();
    assert_eq!(last[col("goals_achieved")], total("goals_achieved"));
    assert_eq!(last[col("routes_received")], total("routes_received"));
    assert_eq!(last[col("refusals_at_zero")], total("refusals_at_zero"));
    assert_eq!(last[col("rrgc")], run["messages"]["rrgc"].as_u64().unwrap());
    assert!(rows
        .windows(2)
        .all(|w| w[0][col("rgc")] <= w[1][col("rgc")]));

    let o = cooplearn(&["run", "--every", "10"]);
    assert!(!o.status.success(), "--every without --series");
    let o = cooplearn(&["run", "--series", series.as_str(), "--every", "0"]);
    assert!(!o.status.success());
    assert!(stderr(&o).contains("--every"), "{}", stderr(&o));
}

// ---------------------------------------------------------------------------------
// The real browser.

/// Headless Chromium on `url` with `args`, in a fresh profile, killed after two minutes.
/// Returns its standard output and its log (console messages included).
fn chromium(dir: &Path, name: &str, url: &str, args: &[&str]) -> (String, String) {
    let profile = dir.join(format!("profile-{name}"));
    fs::create_dir_all(&profile).unwrap();
    let out_path = dir.join(format!("{name}.out"));
    let log_path = dir.join(format!("{name}.log"));
    let mut child = Command::new(CHROMIUM)
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--disable-quic",
            "--no-first-run",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            "--hide-scrollbars",
            "--enable-logging=stderr",
            "--v=0",
            "--window-size=1500,1250",
            "--virtual-time-budget=8000",
        ])
        .arg(format!("--user-data-dir={}", profile.display()))
        .args(args)
        .arg(url)
        .current_dir(dir)
        .stdout(Stdio::from(fs::File::create(&out_path).unwrap()))
        .stderr(Stdio::from(fs::File::create(&log_path).unwrap()))
        .spawn()
        .expect("chromium starts");
    let start = Instant::now();
    loop {
        if let Some(status) = child.try_wait().unwrap() {
            assert!(
                status.success(),
                "chromium {name}: {status}\n{}",
                fs::read_to_string(&log_path).unwrap()
            );
            break;
        }
        if start.elapsed() > Duration::from_secs(120) {
            let _ = child.kill();
            panic!("chromium {name} did not finish in two minutes");
        }
        std::thread::sleep(Duration::from_millis(50));
    }
    (
        fs::read_to_string(out_path).unwrap(),
        fs::read_to_string(log_path).unwrap(),
    )
}

/// What the page logged to the console: nothing, as it logs nothing when all is well.
fn console(log: &str) -> Vec<&str> {
    log.lines().filter(|l| l.contains(":CONSOLE")).collect()
}

fn unescape(attr: &str) -> String {
    attr.replace("&quot;", "\"")
        .replace("&lt;", "<")
        .replace("&gt;", ">")
        .replace("&#39;", "'")
        .replace("&amp;", "&")
}

/// The page's `data-final` summary, after it has replayed the mission to its end.
fn final_summary(dom: &str) -> serde_json::Value {
    let at = dom
        .find("data-final=\"")
        .expect("the page wrote data-final")
        + "data-final=\"".len();
    let end = at + dom[at..].find('"').unwrap();
    serde_json::from_str(&unescape(&dom[at..end])).unwrap()
}

/// The page's error box is empty (it fills it from window.onerror).
fn page_errors(dom: &str) -> String {
    let at = dom.find("id=\"errors\"").expect("the error box");
    let open = at + dom[at..].find('>').unwrap() + 1;
    let close = open + dom[open..].find("</pre>").unwrap();
    dom[open..close].to_string()
}

/// What `run --json` reports for the mission `args` describes, and where its `--trace`
/// says each robot ended (its `end` events), which `--json` does not print.
fn reference(dir: &Path, args: &[&str]) -> (serde_json::Value, Vec<serde_json::Value>) {
    let trace = dir.join("reference.jsonl").display().to_string();
    let mut all = vec!["--trace", trace.as_str()];
    all.extend_from_slice(args);
    let run = run_json(&all);
    assert_eq!(
        run,
        run_json(args),
        "recording changes nothing the run reports"
    );
    let ends = fs::read_to_string(&trace)
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str::<serde_json::Value>(l).unwrap())
        .filter(|e| e["kind"] == "end")
        .collect();
    (run, ends)
}

/// A goal as (cue, root, the robot that offered it).
type Listed = (String, String, Option<usize>);
/// A robot's counters c[r][j] of its peers as (credits, value), `None` for itself.
type Counters = Vec<Option<(u32, f64)>>;

/// The engine's own state at the end of the mission `run --json` printed, read through
/// the library: each robot's goal list and counters.
struct EngineEnd {
    goal_lists: Vec<Vec<Listed>>,
    counters: Vec<Counters>,
}

/// Runs the mission of `run`'s printed point and seed through the library, with no
/// recorder, and reads its final state. It must be the mission `run` ran: its per-robot
/// report is what `run --json` printed.
fn engine_end(run: &serde_json::Value) -> EngineEnd {
    let point: Point = serde_json::from_value(run["config"].clone()).unwrap();
    let testbed = Testbed::built_in(&point.testbed).expect("a built-in testbed");
    let seed = run["seed"].as_u64().unwrap();
    let mut m = Mission::new(&testbed, point.config(), seed).unwrap();
    m.set_malfunction(point.malfunction()).unwrap();
    let world = point.world(&testbed).unwrap();
    if let Some(w) = &world {
        m.set_world(w);
    }
    while !m.is_over() {
        m.step();
    }
    assert_eq!(
        serde_json::to_value(&m.result().robots).unwrap(),
        run["robots"],
        "the library's mission is the one run reported"
    );
    let n = m.team().len();
    let c = m.counters();
    let cue = |id| testbed.cue(id).to_string();
    EngineEnd {
        goal_lists: m
            .team()
            .iter()
            .map(|x| {
                x.goals()
                    .iter()
                    .map(|g| (cue(g.cue), cue(g.root), g.offered_by))
                    .collect()
            })
            .collect(),
        counters: (0..n)
            .map(|r| {
                (0..n)
                    .map(|j| (j != r).then(|| (c.get(r, j), c.value(r, j))))
                    .collect()
            })
            .collect(),
    }
}

/// The page's goal list and counters of robot `page` (its `data-final` entry), read as
/// [`EngineEnd`] holds them.
fn page_end(page: &serde_json::Value) -> (Vec<Listed>, Counters) {
    let goals = page["goal_list"]
        .as_array()
        .unwrap()
        .iter()
        .map(|g| {
            (
                g[0].as_str().unwrap().to_string(),
                g[1].as_str().unwrap().to_string(),
                g[2].as_u64().map(|r| r as usize),
            )
        })
        .collect();
    let values = page["counters"].as_array().unwrap();
    let credits = page["credits"].as_array().unwrap();
    let counters = values
        .iter()
        .zip(credits)
        .map(|(v, k)| {
            v.as_f64()
                .map(|v| (k.as_u64().expect("credits beside a value") as u32, v))
        })
        .collect();
    (goals, counters)
}

/// Replays the page to its end in Chromium and checks every robot against `run`, the
/// poses the mission ended with, and the engine's final goal lists and counters.
/// Returns the page's DOM at the end, for a test to read more of.
fn check_in_browser(
    dir: &Path,
    page: &Path,
    (run, ends): &(serde_json::Value, Vec<serde_json::Value>),
) -> String {
    let engine = engine_end(run);
    let url = format!("file://{}#t=end", page.display());
    let (dom, log) = chromium(dir, "end", &url, &["--dump-dom"]);
    assert_eq!(
        console(&log),
        Vec::<&str>::new(),
        "the page logged to the console"
    );
    assert_eq!(page_errors(&dom), "", "the page reported errors");
    let f = final_summary(&dom);
    assert_eq!(f["errors"], 0);
    assert_eq!(f["step"], run["steps_run"]);
    assert_eq!(f["messages"], run["messages"]);
    let robots = run["robots"].as_array().unwrap();
    assert_eq!(f["robots"].as_array().unwrap().len(), robots.len());
    assert_eq!(ends.len(), robots.len());
    for ((page, rust), end) in f["robots"].as_array().unwrap().iter().zip(robots).zip(ends) {
        for key in ["robot", "x", "y", "heading"] {
            assert_eq!(page[key], end[key], "robot {}: final {key}", end["robot"]);
        }
        let keys = [
            "robot",
            "goals_achieved",
            "goals_left",
            "finished_at",
            "steps",
            "subgoals_achieved",
            "cues_found",
            "routes_by_experience",
            "map_contribution",
            "routes_to_mission_goals",
            "subgoal_routes_by_experience",
            "routes_received",
            "rgc_answered",
            "refusals_at_zero",
            "refusals_above_zero",
            "refusals_when_finished",
            "first_refusal",
            "rgc_auto_rooted",
            "rgc_subgoal",
            "subgoals_added",
            "abstentions",
            "messages_sent",
        ];
        for key in keys {
            assert_eq!(page[key], rust[key], "robot {}: {key}", rust["robot"]);
        }
    }
    // The goal lists and counters are the engine's, value for value (a JSON number
    // carries an f64 exactly).
    for (r, page) in f["robots"].as_array().unwrap().iter().enumerate() {
        let (goals, counters) = page_end(page);
        assert_eq!(goals, engine.goal_lists[r], "robot {r}'s goal list");
        for (j, (page, engine)) in counters.iter().zip(&engine.counters[r]).enumerate() {
            assert_eq!(page, engine, "c[{r}][{j}]: the page's, then the engine's");
        }
    }
    dom
}

/// The luminance variance of a PNG screenshot, and its pixels.
fn luminance(path: &Path) -> (f64, Vec<u8>) {
    let decoder = png::Decoder::new(std::io::BufReader::new(fs::File::open(path).unwrap()));
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut buf).unwrap();
    let channels = info.color_type.samples();
    let lum: Vec<u8> = buf[..info.buffer_size()]
        .chunks(channels)
        .map(|p| ((p[0] as u32 * 3 + p[1] as u32 * 6 + p[2] as u32) / 10) as u8)
        .collect();
    let mean = lum.iter().map(|&v| v as f64).sum::<f64>() / lum.len() as f64;
    let var = lum.iter().map(|&v| (v as f64 - mean).powi(2)).sum::<f64>() / lum.len() as f64;
    (var, lum)
}

/// Fails the test, saying why, if Chromium is missing: built ignored then, it runs only
/// under CI or when asked for (`--ignored`), and a browser test that cannot run must not
/// pass.
fn need_chromium() {
    if let Some(why) = tools::chromium_missing() {
        panic!(
            "the browser test cannot run: {why}; {}",
            tools::CHROMIUM_HOW
        );
    }
}

/// The issue's "done when": `watch --seed 3` opens in a real browser, plays to the end
/// to exactly what `run --json` reports, logs no error, and its screenshots at the
/// start, middle and end show a drawn page that changes as the mission goes on.
#[test]
#[cfg_attr(
    no_chromium,
    ignore = "needs headless Chromium at /usr/bin/chromium (tests/common/tools.rs)"
)]
fn a_real_browser_replays_the_mission_to_what_run_reports() {
    need_chromium();
    let dir = scratch("browser");
    let page = watch(&dir, "mission.html", &["--seed", "3"]);
    let dom = check_in_browser(&dir, &page, &reference(&dir, &["--seed", "3"]));
    assert!(
        dom.contains("<figure id=\"figure-utility\" hidden"),
        "a mission without a malfunction has no utility chart"
    );
    let mut shots = Vec::new();
    for at in ["0", "mid", "end"] {
        let png = dir.join(format!("at-{at}.png"));
        let url = format!("file://{}#t={at}&robot=4", page.display());
        let shot = format!("--screenshot={}", png.display());
        let (_, log) = chromium(&dir, &format!("shot-{at}"), &url, &[shot.as_str()]);
        assert_eq!(
            console(&log),
            Vec::<&str>::new(),
            "the page logged at t={at}"
        );
        let (var, pixels) = luminance(&png);
        assert!(
            var > 200.0,
            "the screenshot at t={at} looks blank (variance {var:.1})"
        );
        shots.push(pixels);
    }
    assert!(
        shots[0] != shots[1] && shots[1] != shots[2],
        "the page does not change over time"
    );
}

/// A 60-robot mission on the large testbed still opens and replays exactly.
#[test]
#[cfg_attr(
    no_chromium,
    ignore = "needs headless Chromium at /usr/bin/chromium (tests/common/tools.rs)"
)]
fn a_large_team_on_the_large_testbed_still_opens() {
    need_chromium();
    let dir = scratch("browser-large");
    let args = [
        "--testbed",
        "kirke1998-x4",
        "--robots",
        "60",
        "--goals",
        "16",
        "--seed",
        "2",
        "--k",
        "2",
    ];
    let page = watch(&dir, "large.html", &args);
    let dom = check_in_browser(&dir, &page, &reference(&dir, &args));
    charts_are_labelled(&dom);
}

/// Whether `v` is 1, 2 or 5 times a power of ten.
fn round(v: u64) -> bool {
    let mut m = v;
    while m >= 10 && m.is_multiple_of(10) {
        m /= 10;
    }
    matches!(m, 1 | 2 | 5)
}

/// Each chart's axes as the page drew them (its `data-axes`): y labels that fit the
/// margin, round steps on both axes, the x axis named "step", and the legend explaining
/// the selected robot's marks on the map.
fn charts_are_labelled(dom: &str) {
    for id in ["chart-goals", "chart-messages", "chart-refusals"] {
        let at = dom.find(&format!("id=\"{id}\"")).expect(id);
        let attr = "data-axes=\"";
        let start = at + dom[at..].find(attr).expect("the chart wrote data-axes") + attr.len();
        let end = start + dom[start..].find('"').unwrap();
        let axes: serde_json::Value = serde_json::from_str(&unescape(&dom[start..end])).unwrap();
        let (left, widest) = (
            axes["left"].as_f64().unwrap(),
            axes["widest_y"].as_f64().unwrap(),
        );
        assert!(
            widest > 0.0 && widest + 4.0 <= left,
            "{id}: a y label is clipped: {axes}"
        );
        assert_eq!(axes["x_label"], "step", "{id}");
        for key in ["y_ticks", "x_ticks"] {
            let ticks: Vec<u64> = axes[key]
                .as_array()
                .unwrap()
                .iter()
                .map(|v| v.as_u64().unwrap())
                .collect();
            assert!(ticks.len() >= 3 && ticks[0] == 0, "{id}: {key} {ticks:?}");
            assert!(
                round(ticks[1]),
                "{id}: {key} step {} is not round",
                ticks[1]
            );
            assert!(
                ticks.windows(2).all(|p| p[1] - p[0] == ticks[1]),
                "{id}: {key} {ticks:?}"
            );
        }
    }
    assert!(
        dom.contains("id=\"legend-selection\"") && dom.contains("selected robot: grey ring"),
        "the legend does not explain the selected robot's marks"
    );
}

/// A mission cut off by its step limit, under a global rule (count messages,
/// abstentions), the overheard credit and shuffled goals, replays exactly too.
#[test]
#[cfg_attr(
    no_chromium,
    ignore = "needs headless Chromium at /usr/bin/chromium (tests/common/tools.rs)"
)]
fn a_censored_mission_under_a_global_rule_replays_exactly() {
    need_chromium();
    let dir = scratch("browser-censored");
    let args = [
        "--policy",
        "global-rg",
        "--k",
        "1",
        "--credit",
        "overheard",
        "--goal-order",
        "shuffled",
        "--robots",
        "8",
        "--max-steps",
        "6000",
        "--seed",
        "11",
    ];
    let page = watch(&dir, "censored.html", &args);
    let reference = reference(&dir, &args);
    assert_eq!(reference.0["censored"], true);
    assert!(reference.0["messages"]["count"].as_u64().unwrap() > 0);
    check_in_browser(&dir, &page, &reference);
}

/// §5.2's malfunction on the page: a slowed and a broken motor (whose undone actions
/// the page must skip to replay the robots to where they ended), a broken transmitter,
/// and the alarm, whose raises the page lists robot by robot as `run` logged them,
/// with each robot's faults and its last relative utility as the trace told it.
#[test]
#[cfg_attr(
    no_chromium,
    ignore = "needs headless Chromium at /usr/bin/chromium (tests/common/tools.rs)"
)]
fn a_faulty_mission_replays_with_its_stalls_faults_and_alarms() {
    need_chromium();
    let dir = scratch("browser-faults");
    let args = [
        "--robots",
        "8",
        "--goals",
        "16",
        "--fault",
        "2:slow-motor:0.3@2000",
        "--fault",
        "4:broken-motor@6000",
        "--fault",
        "5:broken-transmitter",
        "--alarm",
        "0.3",
        "--max-steps",
        "40000",
        "--seed",
        "3",
    ];
    let page = watch(&dir, "faults.html", &args);
    let reference = reference(&dir, &args);
    let dom = check_in_browser(&dir, &page, &reference);
    let f = final_summary(&dom);
    let run = &reference.0;
    let log = run["alarm_log"].as_array().unwrap();
    assert!(!log.is_empty(), "the mission raised alarms");
    let trace: Vec<serde_json::Value> = fs::read_to_string(dir.join("reference.jsonl"))
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    for (r, robot) in f["robots"].as_array().unwrap().iter().enumerate() {
        let alarms: Vec<&serde_json::Value> = log
            .iter()
            .filter(|a| a["robot"] == r)
            .map(|a| &a["step"])
            .collect();
        assert_eq!(robot["alarms"], alarms.len(), "robot {r}'s alarms");
        assert_eq!(
            robot["last_alarm"],
            alarms
                .last()
                .map_or(serde_json::Value::Null, |s| (*s).clone()),
            "robot {r}'s last alarm"
        );
        let utility = trace
            .iter()
            .rev()
            .find(|e| e["kind"] == "utility" && e["robot"] == r)
            .map(|e| e["relative"].as_f64().unwrap());
        assert_eq!(robot["utility"].as_f64(), utility, "robot {r}'s utility");
        let kinds: Vec<&str> = robot["faults"]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x["kind"].as_str().unwrap())
            .collect();
        let expected: &[&str] = match r {
            2 => &["slow-motor"],
            4 => &["broken-motor"],
            5 => &["broken-transmitter"],
            _ => &[],
        };
        assert_eq!(kinds, expected, "robot {r}'s faults");
    }
    let stalls = |r: usize| f["robots"][r]["stalls"].as_u64().unwrap();
    assert!(stalls(2) > 0 && stalls(4) > 0, "both motors stalled");
    assert_eq!(stalls(0) + stalls(5), 0, "healthy motors never stall");
    assert!(
        dom.contains("<figure id=\"figure-utility\">"),
        "the utility chart is shown"
    );
}

/// §5.2's directed search on the page: it replays exactly, and counts for each robot the
/// steps it walked towards a goal in view as the trace told them, step by step.
#[test]
#[cfg_attr(
    no_chromium,
    ignore = "needs headless Chromium at /usr/bin/chromium (tests/common/tools.rs)"
)]
fn a_directed_mission_shows_each_step_towards_a_goal_in_view() {
    need_chromium();
    let dir = scratch("browser-directed");
    let args = [
        "--robots",
        "6",
        "--goals",
        "16",
        "--search",
        "directed",
        "--sense-radius",
        "6",
        "--seed",
        "4",
    ];
    let page = watch(&dir, "directed.html", &args);
    let reference = reference(&dir, &args);
    let f = final_summary(&check_in_browser(&dir, &page, &reference));
    let trace = fs::read_to_string(dir.join("reference.jsonl")).unwrap();
    let mut seeks = [0u64; 6];
    for e in trace
        .lines()
        .map(|l| serde_json::from_str::<serde_json::Value>(l).unwrap())
    {
        if e["kind"] == "seek" {
            seeks[e["robot"].as_u64().unwrap() as usize] += 1;
        }
    }
    assert!(
        seeks.iter().all(|&n| n > 0),
        "every robot saw a goal: {seeks:?}"
    );
    for (r, n) in seeks.iter().enumerate() {
        assert_eq!(
            f["robots"][r]["seek_steps"], *n,
            "robot {r}'s steps towards a goal"
        );
    }
}

/// §5.1's changing world on the page: a block dropped on robot 0's start cell at step 1
/// (so it is moved out of it), taken away at step 10,000 when a wall is put across
/// kirke1998. The page switches its grid and moves the buried robot where the mission
/// did, so it replays to where the robots ended; a page that kept the old grid would
/// walk them through the wall.
#[test]
#[cfg_attr(
    no_chromium,
    ignore = "needs headless Chromium at /usr/bin/chromium (tests/common/tools.rs)"
)]
fn a_changing_world_replays_through_its_changes() {
    need_chromium();
    let dir = scratch("browser-changes");
    let changes = dir.join("changes.json");
    fs::write(
        &changes,
        r#"[{"step": 1, "obstacle": [{"x": 2, "y": 1, "width": 3, "height": 1}]},
            {"step": 10000, "obstacle": [{"x": 47, "y": 4, "width": 1, "height": 28}],
             "free": [{"x": 2, "y": 1, "width": 3, "height": 1}]}]"#,
    )
    .unwrap();
    let file = changes.display().to_string();
    let args = ["--changes", file.as_str(), "--seed", "3"];
    let page = watch(&dir, "changes.html", &args);
    let reference = reference(&dir, &args);
    check_in_browser(&dir, &page, &reference);
    let trace = fs::read_to_string(dir.join("reference.jsonl")).unwrap();
    assert_eq!(trace.matches(r#""kind":"change""#).count(), 2);
    assert!(trace.contains(r#"{"step":0,"kind":"displace","robot":0,"x":3,"y":2}"#));
}

/// A mission under `--rtc hierarchy` (§5.2's task co-operation) replays to the engine:
/// the transfers leave the goal lists the engine's, the RTC messages are counted as the
/// engine counts them, and the page's leader and transfers are those `run --json` reports.
#[test]
#[cfg_attr(
    no_chromium,
    ignore = "needs headless Chromium at /usr/bin/chromium (tests/common/tools.rs)"
)]
fn a_mission_with_task_cooperation_replays_exactly() {
    need_chromium();
    let dir = scratch("browser-rtc");
    let args = [
        "--rtc",
        "hierarchy",
        "--robots",
        "8",
        "--goals",
        "24",
        "--k",
        "1",
        "--seed",
        "4",
    ];
    let page = watch(&dir, "rtc.html", &args);
    let reference = reference(&dir, &args);
    let moved = reference.0["tasks_transferred"].as_u64().unwrap();
    assert!(moved > 0, "goals moved");
    let dom = check_in_browser(&dir, &page, &reference);
    let f = final_summary(&dom);
    assert_eq!(f["rtc"]["transferred"].as_u64(), Some(moved));
    assert_eq!(f["rtc"]["sent"], reference.0["rtc_messages"]);
    // The page's leader is the trailing window's; the run's `leader` the mission's. Both
    // must be robots that took goals on.
    let taken = &reference.0["tasks"]["taken"];
    let leader = f["rtc"]["leader"].as_u64().unwrap() as usize;
    assert!(taken[leader].as_u64().unwrap() > 0, "robot {leader} leads");
}

/// A small mission at k = 1, where the counters decide who answers and who is refused.
const BASE: [&str; 8] = ["--robots", "6", "--goals", "16", "--k", "1", "--seed", "7"];

/// One mission of [`every_value_of_every_option_replays_to_the_engine`].
struct Case {
    name: String,
    /// The flags it adds to [`BASE`]'s, replacing any of BASE's they name.
    flags: Vec<String>,
    /// A flag of BASE's it leaves out.
    without: Option<&'static str>,
    /// Whether it must move some counter off BASE's.
    must_move: bool,
}

/// The missions of [`every_value_of_every_option_replays_to_the_engine`]: [`BASE`], then
/// [`BASE`] with one flag changed, for each value off its default of every option a
/// reading may set (the search's `CHOICES`, named from the option enums themselves, so
/// an option added there is covered here), every policy and k from ∞ to below 0, and
/// the options that decide the counters crossed.
fn option_cases() -> Vec<Case> {
    use cooplearn::model::policy::PolicyKind;
    use cooplearn::search::choices::CHOICES;
    let flag = |option: &str| format!("--{}", option.replace('_', "-"));
    // Counters move with who credits, for what, from what start, and with the policy
    // that answers by them (which answers, so credits, differently).
    let moves = ["credit", "credit_for", "counter_prior"];
    let case = |name: String, flags: Vec<String>, must_move| Case {
        name,
        flags,
        without: None,
        must_move,
    };
    let mut cases = vec![case("base".to_string(), Vec::new(), false)];
    for c in &CHOICES {
        for level in &c.levels[1..] {
            let name = format!("{} {level}", c.option);
            let must_move = moves.contains(&c.option);
            cases.push(case(
                name,
                vec![flag(c.option), level.to_string()],
                must_move,
            ));
        }
    }
    for kind in PolicyKind::ALL.iter().filter(|&&k| k != PolicyKind::Local) {
        let must_move = *kind == PolicyKind::Probabilistic;
        let name = format!("policy {}", kind.name());
        let mut c = case(name, vec!["--policy".into(), kind.name().into()], must_move);
        // Without sharing there is no k to give (`run` refuses one).
        c.without = (*kind == PolicyKind::None).then_some("--k");
        cases.push(c);
    }
    for k in ["inf", "2", "0", "-1"] {
        cases.push(case(format!("k {k}"), vec!["--k".into(), k.into()], false));
    }
    for (credit, credit_for, policy, prior) in [
        ("overheard", "route", "local", "0"),
        ("overheard", "offer", "probabilistic", "1"),
        ("own", "offer", "probabilistic", "0.5"),
    ] {
        let name = format!("{credit} credit for {credit_for}, {policy}, prior {prior}");
        let flags = [
            "--credit",
            credit,
            "--credit-for",
            credit_for,
            "--policy",
            policy,
            "--counter-prior",
            prior,
        ];
        cases.push(case(name, flags.map(String::from).to_vec(), true));
    }
    cases
}

/// Issue 18's test of the page: under every value of every option the page, replayed to
/// its end in Chromium, holds the engine's counters c[j][i] (credits and value, bit for
/// bit), its goal lists and every robot's tallies, from what the mission recorded alone.
/// The options that decide the counters do move them here, so a page that ignored one
/// would fail. Two cases at a time, one per core.
#[test]
#[cfg_attr(
    no_chromium,
    ignore = "needs headless Chromium at /usr/bin/chromium (tests/common/tools.rs)"
)]
fn every_value_of_every_option_replays_to_the_engine() {
    need_chromium();
    let cases = option_cases();
    let base_counters = engine_end(&run_json(&BASE)).counters;
    let next = AtomicUsize::new(0);
    let failed = Mutex::new(Vec::new());
    std::thread::scope(|s| {
        for _ in 0..2 {
            s.spawn(|| {
                while let Some(case) = cases.get(next.fetch_add(1, Ordering::Relaxed)) {
                    // Every case runs; the failures are named together at the end.
                    let run = std::panic::catch_unwind(|| replay_case(case, &base_counters));
                    if run.is_err() {
                        failed.lock().unwrap().push(case.name.clone());
                    }
                }
            });
        }
    });
    let failed = failed.into_inner().unwrap();
    assert!(
        failed.is_empty(),
        "the page is not the engine under: {failed:?}"
    );
}

/// One case of [`every_value_of_every_option_replays_to_the_engine`].
fn replay_case(case: &Case, base_counters: &[Counters]) {
    let slug: String = case
        .name
        .chars()
        .map(|c| if c.is_ascii_alphanumeric() { c } else { '-' })
        .collect();
    let dir = scratch(&format!("browser-option-{slug}"));
    // BASE's pairs, less those the case sets itself or leaves out.
    let mut args: Vec<&str> = BASE
        .chunks(2)
        .filter(|pair| !case.flags.iter().any(|f| f == pair[0]) && case.without != Some(pair[0]))
        .flatten()
        .copied()
        .collect();
    args.extend(case.flags.iter().map(String::as_str));
    eprintln!("{}: {args:?}", case.name);
    let page = watch(&dir, "option.html", &args);
    let reference = reference(&dir, &args);
    if case.must_move {
        let counters = engine_end(&reference.0).counters;
        assert_ne!(counters, base_counters, "{} moved no counter", case.name);
    }
    check_in_browser(&dir, &page, &reference);
}
