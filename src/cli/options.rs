//! The options `run` was given that its mission does not use: named as warnings, or refused where there is no sharing.

use clap::Parser;

use super::args::{Cli, Command};
use super::error::CliError;
use super::run_args::RunArgs;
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
            _ if !used.sharing => return Err(without_sharing(args.no_sharing, &flag)),
            Param::Policy | Param::Credit | Param::CreditFor | Param::CounterPrior
                if used.k == Some(K::Infinite) =>
            {
                "at k = inf every policy always answers, so the mission is plain map sharing \
                 (the thesis's k = inf); give --k to use it"
                    .to_string()
            }
            Param::Credit | Param::CreditFor => format!(
                "the {} policy keeps no peer counters to credit",
                used.policy.name()
            ),
            Param::CounterPrior => format!(
                "the {} policy keeps no peer counters to start at it",
                used.policy.name()
            ),
            Param::Tau => "tau belongs to the probabilistic policy".to_string(),
            _ => "the mission does not use it".to_string(),
        };
        notes.push(format!("{flag} {value} has no effect: {why}"));
    }
    Ok(notes)
}

/// The error for `flag`, which has no part in a mission without sharing: named after
/// `--no-sharing` when that was given, otherwise after `--policy none`.
fn without_sharing(no_sharing: bool, flag: &str) -> CliError {
    if no_sharing {
        CliError::Flag {
            flag: "no-sharing",
            message: format!(
                "route exchange is off, which {flag} has no part in; leave {flag} out"
            ),
        }
    } else {
        CliError::Flag {
            flag: "policy",
            message: format!(
                "none is no sharing, which {flag} has no part in (as with --no-sharing); \
                 leave {flag} out"
            ),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// What `run` with `flags` (after a small mission's) says of its options without
    /// effect: the notes, or the error's text.
    fn said(flags: &[&str]) -> Result<Vec<String>, String> {
        let mut argv = vec!["cooplearn", "run", "--robots", "2", "--goals", "4"];
        argv.extend_from_slice(flags);
        let Ok(Cli {
            command: Command::Run(args),
        }) = Cli::try_parse_from(argv)
        else {
            panic!("{flags:?} parse")
        };
        no_effect(&args, &Testbed::kirke1998()).map_err(|e| e.to_string())
    }

    const PLAIN: &str = "at k = inf every policy always answers, so the mission is plain map \
                         sharing (the thesis's k = inf); give --k to use it";

    /// At k = inf a credit is never looked at, so what earns one and the counters' prior
    /// have no effect for the reason the policy and credit option have none.
    #[test]
    fn credit_basis_and_prior_at_infinite_k_give_the_k_reason() {
        assert_eq!(
            said(&["--credit-for", "route", "--counter-prior", "1"]),
            Ok(vec![
                format!("--credit-for route has no effect: {PLAIN}"),
                format!("--counter-prior 1 has no effect: {PLAIN}"),
            ])
        );
        assert_eq!(
            said(&["--policy", "global-rg", "--counter-prior", "2.5"]),
            Ok(vec![
                format!("--policy global-rg has no effect: {PLAIN}"),
                format!("--counter-prior 2.5 has no effect: {PLAIN}"),
            ])
        );
    }

    /// Under a global rule there are no peer counters to credit or to start at a prior.
    #[test]
    fn credit_basis_and_prior_under_a_global_rule_name_its_missing_counters() {
        let flags = [
            "--policy",
            "global-c",
            "--k",
            "0.5",
            "--credit",
            "overheard",
            "--credit-for",
            "route",
            "--counter-prior",
            "1",
        ];
        assert_eq!(
            said(&flags),
            Ok(vec![
                "--credit overheard has no effect: the global-c policy keeps no peer counters \
                 to credit"
                    .to_string(),
                "--credit-for route has no effect: the global-c policy keeps no peer counters \
                 to credit"
                    .to_string(),
                "--counter-prior 1 has no effect: the global-c policy keeps no peer counters \
                 to start at it"
                    .to_string(),
            ])
        );
        // Where the counters decide, nothing is said.
        assert_eq!(
            said(&[
                "--k",
                "0.5",
                "--credit-for",
                "route",
                "--counter-prior",
                "1"
            ]),
            Ok(vec![])
        );
    }

    /// Without sharing a flag without effect is an error, named after the flag that
    /// turned sharing off.
    #[test]
    fn without_sharing_the_error_names_what_turned_it_off() {
        assert_eq!(
            said(&["--no-sharing", "--counter-prior", "1"]),
            Err(
                "--no-sharing: route exchange is off, which --counter-prior has no part in; \
                 leave --counter-prior out"
                    .to_string()
            )
        );
        assert_eq!(
            said(&["--no-sharing", "--rgc-when", "new-cue"]),
            Err(
                "--no-sharing: route exchange is off, which --rgc-when has no part in; leave \
                 --rgc-when out"
                    .to_string()
            )
        );
        assert_eq!(
            said(&["--policy", "none", "--credit-for", "route"]),
            Err(
                "--policy: none is no sharing, which --credit-for has no part in (as with \
                 --no-sharing); leave --credit-for out"
                    .to_string()
            )
        );
        // `newest` with `asked` still picks among a robot's own routes.
        assert_eq!(
            said(&[
                "--no-sharing",
                "--rgc-goal",
                "newest",
                "--own-route",
                "asked"
            ]),
            Ok(vec![])
        );
    }
}
