//! Shards: one part of a sweep's trials, for running a sweep across machines.

use std::fmt;
use std::str::FromStr;

use serde::{Deserialize, Serialize};

/// One part of a sweep split across machines: `--shard 2/4` runs the second quarter.
/// The unit at place i (in trial-major order, see [`units`](crate::experiments::units::units)) belongs to shard
/// `i mod count`, so shards get even shares.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Shard {
    /// 1-based.
    pub index: u32,
    pub count: u32,
}

impl Shard {
    /// Whether the unit at place `unit` in trial-major order is this shard's.
    pub fn holds(&self, unit: usize) -> bool {
        unit % self.count as usize == (self.index - 1) as usize
    }
}

impl fmt::Display for Shard {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

impl FromStr for Shard {
    type Err = String;

    fn from_str(s: &str) -> Result<Shard, String> {
        let bad = || format!("'{s}' is not a shard: expected I/N with 1 <= I <= N, such as 1/4");
        let (i, n) = s.split_once('/').ok_or_else(bad)?;
        let index: u32 = i.trim().parse().map_err(|_| bad())?;
        let count: u32 = n.trim().parse().map_err(|_| bad())?;
        if count == 0 || index == 0 || index > count {
            return Err(bad());
        }
        Ok(Shard { index, count })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shards_parse_and_split_evenly() {
        let s: Shard = "2/4".parse().unwrap();
        assert_eq!(s, Shard { index: 2, count: 4 });
        for bad in ["0/4", "5/4", "1/0", "a/b", "3", "1/2/3", ""] {
            let e = bad.parse::<Shard>().unwrap_err();
            assert!(e.contains("is not a shard"), "{e}");
        }
        let held: Vec<usize> = (0..10).filter(|&i| s.holds(i)).collect();
        assert_eq!(held, vec![1, 5, 9]);
        // Every unit is in exactly one shard.
        for i in 0..100 {
            let n = (1..=4)
                .filter(|&k| Shard { index: k, count: 4 }.holds(i))
                .count();
            assert_eq!(n, 1);
        }
    }
}
