//! A value to its CDR body: a serde `Serializer` appending to a byte vector, with the layout
//! `de.rs` reads (primitives aligned to their size from the start of the body, zero padding).

use serde::ser::{self, Serialize};

use super::BodyError;

/// Appends a CDR body to `out`.
pub struct Serializer<'a> {
    out: &'a mut Vec<u8>,
    /// Where the body starts in `out` (alignment counts from there).
    start: usize,
}

impl<'a> Serializer<'a> {
    /// A serializer whose body starts at the end of `out`.
    pub fn new(out: &'a mut Vec<u8>) -> Self {
        let start = out.len();
        Serializer { out, start }
    }

    /// Writes a `N`-byte primitive after the zero padding that aligns it to `N`.
    #[inline]
    fn primitive<const N: usize>(&mut self, bytes: [u8; N]) {
        let padding = (N - (self.out.len() - self.start) % N) % N;
        self.out.resize(self.out.len() + padding, 0);
        self.out.extend_from_slice(&bytes);
    }

    /// A sequence's or a string's `u32` length.
    fn length(&mut self, length: usize) -> Result<(), BodyError> {
        let length = u32::try_from(length).map_err(|_| BodyError::Length(length))?;
        self.primitive(length.to_le_bytes());
        Ok(())
    }
}

macro_rules! primitive {
    ($($method:ident $ty:ty),* $(,)?) => {
        $(
            fn $method(self, value: $ty) -> Result<(), BodyError> {
                self.primitive(value.to_le_bytes());
                Ok(())
            }
        )*
    };
}

impl<'b> ser::Serializer for &mut Serializer<'b> {
    type Ok = ();
    type Error = BodyError;
    type SerializeSeq = Self;
    type SerializeTuple = Self;
    type SerializeTupleStruct = Self;
    type SerializeStruct = Self;
    type SerializeTupleVariant = ser::Impossible<(), BodyError>;
    type SerializeMap = ser::Impossible<(), BodyError>;
    type SerializeStructVariant = ser::Impossible<(), BodyError>;

    primitive!(
        serialize_i8 i8,
        serialize_u8 u8,
        serialize_i16 i16,
        serialize_u16 u16,
        serialize_i32 i32,
        serialize_u32 u32,
        serialize_f32 f32,
        serialize_i64 i64,
        serialize_u64 u64,
        serialize_f64 f64,
    );

    fn serialize_bool(self, value: bool) -> Result<(), BodyError> {
        self.primitive([u8::from(value)]);
        Ok(())
    }

    fn serialize_str(self, value: &str) -> Result<(), BodyError> {
        self.length(value.len() + 1)?;
        self.out.extend_from_slice(value.as_bytes());
        self.out.push(0);
        Ok(())
    }

    fn serialize_seq(self, len: Option<usize>) -> Result<Self, BodyError> {
        self.length(len.ok_or(BodyError::Unsupported("a sequence of unknown length"))?)?;
        Ok(self)
    }

    fn serialize_tuple(self, _len: usize) -> Result<Self, BodyError> {
        Ok(self)
    }

    fn serialize_tuple_struct(self, _name: &'static str, _len: usize) -> Result<Self, BodyError> {
        Ok(self)
    }

    fn serialize_struct(self, _name: &'static str, _len: usize) -> Result<Self, BodyError> {
        Ok(self)
    }

    fn serialize_newtype_struct<T: ?Sized + Serialize>(
        self,
        _name: &'static str,
        value: &T,
    ) -> Result<(), BodyError> {
        value.serialize(self)
    }

    fn serialize_char(self, _value: char) -> Result<(), BodyError> {
        Err(BodyError::Unsupported("char"))
    }

    fn serialize_bytes(self, _value: &[u8]) -> Result<(), BodyError> {
        Err(BodyError::Unsupported("bytes"))
    }

    fn serialize_none(self) -> Result<(), BodyError> {
        Err(BodyError::Unsupported("Option"))
    }

    fn serialize_some<T: ?Sized + Serialize>(self, _value: &T) -> Result<(), BodyError> {
        Err(BodyError::Unsupported("Option"))
    }

    fn serialize_unit(self) -> Result<(), BodyError> {
        Err(BodyError::Unsupported("()"))
    }

    fn serialize_unit_struct(self, _name: &'static str) -> Result<(), BodyError> {
        Err(BodyError::Unsupported("a unit struct"))
    }

    fn serialize_unit_variant(
        self,
        _name: &'static str,
        _index: u32,
        _variant: &'static str,
    ) -> Result<(), BodyError> {
        Err(BodyError::Unsupported("an enum"))
    }

    fn serialize_newtype_variant<T: ?Sized + Serialize>(
        self,
        _name: &'static str,
        _index: u32,
        _variant: &'static str,
        _value: &T,
    ) -> Result<(), BodyError> {
        Err(BodyError::Unsupported("an enum"))
    }

    fn serialize_tuple_variant(
        self,
        _name: &'static str,
        _index: u32,
        _variant: &'static str,
        _len: usize,
    ) -> Result<Self::SerializeTupleVariant, BodyError> {
        Err(BodyError::Unsupported("an enum"))
    }

    fn serialize_map(self, _len: Option<usize>) -> Result<Self::SerializeMap, BodyError> {
        Err(BodyError::Unsupported("a map"))
    }

    fn serialize_struct_variant(
        self,
        _name: &'static str,
        _index: u32,
        _variant: &'static str,
        _len: usize,
    ) -> Result<Self::SerializeStructVariant, BodyError> {
        Err(BodyError::Unsupported("an enum"))
    }

    fn is_human_readable(&self) -> bool {
        false
    }
}

/// Sequences, fixed arrays and structs: their elements in order, nothing between.
macro_rules! elements {
    ($($trait:ident $method:ident $(, $key:ident)?);* $(;)?) => {
        $(
            impl ser::$trait for &mut Serializer<'_> {
                type Ok = ();
                type Error = BodyError;

                fn $method<T: ?Sized + Serialize>(
                    &mut self,
                    $($key: &'static str,)?
                    value: &T,
                ) -> Result<(), BodyError> {
                    value.serialize(&mut **self)
                }

                fn end(self) -> Result<(), BodyError> {
                    Ok(())
                }
            }
        )*
    };
}

elements!(
    SerializeSeq serialize_element;
    SerializeTuple serialize_element;
    SerializeTupleStruct serialize_field;
    SerializeStruct serialize_field, _key;
);
