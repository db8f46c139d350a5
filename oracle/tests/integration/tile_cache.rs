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
