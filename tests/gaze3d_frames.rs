//! Head pose interpolation and its errors, and the whole chain: gaze pixel + depth image +
//! head track -> a point in the robot base frame.

use gazegrammar::perception::camera::{CameraModel, Distortion, Intrinsics, Method};
use gazegrammar::perception::depth::{DepthImage, DepthWindow};
use gazegrammar::perception::frames::{Base, Camera, Head, Isometry, Point3, World};
use gazegrammar::perception::gaze3d::{GazeError, GazeRig};
use gazegrammar::perception::head_pose::{HeadTrack, PoseError, PoseLimits, PoseSample};
use nalgebra::{Quaternion, UnitQuaternion, Vector3};

fn sample(time_s: f64, x: f64, yaw: f64) -> PoseSample {
    PoseSample {
        time_s,
        position_m: Vector3::new(x, 0.0, 1.6),
        orientation: *UnitQuaternion::from_euler_angles(0.0, 0.0, yaw).quaternion(),
        tracked: true,
    }
}

#[test]
fn poses_are_interpolated_by_slerp() {
    let mut track = HeadTrack::new(PoseLimits::default());
    track.push(sample(1.0, 0.0, 0.0)).unwrap();
    track.push(sample(1.01, 0.01, 0.2)).unwrap();
    let mid = track.at(1.0025).unwrap();
    assert!((mid.translation() - Vector3::new(0.0025, 0.0, 1.6)).norm() < 1e-12);
    let expected = UnitQuaternion::from_euler_angles(0.0, 0.0, 0.05);
    assert!(mid.rotation().angle_to(&expected) < 1e-12);
    // Held (not extrapolated) for up to max_age after the newest pose.
    assert_eq!(track.at(1.05).unwrap(), track.at(1.01).unwrap());
}

#[test]
fn stale_poses_gaps_and_bad_quaternions_are_errors() {
    let mut track = HeadTrack::new(PoseLimits::default());
    assert_eq!(track.at(0.0), Err(PoseError::NoPose { time_s: 0.0 }));
    track.push(sample(1.0, 0.0, 0.0)).unwrap();
    assert_eq!(track.at(0.9), Err(PoseError::NoPose { time_s: 0.9 }));
    let stale = track.at(1.2).unwrap_err();
    assert!(matches!(stale, PoseError::Stale { .. }));
    assert!(stale.to_string().contains("is the motion capture running?"));
    // A jump in time is a gap; so is an untracked frame.
    track.push(sample(1.3, 0.0, 0.0)).unwrap();
    assert_eq!(
        track.at(1.1),
        Err(PoseError::TrackingGap {
            time_s: 1.1,
            from_s: 1.0,
            to_s: 1.3
        })
    );
    track
        .push(PoseSample {
            tracked: false,
            ..sample(1.31, 0.0, 0.0)
        })
        .unwrap();
    track.push(sample(1.32, 0.0, 0.0)).unwrap();
    assert!(matches!(
        track.at(1.305),
        Err(PoseError::TrackingGap {
            from_s: 1.3,
            to_s: 1.32,
            ..
        })
    ));
    assert!(matches!(
        track.at(1.315),
        Err(PoseError::TrackingGap {
            from_s: 1.3,
            to_s: 1.32,
            ..
        })
    ));
    assert!(track.at(1.325).is_ok());
    // Older than the newest, non-finite, non-unit.
    assert!(matches!(
        track.push(sample(1.315, 0.0, 0.0)),
        Err(PoseError::OutOfOrder { .. })
    ));
    // Stamped like the newest: it replaces it.
    track.push(sample(1.32, 0.5, 0.0)).unwrap();
    assert_eq!(track.at(1.32).unwrap(), track.at(1.33).unwrap());
    assert_eq!(track.at(1.32).unwrap().translation().x, 0.5);
    assert!(matches!(
        track.push(sample(f64::NAN, 0.0, 0.0)),
        Err(PoseError::NotFinite { .. })
    ));
    let bad = PoseSample {
        orientation: Quaternion::new(1.0, 0.1, 0.0, 0.0),
        ..sample(2.0, 0.0, 0.0)
    };
    let err = track.push(bad).unwrap_err();
    assert!(matches!(err, PoseError::NonUnitQuaternion { .. }));
    assert!(
        err.to_string().contains("quaternion of norm 1.00498"),
        "{err}"
    );
    assert!(matches!(
        track.at(f64::INFINITY),
        Err(PoseError::NotFinite { .. })
    ));
}

#[test]
fn the_track_keeps_only_its_capacity() {
    let mut track = HeadTrack::new(PoseLimits {
        capacity: 10,
        ..PoseLimits::default()
    });
    for i in 0..100 {
        track.push(sample(i as f64 * 0.01, 0.0, 0.0)).unwrap();
    }
    assert!(track.at(0.95).is_ok());
    assert!(matches!(track.at(0.5), Err(PoseError::NoPose { .. })));
}

#[test]
fn the_chain_puts_a_seen_point_back_where_it_was() {
    let camera = CameraModel::new(
        Intrinsics {
            width: 64,
            height: 48,
            fx: 40.0,
            fy: 40.0,
            ppx: 31.5,
            ppy: 23.5,
        },
        Distortion::InverseBrownConrady([0.01, -0.002, 0.0005, 0.0003, 0.0]),
    )
    .unwrap();
    let camera_to_head = Isometry::<Camera, Head>::from_parts(
        Vector3::new(0.0, -0.05, 0.08),
        UnitQuaternion::from_euler_angles(0.1, -0.05, 0.0),
    );
    let world_to_base = Isometry::<World, Base>::from_parts(
        Vector3::new(-1.0, 0.3, -0.8),
        UnitQuaternion::from_euler_angles(0.0, 0.0, 1.2),
    );
    let rig = GazeRig {
        camera,
        method: Method::Pinhole,
        camera_to_head,
        world_to_base,
    };
    let mut track = HeadTrack::new(PoseLimits::default());
    track.push(sample(10.0, 0.2, 0.3)).unwrap();
    track.push(sample(10.02, 0.22, 0.32)).unwrap();
    let head_to_world = track.at(10.01).unwrap();
    // A point in front of the camera, and where it is in the base frame, by 4x4 matrices.
    let in_camera = Point3::<Camera>::new(0.1, -0.05, 0.9);
    let chain = world_to_base.iso.to_homogeneous()
        * head_to_world.iso.to_homogeneous()
        * camera_to_head.iso.to_homogeneous();
    let t = chain * nalgebra::Vector4::new(0.1, -0.05, 0.9, 1.0);
    let target = Point3::<Base>::new(t.x, t.y, t.z);
    let pixel = camera.project(&in_camera).unwrap();
    // A depth image (1 mm units) that holds that z around the pixel, with holes.
    let z_mm = (in_camera.z() * 1000.0).round() as u16;
    let data: Vec<u16> = (0..64 * 48)
        .map(|i| if i % 3 == 0 { 0 } else { z_mm })
        .collect();
    let depth = DepthImage::new(64, 48, &data, 0.001).unwrap();
    let window = DepthWindow::new(5, 0.1, 8.0).unwrap();
    let got = rig
        .gaze_point(pixel, 10.01, &depth, &window, &track)
        .unwrap();
    // Within the depth quantisation (0.5 mm along the ray).
    assert!(got.distance(&target) < 1e-3, "{got:?} vs {target:?}");
    // The same through the eye tracker's scene camera (half resolution, shifted by 4 px).
    let scene_to_depth = gazegrammar::perception::mapping::ImageMap {
        matrix: nalgebra::Matrix3::new(2.0, 0.0, 4.0, 0.0, 2.0, 0.0, 0.0, 0.0, 1.0),
    };
    let scene_pixel =
        gazegrammar::perception::camera::Pixel::new((pixel.u - 4.0) / 2.0, pixel.v / 2.0);
    let via_scene = rig
        .gaze_point_from_scene(scene_pixel, &scene_to_depth, 10.01, &depth, &window, &track)
        .unwrap();
    assert!(via_scene.distance(&got) < 1e-12);
    // A sample after tracking stopped gives no point.
    assert!(matches!(
        rig.gaze_point(pixel, 11.0, &depth, &window, &track),
        Err(GazeError::Pose(PoseError::Stale { .. }))
    ));
}
