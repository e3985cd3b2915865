//! Recordings of sessions the simulator did not set up: the stored set-up (another rig,
//! another workspace and limits, an arm slower than the twin) replays every decision, the
//! simulator's set-up does not; a grammar reloaded mid-session replays with the reload; a
//! damaged `setup.yaml` is a clear error.
#![cfg(feature = "mcap")]

mod common;

use std::cell::RefCell;
use std::fs::File;
use std::io::BufReader;
use std::path::{Path, PathBuf};
use std::rc::Rc;

use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion};
use proptest::prelude::*;

use common::recording::demo;
use gazegrammar::drivers::sim::{SimArm, SimArmConfig, SimGlove, SimGloveConfig};
use gazegrammar::engine::kinematics::Joints;
use gazegrammar::engine::{
    AngularLimits, Arm, ArmError, ArmModel, ArmStatus, Event, EventKind, Glove, LinearLimits, Pose,
    Primitive, ToolRotation,
};
use gazegrammar::grammar::SourceFile;
use gazegrammar::machine::load::compile_source;
use gazegrammar::machine::{Acceptance, Verified};
use gazegrammar::perception::frames::{Base, Camera, Head, Isometry, World};
use gazegrammar::perception::head_pose::PoseSample;
use gazegrammar::record::info::info;
use gazegrammar::record::reader::{Item, RecordingReader};
use gazegrammar::record::replay::{ReplayOptions, replay, replay_with};
use gazegrammar::record::writer::create_file;
use gazegrammar::record::{McapRecorder, Provenance, topics};
use gazegrammar::ros2msg::decode;
use gazegrammar::ros2msg::gazegrammar_msgs as gg;
use gazegrammar::session::setup::{ArmKind, BoxSetup, GloveKind, Transform};
use gazegrammar::session::{Record, Recorder, Session, Setup};
use gazegrammar::sim::setup::load_assist;

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn tmp(name: &str) -> PathBuf {
    Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("{name}-{}.mcap", std::process::id()))
}

fn provenance() -> Provenance {
    Provenance::read(
        Path::new("grammars/assist.grammar"),
        Path::new("objects.yaml"),
        Path::new("actions"),
        Default::default(),
    )
    .unwrap()
}

/// The motion-capture world of the other lab, moved and turned from the simulator's.
fn world_shift() -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::new(0.35, -0.2, 0.1),
        UnitQuaternion::from_euler_angles(0.0, 0.0, 0.6),
    )
}

/// The other lab's head frame (the markers sit elsewhere on the glasses).
fn head_shift() -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::new(0.04, 0.01, -0.03),
        UnitQuaternion::from_euler_angles(0.15, -0.1, 0.0),
    )
}

/// A set-up that is not the simulator's: the same camera placed through other frames, a
/// tighter speed limit, a larger workspace without keep-outs, a UR10 that is not the twin.
fn other_setup() -> Setup {
    let mut s = gazegrammar::sim::world::setup();
    s.source = "lab".to_string();
    let rig = s.rig.gaze_rig().unwrap();
    let world_to_base: Isometry<World, Base> =
        Isometry::from_isometry(rig.world_to_base.iso * world_shift().inverse());
    let camera_to_head: Isometry<Camera, Head> =
        Isometry::from_isometry(head_shift() * rig.camera_to_head.iso);
    s.rig.world_to_base = Transform::of(&world_to_base);
    s.rig.camera_to_head = Transform::of(&camera_to_head);
    s.engine.workspace = BoxSetup {
        min_m: [0.1, -0.8, 0.0],
        max_m: [1.1, 0.8, 0.9],
    };
    s.engine.keep_outs.clear();
    s.engine.max_speed_m_s = 0.3;
    s.engine.step_timeout_margin_s = 6.0;
    s.arm.kind = ArmKind::Ur10;
    s.arm.initial_joints = None;
    s.glove = GloveKind::Wire;
    s
}

/// A head pose of the simulator's world and head frames in the other lab's.
fn to_other_lab(p: PoseSample) -> PoseSample {
    let Some(q) = UnitQuaternion::try_new(p.orientation, 1e-9) else {
        return p;
    };
    let head_to_world = Isometry3::from_parts(p.position_m.into(), q);
    let moved = world_shift() * head_to_world * head_shift().inverse();
    let r = moved.rotation;
    PoseSample {
        position_m: moved.translation.vector,
        orientation: Quaternion::new(r.w, r.i, r.j, r.k),
        ..p
    }
}

/// A UR10 that moves at half the twin's pace (its clock runs at half speed).
struct SlowArm(SimArm);

impl Arm for SlowArm {
    fn move_linear(&mut self, now: f64, t: &Pose, l: &LinearLimits) -> Result<(), ArmError> {
        self.0.move_linear(now / 2.0, t, l)
    }
    fn rotate_tool(
        &mut self,
        now: f64,
        r: &ToolRotation,
        l: &AngularLimits,
    ) -> Result<(), ArmError> {
        self.0.rotate_tool(now / 2.0, r, l)
    }
    fn stop(&mut self, now: f64) -> Result<(), ArmError> {
        self.0.stop(now / 2.0)
    }
    fn poll(&mut self, now: f64) -> Result<ArmStatus, ArmError> {
        self.0.poll(now / 2.0)
    }
    fn pose(&self) -> Pose {
        self.0.pose()
    }
    fn status(&self) -> ArmStatus {
        self.0.status()
    }
    fn model(&self) -> ArmModel {
        self.0.model()
    }
    fn joints(&self) -> Joints {
        self.0.joints()
    }
    fn clear_fault(&mut self, now: f64) -> Result<(), ArmError> {
        self.0.clear_fault(now / 2.0)
    }
}

type Shared = Rc<RefCell<McapRecorder<std::io::BufWriter<File>>>>;

/// A glove that always closes on something.
fn holding_glove() -> SimGlove {
    let glove = SimGlove::new(SimGloveConfig::default());
    glove.contents().set(Some(0.5));
    glove
}

/// Feeds the inputs of the recording at `inputs` (head poses through `head`) to a session,
/// ticking at its ticks; `at_tick` runs before each tick and may replace the session.
fn drive<A: Arm, G: Glove>(
    inputs: &Path,
    mut session: Session<A, G, Shared>,
    head: impl Fn(PoseSample) -> PoseSample,
    mut at_tick: impl FnMut(f64, Session<A, G, Shared>) -> Session<A, G, Shared>,
) -> Vec<Event> {
    let mut events = Vec::new();
    let mut gaze = None;
    let mut reader = RecordingReader::new(BufReader::new(File::open(inputs).unwrap())).only(&[
        topics::HEAD_POSE_RAW,
        topics::DETECTIONS_RAW,
        topics::GAZE,
        topics::DEPTH,
        topics::ROBOT_STATE,
    ]);
    while let Some(item) = reader.next_item() {
        let Item::Message { channel, data, .. } = item.unwrap() else {
            continue;
        };
        match &*channel.topic {
            topics::HEAD_POSE_RAW => {
                let m: gg::HeadPose = decode(data).unwrap();
                let _ = session.on_head_pose(head((&m).into()));
            }
            topics::DETECTIONS_RAW => {
                let m: gg::Detections = decode(data).unwrap();
                let _ = session.on_detections(&(&m).try_into().unwrap());
            }
            topics::GAZE => {
                let m: gg::GazeSample = decode(data).unwrap();
                gaze = Some((&m).into());
            }
            topics::DEPTH => {
                let m: gg::DepthRoi = decode(data).unwrap();
                if let Some(sample) = gaze.take() {
                    let roi = (&m).try_into().unwrap();
                    session.on_gaze(&sample, &roi, &mut events).unwrap();
                }
            }
            _ => {
                let m: gg::RobotState = decode(data).unwrap();
                session = at_tick(m.time_s, session);
                session.tick(m.time_s, &mut events).unwrap();
            }
        }
    }
    events
}

fn assist() -> Verified {
    load_assist(root()).unwrap()
}

/// The demo's inputs through a session of [`other_setup`] on the slow arm, recorded.
fn record_other_lab(path: &Path) -> Vec<Event> {
    let verified = assist();
    let setup = other_setup();
    let recorder = create_file(
        path,
        verified.machine(),
        &verified.catalog().objects,
        &setup,
        &provenance(),
    )
    .unwrap();
    let shared = Rc::new(RefCell::new(recorder));
    let mut arm = SimArm::new(SimArmConfig::default());
    arm.park(&setup.arm.initial_tool().unwrap()).unwrap();
    let session = setup
        .session(verified, SlowArm(arm), holding_glove(), shared.clone())
        .unwrap();
    let events = drive(demo(), session, to_other_lab, |_, s| s);
    shared.borrow_mut().finish().unwrap();
    events
}

fn chosen(events: &[Event]) -> usize {
    events
        .iter()
        .filter(|e| matches!(e.kind, EventKind::TransitionChosen { .. }))
        .count()
}

#[test]
fn another_labs_session_replays_with_its_set_up_and_not_with_the_simulators() {
    let path = tmp("other-lab");
    let events = record_other_lab(&path);
    assert!(chosen(&events) >= 2, "the session made too few decisions");
    let open = || BufReader::new(File::open(&path).unwrap());
    let report = replay(open(), None).unwrap();
    assert!(report.divergence.is_none(), "{:?}", report.divergence);
    assert!(report.damage.is_none(), "{:?}", report.damage);
    assert_eq!(report.matched as usize, events.len());
    assert!(report.commands >= 2, "{report:?}");
    assert_eq!(report.setup, "recorded (lab)");
    assert_eq!(report.arm, "as recorded (ur10)");
    // The same inputs read through the simulator's rig and limits diverge.
    let sim = gazegrammar::sim::world::setup();
    let options = ReplayOptions {
        grammar: None,
        setup: Some(&sim),
    };
    let control = replay_with(open(), options).unwrap();
    let d = control.divergence.expect("the simulator's set-up diverges");
    assert!(d.recorded.is_some() || d.replayed.is_some());
    // A what-if runs the twin from the recorded initial pose.
    let grammar = SourceFile::read(root().join("tests/record/no_pour.grammar")).unwrap();
    let what_if = replay(open(), Some(&grammar)).unwrap();
    assert!(
        what_if.what_if && what_if.arm.contains("twin"),
        "{what_if:?}"
    );
    // `info` shows the stored set-up.
    let summary = info(open());
    assert_eq!(summary.setup, Some(other_setup()));
}

#[test]
fn the_demo_stores_the_simulators_set_up() {
    use gazegrammar::sim::{Noise, SimConfig, calibrate, world};
    let summary = info(BufReader::new(File::open(demo()).unwrap()));
    // The demo's user is calibrated first; the set-up carries their TCP offset.
    let config = calibrate::calibrated(&assist(), &SimConfig::new(1, 0, Noise::default())).unwrap();
    assert_eq!(summary.setup, Some(world::setup_for(&config)));
    assert_ne!(world::setup_for(&config), world::setup());
    let report = replay(BufReader::new(File::open(demo()).unwrap()), None).unwrap();
    assert_eq!(report.setup, "recorded (sim)");
    assert!(report.commands > 0);
}

#[test]
fn a_set_up_reads_back_to_the_same_bits() {
    for setup in [gazegrammar::sim::world::setup(), other_setup()] {
        let text = setup.to_yaml();
        assert_eq!(
            Setup::from_yaml(&text, "setup.yaml").unwrap(),
            setup,
            "{text}"
        );
    }
}

#[test]
fn a_reloaded_grammar_replays_from_the_reload_on() {
    let path = tmp("reload");
    let verified = assist();
    let setup = gazegrammar::sim::world::setup();
    let recorder = create_file(
        &path,
        verified.machine(),
        &verified.catalog().objects,
        &setup,
        &provenance(),
    )
    .unwrap();
    let shared = Rc::new(RefCell::new(recorder));
    let arm = SimArm::new(SimArmConfig::default());
    let catalog = verified.catalog().clone();
    let session = setup
        .session(verified, arm, holding_glove(), shared.clone())
        .unwrap();
    let text = std::fs::read_to_string(root().join("tests/record/no_pour.grammar")).unwrap();
    let grammar = SourceFile::new("tests/record/no_pour.grammar", text);
    let no_pour = compile_source(&grammar, catalog)
        .and_then(|c| c.certify(&Acceptance::default()))
        .unwrap();
    // Halfway through the demo, while the arm rests, the grammar is swapped as the node does:
    // a new session on the same devices.
    let mut reloaded_at = None;
    let events = drive(
        demo(),
        session,
        |p| p,
        |time_s, session| {
            let resting = session.engine().arm().status() == ArmStatus::Steady;
            if reloaded_at.is_some() || time_s < 15.0 || !resting {
                return session;
            }
            reloaded_at = Some(time_s);
            shared.borrow_mut().record(Record::GrammarReloaded {
                time_s,
                machine: no_pour.machine(),
                grammar: &grammar,
            });
            let (engine, recorder) = session.into_parts();
            let (arm, glove) = engine.into_devices();
            setup
                .session(no_pour.clone(), arm, glove, recorder)
                .unwrap()
        },
    );
    shared.borrow_mut().finish().unwrap();
    let reloaded_at = reloaded_at.expect("the arm rested after 15 s");
    let report = replay(BufReader::new(File::open(&path).unwrap()), None).unwrap();
    assert!(report.divergence.is_none(), "{:?}", report.divergence);
    assert_eq!(report.matched as usize, events.len());
    assert_eq!(report.reloads.len(), 1);
    assert!((report.reloads[0] - reloaded_at).abs() < 0.05, "{report:?}");
    // Both grammars are stored; the file is still made with the first.
    let summary = info(BufReader::new(File::open(&path).unwrap()));
    assert_eq!(summary.grammar.as_deref(), Some("grammars/assist.grammar"));
    assert!(
        summary
            .attachments
            .contains_key("grammar/tests/record/no_pour.grammar")
    );
    // The demo pours after that time; the reloaded grammar never does.
    assert!(pours(&demo_commands(), reloaded_at) > 0);
    let turns = events.iter().filter(|e| {
        e.time_s > reloaded_at
            && matches!(
                &e.kind,
                EventKind::StepStarted {
                    primitive: Primitive::RotateTool { .. },
                    ..
                }
            )
    });
    assert_eq!(turns.count(), 0);
    assert!(chosen(&events) > 2);
}

/// The demo's recorded commands.
fn demo_commands() -> Vec<gg::ActionCommand> {
    let mut reader = RecordingReader::new(BufReader::new(File::open(demo()).unwrap()))
        .only(&[topics::ACTION_COMMAND]);
    let mut commands = Vec::new();
    while let Some(item) = reader.next_item() {
        if let Item::Message { data, .. } = item.unwrap() {
            commands.push(decode(data).unwrap());
        }
    }
    commands
}

/// Tool rotations commanded after `after_s`.
fn pours(commands: &[gg::ActionCommand], after_s: f64) -> usize {
    commands
        .iter()
        .filter(|c| {
            c.primitive == gg::ActionCommand::PRIMITIVE_ROTATE_TOOL
                && c.header.stamp.seconds() > after_s
        })
        .count()
}

/// A file made before set-ups were stored (and before the users' TCP offset calibration): an
/// uncalibrated user's pick and place in the simulator, recorded, without its `setup.yaml`;
/// and the path of the file as recorded.
fn recording_without_setup() -> (Vec<u8>, PathBuf) {
    let (mut world, shared, path) =
        common::recording::recorded_world("no-setup", gazegrammar::sim::Noise::default());
    world
        .run_task(gazegrammar::sim::Task::PickPlace, &mut |_| {})
        .unwrap();
    drop(world);
    shared.borrow_mut().finish().unwrap();
    let bytes = std::fs::read(&path).unwrap();
    let mut out = std::io::Cursor::new(Vec::new());
    let mut writer = mcap::WriteOptions::new()
        .profile("ros2")
        .create(&mut out)
        .unwrap();
    let mut reader = RecordingReader::new(bytes.as_slice());
    while let Some(item) = reader.next_item() {
        if let Item::Attachment { name, data } = item.unwrap()
            && name != "setup.yaml"
        {
            let attachment = mcap::Attachment {
                log_time: 0,
                create_time: 0,
                name,
                media_type: "text/plain".to_string(),
                data: data.into(),
            };
            writer.attach(&attachment).unwrap();
        }
    }
    for message in mcap::MessageStream::new(&bytes).unwrap() {
        writer.write(&message.unwrap()).unwrap();
    }
    writer.finish().unwrap();
    drop(writer);
    (out.into_inner(), path)
}

#[test]
fn a_recording_without_a_set_up_replays_with_the_simulators_and_says_so() {
    let (bytes, path) = recording_without_setup();
    let summary = info(bytes.as_slice());
    assert_eq!((summary.setup, summary.setup_error), (None, None));
    let report = replay(bytes.as_slice(), None).unwrap();
    assert!(report.divergence.is_none(), "{:?}", report.divergence);
    assert!(report.damage.is_none(), "{:?}", report.damage);
    assert_eq!(report.setup, "the simulator's (the recording stores none)");
    let recorded = info(BufReader::new(File::open(path).unwrap()));
    assert_eq!(report.matched, recorded.channels["/engine/event"].messages);
    assert!(report.commands > 0, "{report:?}");
}

/// A file with the demo's grammar, objects and actions, `setup` as its `setup.yaml`, and one
/// message (a replay reads the set-up at the first message).
fn with_setup(setup: &[u8]) -> Vec<u8> {
    let mut out = std::io::Cursor::new(Vec::new());
    let mut writer = mcap::WriteOptions::new()
        .profile("ros2")
        .create(&mut out)
        .unwrap();
    let mut files = provenance().files;
    files.push(("setup.yaml".to_string(), String::new()));
    for (name, text) in &files {
        let data = if name == "setup.yaml" {
            setup
        } else {
            text.as_bytes()
        };
        writer
            .attach(&mcap::Attachment {
                log_time: 0,
                create_time: 0,
                name: name.clone(),
                media_type: "text/plain".to_string(),
                data: std::borrow::Cow::Borrowed(data),
            })
            .unwrap();
    }
    let channel = writer
        .add_channel(0, topics::ROBOT_STATE, "cdr", &Default::default())
        .unwrap();
    let header = mcap::records::MessageHeader {
        channel_id: channel,
        sequence: 0,
        log_time: 0,
        publish_time: 0,
    };
    writer.write_to_known_channel(&header, &[0; 8]).unwrap();
    writer.finish().unwrap();
    drop(writer);
    out.into_inner()
}

#[test]
fn a_damaged_set_up_is_a_clear_error() {
    let text = gazegrammar::sim::world::setup().to_yaml();
    for (damaged, says) in [
        (text.replace("version: 1", "version: 7"), "version 7"),
        (text.replace("fx: 645.0", "fx: -1.0"), "rig.camera"),
        (text.replace("window_px: 5", "window_px: 4"), "depth"),
        (text.replace("source: sim", "sorce: sim"), "unknown field"),
        ("{".to_string(), "setup.yaml"),
    ] {
        let e = replay(with_setup(damaged.as_bytes()).as_slice(), None).unwrap_err();
        let message = e.to_string();
        assert!(
            message.starts_with("setup.yaml: ") && message.contains(says),
            "{message}"
        );
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn a_cut_or_flipped_set_up_never_panics(
        cut in 0.0f64..1.0,
        flip in proptest::option::of((0.0f64..1.0, any::<u8>())),
    ) {
        let mut bytes = gazegrammar::sim::world::setup().to_yaml().into_bytes();
        bytes.truncate((bytes.len() as f64 * cut) as usize);
        if let Some((at, xor)) = flip && !bytes.is_empty() {
            let i = ((bytes.len() - 1) as f64 * at) as usize;
            bytes[i] ^= xor.max(1);
        }
        // A set-up that loads is used; one that does not is an error naming it.
        let text = String::from_utf8_lossy(&bytes);
        if Setup::from_yaml(&text, "setup.yaml").is_err() {
            let e = replay(with_setup(&bytes).as_slice(), None).unwrap_err();
            prop_assert!(e.to_string().starts_with("setup.yaml: "), "{}", e);
        }
    }
}
