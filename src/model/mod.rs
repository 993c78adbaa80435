//! The robot model of §3.3 on the testbed of §4.1, in the order data flows.
//!
//! [`testbed`] (the world, §4.1) → [`robot`] (the body and its walk, §3.3.1) →
//! [`memory`] (SAPs and chunks, §3.3.2) → [`goals`] (the goal list with roots, §3.3.3) →
//! [`bus`] (messages, §3.3.4) → [`policy`] (co-operative learning, §3.1, §3.3.5) →
//! [`mission`] (one mission, §4.1), which tells a [`record`]er what happens as it
//! runs, if one listens.

/// Declares an option of the model (one open rule, read one way or another): an enum named on the command line, in
/// specs and outputs by its kebab-case variant names (strum and serde agree), its first
/// variant the default, `name()` its name, and a parse error that lists every value.
macro_rules! model_option {
    (
        $(#[$doc:meta])*
        $name:ident, $noun:literal, $err:ident {
            $(#[$ddoc:meta])* $default:ident,
            $( $(#[$vdoc:meta])* $variant:ident, )+
        }
    ) => {
        $(#[$doc])*
        #[derive(
            Clone,
            Copy,
            Debug,
            Default,
            PartialEq,
            Eq,
            Hash,
            ::serde::Serialize,
            ::serde::Deserialize,
            ::strum::IntoStaticStr,
            ::strum::EnumString,
            ::strum::VariantNames,
        )]
        #[serde(rename_all = "kebab-case")]
        #[strum(serialize_all = "kebab-case", parse_err_ty = String, parse_err_fn = $err)]
        pub enum $name {
            $(#[$ddoc])*
            #[default]
            $default,
            $( $(#[$vdoc])* $variant, )+
        }

        impl $name {
            /// The name the command line, specs and outputs use (the serde name too):
            /// strum's, by the variant's place, so that tables of options can be
            /// constants.
            pub const fn name(self) -> &'static str {
                <Self as ::strum::VariantNames>::VARIANTS[self as usize]
            }
        }

        fn $err(s: &str) -> String {
            use ::strum::VariantNames;
            $crate::model::not_one_of(s, $noun, $name::VARIANTS)
        }
    };
}

/// An option's parse error, as every option enum's `FromStr` gives it: "'x' is not
/// {noun}: expected 'a', 'b' or 'c'".
pub(crate) fn not_one_of(s: &str, noun: &str, names: &[&str]) -> String {
    let (last, rest) = names.split_last().expect("an option has variants");
    format!(
        "'{s}' is not {noun}: expected '{}' or '{last}'",
        rest.join("', '")
    )
}

pub mod bus;
pub mod exploration;
pub mod goals;
pub mod memory;
pub mod mission;
pub mod policy;
pub mod record;
pub mod robot;
pub mod testbed;
