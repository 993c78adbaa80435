//! What the results say: the thesis's claims as tests, and the reproduction report.

pub mod claims;
pub mod report;
pub mod roc;
pub mod utility;
