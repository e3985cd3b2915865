//! Replay: a recording's inputs (head poses, detections, gaze samples with their depth, the
//! glove and the arm as they were read) streamed in log-time order through a new session built
//! from the recording's set-up (`setup.yaml`; the simulator's for a file without one) with the
//! recorded clock. With the recorded grammar every engine event and every arm or glove command
//! is compared with the recorded one and the first difference is a divergence; a grammar
//! reloaded during the session is reloaded at the same point. With another grammar the
//! decisions that differ are listed (what the grammar would have done instead), the arm being
//! the UR10 twin started at the recorded initial pose.

use std::collections::VecDeque;
use std::io::Read;
use std::path::Path;

use serde::Serialize;
use thiserror::Error;

use super::devices::{ArmFeed, GloveFeed, ReplayArm, ReplayGlove, ReplayedArm};
use super::reader::{Item, RecordingReader};
use super::{attachment, topics};
use crate::catalog::Catalog;
use crate::drivers::sim::{SimArm, SimArmConfig};
use crate::engine::{ArmStatus, Event, GloveStatus, InputError};
use crate::grammar::SourceFile;
use crate::machine::load::compile_source;
use crate::machine::{Acceptance, LoadError, Verified};
use crate::ros2msg::builtin_interfaces::to_nanos;
use crate::ros2msg::convert::ConvertError;
use crate::ros2msg::convert::engine::{
    action_command, arm_status, glove_status, kind_name, tool_pose,
};
use crate::ros2msg::gazegrammar_msgs as gg;
use crate::ros2msg::{CdrError, decode};
use crate::session::{NoRecorder, Session, Setup, SetupError};

/// Why a replay could not start, or (for a message that does not decode or convert, or an input
/// the engine refuses) where the file is damaged: the replay stops there and reports it.
#[derive(Debug, Error)]
pub enum ReplayError {
    /// The file has no grammar, objects or actions attachment.
    #[error("the recording has no {0} attachment")]
    Missing(&'static str),
    /// The recorded or the given grammar or catalogue does not load, or the grammar that would
    /// run fails verification.
    #[error("{0}")]
    Grammar(#[from] LoadError),
    /// The recording's set-up does not load, or the session cannot be built from it.
    #[error("setup.yaml: {0}")]
    BadSetup(#[from] SetupError),
    /// A message does not decode.
    #[error("{topic} at {time_s:.3} s: {source}")]
    Cdr {
        /// Its topic.
        topic: String,
        /// Its log time, seconds.
        time_s: f64,
        /// Why.
        source: CdrError,
    },
    /// A message decodes but does not convert.
    #[error("{topic} at {time_s:.3} s: {source}")]
    Convert {
        /// Its topic.
        topic: String,
        /// Its log time, seconds.
        time_s: f64,
        /// Why.
        source: ConvertError,
    },
    /// The engine refused an input.
    #[error("input refused at {time_s:.3} s: {source}")]
    Input {
        /// When.
        time_s: f64,
        /// Why.
        source: InputError,
    },
}

/// One engine event as compared: time, kind and what it says.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Decision {
    /// Seconds on the session clock.
    pub time_s: f64,
    /// The event's kind.
    pub kind: String,
    /// The event in words.
    pub text: String,
    /// The machine's state after it (recorded events only).
    #[serde(skip_serializing_if = "String::is_empty")]
    pub state: String,
}

impl std::fmt::Display for Decision {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "[{:8.3} s] {}: {}", self.time_s, self.kind, self.text)
    }
}

/// Where the replay and the recording part: either side may have no event there.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Difference {
    /// What the recording says.
    pub recorded: Option<Decision>,
    /// What the replay did.
    pub replayed: Option<Decision>,
}

/// What a replay found.
#[derive(Clone, Debug, Default, Serialize)]
pub struct ReplayReport {
    /// The recorded grammar's name.
    pub recorded_grammar: String,
    /// The grammar replayed (the recorded one unless another was given).
    pub grammar: String,
    /// True when another grammar was given (a what-if).
    pub what_if: bool,
    /// Messages read.
    pub messages: u64,
    /// Engine events compared and equal.
    pub matched: u64,
    /// Arm and glove commands compared and equal (with the recorded grammar).
    pub commands: u64,
    /// Which set-up the session was built from.
    pub setup: String,
    /// Which arm ran: the recorded one, or the twin for a what-if.
    pub arm: String,
    /// Grammar reloads replayed, with their times (seconds, at the message before them).
    pub reloads: Vec<f64>,
    /// With the recorded grammar: the first divergence.
    pub divergence: Option<Difference>,
    /// With another grammar: the decisions that differ (the first [`MAX_DIFFERENCES`]).
    pub differences: Vec<Difference>,
    /// With another grammar: how many decisions differ.
    pub differing: u64,
    /// The damage that ended the file early, if any (what came before was replayed).
    pub damage: Option<String>,
    /// The seconds of session replayed.
    pub duration_s: f64,
}

/// The grammar, objects, actions and set-up stored in a recording.
#[derive(Clone, Debug, Default)]
struct Sources {
    grammar: Option<SourceFile>,
    objects: Option<SourceFile>,
    actions: Vec<SourceFile>,
    setup: Option<String>,
}

impl Sources {
    /// Keeps an attachment; true when it is a grammar.
    fn add(&mut self, name: &str, data: &[u8]) -> bool {
        let text = || String::from_utf8_lossy(data).into_owned();
        let file = |path: &str| SourceFile::new(path, text());
        if let Some(path) = name.strip_prefix(attachment::GRAMMAR) {
            self.grammar = Some(file(path));
            return true;
        }
        if let Some(path) = name.strip_prefix(attachment::OBJECTS) {
            self.objects = Some(file(path));
        } else if let Some(path) = name.strip_prefix(attachment::ACTIONS) {
            self.actions.push(file(path));
        } else if name == attachment::SETUP {
            self.setup = Some(text());
        }
        false
    }

    fn catalog(&self) -> Result<Catalog, ReplayError> {
        let objects = self
            .objects
            .clone()
            .ok_or(ReplayError::Missing("objects"))?;
        Catalog::from_sources(objects, self.actions.clone()).map_err(|ds| {
            let grammar = self
                .grammar
                .as_ref()
                .map_or(Path::new(""), SourceFile::path);
            LoadError::catalog(grammar, ds).into()
        })
    }

    /// The recorded grammar.
    fn grammar(&self) -> Result<&SourceFile, ReplayError> {
        self.grammar.as_ref().ok_or(ReplayError::Missing("grammar"))
    }

    /// The set-up given, else the recorded one, else the simulator's; with where it came from.
    fn setup(&self, given: Option<&Setup>) -> Result<(Setup, String), ReplayError> {
        Ok(match (given, &self.setup) {
            (Some(s), _) => (s.clone(), format!("given ({})", s.source)),
            (None, Some(text)) => {
                let s = Setup::from_yaml(text)?;
                let from = format!("recorded ({})", s.source);
                (s, from)
            }
            (None, None) => (
                crate::sim::world::setup(),
                "the simulator's (the recording stores none)".to_string(),
            ),
        })
    }
}

/// `grammar` compiled against `catalog` and verified, as everything that runs a machine is.
fn verified(grammar: &SourceFile, catalog: &Catalog) -> Result<Verified, ReplayError> {
    Ok(compile_source(grammar, catalog.clone())?.certify(&Acceptance::default())?)
}

/// A what-if keeps this many differences (memory stays bounded; `differing` counts them all).
pub const MAX_DIFFERENCES: usize = 1000;

/// Two event times are the same within this, nanoseconds (the recording keeps nanoseconds).
const SAME_TIME_NS: i64 = 2;

/// The kind of a compared arm or glove command.
const COMMAND: &str = "ActionCommand";

/// What a replay is asked to do besides reading the file.
#[derive(Clone, Copy, Debug, Default)]
pub struct ReplayOptions<'a> {
    /// Replaces the recorded grammar (a what-if).
    pub grammar: Option<&'a SourceFile>,
    /// Replaces the recorded set-up (to see what another set-up would have done).
    pub setup: Option<&'a Setup>,
}

/// The commands recorded since the last `/robot/state`, that is in the current tick: the
/// engine issues plan steps only in a tick, after polling the devices, so the poll saw them
/// before these commands.
#[derive(Clone, Copy, Debug, Default)]
struct TickCommands {
    arm: bool,
    glove: bool,
}

struct Running {
    session: Session<ReplayedArm, ReplayGlove, NoRecorder>,
    setup: Setup,
    catalog: Catalog,
    glove: GloveFeed,
    arm: ArmFeed,
    /// For a what-if, its grammar: it runs again after a recorded reload.
    what_if: Option<Verified>,
    recorded: VecDeque<(i64, Decision)>,
    replayed: VecDeque<(i64, Decision)>,
    events: Vec<Event>,
    pending_gaze: Option<crate::perception::eyetracker::GazeSample>,
    tick: TickCommands,
}

/// The decisions a what-if compares (the rest follows from them).
fn is_decision(kind: &str) -> bool {
    matches!(
        kind,
        "TransitionChosen" | "IntentIgnored" | "Recovery" | "Fault" | "StateReconciled"
    )
}

/// Replays the recording read from `source`; `grammar` replaces the recorded grammar.
pub fn replay<R: Read>(
    source: R,
    grammar: Option<&SourceFile>,
) -> Result<ReplayReport, ReplayError> {
    replay_with(
        source,
        ReplayOptions {
            grammar,
            setup: None,
        },
    )
}

/// Replays the recording read from `source` as `options` say.
pub fn replay_with<R: Read>(
    source: R,
    options: ReplayOptions<'_>,
) -> Result<ReplayReport, ReplayError> {
    let mut reader = RecordingReader::new(source).only(&[
        topics::HEAD_POSE_RAW,
        topics::DETECTIONS_RAW,
        topics::GAZE,
        topics::DEPTH,
        topics::OPERATOR_INPUT,
        topics::EVENT,
        topics::ACTION_COMMAND,
        topics::ROBOT_STATE,
    ]);
    let mut sources = Sources::default();
    let mut report = ReplayReport::default();
    let mut running: Option<Running> = None;
    while let Some(item) = reader.next_item() {
        let item = match item {
            Ok(item) => item,
            Err(e) => {
                report.damage = Some(e.to_string());
                break;
            }
        };
        let (channel, log_time_ns, data) = match item {
            Item::Attachment { name, data } => {
                let grammar = sources.add(&name, &data);
                if let (true, Some(run)) = (grammar, running.take()) {
                    report.reloads.push(report.duration_s);
                    running = Some(run.reload(&sources)?);
                }
                continue;
            }
            Item::Metadata { .. } | Item::Channel(_) => continue,
            Item::Message {
                channel,
                log_time_ns,
                data,
            } => (channel, log_time_ns, data),
        };
        report.messages += 1;
        let run = match running {
            Some(ref mut r) => r,
            None => running.insert(Running::start(&sources, options, &mut report)?),
        };
        let time_s = log_time_ns as f64 * 1e-9;
        report.duration_s = report.duration_s.max(time_s);
        match run.feed(&channel.topic, time_s, data, &mut report) {
            Ok(Some(divergence)) => {
                report.divergence = Some(divergence);
                // The rest is not replayed, but it is read: damage after the divergence is
                // still damage.
                report.damage = rest_damage(&mut reader);
                return Ok(report);
            }
            Ok(None) => {}
            Err(e) => {
                report.damage = Some(e.to_string());
                break;
            }
        }
    }
    if report.damage.is_none()
        && let Some(run) = running.as_mut()
        && let Some(d) = run.compare(i64::MAX, &mut report)
    {
        report.divergence = Some(d);
    }
    Ok(report)
}

/// Reads the rest of the file; the damage found there, if any.
fn rest_damage<R: Read>(reader: &mut RecordingReader<R>) -> Option<String> {
    while let Some(item) = reader.next_item() {
        if let Err(e) = item {
            return Some(e.to_string());
        }
    }
    None
}

/// A command as compared: the primitive, its target and limits, exactly (`f64`'s `Display`
/// writes the shortest text that reads back to the same number).
fn command_text(m: &gg::ActionCommand) -> String {
    let (p, q) = (m.target.position, m.target.orientation);
    let target = format!(
        "to [{}, {}, {}] q [{}, {}, {}, {}], speed {}, acceleration {}",
        p.x, p.y, p.z, q.x, q.y, q.z, q.w, m.speed, m.acceleration
    );
    let what = match m.primitive {
        gg::ActionCommand::PRIMITIVE_MOVE_LINEAR => format!("move_linear {target}"),
        gg::ActionCommand::PRIMITIVE_ROTATE_TOOL => format!("rotate_tool {target}"),
        gg::ActionCommand::PRIMITIVE_GLOVE_CLOSE => format!("glove_close force {}", m.force),
        gg::ActionCommand::PRIMITIVE_GLOVE_OPEN => "glove_open".to_string(),
        gg::ActionCommand::PRIMITIVE_WAIT => format!("wait {} s", m.duration_s),
        other => format!("primitive {other}"),
    };
    format!("step {} of {}: {what}", m.step_index, m.action)
}

fn command_decision(m: &gg::ActionCommand) -> (i64, Decision) {
    (
        m.header.stamp.nanos(),
        Decision {
            time_s: m.header.stamp.seconds(),
            kind: COMMAND.to_string(),
            text: command_text(m),
            state: String::new(),
        },
    )
}

impl Running {
    /// The session of the set-up on the recorded devices (the twin for a what-if).
    fn start(
        sources: &Sources,
        options: ReplayOptions<'_>,
        report: &mut ReplayReport,
    ) -> Result<Running, ReplayError> {
        let catalog = sources.catalog()?;
        let recorded = sources.grammar()?;
        let other = options.grammar.filter(|g| g.text() != recorded.text());
        // Only the grammar that runs must verify: a what-if may replace a refused one.
        let replayed = verified(other.unwrap_or(recorded), &catalog)?;
        report.recorded_grammar = match other {
            Some(_) => compile_source(recorded, catalog.clone())?.machine.name,
            None => replayed.machine().name.clone(),
        };
        report.grammar = replayed.machine().name.clone();
        let (setup, from) = sources.setup(options.setup)?;
        report.what_if = other.is_some();
        report.setup = from;
        let (glove, arm) = (GloveFeed::default(), ArmFeed::default());
        let start = setup.arm.initial_tool()?;
        let default = SimArmConfig::default();
        let mut twin = SimArm::new(SimArmConfig {
            initial_joints: setup.arm.initial_joints.unwrap_or(default.initial_joints),
            ..default
        });
        if setup.arm.initial_joints.is_none() {
            twin.park(&start).map_err(|e| SetupError::Invalid {
                field: "arm.initial_tool",
                reason: format!("the UR10 twin cannot start there: {e}"),
            })?;
        }
        let devices = if report.what_if {
            report.arm = "the UR10 twin from the recorded initial pose (a what-if)".to_string();
            ReplayedArm::Twin(twin)
        } else {
            report.arm = format!("as recorded ({})", setup.arm.kind.name());
            ReplayedArm::Recorded(ReplayArm::new(arm.clone(), twin, start))
        };
        let what_if = report.what_if.then(|| replayed.clone());
        let session = setup.session(
            replayed,
            devices,
            ReplayGlove::new(glove.clone()),
            NoRecorder,
        )?;
        Ok(Running {
            session,
            setup,
            catalog,
            glove,
            arm,
            what_if,
            recorded: VecDeque::new(),
            replayed: VecDeque::new(),
            events: Vec::new(),
            pending_gaze: None,
            tick: TickCommands::default(),
        })
    }

    /// A new session on the same devices, as the node builds one when its grammar is reloaded:
    /// the reloaded grammar, or for a what-if the given one again.
    fn reload(self, sources: &Sources) -> Result<Running, ReplayError> {
        let grammar = match &self.what_if {
            Some(what_if) => what_if.clone(),
            None => verified(sources.grammar()?, &self.catalog)?,
        };
        let (engine, _) = self.session.into_parts();
        let (arm, glove) = engine.into_devices();
        let session = self.setup.session(grammar, arm, glove, NoRecorder)?;
        Ok(Running { session, ..self })
    }

    /// Feeds one message; a divergence ends the replay, an error is damage.
    fn feed(
        &mut self,
        topic: &str,
        time_s: f64,
        data: &[u8],
        report: &mut ReplayReport,
    ) -> Result<Option<Difference>, ReplayError> {
        let cdr = |source| ReplayError::Cdr {
            topic: topic.to_string(),
            time_s,
            source,
        };
        let convert = |source| ReplayError::Convert {
            topic: topic.to_string(),
            time_s,
            source,
        };
        let input = |source| ReplayError::Input { time_s, source };
        match topic {
            topics::HEAD_POSE_RAW => {
                let m: gg::HeadPose = decode(data).map_err(cdr)?;
                // A refused pose is not used, as in the recorded session.
                let _ = self.session.on_head_pose((&m).into());
            }
            topics::DETECTIONS_RAW => {
                let m: gg::Detections = decode(data).map_err(cdr)?;
                let frame = (&m).try_into().map_err(convert)?;
                // A refused frame, or a label no class declares, is not used, as in the
                // recorded session (the session counts them).
                let _ = self.session.on_detections(&frame);
            }
            topics::GAZE => {
                let m: gg::GazeSample = decode(data).map_err(cdr)?;
                self.pending_gaze = Some((&m).into());
            }
            topics::DEPTH => {
                let m: gg::DepthRoi = decode(data).map_err(cdr)?;
                let roi = (&m).try_into().map_err(convert)?;
                if let Some(sample) = self.pending_gaze.take() {
                    self.session
                        .on_gaze(&sample, &roi, &mut self.events)
                        .map_err(input)?;
                }
            }
            topics::OPERATOR_INPUT => {
                let m: gg::OperatorInput = decode(data).map_err(cdr)?;
                let given = (&m).try_into().map_err(convert)?;
                self.session
                    .handle(&given, &mut self.events)
                    .map_err(input)?;
            }
            topics::EVENT => {
                let m: gg::EngineEvent = decode(data).map_err(cdr)?;
                self.recorded.push_back((
                    m.header.stamp.nanos(),
                    Decision {
                        time_s: m.header.stamp.seconds(),
                        kind: m.kind,
                        text: m.text,
                        state: m.state,
                    },
                ));
            }
            topics::ACTION_COMMAND => {
                let m: gg::ActionCommand = decode(data).map_err(cdr)?;
                match m.primitive {
                    gg::ActionCommand::PRIMITIVE_GLOVE_CLOSE
                    | gg::ActionCommand::PRIMITIVE_GLOVE_OPEN => self.tick.glove = true,
                    gg::ActionCommand::PRIMITIVE_MOVE_LINEAR
                    | gg::ActionCommand::PRIMITIVE_ROTATE_TOOL => self.tick.arm = true,
                    _ => {}
                }
                if self.what_if.is_none() {
                    self.recorded.push_back(command_decision(&m));
                }
            }
            topics::ROBOT_STATE => {
                let m: gg::RobotState = decode(data).map_err(cdr)?;
                let t = m.header.stamp.nanos();
                // The state is read after the tick; a command issued in the tick started after
                // the poll, which saw the device at rest.
                let tick = std::mem::take(&mut self.tick);
                let mut glove = glove_status(&m).map_err(convert)?;
                if glove == GloveStatus::Moving && tick.glove {
                    glove = GloveStatus::Still;
                }
                let mut arm = arm_status(&m).map_err(convert)?;
                if arm == ArmStatus::Moving && tick.arm {
                    arm = ArmStatus::Steady;
                }
                self.glove.set((glove, (&m.glove).into()));
                self.arm
                    .set((arm, tool_pose(&m.tool, "RobotState.tool").map_err(convert)?));
                self.session
                    .tick(m.time_s, &mut self.events)
                    .map_err(input)?;
                let divergence = self.compare(t, report);
                self.take_events();
                return Ok(divergence);
            }
            _ => {}
        }
        self.take_events();
        Ok(None)
    }

    /// Moves the session's new events (and the commands they issue) into the replayed queue.
    fn take_events(&mut self) {
        let machine = self.session.engine().machine();
        for e in self.events.drain(..) {
            if self.what_if.is_none()
                && let Some(c) = action_command(&e)
            {
                self.replayed.push_back(command_decision(&c));
            }
            self.replayed.push_back((
                to_nanos(e.time_s),
                Decision {
                    time_s: e.time_s,
                    kind: kind_name(&e.kind).to_string(),
                    text: e.display(machine).to_string(),
                    state: String::new(),
                },
            ));
        }
    }

    /// Compares the events up to `until_ns`; with the recorded grammar returns the first
    /// divergence, with another collects the differing decisions.
    fn compare(&mut self, until_ns: i64, report: &mut ReplayReport) -> Option<Difference> {
        self.take_events();
        let due = |q: &VecDeque<(i64, Decision)>| {
            q.front()
                .is_some_and(|(t, _)| *t <= until_ns + SAME_TIME_NS)
        };
        if report.what_if {
            self.recorded.retain(|(_, d)| is_decision(&d.kind));
            self.replayed.retain(|(_, d)| is_decision(&d.kind));
        }
        while due(&self.recorded) || due(&self.replayed) {
            let recorded = due(&self.recorded)
                .then(|| self.recorded.front().cloned())
                .flatten();
            let replayed = due(&self.replayed)
                .then(|| self.replayed.front().cloned())
                .flatten();
            let same = match (&recorded, &replayed) {
                (Some((tr, r)), Some((tp, p))) => {
                    (tr - tp).abs() <= SAME_TIME_NS && r.kind == p.kind && r.text == p.text
                }
                _ => false,
            };
            if same {
                self.recorded.pop_front();
                if let Some((_, d)) = self.replayed.pop_front() {
                    if d.kind == COMMAND {
                        report.commands += 1;
                    } else {
                        report.matched += 1;
                    }
                }
                continue;
            }
            // Take the earlier side alone when their times differ, both when they agree.
            let (take_recorded, take_replayed) = match (&recorded, &replayed) {
                (Some((tr, _)), Some((tp, _))) if (tr - tp).abs() > SAME_TIME_NS => {
                    (tr < tp, tp < tr)
                }
                (r, p) => (r.is_some(), p.is_some()),
            };
            let difference = Difference {
                recorded: take_recorded
                    .then(|| self.recorded.pop_front().map(|x| x.1))
                    .flatten(),
                replayed: take_replayed
                    .then(|| self.replayed.pop_front().map(|x| x.1))
                    .flatten(),
            };
            if !report.what_if {
                return Some(difference);
            }
            report.differing += 1;
            if report.differences.len() < MAX_DIFFERENCES {
                report.differences.push(difference);
            }
        }
        None
    }
}
