//! The experiments' SVG figures parse as XML (roxmltree, an independent parser) and hold
//! one bar per value and series, one error bar per nonzero SD, one legend swatch per series.
#![cfg(feature = "plots")]

use std::path::Path;

use gazegrammar::eval::svg::{COLOURS, Chart, ERROR_COLOUR};
use gazegrammar::eval::{budget, gaze, tasks};
use gazegrammar::perception::accuracy::Protocol;
use gazegrammar::sim::Noise;
use gazegrammar::sim::setup::load_assist;

/// The rectangles filled with each series' colour, in series order.
fn filled_rects(svg: &str, series: usize) -> Vec<usize> {
    let doc = roxmltree::Document::parse(svg).expect("the SVG is well-formed XML");
    assert_eq!(doc.root_element().tag_name().name(), "svg");
    (0..series)
        .map(|k| {
            let c = COLOURS[k % COLOURS.len()];
            let fill = format!("#{:02X}{:02X}{:02X}", c.0, c.1, c.2);
            doc.descendants()
                .filter(|n| n.has_tag_name("rect"))
                .filter(|n| n.attribute("fill") == Some(fill.as_str()))
                .count()
        })
        .collect()
}

fn text_of(svg: &str) -> String {
    let doc = roxmltree::Document::parse(svg).unwrap();
    doc.descendants()
        .filter_map(|n| n.text())
        .collect::<Vec<_>>()
        .join(" ")
}

fn bars(chart: &Chart, series: usize) -> usize {
    chart
        .groups
        .iter()
        .filter(|(_, bars)| bars.get(series).copied().flatten().is_some())
        .count()
}

#[test]
fn the_gaze_figure_has_a_bar_and_an_error_bar_per_subject_and_method() {
    let verified = load_assist(Path::new(env!("CARGO_MANIFEST_DIR"))).unwrap();
    let experiment = gaze::GazeExperiment {
        subjects: 3,
        targets: 3,
        protocol: Protocol::default(),
        seed: 1,
        noise: Noise::default(),
        ..Default::default()
    };
    let report = gaze::run(&experiment, &verified, &mut |_, _| {}).unwrap();
    let chart = gaze::chart(&report);
    let svg = chart.to_svg().unwrap();
    // 3 subjects' bars + 1 legend swatch, for each of the two methods.
    assert_eq!(filled_rects(&svg, 2), [4, 4]);
    let doc = roxmltree::Document::parse(&svg).unwrap();
    let grey = format!(
        "#{:02X}{:02X}{:02X}",
        ERROR_COLOUR.0, ERROR_COLOUR.1, ERROR_COLOUR.2
    );
    let error_bars = doc
        .descendants()
        .filter(|n| n.has_tag_name("polyline") && n.attribute("stroke") == Some(grey.as_str()))
        .count();
    assert_eq!(error_bars, 6, "one per subject and method");
    let text = text_of(&svg);
    for label in [
        "S1",
        "S2",
        "S3",
        "pinhole",
        "paper-fov",
        "Euclidean error, mm",
    ] {
        assert!(text.contains(label), "{label} missing from {text}");
    }
}

#[test]
fn the_budget_chart_has_a_bar_per_source_and_method() {
    let verified = load_assist(Path::new(env!("CARGO_MANIFEST_DIR"))).unwrap();
    let experiment = gaze::GazeExperiment {
        subjects: 2,
        targets: 2,
        ..Default::default()
    };
    let report = budget::run(&experiment, &verified, 2).unwrap();
    let chart = budget::chart(&report);
    let svg = chart.to_svg().unwrap();
    // 12 sources and "every source"; the paper's method is a source of paper-fov only, and
    // "every source" has no "removed" bars. Each series also has its legend swatch.
    let expected: Vec<usize> = (0..4).map(|k| bars(&chart, k) + 1).collect();
    assert_eq!(expected, [13, 14, 12, 13]);
    assert_eq!(filled_rects(&svg, 4), expected);
    let text = text_of(&svg);
    for label in [
        "world-to-robot",
        "paper-fov method",
        "alone, pinhole",
        "removed, paper-fov",
    ] {
        assert!(text.contains(label), "{label} missing");
    }
}

#[test]
fn the_task_chart_has_a_bar_per_action_each_task_has() {
    let verified = load_assist(Path::new(env!("CARGO_MANIFEST_DIR"))).unwrap();
    let experiment = tasks::TaskExperiment {
        subjects: 1,
        repeats: 1,
        seed: 1,
        noise: Noise::off(),
        tcp_calibration: true,
    };
    let report = tasks::run(&experiment, &verified, &mut |_, _| {}).unwrap();
    let chart = report.chart();
    let svg = chart.to_svg().unwrap();
    // Reach1, Grasp, Reach2, Drop for both tasks; Pour and Reach3 for PPP only; + legend.
    let expected: Vec<usize> = (0..6).map(|k| bars(&chart, k) + 1).collect();
    assert_eq!(expected, [3, 3, 3, 2, 2, 3]);
    assert_eq!(filled_rects(&svg, 6), expected);
    let text = text_of(&svg);
    for label in ["PP", "PPP", "Reach1", "Drop", "success, %"] {
        assert!(text.contains(label), "{label} missing");
    }
}
