//! `cooplearn`: the learning, route-sharing robot team of Kirke (1998), "Learning and
//! Co-operation in Mobile Multi-Robot Systems", rule for rule.

pub mod bus;
pub mod goals;
pub mod memory;
pub mod policy;
pub mod robot;
pub mod testbed;
