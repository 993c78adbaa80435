//! Co-operative learning (§3.1, §3.3.5): the peer counters c[j][i] and the rule by which a robot answers or ignores a peer's RGC.

use std::fmt;
use std::str::FromStr;

use serde::{Deserialize, Deserializer, Serialize, Serializer};

/// The factor k of §3.1: robot j ignores robot i when k·c[j][i] < E(c[j][·]). Any real
/// number, or infinity, the thesis's plain map sharing ("the equivalent of using
/// co-operative learning with an infinite value for k", §4.2).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum K {
    Finite(f64),
    Infinite,
}

impl K {
    /// `k` as a float; `inf` for [`K::Infinite`].
    pub fn value(self) -> f64 {
        match self {
            K::Finite(k) => k,
            K::Infinite => f64::INFINITY,
        }
    }
}

impl fmt::Display for K {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            K::Finite(k) => write!(f, "{k}"),
            K::Infinite => f.write_str("inf"),
        }
    }
}

/// Serialised as its text (`"0.5"`, `"inf"`), since JSON has no infinity.
impl Serialize for K {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_str(self)
    }
}

/// Read back from its text, as [`Serialize`] writes it.
impl<'de> Deserialize<'de> for K {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<K, D::Error> {
        let s = String::deserialize(d)?;
        s.parse().map_err(serde::de::Error::custom)
    }
}

/// Why a text is not a valid k.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct KError(String);

impl fmt::Display for KError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "'{}' is not a valid k: expected a number such as 0.5 or -1, or 'inf'",
            self.0
        )
    }
}

impl std::error::Error for KError {}

impl FromStr for K {
    type Err = KError;

    fn from_str(s: &str) -> Result<K, KError> {
        let t = s.trim();
        match t.to_ascii_lowercase().as_str() {
            "inf" | "+inf" | "infinity" | "+infinity" | "∞" => return Ok(K::Infinite),
            _ => {}
        }
        match t.parse::<f64>() {
            Ok(k) if k.is_finite() => Ok(K::Finite(k)),
            Ok(k) if k == f64::INFINITY => Ok(K::Infinite),
            _ => Err(KError(s.to_string())),
        }
    }
}

/// §3.3.5: "each robot j has a set of counters c_ji (i between 1 and P) which are
/// initially set to 0". A P×P table; the diagonal stays 0 and is never used.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct PeerCounters {
    robots: usize,
    c: Vec<u32>,
}

impl PeerCounters {
    pub fn new(robots: usize) -> PeerCounters {
        PeerCounters {
            robots,
            c: vec![0; robots * robots],
        }
    }

    pub fn robots(&self) -> usize {
        self.robots
    }

    /// c[j][i]: how many of j's RGCs robot i has answered.
    pub fn get(&self, j: usize, i: usize) -> u32 {
        self.c[j * self.robots + i]
    }

    /// §3.3.5: "Robot 2 increments c_{2,1} whenever robot 1 responds to an RGC
    /// positively (i.e. whenever robot 1 has a chunk that robot 2 has requested and
    /// broadcasts an rRGC)": once per answered RGC, however many rRGCs the answer holds.
    pub fn credit(&mut self, j: usize, i: usize) {
        debug_assert_ne!(j, i);
        self.c[j * self.robots + i] += 1;
    }

    /// Sets c[j][i] directly, for tests and scripted scenarios.
    pub fn set(&mut self, j: usize, i: usize, value: u32) {
        self.c[j * self.robots + i] = value;
    }

    /// Σ_i c[j][i] over the other robots.
    pub fn sum(&self, j: usize) -> u64 {
        self.c[j * self.robots..(j + 1) * self.robots]
            .iter()
            .map(|&x| x as u64)
            .sum()
    }

    /// E(c[j][·]): the mean of j's counters over the other P−1 robots (§3.3.5; the
    /// thesis's 8/14 example divides by the 14 peers of a 15-robot team).
    pub fn mean(&self, j: usize) -> f64 {
        if self.robots < 2 {
            return 0.0;
        }
        self.sum(j) as f64 / (self.robots - 1) as f64
    }
}

/// How a team shares routes: the co-operation policy. The thesis's model is
/// [`Policy::Local`]; [`Policy::NoSharing`] is Experiment 1's baseline.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Policy {
    /// No route exchange at all: no robot sends an RGC (Experiment 1, "no sharing").
    NoSharing,
    /// §3.3.5, co-operative learning with the local approximation: every robot asks,
    /// and a responder ignores requesters whose counter, times k, is below its average.
    Local { k: K },
}

impl Policy {
    /// Whether robots exchange routes at all.
    pub fn shares(&self) -> bool {
        !matches!(self, Policy::NoSharing)
    }

    /// The k of the policy, if it has one.
    pub fn k(&self) -> Option<K> {
        match *self {
            Policy::NoSharing => None,
            Policy::Local { k } => Some(k),
        }
    }

    /// Whether `responder` tries to answer an RGC from `requester`.
    pub fn answers(&self, counters: &PeerCounters, responder: usize, requester: usize) -> bool {
        match *self {
            Policy::NoSharing => false,
            Policy::Local { k } => !ignores(k, counters, responder, requester),
        }
    }
}

/// §3.3.5: "If k·c_{2,1} < E(c_{2i}) then robot 2 ignores the RGC, otherwise it tries
/// to answer the RGC."
///
/// With k = ∞ a robot always answers, even a peer whose counter is 0 (∞·0 would be NaN
/// in floating point, so infinity is its own case). With all counters 0 no k refuses,
/// negative k included: 0 < 0 is false (docs/MODEL.md, "Negative k").
pub fn ignores(k: K, counters: &PeerCounters, j: usize, i: usize) -> bool {
    match k {
        K::Infinite => false,
        K::Finite(k) => k * f64::from(counters.get(j, i)) < counters.mean(j),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn k(s: &str) -> K {
        s.parse().unwrap()
    }

    #[test]
    fn parses_k() {
        assert_eq!(k("0.5"), K::Finite(0.5));
        assert_eq!(k("-1"), K::Finite(-1.0));
        assert_eq!(k("4"), K::Finite(4.0));
        assert_eq!(k("inf"), K::Infinite);
        assert_eq!(k("Infinity"), K::Infinite);
        assert_eq!(k("1e400"), K::Infinite);
        for bad in ["", "abc", "nan", "-inf", "0.5x"] {
            let e = bad.parse::<K>().unwrap_err();
            assert!(e.to_string().contains("is not a valid k"), "{e}");
        }
        assert_eq!(K::Infinite.to_string(), "inf");
        assert_eq!(K::Finite(0.5).to_string(), "0.5");
        assert_eq!(K::Finite(2.0).to_string(), "2");
    }

    /// §4.2.1: with k = 0.5, a robot that has had 8 chunks from 8 of its 14 peers has
    /// threshold 8/14 = 0.57, and refuses each of those 8, since 0.5·1 < 0.57.
    #[test]
    fn thesis_threshold_example() {
        let mut c = PeerCounters::new(15);
        for i in 1..=8 {
            c.credit(0, i);
        }
        assert!((c.mean(0) - 8.0 / 14.0).abs() < 1e-12);
        assert!((c.mean(0) - 0.57).abs() < 0.005);
        let local = Policy::Local { k: K::Finite(0.5) };
        for i in 1..=8 {
            assert!(!local.answers(&c, 0, i), "robot {i} priced itself out");
        }
        // Those who gave nothing are refused too; k = 1 would answer the givers.
        assert!(!local.answers(&c, 0, 9));
        let one = Policy::Local { k: K::Finite(1.0) };
        assert!(one.answers(&c, 0, 1));
        assert!(!one.answers(&c, 0, 9));
        // The largest number of free routes that avoids the effect is k·(P−1) = 7.
        let mut c7 = PeerCounters::new(15);
        for i in 1..=7 {
            c7.credit(0, i);
        }
        assert!(local.answers(&c7, 0, 1));
    }

    #[test]
    fn infinite_k_always_answers() {
        let mut c = PeerCounters::new(3);
        c.set(0, 1, 100);
        let inf = Policy::Local { k: K::Infinite };
        assert!(inf.answers(&c, 0, 2), "counter 0 against mean 50");
        assert!(inf.answers(&PeerCounters::new(3), 0, 1));
    }

    #[test]
    fn zero_and_negative_k_refuse_once_anything_was_received() {
        let zero = Policy::Local { k: K::Finite(0.0) };
        let neg = Policy::Local { k: K::Finite(-0.5) };
        let fresh = PeerCounters::new(4);
        // All counters 0: 0 < 0 is false, so even k = 0 and negative k answer: the
        // "for free" period of §4.2.1.
        assert!(zero.answers(&fresh, 0, 1));
        assert!(neg.answers(&fresh, 0, 1));
        let mut c = PeerCounters::new(4);
        c.credit(0, 1);
        assert!(!zero.answers(&c, 0, 1));
        assert!(!zero.answers(&c, 0, 2));
        assert!(!neg.answers(&c, 0, 1));
        // Robot 2 has received nothing, so it still answers everyone.
        assert!(zero.answers(&c, 2, 0));
    }

    #[test]
    fn equal_counters_are_not_below_average() {
        let mut c = PeerCounters::new(4);
        for i in 1..4 {
            c.set(0, i, 2);
        }
        let one = Policy::Local { k: K::Finite(1.0) };
        assert!(one.answers(&c, 0, 1), "k·c = mean is not below it");
        let less = Policy::Local { k: K::Finite(0.99) };
        assert!(!less.answers(&c, 0, 1));
    }

    #[test]
    fn no_sharing_never_answers() {
        assert!(!Policy::NoSharing.shares());
        assert!(!Policy::NoSharing.answers(&PeerCounters::new(2), 0, 1));
        assert_eq!(Policy::NoSharing.k(), None);
    }

    #[test]
    fn counters_credit_the_right_cell() {
        let mut c = PeerCounters::new(3);
        c.credit(1, 2);
        c.credit(1, 2);
        assert_eq!(c.get(1, 2), 2);
        assert_eq!(c.get(2, 1), 0);
        assert_eq!(c.sum(1), 2);
        assert_eq!(c.mean(1), 1.0);
    }
}
