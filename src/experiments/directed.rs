//! A point's search (§5.2 directed search, issue 23): the mission's exploration and sense radius, and the rule that a sweep naming either has both columns and one naming neither has none.

use crate::experiments::Point;
use crate::model::exploration::{Exploration, DEFAULT_SENSE_RADIUS};

/// `--sense-radius`'s parser and the spec's rule: a whole number of cells, at least 1
/// and below 2^32.
pub fn sense_radius_flag(s: &str) -> Result<u64, String> {
    let r: u64 = s
        .trim()
        .parse()
        .map_err(|_| format!("'{s}' is not a number of cells"))?;
    check_sense_radius(r)
}

/// A sense radius of at least 1 cell and below 2^32.
pub fn check_sense_radius(r: u64) -> Result<u64, String> {
    if r == 0 || r > u64::from(u32::MAX) {
        return Err(format!(
            "must be at least 1 cell, and fewer than 2^32, not {r}"
        ));
    }
    Ok(r)
}

impl Point {
    /// Whether the point names a search or a sense radius: then its rows have both
    /// columns (docs/MODEL.md, "Outputs kept as they were").
    pub fn has_search_columns(&self) -> bool {
        self.search.is_some()
    }

    /// A point that names a search or a sense radius names both: the search random
    /// unless given, the radius [`DEFAULT_SENSE_RADIUS`] unless given under directed
    /// search, and 0 under random search, where it has no effect (so equal missions have
    /// equal keys). A point that names neither is left as it is.
    pub(crate) fn fill_search(&mut self) {
        if self.search.is_none() && self.sense_radius.is_none() {
            return;
        }
        let search = *self.search.get_or_insert_default();
        self.sense_radius = Some(match search {
            Exploration::Random => 0,
            Exploration::Directed => self.sense_radius.unwrap_or(u64::from(DEFAULT_SENSE_RADIUS)),
        });
    }

    /// What the point's search adds to its key: nothing when it names none.
    pub(crate) fn search_key(&self) -> String {
        match self.search {
            None => String::new(),
            Some(s) => format!(
                ";search={};sense_radius={}",
                s.name(),
                self.sense_radius.unwrap_or(0)
            ),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A point that names no search is keyed as before; one that names either names
    /// both, its key says so, and its seeds are its random twin's.
    #[test]
    fn a_point_without_a_search_is_as_it_was() {
        let plain = Point::unset().normalised();
        assert!(!plain.has_search_columns());
        assert!(!plain.key().contains("search"));
        assert_eq!(plain.config().exploration, Exploration::Random);
        let directed = Point {
            search: Some(Exploration::Directed),
            ..Point::unset()
        }
        .normalised();
        assert_eq!(directed.sense_radius, Some(10));
        assert!(directed.key().ends_with(";search=directed;sense_radius=10"));
        assert_eq!(
            directed.seed_key(),
            plain.seed_key(),
            "a search draws no seed"
        );
        assert_eq!(
            (
                directed.config().exploration,
                directed.config().sense_radius
            ),
            (Exploration::Directed, 10)
        );
        let radius_only = Point {
            sense_radius: Some(4),
            ..Point::unset()
        }
        .normalised();
        assert_eq!(
            (radius_only.search, radius_only.sense_radius),
            (Some(Exploration::Random), Some(0)),
            "a radius has no effect under random search"
        );
    }

    #[test]
    fn sense_radius_is_at_least_one_cell() {
        assert_eq!(sense_radius_flag("3"), Ok(3));
        assert!(sense_radius_flag("0")
            .unwrap_err()
            .contains("at least 1 cell"));
        assert!(sense_radius_flag("x").unwrap_err().contains("not a number"));
        assert!(check_sense_radius(1 << 32).is_err());
    }
}
