//! RTDE field types and values: the official type names, their sizes and their big-endian
//! encoding.

use std::fmt;
use std::str::FromStr;

use thiserror::Error;

/// One of the official RTDE field types.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum RtdeType {
    /// `BOOL`, one byte, 0 or 1.
    Bool,
    /// `UINT8`.
    Uint8,
    /// `UINT32`.
    Uint32,
    /// `UINT64`.
    Uint64,
    /// `INT32`.
    Int32,
    /// `DOUBLE`, IEEE 754 binary64.
    Double,
    /// `VECTOR3D`, three doubles.
    Vector3d,
    /// `VECTOR6D`, six doubles.
    Vector6d,
    /// `VECTOR6INT32`, six signed 32-bit integers.
    Vector6Int32,
    /// `VECTOR6UINT32`, six unsigned 32-bit integers.
    Vector6Uint32,
}

impl RtdeType {
    /// Every type, for tests and generators.
    pub const ALL: [RtdeType; 10] = [
        RtdeType::Bool,
        RtdeType::Uint8,
        RtdeType::Uint32,
        RtdeType::Uint64,
        RtdeType::Int32,
        RtdeType::Double,
        RtdeType::Vector3d,
        RtdeType::Vector6d,
        RtdeType::Vector6Int32,
        RtdeType::Vector6Uint32,
    ];

    /// The official name, as sent in setup replies.
    pub fn name(self) -> &'static str {
        match self {
            RtdeType::Bool => "BOOL",
            RtdeType::Uint8 => "UINT8",
            RtdeType::Uint32 => "UINT32",
            RtdeType::Uint64 => "UINT64",
            RtdeType::Int32 => "INT32",
            RtdeType::Double => "DOUBLE",
            RtdeType::Vector3d => "VECTOR3D",
            RtdeType::Vector6d => "VECTOR6D",
            RtdeType::Vector6Int32 => "VECTOR6INT32",
            RtdeType::Vector6Uint32 => "VECTOR6UINT32",
        }
    }

    /// Encoded size in bytes.
    pub fn size(self) -> usize {
        match self {
            RtdeType::Bool | RtdeType::Uint8 => 1,
            RtdeType::Uint32 | RtdeType::Int32 => 4,
            RtdeType::Uint64 | RtdeType::Double => 8,
            RtdeType::Vector3d | RtdeType::Vector6Int32 | RtdeType::Vector6Uint32 => 24,
            RtdeType::Vector6d => 48,
        }
    }

    /// The zero value of this type.
    pub fn zero(self) -> RtdeValue {
        match self {
            RtdeType::Bool => RtdeValue::Bool(false),
            RtdeType::Uint8 => RtdeValue::Uint8(0),
            RtdeType::Uint32 => RtdeValue::Uint32(0),
            RtdeType::Uint64 => RtdeValue::Uint64(0),
            RtdeType::Int32 => RtdeValue::Int32(0),
            RtdeType::Double => RtdeValue::Double(0.0),
            RtdeType::Vector3d => RtdeValue::Vector3d([0.0; 3]),
            RtdeType::Vector6d => RtdeValue::Vector6d([0.0; 6]),
            RtdeType::Vector6Int32 => RtdeValue::Vector6Int32([0; 6]),
            RtdeType::Vector6Uint32 => RtdeValue::Vector6Uint32([0; 6]),
        }
    }
}

impl fmt::Display for RtdeType {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// A type name that is not one of the official ones.
#[derive(Clone, Debug, PartialEq, Eq, Error)]
#[error("unknown RTDE type name {0:?}")]
pub struct UnknownTypeName(pub String);

impl FromStr for RtdeType {
    type Err = UnknownTypeName;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        RtdeType::ALL
            .into_iter()
            .find(|t| t.name() == s)
            .ok_or_else(|| UnknownTypeName(s.to_string()))
    }
}

/// One RTDE field value.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum RtdeValue {
    /// `BOOL`.
    Bool(bool),
    /// `UINT8`.
    Uint8(u8),
    /// `UINT32`.
    Uint32(u32),
    /// `UINT64`.
    Uint64(u64),
    /// `INT32`.
    Int32(i32),
    /// `DOUBLE`.
    Double(f64),
    /// `VECTOR3D`.
    Vector3d([f64; 3]),
    /// `VECTOR6D`.
    Vector6d([f64; 6]),
    /// `VECTOR6INT32`.
    Vector6Int32([i32; 6]),
    /// `VECTOR6UINT32`.
    Vector6Uint32([u32; 6]),
}

/// A field that could not be decoded.
#[derive(Clone, Debug, PartialEq, Eq, Error)]
pub enum ValueError {
    /// Fewer bytes than the type needs.
    #[error("{ty} needs {needed} bytes, {available} left")]
    Truncated {
        /// The type being decoded.
        ty: RtdeType,
        /// Bytes it needs.
        needed: usize,
        /// Bytes that were left.
        available: usize,
    },
    /// A `BOOL` byte other than 0 or 1.
    #[error("BOOL byte {0} is neither 0 nor 1")]
    BadBool(u8),
}

impl RtdeValue {
    /// This value's type.
    pub fn ty(&self) -> RtdeType {
        match self {
            RtdeValue::Bool(_) => RtdeType::Bool,
            RtdeValue::Uint8(_) => RtdeType::Uint8,
            RtdeValue::Uint32(_) => RtdeType::Uint32,
            RtdeValue::Uint64(_) => RtdeType::Uint64,
            RtdeValue::Int32(_) => RtdeType::Int32,
            RtdeValue::Double(_) => RtdeType::Double,
            RtdeValue::Vector3d(_) => RtdeType::Vector3d,
            RtdeValue::Vector6d(_) => RtdeType::Vector6d,
            RtdeValue::Vector6Int32(_) => RtdeType::Vector6Int32,
            RtdeValue::Vector6Uint32(_) => RtdeType::Vector6Uint32,
        }
    }

    /// Appends the big-endian encoding to `out`.
    pub fn encode(&self, out: &mut Vec<u8>) {
        match self {
            RtdeValue::Bool(b) => out.push(u8::from(*b)),
            RtdeValue::Uint8(v) => out.push(*v),
            RtdeValue::Uint32(v) => out.extend_from_slice(&v.to_be_bytes()),
            RtdeValue::Uint64(v) => out.extend_from_slice(&v.to_be_bytes()),
            RtdeValue::Int32(v) => out.extend_from_slice(&v.to_be_bytes()),
            RtdeValue::Double(v) => out.extend_from_slice(&v.to_be_bytes()),
            RtdeValue::Vector3d(v) => v
                .iter()
                .for_each(|x| out.extend_from_slice(&x.to_be_bytes())),
            RtdeValue::Vector6d(v) => v
                .iter()
                .for_each(|x| out.extend_from_slice(&x.to_be_bytes())),
            RtdeValue::Vector6Int32(v) => v
                .iter()
                .for_each(|x| out.extend_from_slice(&x.to_be_bytes())),
            RtdeValue::Vector6Uint32(v) => v
                .iter()
                .for_each(|x| out.extend_from_slice(&x.to_be_bytes())),
        }
    }

    /// Decodes one value of type `ty` from the front of `bytes`; returns it and the rest.
    pub fn decode(ty: RtdeType, bytes: &[u8]) -> Result<(RtdeValue, &[u8]), ValueError> {
        let (field, rest) = bytes
            .split_at_checked(ty.size())
            .ok_or(ValueError::Truncated {
                ty,
                needed: ty.size(),
                available: bytes.len(),
            })?;
        let value = match ty {
            RtdeType::Bool => match field[0] {
                0 => RtdeValue::Bool(false),
                1 => RtdeValue::Bool(true),
                other => return Err(ValueError::BadBool(other)),
            },
            RtdeType::Uint8 => RtdeValue::Uint8(field[0]),
            RtdeType::Uint32 => RtdeValue::Uint32(u32::from_be_bytes(array(field))),
            RtdeType::Uint64 => RtdeValue::Uint64(u64::from_be_bytes(array(field))),
            RtdeType::Int32 => RtdeValue::Int32(i32::from_be_bytes(array(field))),
            RtdeType::Double => RtdeValue::Double(f64::from_be_bytes(array(field))),
            RtdeType::Vector3d => RtdeValue::Vector3d(doubles(field)),
            RtdeType::Vector6d => RtdeValue::Vector6d(doubles(field)),
            RtdeType::Vector6Int32 => RtdeValue::Vector6Int32(std::array::from_fn(|i| {
                i32::from_be_bytes(array(&field[4 * i..]))
            })),
            RtdeType::Vector6Uint32 => RtdeValue::Vector6Uint32(std::array::from_fn(|i| {
                u32::from_be_bytes(array(&field[4 * i..]))
            })),
        };
        Ok((value, rest))
    }

    /// The value as a double, for `DOUBLE`.
    pub fn as_f64(&self) -> Option<f64> {
        match self {
            RtdeValue::Double(v) => Some(*v),
            _ => None,
        }
    }

    /// The value as six doubles, for `VECTOR6D`.
    pub fn as_vector6d(&self) -> Option<[f64; 6]> {
        match self {
            RtdeValue::Vector6d(v) => Some(*v),
            _ => None,
        }
    }

    /// Any integer type widened to `i64` (`BOOL` as 0/1).
    pub fn as_i64(&self) -> Option<i64> {
        match self {
            RtdeValue::Bool(b) => Some(i64::from(*b)),
            RtdeValue::Uint8(v) => Some(i64::from(*v)),
            RtdeValue::Uint32(v) => Some(i64::from(*v)),
            RtdeValue::Int32(v) => Some(i64::from(*v)),
            RtdeValue::Uint64(v) => i64::try_from(*v).ok(),
            _ => None,
        }
    }
}

/// The first `N` bytes of `bytes` (callers have checked the length).
fn array<const N: usize>(bytes: &[u8]) -> [u8; N] {
    std::array::from_fn(|i| bytes[i])
}

fn doubles<const N: usize>(bytes: &[u8]) -> [f64; N] {
    std::array::from_fn(|i| f64::from_be_bytes(array(&bytes[8 * i..])))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip_and_sizes_match_the_documentation() {
        for ty in RtdeType::ALL {
            assert_eq!(ty.name().parse::<RtdeType>(), Ok(ty));
            let mut out = Vec::new();
            ty.zero().encode(&mut out);
            assert_eq!(out.len(), ty.size());
        }
        assert!("FLOAT".parse::<RtdeType>().is_err());
    }
}
