//! CDR payloads as ROS 2 writes them: the 4-byte encapsulation header `00 01 00 00` (CDR,
//! little-endian) followed by the little-endian CDR body (`ser.rs` writes it, `de.rs` reads
//! it: the layout of the `cdr-encoding` crate the ROS 2 node's DDS stack uses, checked
//! byte for byte against it and against the Python peers by the tests).

mod de;
mod ser;

use thiserror::Error;

use super::Message;

/// The encapsulation header of little-endian CDR.
pub const HEADER: [u8; 4] = [0x00, 0x01, 0x00, 0x00];

/// A payload that cannot be decoded (or, for a message with a too long sequence, encoded).
#[derive(Debug, Error)]
pub enum CdrError {
    /// Fewer than 4 bytes, or a header other than little-endian CDR.
    #[error("not a little-endian CDR payload (header {0:02x?})")]
    Header(Vec<u8>),
    /// The body does not decode as the message type (or the message does not encode).
    #[error("{type_name}: {source}")]
    Body {
        /// The ROS 2 type expected.
        type_name: &'static str,
        /// What is wrong.
        source: BodyError,
    },
}

/// What is wrong with a CDR body (offsets count from the start of the body).
#[derive(Debug, Error)]
pub enum BodyError {
    /// The body ends inside a value.
    #[error("the body ends inside the value at byte {at}")]
    End {
        /// Where the value starts.
        at: usize,
    },
    /// A `bool` byte other than 0 or 1.
    #[error("boolean byte {0}, not 0 or 1")]
    Bool(u8),
    /// A string not ended by a NUL.
    #[error("the string at byte {at} does not end with a NUL")]
    Nul {
        /// Where its bytes start.
        at: usize,
    },
    /// A string that is not UTF-8.
    #[error("the string at byte {at} is not UTF-8")]
    Utf8 {
        /// Where its bytes start.
        at: usize,
    },
    /// A sequence or string longer than CDR's `u32` length.
    #[error("{0} elements, more than CDR's u32 length")]
    Length(usize),
    /// A serde data-model value that ROS 2 messages never hold.
    #[error("{0} has no CDR form in ROS 2 messages")]
    Unsupported(&'static str),
    /// A type's own (de)serialization refused the data.
    #[error("{0}")]
    Custom(String),
}

impl serde::de::Error for BodyError {
    fn custom<T: std::fmt::Display>(message: T) -> Self {
        BodyError::Custom(message.to_string())
    }
}

impl serde::ser::Error for BodyError {
    fn custom<T: std::fmt::Display>(message: T) -> Self {
        BodyError::Custom(message.to_string())
    }
}

/// The CDR payload of a message, header included.
pub fn encode<M: Message>(message: &M) -> Result<Vec<u8>, CdrError> {
    let mut payload = Vec::with_capacity(128);
    payload.extend_from_slice(&HEADER);
    message
        .serialize(&mut ser::Serializer::new(&mut payload))
        .map_err(|source| CdrError::Body {
            type_name: M::TYPE_NAME,
            source,
        })?;
    Ok(payload)
}

/// A message from its CDR payload, header included. Bytes past the message are ignored (ROS 2
/// pads payloads to 4 bytes).
pub fn decode<M: Message>(payload: &[u8]) -> Result<M, CdrError> {
    match payload.split_at_checked(4) {
        Some((header, body)) if header == HEADER => {
            M::deserialize(&mut de::Deserializer::new(body)).map_err(|source| CdrError::Body {
                type_name: M::TYPE_NAME,
                source,
            })
        }
        _ => Err(CdrError::Header(payload.iter().take(4).copied().collect())),
    }
}

/// Serde for fixed arrays longer than serde's 32 (`float64[36]`): a tuple of N elements, as
/// CDR writes a fixed array (no length).
pub mod fixed_array {
    use std::fmt;
    use std::marker::PhantomData;

    use serde::de::{Error, SeqAccess, Visitor};
    use serde::ser::SerializeTuple;
    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    /// Writes the N elements.
    pub fn serialize<S: Serializer, T: Serialize, const N: usize>(
        array: &[T; N],
        serializer: S,
    ) -> Result<S::Ok, S::Error> {
        let mut tuple = serializer.serialize_tuple(N)?;
        for element in array {
            tuple.serialize_element(element)?;
        }
        tuple.end()
    }

    /// Reads N elements.
    pub fn deserialize<
        'de,
        D: Deserializer<'de>,
        T: Deserialize<'de> + Copy + Default,
        const N: usize,
    >(
        deserializer: D,
    ) -> Result<[T; N], D::Error> {
        struct ArrayVisitor<T, const N: usize>(PhantomData<T>);
        impl<'de, T: Deserialize<'de> + Copy + Default, const N: usize> Visitor<'de>
            for ArrayVisitor<T, N>
        {
            type Value = [T; N];
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                write!(f, "an array of {N} elements")
            }
            fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<[T; N], A::Error> {
                let mut array = [T::default(); N];
                for (i, slot) in array.iter_mut().enumerate() {
                    *slot = seq
                        .next_element()?
                        .ok_or_else(|| A::Error::invalid_length(i, &self))?;
                }
                Ok(array)
            }
        }
        deserializer.deserialize_tuple(N, ArrayVisitor::<T, N>(PhantomData))
    }
}
