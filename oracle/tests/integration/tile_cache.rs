//! softpipe's colour tile cache in its profile: blending reads the values the cache holds
//! (the corpus scenes measured on softpipe), and a flush makes it read the stored values.

use std::path::Path;

use umbra_cases::ir::{Clear, Command};
use umbra_cases::load::load_file;
use umbra_oracle::{predict, Driver, Model};

fn corpus(name: &str) -> umbra_cases::ir::Scene {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../cases/corpus")
        .join(name);
    load_file(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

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
    let s = corpus("softpipe-unorm-blend-reads-unclamped-clear.ron");
    assert_eq!(first_texel(&s, Model::profile(Driver::Softpipe))[1], 255.0);
    assert_eq!(first_texel(&s, Model::profile(Driver::Llvmpipe))[1], 191.0);
}

#[test]
fn a_one_aspect_depth_stencil_clear_flushes_the_cache() {
    // The same after a stencil-only clear between the colour clear and the draw: softpipe maps
    // the depth/stencil image to clear one aspect, which writes the colour tiles back
    // (measured), so the blend reads the stored 255: 191.
    let mut s = corpus("softpipe-unorm-blend-reads-unclamped-clear.ron");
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
    let s = corpus("measured-softpipe-snorm-tile-cache.ron");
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
