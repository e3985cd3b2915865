//! A small simulated scene for the engine tests: the paper's grammar and catalogue, the
//! simulated UR10 and glove behind the engine, objects on a table that the hand picks up when
//! the glove closes around them, and a clock that ticks the engine at 100 Hz.
#![allow(dead_code)]

use std::path::Path;

use gazegrammar::catalog::{Catalog, ClassId};
use gazegrammar::drivers::sim::{
    ArmCommand, FaultLine, HandContents, SimArm, SimArmConfig, SimGlove, SimGloveConfig,
};
use gazegrammar::engine::{
    Aabb, Arm, ArmFault, Engine, EngineConfig, Event, EventKind, Glove, GloveCommand, GloveFault,
    HeadPose, Input, KeepOut, Margins, PlaneRestricts, SafetyLimits, SafetyPlane,
};
use gazegrammar::grammar::SourceFile;
use gazegrammar::machine::load::compile_source;
use gazegrammar::machine::verify::rotation::RotationLimits;
use gazegrammar::machine::{Acceptance, LoadError, StateId, Verified};
use gazegrammar::perception::frames::{Base, Point3};
use gazegrammar::perception::frames::{Head, Isometry};
use gazegrammar::perception::grasp::GraspState;
use gazegrammar::perception::grasp_classifier::{GraspCalibration, GraspClassifier};
use gazegrammar::perception::{GazedObject, Observation, Region};
use gazegrammar::sim::rig;
use nalgebra::Vector3;

/// The control loop's period, seconds.
pub const TICK_S: f64 = 0.01;

/// Where the user's palm is relative to the TCP (base frame): 12 cm below it.
pub fn grasp_offset() -> Vector3<f64> {
    Vector3::new(0.0, 0.0, -0.12)
}

pub fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// The simulated glove's grasp-state calibration.
pub fn calibration() -> GraspCalibration {
    let path = root().join("tests/glove_data/grasp-calibration.yaml");
    let text = std::fs::read_to_string(&path).unwrap();
    GraspCalibration::from_yaml(&path.display().to_string(), &text).unwrap()
}

pub fn catalog() -> Catalog {
    Catalog::load(&root().join("objects.yaml"), &root().join("actions"))
        .unwrap_or_else(|d| panic!("catalogue: {d:?}"))
}

/// `text` compiled against `catalog` and verified.
pub fn verified_from(text: &str, catalog: &Catalog) -> Result<Verified, LoadError> {
    let file = SourceFile::new("test.grammar", text);
    compile_source(&file, catalog.clone())?.certify(&Acceptance::default())
}

/// The paper's grammar, verified against `catalog`.
pub fn assist(catalog: &Catalog) -> Verified {
    let text = std::fs::read_to_string(root().join("grammars/assist.grammar")).unwrap();
    verified_from(&text, catalog).unwrap_or_else(|e| panic!("{e}"))
}

/// The workspace: a box over the table in front of the robot.
pub fn workspace() -> Aabb {
    Aabb::new(Point3::new(0.2, -0.6, 0.05), Point3::new(1.0, 0.6, 0.8))
}

pub fn config() -> EngineConfig {
    EngineConfig {
        safety: SafetyLimits {
            workspace: workspace(),
            keep_outs: vec![
                KeepOut {
                    name: "user's body".to_string(),
                    zone: Aabb::new(Point3::new(0.2, 0.45, -0.5), Point3::new(0.6, 1.0, 1.5)),
                },
                KeepOut {
                    name: "table edge".to_string(),
                    zone: Aabb::new(Point3::new(0.9, -1.0, -0.5), Point3::new(1.3, 1.0, 0.12)),
                },
            ],
            planes: vec![SafetyPlane {
                name: "table".to_string(),
                point: Point3::new(0.0, 0.0, -0.05),
                normal: Vector3::z_axis(),
                restricts: PlaneRestricts::ToolAndElbow,
            }],
            max_speed_m_s: 0.5,
            max_acceleration_m_s2: 2.0,
            max_angular_speed_rad_s: 1.5,
            max_angular_acceleration_rad_s2: 4.0,
            margins: Margins::DEFAULT,
            rotation: RotationLimits::DEFAULT,
            holding: None,
            body: EngineConfig::default().safety.body,
        },
        grasp_offset_m: grasp_offset(),
        linear_acceleration_m_s2: 1.0,
        angular_acceleration_rad_s2: 2.0,
        step_timeout_margin_s: 2.0,
        position_tolerance_m: 1e-3,
        angle_tolerance_rad: 1e-3,
        glove_on_stop: Default::default(),
    }
}

/// The seated user's head at rest (the simulated user's, looking at the grid), base frame.
pub fn head_pose() -> Isometry<Head, Base> {
    rig::head_at_rest()
}

/// An object on the table.
#[derive(Clone, Debug)]
pub struct Thing {
    pub class: ClassId,
    pub track_id: u64,
    /// Where the user looks at it (its centre), base frame.
    pub at: Point3<Base>,
    /// In the hand.
    pub held: bool,
}

pub type SimEngine = Engine<SimArm, SimGlove>;

/// The engine on the simulated devices, with a scene.
pub struct World {
    pub engine: SimEngine,
    pub catalog: Catalog,
    pub things: Vec<Thing>,
    pub events: Vec<Event>,
    pub now: f64,
    pub hand: HandContents,
    pub arm_faults: FaultLine<ArmFault>,
    pub glove_faults: FaultLine<GloveFault>,
    /// Classify the glove's reading and feed the grasp state to the engine on every tick.
    pub feed_grasp: bool,
    /// The head pose fed to the engine at every tick and intent (`None`: the head is not
    /// tracked).
    pub head: Option<Isometry<Head, Base>>,
    /// The grasp-state classifier over the simulated glove's sensor readings.
    pub classifier: GraspClassifier,
    /// The last grasp state fed.
    pub fed: Option<GraspState>,
    glove_commands_seen: usize,
}

impl World {
    pub fn new(verified: Verified) -> World {
        World::with_devices(verified, SimArmConfig::default(), SimGloveConfig::default())
    }

    pub fn with_devices(verified: Verified, arm: SimArmConfig, glove: SimGloveConfig) -> World {
        World::with_config(verified, config(), arm, glove)
    }

    /// The paper's grammar and catalogue on an engine that runs with `config`.
    pub fn assist_with(config: EngineConfig) -> World {
        World::with_config(
            assist(&catalog()),
            config,
            SimArmConfig::default(),
            SimGloveConfig::default(),
        )
    }

    /// A world whose engine runs with `config`.
    pub fn with_config(
        verified: Verified,
        config: EngineConfig,
        arm: SimArmConfig,
        glove: SimGloveConfig,
    ) -> World {
        let arm = SimArm::new(arm);
        let glove = SimGlove::new(glove);
        let hand = glove.contents();
        let arm_faults = arm.fault_line();
        let glove_faults = glove.fault_line();
        let catalog = verified.catalog().clone();
        let engine = Engine::new(verified, config, arm, glove).unwrap();
        World {
            engine,
            catalog,
            things: Vec::new(),
            events: Vec::new(),
            now: 0.0,
            hand,
            arm_faults,
            glove_faults,
            feed_grasp: true,
            head: Some(head_pose()),
            classifier: GraspClassifier::new(calibration()),
            fed: None,
            glove_commands_seen: 0,
        }
    }

    /// The paper's grammar with a cup, a bowl and the table.
    pub fn paper() -> World {
        World::paper_with(SimGloveConfig::default())
    }

    /// The paper's scene with a glove built from `glove`.
    pub fn paper_with(glove: SimGloveConfig) -> World {
        World::paper_scene(glove, config())
    }

    /// The paper's scene with the engine's configuration changed by `change`.
    pub fn paper_configured(change: impl FnOnce(&mut EngineConfig)) -> World {
        let mut config = config();
        change(&mut config);
        World::paper_scene(SimGloveConfig::default(), config)
    }

    fn paper_scene(glove: SimGloveConfig, config: EngineConfig) -> World {
        let mut world =
            World::with_config(assist(&catalog()), config, SimArmConfig::default(), glove);
        world.place("cup", 1, Point3::new(0.7, 0.2, 0.05));
        world.place("bowl", 2, Point3::new(0.7, -0.2, 0.035));
        world.place("table", 3, Point3::new(0.5, 0.3, 0.0));
        world
    }

    pub fn class(&self, name: &str) -> ClassId {
        self.catalog.objects.class_by_name(name).unwrap()
    }

    pub fn state(&self, name: &str) -> StateId {
        self.engine.machine().state_by_name(name).unwrap()
    }

    pub fn place(&mut self, class: &str, track_id: u64, at: Point3<Base>) {
        let class = self.class(class);
        self.things.push(Thing {
            class,
            track_id,
            at,
            held: false,
        });
    }

    pub fn thing(&self, track_id: u64) -> &Thing {
        self.things.iter().find(|t| t.track_id == track_id).unwrap()
    }

    /// Where the user's palm is.
    pub fn palm(&self) -> Point3<Base> {
        Point3::from_vector(self.engine.arm().pose().position.coords + grasp_offset())
    }

    /// Feeds a grasp-state reading.
    pub fn feed(&mut self, state: GraspState) {
        self.fed = Some(state);
        self.handle(Input::Grasp {
            time_s: self.now,
            state,
        });
    }

    pub fn handle(&mut self, input: Input) {
        self.engine.handle(&input, &mut self.events).unwrap();
    }

    /// An intent observation at the thing with `track_id`, at its centre.
    pub fn intent_at(&mut self, track_id: u64) {
        let target = self.thing(track_id).at;
        self.intent_at_point(track_id, Some(target));
    }

    pub fn intent_at_point(&mut self, track_id: u64, target: Option<Point3<Base>>) {
        self.feed_head();
        let thing = self.thing(track_id).clone();
        let affordances = self.catalog.objects.class(thing.class).unwrap().affordances;
        let observation = Observation {
            time_s: self.now,
            gazed: Some(GazedObject {
                track_id,
                class: thing.class,
                affordances,
                region: Region::Right,
                target,
            }),
            intent: true,
            dwell: 1.0,
        };
        self.handle(Input::Observation(observation));
    }

    /// One control-loop tick: the world reacts to the glove, the engine polls the devices,
    /// the glove's grasp state is fed back.
    /// Feeds the head pose (if the head is tracked) at the current time.
    pub fn feed_head(&mut self) {
        if let Some(pose) = self.head {
            self.engine.head_pose(HeadPose {
                time_s: self.now,
                pose,
            });
        }
    }

    pub fn tick(&mut self) {
        self.now += TICK_S;
        self.feed_head();
        self.update_hand();
        self.handle(Input::Tick { time_s: self.now });
        if self.feed_grasp {
            let observed = self.classifier.update(&self.engine.glove().reading());
            self.feed(observed);
        }
    }

    /// Graspable things within 3 cm of the palm go into a closing hand; an opening hand puts
    /// what it holds down where the palm is.
    fn update_hand(&mut self) {
        let commands = self.engine.glove().commands();
        let new = &commands[self.glove_commands_seen..];
        let last = new.last().copied();
        self.glove_commands_seen = commands.len();
        let palm = self.palm();
        match last {
            Some(GloveCommand::Close { .. }) => {
                let graspable = self.catalog.objects.bit_index("G").unwrap();
                let catalog = &self.catalog;
                if let Some(thing) = self.things.iter_mut().find(|t| {
                    let bits = catalog.objects.class(t.class).unwrap().affordances.0;
                    bits & (1 << graspable) != 0 && t.at.distance(&palm) < 0.03
                }) {
                    thing.held = true;
                    self.hand.set(Some(0.5));
                }
            }
            Some(GloveCommand::Open { .. }) => {
                for thing in self.things.iter_mut().filter(|t| t.held) {
                    thing.held = false;
                    thing.at = palm;
                }
                self.hand.set(None);
            }
            Some(GloveCommand::Hold { .. }) | None => {}
        }
        for thing in self.things.iter_mut().filter(|t| t.held) {
            thing.at = palm;
        }
    }

    /// The held object slips out of the hand.
    pub fn slip(&mut self) {
        for thing in self.things.iter_mut().filter(|t| t.held) {
            thing.held = false;
        }
        self.hand.set(None);
    }

    /// Ticks for `seconds`.
    pub fn run_for(&mut self, seconds: f64) {
        let end = self.now + seconds;
        while self.now < end - 1e-9 {
            self.tick();
        }
    }

    /// Ticks until no plan runs (at most `limit_s`), then 0.2 s more for the glove to settle.
    pub fn settle(&mut self, limit_s: f64) {
        let end = self.now + limit_s;
        self.tick();
        while self.engine.is_busy() && self.now < end {
            self.tick();
        }
        assert!(!self.engine.is_busy(), "still busy at {}", self.now);
        self.run_for(0.2);
        assert!(!self.engine.is_busy(), "busy again at {}", self.now);
    }

    pub fn arm_commands(&self) -> &[ArmCommand] {
        self.engine.arm().inner().commands()
    }

    /// How many arm motions (linear moves and tool rotations) were commanded.
    pub fn motions(&self) -> usize {
        self.arm_commands()
            .iter()
            .filter(|c| {
                matches!(
                    c,
                    ArmCommand::MoveLinear { .. } | ArmCommand::RotateTool { .. }
                )
            })
            .count()
    }

    /// Ticks until the plan's step `index` has started.
    pub fn tick_until_step(&mut self, index: usize) {
        while !self
            .kinds()
            .iter()
            .any(|k| matches!(k, EventKind::StepStarted { index: i, .. } if *i == index))
        {
            self.tick();
        }
    }

    pub fn glove_commands(&self) -> &[GloveCommand] {
        self.engine.glove().commands()
    }

    pub fn kinds(&self) -> Vec<&EventKind> {
        self.events.iter().map(|e| &e.kind).collect()
    }

    /// The arm is at rest.
    pub fn arm_steady(&self) -> bool {
        self.engine.arm().status() == gazegrammar::engine::ArmStatus::Steady
    }
}
