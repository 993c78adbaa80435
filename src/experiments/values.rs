//! A parameter's value as figures, filters and keys see it: [`ParamValue`], and the [`ParamType`] and [`IsDefault`] of each type a point's field has.

use std::fmt;

use crate::model::exploration::Exploration;
use crate::model::memory::Mismatch;
use crate::model::mission::{
    CreditFor, FaultList, FinishedAnswer, GoalOrder, GoalSequence, KnownOffer, OwnRoute,
    Regenerate, RgcGoal, RgcWhen, Rtc, StartCells,
};
use crate::model::policy::{Credit, PolicyKind, K};
use crate::model::robot::Blocked;

/// A point's value of one parameter.
#[derive(Clone, Debug, PartialEq)]
pub enum ParamValue {
    Int(u64),
    Float(Option<f64>),
    Bool(bool),
    K(Option<K>),
    Text(Option<String>),
}

impl ParamValue {
    /// The value as a number, for a figure's x axis.
    pub fn as_f64(&self) -> Option<f64> {
        match self {
            ParamValue::Int(i) => Some(*i as f64),
            ParamValue::Float(x) => *x,
            ParamValue::K(Some(K::Finite(k))) => Some(*k),
            _ => None,
        }
    }
}

impl fmt::Display for ParamValue {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ParamValue::Int(i) => write!(f, "{i}"),
            ParamValue::Float(Some(x)) => write!(f, "{x}"),
            ParamValue::Bool(b) => write!(f, "{b}"),
            ParamValue::K(Some(k)) => write!(f, "{k}"),
            ParamValue::Text(Some(t)) => f.write_str(t),
            ParamValue::K(None) | ParamValue::Float(None) | ParamValue::Text(None) => {
                f.write_str("none")
            }
        }
    }
}

/// The type of a point's field: its value as figures and filters see it, and its part
/// of [`PointId`].
pub trait ParamType {
    type Key: Clone + fmt::Debug + Eq + std::hash::Hash + Ord;
    fn value(&self) -> ParamValue;
    fn key(&self) -> Self::Key;
}

/// An option's test for its default, the value that adds nothing to the seed key.
pub trait IsDefault {
    fn is_default(&self) -> bool;
}

impl ParamType for String {
    type Key = String;
    fn value(&self) -> ParamValue {
        ParamValue::Text(Some(self.clone()))
    }
    fn key(&self) -> String {
        self.clone()
    }
}

impl ParamType for usize {
    type Key = usize;
    fn value(&self) -> ParamValue {
        ParamValue::Int(*self as u64)
    }
    fn key(&self) -> usize {
        *self
    }
}

impl ParamType for u64 {
    type Key = u64;
    fn value(&self) -> ParamValue {
        ParamValue::Int(*self)
    }
    fn key(&self) -> u64 {
        *self
    }
}

impl ParamType for bool {
    type Key = bool;
    fn value(&self) -> ParamValue {
        ParamValue::Bool(*self)
    }
    fn key(&self) -> bool {
        *self
    }
}

/// A number by its bits: -0 and 0 are made one by the spec's and the flags' parsers.
impl ParamType for f64 {
    type Key = u64;
    fn value(&self) -> ParamValue {
        ParamValue::Float(Some(*self))
    }
    fn key(&self) -> u64 {
        self.to_bits()
    }
}

impl IsDefault for f64 {
    fn is_default(&self) -> bool {
        *self == 0.0
    }
}

impl ParamType for Option<f64> {
    type Key = Option<u64>;
    fn value(&self) -> ParamValue {
        ParamValue::Float(*self)
    }
    fn key(&self) -> Option<u64> {
        self.map(f64::to_bits)
    }
}

impl ParamType for Option<K> {
    /// `None` for k = ∞, else the bits of the finite k.
    type Key = Option<Option<u64>>;
    fn value(&self) -> ParamValue {
        ParamValue::K(*self)
    }
    fn key(&self) -> Option<Option<u64>> {
        self.map(|k| match k {
            K::Finite(x) => Some(x.to_bits()),
            K::Infinite => None,
        })
    }
}

/// A count that a sweep without faults leaves out (`None`): the alarm's window and
/// warm-up, the downgrade.
impl ParamType for Option<u64> {
    type Key = Option<u64>;
    fn value(&self) -> ParamValue {
        ParamValue::Float(self.map(|x| x as f64))
    }
    fn key(&self) -> Option<u64> {
        *self
    }
}

/// A mission's faults, by their text; `None` in a sweep without faults.
impl ParamType for Option<FaultList> {
    type Key = Option<String>;
    fn value(&self) -> ParamValue {
        ParamValue::Text(self.as_ref().map(FaultList::to_string))
    }
    fn key(&self) -> Option<String> {
        self.as_ref().map(FaultList::to_string)
    }
}

/// A mission's changes of the world, by their text; `None` in a sweep without changes.
impl ParamType for Option<crate::model::testbed::Changes> {
    type Key = Option<String>;
    fn value(&self) -> ParamValue {
        ParamValue::Text(self.as_ref().map(ToString::to_string))
    }
    fn key(&self) -> Option<String> {
        self.as_ref().map(ToString::to_string)
    }
}

/// The `(value, rank)` pairs of `a` sorted by rank, at compile time; `fill` only pads
/// the output before it is written.
pub(crate) const fn by_rank<T: Copy, const N: usize>(mut a: [(T, u32); N], fill: T) -> [T; N] {
    let mut i = 0;
    while i < N {
        let mut j = i + 1;
        while j < N {
            if a[j].1 < a[i].1 {
                let t = a[i];
                a[i] = a[j];
                a[j] = t;
            }
            j += 1;
        }
        i += 1;
    }
    let mut out = [fill; N];
    let mut i = 0;
    while i < N {
        out[i] = a[i].0;
        i += 1;
    }
    out
}

/// An option parameter's enum: shown and keyed by its name, default by `Default`.
macro_rules! enum_param {
    ($($t:ty),*) => {$(
        impl ParamType for $t {
            type Key = &'static str;
            fn value(&self) -> ParamValue {
                ParamValue::Text(Some(self.name().to_string()))
            }
            fn key(&self) -> &'static str {
                self.name()
            }
        }

        impl IsDefault for $t {
            fn is_default(&self) -> bool {
                *self == <$t>::default()
            }
        }

        /// `None` where the option has no effect.
        impl ParamType for Option<$t> {
            type Key = Option<&'static str>;
            fn value(&self) -> ParamValue {
                ParamValue::Text(self.map(|v| v.name().to_string()))
            }
            fn key(&self) -> Option<&'static str> {
                self.map(|v| v.name())
            }
        }

        /// Without effect is as good as the default: it adds nothing to the seed key.
        impl IsDefault for Option<$t> {
            fn is_default(&self) -> bool {
                self.unwrap_or_default() == <$t>::default()
            }
        }
    )*};
}

enum_param!(
    PolicyKind,
    Credit,
    GoalOrder,
    RgcGoal,
    RgcWhen,
    OwnRoute,
    CreditFor,
    FinishedAnswer,
    KnownOffer,
    Regenerate,
    Mismatch,
    Blocked,
    StartCells,
    GoalSequence,
    Exploration,
    Rtc
);
