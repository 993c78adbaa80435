//! The claims file's checks that every family of claims shares: the error that names the file and key at fault, and the reading of a point or a grid of points by the parameter table's rules.

use super::point::PointSpec;
use crate::experiments::spec::{read_axis, read_point, RawAxes, RawParams};
use crate::experiments::{Param, ParamValue, SpecError};

/// A claims file that cannot be used, and where the fault is.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("{origin}{place}: {message}")]
pub struct ClaimsError {
    /// The file, or the built-in file's name.
    pub origin: String,
    /// `:line:column` for a fault in the JSON itself, `: key` for a fault in a value.
    pub place: String,
    pub message: String,
}

pub(super) struct Validator<'a> {
    pub(super) origin: &'a str,
}

impl<'a> Validator<'a> {
    /// The checks of the file named `origin`.
    pub(super) fn new(origin: &'a str) -> Validator<'a> {
        Validator { origin }
    }

    pub(super) fn err(&self, key: &str, message: impl Into<String>) -> ClaimsError {
        ClaimsError {
            origin: self.origin.to_string(),
            place: format!(": {key}"),
            message: message.into(),
        }
    }

    /// What every §5.2 family asks of a claim before its tests: a confidence strictly
    /// between 0 and 1, and at least one test.
    pub(super) fn family_claim(
        &self,
        key: &str,
        confidence: f64,
        tests: usize,
    ) -> Result<(), ClaimsError> {
        if !(confidence > 0.0 && confidence < 1.0) {
            return Err(self.err(&format!("{key}.confidence"), "must be between 0 and 1"));
        }
        if tests == 0 {
            return Err(self.err(&format!("{key}.tests"), "lists no tests"));
        }
        Ok(())
    }

    /// A fault the parameter table's own rule found, as this file's.
    fn spec_fault(&self, e: SpecError) -> ClaimsError {
        ClaimsError {
            origin: self.origin.to_string(),
            place: e.key.map(|k| format!(": {k}")).unwrap_or_default(),
            message: e.message,
        }
    }

    /// A count a claim names (robots, goals, M) must be at least 1: a point of none
    /// is no configuration a folder can hold.
    fn counts(&self, key: &str, p: Param, value: ParamValue) -> Result<(), ClaimsError> {
        let counted = [Param::Robots, Param::Goals, Param::ChunkLimit];
        if counted.contains(&p) && value == ParamValue::Int(0) {
            return Err(self.err(key, "must be at least 1"));
        }
        Ok(())
    }

    /// One configuration: the parameters it sets, each read by the parameter table's
    /// rule (the spec's).
    pub(super) fn point(&self, key: &str, raw: &RawParams) -> Result<PointSpec, ClaimsError> {
        let (values, given) = read_point(self.origin, key, raw).map_err(|e| self.spec_fault(e))?;
        for &p in &given {
            self.counts(&format!("{key}.{}", p.name()), p, values.get(p))?;
        }
        let p = PointSpec::of(values, given);
        self.sharing_and_k(key, &p)?;
        Ok(p)
    }

    fn sharing_and_k(&self, key: &str, p: &PointSpec) -> Result<(), ClaimsError> {
        if p.sets(Param::K) && p.get(Param::Sharing) == ParamValue::Bool(false) {
            return Err(self.err(
                key,
                "k has no effect without sharing: give one or the other",
            ));
        }
        Ok(())
    }

    /// Every combination of a grid's values, k outermost, then in [`Param::ALL`] order
    /// (the last varies fastest); each value read by the parameter table's rule.
    pub(super) fn grid(&self, key: &str, raw: &RawAxes) -> Result<Vec<PointSpec>, ClaimsError> {
        let mut axes = raw.lengths();
        if axes.is_empty() {
            return Err(self.err(key, "sets no parameter: name at least one"));
        }
        axes.sort_by_key(|&(p, _)| (p != Param::K, Param::ALL.iter().position(|&a| a == p)));
        let mut points = vec![PointSpec::default()];
        for (param, len) in axes {
            let name = format!("{key}.{}", param.name());
            if len == 0 {
                return Err(self.err(&name, "lists no values"));
            }
            let mut next = Vec::with_capacity(points.len() * len);
            for (n, p) in points.iter().enumerate() {
                let values = read_axis(self.origin, key, param, raw, p.values())
                    .map_err(|e| self.spec_fault(e))?;
                for (i, v) in values.into_iter().enumerate() {
                    let at = format!("{name}[{i}]");
                    // Every point has the same values of an axis: check them once.
                    if n == 0 {
                        self.counts(&at, param, v.get(param))?;
                        if let Some(j) = next
                            .iter()
                            .position(|q: &PointSpec| q.get(param) == v.get(param))
                        {
                            return Err(self
                                .err(&at, format!("repeats {name}[{j}]: each value must differ")));
                        }
                    }
                    next.push(PointSpec::of(v, p.given().iter().copied().chain([param])));
                }
            }
            points = next;
        }
        for p in &points {
            self.sharing_and_k(key, p)?;
        }
        Ok(points)
    }
}
