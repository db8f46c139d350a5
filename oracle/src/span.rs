//! softpipe's triangle rasterizer (sp_setup.c): the vertices sorted by y, three edges stepped
//! row by row in binary32 and each row's span taken by truncation, in the driver's rows (a
//! window-system buffer's count from the top). GL 4.6 §14.6.1 leaves the tie rule to the
//! implementation: a row is spanned when its centre lies in `[ymin, ymax)` of the driver's y
//! and pixel x when `(int)(xl + 0.5) <= x < (int)(xr + 0.5)`, so softpipe owns right edges and
//! the edges of least y in its rows (it reads no `bottom_edge_rule`).

use crate::interpolate::setup_order;
use crate::model::Driver;

/// GL's pixel centres (sp_setup.c `pixel_offset` under `half_pixel_center`).
const PIXEL_OFFSET: f32 = 0.5;

/// One edge as setup_tri_edges leaves it: its first row `sy`, its number of rows `lines`, its
/// x at that row's centre plus the pixel offset `sx`, and `dxdy`.
#[derive(Debug, Clone, Copy)]
struct Edge {
    sx: f32,
    sy: f32,
    dxdy: f32,
    lines: i32,
}

impl Edge {
    /// The edge from `(x, y)` (already offset) with direction `(dx, dy)`, starting on row
    /// `sy` and ending before `end_y` (offset).
    fn new(x: f32, y: f32, sy: f32, end_y: f32, (dx, dy): (f32, f32)) -> Edge {
        let dxdy = if dy != 0.0 { dx / dy } else { 0.0 };
        Edge {
            sx: x + (sy - y) * dxdy,
            sy,
            dxdy,
            lines: (end_y - sy).ceil() as i32,
        }
    }

    /// subtriangle's x on its row `i`, truncated as C's `(int)` does.
    fn x(&self, i: i32) -> i64 {
        (self.sx + i as f32 * self.dxdy) as i64
    }

    /// The edge after subtriangle stepped it over `lines` rows.
    fn advanced(self, lines: i32) -> Edge {
        Edge {
            sx: self.sx + lines as f32 * self.dxdy,
            sy: self.sy + lines as f32,
            ..self
        }
    }
}

/// One half of the triangle (sp_setup.c subtriangle): its left and right edges and its rows.
#[derive(Debug, Clone, Copy)]
struct Half {
    left: Edge,
    right: Edge,
    lines: i32,
}

/// A triangle set up for softpipe's spans: its lower and upper halves in the driver's rows.
#[derive(Debug, Clone, Copy)]
pub struct Spans {
    halves: [Half; 2],
}

impl Spans {
    /// sp_setup.c setup_sort_vertices and setup_tri_edges for the window positions `v` (x and
    /// the driver's y); `None` when the triangle is culled for a non-finite 1 / area.
    pub fn new(v: &[[f32; 2]; 3]) -> Option<Spans> {
        let [vmin, vmid, vmax] = setup_order(Driver::Softpipe, v).map(|k| v[k]);
        let d = |a: [f32; 2], b: [f32; 2]| (b[0] - a[0], b[1] - a[1]);
        let (bot, maj, top) = (d(vmin, vmid), d(vmin, vmax), d(vmid, vmax));
        let one_over_area = 1.0 / (maj.0 * bot.1 - bot.0 * maj.1);
        if !one_over_area.is_finite() {
            return None;
        }
        let (min_x, mid_x) = (vmin[0] + PIXEL_OFFSET, vmid[0] + PIXEL_OFFSET);
        let min_y = vmin[1] - PIXEL_OFFSET;
        let mid_y = vmid[1] - PIXEL_OFFSET;
        let max_y = vmax[1] - PIXEL_OFFSET;
        let emaj = Edge::new(min_x, min_y, min_y.ceil(), max_y, maj);
        let etop = Edge::new(mid_x, mid_y, mid_y.ceil(), max_y, top);
        let ebot = Edge::new(min_x, min_y, min_y.ceil(), mid_y, bot);
        // sp_setup_tri: the major edge on the left when 1 / area is negative; the second half
        // continues the major edge where the first left it.
        let emaj_after = emaj.advanced(ebot.lines);
        let halves = if one_over_area < 0.0 {
            [
                Half {
                    left: emaj,
                    right: ebot,
                    lines: ebot.lines,
                },
                Half {
                    left: emaj_after,
                    right: etop,
                    lines: etop.lines,
                },
            ]
        } else {
            [
                Half {
                    left: ebot,
                    right: emaj,
                    lines: ebot.lines,
                },
                Half {
                    left: etop,
                    right: emaj_after,
                    lines: etop.lines,
                },
            ]
        };
        Some(Spans { halves })
    }

    /// The span `[start, end)` of the driver's row `row`, or `None` when no half has that row.
    pub fn row(&self, row: i64) -> Option<(i64, i64)> {
        self.halves.iter().find_map(|h| {
            let sy = h.left.sy as i64;
            let i = row - sy;
            (0..h.lines as i64)
                .contains(&i)
                .then(|| (h.left.x(i as i32), h.right.x(i as i32)))
        })
    }
}
