//! SCRATCH (scenes engineer; deleted before finishing): how much of each conformance scene the
//! spec mode determines, and whether each driver profile lies inside the spec.

use std::collections::BTreeMap;
use umbra_oracle::verdict::judge;
use umbra_oracle::{predict, Driver, Model};

#[test]
fn scratch_report() {
    let filter = std::env::var("SCENE").unwrap_or_default();
    let mut per_group: BTreeMap<String, (usize, usize, BTreeMap<String, usize>)> = BTreeMap::new();
    for s in umbra_cases::conformance::all() {
        if !s.name.contains(&filter) {
            continue;
        }
        let p = predict(&s, Model::GL_SPEC);
        let (mut total, mut open) = (0, 0);
        let mut rules: BTreeMap<String, usize> = BTreeMap::new();
        for r in &p.readbacks {
            for t in &r.plane.texels {
                total += 1;
                if !t.is_exact() {
                    open += 1;
                    let key = format!("{:?}", t.rules.iter().collect::<Vec<_>>());
                    *rules.entry(key).or_default() += 1;
                }
            }
        }
        let g = per_group.entry(s.group.clone()).or_default();
        g.0 += total;
        g.1 += open;
        for (k, v) in &rules {
            *g.2.entry(k.clone()).or_default() += v;
        }
        let mut prof = String::new();
        for d in [
            Driver::Llvmpipe,
            Driver::Softpipe,
            Driver::Zink,
            Driver::Lavapipe,
        ] {
            let pp = predict(&s, Model::profile(d));
            match pp.as_run_output() {
                None => prof += &format!(" {d:?}:inexact"),
                Some(out) => {
                    let spec = predict(
                        &s,
                        umbra_oracle::Model {
                            mode: umbra_oracle::Mode::Spec,
                            api: Model::profile(d).api,
                        },
                    );
                    let v = judge(&spec, &out);
                    if !v.passed() {
                        prof += &format!(
                            " {d:?}:FAILS-SPEC({:?} {:?})",
                            v.mismatches.first(),
                            v.problems.first()
                        );
                    }
                }
            }
        }
        println!(
            "{:60} rb={} open {open}/{total} {:?} diags={} lints={}{}",
            s.name,
            p.readbacks.len(),
            rules,
            p.diagnostics.len(),
            p.lints.len(),
            prof
        );
        if std::env::var("VERBOSE").is_ok() {
            for l in &p.lints {
                println!("    lint {l}");
            }
            for d in &p.diagnostics {
                println!("    diag {d:?}");
            }
        }
    }
    println!("--- per group");
    for (g, (t, o, r)) in per_group {
        println!(
            "{g:14} open {o}/{t} ({:.1}%) {r:?}",
            100.0 * o as f64 / t.max(1) as f64
        );
    }
}
