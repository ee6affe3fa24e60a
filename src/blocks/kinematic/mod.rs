//! The kinematic block (SPEC §4.3).
