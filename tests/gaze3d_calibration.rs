//! Scene-to-depth maps, world-to-base fits and the per-user TCP offset with its profile file.

use gazegrammar::perception::calibration::{
    ProfileError, RigidFitError, TcpOffsetError, UserProfile, calibrate_tcp_offset, fit_rigid,
};
use gazegrammar::perception::camera::{CameraModel, Distortion, Intrinsics, Pixel};
use gazegrammar::perception::frames::{Base, Camera, Isometry, Point3, Scene, World};
use gazegrammar::perception::mapping::{ImageMap, MappingError, RigMapping};
use gazegrammar::perception::yaml::YamlError;
use nalgebra::{Matrix3, UnitQuaternion, Vector3};
use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg64;

fn px(u: f64, v: f64) -> Pixel {
    Pixel::new(u, v)
}

#[test]
fn affine_from_the_papers_three_points_is_exact() {
    // Scene camera 960x720 -> depth image 1280x720: scale, shift and a small shear.
    let truth = |p: Pixel| {
        px(
            1.2 * p.u + 0.05 * p.v + 30.0,
            0.98 * p.v - 0.02 * p.u + 12.0,
        )
    };
    let board = [px(100.0, 650.0), px(480.0, 80.0), px(860.0, 650.0)]; // bottom left, top centre, bottom right
    let pairs: Vec<_> = board.iter().map(|&p| (p, truth(p))).collect();
    let fit = ImageMap::calibrate_affine(&pairs).unwrap();
    assert!(fit.rms_residual_px < 1e-9, "{}", fit.rms_residual_px);
    let m = fit.map.apply(px(300.0, 300.0)).unwrap();
    let t = truth(px(300.0, 300.0));
    assert!((m.u - t.u).abs() < 1e-9 && (m.v - t.v).abs() < 1e-9);
}

#[test]
fn homography_recovers_a_projective_map_and_reports_noise() {
    let h = Matrix3::new(1.1, 0.02, 15.0, -0.01, 0.95, 8.0, 1e-5, -2e-5, 1.0);
    let apply = |p: Pixel| {
        let q = h * Vector3::new(p.u, p.v, 1.0);
        px(q.x / q.z, q.y / q.z)
    };
    let grid: Vec<Pixel> = (0..3)
        .flat_map(|i| (0..3).map(move |j| px(100.0 + 380.0 * i as f64, 80.0 + 285.0 * j as f64)))
        .collect();
    let exact: Vec<_> = grid.iter().map(|&p| (p, apply(p))).collect();
    let fit = ImageMap::calibrate_homography(&exact).unwrap();
    assert!(fit.rms_residual_px < 1e-8, "{}", fit.rms_residual_px);
    let q = fit.map.apply(px(500.0, 500.0)).unwrap();
    let t = apply(px(500.0, 500.0));
    assert!((q.u - t.u).abs() < 1e-7 && (q.v - t.v).abs() < 1e-7);
    // One pixel of noise on one pair shows in the residual.
    let mut noisy = exact.clone();
    noisy[4].1.u += 1.0;
    let fit = ImageMap::calibrate_homography(&noisy).unwrap();
    assert!(fit.rms_residual_px > 0.1 && fit.rms_residual_px < 1.0);
}

#[test]
fn degenerate_point_sets_are_refused() {
    let line = [
        (px(0.0, 0.0), px(0.0, 0.0)),
        (px(1.0, 1.0), px(2.0, 2.0)),
        (px(2.0, 2.0), px(4.0, 4.0)),
        (px(3.0, 3.0), px(6.0, 6.0)),
    ];
    assert_eq!(
        ImageMap::calibrate_affine(&line),
        Err(MappingError::Degenerate { kind: "affine" })
    );
    assert_eq!(
        ImageMap::calibrate_homography(&line),
        Err(MappingError::Degenerate { kind: "homography" })
    );
    let same = [(px(5.0, 5.0), px(1.0, 1.0)); 4];
    assert!(ImageMap::calibrate_affine(&same).is_err());
    assert!(ImageMap::calibrate_homography(&same).is_err());
    assert_eq!(
        ImageMap::calibrate_affine(&line[..2]),
        Err(MappingError::TooFewPairs {
            kind: "affine",
            needed: 3,
            got: 2
        })
    );
    let nan = [(px(f64::NAN, 0.0), px(0.0, 0.0)), line[1], line[2]];
    assert_eq!(
        ImageMap::calibrate_affine(&nan),
        Err(MappingError::NotFinite { index: 0 })
    );
    let msg = MappingError::Degenerate { kind: "affine" }.to_string();
    assert!(msg.contains("collinear"), "{msg}");
}

#[test]
fn rig_mapping_goes_through_the_point_at_the_assumed_depth() {
    let k = Intrinsics {
        width: 1280,
        height: 720,
        fx: 645.0,
        fy: 645.0,
        ppx: 639.5,
        ppy: 359.5,
    };
    let scene = CameraModel::new(
        Intrinsics {
            width: 960,
            height: 720,
            fx: 700.0,
            fy: 700.0,
            ppx: 479.5,
            ppy: 359.5,
        },
        Distortion::None,
    )
    .unwrap();
    let depth = CameraModel::new(k, Distortion::None).unwrap();
    // The scene camera 3 cm left of the depth camera, same orientation.
    let rig = RigMapping {
        scene,
        depth,
        scene_to_depth: Isometry::<Scene, Camera>::from_parts(
            Vector3::new(-0.03, 0.0, 0.0),
            UnitQuaternion::identity(),
        ),
    };
    let p = rig.map(px(479.5, 359.5), 1.0).unwrap();
    assert!((p.u - (639.5 - 0.03 * 645.0)).abs() < 1e-9 && (p.v - 359.5).abs() < 1e-9);
    assert!(rig.map(px(2000.0, 0.0), 1.0).is_err());
}

fn random_rotation(rng: &mut Pcg64) -> UnitQuaternion<f64> {
    UnitQuaternion::from_euler_angles(
        rng.random_range(-3.0..3.0),
        rng.random_range(-1.5..1.5),
        rng.random_range(-3.0..3.0),
    )
}

#[test]
fn kabsch_recovers_world_to_base_with_its_residual() {
    let mut rng = Pcg64::seed_from_u64(3);
    for _ in 0..50 {
        let truth = Isometry::<World, Base>::from_parts(
            Vector3::new(
                rng.random_range(-2.0..2.0),
                rng.random_range(-2.0..2.0),
                0.5,
            ),
            random_rotation(&mut rng),
        );
        let pairs: Vec<(Point3<World>, Point3<Base>)> = (0..8)
            .map(|_| {
                let w = Point3::new(
                    rng.random_range(-1.0..1.0),
                    rng.random_range(-1.0..1.0),
                    rng.random_range(0.0..1.0),
                );
                (w, truth * w)
            })
            .collect();
        let fit = fit_rigid(&pairs).unwrap();
        assert!(fit.rms_residual_m < 1e-12);
        assert!(fit.transform.rotation().angle_to(&truth.rotation()) < 1e-10);
        assert!((fit.transform.translation() - truth.translation()).norm() < 1e-10);
    }
    // A mirror image is not a rotation: the fit stays proper and the residual shows it.
    let mirrored: Vec<(Point3<World>, Point3<Base>)> = [
        [0.0, 0.0, 0.0],
        [1.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
        [0.0, 0.0, 1.0],
    ]
    .iter()
    .map(|&[x, y, z]| (Point3::new(x, y, z), Point3::new(-x, y, z)))
    .collect();
    let fit = fit_rigid(&mirrored).unwrap();
    assert!(
        fit.transform
            .rotation()
            .to_rotation_matrix()
            .matrix()
            .determinant()
            > 0.0
    );
    assert!(fit.rms_residual_m > 0.1);
}

#[test]
fn kabsch_refuses_degenerate_sets() {
    let p = |x: f64| {
        (
            Point3::<World>::new(x, 2.0 * x, 0.0),
            Point3::<Base>::new(x, 0.0, 0.0),
        )
    };
    assert_eq!(
        fit_rigid(&[p(0.0), p(1.0)]),
        Err(RigidFitError::TooFewPairs { got: 2 })
    );
    assert!(matches!(
        fit_rigid(&[p(0.0), p(1.0), p(2.0), p(3.0)]),
        Err(RigidFitError::Degenerate { .. })
    ));
    assert!(matches!(
        fit_rigid(&[p(1.0), p(1.0), p(1.0)]),
        Err(RigidFitError::Degenerate { .. })
    ));
    assert_eq!(
        fit_rigid(&[p(0.0), p(1.0), p(f64::INFINITY)]),
        Err(RigidFitError::NotFinite { index: 2 })
    );
}

#[test]
fn tcp_offset_averages_and_rejects_outliers_and_round_trips_a_profile() {
    let mut rng = Pcg64::seed_from_u64(9);
    let offset = Vector3::new(0.02, -0.05, 0.08);
    let mut samples: Vec<(Point3<Base>, Point3<Base>)> = (0..40)
        .map(|_| {
            let tcp = Point3::new(rng.random_range(0.3..0.7), rng.random_range(-0.2..0.2), 0.1);
            let noise = Vector3::new(
                rng.random_range(-0.003..0.003),
                rng.random_range(-0.003..0.003),
                rng.random_range(-0.003..0.003),
            );
            (Point3::from_vector(tcp.coords + offset + noise), tcp)
        })
        .collect();
    // Three glances away from the palm.
    for k in 0..3 {
        samples[5 + k].0 = Point3::new(1.5, 0.4 * k as f64, -0.2);
    }
    let cal = calibrate_tcp_offset(&samples).unwrap();
    assert_eq!((cal.used, cal.rejected), (37, 3));
    assert!(
        (cal.offset.coords - offset).norm() < 0.002,
        "{:?}",
        cal.offset
    );
    let gaze = Point3::<Base>::new(0.5, 0.0, 0.2);
    assert!((cal.tcp_target(gaze).coords - (gaze.coords - cal.offset.coords)).norm() < 1e-15);

    let dir = std::env::temp_dir().join(format!("gaze3d-profile-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("alice.yaml");
    let profile = UserProfile::new("alice", &cal);
    profile.save(&path).unwrap();
    let loaded = UserProfile::load(&path).unwrap();
    assert_eq!(loaded, profile);
    assert_eq!(loaded.tcp_offset(), cal);
    std::fs::remove_dir_all(&dir).unwrap();

    let bad =
        "user: bob\ntcp_offset_m: [0.1, 0.2]\nsamples_used: 1\nsamples_rejected: 0\nspread_m: 0\n";
    match UserProfile::parse(bad, "bob.yaml") {
        Err(ProfileError::Yaml(YamlError { line: 2, .. })) => {}
        other => panic!("{other:?}"),
    }
    let empty = "user: ''\ntcp_offset_m: [0.1, 0.2, 0.3]\nsamples_used: 1\nsamples_rejected: 0\nspread_m: 0\n";
    assert_eq!(
        UserProfile::parse(empty, "x.yaml").unwrap_err().to_string(),
        "x.yaml: `user` must not be empty"
    );
}

#[test]
fn tcp_offset_refuses_too_few_or_inconsistent_samples() {
    let s = |x: f64| (Point3::<Base>::new(x, 0.0, 0.0), Point3::<Base>::origin());
    assert_eq!(
        calibrate_tcp_offset(&[s(0.1), s(0.1)]),
        Err(TcpOffsetError::TooFewSamples {
            samples: 2,
            inliers: 2
        })
    );
    assert_eq!(
        calibrate_tcp_offset(&[s(0.1), s(0.1), s(f64::NAN), s(0.1), s(0.1)]),
        Err(TcpOffsetError::NotFinite { index: 2 })
    );
    // Scattered glances: no consistent offset.
    let scattered: Vec<_> = (0..9).map(|i| s(0.5 * i as f64)).collect();
    assert!(matches!(
        calibrate_tcp_offset(&scattered),
        Err(TcpOffsetError::Inconsistent { .. })
    ));
}
