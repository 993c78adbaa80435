//! A spec's figures: the raw `figures` entries and their validation into [`Figure`]s, naming the key at fault (`figures[1].metric`).

use std::collections::BTreeMap;

use serde::Deserialize;

use super::{RawK, Validator};
use crate::experiments::metrics::Metric;
use crate::experiments::params::{Param, Point};
use crate::experiments::plan::{Baseline, Figure, FigureKind};
use crate::experiments::spec_json::SpecError;

/// A figure's `series`: one parameter, or several whose values together name a series.
#[derive(Clone, Debug, PartialEq, Deserialize)]
// Named for what a spec writes, not serde's "data did not match any variant of
// untagged enum RawSeries".
#[serde(
    untagged,
    expecting = "a figure's series must be a parameter's name or a list of names"
)]
enum RawSeries {
    One(String),
    Many(Vec<String>),
}

/// A figure as a spec writes it.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawFigure {
    id: String,
    caption: String,
    kind: FigureKind,
    x: String,
    metric: String,
    series: Option<RawSeries>,
    #[serde(default, rename = "where")]
    filter: BTreeMap<String, serde_json::Value>,
    label: Option<String>,
    confidence: Option<f64>,
}

impl RawFigure {
    /// The texts a figure's picture draws, by key.
    pub(super) fn texts(&self) -> [(&'static str, &str); 3] {
        let label = self.label.as_deref().unwrap_or("");
        [
            ("id", &self.id),
            ("caption", &self.caption),
            ("label", label),
        ]
    }
}

/// The key of field `k` of figure `i`.
fn key(i: usize, k: &str) -> String {
    format!("figures[{i}].{k}")
}

impl Validator<'_> {
    /// The spec's figures, each checked against the sweep's points, no two writing one file.
    pub(super) fn figures(
        &self,
        raw: &[RawFigure],
        confidence: f64,
        points: &[Point],
        baseline: Option<&Baseline>,
    ) -> Result<Vec<Figure>, SpecError> {
        let mut figures = Vec::with_capacity(raw.len());
        for (i, f) in raw.iter().enumerate() {
            figures.push(self.figure(i, f, confidence, points, baseline)?);
        }
        let mut files: Vec<String> = figures.iter().map(Figure::file_name).collect();
        files.sort();
        if let Some(w) = files.windows(2).find(|w| w[0] == w[1]) {
            return Err(self.err("figures", format!("two figures would both write {}", w[0])));
        }
        Ok(figures)
    }

    /// Figure `i`: its parameters and metric named, its filter read, and the points it
    /// would plot checked.
    fn figure(
        &self,
        i: usize,
        f: &RawFigure,
        confidence: f64,
        points: &[Point],
        baseline: Option<&Baseline>,
    ) -> Result<Figure, SpecError> {
        if f.id.trim().is_empty() {
            return Err(self.err(key(i, "id"), "must not be empty"));
        }
        let x = self.figure_param(i, "x", &f.x)?;
        let metric = Metric::from_name(&f.metric).ok_or_else(|| {
            let known: Vec<&str> = Metric::all().map(|m| m.name()).collect();
            self.err(
                key(i, "metric"),
                format!("unknown metric '{}'; known: {}", f.metric, known.join(", ")),
            )
        })?;
        let series = match &f.series {
            None => Vec::new(),
            Some(RawSeries::One(s)) => vec![self.figure_param(i, "series", s)?],
            Some(RawSeries::Many(v)) => v
                .iter()
                .enumerate()
                .map(|(j, s)| self.figure_param(i, &format!("series[{j}]"), s))
                .collect::<Result<_, _>>()?,
        };
        let filter = self.figure_filter(i, f)?;
        if f.kind == FigureKind::Increase && baseline.is_none() {
            return Err(self.err(
                key(i, "kind"),
                "an increase figure needs the spec to have a baseline",
            ));
        }
        let figure = Figure {
            id: f.id.clone(),
            caption: f.caption.clone(),
            kind: f.kind,
            x,
            metric,
            series,
            filter,
            label: f.label.clone().unwrap_or_else(|| f.metric.clone()),
            confidence: self
                .confidence(&key(i, "confidence"), f.confidence.unwrap_or(confidence))?,
        };
        self.check_plotted(i, f, &figure, points, baseline)?;
        Ok(figure)
    }

    /// The parameter `name` that field `k` of figure `i` names.
    fn figure_param(&self, i: usize, k: &str, name: &str) -> Result<Param, SpecError> {
        Param::from_name(name).ok_or_else(|| {
            let known: Vec<&str> = Param::ALL.iter().map(|p| p.name()).collect();
            self.err(
                key(i, k),
                format!("unknown parameter '{name}'; known: {}", known.join(", ")),
            )
        })
    }

    /// Figure `i`'s `where`: each parameter with the text its points print for the value.
    fn figure_filter(&self, i: usize, f: &RawFigure) -> Result<Vec<(Param, String)>, SpecError> {
        let mut filter = Vec::new();
        for (name, v) in &f.filter {
            let p = self.figure_param(i, &format!("where.{name}"), name)?;
            let text = match v {
                serde_json::Value::String(s) => s.clone(),
                serde_json::Value::Number(n) => n.to_string(),
                serde_json::Value::Bool(b) => b.to_string(),
                _ => {
                    return Err(self.err(
                        key(i, &format!("where.{name}")),
                        "must be a number, a string or true/false",
                    ))
                }
            };
            // Normalise numbers as the points print them (0.5, 2 not 2.0).
            let where_key = key(i, &format!("where.{name}"));
            let text = match p {
                Param::K => self.k_value(&where_key, &RawK::Text(text))?.to_string(),
                Param::Tau => match text.parse::<f64>() {
                    Ok(t) => t.to_string(),
                    Err(_) => return Err(self.err(where_key, "must be a number")),
                },
                _ => text,
            };
            filter.push((p, text));
        }
        Ok(filter)
    }

    /// Refuses a figure that would plot nothing: no point selected, only baselines for an
    /// increase, or no numeric x.
    fn check_plotted(
        &self,
        i: usize,
        f: &RawFigure,
        figure: &Figure,
        points: &[Point],
        baseline: Option<&Baseline>,
    ) -> Result<(), SpecError> {
        // The points the figure plots: for an increase, the treatments (points that are
        // not their own baseline).
        let plotted: Vec<&Point> = points
            .iter()
            .filter(|p| figure.selects(p))
            .filter(|p| match (figure.kind, baseline) {
                (FigureKind::Increase, Some(b)) => b.apply(p).id() != p.id(),
                _ => true,
            })
            .collect();
        if plotted.is_empty() {
            if figure.kind == FigureKind::Increase && points.iter().any(|p| figure.selects(p)) {
                return Err(self.err(
                    key(i, "kind"),
                    "every point this figure selects is its own baseline, so it has no \
                     increase to draw; select points the baseline differs from",
                ));
            }
            return Err(self.err(key(i, "where"), "selects no point of the sweep"));
        }
        // A point whose x has no place on the axis (k = inf on a k axis) is left out of
        // the table; a figure none of whose points has one is a mistake.
        if let Some(p) = plotted.iter().find(|p| p.get(figure.x).as_f64().is_none()) {
            if plotted.iter().all(|p| p.get(figure.x).as_f64().is_none()) {
                return Err(self.err(
                    key(i, "x"),
                    format!(
                        "a figure's x must be numeric, but '{}' is {} here",
                        f.x,
                        p.get(figure.x)
                    ),
                ));
            }
        }
        Ok(())
    }
}
