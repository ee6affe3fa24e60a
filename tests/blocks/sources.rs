//! Tests of `src/blocks/sources`.
