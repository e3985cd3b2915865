//! The CDR body to a value: a serde `Deserializer` over a byte slice. Every primitive is
//! aligned to its size (at most 8) from the start of the body, strings are a `u32` length
//! counting the NUL, the bytes and the NUL, sequences a `u32` count and the elements, fixed
//! arrays (tuples) and structs just their elements in order.

use serde::de::{self, DeserializeSeed, SeqAccess, Visitor};

use super::BodyError;

/// Reads values from a CDR body.
pub struct Deserializer<'de> {
    body: &'de [u8],
    at: usize,
}

impl<'de> Deserializer<'de> {
    /// A deserializer at the start of `body` (the bytes after the encapsulation header).
    pub fn new(body: &'de [u8]) -> Self {
        Deserializer { body, at: 0 }
    }

    /// The next `n` bytes.
    #[inline]
    fn take(&mut self, n: usize) -> Result<&'de [u8], BodyError> {
        let end = self
            .at
            .checked_add(n)
            .filter(|&end| end <= self.body.len())
            .ok_or(BodyError::End { at: self.at })?;
        let bytes = &self.body[self.at..end];
        self.at = end;
        Ok(bytes)
    }

    /// The next `N`-byte primitive, after the padding that aligns it to `N`.
    #[inline]
    fn primitive<const N: usize>(&mut self) -> Result<[u8; N], BodyError> {
        let padding = (N - self.at % N) % N;
        let bytes = self.take(padding + N)?;
        let mut value = [0; N];
        value.copy_from_slice(&bytes[padding..]);
        Ok(value)
    }

    /// A sequence's or a string's `u32` length.
    #[inline]
    fn length(&mut self) -> Result<usize, BodyError> {
        Ok(u32::from_le_bytes(self.primitive()?) as usize)
    }
}

/// The elements of a sequence, fixed array or struct: `left` more.
struct Elements<'a, 'de> {
    de: &'a mut Deserializer<'de>,
    left: usize,
}

impl<'de> SeqAccess<'de> for Elements<'_, 'de> {
    type Error = BodyError;

    fn next_element_seed<T: DeserializeSeed<'de>>(
        &mut self,
        seed: T,
    ) -> Result<Option<T::Value>, BodyError> {
        if self.left == 0 {
            return Ok(None);
        }
        self.left -= 1;
        seed.deserialize(&mut *self.de).map(Some)
    }

    fn size_hint(&self) -> Option<usize> {
        // A corrupt count must not make a `Vec` reserve more than the body could hold.
        Some(self.left.min(self.de.body.len() - self.de.at))
    }
}

macro_rules! primitive {
    ($($method:ident $visit:ident $ty:ty),* $(,)?) => {
        $(
            fn $method<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, BodyError> {
                visitor.$visit(<$ty>::from_le_bytes(self.primitive()?))
            }
        )*
    };
}

macro_rules! unsupported {
    ($($method:ident $what:literal),* $(,)?) => {
        $(
            fn $method<V: Visitor<'de>>(self, _visitor: V) -> Result<V::Value, BodyError> {
                Err(BodyError::Unsupported($what))
            }
        )*
    };
}

impl<'de> de::Deserializer<'de> for &mut Deserializer<'de> {
    type Error = BodyError;

    primitive!(
        deserialize_i8 visit_i8 i8,
        deserialize_u8 visit_u8 u8,
        deserialize_i16 visit_i16 i16,
        deserialize_u16 visit_u16 u16,
        deserialize_i32 visit_i32 i32,
        deserialize_u32 visit_u32 u32,
        deserialize_f32 visit_f32 f32,
        deserialize_i64 visit_i64 i64,
        deserialize_u64 visit_u64 u64,
        deserialize_f64 visit_f64 f64,
    );

    unsupported!(
        deserialize_any "a value of unknown type",
        deserialize_ignored_any "a value of unknown type",
        deserialize_char "char",
        deserialize_bytes "bytes",
        deserialize_byte_buf "bytes",
        deserialize_option "Option",
        deserialize_unit "()",
        deserialize_map "a map",
        deserialize_identifier "an identifier",
    );

    fn deserialize_bool<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, BodyError> {
        match self.primitive::<1>()? {
            [0] => visitor.visit_bool(false),
            [1] => visitor.visit_bool(true),
            [other] => Err(BodyError::Bool(other)),
        }
    }

    fn deserialize_str<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, BodyError> {
        let length = self.length()?;
        let at = self.at;
        // The length counts the NUL; 0 (no NUL at all) is an empty string too.
        let text = match self.take(length)?.split_last() {
            None => &[][..],
            Some((0, text)) => text,
            Some(_) => return Err(BodyError::Nul { at }),
        };
        match std::str::from_utf8(text) {
            Ok(text) => visitor.visit_borrowed_str(text),
            Err(_) => Err(BodyError::Utf8 { at }),
        }
    }

    fn deserialize_string<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, BodyError> {
        self.deserialize_str(visitor)
    }

    fn deserialize_unit_struct<V: Visitor<'de>>(
        self,
        _name: &'static str,
        _visitor: V,
    ) -> Result<V::Value, BodyError> {
        Err(BodyError::Unsupported("a unit struct"))
    }

    fn deserialize_newtype_struct<V: Visitor<'de>>(
        self,
        _name: &'static str,
        visitor: V,
    ) -> Result<V::Value, BodyError> {
        visitor.visit_newtype_struct(self)
    }

    fn deserialize_seq<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, BodyError> {
        let left = self.length()?;
        visitor.visit_seq(Elements { de: self, left })
    }

    fn deserialize_tuple<V: Visitor<'de>>(
        self,
        len: usize,
        visitor: V,
    ) -> Result<V::Value, BodyError> {
        visitor.visit_seq(Elements {
            de: self,
            left: len,
        })
    }

    fn deserialize_tuple_struct<V: Visitor<'de>>(
        self,
        _name: &'static str,
        len: usize,
        visitor: V,
    ) -> Result<V::Value, BodyError> {
        self.deserialize_tuple(len, visitor)
    }

    fn deserialize_struct<V: Visitor<'de>>(
        self,
        _name: &'static str,
        fields: &'static [&'static str],
        visitor: V,
    ) -> Result<V::Value, BodyError> {
        self.deserialize_tuple(fields.len(), visitor)
    }

    fn deserialize_enum<V: Visitor<'de>>(
        self,
        _name: &'static str,
        _variants: &'static [&'static str],
        _visitor: V,
    ) -> Result<V::Value, BodyError> {
        Err(BodyError::Unsupported("an enum"))
    }

    fn is_human_readable(&self) -> bool {
        false
    }
}
