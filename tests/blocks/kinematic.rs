//! Tests of `src/blocks/kinematic`.
