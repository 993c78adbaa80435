//! A point's changes of the world (§2, §5.1, issue 22 item 4): the file `run --changes` reads, the world a trial's mission steps through, and what the changes add to a point's key.

use crate::experiments::Point;
use crate::model::testbed::{Change, ChangeError, Changes, Testbed, World};

/// `--changes`'s parser: a JSON file holding a list of changes, each `{step, obstacle,
/// free}` with rectangles `{x, y, width, height}` (docs/spec-format.md). Whether they fit
/// the testbed is checked with the mission ([`Point::world`]).
pub fn changes_file(path: &str) -> Result<Changes, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("cannot read {path}: {e}"))?;
    serde_json::from_str::<Vec<Change>>(&text)
        .map(Changes)
        .map_err(|e| format!("{path} is not a list of changes {{step, obstacle, free}}: {e}"))
}

impl Point {
    /// Whether the point names changes of the world: then its rows have a `changes`
    /// column (docs/MODEL.md, "Outputs kept as they were").
    pub fn has_change_columns(&self) -> bool {
        self.changes.is_some()
    }

    /// What the point's changes add to its key: nothing when it names none.
    pub(crate) fn changes_key(&self) -> String {
        match &self.changes {
            None => String::new(),
            Some(c) => format!(";changes={c}"),
        }
    }

    /// The changing world of the point's missions on `testbed`, checked against it and
    /// the step limit; `None` for a world that does not change.
    pub fn world(&self, testbed: &Testbed) -> Result<Option<World>, ChangeError> {
        match &self.changes {
            Some(c) if !c.0.is_empty() => World::new(testbed, c, self.max_steps).map(Some),
            _ => Ok(None),
        }
    }
}
