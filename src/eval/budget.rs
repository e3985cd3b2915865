//! The gaze error budget, measured: the accuracy experiment ([`super::gaze`]) with every
//! source of [`crate::sim::budget`] alone and with each removed, for both methods; which
//! source makes the error, and what removing it would leave. The runs are independent and
//! seeded, so they run on as many threads as there are cores, with the same result.

use serde::Serialize;

use super::gaze::{self, GazeExperiment, GazeRunError};
use crate::machine::Verified;
use crate::sim::budget::{GazeBudget, Source};

/// The methods, in column order.
pub const METHODS: [&str; 2] = ["pinhole", "paper-fov"];

/// Mean Euclidean error of both methods (pinhole, paper-fov), metres; `None` where the
/// source is not one of the method's.
pub type PerMethod = [Option<f64>; 2];

/// One source's row.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct SourceRow {
    /// The source.
    pub source: Source,
    /// The error with this source alone.
    pub alone_m: PerMethod,
    /// The error with every source but this one.
    pub removed_m: PerMethod,
}

/// The whole budget.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct BudgetReport {
    /// The experiment's size: subjects, targets.
    pub size: [usize; 2],
    /// Seed.
    pub seed: u64,
    /// The budget measured.
    pub budget: GazeBudget,
    /// Every source on.
    pub total_m: PerMethod,
    /// Every source off.
    pub none_m: PerMethod,
    /// One row per source.
    pub rows: Vec<SourceRow>,
}

/// What one run of the experiment is: a budget.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Run {
    Total,
    None,
    Alone(Source),
    Removed(Source),
}

impl BudgetReport {
    /// What the total would be if the sources were independent and added in quadrature:
    /// `sqrt(none² + Σ (alone² − none²))` per method. Every run of a method carries its
    /// error without noise (`none`, the paper-fov method's own), so each source's own part
    /// of its "alone" run is `alone² − none²`.
    pub fn quadrature_m(&self) -> [f64; 2] {
        std::array::from_fn(|k| {
            let none = self.none_m[k].unwrap_or(0.0);
            let own: f64 = self
                .rows
                .iter()
                .filter(|r| r.source != Source::PaperFov)
                .filter_map(|r| r.alone_m[k])
                .map(|e| (e * e - none * none).max(0.0))
                .sum();
            (none * none + own).sqrt()
        })
    }

    /// The sources by how much the error of method `k` falls when each is removed, largest
    /// first.
    pub fn ranked(&self, k: usize) -> Vec<(Source, f64)> {
        let total = self.total_m[k].unwrap_or(0.0);
        let mut ranked: Vec<(Source, f64)> = self
            .rows
            .iter()
            .filter_map(|r| r.removed_m[k].map(|e| (r.source, total - e)))
            .collect();
        ranked.sort_by(|a, b| b.1.total_cmp(&a.1));
        ranked
    }
}

/// Runs the experiment `experiment` (its noise's gaze budget is the one measured) once with
/// every source, once with none, and with each source alone and removed; on up to `threads`
/// threads.
pub fn run(
    experiment: &GazeExperiment,
    verified: &Verified,
    threads: usize,
) -> Result<BudgetReport, GazeRunError> {
    let noisy: Vec<Source> = Source::ALL
        .into_iter()
        .filter(|s| *s != Source::PaperFov)
        .collect();
    let mut runs = vec![Run::Total, Run::None];
    runs.extend(noisy.iter().map(|s| Run::Alone(*s)));
    runs.extend(noisy.iter().map(|s| Run::Removed(*s)));
    let budget = experiment.noise.gaze;
    let errors = parallel(&runs, threads.max(1), |run| {
        let gaze = match *run {
            Run::Total => budget,
            Run::None => GazeBudget::off(),
            Run::Alone(s) => budget.only(s),
            Run::Removed(s) => budget.without(s),
        };
        let mut e = *experiment;
        e.noise.gaze = gaze;
        let report = gaze::run(&e, verified, &mut |_, _| {})?;
        Ok::<_, GazeRunError>(std::array::from_fn(|k| report.methods[k].euclidean_m.mean))
    })?;
    let of = |run: Run| -> [f64; 2] {
        runs.iter()
            .position(|r| *r == run)
            .map_or([0.0; 2], |i| errors[i])
    };
    let both = |e: [f64; 2]| e.map(Some);
    let mut rows: Vec<SourceRow> = noisy
        .iter()
        .map(|s| SourceRow {
            source: *s,
            alone_m: both(of(Run::Alone(*s))),
            removed_m: both(of(Run::Removed(*s))),
        })
        .collect();
    // The paper's method alone is its error without noise; removed, the pinhole's.
    rows.push(SourceRow {
        source: Source::PaperFov,
        alone_m: [None, Some(of(Run::None)[1])],
        removed_m: [None, Some(of(Run::Total)[0])],
    });
    Ok(BudgetReport {
        size: [experiment.subjects, experiment.targets],
        seed: experiment.seed,
        budget,
        total_m: both(of(Run::Total)),
        none_m: both(of(Run::None)),
        rows,
    })
}

/// `f` on every item, on up to `threads` scoped threads taking items in turn; the results in
/// item order, or the first error.
pub(crate) fn parallel<T: Sync, R: Send, E: Send>(
    items: &[T],
    threads: usize,
    f: impl Fn(&T) -> Result<R, E> + Sync,
) -> Result<Vec<R>, E> {
    let next = std::sync::atomic::AtomicUsize::new(0);
    let mut results: Vec<(usize, Result<R, E>)> = std::thread::scope(|scope| {
        let workers: Vec<_> = (0..threads.min(items.len()))
            .map(|_| {
                scope.spawn(|| {
                    let mut done = Vec::new();
                    loop {
                        let i = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                        let Some(item) = items.get(i) else {
                            return done;
                        };
                        done.push((i, f(item)));
                    }
                })
            })
            .collect();
        workers
            .into_iter()
            .flat_map(|w| w.join().unwrap_or_default())
            .collect()
    });
    results.sort_by_key(|(i, _)| *i);
    results.into_iter().map(|(_, r)| r).collect()
}

/// The budget as a table for people, in millimetres.
pub fn table(report: &BudgetReport) -> String {
    let mm = |e: Option<f64>| e.map_or("-".to_string(), |v| format!("{:.1}", v * 1000.0));
    let [subjects, targets] = report.size;
    let mut out = format!(
        "3D gaze error budget: {subjects} subjects x {targets} targets, seed {}, mean Euclidean error in mm\n\n",
        report.seed
    );
    out += &format!(
        "{:<22}{:>12}{:>12}{:>14}{:>14}\n",
        "source", "alone", "", "removed", ""
    );
    out += &format!(
        "{:<22}{:>12}{:>12}{:>14}{:>14}\n",
        "", METHODS[0], METHODS[1], METHODS[0], METHODS[1]
    );
    for r in &report.rows {
        out += &format!(
            "{:<22}{:>12}{:>12}{:>14}{:>14}\n",
            r.source.name(),
            mm(r.alone_m[0]),
            mm(r.alone_m[1]),
            mm(r.removed_m[0]),
            mm(r.removed_m[1])
        );
    }
    out += &format!(
        "{:<22}{:>12}{:>12}\n",
        "every source",
        mm(report.total_m[0]),
        mm(report.total_m[1])
    );
    out += &format!(
        "{:<22}{:>12}{:>12}\n",
        "no source",
        mm(report.none_m[0]),
        mm(report.none_m[1])
    );
    let q = report.quadrature_m();
    out += &format!(
        "{:<22}{:>12}{:>12}\n",
        "alone, in quadrature",
        mm(Some(q[0])),
        mm(Some(q[1]))
    );
    out += "\nremoving each source, the error falls the most with (paper-fov):\n";
    for (s, drop) in report.ranked(1).iter().take(3) {
        out += &format!("  {:<22}{:>8.1} mm\n", s.name(), drop * 1000.0);
    }
    out
}

/// The budget as CSV: one row per source and the totals, metres.
pub fn csv(report: &BudgetReport) -> String {
    let v = |e: Option<f64>| e.map_or(String::new(), |v| v.to_string());
    let mut out = String::from(
        "source,alone_pinhole_m,alone_paper_fov_m,removed_pinhole_m,removed_paper_fov_m\n",
    );
    for r in &report.rows {
        out += &format!(
            "{},{},{},{},{}\n",
            r.source.name(),
            v(r.alone_m[0]),
            v(r.alone_m[1]),
            v(r.removed_m[0]),
            v(r.removed_m[1])
        );
    }
    out += &format!(
        "every source,{},{},,\n",
        v(report.total_m[0]),
        v(report.total_m[1])
    );
    out += &format!(
        "no source,{},{},,\n",
        v(report.none_m[0]),
        v(report.none_m[1])
    );
    out
}

/// Each source's error alone and the total with it removed, both methods, in millimetres.
pub fn chart(report: &BudgetReport) -> super::svg::Chart {
    let bar = |e: Option<f64>| {
        e.map(|v| super::svg::Bar {
            value: v * 1000.0,
            error: 0.0,
        })
    };
    let mut groups: Vec<(String, Vec<Option<super::svg::Bar>>)> = report
        .rows
        .iter()
        .map(|r| {
            (
                r.source.name().to_string(),
                vec![
                    bar(r.alone_m[0]),
                    bar(r.alone_m[1]),
                    bar(r.removed_m[0]),
                    bar(r.removed_m[1]),
                ],
            )
        })
        .collect();
    groups.push((
        "every source".to_string(),
        vec![bar(report.total_m[0]), bar(report.total_m[1]), None, None],
    ));
    super::svg::Chart {
        title: "3D gaze error budget: each source alone, and every source but it".to_string(),
        y_label: "mean Euclidean error, mm".to_string(),
        series: vec![
            "alone, pinhole".to_string(),
            "alone, paper-fov".to_string(),
            "removed, pinhole".to_string(),
            "removed, paper-fov".to_string(),
        ],
        groups,
    }
}
