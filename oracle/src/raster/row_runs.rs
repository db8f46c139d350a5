//! Which pixels of a row a triangle may cover ([`Setup::row_runs`]), so that coverage is
//! queried only there: solved exactly for the integer edge functions, softpipe's own span, and
//! in spec mode blocks of the row dropped where an edge's interval bound is below zero.

use super::*;

/// Spec-mode blocks of at most this many pixels are queried pixel by pixel.
const LEAF_PIXELS: i64 = 4;

/// Edges whose coordinates reach past this are not culled by blocks: their interval products
/// could overflow, where a NaN would hide from the bound's `min`/`max`.
const CULL_LIMIT: f64 = 1e100;

impl Setup {
    /// The pixels of row `y` within `x0..x1` that [`Setup::coverage`] may cover, as increasing
    /// runs `[a, b)` written to `runs`: a superset of the covered pixels (ties count as
    /// covered), so querying coverage only there finds every fragment the whole row would.
    pub fn row_runs(&self, y: i64, x0: i64, x1: i64, runs: &mut Vec<(i64, i64)>) {
        runs.clear();
        if x0 >= x1 {
            return;
        }
        let (a, b) = match &self.edges {
            Edges::Interval { e, hull } => {
                // Only centres within the hull may be covered (see `coverage`).
                let cy = y as f64 + 0.5;
                if cy < hull[1].0 || cy > hull[1].1 {
                    return;
                }
                let (lo, hi) = ((hull[0].0 - 0.5).ceil(), (hull[0].1 - 0.5).floor() + 1.0);
                let a = if lo > x0 as f64 { lo as i64 } else { x0 };
                let b = if hi < x1 as f64 { hi as i64 } else { x1 };
                if a >= b {
                    return;
                }
                return interval_runs(e, self.ccw, y, (a, b), runs);
            }
            Edges::Fixed { edges } => match fixed_span(edges, y) {
                Some(span) => span,
                None => return,
            },
            Edges::Spans { v, rows } => match v.row(driver_row(*rows, y)) {
                Some(span) => span,
                None => return,
            },
        };
        let (a, b) = (a.max(x0), b.min(x1));
        if a < b {
            runs.push((a, b));
        }
    }
}

/// The x range `[a, b)` of row `y` where every llvmpipe edge function is at least zero (ties
/// included), or `None` when none is: `e(x) = c - 256 dy x` solved exactly in integers.
fn fixed_span(edges: &[FixedEdge; 3], y: i64) -> Option<(i64, i64)> {
    let py = y as i128 * 256;
    let (mut lo, mut hi) = (i64::MIN as i128, i64::MAX as i128);
    for edge in edges {
        let (dx, dy) = (edge.dx as i128, edge.dy as i128);
        let c = dx * (py - edge.a[1] as i128) + dy * edge.a[0] as i128;
        let k = 256 * dy;
        match dy.signum() {
            0 if c < 0 => return None,
            0 => {}
            1 => hi = hi.min(c.div_euclid(k) + 1),
            _ => lo = lo.max(-c.div_euclid(-k)),
        }
    }
    (lo < hi).then(|| {
        (
            lo.max(i64::MIN as i128) as i64,
            hi.min(i64::MAX as i128) as i64,
        )
    })
}

/// Spec mode's runs of row `y` within `x0..x1`: blocks of the row are dropped where, for every
/// winding the triangle may have, some edge's bound over the block is below zero (then
/// [`interval_coverage`] finds every centre of it outside that edge), halved until a block is
/// small or inside every edge.
fn interval_runs(
    e: &OrientedEdges,
    ccw: Option<bool>,
    y: i64,
    (x0, x1): (i64, i64),
    runs: &mut Vec<(i64, i64)>,
) {
    let windings: &[usize] = match ccw {
        Some(true) => &[0],
        Some(false) => &[1],
        None => &[0, 1],
    };
    let within = |c: Iv| c.0.abs() < CULL_LIMIT && c.1.abs() < CULL_LIMIT;
    let cullable = e[0]
        .iter()
        .all(|edge| edge.a.iter().chain(&edge.b).all(|c| within(*c)));
    // (Pixel bounds are i64: at most 2^63, far inside the limit.)
    if !cullable {
        runs.push((x0, x1));
        return;
    }
    let py = (y as f64 + 0.5, y as f64 + 0.5);
    interval_blocks(e, windings, py, (x0, x1), runs);
}

/// See [`interval_runs`]: block `a..b` of the row at `py`.
fn interval_blocks(
    e: &OrientedEdges,
    windings: &[usize],
    py: Iv,
    (a, b): (i64, i64),
    runs: &mut Vec<(i64, i64)>,
) {
    let px = (a as f64 + 0.5, (b - 1) as f64 + 0.5);
    let (mut may_cover, mut inside) = (false, false);
    for &w in windings {
        let mut all_inside = true;
        let outside = e[w].iter().any(|edge| {
            let f = edge_bound(edge, px, py);
            all_inside &= f.0 > 0.0;
            f.1 < 0.0
        });
        may_cover |= !outside;
        inside |= !outside && all_inside;
    }
    if !may_cover {
        return;
    }
    if inside || b - a <= LEAF_PIXELS {
        match runs.last_mut() {
            Some(last) if last.1 == a => last.1 = b,
            _ => runs.push((a, b)),
        }
        return;
    }
    let m = a + (b - a) / 2;
    interval_blocks(e, windings, py, (a, m), runs);
    interval_blocks(e, windings, py, (m, b), runs);
}

#[cfg(test)]
mod row_runs_tests {
    use super::*;
    use crate::model::Api;

    /// A small deterministic generator (64-bit LCG, high bits).
    struct Lcg(u64);

    impl Lcg {
        fn unit(&mut self) -> f64 {
            self.0 = self
                .0
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (self.0 >> 11) as f64 / (1u64 << 53) as f64
        }

        /// A window coordinate: on the 1/16 grid, off it, or at a pixel centre.
        fn coordinate(&mut self) -> f64 {
            let c = -6.0 + 76.0 * self.unit();
            match (self.unit() * 3.0) as u32 {
                0 => (c * 16.0).round() / 16.0,
                1 => c.floor() + 0.5,
                _ => c,
            }
        }
    }

    fn vertex(x: f64, y: f64) -> WindowVertex {
        WindowVertex {
            x,
            y,
            z: 0.5,
            inv_w: 1.0,
        }
    }

    /// Triangles of every kind the generator reaches: general, slivers whose facing the spec
    /// leaves open, and ones with an edge on a pixel-centre row or column.
    fn triangle(rng: &mut Lcg, k: usize) -> [WindowVertex; 3] {
        let p = [0; 3].map(|_| (rng.coordinate(), rng.coordinate()));
        let [a, b, mut c] = p;
        match k % 4 {
            // Nearly collinear: c on the segment ab, moved by less than the snapping slack.
            1 => {
                let t = rng.unit();
                let d = (rng.unit() - 0.5) / 20.0;
                c = (a.0 + t * (b.0 - a.0) + d, a.1 + t * (b.1 - a.1) - d);
            }
            // A horizontal edge.
            2 => c.1 = b.1,
            _ => {}
        }
        [a, b, c].map(|(x, y)| vertex(x, y))
    }

    fn models() -> Vec<Model> {
        let mut m: Vec<Model> = [
            Driver::Llvmpipe,
            Driver::Softpipe,
            Driver::Zink,
            Driver::Lavapipe,
        ]
        .into_iter()
        .map(Model::profile)
        .collect();
        m.push(Model::GL_SPEC);
        m.push(Model::spec(Api::Vulkan));
        m
    }

    /// What a run may hold beyond the covered pixels: for the integer edge functions only
    /// pixel centres on an edge (every function at least 0), for softpipe nothing, in spec
    /// mode only centres within the vertices' hull.
    fn assert_runs_are_tight(setup: &Setup, y: i64, runs: &[(i64, i64)]) {
        let pixels = runs.iter().flat_map(|&(a, b)| a..b);
        match &setup.edges {
            Edges::Fixed { edges } => {
                for x in pixels {
                    let (px, py) = (x * 256, y * 256);
                    let on_or_inside = edges
                        .iter()
                        .all(|e| e.dx * (py - e.a[1]) - e.dy * (px - e.a[0]) >= 0);
                    assert!(on_or_inside, "pixel ({x}, {y}) outside an edge in {runs:?}");
                }
            }
            Edges::Spans { .. } => {
                for x in pixels {
                    assert!(setup.coverage(x, y).is_some(), "({x}, {y}) in {runs:?}");
                }
            }
            Edges::Interval { hull, .. } => {
                let cy = y as f64 + 0.5;
                assert!(runs.is_empty() || (hull[1].0 <= cy && cy <= hull[1].1));
                for x in pixels {
                    let cx = x as f64 + 0.5;
                    assert!(
                        hull[0].0 <= cx && cx <= hull[0].1,
                        "({x}, {y}) off the hull"
                    );
                }
            }
        }
    }

    /// Triangles with a vertex near, past or at infinity (past the culling limit their edges
    /// are not culled by blocks, whose interval products could overflow): the runs still hold
    /// every covered pixel. (These triangles do not show the limit is needed: they pass with it
    /// removed too.)
    #[test]
    fn runs_of_triangles_reaching_far_hold_every_covered_pixel() {
        let mut runs = Vec::new();
        for far in [1e99, 1e101, 1e200, f64::INFINITY, -1e200] {
            for v in [
                [vertex(2.5, 2.5), vertex(60.3, 5.5), vertex(far, 60.1)],
                [vertex(2.5, 2.5), vertex(30.2, far), vertex(60.3, 5.5)],
            ] {
                for reversed in [false, true] {
                    let v = if reversed { [v[0], v[2], v[1]] } else { v };
                    let view = DriverView::framebuffer_object(&v);
                    let Some(setup) = setup(Model::GL_SPEC, &v, view, &[None; 3]) else {
                        continue;
                    };
                    for y in -4..68 {
                        setup.row_runs(y, -4, 68, &mut runs);
                        for x in -4..68 {
                            if setup.coverage(x, y).is_some() {
                                assert!(
                                    runs.iter().any(|r| r.0 <= x && x < r.1),
                                    "{far}: ({x}, {y}) covered, not in {runs:?}"
                                );
                            }
                        }
                    }
                }
            }
        }
    }

    /// Every pixel that `coverage` covers lies in a run of its row, under every model, for
    /// several thousand triangles (spec mode with and without a clipped edge); and the runs
    /// leave pixels out, so the test sees them drop something.
    #[test]
    fn runs_hold_every_covered_pixel() {
        let mut rng = Lcg(7);
        let (mut covered, mut queried, mut boxed) = (0usize, 0usize, 0usize);
        let mut runs = Vec::new();
        for k in 0..3000 {
            let v = triangle(&mut rng, k);
            let clip = EdgeClip {
                ends: [Some([rng.coordinate(), rng.coordinate()]), None],
                slack: 0.04,
            };
            let clips = match k % 5 {
                4 => [None, Some(clip), None],
                _ => [None, None, None],
            };
            for model in models() {
                let window_system = DriverView {
                    default_framebuffer: true,
                    rows: Rows::TopDown { height: 64 },
                    y: v.map(|w| (64.0 - w.y) as f32),
                };
                for view in [DriverView::framebuffer_object(&v), window_system] {
                    let Some(setup) = setup(model, &v, view, &clips) else {
                        continue;
                    };
                    let [x0, y0, x1, y1] = setup.bounds;
                    for y in y0..y1 {
                        setup.row_runs(y, x0, x1, &mut runs);
                        assert!(runs.windows(2).all(|w| w[0].1 < w[1].0));
                        assert!(runs.iter().all(|r| x0 <= r.0 && r.0 < r.1 && r.1 <= x1));
                        boxed += (x1 - x0) as usize;
                        queried += runs.iter().map(|r| (r.1 - r.0) as usize).sum::<usize>();
                        assert_runs_are_tight(&setup, y, &runs);
                        for x in x0..x1 {
                            if setup.coverage(x, y).is_some() {
                                covered += 1;
                                assert!(
                                    runs.iter().any(|r| r.0 <= x && x < r.1),
                                    "{model:?} triangle {k} pixel ({x}, {y}) covered, not in {runs:?}"
                                );
                            }
                        }
                    }
                }
            }
        }
        assert!(
            covered > 0 && queried < boxed / 2 + covered,
            "{covered} {queried} {boxed}"
        );
    }
}
