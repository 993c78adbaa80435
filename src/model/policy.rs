//! Co-operative learning (§3.1, §3.3.5): the peer counters c[j][i] and the rule by which a robot answers or ignores a peer's RGC.

use std::fmt;
use std::str::FromStr;

use rand::Rng;
use serde::{Deserialize, Deserializer, Serialize, Serializer};
use strum::{VariantArray, VariantNames};

/// The factor k of §3.1: robot j ignores robot i when k·c[j][i] < E(c[j][·]). Any real
/// number, or infinity, the thesis's plain map sharing ("the equivalent of using
/// co-operative learning with an infinite value for k", §4.2).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum K {
    Finite(f64),
    Infinite,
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
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum KError {
    #[error("'{0}' is not a valid k: expected a number such as 0.5 or -1, or 'inf'")]
    NotK(String),
    /// A number too large for a float: only the word means ∞, so a typo of an exponent
    /// is not taken for plain sharing.
    #[error("'{0}' is beyond the range of a number (about 1.8e308): write 'inf' for k = inf")]
    OutOfRange(String),
    /// A number nearer 0 than the smallest normal float: k·c would lose its precision
    /// (or round to 0), so a k that small is refused rather than silently changed.
    #[error(
        "'{0}' is nearer 0 than the smallest normal number (about 2.2e-308): write 0 for k = 0"
    )]
    TooSmall(String),
}

impl FromStr for K {
    type Err = KError;

    fn from_str(s: &str) -> Result<K, KError> {
        let t = s.trim();
        match t.to_ascii_lowercase().as_str() {
            "inf" | "+inf" | "infinity" | "+infinity" | "∞" => return Ok(K::Infinite),
            _ => {}
        }
        match t.parse::<f64>() {
            // A number written with a non-zero digit that is subnormal or underflows to 0.
            Ok(k) if k.abs() < f64::MIN_POSITIVE && nonzero_mantissa(t) => {
                Err(KError::TooSmall(s.to_string()))
            }
            // −0 and 0 are the same k; one spelling keeps them one point with one seed.
            Ok(k) if k.is_finite() => Ok(K::Finite(if k == 0.0 { 0.0 } else { k })),
            // A number written with digits that overflows; "-inf" is no k at all.
            Ok(k) if k.is_infinite() && t.contains(|c: char| c.is_ascii_digit()) => {
                Err(KError::OutOfRange(s.to_string()))
            }
            _ => Err(KError::NotK(s.to_string())),
        }
    }
}

/// Whether a number's digits before its exponent are not all 0 ("1e-400" is not 0).
fn nonzero_mantissa(t: &str) -> bool {
    t.split(['e', 'E'])
        .next()
        .is_some_and(|m| m.contains(|c: char| ('1'..='9').contains(&c)))
}

/// §3.3.5: "each robot j has a set of counters c_ji (i between 1 and P) which are
/// initially set to 0". A P×P table of credits; the diagonal stays 0 and is never used.
/// A counter's value is its credits plus the prior every counter starts at, 0 as the
/// thesis has it unless `--counter-prior` says otherwise ([`PeerCounters::with_prior`]).
#[derive(Clone, Debug, PartialEq)]
pub struct PeerCounters {
    robots: usize,
    c: Vec<u32>,
    /// Σ_i c[j][i] for each j, kept as the counters change, so the mean a responder
    /// compares with costs O(1) rather than O(P) per RGC.
    sums: Vec<u64>,
    prior: f64,
}

impl PeerCounters {
    pub fn new(robots: usize) -> PeerCounters {
        PeerCounters::with_prior(robots, 0.0)
    }

    /// Beyond the thesis (`--counter-prior X`): every counter starts at `prior` rather
    /// than "initially set to 0" (§3.3.5), so a fresh team's k·c is k·X against a mean
    /// of X: a remedy for the lock-out of a peer never credited (§4.2.1's "priced
    /// themselves out of the market") to set against the probabilistic rule. With
    /// `prior` 0 every value is the plain count, bit for bit.
    pub fn with_prior(robots: usize, prior: f64) -> PeerCounters {
        PeerCounters {
            robots,
            c: vec![0; robots * robots],
            sums: vec![0; robots],
            prior,
        }
    }

    /// How many times j has credited i: how many of j's RGCs robot i has answered.
    pub fn get(&self, j: usize, i: usize) -> u32 {
        self.c[j * self.robots + i]
    }

    /// c[j][i] as the rule compares it: the credits plus the prior.
    pub fn value(&self, j: usize, i: usize) -> f64 {
        f64::from(self.get(j, i)) + self.prior
    }

    /// §3.3.5: "Robot 2 increments c_{2,1} whenever robot 1 responds to an RGC
    /// positively (i.e. whenever robot 1 has a chunk that robot 2 has requested and
    /// broadcasts an rRGC)": once per answered RGC, however many rRGCs the answer holds.
    pub fn credit(&mut self, j: usize, i: usize) {
        debug_assert_ne!(j, i);
        self.c[j * self.robots + i] += 1;
        self.sums[j] += 1;
    }

    /// Sets c[j][i] directly, for tests and scripted scenarios.
    pub fn set(&mut self, j: usize, i: usize, value: u32) {
        let cell = &mut self.c[j * self.robots + i];
        self.sums[j] = self.sums[j] - u64::from(*cell) + u64::from(value);
        *cell = value;
    }

    /// Σ_i c[j][i] over the other robots.
    pub fn sum(&self, j: usize) -> u64 {
        self.sums[j]
    }

    /// §5.2: "The distributed model of a robot across the team can actually be thought
    /// of as that robot's 'utility' to the team": robot i's utility u_i, the mean over
    /// its peers j of c[j][i] (the prior included).
    pub fn utility(&self, i: usize) -> f64 {
        if self.robots < 2 {
            return self.prior;
        }
        let credits: u64 = (0..self.robots)
            .filter(|&j| j != i)
            .map(|j| u64::from(self.get(j, i)))
            .sum();
        credits as f64 / (self.robots - 1) as f64 + self.prior
    }

    /// §5.2's "average utility" made relative: each robot's utility over the team's
    /// mean utility; `None` while that mean is 0 (nobody has been credited, so no robot
    /// stands below the others).
    pub fn relative_utilities(&self) -> Option<Vec<f64>> {
        let u: Vec<f64> = (0..self.robots).map(|i| self.utility(i)).collect();
        let mean = u.iter().sum::<f64>() / u.len() as f64;
        (mean > 0.0).then(|| u.into_iter().map(|x| x / mean).collect())
    }

    /// E(c[j][·]): the mean of j's counters over the other P−1 robots (§3.3.5; the
    /// thesis's 8/14 example divides by the 14 peers of a 15-robot team).
    pub fn mean(&self, j: usize) -> f64 {
        if self.robots < 2 {
            return self.prior;
        }
        self.sum(j) as f64 / (self.robots - 1) as f64 + self.prior
    }
}

model_option! {
    /// Who credits a robot for answering an RGC (§3.3.5 leaves this open).
    Credit, "a credit rule", not_a_credit {
        /// Only the requester credits the robot that answered its RGC, the parenthesis of
        /// §3.3.5 ("whenever robot 1 has a chunk that robot 2 has requested").
        Own,
        /// Every robot that hears the broadcast rRGC credits its sender (rRGCs are broadcast,
        /// §3.3.4.1, so every robot learns who answers).
        Overheard,
    }
}

/// How a team shares routes: the co-operation policy. The thesis's model is
/// [`Policy::Local`]; [`Policy::NoSharing`] is Experiment 1's baseline; the others are
/// the global rules of §3.1 and the probabilistic decision of §5.2, never tried in the
/// thesis.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Policy {
    /// No route exchange at all: no robot sends an RGC (Experiment 1, "no sharing").
    NoSharing,
    /// §3.3.5, co-operative learning with the local approximation: every robot asks,
    /// and a responder ignores requesters whose counter, times k, is below its average.
    Local { k: K },
    /// §3.1's global rule on contributions: robot i abstains from asking when
    /// k·c_i < E(c), with c_i the number of times i has answered a request with a route
    /// and E(c) the team mean, as if the team kept these counts by broadcast.
    GlobalC { k: K },
    /// §3.1's original rule: the same on rg_i, robot i's map contribution (goal-ending
    /// routes it learned by its own experience).
    GlobalRg { k: K },
    /// §5.2's proposal after Sen (1996): a responder helps with a probability that rises
    /// with k·c[j][i] relative to its mean (see [`help_probability`]).
    Probabilistic { k: K, tau: f64 },
}

/// The co-operation policy by name, without its parameters: what the command line, specs
/// and trial files say (see [`Policy`]).
#[derive(
    Clone,
    Copy,
    Debug,
    Default,
    PartialEq,
    Eq,
    Serialize,
    Deserialize,
    strum::IntoStaticStr,
    strum::EnumString,
    strum::VariantNames,
    strum::VariantArray,
)]
#[serde(rename_all = "kebab-case")]
#[strum(
    serialize_all = "kebab-case",
    parse_err_ty = String,
    parse_err_fn = not_a_policy
)]
pub enum PolicyKind {
    /// No route exchange.
    None,
    /// The thesis's rule (§3.3.5).
    #[default]
    Local,
    GlobalC,
    GlobalRg,
    Probabilistic,
}

impl PolicyKind {
    /// Every policy, in declaration order.
    pub const ALL: &'static [PolicyKind] = <PolicyKind as VariantArray>::VARIANTS;

    /// The name the command line, specs and outputs use (the serde name too).
    pub fn name(self) -> &'static str {
        self.into()
    }
}

fn not_a_policy(s: &str) -> String {
    format!(
        "'{s}' is not a policy: expected one of {}",
        <PolicyKind as VariantNames>::VARIANTS.join(", ")
    )
}

/// The default τ of the probabilistic policy: one route.
pub const DEFAULT_TAU: f64 = 1.0;

/// τ as the probabilistic policy needs it: a positive number (it divides).
pub fn check_tau(tau: f64) -> Result<f64, String> {
    if tau.is_finite() && tau > 0.0 {
        Ok(tau)
    } else {
        Err(format!("must be a positive number, not {tau}"))
    }
}

/// `--counter-prior` as [`PeerCounters::with_prior`] needs it: a number of routes, at
/// least 0.
pub fn check_counter_prior(prior: f64) -> Result<f64, String> {
    if prior.is_finite() && prior >= 0.0 {
        // −0 and 0 are one prior; one spelling keeps them one point with one seed.
        Ok(prior + 0.0)
    } else {
        Err(format!("must be a number of at least 0, not {prior}"))
    }
}

impl Policy {
    /// The policy of `kind` with factor `k`; `tau` is used by the probabilistic policy
    /// only, and must have passed [`check_tau`].
    pub fn new(kind: PolicyKind, k: K, tau: f64) -> Policy {
        match kind {
            PolicyKind::None => Policy::NoSharing,
            PolicyKind::Local => Policy::Local { k },
            PolicyKind::GlobalC => Policy::GlobalC { k },
            PolicyKind::GlobalRg => Policy::GlobalRg { k },
            PolicyKind::Probabilistic => Policy::Probabilistic { k, tau },
        }
    }

    pub fn kind(&self) -> PolicyKind {
        match self {
            Policy::NoSharing => PolicyKind::None,
            Policy::Local { .. } => PolicyKind::Local,
            Policy::GlobalC { .. } => PolicyKind::GlobalC,
            Policy::GlobalRg { .. } => PolicyKind::GlobalRg,
            Policy::Probabilistic { .. } => PolicyKind::Probabilistic,
        }
    }

    pub fn name(&self) -> &'static str {
        self.kind().name()
    }

    /// Whether robots exchange routes at all.
    pub fn shares(&self) -> bool {
        !matches!(self, Policy::NoSharing)
    }

    /// The k of the policy, if it has one.
    pub fn k(&self) -> Option<K> {
        match *self {
            Policy::NoSharing => None,
            Policy::Local { k }
            | Policy::GlobalC { k }
            | Policy::GlobalRg { k }
            | Policy::Probabilistic { k, .. } => Some(k),
        }
    }

    /// Whether the policy uses the peer counters c[j][i], and so the credit option.
    pub fn uses_peer_counters(&self) -> bool {
        matches!(self, Policy::Local { .. } | Policy::Probabilistic { .. })
    }

    /// Whether `responder` tries to answer an RGC from `requester`. Only the
    /// probabilistic policy draws from `rng`, and only for finite k.
    pub fn answers<R: Rng + ?Sized>(
        &self,
        counters: &PeerCounters,
        responder: usize,
        requester: usize,
        rng: &mut R,
    ) -> bool {
        match *self {
            Policy::NoSharing => false,
            Policy::Local { k } => !ignores(k, counters, responder, requester),
            // Under the global rules the requester holds back; a request made is answered.
            Policy::GlobalC { .. } | Policy::GlobalRg { .. } => true,
            Policy::Probabilistic { k: K::Infinite, .. } => true,
            Policy::Probabilistic {
                k: K::Finite(k),
                tau,
            } => {
                let p = help_probability(
                    k * counters.value(responder, requester),
                    counters.mean(responder),
                    tau,
                );
                // p scaled to 2^32, so one u32 decides, exactly on every platform.
                (rng.next_u32() as f64) < p * 4_294_967_296.0
            }
        }
    }

    /// §3.1: under a global rule, whether robot `i` of a team of `n` holds back its RGC:
    /// k·x_i < E(x), with x_j robot j's c_j (global-c) or rg_j (global-rg) and
    /// `counts(j)` = (c_j, rg_j), the counts every robot knows by broadcast.
    pub fn abstains(&self, i: usize, n: usize, counts: impl Fn(usize) -> (u64, u64)) -> bool {
        let (k, on_c) = match *self {
            Policy::GlobalC { k: K::Finite(k) } => (k, true),
            Policy::GlobalRg { k: K::Finite(k) } => (k, false),
            _ => return false,
        };
        let x = |j| {
            let (c, rg) = counts(j);
            (if on_c { c } else { rg }) as f64
        };
        let mean = (0..n).map(x).sum::<f64>() / n as f64;
        k * x(i) < mean
    }

    /// The text that names this policy in a trial's seed key. The thesis's rule keeps
    /// the key it had before other policies existed, so its trials keep their seeds.
    pub fn key(&self) -> String {
        match *self {
            Policy::NoSharing => "none".to_string(),
            Policy::Local { k } => format!("local;k={k}"),
            Policy::GlobalC { k } | Policy::GlobalRg { k } => format!("{};k={k}", self.name()),
            Policy::Probabilistic { k, tau } => format!("probabilistic;k={k};tau={tau}"),
        }
    }
}

/// §5.2: the probability that a responder helps, from `kc` = k·c[j][i] and its mean
/// E(c[j][·]): ½ + ½·x/(1 + |x|) with x = (kc − mean)/τ. It rises with k·c relative
/// to the mean, is ½ where the deterministic rule flips (so equal counts, and a fresh
/// team's all-zero counters, still help half the time: no robot is locked out for
/// ever), and tends to 1 and 0 far above and below. τ, in routes, sets how sharp the
/// rise is. Sen (1996) uses a logistic; this algebraic sigmoid has the same shape and
/// needs no `exp`, so decisions are identical on every platform.
pub fn help_probability(kc: f64, mean: f64, tau: f64) -> f64 {
    let x = (kc - mean) / tau;
    0.5 + 0.5 * x / (1.0 + x.abs())
}

/// §3.3.5: "If k·c_{2,1} < E(c_{2i}) then robot 2 ignores the RGC, otherwise it tries
/// to answer the RGC."
///
/// With k = ∞ a robot always answers, even a peer whose counter is 0 (∞·0 would be NaN
/// in floating point, so infinity is its own case). With all counters 0 no k refuses,
/// negative k included: 0 < 0 is false (docs/MODEL.md, "k = ∞ and negative k").
pub fn ignores(k: K, counters: &PeerCounters, j: usize, i: usize) -> bool {
    match k {
        K::Infinite => false,
        K::Finite(k) => k * counters.value(j, i) < counters.mean(j),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    /// The deterministic rules never draw; the generator is there for the signature.
    fn answers(p: Policy, c: &PeerCounters, j: usize, i: usize) -> bool {
        p.answers(c, j, i, &mut ChaCha8Rng::seed_from_u64(0))
    }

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
        // Only the word means infinity: an overflowing number is a mistake, not k = inf.
        for huge in ["1e400", "1e309", "-1e999"] {
            assert_eq!(
                huge.parse::<K>().unwrap_err().to_string(),
                format!("'{huge}' is beyond the range of a number (about 1.8e308): write 'inf' for k = inf")
            );
        }
        assert_eq!(k("1.7e308"), K::Finite(1.7e308));
        // Nor is a number too near 0 for k·c to keep its digits taken for another k.
        for tiny in ["1e-310", "-4e-320", "1e-400", "0.00001e-305"] {
            assert_eq!(
                tiny.parse::<K>().unwrap_err().to_string(),
                format!("'{tiny}' is nearer 0 than the smallest normal number (about 2.2e-308): write 0 for k = 0")
            );
        }
        assert_eq!(k("0e-400"), K::Finite(0.0));
        assert_eq!(k("-0.0"), K::Finite(0.0));
        assert_eq!(k("2.3e-308"), K::Finite(2.3e-308));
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
            assert!(!answers(local, &c, 0, i), "robot {i} priced itself out");
        }
        // Those who gave nothing are refused too; k = 1 would answer the givers.
        assert!(!answers(local, &c, 0, 9));
        let one = Policy::Local { k: K::Finite(1.0) };
        assert!(answers(one, &c, 0, 1));
        assert!(!answers(one, &c, 0, 9));
        // The largest number of free routes that avoids the effect is k·(P−1) = 7.
        let mut c7 = PeerCounters::new(15);
        for i in 1..=7 {
            c7.credit(0, i);
        }
        assert!(answers(local, &c7, 0, 1));
    }

    /// `--counter-prior X`: every counter, and so the mean, is X higher. At 0 the values
    /// are the plain counts, bit for bit. After the thesis's eight credits (§4.2.1) a
    /// peer never credited is refused at k = 1.1 with prior 0 (0 < 0.57) and answered
    /// with prior 10 (11 ≥ 10.57); but k·X < X for k < 1, so at k = 0.5 a prior ends the
    /// fresh team's "for free" period before it starts.
    #[test]
    fn counter_prior_shifts_every_counter() {
        let credited = |prior: f64| {
            let mut c = PeerCounters::with_prior(15, prior);
            for i in 1..=8 {
                c.credit(0, i);
            }
            c
        };
        let zero = credited(0.0);
        let plain = {
            let mut c = PeerCounters::new(15);
            for i in 1..=8 {
                c.credit(0, i);
            }
            c
        };
        assert_eq!(zero, plain);
        for i in 0..15 {
            assert_eq!(
                zero.value(0, i).to_bits(),
                f64::from(zero.get(0, i)).to_bits()
            );
        }
        assert_eq!(zero.mean(0).to_bits(), (8.0f64 / 14.0).to_bits());
        let ten = credited(10.0);
        assert_eq!(ten.value(0, 1), 11.0);
        assert_eq!(ten.value(0, 9), 10.0);
        assert!((ten.mean(0) - (10.0 + 8.0 / 14.0)).abs() < 1e-12);
        let one = Policy::Local { k: K::Finite(1.0) };
        assert!(!answers(one, &zero, 0, 9), "a non-giver is locked out at 0");
        assert!(
            !answers(one, &ten, 0, 9),
            "10 < 10.57: still below the mean"
        );
        let near = Policy::Local { k: K::Finite(1.1) };
        assert!(!answers(near, &zero, 0, 9), "1.1 x 0 < 0.57");
        assert!(answers(near, &ten, 0, 9), "1.1 x 10 = 11 clears 10.57");
        let half = Policy::Local { k: K::Finite(0.5) };
        assert!(answers(half, &PeerCounters::new(4), 0, 1), "0 < 0 is false");
        assert!(
            !answers(half, &PeerCounters::with_prior(4, 1.0), 0, 1),
            "0.5 < 1"
        );
        // The probabilistic rule sees the same values.
        let p = |c: &PeerCounters| help_probability(1.1 * c.value(0, 9), c.mean(0), 1.0);
        assert!(p(&ten) > 0.5 && p(&zero) < 0.5);
        // A one-robot team has no peers; its mean is the prior.
        assert_eq!(PeerCounters::with_prior(1, 2.0).mean(0), 2.0);
    }

    #[test]
    fn infinite_k_always_answers() {
        let mut c = PeerCounters::new(3);
        c.set(0, 1, 100);
        let inf = Policy::Local { k: K::Infinite };
        assert!(answers(inf, &c, 0, 2), "counter 0 against mean 50");
        assert!(answers(inf, &PeerCounters::new(3), 0, 1));
    }

    #[test]
    fn zero_and_negative_k_refuse_once_anything_was_received() {
        let zero = Policy::Local { k: K::Finite(0.0) };
        let neg = Policy::Local { k: K::Finite(-0.5) };
        let fresh = PeerCounters::new(4);
        // All counters 0: 0 < 0 is false, so even k = 0 and negative k answer: the
        // "for free" period of §4.2.1.
        assert!(answers(zero, &fresh, 0, 1));
        assert!(answers(neg, &fresh, 0, 1));
        let mut c = PeerCounters::new(4);
        c.credit(0, 1);
        assert!(!answers(zero, &c, 0, 1));
        assert!(!answers(zero, &c, 0, 2));
        assert!(!answers(neg, &c, 0, 1));
        // Robot 2 has received nothing, so it still answers everyone.
        assert!(answers(zero, &c, 2, 0));
    }

    #[test]
    fn equal_counters_are_not_below_average() {
        let mut c = PeerCounters::new(4);
        for i in 1..4 {
            c.set(0, i, 2);
        }
        let one = Policy::Local { k: K::Finite(1.0) };
        assert!(answers(one, &c, 0, 1), "k·c = mean is not below it");
        let less = Policy::Local { k: K::Finite(0.99) };
        assert!(!answers(less, &c, 0, 1));
    }

    #[test]
    fn no_sharing_never_answers() {
        assert!(!Policy::NoSharing.shares());
        assert!(!answers(Policy::NoSharing, &PeerCounters::new(2), 0, 1));
        assert_eq!(Policy::NoSharing.k(), None);
    }

    /// The running sums agree with the counters after any mix of credits and sets.
    #[test]
    fn sums_follow_the_counters() {
        let mut c = PeerCounters::new(4);
        c.credit(0, 1);
        c.credit(0, 2);
        c.set(0, 3, 7);
        c.set(0, 1, 0);
        c.credit(2, 0);
        for j in 0..4 {
            let direct: u64 = (0..4).map(|i| u64::from(c.get(j, i))).sum();
            assert_eq!(c.sum(j), direct, "robot {j}");
        }
        assert_eq!(c.sum(0), 8);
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

    #[test]
    fn help_probability_rises_with_the_counter() {
        assert_eq!(
            help_probability(0.0, 0.0, 1.0),
            0.5,
            "a fresh team: half the time"
        );
        assert_eq!(help_probability(3.0, 3.0, 1.0), 0.5, "equal to the mean");
        assert_eq!(help_probability(2.0, 1.0, 1.0), 0.75);
        assert_eq!(help_probability(0.0, 1.0, 1.0), 0.25);
        let ps: Vec<f64> = (0..20)
            .map(|c| help_probability(c as f64, 10.0, 2.0))
            .collect();
        assert!(ps.windows(2).all(|w| w[0] < w[1]));
        assert!(ps.iter().all(|&p| p > 0.0 && p < 1.0), "never locked out");
        // A larger tau flattens the rise.
        assert!(help_probability(12.0, 10.0, 4.0) < help_probability(12.0, 10.0, 1.0));
    }

    /// The probabilistic rule helps with the stated probability: the frequency over many
    /// decisions (fixed seed) is within 5 standard errors.
    #[test]
    fn probabilistic_frequency_matches_its_probability() {
        let mut c = PeerCounters::new(4);
        c.set(0, 1, 1);
        c.set(0, 2, 4);
        c.set(0, 3, 7); // mean 4
        let policy = Policy::Probabilistic {
            k: K::Finite(2.0),
            tau: 2.0,
        };
        let mut rng = ChaCha8Rng::seed_from_u64(11);
        let n = 40_000;
        for (requester, kc) in [(1usize, 2.0), (2, 8.0), (3, 14.0)] {
            let p = help_probability(kc, 4.0, 2.0);
            let helped = (0..n)
                .filter(|_| policy.answers(&c, 0, requester, &mut rng))
                .count();
            let f = helped as f64 / n as f64;
            let se = (p * (1.0 - p) / n as f64).sqrt();
            assert!(
                (f - p).abs() < 5.0 * se,
                "requester {requester}: {f} vs {p}"
            );
        }
    }

    #[test]
    fn probabilistic_edge_cases() {
        let fresh = PeerCounters::new(3);
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        // k = inf always helps and draws nothing, so it is plain sharing.
        let inf = Policy::Probabilistic {
            k: K::Infinite,
            tau: 1.0,
        };
        let mut untouched = rng.clone();
        assert!((0..100).all(|_| inf.answers(&fresh, 0, 1, &mut rng)));
        assert_eq!(rng.next_u32(), untouched.next_u32());
        // All-zero counters: about half, for any k, negative included.
        for k in [0.0, -1.0, 0.5] {
            let p = Policy::Probabilistic {
                k: K::Finite(k),
                tau: 1.0,
            };
            let helped = (0..10_000)
                .filter(|_| p.answers(&fresh, 0, 1, &mut rng))
                .count();
            assert!((4_700..5_300).contains(&helped), "k = {k}: {helped}");
        }
        for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            assert!(check_tau(bad).is_err(), "tau = {bad}");
        }
        assert_eq!(check_tau(0.25), Ok(0.25));
    }

    #[test]
    fn global_rules_abstain_below_k_times_the_team_mean() {
        // (c_j, rg_j) of a team of four.
        let mut team = [(0, 0); 4];
        let abstains = |p: Policy, team: &[(u64, u64)], i| p.abstains(i, team.len(), |j| team[j]);
        // No counts yet: nobody abstains, whatever k.
        for k in [-1.0, 0.0, 0.5, 4.0] {
            for p in [
                Policy::GlobalC { k: K::Finite(k) },
                Policy::GlobalRg { k: K::Finite(k) },
            ] {
                assert!(!abstains(p, &team, 0), "{p:?}");
            }
        }
        team = [(0, 5), (2, 0), (4, 0), (6, 3)]; // mean c 3, mean rg 2
        let c = |k: f64| Policy::GlobalC { k: K::Finite(k) };
        assert!(abstains(c(1.0), &team, 0) && abstains(c(1.0), &team, 1));
        assert!(!abstains(c(1.0), &team, 2), "4 is above the mean of 3");
        assert!(!abstains(c(1.5), &team, 1), "1.5 x 2 = 3 is not below 3");
        assert!(
            abstains(c(0.0), &team, 3),
            "k = 0: everyone, once the mean is positive"
        );
        assert!(abstains(c(-1.0), &team, 3));
        assert!(!abstains(Policy::GlobalC { k: K::Infinite }, &team, 0));
        let rg = |k: f64| Policy::GlobalRg { k: K::Finite(k) };
        assert!(abstains(rg(1.0), &team, 1) && !abstains(rg(1.0), &team, 0));
        assert!(!abstains(Policy::GlobalRg { k: K::Infinite }, &team, 1));
        // Under the global rules a request made is always answered.
        assert!(answers(c(0.5), &PeerCounters::new(4), 0, 1));
        // The local rules never abstain.
        assert!(!abstains(Policy::Local { k: K::Finite(0.0) }, &team, 1));
    }

    /// The names are what specs, trial files and flags say: they must not drift.
    #[test]
    fn names_and_parse_errors_are_exact() {
        let names: Vec<&str> = PolicyKind::ALL.iter().map(|p| p.name()).collect();
        assert_eq!(
            names,
            ["none", "local", "global-c", "global-rg", "probabilistic"]
        );
        for &kind in PolicyKind::ALL {
            assert_eq!(
                serde_json::to_string(&kind).unwrap(),
                format!("\"{}\"", kind.name())
            );
        }
        assert_eq!(
            "x".parse::<PolicyKind>().unwrap_err(),
            "'x' is not a policy: expected one of none, local, global-c, global-rg, probabilistic"
        );
        assert_eq!(
            (Credit::Own.name(), Credit::Overheard.name()),
            ("own", "overheard")
        );
        assert_eq!("own".parse::<Credit>(), Ok(Credit::Own));
        assert_eq!(
            "all".parse::<Credit>().unwrap_err(),
            "'all' is not a credit rule: expected 'own' or 'overheard'"
        );
    }

    #[test]
    fn policies_by_name() {
        let k = K::Finite(0.5);
        for &kind in PolicyKind::ALL {
            let p = Policy::new(kind.name().parse().unwrap(), k, 1.0);
            assert_eq!((p.kind(), p.name()), (kind, kind.name()));
            assert_eq!(p.k(), p.shares().then_some(k));
        }
        let e = "greedy".parse::<PolicyKind>().unwrap_err();
        assert!(e.contains("'greedy' is not a policy"), "{e}");
        assert_eq!(
            Policy::Local { k }.key(),
            "local;k=0.5",
            "the thesis's key is unchanged"
        );
        assert_eq!(Policy::GlobalRg { k }.key(), "global-rg;k=0.5");
        assert_eq!("overheard".parse::<Credit>(), Ok(Credit::Overheard));
        assert!("all".parse::<Credit>().is_err());
    }
}
