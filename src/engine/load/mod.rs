//! Loading graph files: parsing, subsystems, sections of other layers, and
//! parameter overrides.

pub(crate) mod file;
pub(crate) mod overrides;
pub(crate) mod parse;
pub(crate) mod paths;
pub(crate) mod section;
pub(crate) mod tree;
