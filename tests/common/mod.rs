//! Instruments shared by the integration tests.

pub mod alloc;
