//! Tests of `src/blocks/plant`.
