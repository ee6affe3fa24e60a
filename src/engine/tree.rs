//! [`Node`]: a value of serde's data model as a tree that keeps what a
//! text round trip would keep (struct field names, enum variant names), so
//! that a block can be serialised into it, one parameter replaced, and the
//! block deserialised from it again, with no text in between
//! ([`Graph::set`](super::Graph::set)). The deserialiser's errors are
//! `ron::Error`s, so they read as those of a graph file.

use serde::de::{self, DeserializeSeed, Visitor};
use serde::ser::{self, Serialize};

/// One value of serde's data model.
#[derive(Debug, Clone, PartialEq)]
pub enum Node {
    /// `bool`.
    Bool(bool),
    /// Signed integers.
    I64(i64),
    /// Unsigned integers.
    U64(u64),
    /// Floats.
    F64(f64),
    /// `char`.
    Char(char),
    /// Strings.
    Str(String),
    /// Byte arrays.
    Bytes(Vec<u8>),
    /// `None`.
    None,
    /// `Some(v)`.
    Some(Box<Node>),
    /// `()` and unit structs.
    Unit,
    /// A unit enum variant (`Position`).
    UnitVariant(&'static str, &'static str),
    /// A newtype struct.
    Newtype(&'static str, Box<Node>),
    /// A newtype enum variant.
    NewtypeVariant(&'static str, &'static str, Box<Node>),
    /// Sequences and tuples.
    Seq(Vec<Node>),
    /// A tuple enum variant.
    TupleVariant(&'static str, &'static str, Vec<Node>),
    /// Maps (a typetag's `{"Gain": ...}` is one).
    Map(Vec<(Node, Node)>),
    /// A struct: its name and fields.
    Struct(&'static str, Vec<(&'static str, Node)>),
    /// A struct enum variant.
    StructVariant(&'static str, &'static str, Vec<(&'static str, Node)>),
}

/// Serialises `v` into a [`Node`].
pub fn to_node<T: Serialize + ?Sized>(v: &T) -> Result<Node, ron::Error> {
    v.serialize(NodeSerializer)
}

/// Deserialises a `T` from `node` through `seed`.
pub fn from_node<'de, S: DeserializeSeed<'de>>(
    seed: S,
    node: Node,
) -> Result<S::Value, ron::Error> {
    seed.deserialize(node)
}

impl Node {
    /// The entries of a struct or of a map with string keys: `(name, value)`.
    pub fn entries_mut(&mut self) -> Vec<(String, &mut Node)> {
        match self {
            Node::Struct(_, f) | Node::StructVariant(_, _, f) => {
                f.iter_mut().map(|(k, v)| (k.to_string(), v)).collect()
            }
            Node::Map(m) => m
                .iter_mut()
                .filter_map(|(k, v)| match k {
                    Node::Str(s) => Some((s.clone(), v)),
                    _ => None,
                })
                .collect(),
            _ => Vec::new(),
        }
    }

    /// Whether this is a map of one entry (a type tag such as `{"Gain": ...}`).
    pub fn is_tag(&self) -> bool {
        matches!(self, Node::Map(m) if m.len() == 1)
    }
}

// ---- serialising into a Node ----------------------------------------------

struct NodeSerializer;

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

/// Serialising a node gives back what the original value serialises to
/// (used to print a parameter's current value in RON).
impl Serialize for Node {
    fn serialize<S: ser::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use ser::{
            SerializeMap as _, SerializeSeq as _, SerializeStruct as _,
            SerializeStructVariant as _, SerializeTupleVariant as _,
        };
        match self {
            Node::Bool(v) => s.serialize_bool(*v),
            Node::I64(v) => s.serialize_i64(*v),
            Node::U64(v) => s.serialize_u64(*v),
            Node::F64(v) => s.serialize_f64(*v),
            Node::Char(v) => s.serialize_char(*v),
            Node::Str(v) => s.serialize_str(v),
            Node::Bytes(v) => s.serialize_bytes(v),
            Node::None => s.serialize_none(),
            Node::Some(v) => s.serialize_some(v.as_ref()),
            Node::Unit => s.serialize_unit(),
            Node::UnitVariant(n, v) => s.serialize_unit_variant(n, 0, v),
            Node::Newtype(n, v) => s.serialize_newtype_struct(n, v.as_ref()),
            Node::NewtypeVariant(n, var, v) => s.serialize_newtype_variant(n, 0, var, v.as_ref()),
            Node::Seq(items) => {
                let mut q = s.serialize_seq(Some(items.len()))?;
                for i in items {
                    q.serialize_element(i)?;
                }
                q.end()
            }
            Node::TupleVariant(n, var, items) => {
                let mut q = s.serialize_tuple_variant(n, 0, var, items.len())?;
                for i in items {
                    q.serialize_field(i)?;
                }
                q.end()
            }
            Node::Map(m) => {
                let mut q = s.serialize_map(Some(m.len()))?;
                for (k, v) in m {
                    q.serialize_entry(k, v)?;
                }
                q.end()
            }
            Node::Struct(n, f) => {
                let mut q = s.serialize_struct(n, f.len())?;
                for (k, v) in f {
                    q.serialize_field(k, v)?;
                }
                q.end()
            }
            Node::StructVariant(n, var, f) => {
                let mut q = s.serialize_struct_variant(n, 0, var, f.len())?;
                for (k, v) in f {
                    q.serialize_field(k, v)?;
                }
                q.end()
            }
        }
    }
}

// ---- deserialising from a Node --------------------------------------------

impl<'de> de::IntoDeserializer<'de, ron::Error> for Node {
    type Deserializer = Node;
    fn into_deserializer(self) -> Node {
        self
    }
}

struct Items(std::vec::IntoIter<Node>);

impl<'de> de::SeqAccess<'de> for Items {
    type Error = ron::Error;
    fn next_element_seed<T: DeserializeSeed<'de>>(
        &mut self,
        seed: T,
    ) -> Result<Option<T::Value>, ron::Error> {
        self.0.next().map(|n| seed.deserialize(n)).transpose()
    }
    fn size_hint(&self) -> Option<usize> {
        Some(self.0.len())
    }
}

struct Entries(std::vec::IntoIter<(Node, Node)>, Option<Node>);

impl<'de> de::MapAccess<'de> for Entries {
    type Error = ron::Error;
    fn next_key_seed<K: DeserializeSeed<'de>>(
        &mut self,
        seed: K,
    ) -> Result<Option<K::Value>, ron::Error> {
        match self.0.next() {
            Some((k, v)) => {
                self.1 = Some(v);
                seed.deserialize(k).map(Some)
            }
            None => Ok(None),
        }
    }
    fn next_value_seed<V: DeserializeSeed<'de>>(
        &mut self,
        seed: V,
    ) -> Result<V::Value, ron::Error> {
        let v = self
            .1
            .take()
            .ok_or_else(|| <ron::Error as de::Error>::custom("a map value without its key"))?;
        seed.deserialize(v)
    }
}

fn fields(f: Vec<(&'static str, Node)>) -> Entries {
    Entries(
        f.into_iter()
            .map(|(k, v)| (Node::Str(k.into()), v))
            .collect::<Vec<_>>()
            .into_iter(),
        None,
    )
}

/// An enum value: its variant name and content.
struct Variant(&'static str, Node);

impl<'de> de::EnumAccess<'de> for Variant {
    type Error = ron::Error;
    type Variant = Node;
    fn variant_seed<V: DeserializeSeed<'de>>(
        self,
        seed: V,
    ) -> Result<(V::Value, Node), ron::Error> {
        let v = seed.deserialize(de::value::StrDeserializer::<ron::Error>::new(self.0))?;
        Ok((v, self.1))
    }
}

impl<'de> de::VariantAccess<'de> for Node {
    type Error = ron::Error;
    fn unit_variant(self) -> Result<(), ron::Error> {
        Ok(())
    }
    fn newtype_variant_seed<T: DeserializeSeed<'de>>(
        self,
        seed: T,
    ) -> Result<T::Value, ron::Error> {
        seed.deserialize(self)
    }
    fn tuple_variant<V: Visitor<'de>>(self, _: usize, v: V) -> Result<V::Value, ron::Error> {
        de::Deserializer::deserialize_seq(self, v)
    }
    fn struct_variant<V: Visitor<'de>>(
        self,
        _: &'static [&'static str],
        v: V,
    ) -> Result<V::Value, ron::Error> {
        de::Deserializer::deserialize_map(self, v)
    }
}

impl<'de> de::Deserializer<'de> for Node {
    type Error = ron::Error;

    fn deserialize_any<V: Visitor<'de>>(self, v: V) -> Result<V::Value, ron::Error> {
        match self {
            Node::Bool(b) => v.visit_bool(b),
            Node::I64(i) => v.visit_i64(i),
            Node::U64(u) => v.visit_u64(u),
            Node::F64(f) => v.visit_f64(f),
            Node::Char(c) => v.visit_char(c),
            Node::Str(s) => v.visit_string(s),
            Node::Bytes(b) => v.visit_byte_buf(b),
            Node::None => v.visit_none(),
            Node::Some(n) => v.visit_some(*n),
            Node::Unit => v.visit_unit(),
            Node::Newtype(_, n) => v.visit_newtype_struct(*n),
            Node::Seq(items) => v.visit_seq(Items(items.into_iter())),
            Node::Map(m) => v.visit_map(Entries(m.into_iter(), None)),
            Node::Struct(_, f) => v.visit_map(fields(f)),
            Node::UnitVariant(_, var) => v.visit_enum(Variant(var, Node::Unit)),
            Node::NewtypeVariant(_, var, n) => v.visit_enum(Variant(var, *n)),
            Node::TupleVariant(_, var, items) => v.visit_enum(Variant(var, Node::Seq(items))),
            Node::StructVariant(_, var, f) => v.visit_enum(Variant(var, Node::Struct("", f))),
        }
    }

    fn deserialize_option<V: Visitor<'de>>(self, v: V) -> Result<V::Value, ron::Error> {
        match self {
            Node::None => v.visit_none(),
            Node::Some(n) => v.visit_some(*n),
            // what the graph files allow (IMPLICIT_SOME): a bare value
            other => v.visit_some(other),
        }
    }

    fn deserialize_enum<V: Visitor<'de>>(
        self,
        _: &'static str,
        _: &'static [&'static str],
        v: V,
    ) -> Result<V::Value, ron::Error> {
        match self {
            Node::Str(s) => v.visit_enum(de::value::StringDeserializer::<ron::Error>::new(s)),
            other => other.deserialize_any(v),
        }
    }

    fn deserialize_newtype_struct<V: Visitor<'de>>(
        self,
        _: &'static str,
        v: V,
    ) -> Result<V::Value, ron::Error> {
        match self {
            Node::Newtype(_, n) => v.visit_newtype_struct(*n),
            other => v.visit_newtype_struct(other),
        }
    }

    serde::forward_to_deserialize_any! {
        bool i8 i16 i32 i64 i128 u8 u16 u32 u64 u128 f32 f64 char str string
        bytes byte_buf unit unit_struct seq tuple tuple_struct map struct
        identifier ignored_any
    }
}
