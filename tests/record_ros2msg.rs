//! The ROS 2 message types against their `.msg` files: every struct's fields are the
//! definition's fields in order, every schema embeds exactly its dependencies, and CDR
//! payloads have the ROS 2 byte layout.
#![cfg(feature = "ros2msg")]

use std::collections::BTreeSet;

use serde::de::{self, Deserializer, Visitor};

use gazegrammar::ros2msg::builtin_interfaces::{Duration, Time};
use gazegrammar::ros2msg::gazegrammar_msgs::*;
use gazegrammar::ros2msg::geometry_msgs::*;
use gazegrammar::ros2msg::sensor_msgs::*;
use gazegrammar::ros2msg::std_msgs::{Bool, ColorRGBA, Empty, Header, StringMsg};
use gazegrammar::ros2msg::tf2_msgs::TFMessage;
use gazegrammar::ros2msg::vision_msgs::*;
use gazegrammar::ros2msg::visualization_msgs::*;
use gazegrammar::ros2msg::{self, Message, SEPARATOR};

/// A deserializer that only learns the struct's field names, in declaration order.
struct FieldNames(Vec<&'static str>);

#[derive(Debug)]
struct Stop;
impl std::fmt::Display for Stop {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("stop")
    }
}
impl std::error::Error for Stop {}
impl de::Error for Stop {
    fn custom<T: std::fmt::Display>(_: T) -> Self {
        Stop
    }
}

impl<'de> Deserializer<'de> for &mut FieldNames {
    type Error = Stop;
    fn deserialize_any<V: Visitor<'de>>(self, _: V) -> Result<V::Value, Stop> {
        Err(Stop)
    }
    fn deserialize_struct<V: Visitor<'de>>(
        self,
        _: &'static str,
        fields: &'static [&'static str],
        _: V,
    ) -> Result<V::Value, Stop> {
        self.0 = fields.to_vec();
        Err(Stop)
    }
    serde::forward_to_deserialize_any! {
        bool i8 i16 i32 i64 i128 u8 u16 u32 u64 u128 f32 f64 char str string bytes byte_buf
        option unit unit_struct newtype_struct seq tuple tuple_struct map enum identifier
        ignored_any
    }
}

fn fields_of<M: Message>() -> Vec<&'static str> {
    let mut names = FieldNames(Vec::new());
    let _ = M::deserialize(&mut names);
    names.0
}

/// The field names and referenced types of one definition (comments, constants skipped).
fn parse_definition(text: &str) -> (Vec<String>, BTreeSet<String>) {
    let mut fields = Vec::new();
    let mut types = BTreeSet::new();
    for line in text.lines() {
        let line = line.split('#').next().unwrap_or("").trim();
        let mut words = line.split_whitespace();
        let (Some(ty), Some(name)) = (words.next(), words.next()) else {
            continue;
        };
        if name.contains('=') || words.next().is_some_and(|w| w.starts_with('=')) {
            continue;
        }
        fields.push(name.to_string());
        let base = ty
            .split('[')
            .next()
            .unwrap_or(ty)
            .split("<=")
            .next()
            .unwrap_or(ty);
        if base.contains('/') {
            types.insert(base.to_string());
        }
    }
    (fields, types)
}

fn check<M: Message>() {
    let type_name = M::TYPE_NAME;
    let short = type_name.replace("/msg/", "/");
    let separator = format!("{SEPARATOR}\n");
    let mut sections = M::SCHEMA.split(&separator);
    let own = sections.next().unwrap();
    let path = format!("{}/msg/{short}.msg", env!("CARGO_MANIFEST_DIR"));
    assert_eq!(
        own,
        std::fs::read_to_string(&path).unwrap(),
        "{type_name}: definition"
    );
    let (fields, mut needed) = parse_definition(own);
    let rust: Vec<String> = fields_of::<M>().iter().map(|s| s.to_string()).collect();
    assert_eq!(
        rust, fields,
        "{type_name}: field order of the struct vs {path}"
    );
    let mut embedded = BTreeSet::new();
    for section in sections {
        let (first, body) = section.split_once('\n').unwrap();
        let name = first.strip_prefix("MSG: ").expect("MSG: line");
        assert!(
            embedded.insert(name.to_string()),
            "{type_name}: {name} twice"
        );
        needed.extend(parse_definition(body).1);
    }
    assert_eq!(embedded, needed, "{type_name}: embedded dependencies");
}

macro_rules! check_all {
    ($($ty:ty),* $(,)?) => {{ $( check::<$ty>(); )* [$(<$ty as Message>::TYPE_NAME),*].len() }};
}

#[test]
fn every_type_matches_its_msg_file_and_embeds_its_dependencies() {
    let n = check_all!(
        Time,
        Duration,
        Header,
        ColorRGBA,
        Point,
        Quaternion,
        Pose,
        PoseStamped,
        PointStamped,
        Vector3,
        Transform,
        TransformStamped,
        PoseWithCovariance,
        Image,
        RegionOfInterest,
        CameraInfo,
        CompressedImage,
        Point2D,
        Pose2D,
        BoundingBox2D,
        ObjectHypothesis,
        ObjectHypothesisWithPose,
        Detection2D,
        Detection2DArray,
        TFMessage,
        Marker,
        UVCoordinate,
        MeshFile,
        MarkerArray,
        GazeSample,
        DepthRoi,
        Observation,
        Transition,
        EngineEvent,
        ActionCommand,
        ArmState,
        ActionResult,
        GloveReading,
        GraspState,
        RobotState,
        Detection,
        Detections,
        HeadPose,
        GloveState,
        Bool,
        StringMsg,
        OperatorInput,
    );
    // std_msgs/Empty has no fields in its .msg; its struct carries the placeholder member
    // ROS 2's generated types add (`structure_needs_at_least_one_field`, one byte in CDR).
    assert_eq!(<Empty as Message>::SCHEMA.trim(), "");
    assert_eq!(fields_of::<Empty>(), ["structure_needs_at_least_one_field"]);
    let n = n + 1;
    // Every .msg file in the repository has its type.
    let mut files = 0;
    for package in std::fs::read_dir(concat!(env!("CARGO_MANIFEST_DIR"), "/msg")).unwrap() {
        files += std::fs::read_dir(package.unwrap().path()).unwrap().count();
    }
    assert_eq!(n, files);
}

#[test]
fn point_stamped_has_the_ros2_byte_layout() {
    let m = PointStamped {
        header: Header {
            stamp: Time { sec: 1, nanosec: 2 },
            frame_id: "ab".to_string(),
        },
        point: Point {
            x: 1.0,
            y: -2.0,
            z: 0.5,
        },
    };
    let bytes = ros2msg::encode(&m).unwrap();
    let mut expected = vec![
        0, 1, 0, 0, 1, 0, 0, 0, 2, 0, 0, 0, 3, 0, 0, 0, b'a', b'b', 0,
    ];
    expected.push(0); // 15 body bytes so far: the doubles align to 8 from the body's start
    for v in [1.0f64, -2.0, 0.5] {
        expected.extend(v.to_le_bytes());
    }
    assert_eq!(bytes, expected);
    assert_eq!(ros2msg::decode::<PointStamped>(&bytes).unwrap(), m);
}

#[test]
fn bad_payloads_are_typed_errors() {
    assert!(ros2msg::decode::<PointStamped>(&[0, 0, 0, 0, 1]).is_err());
    assert!(ros2msg::decode::<PointStamped>(&[0, 1]).is_err());
    let bytes = ros2msg::encode(&PoseStamped::default()).unwrap();
    for cut in 0..bytes.len() {
        assert!(
            ros2msg::decode::<PoseStamped>(&bytes[..cut]).is_err(),
            "cut at {cut}"
        );
    }
}
