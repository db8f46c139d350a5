//! softpipe's colour tile cache in its profile: blending reads the values the cache holds
//! (the corpus scenes measured on softpipe), and a flush makes it read the stored values.

use umbra_cases::conformance::kit::corpus_scene;
use umbra_cases::ir::{Clear, Command};
use umbra_oracle::{predict, Driver, Model};

/// The first read-back's texel (0, 0), raw.
fn first_texel(scene: &umbra_cases::ir::Scene, model: Model) -> Vec<f64> {
    let p = predict(scene, model);
    let t = p.readbacks[0].plane.texel(0, 0);
    assert!(t.is_exact(), "{t:?}");
    t.alternatives[0].value.iter().map(|r| r.lo).collect()
}

#[test]
fn softpipe_blends_with_the_clear_colour_it_holds() {
    // Clear (-0.5, 1.5, 0.25, 0.5), then ReverseSubtract One One with (0.25, 0.25, 0, 0):
    // G = 1.5 - 0.25 = 1.25 -> 255 on softpipe (it holds 1.5, measured), 1 - 0.25 -> 191 when
    // blending reads the stored 255 (llvmpipe, and the spec).
    let s = corpus_scene("softpipe-unorm-blend-reads-unclamped-clear.ron");
    assert_eq!(first_texel(&s, Model::profile(Driver::Softpipe))[1], 255.0);
    assert_eq!(first_texel(&s, Model::profile(Driver::Llvmpipe))[1], 191.0);
}

#[test]
fn a_one_aspect_depth_stencil_clear_flushes_the_cache() {
    // The same after a stencil-only clear between the colour clear and the draw: softpipe maps
    // the depth/stencil image to clear one aspect, which writes the colour tiles back
    // (measured), so the blend reads the stored 255: 191.
    let mut s = corpus_scene("softpipe-unorm-blend-reads-unclamped-clear.ron");
    let stencil_only = Command::Clear(Clear {
        color: None,
        depth: None,
        stencil: Some(0),
    });
    s.commands.insert(1, stencil_only);
    assert_eq!(first_texel(&s, Model::profile(Driver::Softpipe))[1], 191.0);
}

#[test]
fn softpipe_blends_snorm_with_the_clear_colour_it_holds() {
    // ONE, ONE ADD of G 0.75 over a clear of G -0.25 into RGBA8_SNORM: softpipe holds -0.25
    // (measured), 0.5 * 127 = 63.5 rounds half away to 64; after a read-back it reads the
    // stored -32 as -32/127, 0.498 * 127 = 63.25 -> 63. llvmpipe blends the stored -32 both
    // times, in 8-bit integers: RNE(0.75 * 127) = 95, 95 - 32 = 63.
    let s = corpus_scene("measured-softpipe-snorm-tile-cache.ron");
    let green = |m: Model, x: u32| {
        let p = predict(&s, m);
        let t = p.readbacks[1].plane.texel(x, 0);
        assert!(t.is_exact(), "{t:?}");
        t.alternatives[0].value[1].lo
    };
    let softpipe = Model::profile(Driver::Softpipe);
    assert_eq!((green(softpipe, 0), green(softpipe, 1)), (64.0, 63.0));
    let llvmpipe = Model::profile(Driver::Llvmpipe);
    assert_eq!((green(llvmpipe, 0), green(llvmpipe, 1)), (63.0, 63.0));
}

/// An RGBA16F framebuffer with a D24S8 one, `clear`, then ONE, ONE ADD of 0.00006 in red.
fn half_float_scene(clear: &str) -> umbra_cases::ir::Scene {
    let text = format!(
        "(name: \"half-float-held\", group: \"blend\", default_framebuffer: (width: 1, height: 1),
          renderbuffers: [(format: Rgba16f, width: 1, height: 1),
                          (format: Depth24Stencil8, width: 1, height: 1)],
          framebuffers: [(attachments: [(Color(0), Renderbuffer(0)), (DepthStencil, Renderbuffer(1))])],
          commands: [BindFramebuffer(Fbo(0)), {clear},
            Blend(draw_buffer: None, state: (enabled: true,
              color: (equation: Add, src: One, dst: One), alpha: (equation: Add, src: One, dst: One))),
            Draw((vertices: [(position: (-1.0, -1.0, 0.5, 1.0)), (position: (3.0, -1.0, 0.5, 1.0)),
                             (position: (-1.0, 3.0, 0.5, 1.0))],
                  program: Outputs([Constant((0.00006, 0.0, 0.0, 0.0))]))),
            ReadBack(Color)])"
    );
    umbra_cases::load::parse(&text, "half_float_scene").expect("the scene parses")
}

#[test]
fn softpipe_holds_half_float_tiles_in_binary32() {
    // binary16 near 0.1 steps by 2^-14: 1638 * 2^-14 = 0.0999755859375 is what a clear of 0.1
    // stores (truncated), 1639 * 2^-14 the next. softpipe holds 0.1 and blends 0.1 + 0.00006 =
    // 0.10006, 1639.4 steps, stored 1639 (measured); from the stored value, 0.0999756 + 0.00006
    // is 1638.98 steps, stored 1638 (llvmpipe, and softpipe once the cache is written back: a
    // glClear of colour and stencil writes it back after clearing the colour when the
    // depth/stencil image was cleared before, measured; not when it never was).
    let red = |s: &umbra_cases::ir::Scene, m: Model| first_texel(s, m)[0];
    let held = half_float_scene("Clear((color: Some((0.1, 0.1, 0.1, 0.1))))");
    let one_aspect = "Clear((color: Some((0.1, 0.1, 0.1, 0.1)), stencil: Some(0)))";
    let fresh = half_float_scene(one_aspect);
    let all = "Clear((color: Some((0.5, 0.5, 0.5, 0.5)), depth: Some(1.0), stencil: Some(0)))";
    let flushed = half_float_scene(&format!("{all}, {one_aspect}"));
    let (step, softpipe) = (2f64.powi(-14), Model::profile(Driver::Softpipe));
    assert_eq!(red(&held, softpipe), 1639.0 * step);
    assert_eq!(red(&fresh, softpipe), 1639.0 * step);
    assert_eq!(red(&flushed, softpipe), 1638.0 * step);
    assert_eq!(red(&held, Model::profile(Driver::Llvmpipe)), 1638.0 * step);
}

#[test]
fn softpipe_loads_a_missing_alpha_as_one_after_a_flush() {
    // R8 cleared to (0.5, 0, 0, 0), then DST_ALPHA, ZERO ADD of 1: the red stored is the
    // destination alpha the blend reads. Held from the clear it is the cleared 0 (softpipe's
    // R8 bug); after a read-back wrote the tile back, softpipe loads R8 with alpha 1: 255.
    // Measured on gl-softpipe: 255 after the read-back, 0 without it; llvmpipe 255 both times.
    let blend = "Blend(draw_buffer: None, state: (enabled: true,
        color: (equation: Add, src: DstAlpha, dst: Zero), alpha: (equation: Add, src: DstAlpha, dst: Zero)))";
    let draw =
        "Draw((vertices: [(position: (-1.0, -1.0, 0.5, 1.0)), (position: (3.0, -1.0, 0.5, 1.0)),
        (position: (-1.0, 3.0, 0.5, 1.0))], program: Outputs([Constant((1.0, 1.0, 1.0, 1.0))])))";
    let scene = |flush: &str| {
        let text = format!(
            "(name: \"r8-alpha\", group: \"blend\", default_framebuffer: (width: 1, height: 1),
              textures: [(format: R8, width: 1, height: 1, levels: 1)],
              framebuffers: [(attachments: [(Color(0), Texture(texture: 0, level: 0))])],
              commands: [BindFramebuffer(Fbo(0)), Clear((color: Some((0.5, 0.0, 0.0, 0.0)))),
                {flush} {blend}, {draw}, ReadBack(Color)])"
        );
        umbra_cases::load::parse(&text, "r8-alpha").expect("the scene parses")
    };
    let last_red = |s: &umbra_cases::ir::Scene, m: Model| {
        let p = predict(s, m);
        let t = p.readbacks.last().expect("a read-back").plane.texel(0, 0);
        assert!(t.is_exact(), "{t:?}");
        t.alternatives[0].value[0].lo
    };
    let (flushed, held) = (scene("ReadBack(Color),"), scene(""));
    let softpipe = Model::profile(Driver::Softpipe);
    assert_eq!(last_red(&flushed, softpipe), 255.0);
    assert_eq!(last_red(&held, softpipe), 0.0);
    for s in [&flushed, &held] {
        assert_eq!(last_red(s, Model::profile(Driver::Llvmpipe)), 255.0);
    }
}
