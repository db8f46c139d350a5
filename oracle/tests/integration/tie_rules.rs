//! Each profile's tie rule (GL 4.6 §14.6.1: a pixel centre on a shared edge is covered by
//! exactly one of the triangles) on the default framebuffer and in a framebuffer object. The
//! drivers apply their rule in their own rows: Mesa's GL frontend numbers a window-system
//! buffer's rows from the top, and wgpu numbers every target's rows from the top, so a rule
//! that owns the edges of least y in the driver's rows owns GL's top edges there. Expected
//! coverage derived by hand from each driver's rule (docs/drivers.md, "Rasterization").

use std::ops::RangeInclusive;

use crate::raster::counts;
use umbra_cases::conformance::kit::*;
use umbra_cases::ir::*;
use umbra_oracle::{Api, Driver, Model};

/// wgpu's GL backend on llvmpipe: the llvmpipe profile under Vulkan rules.
const WGPU_GL: Model = Model {
    api: Api::Vulkan,
    ..Model::profile(Driver::Llvmpipe)
};

/// Stencil cleared to 0 and incremented by every fragment, `draw`, stencil read back: on an
/// 8x8 default framebuffer, or (`fbo`) in an 8x8 framebuffer object (RGBA8 texture and a
/// D24S8 renderbuffer).
fn counted(w: u32, h: u32, fbo: bool, draw: Command) -> Scene {
    let incr = StencilFace {
        dppass: StencilOp::Incr,
        ..StencilFace::default()
    };
    let mut s = test_scene(w, h, vec![]);
    if fbo {
        s.textures.push(texture(Format::Rgba8, w, h, 1));
        s.renderbuffers
            .push(renderbuffer(Format::Depth24Stencil8, w, h));
        s.framebuffers.push(kit_fbo());
        s.commands
            .push(Command::BindFramebuffer(FramebufferRef::Fbo(0)));
        s.commands.push(viewport(w, h));
    }
    s.commands.extend([
        clear(None, None, Some(0)),
        stencil_both(incr),
        draw,
        Command::ReadBack(ReadBuffer::Stencil),
    ]);
    s
}

fn kit_fbo() -> Framebuffer {
    fbo(vec![
        (AttachmentPoint::Color(0), tex(0, 0)),
        (AttachmentPoint::DepthStencil, Attachment::Renderbuffer(0)),
    ])
}

/// The quad [2.5, 5.5]^2 split on its diagonal (corners on pixel centres: its four edges and
/// the diagonal run through centres), counted.
fn tie_quad(fbo: bool) -> Scene {
    let v = quad(8, 8, [2.5, 2.5, 5.5, 5.5], 0.5, Winding::Ccw);
    counted(8, 8, fbo, flat(v, [1.0; 4]))
}

/// Which pixels the tie quad covers under each model: the columns and the rows (GL rows) it
/// covers exactly once; nothing else is covered, nothing twice.
struct Expected {
    model: Model,
    columns: RangeInclusive<u32>,
    fbo_rows: RangeInclusive<u32>,
    default_rows: RangeInclusive<u32>,
}

/// Centres 2.5 lie on the quad's left and bottom edges, 5.5 on its right and top ones. Owning
/// left edges gives columns 2..=4, right edges 3..=5; owning GL's bottom edges rows 2..=4, top
/// edges 3..=5.
fn expected() -> [Expected; 5] {
    [
        // lp_setup_tri.c: left edges and those of least y in its rows (GL's bottom in an FBO);
        // on the pbuffer the GL frontend sets bottom_edge_rule (rows from the top, edges of
        // greatest y owned): GL's bottom again.
        Expected {
            model: Model::profile(Driver::Llvmpipe),
            columns: 2..=4,
            fbo_rows: 2..=4,
            default_rows: 2..=4,
        },
        // Vulkan's top-left rule in the driver's rows, bottom_edge_rule not passed on: GL's
        // bottom in an FBO, GL's top on the pbuffer (rows from the top).
        Expected {
            model: Model::profile(Driver::Zink),
            columns: 2..=4,
            fbo_rows: 2..=4,
            default_rows: 3..=5,
        },
        // sp_setup.c: a row is spanned when its centre is in [ymin, ymax) of the driver's y, a
        // pixel when (int)(xl + 0.5) <= x < (int)(xr + 0.5): right edges and those of least
        // driver y; bottom_edge_rule is not read, so on the pbuffer GL's top edges.
        Expected {
            model: Model::profile(Driver::Softpipe),
            columns: 3..=5,
            fbo_rows: 2..=4,
            default_rows: 3..=5,
        },
        // wgpu numbers every target's rows from the top: the top-left rule owns GL's top.
        Expected {
            model: Model::profile(Driver::Lavapipe),
            columns: 2..=4,
            fbo_rows: 3..=5,
            default_rows: 3..=5,
        },
        // wgpu's GL backend draws into framebuffer objects (llvmpipe's top-left rule, no
        // bottom_edge_rule) with y flipped: GL's top in the scene's rows, on either target.
        Expected {
            model: WGPU_GL,
            columns: 2..=4,
            fbo_rows: 3..=5,
            default_rows: 3..=5,
        },
    ]
}

fn assert_covers(scene: &Scene, e: &Expected, rows: &RangeInclusive<u32>, target: &str) {
    let c = counts(scene, e.model);
    for (y, row) in c.iter().enumerate() {
        for (x, v) in row.iter().enumerate() {
            let inside = e.columns.contains(&(x as u32)) && rows.contains(&(y as u32));
            let want = if inside { 1.0 } else { 0.0 };
            assert_eq!(*v, want, "{:?} {target} ({x},{y})", e.model);
        }
    }
}

#[test]
fn each_profile_owns_its_edges_on_the_default_framebuffer() {
    let scene = tie_quad(false);
    for e in expected() {
        assert_covers(&scene, &e, &e.default_rows, "default framebuffer");
    }
}

#[test]
fn each_profile_owns_its_edges_in_a_framebuffer_object() {
    let scene = tie_quad(true);
    for e in expected() {
        assert_covers(&scene, &e, &e.fbo_rows, "framebuffer object");
    }
}

/// clip-vertices-far-outside's second triangle on 16x8: (100000, 1), (3, 25000), (1, 0.5).
/// Clipping at x = w puts a new vertex at window (16, 0.500075) (GL rows; 7.499925 in wgpu-gl's
/// rows from the top), 0.0192 of a 1/256 step from row 0's centre, onto which llvmpipe snaps it:
/// the edge from (1, 0.5) becomes horizontal through the centres of row 0, the triangle's bottom
/// edge in GL's rows. llvmpipe under GL owns it (pixels 1..=15 of row 0 counted once); under
/// wgpu-gl it is the edge of greatest y in the driver's rows, not owned (row 0 left at 0). The
/// stack's 15 stencil texels that differed from the wgpu-gl profile were these.
#[test]
fn a_clipped_edge_snapped_horizontal_is_tied_by_each_stacks_rule() {
    let v = |x: f32, y: f32| vertex(16, 8, x, y, 0.4, vec![]);
    let tri = vec![v(100000.0, 1.0), v(3.0, 25000.0), v(1.0, 0.5)];
    // Whether row 0's edge is owned on the default framebuffer and in an FBO: zink on the
    // pbuffer owns GL's top edges, as above.
    for (model, on_default, on_fbo) in [
        (Model::profile(Driver::Llvmpipe), true, true),
        (Model::profile(Driver::Zink), false, true),
        (WGPU_GL, false, false),
    ] {
        for (fbo, owned) in [(false, on_default), (true, on_fbo)] {
            let c = counts(&counted(16, 8, fbo, flat(tri.clone(), [1.0; 4])), model);
            for (x, v) in c[0].iter().enumerate() {
                let want = if owned && (1..=15).contains(&x) {
                    1.0
                } else {
                    0.0
                };
                assert_eq!(*v, want, "{model:?} fbo {fbo} ({x},0)");
            }
            // Row 1 lies inside the triangle from x = 1.00008 to 16: pixels 1..=15.
            let row1: Vec<f64> = (0..16).map(|x| f64::from(x >= 1)).collect();
            assert_eq!(c[1], row1, "{model:?} fbo {fbo} row 1");
        }
    }
}

/// softpipe steps each edge from its first row in binary32 (sp_setup.c setup_tri_edges,
/// subtriangle), in a 32x32 FBO: the triangle (3, 0), (20.375, 0), (20.375, 17.375). Its
/// major edge, from (3, 0) to (20.375, 17.375), is on the left; dx/dy = 1, and on row 0
/// `sx = (3 + 0.5) + (0 - (0 - 0.5)) * 1 = 4`, so row 4 starts at (int)(4 + 4 * 1) = 8: the
/// centre (7.5, 4.5) on that left edge is not covered. The right edge x = 20.375 ends the row
/// at (int)(20.875) = 20. (The edge evaluated at the row's centre instead, 3 + (4.5 / 17.375)
/// * 17.375, is 7.4999995 in binary32 and would cover pixel 7.)
#[test]
fn softpipe_steps_its_edges_from_their_first_row() {
    let v = |x: f32, y: f32| vertex(32, 32, x, y, 0.5, vec![]);
    let tri = vec![v(3.0, 0.0), v(20.375, 0.0), v(20.375, 17.375)];
    let c = counts(
        &counted(32, 32, true, flat(tri, [1.0; 4])),
        Model::profile(Driver::Softpipe),
    );
    let row4: Vec<f64> = (0..32).map(|x| f64::from((8..=19).contains(&x))).collect();
    assert_eq!(c[4], row4);
}
