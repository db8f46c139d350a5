//! Polygon rasterization (GL 4.6 §14.6.1): vertex snapping, facing, and which pixel centres a
//! triangle covers. Interpolation is in `interpolate.rs`.

use crate::interpolate::driver_row;
use crate::model::{Api, Driver, Model};
use crate::span::Spans;
use crate::transform::{EdgeClip, Rows, WindowVertex};

mod row_runs;

/// Whether a pixel centre is covered.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Coverage {
    Inside,
    /// The spec lets the implementation go either way (Rule::FillRuleTie). `edges` names the
    /// edges in doubt (their vertex indices; empty when the facing itself is): a pixel centre on
    /// an edge shared with another triangle is covered by one of the two, never both
    /// (GL 4.6 §14.6.1).
    Tie {
        edges: Vec<(usize, usize)>,
    },
}

/// Which face a triangle presents (GL 4.6 §14.6.1, eq. 14.8).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Facing {
    Front,
    Back,
    /// The signed area is too close to zero for the spec to fix the sign.
    Either,
}

/// A triangle ready for coverage queries.
#[derive(Debug, Clone)]
pub struct Setup {
    edges: Edges,
    /// Counter-clockwise in window coordinates (y up), i.e. positive signed area.
    pub ccw: Option<bool>,
    /// Pixel bounds that can be covered: x0..x1, y0..y1 (exclusive ends).
    pub bounds: [i64; 4],
    /// Edge k (vertex k to k + 1) was cut by clipping (spec mode): its ties are no shared
    /// edge's, since the neighbour's new vertex need not be the same.
    pub clipped: [bool; 3],
}

#[derive(Debug, Clone)]
enum Edges {
    /// Spec mode, real arithmetic: `e[k]` are the boxes of edge k's ends (vertex k to k + 1),
    /// a vertex's own or, where clipping cut the edge, the new vertex's.
    /// `hull`: the x and y ranges of the vertex boxes (unbounded for a clipped triangle).
    Interval {
        e: Box<OrientedEdges>,
        hull: [Iv; 2],
    },
    /// llvmpipe, zink, lavapipe: 8 subpixel bits, integer edge functions, a tie rule.
    Fixed { edges: [FixedEdge; 3] },
    /// softpipe: binary32 scanline spans (sp_setup.c) in the driver's rows `rows`.
    Spans { v: Spans, rows: Rows },
}

/// Which edges own pixel centres exactly on them, in GL window coordinates (y up).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TieRule {
    LeftBottom,
    LeftTop,
}

/// The subpixel step below which the spec fixes nothing: GL 4.6 Table 23.? requires
/// SUBPIXEL_BITS >= 4, so a vertex may move by up to half of 1/16 pixel when snapped.
pub(crate) const MIN_SUBPIXEL_HALF_STEP: f64 = 1.0 / 32.0;

/// The target a triangle is drawn into as its driver sees it (the profiles): whether it is
/// GL's default framebuffer, the order the driver numbers its rows in
/// ([`crate::transform::driver_rows`]) and each vertex's window y in those rows.
#[derive(Debug, Clone, Copy)]
pub struct DriverView {
    pub default_framebuffer: bool,
    pub rows: Rows,
    pub y: [f32; 3],
}

impl DriverView {
    /// A framebuffer object whose rows the driver numbers as GL does, bottom row first.
    pub fn framebuffer_object(v: &[WindowVertex; 3]) -> DriverView {
        DriverView {
            default_framebuffer: false,
            rows: Rows::BottomUp,
            y: v.map(|w| w.y as f32),
        }
    }
}

/// Sets up a triangle for `model`; `view` is its target as the driver sees it (the profiles'
/// tie rules and softpipe's spans depend on it), `clips` says where clipping cuts each edge
/// (spec mode; see [`crate::transform::clip_edge`]). Returns `None` when the triangle produces
/// no fragments.
pub fn setup(
    model: Model,
    v: &[WindowVertex; 3],
    view: DriverView,
    clips: &[Option<EdgeClip>; 3],
) -> Option<Setup> {
    let (edges, ccw) = match model.driver() {
        None => spec_edges(v, clips),
        Some(Driver::Softpipe) => {
            // sp_setup.c works in the driver's rows: the GL frontend's inverted viewport gives
            // a window-system buffer's vertices their y counted from the top.
            let p = [0, 1, 2].map(|k| [v[k].x as f32, view.y[k]]);
            let spans = Spans::new(&p)?;
            // sp_setup.c: back-facing where calc_det < 0 (in the driver's rows).
            let ccw = (softpipe_det(&p) < 0.0) != (view.rows == Rows::BottomUp);
            let rows = view.rows;
            (Edges::Spans { v: spans, rows }, Some(ccw))
        }
        Some(d) => {
            // lp_setup_tri.c: RNE((x_w - 0.5) * 256) in binary32: pixel centres at integers.
            let snap = |c: f64| (((c as f32) - 0.5) * 256.0).round_ties_even() as i64;
            let p = v.map(|w| [snap(w.x), snap(w.y)]);
            let area = (p[1][0] - p[0][0]) * (p[2][1] - p[0][1])
                - (p[2][0] - p[0][0]) * (p[1][1] - p[0][1]);
            if area == 0 {
                return None;
            }
            let tie = tie_rule(model, d, view);
            (fixed_edges(&p, area, tie), Some(area > 0))
        }
    };
    let xs = v.map(|w| w.x);
    let ys = v.map(|w| w.y);
    let margin = 1.0;
    let lo =
        |a: [f64; 3]| (a.iter().copied().fold(f64::INFINITY, f64::min) - margin).floor() as i64;
    let hi =
        |a: [f64; 3]| (a.iter().copied().fold(f64::NEG_INFINITY, f64::max) + margin).ceil() as i64;
    Some(Setup {
        edges,
        ccw,
        bounds: [lo(xs), lo(ys), hi(xs), hi(ys)],
        clipped: clips.map(|c| c.is_some() && model.is_spec()),
    })
}

/// The tie rule of the integer-edge drivers in GL window coordinates. Each owns, besides left
/// edges, the horizontal edges of least y in its own rows (lp_setup_tri.c's top-left rule;
/// Vulkan 1.3 "Basic Polygon Rasterization", for lavapipe under zink and wgpu), except that
/// llvmpipe honours `bottom_edge_rule`, which Mesa's GL frontend sets for a window-system
/// buffer (st_atom_rasterizer.c: Y_0_TOP), and then owns those of greatest y; zink passes no
/// such rule to Vulkan. Rows counted from the top turn least y into GL's top edges.
/// wgpu's GL backend draws every target as a framebuffer object (no window-system buffer).
fn tie_rule(model: Model, driver: Driver, view: DriverView) -> TieRule {
    let window_system_buffer = view.default_framebuffer && model.api == Api::Gl;
    let owns_least_y = !(driver == Driver::Llvmpipe && window_system_buffer);
    let top_down = matches!(view.rows, Rows::TopDown { .. });
    if owns_least_y == top_down {
        TieRule::LeftTop
    } else {
        TieRule::LeftBottom
    }
}

/// sp_setup.c calc_det: `cross(v0 - v2, v1 - v2)` in binary32.
fn softpipe_det(p: &[[f32; 2]; 3]) -> f32 {
    let (ex, ey) = (p[0][0] - p[2][0], p[0][1] - p[2][1]);
    let (fx, fy) = (p[1][0] - p[2][0], p[1][1] - p[2][1]);
    ex * fy - ey * fx
}

/// GL 4.6 §14.6.1 with SUBPIXEL_BITS >= 4: each window coordinate is known to within its own
/// rounding; coordinates off the 1/16 grid may snap anywhere within half a 1/16 step.
/// How far snapping may move window coordinate `c` in spec mode: nowhere when it lies on the
/// 1/16 grid (every implementation with SUBPIXEL_BITS >= 4 snaps it to itself), else up to half
/// a 1/16 step.
pub fn snap_slack(c: f64) -> f64 {
    let on_grid = (c * 16.0).fract() == 0.0 && (c as f32) as f64 == c;
    if on_grid {
        0.0
    } else {
        MIN_SUBPIXEL_HALF_STEP
    }
}

fn spec_edges(v: &[WindowVertex; 3], clips: &[Option<EdgeClip>; 3]) -> (Edges, Option<bool>) {
    let boxed = |c: f64| -> (f64, f64) {
        let e = snap_slack(c);
        (c - e, c + e)
    };
    let b = v.map(|w| [boxed(w.x), boxed(w.y)]);
    // GL 4.6 §13.7: a vertex made by clipping is snapped like any other, from a computed position.
    let e = [0, 1, 2].map(|k| {
        let ends = [b[k], b[(k + 1) % 3]];
        let Some(clip) = &clips[k] else { return ends };
        [0, 1].map(|i| match clip.ends[i] {
            Some(p) => p.map(|c| (c - clip.slack, c + clip.slack)),
            None => ends[i],
        })
    });
    let area = interval_area(&b);
    let ccw = if area.0 > 0.0 {
        Some(true)
    } else if area.1 < 0.0 {
        Some(false)
    } else {
        None
    };
    // The triangle's own vertex boxes bound it; a clipped polygon is left unbounded here (its
    // corners need not be ends of the cut edges).
    let hull = if clips.iter().all(Option::is_none) {
        [0, 1].map(|i| {
            b.iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
                    (lo.min(v[i].0), hi.max(v[i].1))
                })
        })
    } else {
        [(f64::NEG_INFINITY, f64::INFINITY); 2]
    };
    (
        Edges::Interval {
            e: Box::new([true, false].map(|ccw| orient(&e, ccw))),
            hull,
        },
        ccw,
    )
}

type Iv = (f64, f64);

fn isub(a: Iv, b: Iv) -> Iv {
    (a.0 - b.1, a.1 - b.0)
}

fn imul(a: Iv, b: Iv) -> Iv {
    let p = [a.0 * b.0, a.0 * b.1, a.1 * b.0, a.1 * b.1];
    (
        p.iter().copied().fold(f64::INFINITY, f64::min),
        p.iter().copied().fold(f64::NEG_INFINITY, f64::max),
    )
}

/// Twice the signed area over the vertex boxes: a range holding every value it takes there,
/// exact where the interval bound leaves its sign open (only the sign is read). The area is
/// multilinear in the six coordinates (the p0x p0y terms cancel), so its extremes lie at the
/// boxes' corners; the interval bound decides most triangles first.
fn interval_area(b: &[[Iv; 2]; 3]) -> Iv {
    let area = |[p0x, p0y, p1x, p1y, p2x, p2y]: [f64; 6]| {
        (p1x - p0x) * (p2y - p0y) - (p2x - p0x) * (p1y - p0y)
    };
    let [p0, p1, p2] = b;
    let bound = isub(
        imul(isub(p1[0], p0[0]), isub(p2[1], p0[1])),
        imul(isub(p2[0], p0[0]), isub(p1[1], p0[1])),
    );
    if bound.0 > 0.0 || bound.1 < 0.0 {
        return bound;
    }
    corner_range(area, [p0[0], p0[1], p1[0], p1[1], p2[0], p2[1]])
}

/// The range of `f` over the box `b` when `f` is multilinear (degree at most one in each
/// coordinate): the least and greatest of its values at the 2^N corners.
fn corner_range<const N: usize>(f: impl Fn([f64; N]) -> f64, b: [Iv; N]) -> Iv {
    (0..1u32 << N).fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), corner| {
        let v = f(std::array::from_fn(|i| {
            if corner >> i & 1 == 0 {
                b[i].0
            } else {
                b[i].1
            }
        }));
        (lo.min(v), hi.max(v))
    })
}

impl Setup {
    /// Facing under glFrontFace (`front_is_ccw`).
    pub fn facing(&self, front_is_ccw: bool) -> Facing {
        match self.ccw {
            Some(ccw) if ccw == front_is_ccw => Facing::Front,
            Some(_) => Facing::Back,
            None => Facing::Either,
        }
    }

    /// Coverage of the centre of pixel (x, y), or `None` when outside.
    pub fn coverage(&self, x: i64, y: i64) -> Option<Coverage> {
        match &self.edges {
            Edges::Interval { e, hull } => {
                let p = [x as f64 + 0.5, y as f64 + 0.5];
                // GL 4.6 §14.6.1: a centre inside the polygon or on its boundary lies within the
                // hull of its vertices (a zero-area polygon's edge functions vanish everywhere).
                if (0..2).any(|i| p[i] < hull[i].0 || p[i] > hull[i].1) {
                    return None;
                }
                interval_coverage(e, self.ccw, x, y)
            }
            Edges::Fixed { edges } => fixed_coverage(edges, x, y),
            Edges::Spans { v, rows } => span_coverage(v, driver_row(*rows, y), x),
        }
    }
}

/// A directed edge in spec mode: from vertex `from` to `to`, the boxes of its ends `a` and
/// `b`, and the intervals of `b - a` in x and y.
#[derive(Debug, Clone, Copy)]
struct IntervalEdge {
    from: usize,
    to: usize,
    a: [Iv; 2],
    b: [Iv; 2],
    delta: [Iv; 2],
}

/// A triangle's edges taken counter-clockwise (index 0: as given, the triangle is
/// counter-clockwise) and clockwise (index 1: the edges in reverse, each reversed).
type OrientedEdges = [[IntervalEdge; 3]; 2];

/// The edges of `e` (the boxes of edge k's ends) in the order a triangle of winding `ccw`
/// tests them.
fn orient(e: &[[[Iv; 2]; 2]; 3], ccw: bool) -> [IntervalEdge; 3] {
    [0, 1, 2].map(|k| {
        let (from, to, [a, b]) = if ccw {
            (k, (k + 1) % 3, e[k])
        } else {
            let j = 2 - k;
            ((j + 1) % 3, j, [e[j][1], e[j][0]])
        };
        IntervalEdge {
            from,
            to,
            a,
            b,
            delta: [isub(b[0], a[0]), isub(b[1], a[1])],
        }
    })
}

/// Edge test in real arithmetic over the boxes of the edges' ends: inside when every edge
/// function is positive for every position in the boxes, outside when one is negative for all.
/// The edge function is multilinear in the ends' coordinates: where the interval bound leaves
/// its sign open, the exact range over the boxes' corners decides.
fn interval_coverage(e: &OrientedEdges, ccw: Option<bool>, x: i64, y: i64) -> Option<Coverage> {
    let p = (x as f64 + 0.5, y as f64 + 0.5);
    let Some(ccw) = ccw else {
        // The sign of the area is open: a pixel is a candidate only if it lies inside (or on)
        // the edges for one of the two orientations.
        let inside_either = [true, false]
            .into_iter()
            .any(|o| interval_coverage(e, Some(o), x, y).is_some());
        return inside_either.then_some(Coverage::Tie { edges: vec![] });
    };
    let mut ties = Vec::new();
    for edge in &e[if ccw { 0 } else { 1 }] {
        let (a, b) = (edge.a, edge.b);
        let mut f = edge_bound(edge, (p.0, p.0), (p.1, p.1));
        if f.0 <= 0.0 && f.1 >= 0.0 {
            let edge = |[ax, ay, bx, by]: [f64; 4]| (bx - ax) * (p.1 - ay) - (by - ay) * (p.0 - ax);
            f = corner_range(edge, [a[0], a[1], b[0], b[1]]);
        }
        if f.1 < 0.0 {
            return None;
        }
        if f.0 <= 0.0 {
            ties.push((edge.from, edge.to));
        }
    }
    Some(if ties.is_empty() {
        Coverage::Inside
    } else {
        Coverage::Tie { edges: ties }
    })
}

/// One directed edge of llvmpipe's triangle, counter-clockwise (y up): from `a`, direction
/// `(dx, dy)` in 24.8 fixed point, and whether a pixel centre exactly on it is covered.
#[derive(Debug, Clone, Copy)]
struct FixedEdge {
    a: [i64; 2],
    dx: i64,
    dy: i64,
    owns_ties: bool,
}

/// The edges of the snapped triangle `v` (twice its signed area `area`), oriented
/// counter-clockwise, with the tie rule applied to each.
fn fixed_edges(v: &[[i64; 2]; 3], area: i64, tie: TieRule) -> Edges {
    let order: [usize; 3] = if area > 0 { [0, 1, 2] } else { [0, 2, 1] };
    let edges = [0, 1, 2].map(|k| {
        let a = v[order[k]];
        let b = v[order[(k + 1) % 3]];
        let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
        // Interior on the left of each directed edge (counter-clockwise, y up): a left edge
        // runs downwards, a bottom edge rightwards, a top edge leftwards.
        let owns_ties = dy < 0
            || match tie {
                TieRule::LeftBottom => dy == 0 && dx > 0,
                TieRule::LeftTop => dy == 0 && dx < 0,
            };
        FixedEdge {
            a,
            dx,
            dy,
            owns_ties,
        }
    });
    Edges::Fixed { edges }
}

/// llvmpipe's integer edge functions (lp_setup_tri.c, lp_rast_tri.c) with its tie rule.
fn fixed_coverage(edges: &[FixedEdge; 3], x: i64, y: i64) -> Option<Coverage> {
    let (px, py) = (x * 256, y * 256);
    for edge in edges {
        let e = edge.dx * (py - edge.a[1]) - edge.dy * (px - edge.a[0]);
        if e < 0 || (e == 0 && !edge.owns_ties) {
            return None;
        }
    }
    Some(Coverage::Inside)
}

/// softpipe's span ([`crate::span`]) on the driver's row `row` (GL's bottom edges owned in a
/// framebuffer object, its top edges in a window-system buffer, whose rows count from the top).
fn span_coverage(v: &Spans, row: i64, x: i64) -> Option<Coverage> {
    let (start, end) = v.row(row)?;
    (start <= x && x < end).then_some(Coverage::Inside)
}

/// An edge's function over the box of pixel centres `px` x `py`, in interval arithmetic over
/// the boxes of its ends. Round-to-nearest is monotone, so the float bound over a box holds the
/// float bound at every centre inside it.
fn edge_bound(edge: &IntervalEdge, px: Iv, py: Iv) -> Iv {
    isub(
        imul(edge.delta[0], isub(py, edge.a[1])),
        imul(edge.delta[1], isub(px, edge.a[0])),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn window(p: [(f64, f64); 3]) -> [WindowVertex; 3] {
        p.map(|(x, y)| WindowVertex {
            x,
            y,
            z: 0.5,
            inv_w: 1.0,
        })
    }

    fn spec_setup(p: [(f64, f64); 3]) -> Option<Setup> {
        let v = window(p);
        setup(
            Model::GL_SPEC,
            &v,
            DriverView::framebuffer_object(&v),
            &[None; 3],
        )
    }

    #[test]
    fn snapping_moves_only_coordinates_off_the_sixteenth_grid() {
        for c in [0.0, 0.5, 0.0625, -3.5625, 100.0] {
            assert_eq!(snap_slack(c), 0.0, "{c}");
        }
        // Off the grid: a 1/32 step, a tenth; and on it in reals but not a binary32 value
        // (2^30 + 1/16 is 2^30 in binary32, which the driver's snap starts from).
        for c in [1.0 / 32.0, 0.1, -0.03, 1_073_741_824.062_5] {
            assert_eq!(snap_slack(c), MIN_SUBPIXEL_HALF_STEP, "{c}");
        }
    }

    #[test]
    fn interval_arithmetic_bounds_every_combination() {
        assert_eq!(isub((1.0, 2.0), (0.5, 3.0)), (-2.0, 1.5));
        assert_eq!(imul((2.0, 3.0), (-1.0, 4.0)), (-3.0, 12.0));
        assert_eq!(imul((-2.0, -1.0), (-3.0, 5.0)), (-10.0, 6.0));
    }

    /// A thin triangle off the grid: the interval bound of its area, (1/32 boxes)
    /// [-0.328, 2.728], leaves the sign open, but its exact range over the boxes' corners is
    /// [0.178, 2.222]: counter-clockwise whatever the snapping.
    #[test]
    fn the_exact_area_range_decides_what_the_interval_bound_leaves_open() {
        let p = [(0.1, 0.1), (8.1, 0.2), (16.1, 0.45)];
        let e = MIN_SUBPIXEL_HALF_STEP;
        let b = p.map(|(x, y)| [(x - e, x + e), (y - e, y + e)]);
        let (lo, hi) = interval_area(&b);
        assert!((lo - 0.178125).abs() < 1e-12 && (hi - 2.221875).abs() < 1e-12);
        assert_eq!(spec_setup(p).unwrap().ccw, Some(true));
        // Drawn the other way round: clockwise.
        assert_eq!(spec_setup([p[0], p[2], p[1]]).unwrap().ccw, Some(false));
        // A bound that ends exactly at zero (box ends on the 1/16 grid, exact arithmetic),
        // [0, 0.0547], where the exact range is [0.0078, 0.0469]: still decided.
        let tiny = [
            (1.0 / 32.0, 1.0 / 32.0),
            (5.0 / 32.0, 3.0 / 32.0),
            (1.0 / 32.0, 7.0 / 32.0),
        ];
        let b = tiny.map(|(x, y)| [(x - e, x + e), (y - e, y + e)]);
        assert_eq!(interval_area(&b), (0.0078125, 0.046875));
        assert_eq!(spec_setup(tiny).unwrap().ccw, Some(true));
        assert_eq!(
            spec_setup([tiny[0], tiny[2], tiny[1]]).unwrap().ccw,
            Some(false)
        );
        // With the third vertex lower the exact range holds zero: the facing is open.
        let open = [(0.1, 0.1), (8.1, 0.2), (16.1, 0.4)];
        assert_eq!(spec_setup(open).unwrap().ccw, None);
    }

    /// Vertices on the grid with zero area: the area is exactly 0, neither sign.
    #[test]
    fn a_zero_area_triangle_on_the_grid_has_no_facing_in_spec_mode() {
        let s = spec_setup([(0.5, 0.5), (2.5, 1.5), (4.5, 2.5)]).unwrap();
        assert_eq!(s.ccw, None);
        assert_eq!(s.facing(true), Facing::Either);
    }

    /// sp_setup.c takes the facing from calc_det's sign (`det < 0`) and the spans from its own
    /// area over the vertices sorted by y: for this sliver the first is exactly 0 in binary32
    /// and the second 7.6e-6, so softpipe rasterizes it with det 0 taken as not negative
    /// (counter-clockwise in a framebuffer object's rows).
    #[test]
    fn softpipe_takes_a_zero_determinant_as_not_negative() {
        let p = [
            [1.934_239_4_f32, 12.640_464],
            [5.323_123, 22.733_833],
            [11.543_751, 41.261_2],
        ];
        assert_eq!(softpipe_det(&p), 0.0);
        let v = window(p.map(|[x, y]| (x as f64, y as f64)));
        let s = setup(
            Model::profile(Driver::Softpipe),
            &v,
            DriverView::framebuffer_object(&v),
            &[None; 3],
        )
        .unwrap();
        assert_eq!(s.ccw, Some(true));
    }
}
