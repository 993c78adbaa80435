//! The spec's rules for `faults`, `alarm`, `alarm_window` and `downgrade` (§5.2, issue 22), each naming the key at fault.

use crate::experiments::Point;
use crate::model::mission::{check_severity, Fault, FaultList};

use super::{SpecError, Validator};

impl Validator<'_> {
    /// A list of `{robot, kind, severity, from}`: each severity a probability, each robot
    /// one of the point's team (`robots` is set before `faults`, in the base and on the
    /// axes alike).
    pub(super) fn faults(
        &mut self,
        key: &str,
        v: &[Fault],
        p: &mut Point,
    ) -> Result<(), SpecError> {
        for (i, f) in v.iter().enumerate() {
            let at = format!("{key}[{i}]");
            check_severity(f.severity).map_err(|m| self.err(&at, m))?;
            if f.robot >= p.robots {
                return Err(self.err(
                    at,
                    format!("robot {} is not in a team of {}", f.robot, p.robots),
                ));
            }
        }
        p.faults = Some(FaultList(v.to_vec()));
        Ok(())
    }

    pub(super) fn alarm(&mut self, key: &str, theta: &f64, p: &mut Point) -> Result<(), SpecError> {
        if !(theta.is_finite() && *theta >= 0.0) {
            return Err(self.err(
                key,
                format!("{theta} is not a relative utility (a number of at least 0)"),
            ));
        }
        p.alarm = Some(*theta);
        Ok(())
    }

    pub(super) fn alarm_window(
        &mut self,
        key: &str,
        w: &u64,
        p: &mut Point,
    ) -> Result<(), SpecError> {
        if *w == 0 || *w > u64::from(u32::MAX) {
            return Err(self.err(
                key,
                format!("must be at least 1 check, and fewer than 2^32, not {w}"),
            ));
        }
        p.alarm_window = Some(*w);
        Ok(())
    }

    pub(super) fn downgrade(&mut self, key: &str, d: &u64, p: &mut Point) -> Result<(), SpecError> {
        if *d > u64::from(u32::MAX) {
            return Err(self.err(key, format!("must be fewer than 2^32 credits, not {d}")));
        }
        p.downgrade = Some(*d);
        Ok(())
    }
}
