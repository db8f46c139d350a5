//! softpipe's colour tile cache in its profile: blending reads the values the cache holds
//! (the corpus scenes measured on softpipe), and a flush makes it read the stored values.

use umbra_cases::conformance::kit::{self, corpus_scene, Winding};
use umbra_cases::ir::{
    BlendEquation, BlendFactor, Clear, ColorBuffer, Command, Filter, Format, FramebufferRef,
    Texture,
};
use umbra_oracle::{predict, Driver, Model};

/// The first read-back's texel (0, 0), raw.
fn first_texel(scene: &umbra_cases::ir::Scene, model: Model) -> Vec<f64> {
    let p = predict(scene, model);
    let t = p.readbacks[0].plane.texel(0, 0);
    assert!(t.is_exact(), "{t:?}");
    t.alternatives[0].value.iter().map(|r| r.lo).collect()
}

/// Green of texel (0, 0) of every read-back, raw, each texel exact.
fn readback_greens(scene: &umbra_cases::ir::Scene, model: Model) -> Vec<f64> {
    let p = predict(scene, model);
    let green = |r: &umbra_oracle::prediction::ExpectedReadback| {
        let t = r.plane.texel(0, 0);
        assert!(t.is_exact(), "{t:?}");
        t.alternatives[0].value[1].lo
    };
    p.readbacks.iter().map(green).collect()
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
fn a_command_that_changes_nothing_leaves_the_cache_held() {
    // Between the clear of G 1.5 and the blend: a bind of the framebuffer already bound, or a
    // blit Mesa clips to nothing (its destination outside the buffer). Neither reaches
    // softpipe's surfaces, so it blends the held 1.5: 1.25 -> 255 (measured), where a
    // written-back cache gives the stored 1.0: 0.75 -> 191 (llvmpipe).
    for file in [
        "measured-softpipe-rebind-keeps-held-clear.ron",
        "measured-softpipe-clipped-blit-keeps-held-clear.ron",
    ] {
        let s = corpus_scene(file);
        assert_eq!(
            first_texel(&s, Model::profile(Driver::Softpipe))[1],
            255.0,
            "{file}"
        );
        assert_eq!(
            first_texel(&s, Model::profile(Driver::Llvmpipe))[1],
            191.0,
            "{file}"
        );
        // A clear of another framebuffer bound in between (softpipe's framebuffer is set at
        // it: tile_cache.rs set_tile_slots), or a blit that writes, does write the cache back
        // (measured: /tmp scenes of session 24, 191 on gl-softpipe).
        let mut other = s.clone();
        other.commands[1] = match &s.commands[1] {
            Command::Blit(b) => Command::Blit(umbra_cases::ir::Blit {
                dst: [0, 0, 2, 2],
                src: [0, 0, 2, 2],
                ..*b
            }),
            _ => Command::BindDrawFramebuffer(FramebufferRef::Fbo(0)),
        };
        if let Command::BindDrawFramebuffer(_) = other.commands[1] {
            other.textures.push(Texture {
                format: Format::Rgba8,
                width: 2,
                height: 2,
                levels: 1,
            });
            other.framebuffers.push(kit::texture_fbo(0, 0));
            other.commands.insert(
                2,
                Command::Clear(Clear {
                    color: Some([0.0; 4]),
                    ..Clear::default()
                }),
            );
            other
                .commands
                .insert(3, Command::BindFramebuffer(FramebufferRef::Default));
        }
        assert_eq!(
            first_texel(&other, Model::profile(Driver::Softpipe))[1],
            191.0,
            "{file}"
        );
    }
}

#[test]
fn an_empty_or_wholly_outside_blit_leaves_the_cache_held() {
    // The clipped-blit scene's 2x2 blit with a destination of zero width or zero height, one
    // wholly beyond each side of the buffer, or a source wholly beyond its right side: Mesa
    // blits nothing, so softpipe blends the held 1.5 (measured: no variant has a profile
    // finding on gl-softpipe, session 23).
    let s = corpus_scene("measured-softpipe-clipped-blit-keeps-held-clear.ron");
    let whole = [0, 0, 2, 2];
    let variants = [
        (whole, [1, 0, 1, 2]),
        (whole, [0, 1, 2, 1]),
        (whole, [3, 0, 5, 2]),
        (whole, [0, 3, 2, 5]),
        (whole, [-3, 0, -1, 2]),
        (whole, [0, -3, 2, -1]),
        ([3, 0, 5, 2], whole),
    ];
    for (src, dst) in variants {
        let mut empty = s.clone();
        let Command::Blit(b) = &mut empty.commands[1] else {
            panic!("the scene's second command is its blit");
        };
        (b.src, b.dst) = (src, dst);
        let green = first_texel(&empty, Model::profile(Driver::Softpipe))[1];
        assert_eq!(green, 255.0, "{src:?} -> {dst:?}");
    }
    // A whole-buffer blit from a framebuffer with no attachment: Mesa refuses it
    // (INVALID_FRAMEBUFFER_OPERATION), so softpipe never sees it (measured: seed 1's gen-1-123
    // and gen-1-361 do this and have no profile finding on gl-softpipe, session 23).
    let mut refused = s.clone();
    refused.framebuffers.push(kit::fbo(vec![]));
    let Command::Blit(b) = &mut refused.commands[1] else {
        panic!("the scene's second command is its blit");
    };
    (b.src, b.dst) = (whole, whole);
    refused
        .commands
        .insert(1, Command::BindReadFramebuffer(FramebufferRef::Fbo(0)));
    refused
        .commands
        .insert(3, Command::BindReadFramebuffer(FramebufferRef::Default));
    let green = first_texel(&refused, Model::profile(Driver::Softpipe))[1];
    assert_eq!(green, 255.0);
}

#[test]
fn softpipe_sets_its_framebuffer_at_the_next_draw_or_clear() {
    // Between a clear of G 1.5 and the blend: a bind of another framebuffer and back, or
    // glDrawBuffers away and back, leaves softpipe's slots as they were, so it blends the held
    // 1.5 (255); a clear of the other framebuffer in between, a draw there, or a stencil-only
    // clear under a partial write mask there (drawn, not mapped) sets the slot to it, which
    // writes the first back (191). Measured on gl-softpipe; llvmpipe reads the stored 1.0 each
    // time.
    let s = corpus_scene("measured-softpipe-lazy-framebuffer-keeps-held-clear.ron");
    assert_eq!(
        readback_greens(&s, Model::profile(Driver::Softpipe)),
        [255.0, 255.0, 191.0, 191.0, 191.0]
    );
    assert_eq!(
        readback_greens(&s, Model::profile(Driver::Llvmpipe)),
        [191.0; 5]
    );
}

#[test]
fn a_blit_refused_as_an_invalid_operation_leaves_the_cache_held() {
    // GL 4.6 §18.3.1's INVALID_OPERATION blits (LINEAR with the depth bit, with the stencil bit,
    // depth formats that differ) between a clear of G 1.5 and the blend: Mesa refuses each
    // before softpipe sees it, so every read-back blends the held 1.5: 255 (measured).
    let s = corpus_scene("measured-softpipe-refused-blit-keeps-held-clear.ron");
    assert_eq!(
        readback_greens(&s, Model::profile(Driver::Softpipe)),
        [255.0; 3]
    );
    assert_eq!(
        readback_greens(&s, Model::profile(Driver::Llvmpipe)),
        [191.0; 3]
    );
    // The same blits made valid (NEAREST, the depth formats alike) write the cache back.
    let mut valid = s.clone();
    valid.renderbuffers[5].format = Format::Depth24Stencil8;
    for c in &mut valid.commands {
        if let Command::Blit(b) = c {
            b.filter = Filter::Nearest;
        }
    }
    assert_eq!(
        readback_greens(&valid, Model::profile(Driver::Softpipe)),
        [191.0; 3]
    );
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

/// A 4x2 default framebuffer cleared to green 1.5, then `draws`, then read back.
fn wide_scene(draws: Vec<Command>) -> umbra_cases::ir::Scene {
    let mut commands = vec![
        kit::viewport(4, 2),
        kit::clear(Some([0.0, 1.5, 0.0, 1.0]), None, None),
    ];
    commands.extend(draws);
    commands.extend(kit::read_color(ColorBuffer::Back));
    let mut s = kit::test_scene(4, 2, commands);
    s.textures.push(Texture {
        format: Format::Rgba8,
        width: 1,
        height: 1,
        levels: 1,
    });
    s
}

/// The read-back's green at every pixel, `None` where it is open; row-major from the bottom.
fn greens(s: &umbra_cases::ir::Scene, m: Model) -> Vec<Option<f64>> {
    let p = predict(s, m);
    let plane = &p.readbacks[0].plane;
    (0..2)
        .flat_map(|y| (0..4).map(move |x| (x, y)))
        .map(|(x, y)| {
            let t = plane.texel(x, y);
            t.is_exact().then(|| t.alternatives[0].value[1].lo)
        })
        .collect()
}

/// REVERSE_SUBTRACT, ONE, ONE of green 0.25 over the right half, x in [2, 4).
fn blend_right_half() -> Vec<Command> {
    vec![
        kit::blend_all(
            BlendEquation::ReverseSubtract,
            BlendFactor::One,
            BlendFactor::One,
        ),
        kit::flat(
            kit::quad(4, 2, [2.0, 0.0, 4.0, 2.0], 0.5, Winding::Ccw),
            [0.0, 0.25, 0.0, 0.0],
        ),
    ]
}

#[test]
fn softpipe_holds_each_texel_of_a_cleared_image_apart() {
    // The clear is held at every texel, not only the first: the right half blends the held 1.5
    // (1.25 -> 255), where a blend of the stored 255 gives 191 (llvmpipe).
    let s = wide_scene(blend_right_half());
    let half =
        |left: f64, right: f64| [left, left, right, right, left, left, right, right].map(Some);
    assert_eq!(
        greens(&s, Model::profile(Driver::Softpipe)),
        half(255.0, 255.0)
    );
    assert_eq!(
        greens(&s, Model::profile(Driver::Llvmpipe)),
        half(255.0, 191.0)
    );
}

#[test]
fn a_texel_drawn_with_an_unknown_colour_is_no_longer_held() {
    // A draw sampling a texture nothing wrote (any value, GL 4.6 §8.5) over the right half,
    // blending off: those texels hold an unknown colour, in the cache too, so the blend after it
    // cannot be known either; the left half keeps the held clear.
    let undefined_sample = kit::outputs(
        kit::quad_with(4, 2, [2.0, 0.0, 4.0, 2.0], 0.5, Winding::Ccw, &[[0.5; 4]]),
        vec![kit::texture_lookup(0, 0, Filter::Nearest)],
    );
    let mut draws = vec![kit::blend_off(), undefined_sample];
    draws.extend(blend_right_half());
    let s = wide_scene(draws);
    let known = Some(255.0);
    assert_eq!(
        greens(&s, Model::profile(Driver::Softpipe)),
        [known, known, None, None, known, known, None, None]
    );
}

#[test]
fn a_fragment_of_unknown_colour_blends_with_the_held_clear_at_both_ends() {
    // REVERSE_SUBTRACT ONE ONE over the right half from a texture nothing wrote (any value,
    // GL 4.6 §8.5, clamped to [0, 1] for a UNORM buffer): softpipe subtracts it from the held
    // 1.5, 1.5 - [0, 1] -> [0.5, 1] -> [128, 255] (its blend at the source's two ends, as a
    // profile blends an interval); a blend of the stored 255 gives 1 - [0, 1] -> [0, 255]
    // (llvmpipe). Before, softpipe's profile forgot the held value and predicted llvmpipe's
    // (gen-4-42 of seed 4: softpipe stored 128 where it predicted [0, 51]).
    let unknown_source = kit::outputs(
        kit::quad_with(4, 2, [2.0, 0.0, 4.0, 2.0], 0.5, Winding::Ccw, &[[0.5; 4]]),
        vec![kit::texture_lookup(0, 0, Filter::Nearest)],
    );
    let mut draws = blend_right_half();
    draws[1] = unknown_source;
    let s = wide_scene(draws);
    let green_at = |m: Model, x: u32| {
        let p = predict(&s, m);
        let g = p.readbacks[0].plane.texel(x, 0).hull()[1];
        (g.lo, g.hi)
    };
    assert_eq!(
        green_at(Model::profile(Driver::Softpipe), 3),
        (128.0, 255.0)
    );
    assert_eq!(green_at(Model::profile(Driver::Llvmpipe), 3), (0.0, 255.0));
    // The left half keeps the clear, stored as 255.
    assert_eq!(
        green_at(Model::profile(Driver::Softpipe), 0),
        (255.0, 255.0)
    );
}

#[test]
fn blending_over_storage_nothing_wrote_is_open_in_softpipe_too() {
    // Never cleared: the stored texels may hold anything, and so may softpipe's cache when it
    // loads them; the blended result is not one value.
    let mut s = wide_scene(blend_right_half());
    s.commands.remove(1);
    let g = greens(&s, Model::profile(Driver::Softpipe));
    assert!(g.iter().all(Option::is_none), "{g:?}");
}

#[test]
fn a_masked_clear_over_an_unknown_texel_holds_no_whole_colour() {
    // A clear of green alone over storage nothing wrote: the other channels stay unknown, in
    // the cache too, so a blend after it leaves red open (and a whole-colour clear would not).
    let mask = |mask| Command::ColorMask {
        draw_buffer: None,
        mask,
    };
    let red = |s: &umbra_cases::ir::Scene| {
        let p = predict(s, Model::profile(Driver::Softpipe));
        let t = p.readbacks[0].plane.texel(3, 1).clone();
        t.is_exact().then(|| t.alternatives[0].value[0].lo)
    };
    let mut masked = wide_scene(blend_right_half());
    masked.commands.insert(1, mask([false, true, false, false]));
    masked.commands.insert(3, mask([true; 4]));
    assert_eq!(red(&masked), None);
    let whole = wide_scene(blend_right_half());
    assert_eq!(red(&whole), Some(0.0));
}

/// A clear of colour and stencil writes the cache back only when it maps the depth/stencil
/// image (the stencil write mask keeps all 8 bits) while rendering is pending: the measured
/// corpus scene's three phases, green 191 where the blend reads the held 1.5, 128 where it
/// reads the stored 1.0 (llvmpipe: 128 throughout).
#[test]
fn a_colour_and_stencil_clear_writes_back_only_unmasked_with_rendering_pending() {
    let s = corpus_scene("measured-softpipe-masked-stencil-clear.ron");
    let greens = |model| -> Vec<f64> {
        let p = predict(&s, model);
        p.readbacks
            .iter()
            .map(|r| r.plane.texel(0, 0).alternatives[0].value[1].lo)
            .collect()
    };
    assert_eq!(
        greens(Model::profile(Driver::Softpipe)),
        vec![191.0, 128.0, 191.0]
    );
    assert_eq!(
        greens(Model::profile(Driver::Llvmpipe)),
        vec![128.0, 128.0, 128.0]
    );
}
