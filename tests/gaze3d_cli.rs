//! `gazegrammar deproject` end to end, and the camera files under `config/cameras/`.

use std::io::Write;
use std::process::{Command, Output, Stdio};

use gazegrammar::perception::camera::{CameraFileError, Distortion, load_camera, parse_camera};
use gazegrammar::perception::yaml::YamlError;

const DEPTH: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/config/cameras/d435-depth-1280x720.yaml"
);
const COLOR: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/config/cameras/d435-color-1280x720.yaml"
);

fn deproject(args: &[&str], input: &str) -> Output {
    let mut child = Command::new(env!("CARGO_BIN_EXE_gazegrammar"))
        .arg("deproject")
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("run gazegrammar");
    child
        .stdin
        .take()
        .unwrap()
        .write_all(input.as_bytes())
        .unwrap();
    child.wait_with_output().unwrap()
}

#[test]
fn the_example_cameras_load() {
    let depth = load_camera(DEPTH.as_ref()).unwrap();
    assert_eq!(depth.intrinsics().fx, 645.0);
    // brown_conrady with zero coefficients is the same as none.
    assert_eq!(*depth.distortion(), Distortion::None);
    assert!((depth.fov().horizontal_rad.to_degrees() - 87.0).abs() < 1e-12);
    let color = load_camera(COLOR.as_ref()).unwrap();
    assert_eq!(color.intrinsics().ppx, 640.0);
    assert!((color.fov().horizontal_rad.to_degrees() - 70.48).abs() < 0.01);
}

#[test]
fn pinhole_rows_become_points() {
    let out = deproject(
        &["--camera", DEPTH],
        "u,v,depth\n637.5,359.5,2\n766.5,359.5,1\n",
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_eq!(
        String::from_utf8(out.stdout).unwrap(),
        "x,y,z\n0,0,2\n0.2,0,1\n"
    );
}

#[test]
fn paper_fov_treats_depth_as_range() {
    let out = deproject(
        &["--camera", DEPTH, "--method", "paper-fov"],
        "639.5,359.5,2\n",
    );
    assert!(out.status.success());
    assert_eq!(String::from_utf8(out.stdout).unwrap(), "0,0,2\n");
    let out = deproject(
        &["--camera", DEPTH, "--method", "paper-fov"],
        "1000,100,2\n",
    );
    let text = String::from_utf8(out.stdout).unwrap();
    let xyz: Vec<f64> = text.trim().split(',').map(|f| f.parse().unwrap()).collect();
    assert!((xyz.iter().map(|c| c * c).sum::<f64>().sqrt() - 2.0).abs() < 1e-12);
}

#[test]
fn bad_rows_are_reported_by_line_and_nothing_is_written() {
    let out = deproject(&["--camera", DEPTH], "1,1,1\n5000,1,1\n1,1,-1\n");
    assert_eq!(out.status.code(), Some(2));
    assert!(out.stdout.is_empty());
    let err = String::from_utf8(out.stderr).unwrap();
    assert!(
        err.contains("stdin:2: pixel (5000, 1) is outside the 1280x720 image"),
        "{err}"
    );
    assert!(
        err.contains("stdin:3: depth -1 m is not a distance between 0 and 1000 m"),
        "{err}"
    );
}

#[test]
fn unknown_method_and_missing_file_fail_clearly() {
    let out = deproject(&["--camera", DEPTH, "--method", "fov"], "");
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("use `pinhole` or `paper-fov`"));
    let out = deproject(&["--camera", "/nonexistent.yaml"], "");
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("/nonexistent.yaml: cannot read"));
}

#[test]
fn camera_file_errors_name_line_and_column() {
    let text = "width: 640\nheight: 480\nfx: 500\nfy: 500\nppx: 320\nppy: 240\nmodel: fisheye\n";
    match parse_camera(text, "cam.yaml") {
        Err(CameraFileError::Yaml(YamlError {
            line: 7,
            column,
            message,
            ..
        })) => {
            assert!(message.contains("unknown variant `fisheye`"), "{message}");
            assert!(column >= 1);
        }
        other => panic!("{other:?}"),
    }
    let err = parse_camera("width: 640\nheight: 480\nk: [1, 0, 0]\n", "cam.yaml").unwrap_err();
    assert_eq!(
        err.to_string(),
        "cam.yaml: `k` has 3 numbers; CameraInfo's K is 3x3 (9 numbers)"
    );
    let err = parse_camera(
        "width: 640\nheight: 480\nfx: 0\nfy: 1\nppx: 1\nppy: 1\n",
        "c",
    )
    .unwrap_err();
    assert_eq!(
        err.to_string(),
        "c: focal length fx = 0 must be a finite positive number of pixels"
    );
    let err = parse_camera("width: 640\nheight: 480\nfx: 1\nfy: 1\nppx: 1\nppy: 1\nmodel: brown_conrady\ncoeffs: [1, 2]\n", "c").unwrap_err();
    assert!(err.to_string().contains("needs 5: [k1, k2, p1, p2, k3]"));
}

#[test]
fn ros_calibration_parser_spelling_loads() {
    let text = "image_width: 640\nimage_height: 480\ncamera_name: narrow\ncamera_matrix:\n  rows: 3\n  cols: 3\n  data: [500, 0, 320, 0, 501, 240, 0, 0, 1]\ndistortion_model: equidistant\ndistortion_coefficients:\n  rows: 1\n  cols: 4\n  data: [0.1, 0.01, 0.001, 0.0001]\nrectification_matrix:\n  rows: 3\n  cols: 3\n  data: [1, 0, 0, 0, 1, 0, 0, 0, 1]\n";
    let camera = parse_camera(text, "narrow.yaml").unwrap();
    assert_eq!(camera.intrinsics().fy, 501.0);
    assert_eq!(
        *camera.distortion(),
        Distortion::KannalaBrandt4([0.1, 0.01, 0.001, 0.0001])
    );
}
