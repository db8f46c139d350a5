//! GL 4.6 §14.6.1: "if two polygons lie on either side of a common edge (with identical
//! endpoints) on which a fragment center lies, then exactly one of the polygons results in the
//! production of the fragment". Which tie fragments of a batch of draws are such a pair.

use std::collections::HashMap;

use umbra_cases::ir::Vertex;

/// An edge by its endpoints' clip coordinates, lower endpoint first.
pub type EdgeKey = [[u32; 4]; 2];

/// A tied edge of one fragment: the edge, and on which side of it (directed from the key's
/// first endpoint to its second) the triangle's third vertex lies, in the window coordinates
/// the rasterizer decided the triangle's orientation from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct TieEdge {
    pub key: EdgeKey,
    /// `None`: the side is not certain (spec mode, for some snapped position), or the edge is
    /// no shared edge (clipping made it).
    pub left: Option<bool>,
}

/// The tied edge `(a, b)` of triangle `tri`, whose orientation in window coordinates is `ccw`
/// (`None` when not certain). The third vertex lies left of `a -> b` exactly when `(a, b,
/// third)` turns as the triangle does, i.e. when `b` follows `a` in the triangle's order.
pub fn tie_edge(tri: [&Vertex; 3], (a, b): (usize, usize), ccw: Option<bool>) -> TieEdge {
    let (pa, pb) = (
        tri[a].position.map(f32::to_bits),
        tri[b].position.map(f32::to_bits),
    );
    let forward = pa <= pb;
    let key = if forward { [pa, pb] } else { [pb, pa] };
    let follows = (a + 1) % 3 == b;
    TieEdge {
        key,
        left: ccw
            .filter(|_| pa != pb)
            .map(|ccw| (ccw == follows) == forward),
    }
}

/// A clipped edge: its key is the triangle's own, so it pairs with nothing.
pub fn unshared_edge(triangle: usize, (a, b): (usize, usize)) -> TieEdge {
    TieEdge {
        key: [[u32::MAX; 4], [triangle as u32, a as u32, b as u32, 0]],
        left: None,
    }
}

/// A fragment's part in a pair.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct PairRole {
    /// The pair's geometry: the same triangles drawn again make the same pair.
    pub pair: u64,
    /// The earlier fragment of the two, applied first.
    pub first: bool,
    /// The shared edge was each one's only doubt: exactly one of them exists. Otherwise (a
    /// shared vertex) at most one does.
    pub exactly_one: bool,
}

/// What pairing needs of one tie fragment.
pub struct TieFragment<'a> {
    pub triangle: usize,
    /// The triangle's geometry (its depth origin): names the pair.
    pub geometry: u64,
    pub x: i64,
    pub y: i64,
    pub edges: &'a [TieEdge],
    /// The tie is the fragment's only doubt (nothing else makes it maybe).
    pub only_tie: bool,
}

/// A fragment on an edge, and on which side of it its triangle lies.
type Side = (usize, Option<bool>);

/// The pair role of each fragment (by index): two tie fragments of different triangles on one
/// shared edge whose third vertices lie on opposite sides of it. A fold (both on one side) is
/// no pair: 0, 1 or 2 fragments are all allowed there. A fragment is in one pair at most.
pub fn pair(fragments: &[TieFragment]) -> Vec<Option<PairRole>> {
    let mut by_key: HashMap<(i64, i64, EdgeKey), Vec<Side>> = HashMap::new();
    for (i, f) in fragments.iter().enumerate() {
        for e in f.edges {
            by_key
                .entry((f.x, f.y, e.key))
                .or_default()
                .push((i, e.left));
        }
    }
    let mut keys: Vec<_> = by_key.into_iter().collect();
    keys.sort_by_key(|(k, _)| *k);
    let mut roles = vec![None; fragments.len()];
    for (_, ids) in keys {
        let &[(a, side_a), (b, side_b)] = ids.as_slice() else {
            continue;
        };
        let (fa, fb) = (&fragments[a], &fragments[b]);
        let opposite = matches!((side_a, side_b), (Some(p), Some(q)) if p != q);
        if !opposite
            || fa.triangle == fb.triangle
            || !fa.only_tie
            || !fb.only_tie
            || roles[a].is_some()
            || roles[b].is_some()
        {
            continue;
        }
        let exactly_one = fa.edges.len() == 1 && fb.edges.len() == 1;
        let (first, second) = (a.min(b), a.max(b));
        let pair = fragments[first].geometry.rotate_left(17) ^ fragments[second].geometry;
        for (i, first) in [(first, true), (second, false)] {
            roles[i] = Some(PairRole {
                pair,
                first,
                exactly_one,
            });
        }
    }
    roles
}
