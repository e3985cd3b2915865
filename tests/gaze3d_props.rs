//! Property tests: no input makes the 3D-gaze layer panic or return a non-finite point; bad
//! input (NaN/infinite pixels or depths, pixels outside the image, empty depth windows,
//! degenerate calibration sets, malformed files) gives a typed error.

use gazegrammar::perception::calibration::{UserProfile, calibrate_tcp_offset, fit_rigid};
use gazegrammar::perception::camera::{
    CameraModel, DeprojectError, Distortion, Intrinsics, Method, Pixel, parse_camera,
};
use gazegrammar::perception::depth::{DepthError, DepthImage, DepthWindow};
use gazegrammar::perception::frames::{Base, Camera, Point3, World};
use gazegrammar::perception::head_pose::{HeadTrack, PoseLimits, PoseSample};
use gazegrammar::perception::mapping::ImageMap;
use gazegrammar::perception::stats::{normal_test, one_way_anova, spearman, summary};
use nalgebra::{Quaternion, Vector3};
use proptest::prelude::*;

/// Any f64, with NaN, infinities, zeros and huge values well represented.
fn any_f64() -> impl Strategy<Value = f64> {
    prop_oneof![
        3 => -2000.0..2000.0f64,
        1 => Just(f64::NAN),
        1 => Just(f64::INFINITY),
        1 => Just(f64::NEG_INFINITY),
        1 => Just(0.0),
        1 => prop_oneof![Just(1e300), Just(-1e300), Just(1e-300), Just(5e-324)],
        1 => any::<f64>(),
    ]
}

fn any_distortion() -> impl Strategy<Value = Distortion> {
    let c = -0.5..0.5f64;
    prop_oneof![
        Just(Distortion::None),
        prop::array::uniform5(c.clone()).prop_map(Distortion::BrownConrady),
        prop::array::uniform5(c.clone()).prop_map(Distortion::InverseBrownConrady),
        prop::array::uniform4(c).prop_map(Distortion::KannalaBrandt4),
    ]
}

fn camera() -> impl Strategy<Value = CameraModel> {
    (
        1u32..2000,
        1u32..2000,
        1.0..3000.0f64,
        1.0..3000.0f64,
        any_distortion(),
    )
        .prop_map(|(width, height, fx, fy, distortion)| {
            let k = Intrinsics {
                width,
                height,
                fx,
                fy,
                ppx: width as f64 / 2.0,
                ppy: height as f64 / 2.0,
            };
            CameraModel::new(k, distortion).unwrap()
        })
}

fn pixels(n: usize) -> impl Strategy<Value = Vec<(Pixel, Pixel)>> {
    prop::collection::vec(
        (any_f64(), any_f64(), any_f64(), any_f64())
            .prop_map(|(a, b, c, d)| (Pixel::new(a, b), Pixel::new(c, d))),
        0..n,
    )
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn deprojection_gives_a_finite_point_or_a_typed_error(
        camera in camera(), u in any_f64(), v in any_f64(), d in any_f64(), paper in any::<bool>()
    ) {
        let method = if paper { Method::PaperFov } else { Method::Pinhole };
        let k = *camera.intrinsics();
        match camera.deproject_with(method, Pixel::new(u, v), d) {
            Ok(p) => {
                prop_assert!(p.is_finite(), "{p:?}");
                prop_assert!(u.is_finite() && v.is_finite() && d.is_finite() && d > 0.0);
                prop_assert!(u >= -0.5 && u <= k.width as f64 - 0.5 && v >= -0.5 && v <= k.height as f64 - 0.5);
            }
            Err(e) => {
                prop_assert!(!e.to_string().is_empty());
                if !(u.is_finite() && v.is_finite()) {
                    prop_assert!(matches!(e, DeprojectError::PixelNotFinite { .. }), "{e}");
                }
            }
        }
    }

    #[test]
    fn batch_deprojection_equals_one_by_one(
        camera in camera(),
        samples in prop::collection::vec((any_f64(), any_f64(), any_f64()), 0..11),
        inside in prop::collection::vec((0.0..1.0f64, 0.0..1.0f64, 0.1..10.0f64), 0..11)
    ) {
        let k = *camera.intrinsics();
        let mut all: Vec<(Pixel, f64)> = samples.iter().map(|&(u, v, d)| (Pixel::new(u, v), d)).collect();
        all.extend(inside.iter().map(|&(a, b, d)| (Pixel::new(a * k.width as f64 - 0.5, b * k.height as f64 - 0.5), d)));
        let mut batch = Vec::new();
        camera.deproject_batch(&all, &mut batch);
        let single: Vec<_> = all.iter().map(|&(p, d)| camera.deproject(p, d)).collect();
        // Compared as text: errors may carry NaN, which is never == itself.
        prop_assert_eq!(format!("{batch:?}"), format!("{single:?}"));
    }

    #[test]
    fn projection_gives_a_finite_pixel_or_a_typed_error(
        camera in camera(), x in any_f64(), y in any_f64(), z in any_f64()
    ) {
        match camera.project(&Point3::<Camera>::new(x, y, z)) {
            Ok(p) => prop_assert!(z > 0.0 && p.u.is_finite() && p.v.is_finite()),
            Err(e) => prop_assert!(!e.to_string().is_empty()),
        }
    }

    #[test]
    fn depth_window_gives_a_measured_depth_or_a_typed_error(
        w in 1u32..20, h in 1u32..20, raw in prop::collection::vec(prop_oneof![Just(0u16), any::<u16>()], 400),
        u in any_f64(), v in any_f64(), size in 0usize..20, min in any_f64(), max in any_f64()
    ) {
        let data = &raw[..(w * h) as usize];
        let image = DepthImage::new(w, h, data, 0.001).unwrap();
        let Ok(window) = DepthWindow::new(size, min, max) else { return Ok(()) };
        match image.depth_at(Pixel::new(u, v), &window) {
            Ok(d) => prop_assert!(d >= min && d <= max && data.contains(&((d / 0.001).round() as u16))),
            Err(e) => {
                let expected = matches!(e, DepthError::PixelNotFinite { .. }
                    | DepthError::PixelOutsideImage { .. } | DepthError::NoValidDepth { .. });
                prop_assert!(expected, "{}", e);
            }
        }
    }

    #[test]
    fn head_track_never_panics(
        samples in prop::collection::vec((any_f64(), any_f64(), any_f64(), any_f64(), any_f64(), any::<bool>()), 0..20),
        queries in prop::collection::vec(any_f64(), 0..10)
    ) {
        let mut track = HeadTrack::new(PoseLimits::default());
        for (t, x, qw, qx, qy, tracked) in samples {
            let _ = track.push(PoseSample {
                time_s: t,
                position_m: Vector3::new(x, 0.0, 0.0),
                orientation: Quaternion::new(qw, qx, qy, 0.0),
                tracked,
            });
        }
        for t in queries {
            if let Ok(pose) = track.at(t) {
                prop_assert!(pose.translation().iter().all(|c| c.is_finite()));
                prop_assert!(pose.rotation().coords.iter().all(|c| c.is_finite()));
            }
        }
    }

    #[test]
    fn image_map_calibration_never_panics(pairs in pixels(8)) {
        for fit in [ImageMap::calibrate_affine(&pairs), ImageMap::calibrate_homography(&pairs)].into_iter().flatten() {
            prop_assert!(fit.rms_residual_px.is_finite());
        }
    }

    #[test]
    fn rigid_and_tcp_calibration_never_panic(
        coords in prop::collection::vec((any_f64(), any_f64(), any_f64(), any_f64(), any_f64(), any_f64()), 0..12)
    ) {
        let pairs: Vec<(Point3<World>, Point3<Base>)> = coords.iter()
            .map(|&(a, b, c, d, e, f)| (Point3::new(a, b, c), Point3::new(d, e, f))).collect();
        if let Ok(fit) = fit_rigid(&pairs) {
            prop_assert!(fit.rms_residual_m.is_finite());
        }
        let samples: Vec<(Point3<Base>, Point3<Base>)> = coords.iter()
            .map(|&(a, b, c, d, e, f)| (Point3::new(a, b, c), Point3::new(d, e, f))).collect();
        if let Ok(offset) = calibrate_tcp_offset(&samples) {
            prop_assert!(offset.offset.coords.iter().all(|c| c.is_finite()));
        }
    }

    #[test]
    fn statistics_never_panic(
        a in prop::collection::vec(any_f64(), 0..30), b in prop::collection::vec(any_f64(), 0..30)
    ) {
        if let Ok(s) = summary(&a) {
            prop_assert!(s.mean.is_finite() && s.sd.is_finite());
        }
        if let Ok(t) = normal_test(&a) {
            prop_assert!(t.k2.is_finite() && (0.0..=1.0).contains(&t.p));
        }
        if let Ok(s) = spearman(&a, &b) {
            prop_assert!((-1.0..=1.0).contains(&s.rho) && (0.0..=1.0).contains(&s.p));
        }
        if let Ok(f) = one_way_anova(&[a.clone(), b.clone()]) {
            prop_assert!(f.f.is_finite() && (0.0..=1.0).contains(&f.p));
        }
    }

    #[test]
    fn camera_and_profile_files_never_panic(text in "\\PC{0,200}") {
        let _ = parse_camera(&text, "x.yaml");
        let _ = UserProfile::parse(&text, "x.yaml");
    }

    #[test]
    fn camera_yaml_with_random_fields_never_panics(
        keys in prop::collection::vec(prop::sample::select(vec![
            "width", "height", "fx", "fy", "ppx", "ppy", "model", "coeffs", "k", "d",
            "distortion_model", "fov_deg", "camera_matrix", "image_width",
        ]), 0..10),
        values in prop::collection::vec(prop::sample::select(vec![
            "0", "-1", "640", "1e308", ".nan", ".inf", "[1, 2, 3]", "[0, 0, 0, 0, 0]",
            "brown_conrady", "plumb_bob", "kannala_brandt4", "[645, 0, 320, 0, 645, 240, 0, 0, 1]",
            "{data: [1]}", "[90, 60]", "''", "~",
        ]), 10)
    ) {
        let text: String = keys.iter().zip(&values).map(|(k, v)| format!("{k}: {v}\n")).collect();
        if let Ok(camera) = parse_camera(&text, "x.yaml") {
            let k = camera.intrinsics();
            prop_assert!(k.fx > 0.0 && k.fy > 0.0 && k.width > 0 && k.height > 0);
        }
    }
}
