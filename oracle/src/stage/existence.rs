//! Fragment existence (GL 4.6 §14.6.1): a fragment that may not exist splits each outcome into
//! "applied" and "not applied"; of a shared-edge pair (shared_edge.rs) exactly one is applied
//! (at most one at a shared vertex), decided once per pair geometry through the outcomes' tags.

use super::{Lane, Lanes};
use crate::draw::Fragment;
use crate::outcome::{push_unique, Outcomes, PairState, PixelOutcome, Tag};
use crate::shared_edge::PairRole;

/// The outcomes the fragment is applied to (written to `applied`), and those it leaves as
/// they are (returned).
pub(super) fn split(
    before: Outcomes,
    f: &Fragment,
    pair: Option<PairRole>,
    applied: &mut Lanes,
) -> Outcomes {
    applied.clear();
    let mut skipped = Outcomes::new();
    if pair.is_none() && f.maybe.is_empty() {
        applied.extend(before.into_iter().map(Lane::new));
        return skipped;
    }
    // Each outcome gives at most one applied lane and one skipped outcome.
    applied.reserve(before.len());
    skipped.reserve(before.len());
    for o in before {
        match pair {
            // GL 4.6 §14.6.1: the fragment may or may not be produced.
            None => either(applied, &mut skipped, o, f),
            Some(role) => paired(applied, &mut skipped, o, f, role),
        }
    }
    skipped
}

/// GL 4.6 §14.6.1: one of a pair, by what the pair's tag says of the outcome.
fn paired(
    applied: &mut Lanes,
    skipped: &mut Outcomes,
    mut o: PixelOutcome,
    f: &Fragment,
    role: PairRole,
) {
    use PairState::*;
    let Some(k) = o.tags.iter().position(|t| t.pair == role.pair) else {
        if !role.first {
            // The outcome lost its tag (merged past the cap): either.
            return either(applied, skipped, o, f);
        }
        o.why = o.why.union(f.maybe);
        let mut left = o.clone();
        let tag = |state| Tag {
            pair: role.pair,
            state,
        };
        o.tags.push(tag(FirstTaken));
        left.tags.push(tag(Pending));
        applied.push(Lane::new(o));
        push_unique(skipped, left);
        return;
    };
    let state = o.tags[k].state;
    let apply = match (role.first, state) {
        (true, FirstTaken) | (false, SecondTaken) => true,
        (false, Pending) if role.exactly_one => {
            o.tags[k].state = SecondTaken;
            true
        }
        (false, Pending) => {
            let mut left = o.clone();
            left.tags[k].state = Neither;
            left.why = left.why.union(f.maybe);
            push_unique(skipped, left);
            o.tags[k].state = SecondTaken;
            o.why = o.why.union(f.maybe);
            true
        }
        _ => false,
    };
    if apply {
        applied.push(Lane::new(o));
    } else {
        push_unique(skipped, o);
    }
}

fn either(applied: &mut Lanes, skipped: &mut Outcomes, mut o: PixelOutcome, f: &Fragment) {
    o.why = o.why.union(f.maybe);
    push_unique(skipped, o.clone());
    applied.push(Lane::new(o));
}
