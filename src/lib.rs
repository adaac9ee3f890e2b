//! The parts of the `fulcrum` command line that read untrusted files, as a library, so
//! that the fuzz targets (`fuzz/`) and tests can drive them directly.

pub mod midi;
