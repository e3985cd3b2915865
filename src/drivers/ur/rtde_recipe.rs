//! RTDE recipes: an ordered list of variables with their official types, agreed with the
//! controller by a setup package, and the encoding of data packages against it.

use thiserror::Error;

use super::rtde_package::SetupType;
use super::rtde_value::{RtdeType, RtdeValue, ValueError};
use super::rtde_variables::{Direction, lookup};

/// Why a recipe cannot be built or a data package does not fit it.
#[derive(Clone, Debug, PartialEq, Error)]
pub enum RecipeError {
    /// A recipe needs at least one variable.
    #[error("a recipe needs at least one variable")]
    Empty,
    /// The name is not a variable of this direction in the table.
    #[error("{direction:?} variable {name:?} does not exist")]
    UnknownVariable {
        /// The name.
        name: String,
        /// Output or input.
        direction: Direction,
    },
    /// The controller answered `NOT_FOUND` for a name.
    #[error("controller does not know variable {0:?} (NOT_FOUND)")]
    NotFound(String),
    /// The controller answered `IN_USE` for an input.
    #[error("input {0:?} is already written by another client (IN_USE)")]
    InUse(String),
    /// The controller answered a type other than the official one.
    #[error("variable {name:?}: controller says {got}, the official type is {expected}")]
    WrongType {
        /// The name.
        name: String,
        /// The official type.
        expected: RtdeType,
        /// What the controller said.
        got: RtdeType,
    },
    /// The reply has a different number of entries than names were asked.
    #[error("setup reply has {got} types for {expected} names")]
    CountMismatch {
        /// Names asked.
        expected: usize,
        /// Types answered.
        got: usize,
    },
    /// The controller refused the recipe (id 0) without naming a variable.
    #[error("controller refused the recipe (id 0)")]
    Refused,
    /// A data package for a different recipe.
    #[error("data package for recipe {got}, expected {expected}")]
    WrongRecipe {
        /// This recipe's id.
        expected: u8,
        /// The package's id.
        got: u8,
    },
    /// A data package whose length is not the recipe's size.
    #[error("data package has {got} bytes of fields, the recipe needs {expected}")]
    WrongLength {
        /// The recipe's size.
        expected: usize,
        /// What arrived.
        got: usize,
    },
    /// A field did not decode.
    #[error("field {name:?}: {source}")]
    Field {
        /// The variable.
        name: String,
        /// What was wrong.
        source: ValueError,
    },
    /// A value given for encoding has the wrong type.
    #[error("value for {name:?} is {got}, the recipe needs {expected}")]
    ValueType {
        /// The variable.
        name: String,
        /// The recipe's type.
        expected: RtdeType,
        /// The value's type.
        got: RtdeType,
    },
    /// A different number of values than the recipe has variables.
    #[error("{got} values for a recipe of {expected} variables")]
    ValueCount {
        /// Variables in the recipe.
        expected: usize,
        /// Values given.
        got: usize,
    },
}

/// The official types of `names` in `direction`, checked against the table.
pub fn official_types(
    names: &[String],
    direction: Direction,
) -> Result<Vec<RtdeType>, RecipeError> {
    if names.is_empty() {
        return Err(RecipeError::Empty);
    }
    names
        .iter()
        .map(|name| {
            lookup(name, direction).ok_or_else(|| RecipeError::UnknownVariable {
                name: name.clone(),
                direction,
            })
        })
        .collect()
}

/// An agreed recipe.
#[derive(Clone, Debug, PartialEq)]
pub struct Recipe {
    id: u8,
    names: Vec<String>,
    types: Vec<RtdeType>,
    size: usize,
}

impl Recipe {
    /// A recipe with the given id, names and types (server side, or after a checked reply).
    pub fn new(id: u8, names: Vec<String>, types: Vec<RtdeType>) -> Self {
        let size = types.iter().map(|t| t.size()).sum();
        Recipe {
            id,
            names,
            types,
            size,
        }
    }

    /// Checks a controller's setup reply for `names` in `direction` and builds the recipe.
    pub fn from_reply(
        names: &[String],
        direction: Direction,
        recipe_id: u8,
        reply: &[SetupType],
    ) -> Result<Self, RecipeError> {
        if reply.len() != names.len() {
            return Err(RecipeError::CountMismatch {
                expected: names.len(),
                got: reply.len(),
            });
        }
        let expected = official_types(names, direction)?;
        let mut types = Vec::with_capacity(names.len());
        for ((name, answer), expected) in names.iter().zip(reply).zip(expected) {
            match *answer {
                SetupType::NotFound => return Err(RecipeError::NotFound(name.clone())),
                SetupType::InUse => return Err(RecipeError::InUse(name.clone())),
                SetupType::Known(got) if got != expected => {
                    return Err(RecipeError::WrongType {
                        name: name.clone(),
                        expected,
                        got,
                    });
                }
                SetupType::Known(got) => types.push(got),
            }
        }
        if recipe_id == 0 {
            return Err(RecipeError::Refused);
        }
        Ok(Recipe::new(recipe_id, names.to_vec(), types))
    }

    /// The recipe id.
    pub fn id(&self) -> u8 {
        self.id
    }

    /// Variable names in order.
    pub fn names(&self) -> &[String] {
        &self.names
    }

    /// Types in order.
    pub fn types(&self) -> &[RtdeType] {
        &self.types
    }

    /// Bytes of fields in one data package.
    pub fn size(&self) -> usize {
        self.size
    }

    /// Position of a variable in the recipe.
    pub fn index_of(&self, name: &str) -> Option<usize> {
        self.names.iter().position(|n| n == name)
    }

    /// Decodes the fields of a data package for recipe `recipe_id`.
    pub fn decode(&self, recipe_id: u8, fields: &[u8]) -> Result<Vec<RtdeValue>, RecipeError> {
        if recipe_id != self.id {
            return Err(RecipeError::WrongRecipe {
                expected: self.id,
                got: recipe_id,
            });
        }
        if fields.len() != self.size {
            return Err(RecipeError::WrongLength {
                expected: self.size,
                got: fields.len(),
            });
        }
        let mut rest = fields;
        let mut values = Vec::with_capacity(self.types.len());
        for (name, ty) in self.names.iter().zip(&self.types) {
            let (value, tail) =
                RtdeValue::decode(*ty, rest).map_err(|source| RecipeError::Field {
                    name: name.clone(),
                    source,
                })?;
            values.push(value);
            rest = tail;
        }
        Ok(values)
    }

    /// Encodes values (in recipe order) as the fields of a data package.
    pub fn encode(&self, values: &[RtdeValue]) -> Result<Vec<u8>, RecipeError> {
        if values.len() != self.types.len() {
            return Err(RecipeError::ValueCount {
                expected: self.types.len(),
                got: values.len(),
            });
        }
        let mut out = Vec::with_capacity(self.size);
        for ((name, ty), value) in self.names.iter().zip(&self.types).zip(values) {
            if value.ty() != *ty {
                return Err(RecipeError::ValueType {
                    name: name.clone(),
                    expected: *ty,
                    got: value.ty(),
                });
            }
            value.encode(&mut out);
        }
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn names(list: &[&str]) -> Vec<String> {
        list.iter().map(|s| s.to_string()).collect()
    }

    #[test]
    fn replies_with_not_found_in_use_or_wrong_types_are_typed_errors() {
        let n = names(&["actual_q", "robot_mode"]);
        let ok = [
            SetupType::Known(RtdeType::Vector6d),
            SetupType::Known(RtdeType::Int32),
        ];
        assert!(Recipe::from_reply(&n, Direction::Output, 1, &ok).is_ok());
        assert_eq!(
            Recipe::from_reply(&n, Direction::Output, 0, &[ok[0], SetupType::NotFound]),
            Err(RecipeError::NotFound("robot_mode".into()))
        );
        assert_eq!(
            Recipe::from_reply(&n, Direction::Output, 1, &[ok[1], ok[1]]),
            Err(RecipeError::WrongType {
                name: "actual_q".into(),
                expected: RtdeType::Vector6d,
                got: RtdeType::Int32
            })
        );
        let i = names(&["input_int_register_24"]);
        assert_eq!(
            Recipe::from_reply(&i, Direction::Input, 0, &[SetupType::InUse]),
            Err(RecipeError::InUse("input_int_register_24".into()))
        );
        assert_eq!(
            Recipe::from_reply(&n, Direction::Output, 0, &ok),
            Err(RecipeError::Refused)
        );
    }
}
