//! The robot model of §3.3 on the testbed of §4.1, in the order data flows.
//!
//! [`testbed`] (the world, §4.1) → [`robot`] (the body and its walk, §3.3.1) →
//! [`memory`] (SAPs and chunks, §3.3.2) → [`goals`] (the goal list with roots, §3.3.3) →
//! [`bus`] (messages, §3.3.4) → [`policy`] (co-operative learning, §3.1, §3.3.5) →
//! [`mission`] (one mission, §4.1), which tells a [`record`]er what happens as it
//! runs, if one listens.

pub mod bus;
pub mod goals;
pub mod memory;
pub mod mission;
pub mod policy;
pub mod record;
pub mod robot;
pub mod testbed;

/// A reading's parse error, as every option enum's `FromStr` gives it: "'x' is not a
/// {what}: expected 'a' or 'b'".
pub(crate) fn not_one_of(what: &str, s: &str, variants: &[&str]) -> String {
    format!(
        "'{s}' is not a {what}: expected '{}'",
        variants.join("' or '")
    )
}
