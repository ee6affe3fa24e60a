//! Small dense linear algebra on preallocated buffers.
