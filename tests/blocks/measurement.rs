//! Tests of `src/blocks/measurement`.
