//! The week cut into *segments* by the time-fixed events (fixed events and
//! separators, the skeleton in its forced order): a segment runs from one
//! skeleton event (or the start) to the next (or the end). How the car
//! leaves a skeleton event (where, and when) is its *exit*; the segment that
//! closes at it and the one that opens there must agree on it.

use crate::instance::{Instance, Kind, NEVER_AFTER, Secs};

/// How the car leaves the opener of a segment.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Exit {
    /// The location it leaves from.
    pub loc: usize,
    /// It charged there (fixed events: the walk delays the departure).
    pub charge: bool,
    /// The departure, seconds.
    pub depart: Secs,
}

/// One segment.
#[derive(Debug, Clone)]
pub(crate) struct Segment {
    /// The skeleton event that closes it (`None`: the end).
    pub closer: Option<usize>,
    /// The exits of the opener (the start: one).
    pub entries: Vec<Exit>,
    /// The closer's locations (the end: its one location).
    pub closer_locs: Vec<usize>,
    /// The day's reference start when the closer ends a day (a separator or
    /// the end); `None` for a fixed closer.
    pub reference: Option<Secs>,
    /// The flexible (event, location) pairs that may be visited here.
    pub nodes: Vec<(usize, usize)>,
    /// Flexible events (bit set) that may not charge here (branching).
    pub no_charge: u128,
    /// Flexible events (bit set) that must charge when visited here (branching).
    pub must_charge: u128,
    /// The closer's stop must (`Some(true)`) or may not charge (branching).
    pub closer_charge: Option<bool>,
    /// How exact pricing starts here: as learnt in the part this one was
    /// split from (any start gives a valid bound).
    pub start: Start,
}

/// How a segment's exact pricing starts.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub(crate) enum Start {
    /// Elementary, with the whole memory first.
    #[default]
    Whole,
    /// Elementary by decremental state-space relaxation from an empty
    /// memory (the whole memory took too many labels).
    Decremental,
    /// The smaller ng-routes only (elementary pricing stopped at the label
    /// limit).
    Relaxed,
}

impl Segment {
    /// Visiting flexible event `e` here with this charge flag is allowed.
    pub fn charge_ok(&self, e: usize, charge: bool) -> bool {
        let mask = if charge {
            self.no_charge
        } else {
            self.must_charge
        };
        mask >> e & 1 == 0
    }

    /// Closing with this charge flag is allowed.
    pub fn closer_ok(&self, charge: bool) -> bool {
        self.closer_charge.is_none_or(|c| c == charge)
    }
}

/// The exits of a skeleton event: per location, without and (fixed events
/// that can charge there) with charging. A separator's departure does not
/// depend on charging, so it has one exit per location.
pub(crate) fn exits(inst: &Instance, ev: usize) -> Vec<Exit> {
    let w = &inst.windows[ev];
    let mut out = Vec::new();
    for &loc in &inst.events[ev].cands {
        match w.kind {
            Kind::Separator => out.push(Exit {
                loc,
                charge: false,
                depart: w.depart,
            }),
            _ => {
                out.push(Exit {
                    loc,
                    charge: false,
                    depart: w.open + w.dur,
                });
                if inst.can_charge(loc) {
                    out.push(Exit {
                        loc,
                        charge: true,
                        depart: w.open + w.dur + inst.walk_s[loc],
                    });
                }
            }
        }
    }
    out
}

/// The index of the exit a closer stop (location, charge flag) leads to.
pub(crate) fn exit_of(inst: &Instance, ev: usize, loc: usize, charge: bool) -> Option<usize> {
    let sep = inst.windows[ev].kind == Kind::Separator;
    exits(inst, ev)
        .iter()
        .position(|x| x.loc == loc && (sep || x.charge == charge))
}

/// The latest arrival at a closer location without charging (a bound for
/// pruning: charging only makes it earlier).
pub(crate) fn latest_arrival(inst: &Instance, closer: Option<usize>) -> Secs {
    match closer {
        None => inst.end_latest,
        Some(ev) => {
            let w = &inst.windows[ev];
            match w.kind {
                Kind::Separator => w.close.min(w.depart - w.dur),
                _ => w.open,
            }
        }
    }
}

/// The segments of the trip, with the flexible nodes each can hold.
pub(crate) fn segments(inst: &Instance) -> Vec<Segment> {
    let sk = &inst.skeleton;
    let mut out = Vec::with_capacity(sk.len() + 1);
    let mut reference: Secs = 0;
    for s in 0..=sk.len() {
        let opener = s.checked_sub(1).map(|j| sk[j]);
        let closer = sk.get(s).copied();
        let entries = match opener {
            None => vec![Exit {
                loc: inst.start_loc,
                charge: false,
                depart: 0,
            }],
            Some(ev) => exits(inst, ev),
        };
        let closer_locs = match closer {
            None => vec![inst.end_loc],
            Some(ev) => inst.events[ev].cands.clone(),
        };
        let day_closer = closer.is_none_or(|ev| inst.windows[ev].kind == Kind::Separator);
        let latest = latest_arrival(inst, closer);
        let mut nodes = Vec::new();
        for (e, w) in inst.windows.iter().enumerate() {
            if w.kind != Kind::Flexible {
                continue;
            }
            for &l in &inst.events[e].cands {
                let arrive = entries
                    .iter()
                    .map(|x| x.depart + inst.matrix.secs(x.loc, l))
                    .min()
                    .unwrap_or(NEVER_AFTER);
                let begin = arrive.max(w.open);
                let back = closer_locs
                    .iter()
                    .map(|&c| inst.matrix.secs(l, c))
                    .min()
                    .unwrap_or(0);
                if begin <= w.close && begin + w.dur + back <= latest {
                    nodes.push((e, l));
                }
            }
        }
        out.push(Segment {
            closer,
            entries,
            closer_locs,
            reference: day_closer.then_some(reference),
            nodes,
            no_charge: 0,
            must_charge: 0,
            closer_charge: None,
            start: Start::Whole,
        });
        if let Some(ev) = closer {
            if inst.windows[ev].kind == Kind::Separator {
                reference = inst.windows[ev].depart;
            }
        }
    }
    out
}

/// Why the method cannot model a trip exactly (then the MIP is used).
pub(crate) fn decline(inst: &Instance) -> Option<String> {
    if inst.n() > 128 {
        return Some("more than 128 events".into());
    }
    if inst.prices_matter() {
        return Some("charging has a price and the cost weight is above 0".into());
    }
    let flex = |w: &&crate::instance::Window| w.kind == Kind::Flexible;
    if inst.windows.iter().filter(flex).any(|w| w.dur <= 0) {
        return Some("a flexible event of zero duration".into());
    }
    None
}
