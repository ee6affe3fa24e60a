//! The controller's model boxes (SPEC §4.6).
