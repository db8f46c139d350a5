//! Motion blur's sample offsets divide by 6 (4 samples): worked out by hand from the family's
//! bit pattern (r = x & 1, g = y & 1, b = (x >> 1) & 1, a = (y >> 1) & 1). At pixel (2, 3),
//! velocity (2, -2): offsets x (-1, -1, 0, 1) and y (1, 0, -1, -1), samples (1, 4), (1, 3),
//! (2, 2), (3, 2): r sums 3, g 1, b 2, a 3, so (191, 64, 128, 191) (`(255 n + 2) / 4`). At
//! pixel (5, 3), velocity (3, -1): offsets x (-2, -1, 0, 1) and y (0, 0, -1, -1), samples
//! (3, 3), (4, 3), (5, 2), (6, 2): r, g and b sum 2, a 4, so (128, 128, 128, 255).

use umbra_cases::conformance::motion_blur;
use umbra_oracle::store::Texel;
use umbra_oracle::{predict, Model};

use crate::sweep::DRIVERS;

fn texel(model: Model, x: u32, y: u32) -> Texel {
    let p = predict(&motion_blur::all().remove(0), model);
    let read = p.readbacks.last().expect("one read-back");
    read.plane.texel(x, y).clone()
}

const EXACT_NEGATIVE: [f64; 4] = [191.0, 64.0, 128.0, 191.0];
const FLOORED: [f64; 4] = [128.0, 128.0, 128.0, 255.0];

#[test]
fn offsets_floor_exact_negative_multiples_to_the_quotient() {
    for model in std::iter::once(Model::GL_SPEC).chain(DRIVERS.map(Model::profile)) {
        let t = texel(model, 2, 3);
        assert!(t.admits(&EXACT_NEGATIVE, 4), "{model:?}: {t:?}");
        // -6 / 6 as -2 (a remainder of a negative operand taken as nonzero): samples (0, 4),
        // (1, 3), (2, 2), (3, 1).
        assert!(
            !t.admits(&[128.0, 128.0, 128.0, 128.0], 4),
            "{model:?}: {t:?}"
        );
        // The offsets applied against y: samples (1, 2), (1, 3), (2, 4), (3, 4).
        assert!(
            !t.admits(&[191.0, 64.0, 128.0, 128.0], 4),
            "{model:?}: {t:?}"
        );
        if !model.is_spec() {
            assert!(t.is_exact(), "{model:?}: {t:?}");
        }
    }
}

#[test]
fn offsets_floor_rather_than_truncate() {
    for model in std::iter::once(Model::GL_SPEC).chain(DRIVERS.map(Model::profile)) {
        let t = texel(model, 5, 3);
        assert!(t.admits(&FLOORED, 4), "{model:?}: {t:?}");
        // Truncated: x offsets (-1, 0, 0, 1), y all 0: samples (4, 3), (5, 3), (5, 3), (6, 3).
        assert!(
            !t.admits(&[128.0, 255.0, 64.0, 255.0], 4),
            "{model:?}: {t:?}"
        );
    }
}

#[test]
fn taps_beyond_an_edge_clamp_to_the_last_texel() {
    // Two samples of an 8x8 texture, t = -1 and 1, divisor 2. Velocity (7, -7) at (4, 0):
    // x offsets floor_div(-7, 2) = -4 and floor_div(7, 2) = 3, y offsets 3 and -4, so (0, 3)
    // and (7, 0), the last one's y = -4 clamped to 0.
    let m = umbra_cases::ir::MotionBlur {
        color: 0,
        velocity: 1,
        samples: 2,
    };
    let taps: Vec<(i64, i64)> =
        umbra_oracle::fragment::motion_blur_taps(&m, [7.0, -7.0], (4, 0), (8, 8)).collect();
    assert_eq!(taps, vec![(0, 3), (7, 0)]);
    // Velocity (7, 7) at (6, 6): (2, 2), and (9, 9) clamped to the last texel (7, 7).
    let taps: Vec<(i64, i64)> =
        umbra_oracle::fragment::motion_blur_taps(&m, [7.0, 7.0], (6, 6), (8, 8)).collect();
    assert_eq!(taps, vec![(2, 2), (7, 7)]);
}
