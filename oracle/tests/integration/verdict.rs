//! Judging a read-back against its prediction (verdict.rs): which texels are compared and
//! open, and where the first texel outside the allowed set lies. Worked out by hand for a 3x3
//! RGBA8 plane.

use umbra_cases::ir::{Format, Image, Observation, ReadBuffer, Readback, RunOutput, Texels};
use umbra_oracle::prediction::{ExpectedReadback, Prediction};
use umbra_oracle::range::{Range, Rgba};
use umbra_oracle::rule::Rule;
use umbra_oracle::store::{Aspect, Origin, Plane, Sample};
use umbra_oracle::verdict::judge;
use umbra_oracle::Model;

const A: [f64; 4] = [10.0, 20.0, 30.0, 40.0];
const B: [f64; 4] = [11.0, 21.0, 31.0, 41.0];

fn exact(v: [f64; 4]) -> Rgba {
    v.map(Range::exact)
}

/// Every texel A, but texel 1 (x 1, y 0), which may be A or B (a fill-rule tie).
fn prediction() -> Prediction {
    let mut plane = Plane::filled(Format::Rgba8, Aspect::Color, 3, 3, exact(A));
    let open = plane.texel_mut(1, 0);
    open.push(Sample {
        value: exact(B),
        origin: Origin::default(),
    });
    open.rules = open.rules.with(Rule::FillRuleTie);
    Prediction {
        model: Model::GL_SPEC,
        readbacks: vec![ExpectedReadback {
            command: 0,
            buffer: ReadBuffer::Color,
            format: Format::Rgba8,
            plane,
            optional: false,
        }],
        ..Prediction::default()
    }
}

/// The read-back: A everywhere, with `texel k = value` for each `(k, value)` of `set`.
fn output(set: &[(usize, [u32; 4])]) -> RunOutput {
    let mut texels: Vec<u32> = (0..9).flat_map(|_| A.map(|v| v as u32)).collect();
    for (k, value) in set {
        texels[4 * k..4 * k + 4].copy_from_slice(value);
    }
    RunOutput {
        readbacks: vec![Readback {
            command: 0,
            buffer: ReadBuffer::Color,
            format: Format::Rgba8,
            image: Image {
                width: 3,
                height: 3,
                channels: 4,
                texels: Texels::Unorm(texels),
            },
            observed: Observation::Stored,
        }],
        ..RunOutput::default()
    }
}

#[test]
fn every_texel_is_compared_and_the_open_one_counted_with_its_rule() {
    // B at the open texel is allowed; every other texel holds its one value.
    let v = judge(&prediction(), &output(&[(1, [11, 21, 31, 41])]));
    assert!(v.passed(), "{v:?}");
    assert_eq!((v.compared, v.open), (9, 1));
    assert!(v.open_rules.contains(Rule::FillRuleTie), "{v:?}");
}

#[test]
fn the_first_texel_outside_the_set_is_located_row_by_row_from_the_bottom() {
    // Texels 5 (x 2, y 1) and 7 (x 1, y 2) hold a value never allowed; 1 holds one of two.
    let wrong = [12, 20, 30, 40];
    let v = judge(
        &prediction(),
        &output(&[(1, [11, 21, 31, 41]), (5, wrong), (7, wrong)]),
    );
    assert_eq!(v.mismatches.len(), 1, "{v:?}");
    let m = &v.mismatches[0];
    assert_eq!((m.command, m.x, m.y, m.count), (0, 2, 1, 2), "{m:?}");
    assert_eq!(m.actual, vec![12.0, 20.0, 30.0, 40.0]);
    assert_eq!(m.expected, "(10, 20, 30, 40)");
}

#[test]
fn storage_never_written_admits_nan() {
    // GL 4.6 §8.5: a texture never written may hold any bit pattern; a float read-back of it
    // can be NaN (zink reads one from fresh RGB32F storage now and then).
    let any = umbra_oracle::range::Range::ANY;
    assert!(any.contains(f64::NAN));
    assert!(any.contains(-1e300) && any.contains(f64::INFINITY));
    assert!(!umbra_oracle::range::Range::new(0.0, 1.0).contains(f64::NAN));
    assert!(!umbra_oracle::range::Range::new(f64::NEG_INFINITY, 0.0).contains(f64::NAN));
}

#[test]
fn a_missing_read_back_is_a_problem_unless_it_may_fail() {
    let none = RunOutput::default();
    let v = judge(&prediction(), &none);
    assert_eq!(v.problems, ["command 0: no read-back returned"], "{v:?}");
    let mut optional = prediction();
    optional.readbacks[0].optional = true;
    let v = judge(&optional, &none);
    assert!(v.problems.is_empty() && v.passed(), "{v:?}");
}

#[test]
fn a_read_back_of_another_size_or_channel_count_is_a_problem() {
    // Each dimension on its own: 2 wide, 2 high, 3 channels against 3x3x4.
    for (width, height, channels) in [(2, 3, 4), (3, 2, 4), (3, 3, 3)] {
        let mut out = output(&[]);
        let image = &mut out.readbacks[0].image;
        (image.width, image.height, image.channels) = (width, height, channels);
        let v = judge(&prediction(), &out);
        assert_eq!(
            v.problems,
            [format!(
                "command 0: read back {width}x{height}x{channels}, expected 3x3x4"
            )],
            "{v:?}"
        );
    }
}

#[test]
fn diagnostics_are_judged_command_by_command() {
    use umbra_cases::ir::{Diagnostic, GlError};
    use umbra_oracle::prediction::ExpectedDiagnostics;
    // Command 2 may report INVALID_OPERATION; every other command must report nothing.
    let mut p = prediction();
    p.diagnostics = vec![ExpectedDiagnostics {
        command: 2,
        alternatives: vec![vec![Diagnostic::Error(GlError::InvalidOperation)]],
    }];
    let with = |diagnostics: Vec<(usize, Diagnostic)>| {
        let mut out = output(&[]);
        out.diagnostics = diagnostics;
        judge(&p, &out)
    };
    let invalid = Diagnostic::Error(GlError::InvalidOperation);
    assert!(with(vec![(2, invalid.clone())]).passed());
    // Reported after command 3 instead: 2 missed it and 3 has one it may not have.
    let v = with(vec![(3, invalid.clone())]);
    assert_eq!(v.problems.len(), 2, "{v:?}");
    assert!(
        v.problems[0].starts_with("command 2: diagnostics []"),
        "{v:?}"
    );
    assert!(
        v.problems[1].starts_with("command 3: diagnostics [Error(InvalidOperation)]"),
        "{v:?}"
    );
}
