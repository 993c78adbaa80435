//! The spec's rule for `sense_radius` (§5.2 directed search, issue 23), naming the key at fault.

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
