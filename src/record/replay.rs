//! Replay: a recording's inputs (head poses, detections, gaze samples with their depth, and
//! the glove as it was read) streamed in log-time order through a new session of the same
//! set-up — perception, the engine, the simulated arm — with the recorded clock. With the
//! recorded grammar every engine event is compared with the recorded one and the first
//! difference is a divergence; with another grammar the decisions that differ are listed
//! (what the grammar would have done instead).

use std::cell::RefCell;
use std::collections::VecDeque;
use std::io::Read;
use std::rc::Rc;

use serde::Serialize;
use thiserror::Error;

use super::reader::{Item, RecordingReader};
use super::{attachment, topics};
use crate::catalog::Catalog;
use crate::engine::{Event, Glove, GloveError, GloveStatus, InputError};
use crate::grammar::{SourceFile, parse, render};
use crate::machine::{Machine, compile};
use crate::perception::grasp::GloveReading;
use crate::ros2msg::builtin_interfaces::to_nanos;
use crate::ros2msg::convert::ConvertError;
use crate::ros2msg::convert::engine::{describe, glove_status, kind_name};
use crate::ros2msg::gazegrammar_msgs as gg;
use crate::ros2msg::{CdrError, decode};
use crate::session::{NoRecorder, Session};
use crate::sim::world::{WorldError, session};

/// Why a replay could not start, or (for a message that does not decode or convert, or an input
/// the engine refuses) where the file is damaged: the replay stops there and reports it.
#[derive(Debug, Error)]
pub enum ReplayError {
    /// The file has no grammar, objects or actions attachment.
    #[error("the recording has no {0} attachment")]
    Missing(&'static str),
    /// The recorded or the given grammar/catalogue does not load.
    #[error("{0}")]
    Setup(String),
    /// The session could not be built.
    #[error(transparent)]
    World(#[from] WorldError),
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

/// What the glove of a replay reads: the recorded readings and statuses, set before each tick.
#[derive(Clone, Debug, Default)]
pub struct GloveFeed(Rc<RefCell<Option<(GloveStatus, GloveReading)>>>);

impl GloveFeed {
    /// The status and reading of the next poll.
    pub fn set(&self, status: GloveStatus, reading: GloveReading) {
        *self.0.borrow_mut() = Some((status, reading));
    }
}

/// The glove of a replay: it accepts commands and reports what the recorded glove reported.
#[derive(Clone, Debug)]
pub struct ReplayGlove {
    feed: GloveFeed,
    status: GloveStatus,
    reading: GloveReading,
}

impl ReplayGlove {
    /// An open glove reading nothing, fed by `feed`.
    pub fn new(feed: GloveFeed) -> Self {
        ReplayGlove {
            feed,
            status: GloveStatus::Still,
            reading: GloveReading {
                time_s: 0.0,
                tendon_tension: 0.0,
                motor_voltage: 0.0,
                fingertip_force: [0.0; 3],
            },
        }
    }

    fn command(&mut self) -> Result<(), GloveError> {
        if let GloveStatus::Fault(f) = self.status {
            return Err(GloveError::Faulted(f));
        }
        self.status = GloveStatus::Moving;
        Ok(())
    }
}

impl Glove for ReplayGlove {
    fn close(&mut self, _now_s: f64, force: f64) -> Result<(), GloveError> {
        if !(0.0..=1.0).contains(&force) {
            return Err(GloveError::InvalidForce(force));
        }
        self.command()
    }

    fn open(&mut self, _now_s: f64) -> Result<(), GloveError> {
        self.command()
    }

    fn poll(&mut self, _now_s: f64) -> Result<GloveStatus, GloveError> {
        if let Some((status, reading)) = self.feed.0.borrow_mut().take() {
            self.status = status;
            self.reading = reading;
        }
        Ok(self.status)
    }

    fn reading(&self) -> GloveReading {
        self.reading
    }

    fn status(&self) -> GloveStatus {
        self.status
    }
}

/// The grammar, objects and actions stored in a recording.
#[derive(Clone, Debug, Default)]
struct Sources {
    grammar: Option<SourceFile>,
    objects: Option<SourceFile>,
    actions: Vec<SourceFile>,
}

impl Sources {
    fn add(&mut self, name: &str, data: &[u8]) {
        let file = |path: &str| SourceFile::new(path, String::from_utf8_lossy(data).into_owned());
        if let Some(path) = name.strip_prefix(attachment::GRAMMAR) {
            self.grammar = Some(file(path));
        } else if let Some(path) = name.strip_prefix(attachment::OBJECTS) {
            self.objects = Some(file(path));
        } else if let Some(path) = name.strip_prefix(attachment::ACTIONS) {
            self.actions.push(file(path));
        }
    }

    fn load(
        &self,
        grammar: Option<&SourceFile>,
    ) -> Result<(Machine, Machine, Catalog), ReplayError> {
        let objects = self
            .objects
            .clone()
            .ok_or(ReplayError::Missing("objects"))?;
        let recorded = self
            .grammar
            .as_ref()
            .ok_or(ReplayError::Missing("grammar"))?;
        let catalog = Catalog::from_sources(objects, self.actions.clone())
            .map_err(|ds| ReplayError::Setup(ds.iter().map(render::human).collect()))?;
        let machine = |file: &SourceFile| {
            let ast = parse(file).map_err(|d| ReplayError::Setup(render::human(&d)))?;
            compile(&ast, &catalog)
                .map_err(|ds| ReplayError::Setup(ds.iter().map(render::human).collect()))
        };
        let recorded_machine = machine(recorded)?;
        let replayed = match grammar {
            Some(g) => machine(g)?,
            None => recorded_machine.clone(),
        };
        Ok((recorded_machine, replayed, catalog))
    }
}

/// A what-if keeps this many differences (memory stays bounded; `differing` counts them all).
pub const MAX_DIFFERENCES: usize = 1000;

/// Two event times are the same within this, nanoseconds (the recording keeps nanoseconds).
const SAME_TIME_NS: i64 = 2;

struct Running {
    session: Session<crate::drivers::sim::SimArm, ReplayGlove, NoRecorder>,
    feed: GloveFeed,
    recorded: VecDeque<(i64, Decision)>,
    replayed: VecDeque<(i64, Decision)>,
    events: Vec<Event>,
    pending_gaze: Option<crate::perception::eyetracker::GazeSample>,
    glove_command_ns: Option<i64>,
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
                sources.add(&name, &data);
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
        let run = match running.as_mut() {
            Some(r) => r,
            None => {
                let (recorded, replayed, catalog) = sources.load(grammar)?;
                report.recorded_grammar = recorded.name.clone();
                report.grammar = replayed.name.clone();
                report.what_if = grammar.is_some_and(|g| {
                    sources
                        .grammar
                        .as_ref()
                        .is_none_or(|r| r.text() != g.text())
                });
                let feed = GloveFeed::default();
                let session = session(
                    replayed,
                    &catalog,
                    ReplayGlove::new(feed.clone()),
                    NoRecorder,
                )?;
                running.insert(Running {
                    session,
                    feed,
                    recorded: VecDeque::new(),
                    replayed: VecDeque::new(),
                    events: Vec::new(),
                    pending_gaze: None,
                    glove_command_ns: None,
                })
            }
        };
        let time_s = log_time_ns as f64 * 1e-9;
        report.duration_s = report.duration_s.max(time_s);
        match run.feed(&channel.topic, time_s, data, &mut report) {
            Ok(Some(divergence)) => {
                report.divergence = Some(divergence);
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

impl Running {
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
                if matches!(
                    m.primitive,
                    gg::ActionCommand::PRIMITIVE_GLOVE_CLOSE
                        | gg::ActionCommand::PRIMITIVE_GLOVE_OPEN
                ) {
                    self.glove_command_ns = Some(m.header.stamp.nanos());
                }
            }
            topics::ROBOT_STATE => {
                let m: gg::RobotState = decode(data).map_err(cdr)?;
                let t = m.header.stamp.nanos();
                let mut status = glove_status(&m).map_err(convert)?;
                // The status is read after the tick; a glove command issued in the tick
                // started after the poll, which saw the fingers still.
                if status == GloveStatus::Moving && self.glove_command_ns == Some(t) {
                    status = GloveStatus::Still;
                }
                self.feed.set(status, (&m.glove).into());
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

    /// Moves the session's new events into the replayed queue.
    fn take_events(&mut self) {
        let machine = self.session.engine().machine();
        for e in self.events.drain(..) {
            self.replayed.push_back((
                to_nanos(e.time_s),
                Decision {
                    time_s: e.time_s,
                    kind: kind_name(&e.kind).to_string(),
                    text: describe(&e.kind, machine),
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
                self.replayed.pop_front();
                report.matched += 1;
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
