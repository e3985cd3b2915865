//! The RTDE variable table: every variable name the controller knows and its official type,
//! embedded from `rtde-variables.json` (419 names), and which of them a client may write.

use std::collections::HashMap;
use std::sync::LazyLock;

use super::rtde_value::RtdeType;

/// The embedded table, name -> official type name.
const TABLE_JSON: &str = include_str!("rtde-variables.json");

/// Input-only names that are not `input_*` registers: a client writes them, never reads them.
const INPUT_ONLY: [&str; 13] = [
    "speed_slider_mask",
    "speed_slider_fraction",
    "standard_digital_output_mask",
    "standard_digital_output",
    "configurable_digital_output_mask",
    "configurable_digital_output",
    "standard_analog_output_mask",
    "standard_analog_output_type",
    "standard_analog_output_0",
    "standard_analog_output_1",
    "external_force_torque",
    "tool_digital_output_mask",
    "tool_digital_output",
];

static TABLE: LazyLock<HashMap<String, RtdeType>> = LazyLock::new(|| {
    let raw: HashMap<String, String> = serde_json::from_str(TABLE_JSON).unwrap_or_default();
    raw.into_iter()
        .filter_map(|(name, ty)| Some((name, ty.parse().ok()?)))
        .collect()
});

/// How a variable may be used in a recipe.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Direction {
    /// In an output recipe (controller -> client).
    Output,
    /// In an input recipe (client -> controller).
    Input,
}

/// The official type of `name`, if the controller knows it in direction `direction`.
pub fn lookup(name: &str, direction: Direction) -> Option<RtdeType> {
    let ty = *TABLE.get(name)?;
    let input = name.starts_with("input_") || INPUT_ONLY.contains(&name);
    let output = !INPUT_ONLY.contains(&name);
    match direction {
        Direction::Input if input => Some(ty),
        Direction::Output if output => Some(ty),
        _ => None,
    }
}

/// Every known name with its type, in no particular order.
pub fn all() -> impl Iterator<Item = (&'static str, RtdeType)> {
    TABLE.iter().map(|(name, ty)| (name.as_str(), *ty))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_embedded_table_has_every_variable() {
        assert_eq!(all().count(), 419);
        assert_eq!(
            lookup("actual_TCP_pose", Direction::Output),
            Some(RtdeType::Vector6d)
        );
        assert_eq!(
            lookup("robot_mode", Direction::Output),
            Some(RtdeType::Int32)
        );
        assert_eq!(
            lookup("safety_status_bits", Direction::Output),
            Some(RtdeType::Uint32)
        );
        assert_eq!(
            lookup("timestamp", Direction::Output),
            Some(RtdeType::Double)
        );
        assert_eq!(
            lookup("input_int_register_24", Direction::Input),
            Some(RtdeType::Int32)
        );
        assert_eq!(
            lookup("input_int_register_24", Direction::Output),
            Some(RtdeType::Int32)
        );
        assert_eq!(lookup("actual_q", Direction::Input), None);
        assert_eq!(lookup("speed_slider_fraction", Direction::Output), None);
        assert_eq!(lookup("no_such_variable", Direction::Output), None);
    }
}
