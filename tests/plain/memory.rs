//! §3.3.2 and §3.3.2.1, plainly: a robot's SAPs, the chunk it is learning, and every
//! route it ever stored, in one vector scanned from the start whenever it is asked
//! anything (docs/MODEL.md, "Memory", "Which route a robot follows", "Replies and
//! offers", "Relearned routes").

use std::collections::BTreeMap;

use cooplearn::model::robot::Action;
use cooplearn::model::testbed::{Cell, CueId};

/// §3.3.2: "an action taken ... paired with the resulting sensory input". The head of
/// a chunk is (null, cue): `action` is `None` there and nowhere else.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Sap {
    pub action: Option<Action>,
    pub sense: Cell,
}

impl Sap {
    /// §3.3.2.1: the head a chunk gets on reaching a cue.
    pub fn head(cue: CueId) -> Sap {
        Sap {
            action: None,
            sense: Cell::cue(cue),
        }
    }
}

/// The cue a chunk starts from, if its first SAP is a (null, cue) head.
pub fn head_of(saps: &[Sap]) -> Option<CueId> {
    match saps.first() {
        Some(Sap {
            action: None,
            sense,
        }) => sense.as_cue(),
        _ => None,
    }
}

/// A stored route: a chunk from a cue head to a different cue. `saps` is emptied when
/// the route is taken out of store to be relearned (§3.3.2), and the route keeps its
/// place, so a route's number is the order it was stored in.
#[derive(Clone, Debug)]
pub struct Route {
    pub saps: Vec<Sap>,
}

impl Route {
    pub fn in_store(&self) -> bool {
        !self.saps.is_empty()
    }

    pub fn head(&self) -> CueId {
        head_of(&self.saps).expect("a stored route has a head")
    }

    pub fn tail(&self) -> CueId {
        let last = self.saps.last().expect("a stored route has SAPs");
        last.sense.as_cue().expect("a stored route ends in a cue")
    }

    /// Its moves: the head is no move.
    pub fn len(&self) -> usize {
        self.saps.len() - 1
    }
}

/// What one recorded SAP did: the robot now faces `cue`, and completed route `learned`
/// (a number in [`Memory::routes`]) if the chunk it was learning became one.
pub enum Recorded {
    Stepped,
    AtCue { cue: CueId, learned: Option<usize> },
}

/// A robot's memory: the chunk it is learning, or the route it is replaying, and
/// every route it ever stored.
#[derive(Clone, Debug)]
pub struct Memory {
    pub routes: Vec<Route>,
    /// The chunk being learned (ignored while a route is replayed).
    pub chunk: Vec<Sap>,
    /// The route being replayed and the number of its SAP to recall next.
    pub replay: Option<(usize, usize)>,
    /// `mismatch: follow`: the rest of a route that mismatched, still recalled.
    pub guide: Vec<Sap>,
    /// M, the most SAPs a chunk holds, head included (§3.3.2.1).
    pub m: usize,
    pub follow_after_mismatch: bool,
    pub mismatches: u64,
    /// How often each rule here fired, so the tests can show what they exercised.
    pub hits: BTreeMap<&'static str, u64>,
}

impl Memory {
    pub fn new(m: usize, follow_after_mismatch: bool) -> Memory {
        Memory {
            routes: Vec::new(),
            // "A robot that starts facing a cue has not arrived there. Its first chunk
            // is empty and headless."
            chunk: Vec::new(),
            replay: None,
            guide: Vec::new(),
            m,
            follow_after_mismatch,
            mismatches: 0,
            hits: BTreeMap::new(),
        }
    }

    /// Stores a route; returns its number.
    pub fn store(&mut self, saps: Vec<Sap>) -> usize {
        self.routes.push(Route { saps });
        self.routes.len() - 1
    }

    /// The routes in store, with their numbers, oldest first.
    pub fn stored(&self) -> impl Iterator<Item = (usize, &Route)> {
        self.routes.iter().enumerate().filter(|(_, r)| r.in_store())
    }

    /// "Which route a robot follows": the shortest stored route from `from` to `to`, the
    /// earliest stored on ties.
    pub fn best_route(&self, from: CueId, to: CueId) -> Option<usize> {
        let mut best: Option<usize> = None;
        for (id, route) in self.stored() {
            if route.head() == from && route.tail() == to {
                let shorter = match best {
                    None => true,
                    Some(b) => route.len() < self.routes[b].len(),
                };
                if shorter {
                    best = Some(id);
                }
            }
        }
        best
    }

    /// §3.3.2: the action of the SAP being recalled; `None` (the null action, or no
    /// sequence to recall) means babble.
    pub fn recalled_action(&self) -> Option<Action> {
        match self.replay {
            Some((id, next)) => self.routes[id].saps[next].action,
            None => self.guide.first().and_then(|s| s.action),
        }
    }

    /// Start replaying route `id` from its second SAP: the robot faces its head.
    pub fn follow(&mut self, id: usize) {
        self.replay = Some((id, 1));
        self.guide.clear();
    }

    /// §3.3.2 and §3.3.2.1: the robot took `action` and now senses `sense`.
    pub fn record(&mut self, action: Action, sense: Cell) -> Recorded {
        if let Some((id, next)) = self.replay {
            let saps = &self.routes[id].saps;
            if saps[next].sense == sense {
                if next + 1 < saps.len() {
                    self.replay = Some((id, next + 1));
                    return Recorded::Stepped;
                }
                // The route's last SAP: the robot faces its tail, and learns on from
                // there, the tail at the head of a new chunk.
                let cue = sense.as_cue().expect("a route ends in a cue");
                self.replay = None;
                self.chunk = vec![Sap::head(cue)];
                return Recorded::AtCue { cue, learned: None };
            }
            // §3.3.2 novelty: the route is taken out of store; its SAPs before the
            // mismatch are kept and the new sense is stored after them.
            self.mismatches += 1;
            self.hit("replay mismatch");
            self.replay = None;
            let route = std::mem::take(&mut self.routes[id].saps);
            self.chunk = route[..next].to_vec();
            if self.follow_after_mismatch {
                self.guide = route[next + 1..].to_vec();
            }
        } else if !self.guide.is_empty() {
            // `mismatch: follow`: the guide's SAP just recalled is compared too.
            let recalled = self.guide.remove(0);
            if recalled.sense != sense {
                self.mismatches += 1;
                self.hit("guide mismatch");
            }
        }
        self.chunk.push(Sap {
            action: Some(action),
            sense,
        });
        if let Some(cue) = sense.as_cue() {
            // §3.3.2.1: a chunk headed by another cue is a route; a circular or
            // headless one is reset, with this cue at its head either way.
            let learned = match head_of(&self.chunk) {
                Some(h) if h != cue => Some(self.store(self.chunk.clone())),
                Some(_) => {
                    self.hit("circular chunk reset");
                    None
                }
                None => {
                    self.hit("headless chunk reset");
                    None
                }
            };
            self.chunk = vec![Sap::head(cue)];
            self.guide.clear();
            return Recorded::AtCue { cue, learned };
        }
        if self.chunk.len() >= self.m {
            // M SAPs without a cue: emptied, head and all.
            self.hit("chunk limit reset");
            self.chunk.clear();
            self.guide.clear();
        }
        Recorded::Stepped
    }

    /// §3.3.4.1: the offers for an RGC on `goal`: each distinct head of the stored
    /// routes ending in it, in the order of each head's oldest such route, with the
    /// length of its shortest. Goal generation reads the same heads (§3.3.3).
    pub fn offers(&self, goal: CueId) -> Vec<(CueId, usize)> {
        let mut out: Vec<(CueId, usize)> = Vec::new();
        for (_, route) in self.stored() {
            if route.tail() != goal {
                continue;
            }
            match out.iter_mut().find(|(h, _)| *h == route.head()) {
                Some((_, len)) => *len = (*len).min(route.len()),
                None => out.push((route.head(), route.len())),
            }
        }
        out
    }

    pub fn hit(&mut self, rule: &'static str) {
        *self.hits.entry(rule).or_default() += 1;
    }

    pub fn has_route_ending_in(&self, goal: CueId) -> bool {
        self.stored().any(|(_, r)| r.tail() == goal)
    }
}
