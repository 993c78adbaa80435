//! The broadcast bus (§3.3.4): the messages robots send each other, counted by kind and sender.

use std::ops::AddAssign;

use serde::Serialize;

use crate::model::testbed::CueId;

/// A message on the bus, in the thesis's notation: `r` is the requester, `R` a responder,
/// `Q` the goal asked about and `q_i` the head of a route ending in `Q` (§3.3.4.1).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Message {
    /// RGC(r, Q): "a Request for Goal Co-operation", broadcast by `from` on finding a cue
    /// from which it has no route to a goal of its own.
    Rgc { from: usize, goal: CueId },
    /// rRGC(R, r, Q, q_i): `from` tells `to` it has a route from `head` to `goal`, of `len` moves.
    RRgc {
        from: usize,
        to: usize,
        goal: CueId,
        head: CueId,
        len: usize,
    },
    /// CM(R, r, Q, q_i): the Cue Match signal; `from` (r) is at `head` and asks `to` (R)
    /// for the route from there to `goal`.
    Cm {
        from: usize,
        to: usize,
        goal: CueId,
        head: CueId,
    },
    /// The SAS itself: the route from `head` to `goal`, `len` moves, sent by `from` to `to`.
    Sas {
        from: usize,
        to: usize,
        goal: CueId,
        head: CueId,
        len: usize,
    },
    /// A count update: under the global rules of §3.1 the team keeps each robot's count
    /// (c_i or rg_i) by broadcast, and `from` announces its new `value`. Not part of the
    /// thesis's local model, which needs none.
    Count { from: usize, value: u64 },
    /// RTC(r, R, A): §5.2's "request for task co-operation": `from` asks `to` to take on
    /// its goal `goal`. Sent only under `--rtc helpful|hierarchy`.
    Rtc { from: usize, to: usize, goal: CueId },
    /// rRTC(R, r, A): `from` tells `to` it takes on `goal`.
    RRtc { from: usize, to: usize, goal: CueId },
}

impl Message {
    pub fn sender(&self) -> usize {
        match *self {
            Message::Rgc { from, .. }
            | Message::RRgc { from, .. }
            | Message::Cm { from, .. }
            | Message::Sas { from, .. }
            | Message::Count { from, .. }
            | Message::Rtc { from, .. }
            | Message::RRtc { from, .. } => from,
        }
    }
}

/// How many messages of each kind were sent.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
pub struct MessageCounts {
    pub rgc: u64,
    pub rrgc: u64,
    pub cm: u64,
    pub sas: u64,
    /// Count updates of the global rules (none under the thesis's local rule).
    pub count: u64,
    /// RTCs and their acceptances (§5.2), written only when some were sent, so that a
    /// mission without task co-operation reports what it did before RTC existed.
    #[serde(skip_serializing_if = "is_zero")]
    pub rtc: u64,
    #[serde(skip_serializing_if = "is_zero")]
    pub rrtc: u64,
}

fn is_zero(x: &u64) -> bool {
    *x == 0
}

impl MessageCounts {
    pub fn total(&self) -> u64 {
        self.rgc + self.rrgc + self.cm + self.sas + self.count + self.rtc + self.rrtc
    }

    fn count(&mut self, m: &Message) {
        match m {
            Message::Rgc { .. } => self.rgc += 1,
            Message::RRgc { .. } => self.rrgc += 1,
            Message::Cm { .. } => self.cm += 1,
            Message::Sas { .. } => self.sas += 1,
            Message::Count { .. } => self.count += 1,
            Message::Rtc { .. } => self.rtc += 1,
            Message::RRtc { .. } => self.rrtc += 1,
        }
    }
}

impl AddAssign for MessageCounts {
    fn add_assign(&mut self, o: MessageCounts) {
        self.rgc += o.rgc;
        self.rrgc += o.rrgc;
        self.cm += o.cm;
        self.sas += o.sas;
        self.count += o.count;
        self.rtc += o.rtc;
        self.rrtc += o.rrtc;
    }
}

/// The shared radio channel (§3.3.4). Every robot hears every broadcast and broadcasts
/// do not interfere (the thesis assumes CSMA/CD-W), so the bus only has to count what is
/// sent, per sender, and optionally keep a trace of every message for inspection.
#[derive(Clone, Debug)]
pub struct Bus {
    sent: Vec<MessageCounts>,
    trace: Option<Vec<Message>>,
}

impl Bus {
    pub fn new(robots: usize) -> Bus {
        Bus {
            sent: vec![MessageCounts::default(); robots],
            trace: None,
        }
    }

    /// Keeps every message from now on (see [`Bus::trace`]).
    pub fn record_trace(&mut self) {
        self.trace.get_or_insert_with(Vec::new);
    }

    pub fn send(&mut self, m: Message) {
        self.sent[m.sender()].count(&m);
        if let Some(t) = &mut self.trace {
            t.push(m);
        }
    }

    /// Messages sent by robot `robot`.
    pub fn sent_by(&self, robot: usize) -> MessageCounts {
        self.sent[robot]
    }

    /// Messages sent by the whole team.
    pub fn total(&self) -> MessageCounts {
        let mut t = MessageCounts::default();
        for &c in &self.sent {
            t += c;
        }
        t
    }

    /// The messages sent since [`Bus::record_trace`], oldest first.
    pub fn trace(&self) -> &[Message] {
        self.trace.as_deref().unwrap_or(&[])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn counts_by_kind_and_sender() {
        let mut bus = Bus::new(3);
        let q = CueId(0);
        let h = CueId(1);
        bus.send(Message::Rgc { from: 0, goal: q });
        bus.send(Message::RRgc {
            from: 1,
            to: 0,
            goal: q,
            head: h,
            len: 4,
        });
        bus.send(Message::RRgc {
            from: 2,
            to: 0,
            goal: q,
            head: h,
            len: 5,
        });
        bus.send(Message::Cm {
            from: 0,
            to: 1,
            goal: q,
            head: h,
        });
        bus.send(Message::Sas {
            from: 1,
            to: 0,
            goal: q,
            head: h,
            len: 4,
        });
        bus.send(Message::Count { from: 2, value: 1 });
        let counts = |rgc, rrgc, cm, sas, count| MessageCounts {
            rgc,
            rrgc,
            cm,
            sas,
            count,
            ..MessageCounts::default()
        };
        assert_eq!(bus.sent_by(0), counts(1, 0, 1, 0, 0));
        assert_eq!(bus.sent_by(1), counts(0, 1, 0, 1, 0));
        assert_eq!(bus.sent_by(2), counts(0, 1, 0, 0, 1));
        assert_eq!(bus.total(), counts(1, 2, 1, 1, 1));
        assert_eq!(bus.total().total(), 6);
        assert!(bus.trace().is_empty(), "no trace unless asked for");
    }

    #[test]
    fn trace_keeps_messages_in_order() {
        let mut bus = Bus::new(2);
        bus.record_trace();
        let m = Message::Rgc {
            from: 1,
            goal: CueId(3),
        };
        bus.send(m);
        assert_eq!(bus.trace(), &[m]);
    }
}
