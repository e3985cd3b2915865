//! What a session cannot use is never silent: refused head poses and detector frames,
//! detector labels no class declares, gaze samples without a 3D point and inputs out of time
//! order each come back as a typed value and are counted in `Session::dropped`; every
//! stream follows one time-ordering rule (never back; an equal stamp is accepted).

use std::path::Path;

use gazegrammar::drivers::sim::{SimGlove, SimGloveConfig};
use gazegrammar::engine::InputError;
use gazegrammar::nalgebra::{Quaternion, Vector3};
use gazegrammar::perception::detections::{Detection, DetectionFrame};
use gazegrammar::perception::eyetracker::GazeSample;
use gazegrammar::perception::gaze3d::GazeError;
use gazegrammar::perception::head_pose::{PoseError, PoseSample};
use gazegrammar::perception::scene::{PixelBox, ScenePixel};
use gazegrammar::perception::tracking::TrackingError;
use gazegrammar::session::{DepthRoi, Dropped, NoRecorder};
use gazegrammar::sim::setup::load_assist;

fn pose(time_s: f64) -> PoseSample {
    PoseSample {
        time_s,
        position_m: Vector3::new(0.0, 0.0, 1.2),
        orientation: Quaternion::identity(),
        tracked: true,
    }
}

fn frame(time_s: f64, label: &str) -> DetectionFrame {
    DetectionFrame {
        time_s,
        detections: vec![Detection {
            bbox: PixelBox::new(100.0, 100.0, 200.0, 200.0).unwrap(),
            label: label.to_string(),
            confidence: 0.9,
        }],
    }
}

#[test]
fn what_a_session_cannot_use_is_returned_and_counted() {
    let verified = load_assist(Path::new(env!("CARGO_MANIFEST_DIR"))).unwrap();
    let glove = SimGlove::new(SimGloveConfig::default());
    let mut session = gazegrammar::sim::world::session(verified, glove, NoRecorder).unwrap();
    assert_eq!(*session.dropped(), Dropped::default());

    // Head poses: an equal stamp is accepted, an older one refused.
    session.on_head_pose(pose(1.0)).unwrap();
    session.on_head_pose(pose(1.0)).unwrap();
    assert!(matches!(
        session.on_head_pose(pose(0.5)),
        Err(PoseError::OutOfOrder { .. })
    ));
    // Detector frames: the same rule; a label no class declares is named and counted.
    let classified = session.on_detections(&frame(1.0, "cup")).unwrap();
    assert!(classified.unknown_labels().is_empty());
    let classified = session.on_detections(&frame(1.0, "teapot")).unwrap();
    assert_eq!(classified.unknown_labels(), ["teapot"]);
    assert!(matches!(
        session.on_detections(&frame(0.5, "cup")),
        Err(TrackingError::OutOfOrder { .. })
    ));
    // A gaze sample over a hole in the depth has an observation but no 3D point.
    let sample = GazeSample {
        time_s: 1.0,
        pixel: ScenePixel::new(150.0, 150.0),
        confidence: 1.0,
    };
    let hole = DepthRoi {
        left: 145,
        top: 145,
        width: 9,
        height: 9,
        data: vec![0; 81],
        unit_m: 0.001,
    };
    let mut events = Vec::new();
    let gazed = session.on_gaze(&sample, &hole, &mut events).unwrap();
    assert!(matches!(gazed.point, Err(GazeError::Depth(_))), "{gazed:?}");
    assert!(gazed.observation.gazed.is_some_and(|g| g.target.is_none()));
    // The engine: an equal stamp is accepted, an older input refused.
    session.tick(1.0, &mut events).unwrap();
    assert!(matches!(
        session.tick(0.5, &mut events),
        Err(InputError::OutOfOrder { .. })
    ));
    assert_eq!(
        *session.dropped(),
        Dropped {
            head_poses: 1,
            detection_frames: 1,
            unknown_labels: 1,
            gaze_points: 1,
            inputs: 1,
        }
    );
}
