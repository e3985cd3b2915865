//! The MCAP recorder: one file per session, every channel ROS 2 typed, chunked and
//! zstd-compressed, written as the session goes (nothing is kept but the open chunk).
//! The same session gives the same bytes: the library string is fixed and every time comes
//! from the session clock.

use std::borrow::Cow;
use std::collections::BTreeMap;
use std::io::{Seek, Write};

use mcap::records::MessageHeader;
use mcap::{Attachment, Compression, WriteOptions, Writer};
use thiserror::Error;

use super::scene::{SceneMarkers, static_frames, transform};
use super::{LIBRARY, attachment, topics};
use crate::catalog::Objects;
use crate::engine::EventKind;
use crate::machine::{Flags, Machine, StateId};
use crate::ros2msg::builtin_interfaces::to_nanos;
use crate::ros2msg::convert::{engine as econv, frames, perception as pconv};
use crate::ros2msg::gazegrammar_msgs as gg;
use crate::ros2msg::geometry_msgs::PoseStamped;
use crate::ros2msg::tf2_msgs::TFMessage;
use crate::ros2msg::vision_msgs::Detection2DArray;
use crate::ros2msg::{CdrError, Message, encode};
use crate::session::{Record, Recorder, Setup};

/// Why a recording failed.
#[derive(Debug, Error)]
pub enum RecordError {
    /// The MCAP writer (and the file under it) failed.
    #[error("MCAP: {0}")]
    Mcap(#[from] mcap::McapError),
    /// A message could not be encoded.
    #[error("CDR: {0}")]
    Cdr(#[from] CdrError),
    /// The set-up's rig cannot be used.
    #[error("set-up: {0}")]
    Setup(#[from] crate::session::SetupError),
    /// The file could not be created.
    #[error("{path}: {source}")]
    Create {
        /// The path.
        path: String,
        /// Why.
        source: std::io::Error,
    },
}

/// What produced a session: files stored as attachments (name, text) and metadata.
#[derive(Clone, Debug, Default)]
pub struct Provenance {
    /// Attachments: `grammar/<path>`, `objects/<path>`, `actions/<path>` and their text.
    pub files: Vec<(String, String)>,
    /// The session's configuration (`seed`, `noise`, ...), stored as the `session` metadata.
    pub metadata: BTreeMap<String, String>,
}

/// Markers are written at most this often, seconds (5 Hz).
const MARKER_PERIOD_S: f64 = 0.2;

/// Records a session to an MCAP file.
pub struct McapRecorder<W: Write + Seek> {
    writer: Option<Writer<W>>,
    channels: BTreeMap<&'static str, u16>,
    machine: Machine,
    objects: Objects,
    state: StateId,
    flags: Flags,
    scene: SceneMarkers,
    last_markers_s: f64,
    messages: u64,
    error: Option<RecordError>,
}

impl<W: Write + Seek> McapRecorder<W> {
    /// A recorder writing to `out`: header, schemas, channels, the set-up (`setup.yaml`), the
    /// provenance and the fixed frames are written at once.
    pub fn create(
        out: W,
        machine: &Machine,
        objects: &Objects,
        setup: &Setup,
        provenance: &Provenance,
    ) -> Result<Self, RecordError> {
        let rig = setup.rig.gaze_rig()?;
        let mut writer = WriteOptions::new()
            .profile("ros2")
            .library(LIBRARY)
            .compression(Some(Compression::Zstd))
            // zstd's output depends on its worker count: compress on this thread, so that a
            // session gives the same bytes on every machine.
            .compression_threads(0)
            .chunk_size(Some(1 << 20))
            .create(out)?;
        let mut channels = BTreeMap::new();
        for channel in topics::ALL {
            if !topics::ON_DEMAND.contains(&channel.0) {
                channels.insert(channel.0, add_channel(&mut writer, channel)?);
            }
        }
        let yaml = setup.to_yaml();
        let setup_file = (attachment::SETUP.to_string(), yaml);
        for (name, text) in std::iter::once(&setup_file).chain(&provenance.files) {
            attach(&mut writer, 0, name, text)?;
        }
        writer.write_metadata(&mcap::records::Metadata {
            name: attachment::SESSION_METADATA.to_string(),
            metadata: provenance.metadata.clone(),
        })?;
        let mut recorder = McapRecorder {
            writer: Some(writer),
            channels,
            machine: machine.clone(),
            objects: objects.clone(),
            state: machine.initial,
            flags: Flags::NONE,
            scene: SceneMarkers::new(rig),
            last_markers_s: f64::NEG_INFINITY,
            messages: 0,
            error: None,
        };
        recorder.write(topics::TF_STATIC, 0.0, &static_frames(&rig))?;
        let camera = pconv::camera_info(0.0, frames::SCENE_CAMERA, &rig.camera);
        recorder.write(topics::CAMERA_INFO, 0.0, &camera)?;
        Ok(recorder)
    }

    /// How many messages were written.
    pub fn messages(&self) -> u64 {
        self.messages
    }

    /// Writes the summary and closes the file; reports the first error of the session.
    pub fn finish(&mut self) -> Result<(), RecordError> {
        if let Some(e) = self.error.take() {
            self.writer = None;
            return Err(e);
        }
        if let Some(mut writer) = self.writer.take() {
            writer.finish()?;
        }
        Ok(())
    }

    fn write<M: Message>(
        &mut self,
        topic: &str,
        time_s: f64,
        message: &M,
    ) -> Result<(), RecordError> {
        let Some(writer) = self.writer.as_mut() else {
            return Ok(());
        };
        let channel_id = match self.channels.get(topic) {
            Some(&id) => id,
            None => match topics::ALL.iter().find(|c| c.0 == topic) {
                // A channel of [`topics::ON_DEMAND`], added at its first message.
                Some(&channel) => {
                    let id = add_channel(writer, channel)?;
                    self.channels.insert(channel.0, id);
                    id
                }
                None => return Ok(()),
            },
        };
        let data = encode(message)?;
        let time = to_nanos(time_s).max(0) as u64;
        writer.write_to_known_channel(
            &MessageHeader {
                channel_id,
                sequence: self.messages as u32,
                log_time: time,
                publish_time: time,
            },
            &data,
        )?;
        self.messages += 1;
        Ok(())
    }

    fn record_item(&mut self, item: Record<'_>) -> Result<(), RecordError> {
        match item {
            Record::Gaze(s) => self.write(topics::GAZE, s.time_s, &gg::GazeSample::from(s)),
            Record::Depth { time_s, roi } => {
                self.write(topics::DEPTH, time_s, &pconv::depth_roi(time_s, roi))
            }
            Record::DepthImage {
                time_s,
                image,
                camera,
            } => {
                self.write(
                    topics::DEPTH_IMAGE,
                    time_s,
                    &pconv::depth_image(time_s, image),
                )?;
                let info = pconv::camera_info(time_s, frames::SCENE_CAMERA, camera);
                self.write(topics::DEPTH_CAMERA_INFO, time_s, &info)
            }
            Record::GazePoint { time_s, point } => {
                self.scene.gaze(Some(point));
                self.write(
                    topics::GAZE_POINT,
                    time_s,
                    &pconv::gaze_point(time_s, point),
                )
            }
            Record::HeadPose(p) => {
                let message = PoseStamped::from(p);
                if p.tracked
                    && let Some(q) = nalgebra::UnitQuaternion::try_new(p.orientation, 1e-9)
                {
                    let iso = nalgebra::Isometry3::from_parts(p.position_m.into(), q);
                    self.scene.head(p.time_s, iso);
                }
                self.write(topics::HEAD_POSE, p.time_s, &message)?;
                let raw = gg::HeadPose::from(p);
                self.write(topics::HEAD_POSE_RAW, p.time_s, &raw)
            }
            Record::Detections(f) => {
                self.write(topics::DETECTIONS, f.time_s, &Detection2DArray::from(f))?;
                let raw = gg::Detections::from(f);
                self.write(topics::DETECTIONS_RAW, f.time_s, &raw)
            }
            Record::Observation(o) => {
                if let Some(g) = &o.gazed {
                    if let Some(target) = &g.target {
                        let class = self
                            .objects
                            .class(g.class)
                            .map_or_else(|| "?".to_string(), |c| c.name.clone());
                        self.scene.object(g.track_id, &class, target, o.time_s);
                    }
                } else {
                    self.scene.gaze(None);
                }
                let message = pconv::observation(o, &self.objects);
                self.write(topics::OBSERVATION, o.time_s, &message)
            }
            Record::Event(e) => {
                match &e.kind {
                    EventKind::Entered { state, flags }
                    | EventKind::PlanFinished { state, flags, .. } => {
                        self.state = *state;
                        self.flags = *flags;
                    }
                    EventKind::StateReconciled { to, .. } => self.state = *to,
                    _ => {}
                }
                if let Some(t) = econv::transition(e, &self.machine) {
                    self.write(topics::TRANSITION, e.time_s, &t)?;
                }
                if let Some(c) = econv::action_command(e) {
                    self.write(topics::ACTION_COMMAND, e.time_s, &c)?;
                }
                if let Some(r) = econv::action_result(e) {
                    self.write(topics::ACTION_RESULT, e.time_s, &r)?;
                }
                let message = econv::engine_event(e, &self.machine, self.state, self.flags);
                self.write(topics::EVENT, e.time_s, &message)
            }
            Record::Glove {
                time_s,
                reading,
                state,
            } => {
                // Stamped when the glove sampled it, logged when the session read it.
                let message = gg::GloveReading::from(reading);
                self.write(topics::GLOVE_READING, time_s, &message)?;
                self.write(
                    topics::GRASP_STATE,
                    time_s,
                    &pconv::grasp_state(time_s, state),
                )
            }
            Record::Input(input) => match econv::operator_input(input) {
                Some(m) => self.write(topics::OPERATOR_INPUT, m.time_s, &m),
                None => Ok(()),
            },
            Record::GrammarReloaded {
                time_s,
                machine,
                grammar,
            } => {
                self.machine = machine.clone();
                self.state = machine.initial;
                self.flags = Flags::NONE;
                let Some(writer) = self.writer.as_mut() else {
                    return Ok(());
                };
                let name = format!("{}{}", attachment::GRAMMAR, grammar.path().display());
                let time = to_nanos(time_s).max(0) as u64;
                attach(writer, time, &name, grammar.text())
            }
            Record::Devices(d) => {
                self.state = d.state;
                self.flags = d.flags;
                let devices = econv::Devices {
                    tool: d.tool,
                    arm: d.arm,
                    glove: d.glove,
                    reading: d.reading,
                };
                let message =
                    econv::robot_state(d.time_s, &devices, &self.machine, d.state, d.flags);
                self.write(topics::ROBOT_STATE, d.time_s, &message)?;
                // The frames move once per tick: the tool, and the head at its latest pose.
                let mut tf = TFMessage {
                    transforms: vec![transform(
                        d.time_s,
                        frames::BASE,
                        frames::TOOL,
                        &d.tool.to_nalgebra(),
                    )],
                };
                if let Some((time_s, head)) = self.scene.head_pose() {
                    tf.transforms
                        .push(transform(time_s, frames::WORLD, frames::HEAD, &head));
                }
                self.write(topics::TF, d.time_s, &tf)?;
                if d.time_s - self.last_markers_s >= MARKER_PERIOD_S - 1e-9 {
                    self.last_markers_s = d.time_s;
                    let markers = self.scene.markers(d.time_s, &d.tool);
                    self.write(topics::MARKERS, d.time_s, &markers)?;
                }
                Ok(())
            }
        }
    }
}

/// Writes a text attachment with its log time, nanoseconds.
fn attach<W: Write + Seek>(
    writer: &mut Writer<W>,
    log_time: u64,
    name: &str,
    text: &str,
) -> Result<(), RecordError> {
    writer.attach(&Attachment {
        log_time,
        create_time: log_time,
        name: name.to_string(),
        media_type: "text/plain".to_string(),
        data: Cow::Borrowed(text.as_bytes()),
    })?;
    Ok(())
}

/// Adds a channel `(topic, schema name, schema text)` of [`topics::ALL`] (mcap writes each
/// schema once).
fn add_channel<W: Write + Seek>(
    writer: &mut Writer<W>,
    (topic, name, text): (&str, &str, &str),
) -> Result<u16, RecordError> {
    let schema = writer.add_schema(name, "ros2msg", text.as_bytes())?;
    let qos = BTreeMap::from([("offered_qos_profiles".to_string(), String::new())]);
    Ok(writer.add_channel(schema, topic, "cdr", &qos)?)
}

impl<W: Write + Seek> Recorder for McapRecorder<W> {
    /// Writes the item's messages; after the first error nothing more is written and
    /// [`McapRecorder::finish`] reports it.
    fn record(&mut self, item: Record<'_>) {
        if self.error.is_some() {
            return;
        }
        if let Err(e) = self.record_item(item) {
            self.error = Some(e);
        }
    }
}

impl Provenance {
    /// The grammar, `objects.yaml`, every `*.yaml` of the actions directory (sorted) and the
    /// `places.yaml` beside `objects.yaml` if there is one, with `metadata`.
    pub fn read(
        grammar: &std::path::Path,
        objects: &std::path::Path,
        actions: &std::path::Path,
        metadata: BTreeMap<String, String>,
    ) -> std::io::Result<Self> {
        let mut provenance = Provenance {
            files: Vec::new(),
            metadata,
        };
        provenance.push_file(attachment::GRAMMAR, grammar)?;
        provenance.push_catalog(objects, actions)?;
        Ok(provenance)
    }

    /// Adds the file at `path` as `<prefix><path>`.
    pub fn push_file(&mut self, prefix: &str, path: &std::path::Path) -> std::io::Result<()> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| std::io::Error::new(e.kind(), format!("{}: {e}", path.display())))?;
        self.push_text(prefix, &path.display().to_string(), &text);
        Ok(())
    }

    /// Adds `text` as `<prefix><name>` (a file built into the program, named as in the
    /// repository).
    pub fn push_text(&mut self, prefix: &str, name: &str, text: &str) {
        self.files
            .push((format!("{prefix}{name}"), text.to_string()));
    }

    /// Adds `objects` and every `*.yaml` of the `actions` directory (sorted).
    pub fn push_catalog(
        &mut self,
        objects: &std::path::Path,
        actions: &std::path::Path,
    ) -> std::io::Result<()> {
        self.push_file(attachment::OBJECTS, objects)?;
        let mut paths: Vec<_> = std::fs::read_dir(actions)?
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.extension().is_some_and(|x| x == "yaml"))
            .collect();
        paths.sort();
        for p in paths {
            self.push_file(attachment::ACTIONS, &p)?;
        }
        let places = objects.with_file_name(crate::catalog::PLACES_FILE);
        if places.exists() {
            self.push_file(attachment::PLACES, &places)?;
        }
        Ok(())
    }
}

/// A recorder writing a new file at `path` (its directory is created).
pub fn create_file(
    path: &std::path::Path,
    machine: &Machine,
    objects: &Objects,
    setup: &Setup,
    provenance: &Provenance,
) -> Result<McapRecorder<std::io::BufWriter<std::fs::File>>, RecordError> {
    let failed = |source| RecordError::Create {
        path: path.display().to_string(),
        source,
    };
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(failed)?;
    }
    let file = std::fs::File::create(path).map_err(failed)?;
    McapRecorder::create(
        std::io::BufWriter::new(file),
        machine,
        objects,
        setup,
        provenance,
    )
}
