//! Gaze samples, depth, head poses, detections, observations, 3D gaze points and the glove.

use nalgebra::{Quaternion as NQuaternion, UnitQuaternion, Vector3 as NVector3};

use super::super::builtin_interfaces::Time;
use super::super::gazegrammar_msgs as gg;
use super::super::geometry_msgs::{Point, PointStamped, Pose, PoseStamped, Quaternion};
use super::super::sensor_msgs::{CameraInfo, Image};
use super::super::std_msgs::Header;
use super::super::vision_msgs::{
    BoundingBox2D, Detection2D, Detection2DArray, ObjectHypothesis, ObjectHypothesisWithPose,
    Point2D, Pose2D,
};
use super::ConvertError;
use super::frames;
use crate::catalog::Objects;
use crate::perception::Observation;
use crate::perception::camera::{CameraModel, Distortion};
use crate::perception::detections::{Detection, DetectionFrame};
use crate::perception::eyetracker::GazeSample;
use crate::perception::frames::{Base, Frame, Point3};
use crate::perception::grasp::{GloveReading, GraspState};
use crate::perception::head_pose::PoseSample;
use crate::perception::observation::Region;
use crate::perception::scene::{PixelBox, ScenePixel};
use crate::session::DepthRoi;

/// A point's coordinates.
pub fn point<F: Frame>(p: &Point3<F>) -> Point {
    Point {
        x: p.coords.x,
        y: p.coords.y,
        z: p.coords.z,
    }
}

/// A unit quaternion's components.
pub fn quaternion(q: &UnitQuaternion<f64>) -> Quaternion {
    Quaternion {
        x: q.i,
        y: q.j,
        z: q.k,
        w: q.w,
    }
}

impl From<&GazeSample> for gg::GazeSample {
    fn from(s: &GazeSample) -> Self {
        gg::GazeSample {
            header: Header::at(s.time_s, frames::SCENE_CAMERA),
            time_s: s.time_s,
            x_px: s.pixel.x_px,
            y_px: s.pixel.y_px,
            confidence: s.confidence,
        }
    }
}

impl From<&gg::GazeSample> for GazeSample {
    fn from(m: &gg::GazeSample) -> Self {
        GazeSample {
            time_s: m.time_s,
            pixel: ScenePixel::new(m.x_px, m.y_px),
            confidence: m.confidence,
        }
    }
}

/// The depth region of a gaze sample at `time_s`.
pub fn depth_roi(time_s: f64, roi: &DepthRoi) -> gg::DepthRoi {
    gg::DepthRoi {
        header: Header::at(time_s, frames::SCENE_CAMERA),
        x_offset: roi.left,
        y_offset: roi.top,
        unit_m: roi.unit_m,
        image: image_16uc1(time_s, roi.width, roi.height, roi.data.iter().copied()),
    }
}

/// A depth image as `realsense2_camera` publishes it: `16UC1` in millimetres (0 = no depth),
/// in the scene camera's frame (the depth image is aligned to it); other units are rescaled.
pub fn depth_image(time_s: f64, image: &DepthRoi) -> Image {
    const MM: f64 = 0.001;
    let scale = image.unit_m / MM;
    let mm = image.data.iter().map(|&d| {
        if scale == 1.0 {
            d
        } else {
            (f64::from(d) * scale)
                .round()
                .clamp(0.0, f64::from(u16::MAX)) as u16
        }
    });
    image_16uc1(time_s, image.width, image.height, mm)
}

/// A little-endian `16UC1` image in the scene camera's frame.
fn image_16uc1(time_s: f64, width: u32, height: u32, data: impl Iterator<Item = u16>) -> Image {
    Image {
        header: Header::at(time_s, frames::SCENE_CAMERA),
        height,
        width,
        encoding: "16UC1".to_string(),
        is_bigendian: 0,
        step: width.saturating_mul(2),
        data: data.flat_map(u16::to_le_bytes).collect(),
    }
}

impl TryFrom<&gg::DepthRoi> for DepthRoi {
    type Error = ConvertError;
    fn try_from(m: &gg::DepthRoi) -> Result<Self, ConvertError> {
        let image = &m.image;
        let bad = |why: String| Err(ConvertError::BadDepthImage(why));
        if image.encoding != "16UC1" || image.is_bigendian != 0 {
            return bad(format!(
                "encoding {} (big-endian {}), expected 16UC1 little-endian",
                image.encoding, image.is_bigendian
            ));
        }
        let expected = u64::from(image.width) * u64::from(image.height) * 2;
        if image.data.len() as u64 != expected
            || u64::from(image.step) != u64::from(image.width) * 2
        {
            return bad(format!(
                "{} bytes, step {} for {}×{}",
                image.data.len(),
                image.step,
                image.width,
                image.height
            ));
        }
        Ok(DepthRoi {
            left: m.x_offset,
            top: m.y_offset,
            width: image.width,
            height: image.height,
            data: image
                .data
                .chunks_exact(2)
                .map(|b| u16::from_le_bytes([b[0], b[1]]))
                .collect(),
            unit_m: m.unit_m,
        })
    }
}

impl From<&PoseSample> for PoseStamped {
    /// The head's pose in the world; an untracked frame has the frame id `head_lost`.
    fn from(s: &PoseSample) -> Self {
        let q = s.orientation;
        PoseStamped {
            header: Header {
                stamp: Time::from_seconds(s.time_s),
                frame_id: if s.tracked {
                    frames::WORLD.to_string()
                } else {
                    UNTRACKED.to_string()
                },
            },
            pose: Pose {
                position: Point {
                    x: s.position_m.x,
                    y: s.position_m.y,
                    z: s.position_m.z,
                },
                orientation: Quaternion {
                    x: q.i,
                    y: q.j,
                    z: q.k,
                    w: q.w,
                },
            },
        }
    }
}

/// The frame id of a head pose the tracker lost.
pub const UNTRACKED: &str = "head_lost";

impl From<&PoseStamped> for PoseSample {
    fn from(m: &PoseStamped) -> Self {
        let p = m.pose.position;
        let q = m.pose.orientation;
        PoseSample {
            time_s: m.header.stamp.seconds(),
            position_m: NVector3::new(p.x, p.y, p.z),
            orientation: NQuaternion::new(q.w, q.x, q.y, q.z),
            tracked: m.header.frame_id != UNTRACKED,
        }
    }
}

impl From<&DetectionFrame> for Detection2DArray {
    fn from(f: &DetectionFrame) -> Self {
        let header = Header::at(f.time_s, frames::SCENE_CAMERA);
        Detection2DArray {
            detections: f
                .detections
                .iter()
                .map(|d| Detection2D {
                    header: header.clone(),
                    results: vec![ObjectHypothesisWithPose {
                        hypothesis: ObjectHypothesis {
                            class_id: d.label.clone(),
                            score: d.confidence,
                        },
                        pose: Default::default(),
                    }],
                    bbox: BoundingBox2D {
                        center: Pose2D {
                            position: Point2D {
                                x: (d.bbox.x_min() + d.bbox.x_max()) / 2.0,
                                y: (d.bbox.y_min() + d.bbox.y_max()) / 2.0,
                            },
                            theta: 0.0,
                        },
                        size_x: d.bbox.x_max() - d.bbox.x_min(),
                        size_y: d.bbox.y_max() - d.bbox.y_min(),
                    },
                    id: String::new(),
                })
                .collect(),
            header,
        }
    }
}

impl TryFrom<&Detection2DArray> for DetectionFrame {
    type Error = ConvertError;
    fn try_from(m: &Detection2DArray) -> Result<Self, ConvertError> {
        let detections = m
            .detections
            .iter()
            .enumerate()
            .map(|(index, d)| {
                let c = d.bbox.center.position;
                let (hx, hy) = (d.bbox.size_x / 2.0, d.bbox.size_y / 2.0);
                let bbox = PixelBox::new(c.x - hx, c.y - hy, c.x + hx, c.y + hy).map_err(|e| {
                    ConvertError::BadBox {
                        index,
                        reason: e.to_string(),
                    }
                })?;
                let best = d.results.first().ok_or(ConvertError::NoHypothesis(index))?;
                Ok(Detection {
                    bbox,
                    label: best.hypothesis.class_id.clone(),
                    confidence: best.hypothesis.score,
                })
            })
            .collect::<Result<_, _>>()?;
        Ok(DetectionFrame {
            time_s: m.header.stamp.seconds(),
            detections,
        })
    }
}

/// An observation, with the class name from the catalogue.
pub fn observation(o: &Observation, objects: &Objects) -> gg::Observation {
    let mut m = gg::Observation {
        header: Header::at(o.time_s, frames::BASE),
        intent: o.intent,
        dwell: o.dwell,
        ..Default::default()
    };
    if let Some(g) = &o.gazed {
        m.has_object = true;
        m.track_id = g.track_id;
        m.class_id = g.class.0 as u32;
        m.class_name = objects
            .class(g.class)
            .map_or_else(String::new, |c| c.name.clone());
        m.affordances = u64::from(g.affordances.0);
        m.region = match g.region {
            Region::Left => gg::Observation::REGION_LEFT,
            Region::Middle => gg::Observation::REGION_MIDDLE,
            Region::Right => gg::Observation::REGION_RIGHT,
        };
        if let Some(t) = &g.target {
            m.has_target = true;
            m.target = point(t);
        }
    }
    m
}

/// The 3D gaze point at `time_s`, base frame.
pub fn gaze_point(time_s: f64, p: &Point3<Base>) -> PointStamped {
    PointStamped {
        header: Header::at(time_s, frames::BASE),
        point: point(p),
    }
}

impl From<&GloveReading> for gg::GloveReading {
    fn from(r: &GloveReading) -> Self {
        gg::GloveReading {
            header: Header::at(r.time_s, frames::TOOL),
            time_s: r.time_s,
            tendon_tension_n: r.tendon_tension,
            motor_voltage_v: r.motor_voltage,
            fingertip_force_n: r.fingertip_force,
        }
    }
}

impl From<&gg::GloveReading> for GloveReading {
    fn from(m: &gg::GloveReading) -> Self {
        GloveReading {
            time_s: m.time_s,
            tendon_tension: m.tendon_tension_n,
            motor_voltage: m.motor_voltage_v,
            fingertip_force: m.fingertip_force_n,
        }
    }
}

/// A classified grasp at `time_s`.
pub fn grasp_state(time_s: f64, state: GraspState) -> gg::GraspState {
    gg::GraspState {
        header: Header::at(time_s, frames::TOOL),
        state: match state {
            GraspState::Open => gg::GraspState::OPEN,
            GraspState::ClosedHolding => gg::GraspState::CLOSED_HOLDING,
            GraspState::ClosedEmpty => gg::GraspState::CLOSED_EMPTY,
        },
    }
}

impl TryFrom<&gg::GraspState> for GraspState {
    type Error = ConvertError;
    fn try_from(m: &gg::GraspState) -> Result<Self, ConvertError> {
        match m.state {
            gg::GraspState::OPEN => Ok(GraspState::Open),
            gg::GraspState::CLOSED_HOLDING => Ok(GraspState::ClosedHolding),
            gg::GraspState::CLOSED_EMPTY => Ok(GraspState::ClosedEmpty),
            value => Err(ConvertError::UnknownValue {
                field: "GraspState.state",
                value,
            }),
        }
    }
}

impl From<&DetectionFrame> for gg::Detections {
    fn from(f: &DetectionFrame) -> Self {
        gg::Detections {
            header: Header::at(f.time_s, frames::SCENE_CAMERA),
            time_s: f.time_s,
            detections: f
                .detections
                .iter()
                .map(|d| gg::Detection {
                    label: d.label.clone(),
                    confidence: d.confidence,
                    x_min_px: d.bbox.x_min(),
                    y_min_px: d.bbox.y_min(),
                    x_max_px: d.bbox.x_max(),
                    y_max_px: d.bbox.y_max(),
                })
                .collect(),
        }
    }
}

impl TryFrom<&gg::Detections> for DetectionFrame {
    type Error = ConvertError;
    fn try_from(m: &gg::Detections) -> Result<Self, ConvertError> {
        let detections =
            m.detections
                .iter()
                .enumerate()
                .map(|(index, d)| {
                    let bbox = PixelBox::new(d.x_min_px, d.y_min_px, d.x_max_px, d.y_max_px)
                        .map_err(|e| ConvertError::BadBox {
                            index,
                            reason: e.to_string(),
                        })?;
                    Ok(Detection {
                        bbox,
                        label: d.label.clone(),
                        confidence: d.confidence,
                    })
                })
                .collect::<Result<_, _>>()?;
        Ok(DetectionFrame {
            time_s: m.time_s,
            detections,
        })
    }
}

impl From<&PoseSample> for gg::HeadPose {
    fn from(s: &PoseSample) -> Self {
        let stamped = PoseStamped::from(s);
        gg::HeadPose {
            header: Header::at(s.time_s, frames::WORLD),
            time_s: s.time_s,
            pose: stamped.pose,
            tracked: s.tracked,
        }
    }
}

impl From<&gg::HeadPose> for PoseSample {
    fn from(m: &gg::HeadPose) -> Self {
        let p = m.pose.position;
        let q = m.pose.orientation;
        PoseSample {
            time_s: m.time_s,
            position_m: NVector3::new(p.x, p.y, p.z),
            orientation: NQuaternion::new(q.w, q.x, q.y, q.z),
            tracked: m.tracked,
        }
    }
}

/// A camera's calibration at `time_s` in `frame`: the intrinsic matrix, no rectification, the
/// projection of the unrectified image, and the distortion as ROS names it (`plumb_bob`,
/// `equidistant`; RealSense's inverse Brown-Conrady keeps its librealsense name).
pub fn camera_info(time_s: f64, frame: &str, camera: &CameraModel) -> CameraInfo {
    let i = camera.intrinsics();
    let (model, d) = match camera.distortion() {
        Distortion::None => ("plumb_bob", vec![0.0; 5]),
        Distortion::BrownConrady(c) => ("plumb_bob", c.to_vec()),
        Distortion::InverseBrownConrady(c) => ("inverse_brown_conrady", c.to_vec()),
        Distortion::KannalaBrandt4(c) => ("equidistant", c.to_vec()),
    };
    CameraInfo {
        header: Header::at(time_s, frame),
        height: i.height,
        width: i.width,
        distortion_model: model.to_string(),
        d,
        k: [i.fx, 0.0, i.ppx, 0.0, i.fy, i.ppy, 0.0, 0.0, 1.0],
        r: [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0],
        p: [
            i.fx, 0.0, i.ppx, 0.0, 0.0, i.fy, i.ppy, 0.0, 0.0, 0.0, 1.0, 0.0,
        ],
        binning_x: 0,
        binning_y: 0,
        roi: Default::default(),
    }
}
