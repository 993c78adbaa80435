//! How far a run has got, on standard error: a bar on a terminal, otherwise a plain line every ten seconds, naming the stage of a longer pipeline and the time left for all of it.

use std::fmt::Write as _;
use std::io::{self, IsTerminal, Write};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;
use std::time::{Duration, Instant};

use indicatif::{ProgressBar, ProgressStyle};

/// How often a plain progress line is written when standard error is not a terminal.
pub const LINE_EVERY: Duration = Duration::from_secs(10);

/// Where a run stands in a pipeline of runs (`reproduce`): stage `index` of `count`,
/// and the trials the later stages are expected to run, for the time left overall.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Stage {
    /// 1-based.
    pub index: usize,
    pub count: usize,
    pub name: String,
    pub trials_after: usize,
}

enum Show {
    Hidden,
    Bar(ProgressBar),
    /// The time of the last line written.
    Lines(Mutex<Instant>),
}

/// A run's progress: `total` trials to run now.
pub struct Progress {
    show: Show,
    total: usize,
    done: AtomicUsize,
    start: Instant,
    stage: Option<Stage>,
}

impl Progress {
    /// Progress shown if `show`: as a bar on a terminal, as lines otherwise.
    pub fn new(show: bool, total: usize, stage: Option<Stage>) -> Progress {
        let start = Instant::now();
        let show = match show && total > 0 {
            false => Show::Hidden,
            true if io::stderr().is_terminal() => {
                let bar = ProgressBar::new(total as u64);
                bar.set_style(
                    ProgressStyle::with_template("{prefix}{bar:40} {pos}/{len} trials  {msg}")
                        .expect("the template is valid"),
                );
                if let Some(s) = &stage {
                    bar.set_prefix(format!("{}  ", stage_name(s)));
                }
                Show::Bar(bar)
            }
            true => Show::Lines(Mutex::new(start)),
        };
        let p = Progress {
            show,
            total,
            done: AtomicUsize::new(0),
            start,
            stage,
        };
        if let Show::Lines(_) = p.show {
            p.write_line(0, Duration::ZERO);
        }
        p
    }

    /// One more trial finished.
    pub fn inc(&self) {
        let done = self.done.fetch_add(1, Ordering::Relaxed) + 1;
        let elapsed = self.start.elapsed();
        match &self.show {
            Show::Hidden => {}
            Show::Bar(bar) => {
                bar.set_message(rates(done, self.total, elapsed, self.stage.as_ref()));
                bar.inc(1);
            }
            Show::Lines(last) => {
                let mut last = last.lock().unwrap_or_else(|e| e.into_inner());
                if last.elapsed() >= LINE_EVERY {
                    *last = Instant::now();
                    self.write_line(done, elapsed);
                }
            }
        }
    }

    pub fn finish(&self) {
        if let Show::Bar(bar) = &self.show {
            bar.finish_and_clear();
        }
    }

    /// A line written to standard error is not worth stopping a run for.
    fn write_line(&self, done: usize, elapsed: Duration) {
        let text = line(done, self.total, elapsed, self.stage.as_ref());
        let _ = writeln!(io::stderr(), "{text}");
    }
}

/// "stage 2 of 5: recheck".
fn stage_name(s: &Stage) -> String {
    format!("stage {} of {}: {}", s.index, s.count, s.name)
}

/// A plain progress line: "stage 2 of 5: recheck: 270/2280 trials, 67/s, elapsed 4s,
/// eta 30s, all stages about 2m 10s".
pub fn line(done: usize, total: usize, elapsed: Duration, stage: Option<&Stage>) -> String {
    let mut s = String::new();
    if let Some(st) = stage {
        let _ = write!(s, "{}: ", stage_name(st));
    }
    let _ = write!(s, "{done}/{total} trials");
    let r = rates(done, total, elapsed, stage);
    if !r.is_empty() {
        let _ = write!(s, ", {r}");
    }
    s
}

/// The rate, elapsed time and times left, once a trial has finished to measure by.
fn rates(done: usize, total: usize, elapsed: Duration, stage: Option<&Stage>) -> String {
    let secs = elapsed.as_secs_f64();
    if done == 0 || secs <= 0.0 {
        return String::new();
    }
    let rate = done as f64 / secs;
    let left = |trials: usize| Duration::from_secs_f64(trials as f64 / rate);
    let mut s = format!(
        "{}, elapsed {}, eta {}",
        rounded_rate(rate),
        duration(elapsed),
        duration(left(total.saturating_sub(done)))
    );
    if let Some(st) = stage.filter(|st| st.trials_after > 0) {
        let all = total.saturating_sub(done) + st.trials_after;
        let _ = write!(s, ", all stages about {}", duration(left(all)));
    }
    s
}

/// Trials per second to two or three significant figures ("67/s", "4.2/s"), or
/// seconds per trial when slower than one a second ("12 s/trial").
pub fn rounded_rate(per_second: f64) -> String {
    if per_second >= 10.0 {
        format!("{per_second:.0}/s")
    } else if per_second >= 1.0 {
        format!("{per_second:.1}/s")
    } else {
        format!("{:.0} s/trial", 1.0 / per_second)
    }
}

/// "45s", "2m 10s", "1h 05m", to the nearest second.
pub fn duration(d: Duration) -> String {
    let s = d.as_secs_f64().round() as u64;
    match s {
        0..=59 => format!("{s}s"),
        60..=3599 => format!("{}m {:02}s", s / 60, s % 60),
        _ => format!("{}h {:02}m", s / 3600, s % 3600 / 60),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rates_are_rounded_and_durations_short() {
        assert_eq!(rounded_rate(66.9507), "67/s");
        assert_eq!(rounded_rate(4.249), "4.2/s");
        assert_eq!(rounded_rate(1.0 / 12.2), "12 s/trial");
        assert_eq!(duration(Duration::from_secs(45)), "45s");
        assert_eq!(duration(Duration::from_secs(130)), "2m 10s");
        assert_eq!(duration(Duration::from_secs(3900)), "1h 05m");
    }

    /// The line names the stage, and the time left for all stages counts the later
    /// stages' trials at the rate so far.
    #[test]
    fn a_line_names_its_stage_and_the_time_left_overall() {
        let stage = Stage {
            index: 2,
            count: 5,
            name: "recheck".to_string(),
            trials_after: 1000,
        };
        let l = line(270, 2280, Duration::from_secs(4), Some(&stage));
        // 67.5 trials a second: 2010 left here (30 s), 3010 in all (45 s).
        assert_eq!(
            l,
            "stage 2 of 5: recheck: 270/2280 trials, 68/s, elapsed 4s, eta 30s, all stages \
             about 45s"
        );
        assert_eq!(line(0, 10, Duration::ZERO, None), "0/10 trials");
        let last = Stage {
            trials_after: 0,
            ..stage
        };
        assert!(!line(5, 10, Duration::from_secs(5), Some(&last)).contains("all stages"));
    }
}
