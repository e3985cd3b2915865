//! Camera files, and deprojecting and projecting with every model that loads.

use gazegrammar::perception::camera::{Method, Pixel, parse_camera};

/// No panic; a model that loads never gives a non-finite point.
pub fn check(text: &str, u: f64, v: f64, depth: f64) {
    let Ok(camera) = parse_camera(text, "fuzz.yaml") else {
        return;
    };
    for method in [Method::Pinhole, Method::PaperFov] {
        if let Ok(point) = camera.deproject_with(method, Pixel::new(u, v), depth) {
            assert!(point.is_finite(), "{method:?} gave {point:?}");
            let _ = camera.project(&point);
        }
    }
}
