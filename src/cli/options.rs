//! The options `run` was given that its mission does not use: named as warnings, or refused where there is no sharing.

use clap::Parser;

use super::{Cli, CliError, Command, RunArgs};
use crate::experiments::params::Param;
use crate::model::policy::K;
use crate::model::testbed::Testbed;

/// The flags set away from their default that the mission they describe does not use
/// ([`Point::normalised`] drops them): each as a note, or as an error without sharing,
/// where `--no-sharing` refuses the same flags.
pub(super) fn no_effect(args: &RunArgs, testbed: &Testbed) -> Result<Vec<String>, CliError> {
    let given = args.as_given(testbed);
    let used = given.clone().normalised();
    let Ok(Cli {
        command: Command::Run(defaults),
    }) = Cli::try_parse_from(["cooplearn", "run"])
    else {
        unreachable!("`run` alone parses")
    };
    let default = defaults.as_given(testbed);
    let mut notes = Vec::new();
    for param in Param::ALL {
        let value = given.get(param);
        if value == used.get(param) || value == default.get(param) {
            continue;
        }
        let flag = format!("--{}", param.name().replace('_', "-"));
        let why = match param {
            _ if !used.sharing => {
                return Err(CliError::Flag {
                    flag: "policy",
                    message: format!(
                        "none is no sharing, which {flag} has no part in (as with \
                         --no-sharing); leave {flag} out"
                    ),
                })
            }
            Param::Policy | Param::Credit if used.k == Some(K::Infinite) => {
                "at k = inf every policy always answers, so the mission is plain map sharing \
                 (the thesis's k = inf); give --k to use it"
                    .to_string()
            }
            Param::Credit => format!(
                "the {} policy keeps no peer counters to credit",
                used.policy.name()
            ),
            Param::Tau => "tau belongs to the probabilistic policy".to_string(),
            _ => "the mission does not use it".to_string(),
        };
        notes.push(format!("{flag} {value} has no effect: {why}"));
    }
    Ok(notes)
}
