//! Deprojection and projection against librealsense (PyPI `pyrealsense2`): thousands of random
//! cases per distortion model, agreement to 1e-6 relative. librealsense computes in single
//! precision, so every input is drawn as an `f32` to give both sides the same numbers, and the
//! cameras stay within real lenses' fields of view (near 90° off axis, single precision
//! rounding in librealsense's `tan` alone exceeds 1e-6).

mod common;

use std::io::Write;
use std::process::{Command, Stdio};

use gazegrammar::perception::camera::{
    CameraModel, DeprojectError, Distortion, Intrinsics, MAX_INVERSION_RESIDUAL_PX, Pixel,
};
use gazegrammar::perception::frames::{Camera, Point3};
use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg64;
use serde_json::{Value, json};

const CASES_PER_MODEL: usize = 4000;
const RELATIVE_TOLERANCE: f64 = 1e-6;

fn f32_in(rng: &mut Pcg64, lo: f32, hi: f32) -> f64 {
    rng.random_range(lo..hi) as f64
}

struct Case {
    model: CameraModel,
    pixel: Pixel,
    depth_m: f64,
    point: Point3<Camera>,
}

fn random_case(rng: &mut Pcg64, name: &str) -> Case {
    let width = rng.random_range(320u32..1921);
    let height = (width as f32 * rng.random_range(0.5f32..0.8)) as u32;
    // Horizontal fields of view up to 90° (the D435's depth camera has 87°), fisheye lenses
    // (Kannala-Brandt) up to about 110°.
    let widest = if name == "kannala_brandt4" { 0.65 } else { 0.5 };
    let fx = f32_in(rng, widest * width as f32, 1.5 * width as f32);
    let intrinsics = Intrinsics {
        width,
        height,
        fx,
        fy: (fx as f32 * rng.random_range(0.95f32..1.05)) as f64,
        ppx: (width as f32 / 2.0 + rng.random_range(-25.0f32..25.0)) as f64,
        ppy: (height as f32 / 2.0 + rng.random_range(-25.0f32..25.0)) as f64,
    };
    let mut brown = || {
        [
            f32_in(rng, -0.15, 0.15),
            f32_in(rng, -0.05, 0.05),
            f32_in(rng, -0.003, 0.003),
            f32_in(rng, -0.003, 0.003),
            f32_in(rng, -0.01, 0.01),
        ]
    };
    let distortion = match name {
        "none" => Distortion::None,
        "brown_conrady" => Distortion::BrownConrady(brown()),
        "inverse_brown_conrady" => Distortion::InverseBrownConrady(brown()),
        "kannala_brandt4" => Distortion::KannalaBrandt4([
            f32_in(rng, -0.05, 0.05),
            f32_in(rng, -0.05, 0.05),
            f32_in(rng, -0.02, 0.02),
            f32_in(rng, -0.01, 0.01),
        ]),
        other => panic!("no such model {other}"),
    };
    let model = CameraModel::new(intrinsics, distortion).expect("valid random camera");
    let pixel = Pixel::new(
        f32_in(rng, -0.5, width as f32 - 0.5),
        f32_in(rng, -0.5, height as f32 - 0.5),
    );
    let depth_m = f32_in(rng, 0.1, 10.0);
    // A point inside a cone of about 45° half-angle in front of the camera.
    let z = f32_in(rng, 0.1, 10.0);
    let point = Point3::new(f32_in(rng, -1.0, 1.0) * z, f32_in(rng, -0.7, 0.7) * z, z);
    Case {
        model,
        pixel,
        depth_m,
        point,
    }
}

fn peer(name: &str, cases: &[Case]) -> Value {
    let python = common::peers::python(&["pyrealsense2"]);
    let script = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/peers/gaze3d_realsense.py"
    );
    let request = json!({
        "model": name,
        "cases": cases.iter().map(|c| {
            let k = c.model.intrinsics();
            let mut coeffs = c.model.distortion().coefficients().to_vec();
            coeffs.resize(5, 0.0);
            json!({
                "width": k.width, "height": k.height, "fx": k.fx, "fy": k.fy,
                "ppx": k.ppx, "ppy": k.ppy, "coeffs": coeffs,
                "pixel": [c.pixel.u, c.pixel.v], "depth": c.depth_m,
                "point": [c.point.x(), c.point.y(), c.point.z()],
            })
        }).collect::<Vec<_>>(),
    });
    let mut child = Command::new(python)
        .arg(script)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .spawn()
        .expect("start the pyrealsense2 peer");
    child
        .stdin
        .take()
        .expect("stdin")
        .write_all(request.to_string().as_bytes())
        .expect("send cases");
    let out = child.wait_with_output().expect("peer output");
    assert!(out.status.success(), "pyrealsense2 peer failed");
    serde_json::from_slice(&out.stdout).expect("peer JSON")
}

/// Agreement relative to `scale`: the point's distance for points, the image size for pixels
/// (single precision rounds a pixel to about 6e-8 of the terms that make it).
fn close(ours: &[f64], theirs: &[f64], scale: f64) -> bool {
    ours.iter()
        .zip(theirs)
        .all(|(a, b)| (a - b).abs() <= RELATIVE_TOLERANCE * scale)
}

fn check_model(name: &str, seed: u64) {
    let mut rng = Pcg64::seed_from_u64(seed);
    let cases: Vec<Case> = (0..CASES_PER_MODEL)
        .map(|_| random_case(&mut rng, name))
        .collect();
    let answer = peer(name, &cases);
    let numbers = |v: &Value| -> Vec<f64> {
        v.as_array()
            .expect("array")
            .iter()
            .map(|x| x.as_f64().expect("number"))
            .collect()
    };
    let mut not_invertible = 0;
    for (i, c) in cases.iter().enumerate() {
        let theirs = numbers(&answer["deprojected"][i]);
        let ours = match c.model.deproject(c.pixel, c.depth_m) {
            Ok(p) => p,
            Err(DeprojectError::NotInvertible { residual_px, .. }) => {
                // Then librealsense's own point must miss the pixel as well.
                let back = numbers(&answer["roundtrip"][i]);
                let miss = (back[0] - c.pixel.u).hypot(back[1] - c.pixel.v);
                assert!(
                    miss.is_nan() || miss >= 0.5 * MAX_INVERSION_RESIDUAL_PX,
                    "{name} case {i}: we refuse (residual {residual_px} px) but librealsense's point re-projects within {miss} px"
                );
                not_invertible += 1;
                continue;
            }
            Err(e) => panic!("{name} case {i}: {e}"),
        };
        assert!(
            close(&[ours.x(), ours.y(), ours.z()], &theirs, ours.coords.norm()),
            "{name} case {i}: deproject({:?}, {}) = {ours:?}, librealsense {theirs:?}; camera {:?}",
            c.pixel,
            c.depth_m,
            c.model
        );
        let ours = c.model.project(&c.point).expect("project");
        let k = c.model.intrinsics();
        let image_size = k.width.max(k.height) as f64;
        let theirs = numbers(&answer["projected"][i]);
        assert!(
            close(&[ours.u, ours.v], &theirs, image_size),
            "{name} case {i}: project({:?}) = {ours:?}, librealsense {theirs:?}; camera {:?}",
            c.point,
            c.model
        );
    }
    println!("{name}: {CASES_PER_MODEL} cases, {not_invertible} refused as not invertible");
    assert!(
        not_invertible * 20 < CASES_PER_MODEL,
        "too many refusals: {not_invertible}"
    );
}

#[test]
fn no_distortion_agrees_with_librealsense() {
    check_model("none", 1);
}

#[test]
fn brown_conrady_agrees_with_librealsense() {
    check_model("brown_conrady", 2);
}

#[test]
fn inverse_brown_conrady_agrees_with_librealsense() {
    check_model("inverse_brown_conrady", 3);
}

#[test]
fn kannala_brandt4_agrees_with_librealsense() {
    check_model("kannala_brandt4", 4);
}
