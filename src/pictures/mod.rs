//! The figures and the testbed, drawn as SVG and PNG.

pub mod plot;
pub mod watch;
