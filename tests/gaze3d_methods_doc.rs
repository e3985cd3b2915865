//! The comparison tables in `docs/gaze3d-methods.md` are computed here: the test fails when
//! the document and the code disagree, and prints the tables it expects.

mod common;

use gazegrammar::perception::camera::{
    CameraModel, Distortion, FieldOfView, Intrinsics, Method, Pixel,
};
use gazegrammar::perception::frames::{Camera, Point3};

const ANGLES_DEG: [f64; 7] = [0.0, 5.0, 10.0, 15.0, 20.0, 30.0, 40.0];
const DIAGONAL_DEG: [f64; 6] = [0.0, 5.0, 10.0, 15.0, 20.0, 25.0];
const DISTANCES_M: [f64; 4] = [0.5, 0.8, 1.5, 3.0];

/// The D435 depth stream at 1280x720 with the principal point at the image centre.
fn d435() -> CameraModel {
    let k = Intrinsics {
        width: 1280,
        height: 720,
        fx: 645.0,
        fy: 645.0,
        ppx: 639.5,
        ppy: 359.5,
    };
    CameraModel::new(k, Distortion::None).unwrap()
}

/// Euclidean error (mm) of `method` on the true point at horizontal / vertical angles.
fn error_mm(camera: &CameraModel, method: Method, h_deg: f64, v_deg: f64, z: f64) -> f64 {
    let truth = Point3::<Camera>::new(
        z * h_deg.to_radians().tan(),
        z * v_deg.to_radians().tan(),
        z,
    );
    let pixel: Pixel = camera.project(&truth).unwrap();
    // The RealSense reports z at that pixel.
    let got = camera.deproject_with(method, pixel, z).unwrap();
    got.distance(&truth) * 1000.0
}

fn table(camera: &CameraModel, angles: &[f64], diagonal: bool) -> String {
    let mut out = String::from("| off-axis angle |");
    for d in DISTANCES_M {
        out += &format!(" {d} m |");
    }
    out += "\n|---|";
    out += &"---:|".repeat(DISTANCES_M.len());
    out += "\n";
    for &a in angles {
        let label = if diagonal {
            format!("{a}° × {a}°")
        } else {
            format!("{a}°")
        };
        out += &format!("| {label} |");
        for z in DISTANCES_M {
            let pinhole = error_mm(
                camera,
                Method::Pinhole,
                a,
                if diagonal { a } else { 0.0 },
                z,
            );
            assert!(
                pinhole < 1e-9,
                "the pinhole model reproduces its own points"
            );
            let e = error_mm(
                camera,
                Method::PaperFov,
                a,
                if diagonal { a } else { 0.0 },
                z,
            );
            out += &format!(" {e:.1} |");
        }
        out += "\n";
    }
    out
}

#[test]
fn the_method_comparison_tables_are_current() {
    let intrinsic = d435();
    let datasheet = d435().with_fov(FieldOfView {
        horizontal_rad: 87f64.to_radians(),
        vertical_rad: 58f64.to_radians(),
    });
    let expected = [
        ("horizontal", table(&intrinsic, &ANGLES_DEG, false)),
        ("diagonal", table(&intrinsic, &DIAGONAL_DEG, true)),
        ("datasheet", table(&datasheet, &ANGLES_DEG, false)),
    ];
    for (name, text) in expected {
        common::doc::assert_table("docs/gaze3d-methods.md", name, &text);
    }
}
