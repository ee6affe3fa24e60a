//! Tests of `src/blocks/routing`.
