//! The depth fallback through the real 3D gaze chain: an object whose gaze point has no depth
//! gets the 3D point at the centre of its box.

use gazegrammar::catalog::{AffordanceSet, ObjectClass, Objects, Shape};
use gazegrammar::grammar::span::SourceFile;
use gazegrammar::perception::box_depth::BoxDepth;
use gazegrammar::perception::camera::{CameraModel, Distortion, Intrinsics, Method};
use gazegrammar::perception::depth::{DepthImage, DepthWindow};
use gazegrammar::perception::detections::{Detection, DetectionFrame, LabelMap};
use gazegrammar::perception::eyetracker::GazeSample;
use gazegrammar::perception::frames::{Isometry, Point3};
use gazegrammar::perception::gaze3d::GazeRig;
use gazegrammar::perception::head_pose::{HeadTrack, PoseLimits, PoseSample};
use gazegrammar::perception::mapping::ImageMap;
use gazegrammar::perception::observer::{Observer, ObserverConfig};
use gazegrammar::perception::scene::{PixelBox, ScenePixel};
use nalgebra::{Matrix3, Quaternion, Vector3};

#[test]
fn an_object_without_a_gaze_point_is_reached_at_its_box_centre() {
    let camera = CameraModel::new(
        Intrinsics {
            width: 640,
            height: 480,
            fx: 500.0,
            fy: 500.0,
            ppx: 319.5,
            ppy: 239.5,
        },
        Distortion::None,
    )
    .unwrap();
    let rig = GazeRig {
        camera,
        method: Method::Pinhole,
        camera_to_head: Isometry::identity(),
        world_to_base: Isometry::identity(),
    };
    let scene_to_depth = ImageMap {
        matrix: Matrix3::identity(),
    };
    // A wall 1.2 m away (depth units of 1 mm).
    let data = vec![1200u16; 640 * 480];
    let depth = DepthImage::new(640, 480, &data, 0.001).unwrap();
    let window = DepthWindow::new(3, 0.1, 10.0).unwrap();
    let mut head = HeadTrack::new(PoseLimits::default());
    for time_s in [0.0, 0.01] {
        head.push(PoseSample {
            time_s,
            position_m: Vector3::zeros(),
            orientation: Quaternion::identity(),
            tracked: true,
        })
        .unwrap();
    }
    let fallback = BoxDepth {
        rig: &rig,
        scene_to_depth: &scene_to_depth,
        depth: &depth,
        window: &window,
        head: &head,
    };

    let labels = LabelMap::from_objects(&Objects {
        bits: Vec::new(),
        classes: vec![ObjectClass {
            name: "cup".into(),
            affordances: AffordanceSet(0b11),
            labels: vec!["cup".into()],
            shape: Shape::Sphere { radius_m: 0.04 },
            mass_kg: 0.3,
            span: SourceFile::new("objects.yaml", "").span(0, 0),
        }],
        empty_hand: AffordanceSet(0b01),
    })
    .unwrap();
    let mut observer = Observer::new(&ObserverConfig::default(), labels).unwrap();
    observer
        .on_detections(&DetectionFrame {
            time_s: 0.0,
            detections: vec![Detection {
                // Centred on the principal point: (320, 240) in scene pixels is the centre
                // of pixel (319.5, 239.5) in the camera's convention.
                bbox: PixelBox::new(290.0, 210.0, 350.0, 270.0).unwrap(),
                label: "cup".into(),
                confidence: 0.9,
            }],
        })
        .unwrap();
    let sample = GazeSample {
        time_s: 0.005,
        pixel: ScenePixel::new(340.0, 250.0),
        confidence: 0.9,
    };
    let target = observer
        .on_gaze(&sample, None, &fallback)
        .gazed
        .unwrap()
        .target
        .unwrap();
    assert!(
        (target.coords
            - Point3::<gazegrammar::perception::frames::Base>::new(0.0, 0.0, 1.2).coords)
            .norm()
            < 1e-9,
        "{target:?}"
    );
}
