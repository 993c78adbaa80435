//! The thesis's experiments as commands, one per entry of the catalog (`dilemma`, `sweep-k`, ...), each with the flags of a sweep.

use clap::error::ErrorKind;
use clap::{ArgMatches, Args, Command, Error, FromArgMatches, Subcommand};

use super::sweep_args::SweepArgs;
use crate::experiments::{BuiltIn, BUILT_IN};

/// A built-in experiment and the flags it was given. Its commands' help is the catalog's
/// `about`, or with `HEADING` only its heading (`slurm`'s list, which names them).
#[derive(Debug)]
pub struct BuiltInSweep<const HEADING: bool> {
    pub experiment: &'static BuiltIn,
    pub args: SweepArgs,
}

impl<const HEADING: bool> FromArgMatches for BuiltInSweep<HEADING> {
    fn from_arg_matches(m: &ArgMatches) -> Result<Self, Error> {
        Self::from_arg_matches_mut(&mut m.clone())
    }

    fn from_arg_matches_mut(m: &mut ArgMatches) -> Result<Self, Error> {
        let Some((name, mut sub)) = m.remove_subcommand() else {
            return Err(Error::raw(
                ErrorKind::MissingSubcommand,
                "a built-in experiment is required",
            ));
        };
        let experiment = BUILT_IN.iter().find(|b| b.name == name).ok_or_else(|| {
            Error::raw(
                ErrorKind::InvalidSubcommand,
                format!("'{name}' is not a built-in experiment"),
            )
        })?;
        Ok(Self {
            experiment,
            args: SweepArgs::from_arg_matches_mut(&mut sub)?,
        })
    }

    fn update_from_arg_matches(&mut self, m: &ArgMatches) -> Result<(), Error> {
        *self = Self::from_arg_matches(m)?;
        Ok(())
    }
}

impl<const HEADING: bool> Subcommand for BuiltInSweep<HEADING> {
    fn augment_subcommands(cmd: Command) -> Command {
        BUILT_IN.iter().fold(cmd, |cmd, b| {
            let about = if HEADING { b.heading() } else { b.about };
            cmd.subcommand(SweepArgs::augment_args(Command::new(b.name)).about(about))
        })
    }

    fn augment_subcommands_for_update(cmd: Command) -> Command {
        Self::augment_subcommands(cmd)
    }

    fn has_subcommand(name: &str) -> bool {
        BUILT_IN.iter().any(|b| b.name == name)
    }
}

#[cfg(test)]
mod tests {
    use clap::Parser;

    use super::super::args::{Cli, Command, SlurmCommand};
    use crate::experiments::BUILT_IN;

    /// Every entry of the catalog is a command, at the top level and under slurm, and its
    /// flags reach the sweep.
    #[test]
    fn every_built_in_experiment_is_a_command() {
        for b in BUILT_IN {
            let cli = Cli::try_parse_from(["cooplearn", b.name, "--trials", "3"]).unwrap();
            let Command::BuiltIn(s) = cli.command else {
                panic!("{} parsed as another command", b.name)
            };
            assert_eq!((s.experiment.name, s.args.trials), (b.name, Some(3)));
            let cli = Cli::try_parse_from(["cooplearn", "slurm", "--tasks", "2", b.name]).unwrap();
            let Command::Slurm(a) = cli.command else {
                panic!("slurm {} parsed as another command", b.name)
            };
            let SlurmCommand::BuiltIn(s) = a.job else {
                panic!("slurm {} parsed as another job", b.name)
            };
            assert_eq!(s.experiment.name, b.name);
        }
        assert!(Cli::try_parse_from(["cooplearn", "policies"]).is_err());
    }
}
