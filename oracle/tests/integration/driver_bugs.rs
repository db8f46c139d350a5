//! The modelled driver bugs' fixed paths (driver_bug.rs): on the corpus scene that shows each
//! bug, the profile's prediction fails the spec and, with the bug fixed, conforms; fixing a bug
//! the profile does not model changes nothing.

use umbra_cases::conformance::kit;
use umbra_cases::ir::RunOutput;
use umbra_oracle::range::Range;
use umbra_oracle::store::Texel;
use umbra_oracle::verdict::judge;
use umbra_oracle::{predict, Api, Driver, DriverBug, DriverBugs, Model, Prediction};

/// Each bug, a profile that models it and the corpus scene where its driver was measured (the
/// SNORM blend of softpipe also where a generated case met it, cases/seen-again/: the corpus
/// scene shows it with blending off).
const SHOWN_IN: [(DriverBug, Driver, &str); 9] = [
    (
        DriverBug::GallivmDrawShortcut,
        Driver::Llvmpipe,
        "llvmpipe-zero-area-neighbours-drop-triangle.ron",
    ),
    (
        DriverBug::MesaBlitReadClip,
        Driver::Llvmpipe,
        "mesa-blit-source-clipped-to-framebuffer-intersection.ron",
    ),
    (
        DriverBug::ZinkConstantLatch,
        Driver::Zink,
        "zink-blend-color-change-between-draws.ron",
    ),
    (
        DriverBug::SoftpipeTileCache,
        Driver::Softpipe,
        "softpipe-unorm-blend-reads-unclamped-clear.ron",
    ),
    (
        DriverBug::RgbxSaturateAsZero,
        Driver::Softpipe,
        "src-alpha-saturate-negative-alpha.ron",
    ),
    (
        DriverBug::GallivmSnormBlend,
        Driver::Llvmpipe,
        "mesa-snorm-blend-integer-path.ron",
    ),
    (
        DriverBug::SoftpipeSnormBlend,
        Driver::Softpipe,
        "softpipe-snorm-blend-clamps-to-unorm.ron",
    ),
    (
        DriverBug::SoftpipeSnormBlend,
        Driver::Softpipe,
        "../seen-again/softpipe-snorm-through-nearest-blit.ron",
    ),
    (
        DriverBug::GallivmSnormConversion,
        Driver::Llvmpipe,
        "measured-snorm-conversion.ron",
    ),
];

/// A profile's prediction as an output, a texel it leaves open (storage never written) as 0.
fn output(mut p: Prediction) -> RunOutput {
    for r in &mut p.readbacks {
        for t in &mut r.plane.texels {
            if !t.is_exact() {
                *t = Texel::exact([Range::exact(0.0); 4]);
            }
        }
    }
    p.as_run_output().expect("every texel exact")
}

#[test]
fn every_bug_fixed_conforms_where_its_driver_was_measured() {
    for (bug, driver, file) in SHOWN_IN {
        let scene = kit::corpus_scene(file);
        let profile = Model::profile(driver);
        assert!(profile.has(bug) && bug.modelled_by(profile), "{bug}");
        let spec = predict(&scene, Model::spec(Api::Gl));
        let with_bug = output(predict(&scene, profile));
        assert!(!judge(&spec, &with_bug).passed(), "{bug}: {file} shows it");
        let fixed = profile.fixing(DriverBugs::one(bug));
        assert!(!fixed.has(bug) && fixed.fixes(bug), "{bug}");
        let v = judge(&spec, &output(predict(&scene, fixed)));
        assert!(
            v.passed(),
            "{bug} fixed in {file}: {:?}",
            v.mismatches.first()
        );
    }
}

#[test]
fn fixing_a_bug_the_profile_does_not_model_changes_nothing() {
    for (bug, driver, file) in SHOWN_IN {
        let scene = kit::corpus_scene(file);
        for other in [
            Driver::Llvmpipe,
            Driver::Softpipe,
            Driver::Zink,
            Driver::Lavapipe,
        ] {
            let profile = Model::profile(other);
            if bug.modelled_by(profile) {
                continue;
            }
            let fixed = profile.fixing(DriverBugs::one(bug));
            assert!(!fixed.fixes(bug) && !fixed.has(bug), "{bug} on {other:?}");
            let (a, b) = (predict(&scene, profile), predict(&scene, fixed));
            let planes = |p: &Prediction| -> Vec<_> {
                p.readbacks.iter().map(|r| r.plane.clone()).collect()
            };
            assert!(
                planes(&a) == planes(&b),
                "{bug} ({driver:?}'s) on {other:?}"
            );
        }
    }
}

/// softpipe blends an SNORM8 buffer through its tile cache, which holds what the blend wrote
/// (here a clear of 1.5, unclamped): the SNORM blend's own path runs only with the cache fixed
/// too, and only both fixed conform (cases/seen-again/snorm-blend-through-linear-blit.ron).
#[test]
fn softpipes_snorm_blend_behind_its_tile_cache_conforms_only_with_both_fixed() {
    let scene = kit::corpus_scene("../seen-again/snorm-blend-through-linear-blit.ron");
    let spec = predict(&scene, Model::spec(Api::Gl));
    let softpipe = Model::profile(Driver::Softpipe);
    let conforms = |bugs: &[DriverBug]| {
        let fixed = softpipe.fixing(bugs.iter().copied().collect());
        judge(&spec, &output(predict(&scene, fixed))).passed()
    };
    assert!(!conforms(&[]));
    assert!(!conforms(&[DriverBug::SoftpipeTileCache]));
    assert!(!conforms(&[DriverBug::SoftpipeSnormBlend]));
    assert!(conforms(&[
        DriverBug::SoftpipeTileCache,
        DriverBug::SoftpipeSnormBlend
    ]));
}

/// The blend constant the explain trace shows as used: GL clamps it to [0, 1] for UNORM only
/// (§17.3.6.5), Vulkan for none (a Vulkan profile clamps UNORM, as its drivers do); Mesa's GL
/// drivers clamp it on SNORM too, unless their SNORM blend bug is predicted as fixed.
#[test]
fn the_constant_used_is_each_models_and_none_clamped_with_the_bug_fixed() {
    use umbra_cases::ir::Format::{Rgba8, Rgba8Snorm};
    use umbra_oracle::trace::constant_used;
    let c = [1.5, -0.5, 0.25, 1.0];
    let (unit, signed) = ([1.0, 0.0, 0.25, 1.0], [1.0, -0.5, 0.25, 1.0]);
    let vulkan = Model::profile(Driver::Lavapipe);
    let (llvmpipe, softpipe) = (
        Model::profile(Driver::Llvmpipe),
        Model::profile(Driver::Softpipe),
    );
    let fixed = |m: Model, bug| m.fixing(DriverBugs::one(bug));
    for (model, format, used) in [
        (Model::spec(Api::Gl), Rgba8, unit),
        (Model::spec(Api::Gl), Rgba8Snorm, c),
        (Model::spec(Api::Vulkan), Rgba8, c),
        (vulkan, Rgba8, unit),
        (vulkan, Rgba8Snorm, c),
        (llvmpipe, Rgba8, unit),
        (llvmpipe, Rgba8Snorm, signed),
        (fixed(llvmpipe, DriverBug::GallivmSnormBlend), Rgba8Snorm, c),
        (softpipe, Rgba8Snorm, unit),
        (
            fixed(softpipe, DriverBug::SoftpipeSnormBlend),
            Rgba8Snorm,
            c,
        ),
    ] {
        assert_eq!(
            constant_used(model, format, c),
            used,
            "{model:?} {format:?}"
        );
    }
}
