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
/// no pair: 0, 1 or 2 fragments are all allowed there. A fragment is in one pair at most; where
/// more than two lie on one edge (a quad drawn twice in one batch), each is paired with the
/// next one after it that may be: GL 4.6 §14.6.1 requires exactly one of every two on either
/// side, so any of those pairs is a constraint the spec makes.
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
    let pairable = |roles: &[Option<PairRole>], (a, side_a): Side, (b, side_b): Side| {
        let (fa, fb) = (&fragments[a], &fragments[b]);
        let opposite = matches!((side_a, side_b), (Some(p), Some(q)) if p != q);
        opposite
            && fa.triangle != fb.triangle
            && fa.only_tie
            && fb.only_tie
            && roles[a].is_none()
            && roles[b].is_none()
    };
    for (_, ids) in keys {
        for (k, &one) in ids.iter().enumerate() {
            let Some(&other) = ids[k + 1..].iter().find(|&&o| pairable(&roles, one, o)) else {
                continue;
            };
            let (a, b) = (one.0, other.0);
            let exactly_one = fragments[a].edges.len() == 1 && fragments[b].edges.len() == 1;
            let pair = fragments[a].geometry.rotate_left(17) ^ fragments[b].geometry;
            for (i, first) in [(a, true), (b, false)] {
                roles[i] = Some(PairRole {
                    pair,
                    first,
                    exactly_one,
                });
            }
        }
    }
    roles
}

#[cfg(test)]
mod tests {
    use super::*;

    fn vertex(x: f32, y: f32) -> Vertex {
        Vertex {
            position: [x, y, 0.5, 1.0],
            varyings: vec![],
        }
    }

    /// Twice the signed area of `(p, q, r)` in x and y: positive when they turn
    /// counter-clockwise.
    fn turn(p: [f32; 4], q: [f32; 4], r: [f32; 4]) -> f32 {
        (q[0] - p[0]) * (r[1] - p[1]) - (q[1] - p[1]) * (r[0] - p[0])
    }

    /// Whether `r` lies left of the key's edge, directed from its first endpoint to its second,
    /// computed from the positions alone.
    fn left_of_key(key: EdgeKey, r: [f32; 4]) -> bool {
        let [p, q] = key.map(|e| e.map(f32::from_bits));
        turn(p, q, r) > 0.0
    }

    #[test]
    fn a_tied_edge_knows_which_side_its_triangle_lies_on() {
        // Both windings of two triangles, every edge in both directions: the side is where the
        // third vertex lies, whichever endpoint the key puts first.
        let triangles = [
            [vertex(-0.5, -0.5), vertex(0.5, -0.25), vertex(0.0, 0.75)],
            [vertex(0.25, 0.5), vertex(-0.75, 0.0), vertex(0.5, -0.5)],
        ];
        for vertices in triangles {
            for order in [[0, 1, 2], [0, 2, 1]] {
                let tri = order.map(|i| &vertices[i]);
                let ccw = turn(tri[0].position, tri[1].position, tri[2].position) > 0.0;
                for (a, b) in [(0, 1), (1, 0), (1, 2), (2, 1), (2, 0), (0, 2)] {
                    let third = tri[3 - a - b].position;
                    let edge = tie_edge(tri, (a, b), Some(ccw));
                    assert!(edge.key[0] <= edge.key[1], "lower endpoint first");
                    let expected = left_of_key(edge.key, third);
                    assert_eq!(edge.left, Some(expected), "{order:?} edge ({a}, {b})");
                }
            }
        }
    }

    #[test]
    fn an_edge_has_one_key_whichever_way_it_is_walked() {
        let tri = [vertex(-0.5, -0.5), vertex(0.5, -0.25), vertex(0.0, 0.75)];
        let there = tie_edge([&tri[0], &tri[1], &tri[2]], (0, 1), Some(true));
        let back = tie_edge([&tri[1], &tri[0], &tri[2]], (0, 1), Some(false));
        assert_eq!(there.key, back.key);
        assert_eq!(
            there.left, back.left,
            "the same triangle, walked the other way"
        );
    }

    #[test]
    fn a_side_is_unknown_for_an_undecided_winding_or_a_point_edge() {
        let tri = [vertex(-0.5, -0.5), vertex(0.5, -0.25), vertex(0.0, 0.75)];
        assert_eq!(
            tie_edge([&tri[0], &tri[1], &tri[2]], (0, 1), None).left,
            None
        );
        let point = [vertex(0.5, 0.5), vertex(0.5, 0.5), vertex(0.0, 0.75)];
        let edge = tie_edge([&point[0], &point[1], &point[2]], (0, 1), Some(true));
        assert_eq!(edge.left, None);
    }

    #[test]
    fn clipped_edges_of_two_triangles_never_share_a_key() {
        assert_ne!(unshared_edge(0, (0, 1)).key, unshared_edge(1, (0, 1)).key);
        assert_ne!(unshared_edge(0, (0, 1)).key, unshared_edge(0, (1, 2)).key);
        assert_eq!(unshared_edge(3, (1, 2)).left, None);
    }

    const EDGE: EdgeKey = [[1, 2, 3, 4], [5, 6, 7, 8]];
    const OTHER_EDGE: EdgeKey = [[1, 2, 3, 4], [9, 9, 9, 9]];

    fn side(key: EdgeKey, left: bool) -> TieEdge {
        TieEdge {
            key,
            left: Some(left),
        }
    }

    fn tie<'a>(triangle: usize, geometry: u64, edges: &'a [TieEdge]) -> TieFragment<'a> {
        TieFragment {
            triangle,
            geometry,
            x: 3,
            y: 4,
            edges,
            only_tie: true,
        }
    }

    #[test]
    fn two_triangles_on_either_side_of_an_edge_make_one_exact_pair() {
        let (left, right) = ([side(EDGE, true)], [side(EDGE, false)]);
        let roles = pair(&[tie(0, 10, &left), tie(1, 11, &right)]);
        let (Some(a), Some(b)) = (roles[0], roles[1]) else {
            panic!("not paired: {roles:?}");
        };
        assert!(a.first && !b.first, "the earlier fragment is applied first");
        assert!(a.exactly_one && b.exactly_one);
        assert_eq!(a.pair, b.pair);
    }

    #[test]
    fn the_earlier_fragment_is_first_whichever_side_it_lies_on() {
        let (left, right) = ([side(EDGE, true)], [side(EDGE, false)]);
        let roles = pair(&[tie(0, 10, &right), tie(1, 11, &left)]);
        let firsts: Vec<_> = roles.iter().map(|r| r.map(|r| r.first)).collect();
        assert_eq!(firsts, [Some(true), Some(false)]);
    }

    #[test]
    fn a_fold_an_unknown_side_or_another_doubt_makes_no_pair() {
        let (left, right) = ([side(EDGE, true)], [side(EDGE, false)]);
        let unknown = [TieEdge {
            key: EDGE,
            left: None,
        }];
        // GL 4.6 §14.6.1 requires exactly one only of polygons "on either side".
        assert_eq!(pair(&[tie(0, 10, &left), tie(1, 11, &left)]), [None, None]);
        assert_eq!(
            pair(&[tie(0, 10, &right), tie(1, 11, &right)]),
            [None, None]
        );
        assert_eq!(
            pair(&[tie(0, 10, &left), tie(1, 11, &unknown)]),
            [None, None]
        );
        assert_eq!(
            pair(&[tie(0, 10, &unknown), tie(1, 11, &right)]),
            [None, None]
        );
        // One triangle's two fragments at one pixel are no pair of polygons.
        assert_eq!(pair(&[tie(0, 10, &left), tie(0, 10, &right)]), [None, None]);
        // A fragment that may not exist for another reason (depth clipping, say).
        for doubtful in [0, 1] {
            let mut ties = [tie(0, 10, &left), tie(1, 11, &right)];
            ties[doubtful].only_tie = false;
            assert_eq!(pair(&ties), [None, None], "fragment {doubtful} doubtful");
        }
    }

    #[test]
    fn only_fragments_at_one_pixel_pair() {
        let (left, right) = ([side(EDGE, true)], [side(EDGE, false)]);
        let mut there = tie(1, 11, &right);
        there.x += 1;
        assert_eq!(pair(&[tie(0, 10, &left), there]), [None, None]);
        let mut there = tie(1, 11, &right);
        there.y += 1;
        assert_eq!(pair(&[tie(0, 10, &left), there]), [None, None]);
    }

    #[test]
    fn a_third_fragment_on_a_paired_edge_is_left_unpaired() {
        // 0 and 1 lie on either side; 2 lies on 1's side (a fold with it) and 0 is taken.
        let (left, right) = ([side(EDGE, true)], [side(EDGE, false)]);
        let roles = pair(&[tie(0, 10, &left), tie(1, 11, &right), tie(2, 12, &right)]);
        let (Some(a), Some(b)) = (roles[0], roles[1]) else {
            panic!("not paired: {roles:?}");
        };
        assert!(a.first && !b.first && a.pair == b.pair, "{roles:?}");
        assert_eq!(roles[2], None);
    }

    #[test]
    fn a_quad_drawn_twice_in_one_batch_makes_the_same_pair_twice() {
        // Each draw's halves pair with each other, in order, under one pair id (the same
        // geometry), so the second draw follows the first's choice.
        let (left, right) = ([side(EDGE, true)], [side(EDGE, false)]);
        let roles = pair(&[
            tie(0, 10, &left),
            tie(1, 11, &right),
            tie(2, 10, &left),
            tie(3, 11, &right),
        ]);
        let roles: Vec<PairRole> = roles.into_iter().map(|r| r.expect("paired")).collect();
        let firsts: Vec<bool> = roles.iter().map(|r| r.first).collect();
        assert_eq!(firsts, [true, false, true, false]);
        assert!(roles
            .iter()
            .all(|r| r.pair == roles[0].pair && r.exactly_one));
        // Sides in the order left, left, right, right: each left with the next right.
        let roles = pair(&[
            tie(0, 10, &left),
            tie(1, 10, &left),
            tie(2, 11, &right),
            tie(3, 11, &right),
        ]);
        let firsts: Vec<_> = roles.iter().map(|r| r.map(|r| r.first)).collect();
        assert_eq!(firsts, [Some(true), Some(true), Some(false), Some(false)]);
    }

    #[test]
    fn a_fragment_at_a_shared_vertex_is_in_one_pair_at_most_of_which_at_most_one_exists() {
        // Fragment 0 ties on two edges; 1 and 2 each lie across one of them.
        let both = [side(EDGE, true), side(OTHER_EDGE, true)];
        let (across, across_other) = ([side(EDGE, false)], [side(OTHER_EDGE, false)]);
        let roles = pair(&[
            tie(0, 10, &both),
            tie(1, 11, &across),
            tie(2, 12, &across_other),
        ]);
        let paired = roles.iter().filter(|r| r.is_some()).count();
        assert_eq!(paired, 2, "{roles:?}");
        let corner = roles[0].expect("the corner fragment is paired");
        assert!(
            !corner.exactly_one,
            "two tied edges: at most one, not exactly one"
        );
        // EDGE sorts first, so the corner pairs with fragment 1.
        assert_eq!(roles[1].map(|r| r.pair), Some(corner.pair));
        assert_eq!(roles[2], None);
    }

    #[test]
    fn the_same_geometry_makes_the_same_pair_and_other_geometry_another() {
        let (left, right) = ([side(EDGE, true)], [side(EDGE, false)]);
        let id = |g: u64, h: u64| {
            pair(&[tie(0, g, &left), tie(1, h, &right)])[0]
                .unwrap()
                .pair
        };
        assert_eq!(id(10, 11), id(10, 11));
        assert_ne!(
            id(10, 11),
            id(11, 10),
            "the order of the two geometries counts"
        );
        assert_ne!(id(10, 11), id(10, 12));
        // Two pairs that a bitwise OR of the two would confuse.
        assert_ne!(id(0, 3), id(3u64.rotate_right(17), 1));
    }
}
