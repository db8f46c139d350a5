//! zink's blend constant in its profile (constant_latch.rs): passed to Vulkan at a draw whose
//! blend state or colour mask differs from the previous draw's, and after a read-back.

use umbra_cases::conformance::kit::corpus_scene;
use umbra_cases::ir::Scene;
use umbra_oracle::{predict, Driver, Model};

/// The red channel of columns 0..13 of the last read-back, raw.
fn reds(scene: &Scene, model: Model) -> Vec<f64> {
    let p = predict(scene, model);
    let plane = &p.readbacks.last().expect("a read-back").plane;
    (0..13)
        .map(|x| {
            let t = plane.texel(x, 0);
            assert!(t.is_exact(), "column {x}: {t:?}");
            t.alternatives[0].value[0].lo
        })
        .collect()
}

#[test]
fn zink_blends_with_the_constant_of_the_last_blend_state_change() {
    // Column k is drawn with ZERO * source + CONSTANT_COLOR * 1.0: the constant, stored
    // RNE(c * 255). The GL blend colour at each column's draw, by hand: 0.1, 0.2, ..., 0.75.
    let s = corpus_scene("measured-zink-blend-constant-latch.ron");
    let gl = [
        26.0, 51.0, 76.0, 89.0, 102.0, 115.0, 128.0, 140.0, 153.0, 166.0, 178.0,
    ];
    let tail = [255.0, 191.0];
    let llvmpipe = reds(&s, Model::profile(Driver::Llvmpipe));
    assert_eq!(llvmpipe, [&gl[..], &tail[..]].concat());
    // zink: the same state keeps 0.1 (column 1); a colour mask change passes 0.3 and 0.35
    // (2, 3); another program, a scissored clear and a blit pass nothing (4, 5, 6 keep 0.35); a
    // blend state change passes 0.55 and 0.6 (7, 8); a read-back passes 0.65 (9), kept at 10;
    // blending off then on again passes 0.75 (12).
    let zink = [
        26.0, 26.0, 76.0, 89.0, 89.0, 89.0, 89.0, 140.0, 153.0, 166.0, 166.0, 255.0, 191.0,
    ];
    assert_eq!(reds(&s, Model::profile(Driver::Zink)), zink);
}
