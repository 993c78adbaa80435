//! Drawing a result folder: every figure table in it, captioned from its manifest.

use std::collections::HashMap;
use std::io;
use std::path::{Path, PathBuf};

use super::figure::{figure_png_with, figure_svg_with, FigureInfo, Marks};
use super::{write_pictures, PlotError};
use crate::experiments::folder::{self, FinishedRun, Manifest, MANIFEST};
use crate::experiments::series;
use crate::experiments::tables::FigureRow;
use crate::experiments::tables::{self, Samples};
use crate::experiments::{Figure, FigureKind, Plan};

/// Reads a figure table.
pub fn read_rows(path: &Path) -> Result<Vec<FigureRow>, PlotError> {
    let mut reader = csv::Reader::from_path(path).map_err(|e| csv_error(path, e))?;
    let headers = reader.headers().map_err(|e| csv_error(path, e))?.clone();
    for column in ["figure", "x", "series", "mean", "ci_low", "ci_high"] {
        if !headers.iter().any(|h| h == column) {
            return Err(PlotError::NotATable {
                path: path.to_path_buf(),
                column,
            });
        }
    }
    reader
        .deserialize()
        .collect::<Result<Vec<FigureRow>, _>>()
        .map_err(|e| csv_error(path, e))
}

/// A CSV fault as one line: the table line and column where the reader names them.
fn csv_error(path: &Path, e: csv::Error) -> PlotError {
    let path = path.to_path_buf();
    let position = e.position().map(|p| format!("line {}: ", p.line()));
    let text = match e.into_kind() {
        csv::ErrorKind::Io(source) => return PlotError::Read { path, source },
        csv::ErrorKind::Deserialize { err, .. } => match err.field() {
            Some(f) => format!("column {}: {}", f + 1, err.kind()),
            None => err.kind().to_string(),
        },
        other => format!("{other:?}"),
    };
    PlotError::Table {
        path,
        message: format!("{}{text}", position.unwrap_or_default()),
    }
}

/// The figures a result folder's manifest describes, by table file name. A folder
/// without a manifest has none; a manifest that does not parse is an error, since
/// drawing without it would silently lose every caption.
fn manifest_figures(dir: &Path) -> Result<Described, PlotError> {
    let path = dir.join(MANIFEST);
    let text = match std::fs::read_to_string(&path) {
        Ok(t) => t,
        Err(e) if e.kind() == io::ErrorKind::NotFound => return Ok(Described::default()),
        Err(source) => return Err(PlotError::Read { path, source }),
    };
    let m: Manifest = match serde_json::from_str(&text) {
        Ok(m) => m,
        Err(source) => return Err(PlotError::Manifest { path, source }),
    };
    let mut figures = HashMap::new();
    for plan in m.plan.table_plans() {
        for f in &plan.figures {
            figures.insert(f.file_name(), f.clone());
        }
    }
    let mut others = HashMap::new();
    if m.series_every.is_some() {
        for f in series::roc_figures(&m.plan) {
            figures.insert(f.file_name(), f);
        }
        others.insert(series::utility_file_name(), utility_info(&m.plan));
    }
    Ok(Described { figures, others })
}

/// What a folder's manifest says of its figure tables: the plan's figures (and the
/// alarm curve's), and the words of tables drawn from a series over no parameter.
#[derive(Default)]
struct Described {
    figures: HashMap<String, Figure>,
    others: HashMap<String, FigureInfo>,
}

/// Figure U1's words: relative utility over the step, each fault's step marked.
fn utility_info(plan: &Plan) -> FigureInfo {
    FigureInfo {
        id: series::UTILITY.to_string(),
        title: series::UTILITY_CAPTION.to_string(),
        kind: FigureKind::Means,
        x_label: "step".to_string(),
        y_label: "relative utility (u / team mean of u)".to_string(),
        marks: Some(Marks {
            at: series::fault_steps(plan)
                .iter()
                .map(|&s| s as f64)
                .collect(),
            meaning: "the step each fault strikes".to_string(),
        }),
    }
}

/// The figure tables in a folder (`fig*.csv`), by name.
fn figure_tables(dir: &Path) -> Result<Vec<PathBuf>, PlotError> {
    let unreadable = |source| PlotError::ReadFolder {
        path: dir.to_path_buf(),
        source,
    };
    let mut tables: Vec<PathBuf> = Vec::new();
    for e in std::fs::read_dir(dir).map_err(unreadable)? {
        let e = e.map_err(unreadable)?;
        let name = e.file_name().to_string_lossy().to_string();
        if name.starts_with("fig") && name.ends_with(".csv") && e.path().is_file() {
            tables.push(e.path());
        }
    }
    tables.sort();
    Ok(tables)
}

/// Draws every figure table in `dir` as `figX.svg` and `figX.png` beside `figX.csv`,
/// with captions and axes from `dir/manifest.json` when it describes the figure.
/// Returns how many figures were drawn. Nothing is written unless all can be.
pub fn plot_dir(dir: &Path) -> Result<usize, PlotError> {
    draw_dir(dir, None)
}

/// [`plot_dir`], with the trials of `dir/trials.csv` drawn beside each point's interval.
/// The folder must hold a finished run; a table its manifest does not describe is
/// drawn without trials.
pub fn plot_dir_with_trials(dir: &Path) -> Result<usize, PlotError> {
    let run = folder::read_finished(dir)
        .map_err(|e| PlotError::Trials {
            path: dir.to_path_buf(),
            message: e.to_string(),
        })?
        .ok_or_else(|| PlotError::Trials {
            path: dir.to_path_buf(),
            message: "holds no finished run, so no trials to draw (a shard's come with merge)"
                .to_string(),
        })?;
    draw_dir(dir, Some(&run))
}

fn draw_dir(dir: &Path, run: Option<&FinishedRun>) -> Result<usize, PlotError> {
    let tables = figure_tables(dir)?;
    if tables.is_empty() {
        return Err(PlotError::NoTables {
            path: dir.to_path_buf(),
        });
    }
    let described = manifest_figures(dir)?;
    let figures = &described.figures;
    let samples = run.map(|r| Samples::new(&r.records, r.manifest.include_censored));
    let mut files: Vec<(PathBuf, Vec<u8>)> = Vec::new();
    for table in &tables {
        let rows = read_rows(table)?;
        let name = table.file_name().unwrap_or_default().to_string_lossy();
        let stem = name.trim_end_matches(".csv").to_string();
        let figure = figures.get(name.as_ref());
        let info = match (figure, described.others.get(name.as_ref())) {
            (Some(f), _) => FigureInfo::from_figure(f),
            (None, Some(info)) => info.clone(),
            (None, None) => FigureInfo::from_rows(&rows, stem.trim_start_matches("fig")),
        };
        let trials = match (run, &samples, figure) {
            // The alarm curve's figures pool missions over θ, not a plan's points:
            // their trials are not the plan's to draw.
            (Some(r), Some(s), Some(f)) if !is_roc(&r.manifest.plan, f) => {
                trial_values(&r.manifest.plan, f, s)
            }
            _ => Vec::new(),
        };
        let svg = figure_svg_with(&info, &rows, &trials).map_err(|m| PlotError::draw(table, m))?;
        let png = figure_png_with(&info, &rows, &trials).map_err(|m| PlotError::draw(table, m))?;
        files.push((table.with_extension("svg"), svg.into_bytes()));
        files.push((table.with_extension("png"), png));
    }
    write_pictures(&files)?;
    Ok(tables.len())
}

/// Whether `f` is one of the alarm curve's figures rather than the plan's own.
fn is_roc(plan: &Plan, f: &Figure) -> bool {
    series::roc_figures(plan)
        .iter()
        .any(|g| g.file_name() == f.file_name())
}

/// The trials of the plan (or of whichever of its parts holds the figure).
fn trial_values(plan: &Plan, f: &Figure, samples: &Samples<'_>) -> Vec<(String, String, Vec<f64>)> {
    let part = plan
        .table_plans()
        .into_iter()
        .find(|p| p.figures.iter().any(|g| g.file_name() == f.file_name()))
        .unwrap_or(plan);
    tables::figure_trials(part, f, samples)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::files::scratch;
    use crate::pictures::figure::tests::rows;

    fn write_csv(path: &Path, rows: &[FigureRow]) {
        crate::experiments::trials::write_atomically(path, rows).unwrap();
    }

    #[test]
    fn a_folder_is_drawn_whole_or_not_at_all() {
        let dir = scratch("whole");
        let e = plot_dir(&dir).unwrap_err();
        assert_eq!(e.path(), &*dir);
        assert!(e.to_string().contains("no figure tables"), "{e}");

        write_csv(&dir.join("figA.csv"), &rows("A", true));
        std::fs::write(dir.join("figB.csv"), "figure,x\n1,2,3\n").unwrap();
        let e = plot_dir(&dir).unwrap_err();
        assert_eq!(e.path(), dir.join("figB.csv"));
        assert!(!e.to_string().contains('\n'), "{e}");
        assert!(!dir.join("figA.svg").exists(), "nothing is written");

        write_csv(&dir.join("figB.csv"), &rows("B", false));
        std::fs::write(dir.join("figC.csv"), "").unwrap();
        let e = plot_dir(&dir).unwrap_err();
        assert_eq!(e.path(), dir.join("figC.csv"));
        std::fs::remove_file(dir.join("figC.csv")).unwrap();

        // A folder where a picture goes: named, and nothing else is written either.
        std::fs::create_dir(dir.join("figB.png")).unwrap();
        let e = plot_dir(&dir).unwrap_err();
        assert_eq!(e.path(), dir.join("figB.png"));
        assert!(!dir.join("figA.svg").exists());
        std::fs::remove_dir(dir.join("figB.png")).unwrap();

        assert_eq!(plot_dir(&dir).unwrap(), 2);
        for f in ["figA.svg", "figA.png", "figB.svg", "figB.png"] {
            assert!(dir.join(f).is_file(), "{f}");
        }
        let leftovers: Vec<_> = std::fs::read_dir(&dir)
            .unwrap()
            .filter_map(|e| e.ok())
            .filter(|e| e.file_name().to_string_lossy().ends_with(".tmp"))
            .collect();
        assert!(leftovers.is_empty());
    }
}
