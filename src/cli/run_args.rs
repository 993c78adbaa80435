//! `run`'s and `watch`'s flags: one for each parameter of the mission, from the parameter table, and what to record.

use std::path::PathBuf;

use clap::Args;

use crate::experiments::params::{mission_params, set_param};
use crate::experiments::Point;
use crate::model::mission::{
    AlarmRule, Fault, Malfunction, DEFAULT_ALARM_WARMUP, DEFAULT_ALARM_WINDOW,
};
use crate::model::policy::PolicyKind;
use crate::model::testbed::Testbed;

/// `run`'s view of the parameter table: a flag for each parameter, and the point they
/// make.
macro_rules! run_args_view {
    (() $(
        $(#[$doc:meta])*
        $field:ident : $ty:ty $(, $comp:ident : $cty:ty)? {
            default: $default:expr,
            param: $P:ident, $label:literal, nest $nest:literal,
            spec: $raw:ty => $how:ident $(($rule:ident))?, baseline: $bl:ident,
            seed: $seed:ident $(($noun:literal))?,
            flag: $(#[$fattr:meta])* $flag:ident : $fty:ty => $fhow:ident $(($frule:ident))?,
        }
    )*) => {
        /// The parameters of one mission. Defaults are the thesis's Experiment 2.
        #[derive(Debug, Args)]
        pub struct RunArgs {
            $( $(#[$fattr])* pub $flag: $fty, )*
            /// Seed of the mission's random generator (ChaCha8).
            #[arg(long, default_value_t = 1, value_name = "S")]
            pub seed: u64,
            /// Print the result as one JSON object.
            #[arg(long)]
            pub json: bool,
            #[command(flatten)]
            pub malfunction: MalfunctionArgs,
            #[command(flatten)]
            pub record: RecordArgs,
        }

        impl RunArgs {
            /// The mission the flags describe, on `testbed` (the one `--testbed` names),
            /// before what has no effect is dropped ([`Point::normalised`]).
            pub(super) fn as_given(&self, testbed: &Testbed) -> Point {
                let mut p = Point::unset();
                let flags = (self, testbed);
                $( set_param!(function flags, &self.$flag, &mut p, $field, $fhow $(($frule))?); )*
                p
            }
        }
    };
}

mission_params!(run_args_view);

/// The rules of the flags that are not simply their parameter (see `flag: ... =>
/// with(rule)` in the parameter table).
type Flags<'a> = (&'a RunArgs, &'a Testbed);

fn testbed((_, t): Flags<'_>, _: &Option<PathBuf>, p: &mut Point) {
    p.testbed = t.name().to_string();
    p.testbed_hash = format!("{:016x}", t.content_hash());
}

fn sharing(_: Flags<'_>, no_sharing: &bool, p: &mut Point) {
    p.sharing = !no_sharing;
}

/// `--no-sharing` is the policy none.
fn policy((a, _): Flags<'_>, policy: &PolicyKind, p: &mut Point) {
    p.policy = if a.no_sharing {
        PolicyKind::None
    } else {
        *policy
    };
}

/// Faults, the alarm and the downgrade (§5.2, beyond the thesis; docs/MODEL.md,
/// "Faults, the utility alarm and the downgrade"). None of them draws from the mission's
/// generator, so a run without them is the run it always was.
#[derive(Debug, Args)]
pub struct MalfunctionArgs {
    /// A fault, ROBOT:KIND[:SEVERITY][@STEP]: robot ROBOT (from 0) has KIND (slow-motor,
    /// broken-motor, broken-transmitter, damaged-memory or damaged-sensor) of SEVERITY (a
    /// probability, default 1) from step STEP on (default 0). Repeatable.
    #[arg(long = "fault", value_name = "ROBOT:KIND[:SEVERITY][@STEP]")]
    pub faults: Vec<Fault>,
    /// Raise an alarm on a robot whose relative utility (the mean of its peers' counters
    /// of it over the team's mean, §5.2) stays below THETA for --alarm-window checks.
    #[arg(long, value_name = "THETA", value_parser = alarm_flag, allow_hyphen_values = true)]
    pub alarm: Option<f64>,
    /// Checks in a row (one every 100 steps) below THETA that raise an alarm.
    #[arg(long, default_value_t = DEFAULT_ALARM_WINDOW, value_name = "W",
          value_parser = clap::value_parser!(u32).range(1..))]
    pub alarm_window: u32,
    /// Steps before the alarm's first check counts.
    #[arg(long, default_value_t = DEFAULT_ALARM_WARMUP, value_name = "STEPS")]
    pub alarm_warmup: u64,
    /// How much a robot lowers its count of a peer whose route proved incorrect (a
    /// mismatch on replaying it); 0, the thesis's rule, lowers nothing.
    #[arg(long, default_value_t = 0, value_name = "D")]
    pub downgrade: u32,
}

impl MalfunctionArgs {
    /// The faults, alarm and downgrade the flags give.
    pub fn malfunction(&self) -> Malfunction {
        Malfunction {
            faults: self.faults.clone(),
            alarm: self.alarm.map(|theta| AlarmRule {
                theta,
                window: self.alarm_window,
                warmup: self.alarm_warmup,
            }),
            downgrade: self.downgrade,
        }
    }
}

/// `--alarm`'s parser: a relative utility, a number of at least 0.
fn alarm_flag(s: &str) -> Result<f64, String> {
    match s.trim().parse::<f64>() {
        Ok(x) if x >= 0.0 && x.is_finite() => Ok(x),
        _ => Err(format!(
            "'{s}' is not a relative utility (a number of at least 0)"
        )),
    }
}

/// What a run records for analysis, besides its result.
#[derive(Debug, Args)]
pub struct RecordArgs {
    /// Write every event (arrivals, goals, routes learned, RGC, rRGC, CM, SAS, refusals)
    /// here as JSON lines, one object per event.
    #[arg(long, value_name = "FILE")]
    pub trace: Option<PathBuf>,
    /// Write the team's measures over time here as CSV, a row every --every steps.
    #[arg(long, value_name = "FILE")]
    pub series: Option<PathBuf>,
    /// Steps between two rows of --series.
    #[arg(long, default_value_t = 1000, value_name = "N", requires = "series",
          value_parser = clap::value_parser!(u64).range(1..))]
    pub every: u64,
}

/// `cooplearn watch`: the flags of `run`, and where the page goes.
#[derive(Debug, Args)]
pub struct WatchArgs {
    #[command(flatten)]
    pub run: RunArgs,
    /// The page to write: one HTML file that opens offline in a browser.
    #[arg(long, default_value = "mission.html", value_name = "FILE")]
    pub out: PathBuf,
}
