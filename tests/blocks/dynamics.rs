//! Tests of `src/blocks/dynamics`.
