//! The grasp-state classifier on a matrix of signal traces, hysteresis included, and the
//! calibration file's errors with their positions.

use gazegrammar::perception::grasp::{GloveReading, GraspState};
use gazegrammar::perception::grasp_classifier::{
    CalibrationError, GraspCalibration, GraspClassifier,
};
use gazegrammar::perception::yaml::YamlError;

fn calibration() -> GraspCalibration {
    let text = include_str!("glove_data/grasp-calibration.yaml");
    GraspCalibration::from_yaml(text, "grasp-calibration.yaml").unwrap()
}

fn reading(tension: f64, voltage: f64, force: f64) -> GloveReading {
    GloveReading {
        time_s: 0.0,
        tendon_tension: tension,
        motor_voltage: voltage,
        fingertip_force: [force, 0.8 * force, 0.7 * force],
    }
}

use GraspState::{ClosedEmpty as E, ClosedHolding as H, Open as O};

/// A named trace of (tension N, voltage V, force N) and the state expected after each sample.
type Case = (&'static str, Vec<(f64, f64, f64)>, Vec<GraspState>);

#[test]
fn traces_classify_as_expected() {
    // (name, trace of (tension N, voltage V, force N), expected state after each sample)
    let cases: Vec<Case> = vec![
        ("stays open", vec![(0.2, 0.0, 0.0); 3], vec![O, O, O]),
        (
            "closes on a cup",
            vec![(0.2, 0.0, 0.0), (1.5, 4.0, 0.0), (16.0, 3.5, 5.0)],
            vec![O, E, H],
        ),
        (
            "closes on nothing",
            vec![(1.5, 4.0, 0.0), (3.0, 0.5, 0.05), (3.0, 0.5, 0.05)],
            vec![E, E, E],
        ),
        (
            "drops the object",
            vec![(16.0, 3.5, 5.0), (16.0, 3.5, 0.5), (3.0, 0.5, 0.05)],
            vec![H, E, E],
        ),
        (
            "opens",
            vec![(16.0, 3.5, 5.0), (1.0, 0.0, 0.0), (0.2, 0.0, 0.0)],
            vec![H, O, O],
        ),
        // Force hovering around the 1 N threshold: enters above 1.2, leaves below 0.8.
        (
            "force near threshold",
            vec![
                (16.0, 3.5, 1.1),
                (16.0, 3.5, 1.3),
                (16.0, 3.5, 0.9),
                (16.0, 3.5, 1.1),
                (16.0, 3.5, 0.7),
            ],
            vec![E, H, H, H, E],
        ),
        // Tension hovering around 2 N with the motor off: enters above 2.4, leaves below 1.6.
        (
            "tension near threshold",
            vec![
                (2.2, 0.0, 0.0),
                (2.5, 0.0, 0.0),
                (1.8, 0.0, 0.0),
                (1.5, 0.0, 0.0),
            ],
            vec![O, E, E, O],
        ),
        (
            "garbage is ignored",
            vec![
                (16.0, 3.5, 5.0),
                (f64::NAN, 3.5, 5.0),
                (16.0, f64::INFINITY, 0.0),
            ],
            vec![H, H, H],
        ),
    ];
    for (name, trace, expected) in cases {
        let mut classifier = GraspClassifier::new(calibration());
        let got: Vec<GraspState> = trace
            .iter()
            .map(|&(t, v, f)| classifier.update(&reading(t, v, f)))
            .collect();
        assert_eq!(got, expected, "{name}");
    }
}

#[test]
fn calibration_errors_name_file_line_and_column() {
    let err =
        GraspCalibration::from_yaml("closed_tension_n: 2.0\nclosed_voltage_v: [1]\n", "g.yaml")
            .unwrap_err();
    match err {
        CalibrationError::Yaml(YamlError { path, line, .. }) => {
            assert_eq!((path.as_str(), line), ("g.yaml", 2))
        }
        other => panic!("{other}"),
    }
    let err = GraspCalibration::from_yaml(
        "closed_tension_n: -1\nclosed_voltage_v: 1\nholding_force_n: 1\nhysteresis: 0.1\n",
        "g.yaml",
    )
    .unwrap_err();
    assert!(matches!(
        err,
        CalibrationError::Range {
            field: "closed_tension_n",
            ..
        }
    ));
}
