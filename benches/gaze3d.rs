//! Per gaze sample: deprojection + the camera -> head -> world -> base transforms (with and
//! without head-pose interpolation), and the depth-window median.
//! Run: `cargo bench --bench gaze3d -- --warm-up-time 1 --measurement-time 3`.
//!
//! Times are the benchmark thread's CPU time (`CLOCK_THREAD_CPUTIME_ID`), not wall time:
//! the development machine is shared, and under load wall time mostly measures waiting.

use std::hint::black_box;

mod common;

use common::cpu_time;
use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use gazegrammar::perception::camera::{CameraModel, Distortion, Intrinsics, Method, Pixel};
use gazegrammar::perception::depth::{DepthImage, DepthWindow};
use gazegrammar::perception::frames::{Base, Camera, Head, Isometry, World};
use gazegrammar::perception::gaze3d::GazeRig;
use gazegrammar::perception::head_pose::{HeadTrack, PoseLimits, PoseSample};
use nalgebra::{UnitQuaternion, Vector3};
use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg64;

const BATCH: usize = 1024;

fn rig(distortion: Distortion, method: Method) -> GazeRig {
    let k = Intrinsics {
        width: 1280,
        height: 720,
        fx: 645.0,
        fy: 645.0,
        ppx: 637.5,
        ppy: 359.5,
    };
    GazeRig {
        camera: CameraModel::new(k, distortion).unwrap(),
        method,
        camera_to_head: Isometry::<Camera, Head>::from_parts(
            Vector3::new(0.0, -0.05, 0.08),
            UnitQuaternion::from_euler_angles(0.1, 0.0, 0.0),
        ),
        world_to_base: Isometry::<World, Base>::from_parts(
            Vector3::new(-1.0, 0.3, -0.8),
            UnitQuaternion::from_euler_angles(0.0, 0.0, 1.2),
        ),
    }
}

fn samples(rng: &mut Pcg64) -> Vec<(Pixel, f64, f64)> {
    (0..BATCH)
        .map(|i| {
            let pixel = Pixel::new(rng.random_range(0.0..1279.0), rng.random_range(0.0..719.0));
            (pixel, rng.random_range(0.3..3.0), 10.0 + i as f64 * 0.004)
        })
        .collect()
}

fn deprojection(c: &mut Criterion) {
    let mut rng = Pcg64::seed_from_u64(1);
    let batch = samples(&mut rng);
    // 120 Hz motion capture covering the batch (10 s .. 14.1 s).
    let mut track = HeadTrack::new(PoseLimits {
        capacity: 1000,
        ..PoseLimits::default()
    });
    for i in 0..=520 {
        let t = 9.9 + i as f64 / 120.0;
        track
            .push(PoseSample {
                time_s: t,
                position_m: Vector3::new(0.1 * t.sin(), 0.0, 1.6),
                orientation: *UnitQuaternion::from_euler_angles(0.0, 0.0, 0.2 * t.cos())
                    .quaternion(),
                tracked: true,
            })
            .unwrap();
    }
    let head = track.at(10.0).unwrap();
    let mut group = c.benchmark_group("gaze sample");
    group.throughput(Throughput::Elements(BATCH as u64));
    let cases = [
        (
            "pinhole none + transforms",
            Distortion::None,
            Method::Pinhole,
        ),
        (
            "inverse brown-conrady + transforms",
            Distortion::InverseBrownConrady([0.05, -0.02, 0.001, 0.001, 0.003]),
            Method::Pinhole,
        ),
        ("paper-fov + transforms", Distortion::None, Method::PaperFov),
    ];
    for (name, distortion, method) in cases {
        let rig = rig(distortion, method);
        group.bench_function(name, |b| {
            b.iter_custom(|iters| {
                cpu_time(iters, || {
                    for &(pixel, depth, _) in &batch {
                        let _ = black_box(rig.to_base(black_box(pixel), depth, &head));
                    }
                })
            })
        });
    }
    let ibc = rig(
        Distortion::InverseBrownConrady([0.05, -0.02, 0.001, 0.001, 0.003]),
        Method::Pinhole,
    );
    let pairs: Vec<(Pixel, f64)> = batch.iter().map(|&(p, d, _)| (p, d)).collect();
    let mut points = Vec::with_capacity(BATCH);
    group.bench_function("inverse brown-conrady batch (4 lanes) + transforms", |b| {
        b.iter_custom(|iters| {
            cpu_time(iters, || {
                points.clear();
                ibc.camera.deproject_batch(black_box(&pairs), &mut points);
                for p in points.iter().flatten() {
                    black_box(ibc.world_to_base * (head * (ibc.camera_to_head * *p)));
                }
            })
        })
    });
    let rig = rig(Distortion::None, Method::Pinhole);
    group.bench_function("pose slerp + pinhole none + transforms", |b| {
        b.iter_custom(|iters| {
            cpu_time(iters, || {
                for &(pixel, depth, t) in &batch {
                    if let Ok(head) = track.at(black_box(t)) {
                        let _ = black_box(rig.to_base(pixel, depth, &head));
                    }
                }
            })
        })
    });
    group.finish();
}

fn depth_median(c: &mut Criterion) {
    let mut rng = Pcg64::seed_from_u64(2);
    // 1280x720 in millimetres, one value in eight a hole.
    let data: Vec<u16> = (0..1280 * 720)
        .map(|_| {
            if rng.random_range(0..8) == 0 {
                0
            } else {
                rng.random_range(300..3000)
            }
        })
        .collect();
    let image = DepthImage::new(1280, 720, &data, 0.001).unwrap();
    let batch = samples(&mut rng);
    let mut group = c.benchmark_group("depth window median");
    group.throughput(Throughput::Elements(BATCH as u64));
    for size in [5, 9] {
        let window = DepthWindow::new(size, 0.2, 10.0).unwrap();
        group.bench_function(format!("{size}x{size}"), |b| {
            b.iter_custom(|iters| {
                cpu_time(iters, || {
                    for &(pixel, _, _) in &batch {
                        let _ = black_box(image.depth_at(black_box(pixel), &window));
                    }
                })
            })
        });
    }
    group.finish();
}

criterion_group!(benches, deprojection, depth_median);
criterion_main!(benches);
