//! CDR payloads as ROS 2 writes them: the 4-byte encapsulation header `00 01 00 00` (CDR,
//! little-endian) followed by the little-endian CDR body, through the `cdr-encoding` crate
//! (the one the ROS 2 node's DDS stack uses).

use byteorder::LittleEndian;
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
    /// The body does not decode as the message type.
    #[error("{type_name}: {source}")]
    Body {
        /// The ROS 2 type expected.
        type_name: &'static str,
        /// The decoder's error.
        source: cdr_encoding::Error,
    },
}

/// The CDR payload of a message, header included.
pub fn encode<M: Message>(message: &M) -> Result<Vec<u8>, CdrError> {
    let mut payload = Vec::with_capacity(64);
    payload.extend_from_slice(&HEADER);
    cdr_encoding::to_writer::<M, LittleEndian, _>(&mut payload, message).map_err(|source| {
        CdrError::Body {
            type_name: M::TYPE_NAME,
            source,
        }
    })?;
    Ok(payload)
}

/// A message from its CDR payload, header included. Bytes past the message are ignored (ROS 2
/// pads payloads to 4 bytes).
pub fn decode<M: Message>(payload: &[u8]) -> Result<M, CdrError> {
    match payload.split_at_checked(4) {
        Some((header, body)) if header == HEADER => {
            cdr_encoding::from_bytes::<M, LittleEndian>(body)
                .map(|(message, _)| message)
                .map_err(|source| CdrError::Body {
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
