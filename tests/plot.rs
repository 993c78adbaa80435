//! Figures and testbed pictures through the binary: a sweep draws its figures, the SVG
//! carries the very numbers of its table, `plot` redraws them byte for byte, and bad
//! folders are one-line errors that write nothing.

use std::fs;
use std::path::Path;
use std::process::Output;

use cooplearn::experiments::tables::FigureRow;
use cooplearn::model::testbed::Testbed;
use cooplearn::pictures::{testbed_size, DataPoint, DATA_ID, FIGURE_SIZE, PNG_SCALE};

mod common;
use common::{cooplearn, ok, run_small, scratch};

/// A failure whose whole message is one `error:` line naming `what`.
fn fails_naming(o: &Output, what: &str) {
    assert!(!o.status.success(), "expected a failure");
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(err.starts_with("error: "), "{err}");
    assert!(err.contains(what), "{err}\nshould name {what}");
}

/// The text of a picture's data `<desc>`, found by parsing the SVG as XML.
fn desc_text(svg: &str) -> String {
    let doc = roxmltree::Document::parse(svg).expect("the SVG is well-formed XML");
    let desc = doc
        .descendants()
        .find(|n| n.has_tag_name("desc") && n.attribute("id") == Some(DATA_ID))
        .expect("the SVG has the data desc");
    desc.text().unwrap_or("").to_string()
}

/// A figure's numbers as its `<desc>` records them.
fn desc_points(svg: &str) -> Vec<DataPoint> {
    serde_json::from_str(&desc_text(svg)).expect("the desc is JSON")
}

/// The figure `fig` in `dir` carries exactly the rows of its table, in their order.
fn carries_its_table(dir: &Path, fig: &str) {
    let svg = fs::read_to_string(dir.join(format!("{fig}.svg"))).unwrap();
    let rows = csv_rows(&dir.join(format!("{fig}.csv")));
    let points = desc_points(&svg);
    assert_eq!(points.len(), rows.len(), "{fig}");
    for (p, r) in points.iter().zip(&rows) {
        assert_eq!(p.series, r.series, "{fig}");
        assert_eq!(p.x, r.x.parse::<f64>().unwrap(), "{fig}");
        assert_eq!(p.mean, r.mean, "{fig}");
        assert_eq!(p.ci_low, r.ci_low, "{fig}");
        assert_eq!(p.ci_high, r.ci_high, "{fig}");
    }
}

fn svg_title(svg: &str) -> String {
    let doc = roxmltree::Document::parse(svg).unwrap();
    let title = doc.descendants().find(|n| n.has_tag_name("title")).unwrap();
    title.text().unwrap_or("").to_string()
}

fn png_size(path: &Path) -> (u32, u32) {
    let bytes = fs::read(path).unwrap();
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "{}", path.display());
    let reader = png::Decoder::new(std::io::Cursor::new(bytes))
        .read_info()
        .unwrap();
    (reader.info().width, reader.info().height)
}

fn csv_rows(path: &Path) -> Vec<FigureRow> {
    csv::Reader::from_path(path)
        .unwrap()
        .deserialize()
        .collect::<Result<_, _>>()
        .unwrap()
}

fn pictures(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut files: Vec<(String, Vec<u8>)> = fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.is_file() && p.extension().is_some_and(|x| x == "svg" || x == "png"))
        .map(|p| {
            let name = p.file_name().unwrap().to_string_lossy().to_string();
            (name, fs::read(&p).unwrap())
        })
        .collect();
    files.sort();
    files
}

#[test]
fn a_sweep_draws_its_figures_and_plot_redraws_them_identically() {
    let dir = scratch("sweep");
    ok(&run_small(&dir, &[]));
    for f in ["figA.svg", "figA.png", "figB.svg", "figB.png"] {
        assert!(dir.join(f).is_file(), "{f} was not drawn");
    }
    for fig in ["figA", "figB"] {
        carries_its_table(&dir, fig);
        assert_eq!(
            png_size(&dir.join(format!("{fig}.png"))),
            (FIGURE_SIZE.0 * PNG_SCALE, FIGURE_SIZE.1 * PNG_SCALE)
        );
    }
    // Captions come from the manifest.
    let a = fs::read_to_string(dir.join("figA.svg")).unwrap();
    assert_eq!(svg_title(&a), "Increase in mission time over k = inf");
    assert!(a.contains("increase in mission time (steps)"));
    assert!(a.contains("error bars: 90% t interval (Welch)"));

    let before = pictures(&dir);
    let o = cooplearn(&["plot", dir.to_str().unwrap()]);
    ok(&o);
    assert_eq!(
        String::from_utf8_lossy(&o.stdout).trim(),
        format!("drew 2 figures (SVG and PNG) in {}", dir.display())
    );
    assert_eq!(
        pictures(&dir),
        before,
        "plot redraws the sweep's pictures byte for byte"
    );

    // A table the manifest does not describe is drawn too, titled by its figure column.
    fs::copy(dir.join("figB.csv"), dir.join("figZ.csv")).unwrap();
    ok(&cooplearn(&["plot", dir.to_str().unwrap()]));
    let z = fs::read_to_string(dir.join("figZ.svg")).unwrap();
    assert_eq!(svg_title(&z), "Figure B");
    assert_eq!(
        desc_points(&z),
        desc_points(&fs::read_to_string(dir.join("figB.svg")).unwrap())
    );
    let _ = fs::remove_dir_all(&dir);
}

/// The header the runner writes on a figure table.
const HEADER: &str = "figure,x_name,x,series,metric,mean,ci_low,ci_high,confidence,n,\
                      n_excluded,sd,baseline_mean,treatment_mean,n_baseline,p_value,significant,test,note";

#[test]
fn points_without_a_mean_or_an_interval_are_recorded_as_such() {
    let dir = scratch("gaps");
    // Two series, a point with a mean but no interval, and one with no mean at all: an
    // increase (with its baseline columns) and the same numbers as plain means.
    let points = [
        "k=0.5,8,-1500.5,-4000,999.25",
        "k=0.5,16,250,,",
        "k=0.5,24,,,",
        "k=2,8,0.1,-0.2,0.4",
        "k=2,16,3000,2000,4000",
        "k=3.5,8,12,11,13",
    ];
    let table = |figure: &str, baseline: &str| {
        let lines = points.iter().map(|p| {
            let (series, values) = p.split_once(',').unwrap();
            let (x, ci) = values.split_once(',').unwrap();
            format!("{figure},goals,{x},{series},mission_time,{ci},0.9,3,0,,{baseline}\n")
        });
        format!("{HEADER}\n{}", lines.collect::<String>())
    };
    fs::write(dir.join("figI.csv"), table("I", "100,,3,,,welch,")).unwrap();
    fs::write(dir.join("figM.csv"), table("M", ",,,,,,")).unwrap();
    ok(&cooplearn(&["plot", dir.to_str().unwrap()]));
    for fig in ["figI", "figM"] {
        carries_its_table(&dir, fig);
        let points = desc_points(&fs::read_to_string(dir.join(format!("{fig}.svg"))).unwrap());
        assert_eq!(points[2].mean, None, "{fig}: the point without a mean");
        assert_eq!((points[1].ci_low, points[1].ci_high), (None, None), "{fig}");
    }
    let _ = fs::remove_dir_all(&dir);
}

#[test]
fn shards_wait_for_merge_to_be_drawn() {
    let dir = scratch("shards");
    let (one, two, merged) = (dir.join("1"), dir.join("2"), dir.join("merged"));
    ok(&run_small(&one, &["--shard", "1/2"]));
    ok(&run_small(&two, &["--shard", "2/2"]));
    assert!(pictures(&one).is_empty() && pictures(&two).is_empty());
    let o = cooplearn(&[
        "merge",
        one.to_str().unwrap(),
        two.to_str().unwrap(),
        "--out",
        merged.to_str().unwrap(),
    ]);
    ok(&o);
    assert!(String::from_utf8_lossy(&o.stdout).contains("drew 2 figures"));
    let whole = dir.join("whole");
    ok(&run_small(&whole, &[]));
    assert_eq!(pictures(&merged), pictures(&whole));
    let _ = fs::remove_dir_all(&dir);
}

#[test]
fn testbed_show_draws_a_picture_of_the_expected_size() {
    let dir = scratch("testbed");
    let (png, svg) = (dir.join("t.png"), dir.join("t.svg"));
    let o = cooplearn(&[
        "testbed",
        "show",
        "--png",
        png.to_str().unwrap(),
        "--svg",
        svg.to_str().unwrap(),
    ]);
    ok(&o);
    assert!(
        !String::from_utf8_lossy(&o.stdout).contains("#####"),
        "no text drawing"
    );
    let (w, h) = testbed_size(&Testbed::kirke1998());
    assert_eq!(png_size(&png), (w * PNG_SCALE, h * PNG_SCALE));
    let text = fs::read_to_string(&svg).unwrap();
    let doc = roxmltree::Document::parse(&text).unwrap();
    assert_eq!(
        (
            doc.root_element().attribute("width"),
            doc.root_element().attribute("height")
        ),
        (Some(w.to_string().as_str()), Some(h.to_string().as_str()))
    );
    // The desc holds the map as text, the same drawing `testbed show` prints.
    assert_eq!(desc_text(&text), Testbed::kirke1998().render(false));

    let missing = dir.join("no-such-folder").join("t.png");
    let o = cooplearn(&["testbed", "show", "--png", missing.to_str().unwrap()]);
    fails_naming(&o, &missing.display().to_string());
    let _ = fs::remove_dir_all(&dir);
}

#[test]
fn bad_folders_are_one_line_errors_that_write_nothing() {
    let dir = scratch("bad");
    let d = dir.to_str().unwrap();
    fails_naming(&cooplearn(&["plot", d]), "no figure tables");

    ok(&run_small(&dir, &[]));
    for f in ["figA.svg", "figA.png", "figB.svg", "figB.png"] {
        fs::remove_file(dir.join(f)).unwrap();
    }
    // An unreadable table: named, and no picture is written for the good one either.
    let bad = dir.join("figC.csv");
    fs::write(
        &bad,
        "figure,x_name,x,series,metric,mean,ci_low,ci_high\nC,goals,8,s,m,lots,,\n",
    )
    .unwrap();
    fails_naming(&cooplearn(&["plot", d]), &bad.display().to_string());
    assert!(pictures(&dir).is_empty());
    fs::remove_file(&bad).unwrap();

    // An output that cannot be written.
    fs::create_dir(dir.join("figB.svg")).unwrap();
    fails_naming(
        &cooplearn(&["plot", d]),
        &dir.join("figB.svg").display().to_string(),
    );
    assert!(pictures(&dir).is_empty());
    fs::remove_dir(dir.join("figB.svg")).unwrap();

    // A broken manifest would lose every caption: an error, not a silent fallback.
    fs::write(dir.join("manifest.json"), "{").unwrap();
    fails_naming(&cooplearn(&["plot", d]), "manifest.json");
    assert!(pictures(&dir).is_empty());
    let _ = fs::remove_dir_all(&dir);
}

/// `plot --trials` draws each point's trials beside its interval: the SVG records them,
/// one per trial, and they average to the plotted point (for an increase, each
/// treatment trial minus the baseline mean averages to the increase).
#[test]
fn plot_with_trials_draws_every_trial_of_every_point() {
    let out = scratch("plot-trials");
    ok(&run_small(&out, &[]));
    let plain = fs::read_to_string(out.join("figA.svg")).unwrap();
    assert!(desc_points(&plain).iter().all(|p| p.trials.is_empty()));
    assert!(!desc_text(&plain).contains("trials"));
    let o = out.display().to_string();
    ok(&cooplearn(&["plot", &o, "--trials"]));
    for fig in ["figA", "figB"] {
        carries_its_table(&out, fig);
        let svg = fs::read_to_string(out.join(format!("{fig}.svg"))).unwrap();
        let rows = csv_rows(&out.join(format!("{fig}.csv")));
        for (p, r) in desc_points(&svg).iter().zip(&rows) {
            assert_eq!(p.trials.len(), r.n, "{fig} {}", r.series);
            let mean = p.trials.iter().sum::<f64>() / p.trials.len() as f64;
            let want = r.mean.unwrap();
            assert!(
                (mean - want).abs() <= 1e-6 * want.abs().max(1.0),
                "{fig}: {mean} vs {want}"
            );
        }
        assert!(svg.contains("dots: the trials"), "{fig}");
    }
    // A shard has no finished run, so no trials to draw.
    let shard = scratch("plot-trials-shard");
    ok(&run_small(&shard, &["--shard", "1/2"]));
    fs::copy(out.join("figA.csv"), shard.join("figA.csv")).unwrap();
    let s = shard.display().to_string();
    let r = cooplearn(&["plot", &s, "--trials"]);
    fails_naming(&r, "holds no finished run, so no trials to draw");
}
