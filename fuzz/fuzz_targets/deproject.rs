#![no_main]
//! Coverage-guided: the property of tests/fuzz/deproject.rs on libFuzzer's inputs.

#[path = "../../tests/fuzz/deproject.rs"]
mod checks;
#[path = "../../tests/fuzz/mod.rs"]
mod shared;

use gazegrammar::perception::camera::{CameraModel, Distortion, Intrinsics, Method};

/// The first 42 bytes are the camera (fx, fy, ppx, ppy as `f64`, width, height as `u32`,
/// little-endian), whether it is distorted and the method; the rest is the rows.
libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    let Some((head, rows)) = data.split_at_checked(42) else {
        return;
    };
    let f = |i: usize| f64::from_le_bytes(head[i * 8..i * 8 + 8].try_into().unwrap());
    let u = |at: usize| u32::from_le_bytes(head[at..at + 4].try_into().unwrap()) % 5000;
    let distortion = if head[40] % 2 == 1 {
        Distortion::BrownConrady([0.1, -0.05, 0.001, 0.001, 0.01])
    } else {
        Distortion::None
    };
    let intrinsics = Intrinsics {
        width: u(32),
        height: u(36),
        fx: f(0),
        fy: f(1),
        ppx: f(2),
        ppy: f(3),
    };
    let Ok(camera) = CameraModel::new(intrinsics, distortion) else {
        return;
    };
    let method = if head[41] % 2 == 1 {
        Method::PaperFov
    } else {
        Method::Pinhole
    };
    checks::check(&camera, method, rows);
});
