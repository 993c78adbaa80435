//! `run`'s and `watch`'s flags: one for each parameter of the mission, from the parameter table, and what to record.

use std::path::PathBuf;

use clap::Args;

use crate::experiments::params::{mission_params, set_param};
use crate::experiments::Point;
use crate::model::mission::{Fault, FaultList};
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
            pub record: RecordArgs,
        }

        impl RunArgs {
            /// The mission the flags describe, on `testbed` (the one `--testbed` names),
            /// before what has no effect is dropped ([`Point::normalised`]).
            pub(super) fn as_given(&self, testbed: &Testbed) -> Point {
                let mut p = Point::unset();
                let flags = (self, testbed);
                $( set_param!(function flags, &self.$flag, &mut p, $field, $fhow $(($frule))?); )*
                p.fill_faults();
                p.fill_search();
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

/// `--fault`, repeated: the point's faults, if any is given.
fn fault_flags(_: Flags<'_>, faults: &[Fault], p: &mut Point) {
    if !faults.is_empty() {
        p.faults = Some(FaultList(faults.to_vec()));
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
