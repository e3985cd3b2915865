//! The loaded, validated catalogue: what the compiler, the engine and the simulator read.
//!
//! Affordances are bits indexed by their order in `objects.yaml`; a set of bits is an
//! [`AffordanceSet`] (a bit mask), and a required/forbidden condition over them an
//! [`AffordancePattern`].

use std::collections::BTreeMap;

use crate::grammar::ast::Grip;
use crate::grammar::span::Span;

/// The most affordance bits a catalogue may declare.
pub const MAX_BITS: usize = 16;

/// Index of an object class in `Objects::classes` (and in `Machine::classes`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct ClassId(pub usize);

/// A set of affordance bits (bit i = the i-th bit declared in `objects.yaml`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Default)]
pub struct AffordanceSet(pub u32);

/// Bits that must be set and bits that must be clear; `any()` constrains nothing.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub struct AffordancePattern {
    /// Bits that must be set.
    pub set: u32,
    /// Bits that must be clear.
    pub clear: u32,
}

impl AffordancePattern {
    /// Matches every set of bits.
    pub fn any() -> Self {
        AffordancePattern::default()
    }

    /// True when `bits` satisfies the pattern.
    pub fn matches(self, bits: AffordanceSet) -> bool {
        bits.0 & self.set == self.set && bits.0 & self.clear == 0
    }

    /// True when some set of bits satisfies both patterns.
    pub fn overlaps(self, other: AffordancePattern) -> bool {
        let set = self.set | other.set;
        let clear = self.clear | other.clear;
        set & clear == 0
    }
}

/// One affordance bit, e.g. `G` (graspable).
#[derive(Clone, Debug)]
pub struct Bit {
    /// Short name used in grammars (`G`).
    pub name: String,
    /// One-line meaning.
    pub meaning: String,
    /// Where it is declared.
    pub span: Span,
}

/// The physical size of an object class, for motion offsets and the simulator.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Shape {
    /// Upright cylinder (cup, bottle, bowl).
    Cylinder {
        /// Radius in metres.
        radius_m: f64,
        /// Height in metres.
        height_m: f64,
    },
    /// Sphere (apple, orange).
    Sphere {
        /// Radius in metres.
        radius_m: f64,
    },
    /// Axis-aligned box (the table), sizes in metres along x, y, z.
    Box {
        /// Full extents in metres.
        size_m: [f64; 3],
    },
}

/// An object class: `cup`, `bowl`, `table`, ...
#[derive(Clone, Debug)]
pub struct ObjectClass {
    /// Class name used in grammars' guards (`class cup`).
    pub name: String,
    /// Its affordance bits.
    pub affordances: AffordanceSet,
    /// Detector labels that map to this class.
    pub labels: Vec<String>,
    /// Physical size.
    pub shape: Shape,
    /// Mass in kilograms.
    pub mass_kg: f64,
    /// Where it is declared.
    pub span: Span,
}

/// `objects.yaml`: the affordance bits and the object classes.
#[derive(Clone, Debug)]
pub struct Objects {
    /// Bits in declaration order.
    pub bits: Vec<Bit>,
    /// Classes in declaration order.
    pub classes: Vec<ObjectClass>,
    /// How an empty hand is written in the paper's state codes (the paper uses `01`).
    pub empty_hand: AffordanceSet,
}

impl Objects {
    /// Position of the bit called `name` (its index in `bits` and in every mask).
    pub fn bit_index(&self, name: &str) -> Option<usize> {
        self.bits.iter().position(|b| b.name == name)
    }

    /// The class called `name`.
    pub fn class_by_name(&self, name: &str) -> Option<ClassId> {
        self.classes
            .iter()
            .position(|c| c.name == name)
            .map(ClassId)
    }

    /// The class a detector label maps to.
    pub fn class_by_label(&self, label: &str) -> Option<ClassId> {
        self.classes
            .iter()
            .position(|c| c.labels.iter().any(|l| l == label))
            .map(ClassId)
    }

    /// The class with this id (`None` for an id from another catalogue).
    pub fn class(&self, id: ClassId) -> Option<&ObjectClass> {
        self.classes.get(id.0)
    }
}

/// A parameter of an action, with its unit and default.
#[derive(Clone, Debug, PartialEq)]
pub struct Parameter {
    /// Unit, e.g. `m`, `s`, `rad`, `m/s`, `1` for dimensionless.
    pub unit: String,
    /// Default value in that unit.
    pub default: f64,
    /// Smallest allowed value, if bounded.
    pub min: Option<f64>,
    /// Largest allowed value, if bounded.
    pub max: Option<f64>,
    /// What it means.
    pub doc: String,
}

/// A number in a step: a literal, or the name of one of the action's parameters.
#[derive(Clone, Debug, PartialEq)]
pub enum Value {
    /// A literal in the unit the primitive expects.
    Literal(f64),
    /// A parameter of the action, by name.
    Param(String),
}

/// One driver primitive an action runs.
#[derive(Clone, Debug, PartialEq)]
pub enum Step {
    /// `arm.move_linear`: move the tool tip in a straight line to `target` (an argument name)
    /// raised by `lift_m` above it, at `speed_m_s`.
    ArmMoveLinear {
        /// The argument holding the target point.
        target: String,
        /// Height above the target, metres.
        lift_m: Value,
        /// Tool speed, m/s.
        speed_m_s: Value,
    },
    /// `arm.move_relative`: move the tool tip by a fixed offset in the base frame.
    ArmMoveRelative {
        /// Offset in metres along base x, y, z.
        offset_m: [Value; 3],
        /// Tool speed, m/s.
        speed_m_s: Value,
    },
    /// `arm.rotate_tool`: rotate about a tool axis through the held object's tip (pouring).
    ArmRotateTool {
        /// Rotation axis in the tool frame.
        axis: [f64; 3],
        /// Angle in radians.
        angle_rad: Value,
        /// Angular speed, rad/s.
        speed_rad_s: Value,
    },
    /// `glove.close` with a force level 0..1.
    GloveClose {
        /// Force level, 0..1.
        force: Value,
    },
    /// `glove.open`.
    GloveOpen,
    /// `wait` for a duration.
    Wait {
        /// Duration, seconds.
        duration_s: Value,
    },
}

impl Step {
    /// True for `arm.*` primitives.
    pub fn moves_arm(&self) -> bool {
        matches!(
            self,
            Step::ArmMoveLinear { .. } | Step::ArmMoveRelative { .. } | Step::ArmRotateTool { .. }
        )
    }
}

/// What an action requires of the held object.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum HoldsRequirement {
    /// The hand holds nothing.
    Nothing,
    /// The hand holds some object.
    Something,
    /// The hand holds an object matching the pattern.
    Matching(AffordancePattern),
}

/// What an action does to the held object.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum HoldsChange {
    /// The hand now holds nothing.
    Nothing,
    /// The hand now holds the gazed object.
    Gazed,
}

/// What an action requires of the user state before it runs.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct Requires {
    /// Required grip, if any.
    pub grip: Option<Grip>,
    /// Required held object, if any.
    pub holds: Option<HoldsRequirement>,
}

/// What an action changes in the user state.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct Changes {
    /// New grip, if changed.
    pub grip: Option<Grip>,
    /// New held object, if changed.
    pub holds: Option<HoldsChange>,
}

/// An argument an action takes, e.g. `target` of `reach(target)`.
#[derive(Clone, Debug, PartialEq)]
pub struct Argument {
    /// Its name.
    pub name: String,
    /// What it is.
    pub doc: String,
}

/// One `actions/NAME.yaml`.
#[derive(Clone, Debug)]
pub struct Action {
    /// The action's name (the file stem).
    pub name: String,
    /// One-line summary.
    pub summary: String,
    /// Positional arguments.
    pub arguments: Vec<Argument>,
    /// Named parameters with units and defaults.
    pub parameters: BTreeMap<String, Parameter>,
    /// Primitives run in order.
    pub steps: Vec<Step>,
    /// Preconditions on the user state.
    pub requires: Requires,
    /// Effects on the user state.
    pub changes: Changes,
    /// Where it is declared (the file's first line).
    pub span: Span,
}

impl Action {
    /// True when any step moves the arm.
    pub fn moves_arm(&self) -> bool {
        self.steps.iter().any(Step::moves_arm)
    }
}

/// The whole catalogue.
#[derive(Clone, Debug)]
pub struct Catalog {
    /// `objects.yaml`.
    pub objects: Objects,
    /// `actions/*.yaml` by name.
    pub actions: BTreeMap<String, Action>,
    /// `places.yaml` beside `objects.yaml` by name (none without the file).
    pub places: BTreeMap<String, Place>,
}

impl Catalog {
    /// The action called `name`.
    pub fn action(&self, name: &str) -> Option<&Action> {
        self.actions.get(name)
    }

    /// The place called `name`.
    pub fn place(&self, name: &str) -> Option<&Place> {
        self.places.get(name)
    }
}

/// A named target (`reach(place mouth)`), resolved to a point at run time.
#[derive(Clone, Debug, PartialEq)]
pub struct Place {
    /// Its name.
    pub name: String,
    /// The frame it is fixed in.
    pub frame: PlaceFrame,
    /// Where it is in that frame, metres.
    pub position_m: [f64; 3],
    /// How the arm comes to it, if it says.
    pub approach: Option<Approach>,
    /// Its name in `places.yaml`.
    pub span: Span,
}

impl Place {
    /// Where the arm is sent, in the place's frame: the place itself, or short of it by the
    /// approach distance, against the approach direction.
    pub fn target_m(&self) -> [f64; 3] {
        let p = self.position_m;
        match &self.approach {
            None => p,
            Some(a) => std::array::from_fn(|i| p[i] - a.direction[i] * a.distance_m),
        }
    }
}

/// The frame a place is fixed in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PlaceFrame {
    /// The robot's base frame: fixed (a mat in front of the user).
    Base,
    /// The tracked head's frame (x right, y down, z forward): moves with the user (the mouth).
    Head,
}

/// The last stretch to a place.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Approach {
    /// The direction the arm moves in as it arrives, in the place's frame, unit length.
    pub direction: [f64; 3],
    /// How far short of the place the arm stops, metres.
    pub distance_m: f64,
}
