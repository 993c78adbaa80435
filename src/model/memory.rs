//! A robot's sequence memory (§3.3.2, §3.3.2.1): sensory-action pairs in chunks, recalled one by one, relearned on novelty, stored as routes between cues.

use serde::Serialize;

use crate::model::robot::Action;
use crate::model::testbed::{Cell, CueId};

/// §3.3.2: a sensory-action pair, "an action taken ... paired with the resulting sensory
/// input of the space in front of it". A `None` action is the thesis's null action; only a
/// chunk's head has one. The null sense of an empty SAP is never stored: an empty SAP is a
/// place the chunk has not yet learned, so it is represented by the chunk being shorter
/// (following past a chunk's end is exactly "following empty SAPs": babbling).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Sap {
    pub action: Option<Action>,
    pub sense: Cell,
}

impl Sap {
    /// §3.3.2.1: the head a chunk gets on reaching a cue, (null action, cue).
    pub fn head(cue: CueId) -> Sap {
        Sap {
            action: None,
            sense: Cell::cue(cue),
        }
    }
}

/// How a robot came by a stored chunk.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Origin {
    /// Learned by the robot's own babbling from a cue (§4.1 "learned by experience").
    Experience,
    /// Received from another robot as an SAS (§3.3.4.1).
    Received,
    /// A stored chunk whose replay met a mismatch and was finished by babbling (§3.3.2).
    /// It counts as learned by experience: the stored route is the robot's own new
    /// version (docs/MODEL.md, "Relearned routes").
    Relearned,
}

/// §3.3.2.1: a chunk, a sequence of SAPs. A stored chunk is a route: its head is
/// (null, cue) and its last SAP (the "tail") senses another cue.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Chunk {
    saps: Vec<Sap>,
    origin: Origin,
}

impl Chunk {
    /// Empties this chunk, keeping its buffer, and heads it (null, cue): a chunk learned
    /// by experience from `cue` on.
    fn start_at(&mut self, cue: CueId) {
        self.saps.clear();
        self.saps.push(Sap::head(cue));
        self.origin = Origin::Experience;
    }

    /// A route built from its parts (for tests, benchmarks and scripted scenarios).
    pub fn route(head: CueId, steps: &[(Action, Cell)], origin: Origin) -> Chunk {
        let mut saps = vec![Sap::head(head)];
        saps.extend(steps.iter().map(|&(a, s)| Sap {
            action: Some(a),
            sense: s,
        }));
        let chunk = Chunk { saps, origin };
        debug_assert!(chunk.tail().is_some(), "a route ends in a cue");
        chunk
    }

    /// The cue this chunk starts from, if its first SAP is a (null, cue) head.
    pub fn head(&self) -> Option<CueId> {
        match self.saps.first() {
            Some(Sap {
                action: None,
                sense,
            }) => sense.as_cue(),
            _ => None,
        }
    }

    /// The cue this chunk ends in, if it has more than its head and ends facing a cue.
    pub fn tail(&self) -> Option<CueId> {
        match self.saps.as_slice() {
            [_, .., last] => last.sense.as_cue(),
            _ => None,
        }
    }

    pub fn saps(&self) -> &[Sap] {
        &self.saps
    }

    /// The number of actions in the route (the head is not an action).
    pub fn len(&self) -> usize {
        self.saps.len() - usize::from(self.head().is_some())
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    pub fn origin(&self) -> Origin {
        self.origin
    }

    /// Replaces the action of each SAP after the head for which `draw` gives one, its
    /// sense kept: the route a damaged memory gives (§5.2, docs/MODEL.md "Faults").
    pub fn garble(&mut self, mut draw: impl FnMut() -> Option<Action>) {
        for sap in self.saps.iter_mut().skip(1) {
            if let Some(a) = draw() {
                sap.action = Some(a);
            }
        }
    }

    /// The same route as another robot stores it on receipt.
    pub fn received(&self) -> Chunk {
        Chunk {
            saps: self.saps.clone(),
            origin: Origin::Received,
        }
    }
}

model_option! {
    /// What a robot replaying a route does after a mismatch (the `--mismatch` option;
    /// §3.3.2 gives a general rule and a worked example that differ; docs/MODEL.md,
    /// "Options of the robot and the set-up", `mismatch`).
    Mismatch, "a mismatch rule", not_a_mismatch {
        /// "It will thus start relearning, ignoring all stored actions from this point -
        /// but keeping the earlier actions in the sequence - and just motor babbling."
        Babble,
        /// The worked example: it relearns the mismatched SAP and goes on recalling the
        /// stored actions after it ("It will then turn left and be facing [A,red]").
        Follow,
    }
}

/// Names a stored chunk within one robot's memory.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct ChunkId(pub u32);

/// What recording one SAP did to the memory.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Recorded {
    /// Nothing beyond storing or matching the SAP.
    Stepped,
    /// §3.3.2.1: the chunk reached M SAPs without a cue and was emptied.
    Reset,
    /// The robot now faces a cue. `learned` is the route this completed, if it completed
    /// one; `replayed` tells whether it got here by replaying a stored route to its end.
    AtCue {
        cue: CueId,
        learned: Option<ChunkId>,
        replayed: bool,
    },
}

/// The routes one robot has stored between one pair of cues, (head, tail): the index
/// behind [`Memory::best_route`], the route to the first goal and the offers. A robot
/// keeps one for each pair it has ever stored a route for, not one for every pair of
/// the testbed: a thesis mission's robot uses a few dozen of its testbed's 3,600 (10,816
/// on kirke1998-x4), and a table of them all cost more to build and drop than the
/// lookups it saved (docs/PERFORMANCE.md).
#[derive(Clone, Debug)]
struct Pair {
    tail: CueId,
    /// Its routes in id order (oldest first), each with its length.
    routes: Vec<(ChunkId, usize)>,
    /// The route [`Memory::best_route`] takes, (length, id): the shortest, the oldest on
    /// ties; `None` while the pair has no route (a pair emptied by relearning keeps its
    /// place).
    best: Option<(usize, ChunkId)>,
}

/// A head that has routes to a tail, as [`Memory::heads_by_tail`] lists it for the tail:
/// with its oldest such route, which places it in the list, and the length of its
/// shortest, which is the offer it makes (kept here so that answering an RGC reads one
/// short list and not the pairs).
#[derive(Clone, Copy, Debug)]
struct Head {
    head: CueId,
    oldest: ChunkId,
    best_len: usize,
}

impl Pair {
    /// The best of its routes, found by scanning them (after the best was taken out).
    fn rescan(&mut self) {
        self.best = self.routes.iter().map(|&(id, len)| (len, id)).min();
    }
}

/// A robot's sequence memory: its stored routes, indexed by head and tail cue, and the
/// sequence it is following now (§3.3.2: "a robot will *always* be following a
/// sequence"): the chunk it is learning into, or, when `replay` is set, a stored route.
#[derive(Clone, Debug)]
pub struct Memory {
    /// Stored routes by [`ChunkId`]. A route taken out for relearning leaves an empty
    /// slot, so ids stay stable.
    chunks: Vec<Chunk>,
    by_head: Vec<Vec<ChunkId>>,
    by_tail: Vec<Vec<ChunkId>>,
    /// For each head cue, the pairs from it that have ever held a route, in the order
    /// they were first stored: kept up to date as routes are stored and taken out, so a
    /// robot heading for a root does not scan every route from its cue at every step (a
    /// long mission stores tens of thousands), and [`Memory::route_to_first_goal`] looks
    /// only at the tails this head has routes to.
    pairs: Vec<Vec<Pair>>,
    /// For each tail cue, the distinct heads of the routes ending in it, in the order of
    /// each head's oldest such route: goal generation's heads without the repeats, and
    /// the offers.
    heads_by_tail: Vec<Vec<Head>>,
    /// The chunk being learned into, unless `replay` is set. It keeps its buffer for the
    /// whole mission (emptied, never dropped), so learning does not allocate: only a
    /// route that is stored gets a buffer of its own, of its exact length.
    working: Chunk,
    /// The stored route being replayed and the index of its SAP to recall next.
    replay: Option<(ChunkId, usize)>,
    /// M, the most SAPs a chunk may hold, head included (§3.3.2.1).
    limit: usize,
    /// SAPs compared against a recalled sense that did not match (§3.3.2 novelty).
    mismatches: u64,
    /// What the robot does after a mismatch.
    after_mismatch: Mismatch,
    /// Under [`Mismatch::Follow`], while relearning: the rest of the route that
    /// mismatched, still recalled, and the index of its SAP to recall next. Empty
    /// otherwise (and always under [`Mismatch::Babble`]).
    guide: Vec<Sap>,
    guide_next: usize,
}

impl Memory {
    /// An empty memory for a testbed with `cues` cues and chunk limit `limit` (M ≥ 2: a
    /// head and one move).
    pub fn new(cues: usize, limit: usize) -> Memory {
        assert!(limit >= 2, "a chunk needs room for a head and one move");
        Memory {
            chunks: Vec::new(),
            by_head: vec![Vec::new(); cues],
            by_tail: vec![Vec::new(); cues],
            pairs: vec![Vec::new(); cues],
            heads_by_tail: vec![Vec::new(); cues],
            working: Chunk {
                saps: Vec::with_capacity(limit.min(256)),
                origin: Origin::Experience,
            },
            replay: None,
            limit,
            mismatches: 0,
            after_mismatch: Mismatch::Babble,
            guide: Vec::new(),
            guide_next: 0,
        }
    }

    /// This memory with the rule `after` for what follows a mismatch.
    pub fn with_mismatch(mut self, after: Mismatch) -> Memory {
        self.after_mismatch = after;
        self
    }

    pub fn chunk(&self, id: ChunkId) -> &Chunk {
        &self.chunks[id.0 as usize]
    }

    /// All stored routes, oldest first.
    pub fn routes(&self) -> impl Iterator<Item = (ChunkId, &Chunk)> {
        self.chunks
            .iter()
            .enumerate()
            .filter(|(_, c)| !c.saps.is_empty())
            .map(|(i, c)| (ChunkId(i as u32), c))
    }

    /// Stored routes ending in `cue`, oldest first.
    pub fn ending_in(&self, cue: CueId) -> &[ChunkId] {
        &self.by_tail[cue.index()]
    }

    /// Stored routes starting at `cue`, oldest first: the full scan the tests hold the
    /// route index to.
    #[cfg(test)]
    fn starting_at(&self, cue: CueId) -> &[ChunkId] {
        &self.by_head[cue.index()]
    }

    pub fn mismatches(&self) -> u64 {
        self.mismatches
    }

    /// The chunk being learned into, when not replaying.
    pub fn working(&self) -> Option<&Chunk> {
        self.replay.is_none().then_some(&self.working)
    }

    /// The stored route being replayed and the index of the SAP to recall next.
    pub fn replaying(&self) -> Option<(ChunkId, usize)> {
        self.replay
    }

    /// Stores a complete route and indexes it by head and tail.
    pub fn store(&mut self, chunk: Chunk) -> ChunkId {
        let (Some(head), Some(tail)) = (chunk.head(), chunk.tail()) else {
            panic!("only routes from cue to cue are stored");
        };
        let id = ChunkId(self.chunks.len() as u32);
        self.by_head[head.index()].push(id);
        self.by_tail[tail.index()].push(id);
        let len = chunk.len();
        let from = &mut self.pairs[head.index()];
        let pair = match from.iter().position(|p| p.tail == tail) {
            Some(slot) => &mut from[slot],
            None => {
                from.push(Pair {
                    tail,
                    routes: Vec::new(),
                    best: None,
                });
                from.last_mut().expect("just pushed")
            }
        };
        pair.routes.push((id, len));
        let heads = &mut self.heads_by_tail[tail.index()];
        if pair.routes.len() == 1 {
            pair.best = Some((len, id));
            heads.push(Head {
                head,
                oldest: id,
                best_len: len,
            });
        } else if pair.best.is_some_and(|(best, _)| len < best) {
            // A new route is the newest, so it is best only if strictly shorter.
            pair.best = Some((len, id));
            let listed = heads.iter_mut().find(|h| h.head == head);
            listed.expect("a head with routes is listed").best_len = len;
        }
        self.chunks.push(chunk);
        id
    }

    /// The routes from `head` to `tail`, if this memory ever stored one.
    fn pair(&self, head: CueId, tail: CueId) -> Option<&Pair> {
        self.pairs[head.index()].iter().find(|p| p.tail == tail)
    }

    /// The distinct heads of the routes ending in `cue`, in the order of each head's
    /// oldest such route (the order of [`Memory::ending_in`] with repeats left out).
    pub fn heads_ending_in(&self, cue: CueId) -> impl Iterator<Item = CueId> + '_ {
        self.heads_by_tail[cue.index()].iter().map(|h| h.head)
    }

    /// Takes a stored route out of memory and its indexes (to relearn it).
    fn take(&mut self, id: ChunkId) -> Chunk {
        let chunk = std::mem::replace(
            &mut self.chunks[id.0 as usize],
            Chunk {
                saps: Vec::new(),
                origin: Origin::Experience,
            },
        );
        let (head, tail) = (chunk.head().unwrap(), chunk.tail().unwrap());
        // Every list is in id order (routes are pushed as stored).
        for list in [
            &mut self.by_head[head.index()],
            &mut self.by_tail[tail.index()],
        ] {
            if let Ok(i) = list.binary_search(&id) {
                list.remove(i);
            }
        }
        let pair = self.pairs[head.index()]
            .iter_mut()
            .find(|p| p.tail == tail)
            .expect("a stored route has its pair");
        if let Ok(i) = pair.routes.binary_search_by_key(&id, |&(r, _)| r) {
            pair.routes.remove(i);
        }
        if pair.best.is_some_and(|(_, best)| best == id) {
            pair.rescan();
        }
        let heads = &mut self.heads_by_tail[tail.index()];
        let at = heads
            .iter()
            .position(|h| h.head == head)
            .expect("a head with routes is listed");
        match (pair.routes.first(), pair.best) {
            (Some(&(next, _)), Some((best_len, _))) => {
                heads[at].best_len = best_len;
                // The head keeps its place among the tail's heads unless this was its
                // oldest route: then it moves to the place of its next oldest.
                if heads[at].oldest == id {
                    heads.remove(at);
                    let to = heads.partition_point(|h| h.oldest < next);
                    heads.insert(
                        to,
                        Head {
                            head,
                            oldest: next,
                            best_len,
                        },
                    );
                }
            }
            // Its last route to the tail: the head goes.
            _ => {
                heads.remove(at);
            }
        }
        chunk
    }

    /// The best of `candidates` by (key, length), earliest stored on ties: the scan the
    /// kept indexes replace, which the tests compare them with.
    #[cfg(test)]
    fn shortest<K: Ord>(
        &self,
        candidates: &[ChunkId],
        mut key: impl FnMut(&Chunk) -> Option<K>,
    ) -> Option<ChunkId> {
        candidates
            .iter()
            .filter_map(|&id| {
                let c = self.chunk(id);
                key(c).map(|k| (k, c.len(), id))
            })
            .min()
            .map(|(_, _, id)| id)
    }

    /// The route to follow from `from` to `to`: the shortest stored one, the earliest
    /// stored on ties (docs/MODEL.md, "Which route a robot follows").
    pub fn best_route(&self, from: CueId, to: CueId) -> Option<ChunkId> {
        self.pair(from, to)?.best.map(|(_, id)| id)
    }

    /// §3.3.3: at cue `from`, try the goals in order for a route from here: the route to
    /// the earliest goal in the list that has one (the shortest such route, then the
    /// earliest stored). `rank` gives a cue's place in the goal list, `None` if no goal.
    pub fn route_to_first_goal(
        &self,
        from: CueId,
        rank: impl Fn(CueId) -> Option<u32>,
    ) -> Option<ChunkId> {
        // The best route of each (from, goal) pair, the earliest goal's winning: what
        // scanning every route from `from` by (rank, length, age) would pick.
        self.pairs[from.index()]
            .iter()
            .filter_map(|p| {
                let r = rank(p.tail)?;
                let (len, id) = p.best?;
                Some((r, len, id))
            })
            .min()
            .map(|(_, _, id)| id)
    }

    /// §3.3.4.1: the offers this memory makes for an RGC on `goal`, one per distinct head
    /// cue with the length of the shortest route from it: the rRGCs (R, r, Q, q_i).
    pub fn offers(&self, goal: CueId, out: &mut Vec<(CueId, usize)>) {
        out.clear();
        out.extend(
            self.heads_by_tail[goal.index()]
                .iter()
                .map(|h| (h.head, h.best_len)),
        );
    }

    /// §3.3.2: the action the SAP being recalled holds; `None` is the null action, on
    /// which the robot babbles (draws an action from the §3.3.1 distribution).
    #[inline]
    pub fn recalled_action(&self) -> Option<Action> {
        match self.replay {
            Some((id, next)) => self.chunks[id.0 as usize].saps[next].action,
            None => self.guide.get(self.guide_next).and_then(|sap| sap.action),
        }
    }

    /// §3.3.3: start following stored route `id` from its second SAP (the robot is
    /// facing its head). The chunk being learned, which holds only that head, is set
    /// aside: learning starts afresh where the replay ends.
    pub fn follow(&mut self, id: ChunkId) {
        debug_assert!(!self.chunk(id).is_empty());
        self.replay = Some((id, 1));
        self.guide.clear();
    }

    /// Records the outcome of the action just taken: `sense` is what the robot now
    /// faces. This is where §3.3.2 and §3.3.2.1 happen:
    ///
    /// - replaying, a matching sense moves on to the next SAP; a mismatch is novelty:
    ///   the route is taken out of store, the SAPs before the mismatch are kept, the new
    ///   sense is stored, and from here on the robot babbles into it ("relearning"), or
    ///   under [`Mismatch::Follow`] goes on recalling the rest of it ([`Memory::relearn`]);
    /// - learning, the SAP (action, sense) is stored;
    /// - on facing a cue the chunk ends: a chunk with a different cue at its head is a
    ///   route and is stored; a circular chunk (A→A) or a chunk without a cue head is
    ///   reset with the cue at its head; either way learning goes on from its second SAP;
    /// - a chunk that holds M SAPs and has not reached a cue is emptied, head and all,
    ///   and learning goes on from where the robot is, storing from the chunk's start.
    ///
    /// Almost every step is one of two: a replayed SAP that matches and is not the
    /// route's last, or a learned SAP that is neither a cue nor the M-th. Those two are
    /// handled here, inlined into the mission's step; everything else (an arrival, a
    /// mismatch, a reset, the guide) is [`Memory::record_rest`], out of line, so the
    /// step loop carries none of its code (docs/PERFORMANCE.md).
    #[inline(always)]
    pub fn record(&mut self, action: Action, sense: Cell) -> Recorded {
        match self.replay {
            Some((id, next)) => {
                let saps = &self.chunks[id.0 as usize].saps;
                if next + 1 < saps.len() && saps[next].sense == sense {
                    self.replay = Some((id, next + 1));
                    return Recorded::Stepped;
                }
            }
            None => {
                let working = &mut self.working;
                if self.guide.is_empty()
                    && sense.as_cue().is_none()
                    && working.saps.len() + 1 < self.limit
                {
                    working.saps.push(Sap {
                        action: Some(action),
                        sense,
                    });
                    return Recorded::Stepped;
                }
            }
        }
        self.record_rest(action, sense)
    }

    /// [`Memory::record`] for the steps that end a replay, a chunk or a guide, or meet
    /// a mismatch: the same rules, in full.
    #[inline(never)]
    fn record_rest(&mut self, action: Action, sense: Cell) -> Recorded {
        if let Some((id, next)) = self.replay {
            let route = &self.chunks[id.0 as usize];
            if route.saps[next].sense == sense {
                if next + 1 < route.saps.len() {
                    self.replay = Some((id, next + 1));
                    return Recorded::Stepped;
                }
                let cue = sense.as_cue().expect("a stored route ends in a cue");
                self.replay = None;
                self.working.start_at(cue);
                return Recorded::AtCue {
                    cue,
                    learned: None,
                    replayed: true,
                };
            }
            self.relearn(id, next);
        } else if !self.guide.is_empty() {
            self.follow_guide(sense);
        }
        let working = &mut self.working;
        working.saps.push(Sap {
            action: Some(action),
            sense,
        });
        if let Some(cue) = sense.as_cue() {
            let learned = match working.head() {
                Some(h) if h != cue => {
                    // A copy of exactly its length goes to store; the buffer stays.
                    let route = working.clone();
                    Some(self.store(route))
                }
                // Circular (A→A) or headless: reset with the cue at the head.
                _ => None,
            };
            self.working.start_at(cue);
            self.guide.clear();
            return Recorded::AtCue {
                cue,
                learned,
                replayed: false,
            };
        }
        if working.saps.len() >= self.limit {
            working.saps.clear();
            working.origin = Origin::Experience;
            self.guide.clear();
            return Recorded::Reset;
        }
        Recorded::Stepped
    }

    /// §3.3.2: replaying route `id`, the SAP at `next` met a mismatch: "the SAS is no
    /// longer valid". The route is taken out of store and relearned: the SAPs before the
    /// mismatch are kept and the new sense will be stored. What comes after is the
    /// reading's: under [`Mismatch::Babble`] ("ignoring all stored actions from this
    /// point ... and just motor babbling") nothing more is recalled; under
    /// [`Mismatch::Follow`] (the worked example, "It will then turn left and be facing
    /// [A,red]") the rest of the route is still recalled, as the guide.
    fn relearn(&mut self, id: ChunkId, next: usize) {
        self.mismatches += 1;
        self.replay = None;
        let route = self.take(id);
        self.working.saps.clear();
        self.working.saps.extend_from_slice(&route.saps[..next]);
        self.working.origin = Origin::Relearned;
        if self.after_mismatch == Mismatch::Follow {
            self.guide.clear();
            self.guide.extend_from_slice(&route.saps[next + 1..]);
            self.guide_next = 0;
        }
    }

    /// §3.3.2 under [`Mismatch::Follow`]: the guide's SAP just recalled is compared with
    /// what the robot now senses, a mismatch counted and relearned like the first (the
    /// SAP stored is what was sensed); past the guide's end the robot babbles.
    fn follow_guide(&mut self, sense: Cell) {
        if self.guide[self.guide_next].sense != sense {
            self.mismatches += 1;
        }
        self.guide_next += 1;
        if self.guide_next == self.guide.len() {
            self.guide.clear();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use Action::*;

    const A: CueId = CueId(0);
    const B: CueId = CueId(1);
    const C: CueId = CueId(2);

    fn cue(c: CueId) -> Cell {
        Cell::cue(c)
    }

    /// The indexes kept beside the lists give what scanning the lists gives (a pair's
    /// best route, the route to the first goal, the offers, a tail's heads in order of
    /// their oldest route), through any sequence of routes stored and taken out (for
    /// relearning).
    #[test]
    fn the_kept_indexes_agree_with_scanning_the_lists() {
        use rand::{RngExt, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        let cues = [A, B, C, CueId(3)];
        let mut m = Memory::new(4, 10);
        for round in 0..400 {
            if round % 5 == 4 {
                let live: Vec<ChunkId> = m.routes().map(|(id, _)| id).collect();
                if !live.is_empty() {
                    m.take(live[rng.random_range(0..live.len())]);
                }
            } else {
                let (h, t) = (cues[rng.random_range(0..4)], cues[rng.random_range(0..4)]);
                let steps: Vec<(Action, Cell)> = (0..rng.random_range(0..4))
                    .map(|_| (Forward, Cell::FREE))
                    .chain([(Forward, cue(t))])
                    .collect();
                m.store(Chunk::route(h, &steps, Origin::Experience));
            }
            for &h in &cues {
                for &t in &cues {
                    let scanned =
                        m.shortest(m.starting_at(h), |c| (c.tail() == Some(t)).then_some(()));
                    assert_eq!(m.best_route(h, t), scanned, "round {round}: {h:?} to {t:?}");
                }
                let mut heads: Vec<CueId> = Vec::new();
                for &id in m.ending_in(h) {
                    let head = m.chunk(id).head().unwrap();
                    if !heads.contains(&head) {
                        heads.push(head);
                    }
                }
                let rank = |c: CueId| (c != h).then_some(3 - c.0 as u32);
                let scanned = m.shortest(m.starting_at(h), |c| c.tail().and_then(rank));
                assert_eq!(
                    m.route_to_first_goal(h, rank),
                    scanned,
                    "round {round}: goals from {h:?}"
                );
                let mut offers = Vec::new();
                m.offers(h, &mut offers);
                let mut scanned: Vec<(CueId, usize)> = Vec::new();
                for &id in m.ending_in(h) {
                    let c = m.chunk(id);
                    match scanned.iter_mut().find(|(x, _)| Some(*x) == c.head()) {
                        Some((_, len)) => *len = (*len).min(c.len()),
                        None => scanned.push((c.head().unwrap(), c.len())),
                    }
                }
                assert_eq!(offers, scanned, "round {round}: offers for {h:?}");
                let kept: Vec<CueId> = m.heads_ending_in(h).collect();
                assert_eq!(kept, heads, "round {round}: heads ending in {h:?}");
            }
        }
    }

    /// Reaching a cue while learning: a headless chunk is reset with the cue at its head.
    #[test]
    fn first_cue_heads_the_chunk() {
        let mut m = Memory::new(3, 10);
        assert_eq!(m.record(Forward, Cell::FREE), Recorded::Stepped);
        let r = m.record(Forward, cue(A));
        assert_eq!(
            r,
            Recorded::AtCue {
                cue: A,
                learned: None,
                replayed: false
            }
        );
        assert_eq!(m.working().unwrap().saps(), &[Sap::head(A)]);
        assert_eq!(m.routes().count(), 0);
    }

    /// §3.3.2.1: from A, babbling until B stores the chunk A→B, then a new chunk headed B.
    #[test]
    fn reaching_a_second_cue_stores_a_route() {
        let mut m = Memory::new(3, 10);
        m.record(Forward, cue(A));
        m.record(Right, Cell::FREE);
        m.record(Forward, Cell::OBSTACLE);
        let Recorded::AtCue {
            cue: got,
            learned: Some(id),
            ..
        } = m.record(Left, cue(B))
        else {
            panic!("expected a learned route")
        };
        assert_eq!(got, B);
        let route = m.chunk(id);
        assert_eq!(
            (route.head(), route.tail(), route.len()),
            (Some(A), Some(B), 3)
        );
        assert_eq!(route.origin(), Origin::Experience);
        assert_eq!(m.ending_in(B), &[id]);
        assert_eq!(m.starting_at(A), &[id]);
        assert_eq!(m.working().unwrap().saps(), &[Sap::head(B)]);
    }

    /// §3.3.2.1: a circular chunk A→A is reset with head (null, A).
    #[test]
    fn circular_chunk_is_reset() {
        let mut m = Memory::new(3, 10);
        m.record(Forward, cue(A));
        m.record(Right, Cell::FREE);
        let r = m.record(Left, cue(A));
        assert_eq!(
            r,
            Recorded::AtCue {
                cue: A,
                learned: None,
                replayed: false
            }
        );
        assert_eq!(m.routes().count(), 0);
        assert_eq!(m.working().unwrap().saps(), &[Sap::head(A)]);
    }

    /// §3.3.2.1: after M SAPs without a cue the chunk is emptied, head and all; a cue
    /// reached afterwards heads a fresh chunk, and no route is stored.
    #[test]
    fn chunk_limit_resets() {
        let m_limit = 4;
        let mut m = Memory::new(3, m_limit);
        m.record(Forward, cue(A)); // head (null, A)
        m.record(Forward, Cell::FREE);
        m.record(Forward, Cell::FREE);
        assert_eq!(m.record(Forward, Cell::FREE), Recorded::Reset); // 4 SAPs
        assert!(m.working().unwrap().saps().is_empty());
        m.record(Forward, Cell::FREE);
        let r = m.record(Forward, cue(B));
        assert_eq!(
            r,
            Recorded::AtCue {
                cue: B,
                learned: None,
                replayed: false
            }
        );
        assert_eq!(m.routes().count(), 0);
    }

    /// A route of exactly M SAPs (head plus M−1 moves) still fits.
    #[test]
    fn route_of_m_saps_fits() {
        let mut m = Memory::new(3, 4);
        m.record(Forward, cue(A));
        m.record(Forward, Cell::FREE);
        m.record(Forward, Cell::FREE);
        let r = m.record(Forward, cue(B));
        assert!(matches!(
            r,
            Recorded::AtCue {
                learned: Some(_),
                ..
            }
        ));
    }

    /// §3.3.2's worked example: following (forward,0),(right,0),(forward,1),(left,[A,red])
    /// after the obstacle has been removed. The robot relearns (forward,1) as (forward,0),
    /// then — now babbling, since relearning ignores the stored actions from the
    /// mismatch on — stores what it does next.
    #[test]
    fn thesis_example_relearns_a_removed_obstacle() {
        let mut m = Memory::new(3, 20);
        let id = m.store(Chunk::route(
            C,
            &[
                (Forward, Cell::FREE),
                (Right, Cell::FREE),
                (Forward, Cell::OBSTACLE),
                (Left, cue(A)),
            ],
            Origin::Experience,
        ));
        m.follow(id);
        assert_eq!(m.recalled_action(), Some(Forward));
        assert_eq!(m.record(Forward, Cell::FREE), Recorded::Stepped);
        assert_eq!(m.recalled_action(), Some(Right));
        assert_eq!(m.record(Right, Cell::FREE), Recorded::Stepped);
        assert_eq!(m.recalled_action(), Some(Forward));
        // The obstacle is gone: a mismatch.
        assert_eq!(m.record(Forward, Cell::FREE), Recorded::Stepped);
        assert_eq!(m.mismatches(), 1);
        // The route is out of store while it is relearned; the earlier SAPs are kept and
        // the new sense replaces the old.
        assert!(m.ending_in(A).is_empty());
        let w = m.working().unwrap();
        assert_eq!(
            w.saps(),
            &[
                Sap::head(C),
                Sap {
                    action: Some(Forward),
                    sense: Cell::FREE
                },
                Sap {
                    action: Some(Right),
                    sense: Cell::FREE
                },
                Sap {
                    action: Some(Forward),
                    sense: Cell::FREE
                },
            ]
        );
        // From here the robot babbles: no recalled action.
        assert_eq!(m.recalled_action(), None);
        let r = m.record(Left, cue(A));
        let Recorded::AtCue {
            learned: Some(new), ..
        } = r
        else {
            panic!("relearned route stored")
        };
        let route = m.chunk(new);
        assert_eq!(
            (route.head(), route.tail(), route.len()),
            (Some(C), Some(A), 4)
        );
        assert_eq!(route.saps()[3].sense, Cell::FREE);
        assert_eq!(route.origin(), Origin::Relearned);
        assert_eq!(m.ending_in(A), &[new]);
    }

    /// The worked example's route C→A: (forward,0), (right,0), (forward,1), (left,[A,red]).
    fn worked_example(m: &mut Memory) -> ChunkId {
        m.store(Chunk::route(
            C,
            &[
                (Forward, Cell::FREE),
                (Right, Cell::FREE),
                (Forward, Cell::OBSTACLE),
                (Left, cue(A)),
            ],
            Origin::Experience,
        ))
    }

    /// §3.3.2's worked example under `--mismatch follow`: after relearning (forward,1)
    /// as (forward,0) the robot recalls the stored left turn ("It will then turn left
    /// and be facing [A,red]") where `babble` recalls nothing; the route it stores is
    /// the relearned one.
    #[test]
    fn follow_recalls_the_actions_after_a_mismatch() {
        let mut babble = Memory::new(3, 20);
        let mut follow = Memory::new(3, 20).with_mismatch(Mismatch::Follow);
        for m in [&mut babble, &mut follow] {
            let id = worked_example(m);
            m.follow(id);
            m.record(Forward, Cell::FREE);
            m.record(Right, Cell::FREE);
            assert_eq!(
                m.record(Forward, Cell::FREE),
                Recorded::Stepped,
                "the mismatch"
            );
            assert_eq!(m.mismatches(), 1);
            assert!(m.ending_in(A).is_empty(), "out of store while relearned");
        }
        assert_eq!(babble.recalled_action(), None);
        assert_eq!(follow.recalled_action(), Some(Left));
        let Recorded::AtCue {
            learned: Some(new), ..
        } = follow.record(Left, cue(A))
        else {
            panic!("the relearned route is stored")
        };
        let route = follow.chunk(new);
        assert_eq!(
            (route.head(), route.tail(), route.len()),
            (Some(C), Some(A), 4)
        );
        assert_eq!(route.saps()[3].sense, Cell::FREE);
        assert_eq!(route.origin(), Origin::Relearned);
        assert_eq!(follow.recalled_action(), None, "a new chunk from A");
    }

    /// Under `follow`, each later SAP that does not match is a mismatch too and is
    /// relearned as sensed; once the rest of the route is used up the robot babbles.
    #[test]
    fn follow_relearns_every_later_mismatch_then_babbles() {
        let mut m = Memory::new(3, 20).with_mismatch(Mismatch::Follow);
        let id = worked_example(&mut m);
        m.follow(id);
        m.record(Forward, Cell::OBSTACLE); // mismatch 1: expected free
        assert_eq!(m.recalled_action(), Some(Right));
        m.record(Right, Cell::FREE); // matches
        assert_eq!(m.recalled_action(), Some(Forward));
        m.record(Forward, Cell::FREE); // mismatch 2: expected the obstacle
        assert_eq!(m.recalled_action(), Some(Left));
        m.record(Left, Cell::FREE); // mismatch 3: expected [A,red]
        assert_eq!(m.mismatches(), 3);
        assert_eq!(m.recalled_action(), None, "past the route's end: babbling");
        let w = m.working().unwrap();
        let senses: Vec<Cell> = w.saps()[1..].iter().map(|s| s.sense).collect();
        assert_eq!(senses, [Cell::OBSTACLE, Cell::FREE, Cell::FREE, Cell::FREE]);
        assert_eq!(w.origin(), Origin::Relearned);
        // Following a stored route afresh drops what is left of a guide.
        let mut n = Memory::new(3, 20).with_mismatch(Mismatch::Follow);
        let id = worked_example(&mut n);
        let other = n.store(Chunk::route(B, &[(Back, cue(C))], Origin::Received));
        n.follow(id);
        n.record(Forward, Cell::OBSTACLE);
        n.follow(other);
        assert_eq!(n.recalled_action(), Some(Back));
        n.record(Back, cue(C));
        assert_eq!(n.recalled_action(), None);
        assert_eq!("follow".parse::<Mismatch>(), Ok(Mismatch::Follow));
        assert_eq!(
            "stop".parse::<Mismatch>().unwrap_err(),
            "'stop' is not a mismatch rule: expected 'babble' or 'follow'"
        );
    }

    /// Replaying an unchanged route reaches its tail, learns nothing new, and starts a
    /// chunk headed at the tail.
    #[test]
    fn replay_reaches_the_tail() {
        let mut m = Memory::new(3, 20);
        let id = m.store(Chunk::route(
            A,
            &[(Forward, Cell::FREE), (Left, cue(B))],
            Origin::Received,
        ));
        m.follow(id);
        assert_eq!(m.replaying(), Some((id, 1)));
        m.record(Forward, Cell::FREE);
        let r = m.record(Left, cue(B));
        assert_eq!(
            r,
            Recorded::AtCue {
                cue: B,
                learned: None,
                replayed: true
            }
        );
        assert_eq!(m.working().unwrap().saps(), &[Sap::head(B)]);
        assert_eq!(m.mismatches(), 0);
    }

    /// A replay that meets an unexpected cue mid-route ends there: the relearned chunk
    /// becomes a route to that cue.
    #[test]
    fn mismatch_on_a_cue_ends_the_route_there() {
        let mut m = Memory::new(3, 20);
        let id = m.store(Chunk::route(
            A,
            &[(Forward, Cell::FREE), (Forward, Cell::FREE), (Left, cue(B))],
            Origin::Received,
        ));
        m.follow(id);
        let r = m.record(Forward, cue(C));
        let Recorded::AtCue {
            cue: got,
            learned: Some(new),
            replayed: false,
        } = r
        else {
            panic!("{r:?}")
        };
        assert_eq!(got, C);
        assert_eq!(m.chunk(new).tail(), Some(C));
        assert!(m.ending_in(B).is_empty());
        assert_eq!(m.chunk(new).origin(), Origin::Relearned);
    }

    /// A relearned route that runs past M SAPs is lost: the chunk is emptied.
    #[test]
    fn relearning_past_the_limit_empties_the_chunk() {
        let mut m = Memory::new(3, 3);
        let id = m.store(Chunk::route(
            A,
            &[(Forward, Cell::FREE), (Left, cue(B))],
            Origin::Experience,
        ));
        m.follow(id);
        // Mismatch on the first move.
        assert_eq!(m.record(Forward, Cell::OBSTACLE), Recorded::Stepped);
        assert_eq!(m.record(Forward, Cell::FREE), Recorded::Reset);
        assert_eq!(m.routes().count(), 0);
    }

    #[test]
    fn best_route_is_the_shortest_then_the_oldest() {
        let mut m = Memory::new(3, 20);
        m.store(Chunk::route(
            A,
            &[(Forward, Cell::FREE), (Forward, Cell::FREE), (Left, cue(B))],
            Origin::Experience,
        ));
        let short1 = m.store(Chunk::route(
            A,
            &[(Forward, Cell::FREE), (Left, cue(B))],
            Origin::Experience,
        ));
        let _short2 = m.store(Chunk::route(
            A,
            &[(Right, Cell::FREE), (Left, cue(B))],
            Origin::Received,
        ));
        assert_eq!(m.best_route(A, B), Some(short1));
        assert_eq!(m.best_route(B, A), None);
        assert_eq!(m.best_route(A, C), None);
    }

    #[test]
    fn route_to_first_goal_prefers_the_earlier_goal() {
        let mut m = Memory::new(3, 20);
        let to_b = m.store(Chunk::route(A, &[(Left, cue(B))], Origin::Experience));
        let to_c = m.store(Chunk::route(
            A,
            &[(Forward, Cell::FREE), (Left, cue(C))],
            Origin::Experience,
        ));
        // Goal list (C, B): C comes first even though its route is longer.
        let rank = |c: CueId| match c {
            C => Some(0),
            B => Some(1),
            _ => None,
        };
        assert_eq!(m.route_to_first_goal(A, rank), Some(to_c));
        let rank = |c: CueId| (c == B).then_some(0);
        assert_eq!(m.route_to_first_goal(A, rank), Some(to_b));
        assert_eq!(m.route_to_first_goal(A, |_| None), None);
    }

    #[test]
    fn offers_give_one_rrgc_per_head_with_the_shortest_length() {
        let mut m = Memory::new(3, 20);
        m.store(Chunk::route(
            A,
            &[(Forward, Cell::FREE), (Left, cue(C))],
            Origin::Experience,
        ));
        m.store(Chunk::route(B, &[(Left, cue(C))], Origin::Experience));
        m.store(Chunk::route(A, &[(Left, cue(C))], Origin::Received));
        let mut out = Vec::new();
        m.offers(C, &mut out);
        assert_eq!(out, vec![(A, 1), (B, 1)]);
        m.offers(A, &mut out);
        assert!(out.is_empty());
    }
}
