//! The catalogue files exactly as written: the serde schema of `objects.yaml` and
//! `actions/NAME.yaml`. Unknown fields are rejected everywhere; names stay unresolved strings
//! here and are checked by `objects` and `actions`, which point back into the file by path.

use std::fmt;
use std::marker::PhantomData;

use serde::Deserialize;
use serde::de::{self, Deserializer, MapAccess, Visitor};

/// A YAML mapping read in file order, keeping every entry, repeated keys included (so a
/// repeated name can be reported at its second occurrence instead of silently overwriting).
#[derive(Debug)]
pub(crate) struct Ordered<T>(pub Vec<Entry<T>>);

/// One `name: value` entry of an [`Ordered`] mapping.
#[derive(Debug)]
pub(crate) struct Entry<T> {
    /// The key.
    pub name: String,
    /// How many earlier entries have the same key (0 for the first).
    pub nth: usize,
    /// The value.
    pub value: T,
}

impl<T> Default for Ordered<T> {
    fn default() -> Self {
        Ordered(Vec::new())
    }
}

impl<'de, T: Deserialize<'de>> Deserialize<'de> for Ordered<T> {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct OrderedVisitor<T>(PhantomData<T>);
        impl<'de, T: Deserialize<'de>> Visitor<'de> for OrderedVisitor<T> {
            type Value = Ordered<T>;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("a mapping of names to entries")
            }
            fn visit_unit<E: de::Error>(self) -> Result<Self::Value, E> {
                Ok(Ordered::default())
            }
            fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Self::Value, A::Error> {
                let mut entries: Vec<Entry<T>> = Vec::new();
                while let Some(name) = map.next_key::<String>()? {
                    let nth = entries.iter().filter(|e| e.name == name).count();
                    let value = map.next_value()?;
                    entries.push(Entry { name, nth, value });
                }
                Ok(Ordered(entries))
            }
        }
        deserializer.deserialize_map(OrderedVisitor(PhantomData))
    }
}

// ---------------------------------------------------------------------------------------
// objects.yaml

/// `objects.yaml`.
#[derive(Debug, Deserialize)]
#[serde(
    deny_unknown_fields,
    expecting = "the objects file: a mapping with `bits`, `empty_hand` and `classes`"
)]
pub(crate) struct RawObjects {
    /// Bit name -> one-line meaning, in code order.
    pub bits: Ordered<String>,
    /// The paper's code of an empty hand, one `0`/`1` per bit.
    pub empty_hand: String,
    /// Class name -> class.
    pub classes: Ordered<RawClass>,
}

/// One object class.
#[derive(Debug, Deserialize)]
#[serde(
    deny_unknown_fields,
    expecting = "a class: a mapping with `bits`, `labels`, `shape` and `mass_kg`"
)]
pub(crate) struct RawClass {
    /// Names of the bits that are set.
    pub bits: Vec<String>,
    /// Detector labels.
    pub labels: Vec<String>,
    /// Physical shape.
    pub shape: RawShape,
    /// Mass in kilograms.
    pub mass_kg: f64,
}

/// `{ cylinder: {...} }`, `{ sphere: {...} }` or `{ box: {...} }`.
#[derive(Debug)]
pub(crate) enum RawShape {
    Cylinder(CylinderSize),
    Sphere(SphereSize),
    Box(BoxSize),
}

/// `cylinder:` sizes.
#[derive(Debug, Deserialize)]
#[serde(
    deny_unknown_fields,
    expecting = "cylinder sizes: `{ radius_m: R, height_m: H }`"
)]
pub(crate) struct CylinderSize {
    pub radius_m: f64,
    pub height_m: f64,
}

/// `sphere:` sizes.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields, expecting = "sphere sizes: `{ radius_m: R }`")]
pub(crate) struct SphereSize {
    pub radius_m: f64,
}

/// `box:` sizes.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields, expecting = "box sizes: `{ size_m: [X, Y, Z] }`")]
pub(crate) struct BoxSize {
    pub size_m: [f64; 3],
}

/// The key of a shape mapping.
#[derive(Debug, Deserialize)]
#[serde(rename_all = "lowercase")]
enum ShapeTag {
    Cylinder,
    Sphere,
    Box,
}

impl<'de> Deserialize<'de> for RawShape {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct ShapeVisitor;
        impl<'de> Visitor<'de> for ShapeVisitor {
            type Value = RawShape;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str(
                    "a shape: `{ cylinder: {...} }`, `{ sphere: {...} }` or `{ box: {...} }`",
                )
            }
            fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<RawShape, A::Error> {
                let Some(tag) = map.next_key::<ShapeTag>()? else {
                    return Err(de::Error::invalid_length(0, &self));
                };
                let shape = match tag {
                    ShapeTag::Cylinder => RawShape::Cylinder(map.next_value()?),
                    ShapeTag::Sphere => RawShape::Sphere(map.next_value()?),
                    ShapeTag::Box => RawShape::Box(map.next_value()?),
                };
                only_one_key(map, &self)?;
                Ok(shape)
            }
        }
        deserializer.deserialize_map(ShapeVisitor)
    }
}

/// Fails when a one-key mapping (a shape, a step) has a second key.
fn only_one_key<'de, A: MapAccess<'de>>(
    mut map: A,
    exp: &dyn de::Expected,
) -> Result<(), A::Error> {
    let mut count = 1;
    while map
        .next_entry::<de::IgnoredAny, de::IgnoredAny>()?
        .is_some()
    {
        count += 1;
    }
    if count == 1 {
        Ok(())
    } else {
        Err(de::Error::invalid_length(count, exp))
    }
}

// ---------------------------------------------------------------------------------------
// actions/NAME.yaml

/// One action file.
#[derive(Debug, Deserialize)]
#[serde(
    deny_unknown_fields,
    expecting = "an action: a mapping with `summary`, `arguments`, `parameters`, `steps`, `requires` and `changes`"
)]
pub(crate) struct RawAction {
    /// One line.
    pub summary: String,
    /// Argument name -> what it is, in call order.
    #[serde(default)]
    pub arguments: Ordered<String>,
    /// Parameter name -> parameter.
    #[serde(default)]
    pub parameters: Ordered<RawParameter>,
    /// Primitives in order.
    pub steps: Vec<RawStep>,
    /// Preconditions.
    pub requires: RawRequires,
    /// Effects.
    pub changes: RawChanges,
}

/// One parameter. `unit` is optional here so that a missing unit gets its own diagnostic.
#[derive(Debug, Deserialize)]
#[serde(
    deny_unknown_fields,
    expecting = "a parameter: a mapping with `unit`, `default`, `min`, `max` and `doc`"
)]
pub(crate) struct RawParameter {
    pub unit: Option<String>,
    pub default: f64,
    pub min: f64,
    pub max: f64,
    pub doc: String,
}

/// A number or the name of a parameter.
#[derive(Debug, Clone)]
pub(crate) enum RawValue {
    Literal(f64),
    Param(String),
}

impl<'de> Deserialize<'de> for RawValue {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct ValueVisitor;
        impl Visitor<'_> for ValueVisitor {
            type Value = RawValue;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("a number or the name of one of the action's parameters")
            }
            fn visit_f64<E: de::Error>(self, v: f64) -> Result<RawValue, E> {
                Ok(RawValue::Literal(v))
            }
            fn visit_i64<E: de::Error>(self, v: i64) -> Result<RawValue, E> {
                Ok(RawValue::Literal(v as f64))
            }
            fn visit_u64<E: de::Error>(self, v: u64) -> Result<RawValue, E> {
                Ok(RawValue::Literal(v as f64))
            }
            fn visit_str<E: de::Error>(self, v: &str) -> Result<RawValue, E> {
                Ok(RawValue::Param(v.to_owned()))
            }
        }
        deserializer.deserialize_any(ValueVisitor)
    }
}

/// One step: `- glove.open`, or `- PRIMITIVE: { fields }`.
#[derive(Debug)]
pub(crate) enum RawStep {
    ArmMoveLinear(MoveLinear),
    ArmMoveRelative(MoveRelative),
    ArmRotateTool(RotateTool),
    GloveClose(GloveClose),
    GloveOpen,
    Wait(Wait),
}

/// The primitive names, as written in action files.
#[derive(Debug, Clone, Copy, Deserialize)]
pub(crate) enum Primitive {
    #[serde(rename = "arm.move_linear")]
    ArmMoveLinear,
    #[serde(rename = "arm.move_relative")]
    ArmMoveRelative,
    #[serde(rename = "arm.rotate_tool")]
    ArmRotateTool,
    #[serde(rename = "glove.close")]
    GloveClose,
    #[serde(rename = "glove.open")]
    GloveOpen,
    #[serde(rename = "wait")]
    Wait,
}

/// Every primitive name, for messages.
pub(crate) const PRIMITIVES: &[&str] = &[
    "arm.move_linear",
    "arm.move_relative",
    "arm.rotate_tool",
    "glove.close",
    "glove.open",
    "wait",
];

impl RawStep {
    /// The primitive's name as written (the step's key).
    pub fn primitive(&self) -> &'static str {
        match self {
            RawStep::ArmMoveLinear(_) => "arm.move_linear",
            RawStep::ArmMoveRelative(_) => "arm.move_relative",
            RawStep::ArmRotateTool(_) => "arm.rotate_tool",
            RawStep::GloveClose(_) => "glove.close",
            RawStep::GloveOpen => "glove.open",
            RawStep::Wait(_) => "wait",
        }
    }
}

/// `arm.move_linear` fields.
#[derive(Debug, Deserialize)]
#[serde(
    deny_unknown_fields,
    expecting = "`arm.move_linear` fields: `{ target: ARG, lift_m: V, speed_m_s: V }`"
)]
pub(crate) struct MoveLinear {
    pub target: String,
    pub lift_m: RawValue,
    pub speed_m_s: RawValue,
}

/// `arm.move_relative` fields.
#[derive(Debug, Deserialize)]
#[serde(
    deny_unknown_fields,
    expecting = "`arm.move_relative` fields: `{ offset_m: [X, Y, Z], speed_m_s: V }`"
)]
pub(crate) struct MoveRelative {
    pub offset_m: [RawValue; 3],
    pub speed_m_s: RawValue,
}

/// `arm.rotate_tool` fields.
#[derive(Debug, Deserialize)]
#[serde(
    deny_unknown_fields,
    expecting = "`arm.rotate_tool` fields: `{ axis: [X, Y, Z], angle_rad: V, speed_rad_s: V }`"
)]
pub(crate) struct RotateTool {
    pub axis: [f64; 3],
    pub angle_rad: RawValue,
    pub speed_rad_s: RawValue,
}

/// `glove.close` fields.
#[derive(Debug, Deserialize)]
#[serde(
    deny_unknown_fields,
    expecting = "`glove.close` fields: `{ force: V }`"
)]
pub(crate) struct GloveClose {
    pub force: RawValue,
}

/// `wait` fields.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields, expecting = "`wait` fields: `{ duration_s: V }`")]
pub(crate) struct Wait {
    pub duration_s: RawValue,
}

/// The value of `glove.open:` in mapping form: nothing, or an empty mapping.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct NoFields {}

impl<'de> Deserialize<'de> for RawStep {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct StepVisitor;
        impl<'de> Visitor<'de> for StepVisitor {
            type Value = RawStep;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("a step: `glove.open` or `PRIMITIVE: { fields }`")
            }
            fn visit_str<E: de::Error>(self, v: &str) -> Result<RawStep, E> {
                match v {
                    "glove.open" => Ok(RawStep::GloveOpen),
                    other if PRIMITIVES.contains(&other) => Err(E::custom(format!(
                        "invalid value: `{other}` needs its fields, write `- {other}: {{ ... }}`"
                    ))),
                    other => Err(E::unknown_variant(other, PRIMITIVES)),
                }
            }
            fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<RawStep, A::Error> {
                let Some(primitive) = map.next_key::<Primitive>()? else {
                    return Err(de::Error::invalid_length(0, &self));
                };
                let step = match primitive {
                    Primitive::ArmMoveLinear => RawStep::ArmMoveLinear(map.next_value()?),
                    Primitive::ArmMoveRelative => RawStep::ArmMoveRelative(map.next_value()?),
                    Primitive::ArmRotateTool => RawStep::ArmRotateTool(map.next_value()?),
                    Primitive::GloveClose => RawStep::GloveClose(map.next_value()?),
                    Primitive::GloveOpen => {
                        map.next_value::<Option<NoFields>>()?;
                        RawStep::GloveOpen
                    }
                    Primitive::Wait => RawStep::Wait(map.next_value()?),
                };
                only_one_key(map, &self)?;
                Ok(step)
            }
        }
        deserializer.deserialize_any(StepVisitor)
    }
}

/// `open` or `closed`.
#[derive(Debug, Clone, Copy, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub(crate) enum RawGrip {
    Open,
    Closed,
}

/// `requires:`.
#[derive(Debug, Deserialize)]
#[serde(
    deny_unknown_fields,
    expecting = "`requires`: a mapping with `grip` and/or `holds`"
)]
pub(crate) struct RawRequires {
    pub grip: Option<RawGrip>,
    pub holds: Option<RawHoldsRequirement>,
}

/// `holds: nothing`, `holds: something` or `holds: { has: [...], lacks: [...] }`.
#[derive(Debug)]
pub(crate) enum RawHoldsRequirement {
    Nothing,
    Something,
    Matching(RawPattern),
}

/// Bits that must be set (`has`) and clear (`lacks`).
#[derive(Debug, Deserialize)]
#[serde(
    deny_unknown_fields,
    expecting = "a pattern: `{ has: [BITS], lacks: [BITS] }`"
)]
pub(crate) struct RawPattern {
    #[serde(default)]
    pub has: Vec<String>,
    #[serde(default)]
    pub lacks: Vec<String>,
}

impl<'de> Deserialize<'de> for RawHoldsRequirement {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct HoldsVisitor;
        impl<'de> Visitor<'de> for HoldsVisitor {
            type Value = RawHoldsRequirement;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("`nothing`, `something` or `{ has: [BITS], lacks: [BITS] }`")
            }
            fn visit_str<E: de::Error>(self, v: &str) -> Result<Self::Value, E> {
                match v {
                    "nothing" => Ok(RawHoldsRequirement::Nothing),
                    "something" => Ok(RawHoldsRequirement::Something),
                    other => Err(E::unknown_variant(other, &["nothing", "something"])),
                }
            }
            fn visit_map<A: MapAccess<'de>>(self, map: A) -> Result<Self::Value, A::Error> {
                RawPattern::deserialize(de::value::MapAccessDeserializer::new(map))
                    .map(RawHoldsRequirement::Matching)
            }
        }
        deserializer.deserialize_any(HoldsVisitor)
    }
}

/// `changes:`.
#[derive(Debug, Deserialize)]
#[serde(
    deny_unknown_fields,
    expecting = "`changes`: a mapping with `grip` and/or `holds`"
)]
pub(crate) struct RawChanges {
    pub grip: Option<RawGrip>,
    pub holds: Option<RawHoldsChange>,
}

/// `holds: nothing` or `holds: gazed`.
#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(rename_all = "lowercase")]
pub(crate) enum RawHoldsChange {
    Nothing,
    Gazed,
}

// ---------------------------------------------------------------------------------------
// places.yaml

/// `places.yaml`: place name -> place, in file order.
#[derive(Debug, Deserialize)]
#[serde(
    deny_unknown_fields,
    expecting = "a mapping `places:` of names to places"
)]
pub(crate) struct RawPlaces {
    #[serde(default)]
    pub places: Ordered<RawPlace>,
}

/// One place.
#[derive(Debug, Deserialize)]
#[serde(
    deny_unknown_fields,
    expecting = "a place: `{ frame: base|head, position_m: [x, y, z], approach: ... }`"
)]
pub(crate) struct RawPlace {
    pub frame: RawPlaceFrame,
    pub position_m: [f64; 3],
    #[serde(default)]
    pub approach: Option<RawApproach>,
}

/// The frame a place is fixed in.
#[derive(Clone, Copy, Debug, Deserialize)]
#[serde(rename_all = "lowercase")]
pub(crate) enum RawPlaceFrame {
    Base,
    Head,
}

/// How the arm comes to a place.
#[derive(Debug, Deserialize)]
#[serde(
    deny_unknown_fields,
    expecting = "an approach: `{ direction: [x, y, z], distance_m: D }`"
)]
pub(crate) struct RawApproach {
    pub direction: [f64; 3],
    pub distance_m: f64,
}
