//! The watch page: one self-contained HTML file that replays a recorded mission on its testbed picture, with its messages, the selected robot's goals and counters, and charts over time.
//!
//! The page carries no per-step poses. It holds the testbed's free cells, each robot's
//! start, the actions as 2 bits per robot per step (base64) and the events as one flat
//! array of numbers, and its script replays the motion as the model does (§3.3.1).
//! Style, script, data and the map are inline: it fetches nothing.

use std::collections::{BTreeMap, HashMap};
use std::fmt::Write as _;

use serde::Serialize;
use strum::IntoEnumIterator;

use crate::model::mission::{FaultKind, MissionResult};
use crate::model::record::{Event, EventKind, Recording};
use crate::model::testbed::{Cue, Testbed, World};
use crate::pictures::svg::escape_text;

const TEMPLATE: &str = include_str!("page.html");
const STYLE: &str = include_str!("watch.css");
const SCRIPT: &str = include_str!("watch.js");

/// The testbed as its picture draws it (an SVG), and where its grid lies in it: the
/// top-left corner of cell (0, 0) and the side of a cell, in the SVG's pixels.
#[derive(Clone, Debug)]
pub struct MapPicture {
    pub svg: String,
    pub width: u32,
    pub height: u32,
    pub x0: f64,
    pub y0: f64,
    pub cell: f64,
}

/// One recorded mission, as the page needs it.
pub struct Watched<'a, C: Serialize> {
    pub testbed: &'a Testbed,
    /// The run's configuration (shown, and read for the number of goals a chart's axis
    /// needs; what the model did is read from the recording alone).
    pub config: &'a C,
    pub seed: u64,
    pub result: &'a MissionResult,
    /// A recording with its actions.
    pub recording: &'a Recording,
    /// The world's changes, if it changes (§5.1).
    pub world: Option<&'a World>,
}

/// A page that cannot be made.
#[derive(Debug, thiserror::Error, PartialEq, Eq)]
pub enum WatchError {
    #[error("the mission was recorded without its actions, which the page replays")]
    NoActions,
}

/// The page's data, as the script reads it from `#mission-data`.
#[derive(Serialize)]
struct PageData<'a, C: Serialize> {
    format: u32,
    testbed: TestbedData<'a>,
    map: MapGeometry,
    robots: usize,
    /// Each robot's start cell and heading (0 north, 1 east, 2 south, 3 west).
    starts: Vec<[usize; 3]>,
    steps: u64,
    seed: u64,
    config: &'a C,
    /// Event kinds by code (their order in [`EventKind`]), and each kind's fields in the order they follow the robot.
    kinds: Vec<&'static str>,
    /// Fault kinds by code (§5.2), as a `fault` event's `fault` names them.
    fault_kinds: Vec<&'static str>,
    fields: BTreeMap<&'static str, Vec<&'static str>>,
    /// The fields, by kind, whose numbers index `reals`, and the table itself.
    real_fields: BTreeMap<&'static str, Vec<&'static str>>,
    reals: Vec<f64>,
    actions_count: u64,
    /// base64 of the packed actions (see [`crate::model::record::ActionLog`]).
    actions: String,
    /// base64 of the events as numbers, each a zigzag LEB128 varint: per event the steps
    /// since the previous event, the kind's code, the robot, then its fields.
    events: String,
    events_count: usize,
    /// A changing world's stages after the first (§5.1), in order: the free cells of
    /// each, as `testbed.free` has the first's; a `change` event names its stage.
    stages: Vec<String>,
}

#[derive(Serialize)]
struct TestbedData<'a> {
    name: &'a str,
    width: usize,
    height: usize,
    /// Row by row, `.` where a robot may stand, `#` elsewhere (obstacles and cues).
    free: String,
    /// By cue id: letter, colour, x, y.
    cues: Vec<(char, &'static str, usize, usize)>,
}

#[derive(Serialize)]
struct MapGeometry {
    width: u32,
    height: u32,
    x0: f64,
    y0: f64,
    cell: f64,
}

/// An event as the page's numbers: its kind, then its fields by name. Cues are ids,
/// "no robot" is -1 and flags are bits; a real number (a counter's value) is the index
/// of its entry in the page's table of reals, and is listed in `reals`.
fn encode(
    e: &Event,
    cue: &impl Fn(Cue) -> i64,
    real: &mut impl FnMut(f64) -> i64,
) -> Vec<(&'static str, i64)> {
    let bit = |b: bool, v: i64| if b { v } else { 0 };
    match *e {
        Event::Arrive { cue: c, .. } => vec![("cue", cue(c))],
        Event::Achieve {
            cue: c,
            root,
            subgoal,
            ..
        } => vec![
            ("cue", cue(c)),
            ("root", cue(root)),
            ("subgoal", subgoal as i64),
        ],
        Event::Finish { .. } | Event::Abstain { .. } => vec![],
        Event::Goal {
            cue: c,
            root,
            offered_by,
            subgoal,
            ..
        } => vec![
            ("cue", cue(c)),
            ("root", cue(root)),
            ("offered_by", offered_by.map_or(-1, |r| r as i64)),
            ("subgoal", subgoal as i64),
        ],
        Event::Redundant { cue: c, root, .. } => vec![("cue", cue(c)), ("root", cue(root))],
        Event::Learn {
            head,
            tail,
            len,
            map_contribution,
            subgoal,
            mission_goal,
            ..
        } => vec![
            ("head", cue(head)),
            ("tail", cue(tail)),
            ("len", len as i64),
            (
                "flags",
                bit(map_contribution, 1) | bit(subgoal, 2) | bit(mission_goal, 4),
            ),
        ],
        Event::Counter {
            peer,
            credits,
            value,
            ..
        } => vec![
            ("peer", peer as i64),
            ("credits", credits as i64),
            ("value", real(value)),
        ],
        Event::End { x, y, heading, .. } => vec![
            ("x", x as i64),
            ("y", y as i64),
            ("heading", heading as i64),
        ],
        Event::Seek { .. }
        | Event::Change { .. }
        | Event::Displace { .. }
        | Event::Fault { .. }
        | Event::Stall { .. }
        | Event::Utility { .. }
        | Event::Alarm { .. } => encode_chapter5(e, cue, real),
        _ => encode_message(e, cue),
    }
}

/// An event of chapter 5's proposals (§5.2: directed search, faults and the alarm; §5.1:
/// a world that changes) as
/// the page's numbers, as [`encode`] does the thesis's own.
fn encode_chapter5(
    e: &Event,
    cue: &impl Fn(Cue) -> i64,
    real: &mut impl FnMut(f64) -> i64,
) -> Vec<(&'static str, i64)> {
    match *e {
        // A stall's run follows ([`runs`]).
        Event::Alarm { .. } | Event::Stall { .. } => vec![],
        Event::Seek { goal, .. } => vec![("goal", cue(goal))],
        Event::Change { stage, .. } => vec![("stage", stage as i64)],
        Event::Displace { x, y, .. } => vec![("x", x as i64), ("y", y as i64)],
        Event::Fault {
            fault,
            severity,
            from,
            ..
        } => {
            let code = FaultKind::ALL.iter().position(|&k| k == fault);
            vec![
                ("fault", code.expect("every kind is in ALL") as i64),
                ("severity", real(severity)),
                ("from", from as i64),
            ]
        }
        Event::Utility { relative, .. } => vec![("relative", real(relative))],
        _ => unreachable!("{:?} is not one of chapter 5's events", e.kind()),
    }
}

/// A message on the bus (and a refusal to send one) as the page's numbers, as
/// [`encode`] does a robot's own events.
fn encode_message(e: &Event, cue: &impl Fn(Cue) -> i64) -> Vec<(&'static str, i64)> {
    let bit = |b: bool, v: i64| if b { v } else { 0 };
    match *e {
        Event::Rgc { goal, subgoal, .. } => vec![("goal", cue(goal)), ("subgoal", subgoal as i64)],
        // An rRGC answers the RGC just before it: the page takes `to` and `goal` from it.
        Event::RRgc {
            head, len, first, ..
        } => vec![
            ("head", cue(head)),
            ("len", len as i64),
            ("first", first as i64),
        ],
        Event::Sas {
            to,
            goal,
            head,
            len,
            ..
        } => vec![
            ("to", to as i64),
            ("goal", cue(goal)),
            ("head", cue(head)),
            ("len", len as i64),
        ],
        Event::Refuse {
            to,
            at_zero,
            finished,
            ..
        } => vec![
            ("to", to as i64),
            ("flags", bit(at_zero, 1) | bit(finished, 2)),
        ],
        Event::Cm { to, goal, head, .. } => {
            vec![("to", to as i64), ("goal", cue(goal)), ("head", cue(head))]
        }
        Event::Count { value, .. } => vec![("value", value as i64)],
        // Task co-operation (§5.2's RTC): the RTC, its acceptance and the transfer name
        // the other robot and the goal; a new leader is its robot alone.
        Event::Rtc { to, goal, .. }
        | Event::RRtc { to, goal, .. }
        | Event::Transfer { to, goal, .. } => vec![("to", to as i64), ("goal", cue(goal))],
        Event::Leader { .. } => vec![],
        _ => unreachable!(
            "{:?} is a robot's own event, which encode() writes",
            e.kind()
        ),
    }
}

/// Appends `v` as a zigzag LEB128 varint: small numbers of either sign take one byte.
fn varint(out: &mut Vec<u8>, v: i64) {
    let mut z = ((v << 1) ^ (v >> 63)) as u64;
    while z >= 0x80 {
        out.push((z as u8 & 0x7f) | 0x80);
        z >>= 7;
    }
    out.push(z as u8);
}

/// The fields, by event kind, that are indexes into the page's table of reals.
const REAL_FIELDS: &[(&str, &str)] = &[
    ("counter", "value"),
    ("fault", "severity"),
    ("utility", "relative"),
];

/// The events as numbers, as the page reads them.
struct EncodedEvents {
    /// Events written (a run of stalls is one).
    count: usize,
    bytes: Vec<u8>,
    /// Each kind's field names in the order they follow the robot.
    fields: BTreeMap<&'static str, Vec<&'static str>>,
    /// The fields, by kind, that are indexes into `reals`.
    real_fields: BTreeMap<&'static str, Vec<&'static str>>,
    /// The real numbers the events name, each once, in order of first use.
    reals: Vec<f64>,
}

/// Whether an event is one a robot may tell at every step for a while (§5.2: a stall
/// while its motor is broken, a seek while it walks to a goal in view), which the page
/// gets as runs.
fn runs_of(e: &Event) -> bool {
    matches!(e, Event::Stall { .. } | Event::Seek { .. })
}

/// The events as the page gets them: a robot's stalls, and its seeks of one goal, in
/// consecutive steps as one run, at its first step with the number of steps it lasts;
/// every other event as it is (with a run of 0).
fn runs(events: &[(u64, Event)]) -> Vec<(u64, Event, u64)> {
    let mut out: Vec<(u64, Event, u64)> = Vec::with_capacity(events.len());
    // By robot and kind code: the open run's place in `out` and the step it last covered.
    let mut open: HashMap<(usize, usize), (usize, u64)> = HashMap::new();
    for &(step, e) in events {
        if !runs_of(&e) {
            out.push((step, e, 0));
            continue;
        }
        let key = (e.robot(), e.kind() as usize);
        if let Some((at, last)) = open.get_mut(&key) {
            if *last + 1 == step && out[*at].1 == e {
                out[*at].2 += 1;
                *last = step;
                continue;
            }
        }
        open.insert(key, (out.len(), step));
        out.push((step, e, 1));
    }
    out
}

/// The events as varints, and each kind's field names in the order they follow.
fn encode_events(testbed: &Testbed, events: &[(u64, Event)]) -> EncodedEvents {
    let ids: HashMap<Cue, i64> = testbed
        .cues()
        .iter()
        .enumerate()
        .map(|(i, &c)| (c, i as i64))
        .collect();
    let cue = |c: Cue| ids[&c];
    let mut reals = Vec::new();
    // By bits, so each value the mission had is told exactly (JSON numbers round-trip
    // an f64 in JavaScript).
    let mut real_ids: HashMap<u64, i64> = HashMap::new();
    let mut real = |x: f64| {
        *real_ids.entry(x.to_bits()).or_insert_with(|| {
            reals.push(x);
            reals.len() as i64 - 1
        })
    };
    let mut fields = BTreeMap::new();
    let mut bytes = Vec::with_capacity(events.len() * 6);
    let mut last = 0;
    let mut rgc = None;
    let runs = runs(events);
    for (step, e, run) in &runs {
        match *e {
            Event::Rgc { robot, goal, .. } => rgc = Some((*step, robot, goal)),
            Event::RRgc { to, goal, .. } => assert_eq!(
                rgc,
                Some((*step, to, goal)),
                "an rRGC follows the RGC it answers"
            ),
            _ => {}
        }
        let kind = e.kind();
        let mut values = encode(e, &cue, &mut real);
        if runs_of(e) {
            values.push(("run", *run as i64));
        }
        fields
            .entry(kind.name())
            .or_insert_with(|| values.iter().map(|(name, _)| *name).collect());
        for v in [(step - last) as i64, kind as i64, e.robot() as i64] {
            varint(&mut bytes, v);
        }
        for (_, v) in values {
            varint(&mut bytes, v);
        }
        last = *step;
    }
    let mut real_fields: BTreeMap<&'static str, Vec<&'static str>> = BTreeMap::new();
    for &(kind, field) in REAL_FIELDS {
        real_fields.entry(kind).or_default().push(field);
    }
    EncodedEvents {
        count: runs.len(),
        bytes,
        fields,
        real_fields,
        reals,
    }
}

/// Standard base64 with padding, what the page's `atob` reads.
fn base64(bytes: &[u8]) -> String {
    use ::base64::Engine as _;
    ::base64::engine::general_purpose::STANDARD.encode(bytes)
}

/// The template with each `{{NAME}}` replaced once, never looking inside what was put in.
fn fill(template: &str, values: &[(&str, &str)]) -> String {
    let mut out =
        String::with_capacity(template.len() + values.iter().map(|v| v.1.len()).sum::<usize>());
    let mut rest = template;
    while let Some(open) = rest.find("{{") {
        let close = rest[open..]
            .find("}}")
            .map(|c| open + c)
            .expect("a closed placeholder");
        let name = &rest[open + 2..close];
        let value = values
            .iter()
            .find(|(n, _)| *n == name)
            .unwrap_or_else(|| panic!("no value for {{{{{name}}}}}"));
        out.push_str(&rest[..open]);
        out.push_str(value.1);
        rest = &rest[close + 2..];
    }
    out.push_str(rest);
    out
}

/// The SVG as HTML embeds it: the XML prolog and namespace are implied there, and
/// leaving the namespace out keeps the page free of any URL.
fn inline_svg(svg: &str) -> String {
    let start = svg.find("<svg").unwrap_or(0);
    svg[start..].replacen(" xmlns=\"http://www.w3.org/2000/svg\"", "", 1)
}

/// What the page says about the mission's size.
fn size_line<C: Serialize>(w: &Watched<'_, C>, data_bytes: usize) -> String {
    let r = w.result;
    let t = w.testbed;
    let mut s = format!(
        "{} robots, {} goals each, on testbed {} ({} \u{d7} {} cells, {} cues), seed {}. ",
        r.robots.len(),
        w.recording
            .events()
            .iter()
            .filter(|(step, e)| *step == 0 && matches!(e, Event::Goal { robot: 0, .. }))
            .count(),
        t.name(),
        t.width(),
        t.height(),
        t.cues().len(),
        w.seed
    );
    match r.mission_time {
        Some(time) => write!(s, "Mission time {} steps", thousands(time)),
        None => write!(
            s,
            "Censored: goals left after the {}-step limit",
            thousands(r.steps_run)
        ),
    }
    .expect("writing to a string");
    write!(
        s,
        "; {} robot actions and {} events, recorded in {} kB.",
        thousands(r.robot_steps),
        thousands(w.recording.events().len() as u64),
        thousands(data_bytes.div_ceil(1000) as u64)
    )
    .expect("writing to a string");
    s
}

fn thousands(n: u64) -> String {
    let digits = n.to_string();
    let mut out = String::new();
    for (i, ch) in digits.chars().enumerate() {
        if i > 0 && (digits.len() - i).is_multiple_of(3) {
            out.push(',');
        }
        out.push(ch);
    }
    out
}

/// The testbed as the page draws and moves robots on it.
/// Row by row, `.` where a robot may stand on `t`, `#` elsewhere.
fn free_cells(t: &Testbed) -> String {
    let mut free = String::with_capacity(t.width() * t.height());
    for y in 0..t.height() {
        for x in 0..t.width() {
            free.push(if t.cell(t.index(x, y)).is_free() {
                '.'
            } else {
                '#'
            });
        }
    }
    free
}

fn testbed_data(t: &Testbed) -> TestbedData<'_> {
    let free = free_cells(t);
    let mut cues = vec![(' ', "", 0, 0); t.cues().len()];
    for y in 0..t.height() {
        for x in 0..t.width() {
            if let Some(id) = t.cell(t.index(x, y)).as_cue() {
                let c = t.cue(id);
                cues[id.index()] = (c.letter, c.colour.name(), x, y);
            }
        }
    }
    TestbedData {
        name: t.name(),
        width: t.width(),
        height: t.height(),
        free,
        cues,
    }
}

/// The watch page of a recorded mission, with the testbed drawn as `map`.
pub fn page<C: Serialize>(w: &Watched<'_, C>, map: &MapPicture) -> Result<String, WatchError> {
    let log = w.recording.actions().ok_or(WatchError::NoActions)?;
    let t = w.testbed;
    let encoded = encode_events(t, w.recording.events());
    let data = PageData {
        // 2: the model's own counters, goal-list removals and answers are recorded.
        format: 2,
        testbed: testbed_data(t),
        map: MapGeometry {
            width: map.width,
            height: map.height,
            x0: map.x0,
            y0: map.y0,
            cell: map.cell,
        },
        robots: w.result.robots.len(),
        starts: t.starts()[..w.result.robots.len()]
            .iter()
            .map(|s| [s.x, s.y, s.heading as usize])
            .collect(),
        steps: w.result.steps_run,
        seed: w.seed,
        config: w.config,
        kinds: EventKind::iter().map(|k| k.name()).collect(),
        fault_kinds: FaultKind::ALL.iter().map(|k| k.name()).collect(),
        fields: encoded.fields,
        real_fields: encoded.real_fields,
        reals: encoded.reals,
        actions_count: log.len(),
        actions: base64(log.bytes()),
        events: base64(&encoded.bytes),
        events_count: encoded.count,
        stages: w
            .world
            .map(|world| {
                world
                    .stages()
                    .iter()
                    .map(|s| free_cells(&s.testbed))
                    .collect()
            })
            .unwrap_or_default(),
    };
    // `<` only occurs inside JSON strings, where \u003c reads the same, so no `</script>`
    // in a testbed's name can end the data early.
    let json = serde_json::to_string(&data)
        .expect("the page data serialises")
        .replace('<', "\\u003c");
    let title = escape_text(&format!(
        "cooplearn watch: {} robots on {}, seed {}",
        w.result.robots.len(),
        t.name(),
        w.seed
    ));
    let size = escape_text(&size_line(w, json.len()));
    Ok(fill(
        TEMPLATE,
        &[
            ("TITLE", &title),
            ("SIZE", &size),
            ("STYLE", STYLE),
            ("MAP", &inline_svg(&map.svg)),
            ("DATA", &json),
            ("SCRIPT", SCRIPT),
        ],
    ))
}
