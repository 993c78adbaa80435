//! The spec's rules for `sense_radius` (§5.2 directed search, issue 23) and `changes` (§2, §5.1, issue 22), naming the key at fault.

use crate::experiments::directed::check_sense_radius;
use crate::experiments::Point;

use super::{SpecError, Validator};

impl Validator<'_> {
    pub(super) fn sense_radius(
        &mut self,
        key: &str,
        r: &u64,
        p: &mut Point,
    ) -> Result<(), SpecError> {
        p.sense_radius = Some(check_sense_radius(*r).map_err(|m| self.err(key, m))?);
        Ok(())
    }
}

impl Validator<'_> {
    /// A list of changes of the world (§2, §5.1, issue 22 item 4), kept as it is: every
    /// stage is checked against its point's testbed and step limit once all points are
    /// made (`check_changes`), where both are final.
    pub(super) fn changes(
        &mut self,
        _key: &str,
        v: &[crate::model::testbed::Change],
        p: &mut Point,
    ) -> Result<(), SpecError> {
        p.changes = Some(crate::model::testbed::Changes(v.to_vec()));
        Ok(())
    }
}
