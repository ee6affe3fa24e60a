//! Serialising any value into a [`Node`].

use super::{Node, to_node};
use serde::ser::{self, Serialize};

/// The serializer whose output is a [`Node`].
pub(super) struct NodeSerializer;

/// The collector of a compound value.
pub struct Compound {
    kind: Kind,
    items: Vec<Node>,
    keys: Vec<Node>,
    fields: Vec<(&'static str, Node)>,
}

enum Kind {
    Seq,
    TupleVariant(&'static str, &'static str),
    Map,
    Struct(&'static str),
    StructVariant(&'static str, &'static str),
}

impl Compound {
    fn new(kind: Kind) -> Self {
        Compound {
            kind,
            items: Vec::new(),
            keys: Vec::new(),
            fields: Vec::new(),
        }
    }
    fn done(self) -> Node {
        match self.kind {
            Kind::Seq => Node::Seq(self.items),
            Kind::TupleVariant(n, v) => Node::TupleVariant(n, v, self.items),
            Kind::Map => Node::Map(self.keys.into_iter().zip(self.items).collect()),
            Kind::Struct(n) => Node::Struct(n, self.fields),
            Kind::StructVariant(n, v) => Node::StructVariant(n, v, self.fields),
        }
    }
}

impl ser::Serializer for NodeSerializer {
    type Ok = Node;
    type Error = ron::Error;
    type SerializeSeq = Compound;
    type SerializeTuple = Compound;
    type SerializeTupleStruct = Compound;
    type SerializeTupleVariant = Compound;
    type SerializeMap = Compound;
    type SerializeStruct = Compound;
    type SerializeStructVariant = Compound;

    fn serialize_bool(self, v: bool) -> Result<Node, ron::Error> {
        Ok(Node::Bool(v))
    }
    fn serialize_i8(self, v: i8) -> Result<Node, ron::Error> {
        Ok(Node::I64(v.into()))
    }
    fn serialize_i16(self, v: i16) -> Result<Node, ron::Error> {
        Ok(Node::I64(v.into()))
    }
    fn serialize_i32(self, v: i32) -> Result<Node, ron::Error> {
        Ok(Node::I64(v.into()))
    }
    fn serialize_i64(self, v: i64) -> Result<Node, ron::Error> {
        Ok(Node::I64(v))
    }
    fn serialize_u8(self, v: u8) -> Result<Node, ron::Error> {
        Ok(Node::U64(v.into()))
    }
    fn serialize_u16(self, v: u16) -> Result<Node, ron::Error> {
        Ok(Node::U64(v.into()))
    }
    fn serialize_u32(self, v: u32) -> Result<Node, ron::Error> {
        Ok(Node::U64(v.into()))
    }
    fn serialize_u64(self, v: u64) -> Result<Node, ron::Error> {
        Ok(Node::U64(v))
    }
    fn serialize_f32(self, v: f32) -> Result<Node, ron::Error> {
        Ok(Node::F64(v.into()))
    }
    fn serialize_f64(self, v: f64) -> Result<Node, ron::Error> {
        Ok(Node::F64(v))
    }
    fn serialize_char(self, v: char) -> Result<Node, ron::Error> {
        Ok(Node::Char(v))
    }
    fn serialize_str(self, v: &str) -> Result<Node, ron::Error> {
        Ok(Node::Str(v.into()))
    }
    fn serialize_bytes(self, v: &[u8]) -> Result<Node, ron::Error> {
        Ok(Node::Bytes(v.into()))
    }
    fn serialize_none(self) -> Result<Node, ron::Error> {
        Ok(Node::None)
    }
    fn serialize_some<T: Serialize + ?Sized>(self, v: &T) -> Result<Node, ron::Error> {
        Ok(Node::Some(Box::new(to_node(v)?)))
    }
    fn serialize_unit(self) -> Result<Node, ron::Error> {
        Ok(Node::Unit)
    }
    fn serialize_unit_struct(self, _: &'static str) -> Result<Node, ron::Error> {
        Ok(Node::Unit)
    }
    fn serialize_unit_variant(
        self,
        name: &'static str,
        _: u32,
        variant: &'static str,
    ) -> Result<Node, ron::Error> {
        Ok(Node::UnitVariant(name, variant))
    }
    fn serialize_newtype_struct<T: Serialize + ?Sized>(
        self,
        name: &'static str,
        v: &T,
    ) -> Result<Node, ron::Error> {
        Ok(Node::Newtype(name, Box::new(to_node(v)?)))
    }
    fn serialize_newtype_variant<T: Serialize + ?Sized>(
        self,
        name: &'static str,
        _: u32,
        variant: &'static str,
        v: &T,
    ) -> Result<Node, ron::Error> {
        Ok(Node::NewtypeVariant(name, variant, Box::new(to_node(v)?)))
    }
    fn serialize_seq(self, _: Option<usize>) -> Result<Compound, ron::Error> {
        Ok(Compound::new(Kind::Seq))
    }
    fn serialize_tuple(self, _: usize) -> Result<Compound, ron::Error> {
        Ok(Compound::new(Kind::Seq))
    }
    fn serialize_tuple_struct(self, _: &'static str, _: usize) -> Result<Compound, ron::Error> {
        Ok(Compound::new(Kind::Seq))
    }
    fn serialize_tuple_variant(
        self,
        name: &'static str,
        _: u32,
        variant: &'static str,
        _: usize,
    ) -> Result<Compound, ron::Error> {
        Ok(Compound::new(Kind::TupleVariant(name, variant)))
    }
    fn serialize_map(self, _: Option<usize>) -> Result<Compound, ron::Error> {
        Ok(Compound::new(Kind::Map))
    }
    fn serialize_struct(self, name: &'static str, _: usize) -> Result<Compound, ron::Error> {
        Ok(Compound::new(Kind::Struct(name)))
    }
    fn serialize_struct_variant(
        self,
        name: &'static str,
        _: u32,
        variant: &'static str,
        _: usize,
    ) -> Result<Compound, ron::Error> {
        Ok(Compound::new(Kind::StructVariant(name, variant)))
    }
}

macro_rules! seq_like {
    ($($tr:ident :: $f:ident),*) => {$(
        impl ser::$tr for Compound {
            type Ok = Node;
            type Error = ron::Error;
            fn $f<T: Serialize + ?Sized>(&mut self, v: &T) -> Result<(), ron::Error> {
                self.items.push(to_node(v)?);
                Ok(())
            }
            fn end(self) -> Result<Node, ron::Error> {
                Ok(self.done())
            }
        }
    )*};
}
seq_like!(
    SerializeSeq::serialize_element,
    SerializeTuple::serialize_element,
    SerializeTupleStruct::serialize_field,
    SerializeTupleVariant::serialize_field
);

impl ser::SerializeMap for Compound {
    type Ok = Node;
    type Error = ron::Error;
    fn serialize_key<T: Serialize + ?Sized>(&mut self, k: &T) -> Result<(), ron::Error> {
        self.keys.push(to_node(k)?);
        Ok(())
    }
    fn serialize_value<T: Serialize + ?Sized>(&mut self, v: &T) -> Result<(), ron::Error> {
        self.items.push(to_node(v)?);
        Ok(())
    }
    fn end(self) -> Result<Node, ron::Error> {
        Ok(self.done())
    }
}

macro_rules! struct_like {
    ($($tr:ident),*) => {$(
        impl ser::$tr for Compound {
            type Ok = Node;
            type Error = ron::Error;
            fn serialize_field<T: Serialize + ?Sized>(
                &mut self,
                k: &'static str,
                v: &T,
            ) -> Result<(), ron::Error> {
                self.fields.push((k, to_node(v)?));
                Ok(())
            }
            fn end(self) -> Result<Node, ron::Error> {
                Ok(self.done())
            }
        }
    )*};
}
struct_like!(SerializeStruct, SerializeStructVariant);
