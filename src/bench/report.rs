//! The benchmark's figures: per-stack rows, the derived rates and ratios, the table and JSON.

use std::fmt::Write;

use umbra_backends::Stack;

use super::harness::HarnessTimes;
use super::inprocess::InProcess;

/// Target: the harness at most 25% slower than the bare calls (issue 3).
pub const MAX_OVERHEAD: f64 = 0.25;
/// Target: both predictions of a case at most 3x llvmpipe's warm time per case (issue 15).
pub const MAX_ORACLE_RATIO: f64 = 3.0;
/// Target: judged cases per second at least half of the llvmpipe worker's warm rate (issue 15).
pub const MIN_JUDGED_SHARE: f64 = 0.5;

/// One stack's measurements.
#[derive(Debug, Clone)]
pub struct StackReport {
    pub stack: Stack,
    pub in_process: Option<InProcess>,
    pub harness: Option<HarnessTimes>,
    /// The oracle's time over all scenes (spec + this stack's profile), best round.
    pub oracle_s: Option<f64>,
    /// Why a part could not be measured.
    pub missing: Vec<String>,
}

impl Default for StackReport {
    fn default() -> Self {
        StackReport {
            stack: Stack::gl_llvmpipe(),
            in_process: None,
            harness: None,
            oracle_s: None,
            missing: vec![],
        }
    }
}

/// A whole run.
#[derive(Debug, Clone)]
pub struct Report {
    /// LP_NUM_THREADS of the workers and children.
    pub lp_threads: String,
    pub cases: usize,
    pub seed: u64,
    pub rounds: usize,
    pub stacks: Vec<StackReport>,
}

/// The figures derived from a row.
#[derive(Debug, Clone, Copy, Default)]
pub struct Derived {
    /// Cases per second through the worker: cold pass, warm, warm and judged.
    pub worker_cold_cps: Option<f64>,
    pub worker_warm_cps: Option<f64>,
    pub judged_cps: Option<f64>,
    /// Warm and judged with both predictions already cached (as `umbra run` judges a stack:
    /// another stack of the API made the spec prediction, the self-check column the profile's).
    pub judged_cached_cps: Option<f64>,
    /// Milliseconds per case in process, warm: backend, bare replay, bare with queries.
    pub backend_ms: Option<f64>,
    pub bare_ms: Option<f64>,
    pub bare_queries_ms: Option<f64>,
    /// Backend over bare, minus one.
    pub overhead: Option<f64>,
    /// Worker (warm, not judged) over bare, minus one.
    pub worker_overhead: Option<f64>,
    /// Cold per case over warm per case (in process).
    pub cold_over_warm: Option<f64>,
    pub oracle_ms: Option<f64>,
    /// Oracle per case over this stack's warm backend per case.
    pub oracle_ratio: Option<f64>,
}

impl StackReport {
    pub fn derived(&self, cases: usize) -> Derived {
        let n = cases as f64;
        let mut d = Derived::default();
        if let Some(h) = &self.harness {
            d.worker_cold_cps = Some(n / h.cold_s);
            d.worker_warm_cps = Some(n / h.warm_s);
            d.judged_cps = Some(n / (h.warm_s + h.judge_s));
            d.judged_cached_cps = Some(n / (h.warm_s + h.judge_cached_s));
        }
        if let Some(p) = self.in_process.as_ref().filter(|p| p.ran > 0) {
            let ran = p.ran as f64;
            let warm = p.warm_s / ran;
            d.backend_ms = Some(1e3 * warm);
            d.cold_over_warm = Some((p.cold_s / n) / warm);
            if let Some(b) = &p.bare {
                d.bare_ms = Some(1e3 * b.bare_s / ran);
                d.bare_queries_ms = Some(1e3 * b.bare_queries_s / ran);
                d.overhead = Some(p.warm_s / b.bare_s - 1.0);
                if let Some(h) = &self.harness {
                    // The worker ran every scene; the unsupported ones cost it next to nothing.
                    d.worker_overhead = Some(h.warm_s / b.bare_s - 1.0);
                }
            }
            if let Some(o) = self.oracle_s {
                d.oracle_ratio = Some((o / n) / warm);
            }
        }
        d.oracle_ms = self.oracle_s.map(|o| 1e3 * o / n);
        d
    }
}

fn cell(v: Option<f64>, f: impl Fn(f64) -> String) -> String {
    v.map_or("-".into(), f)
}

fn pct(v: f64) -> String {
    format!("{:+.0}%", 100.0 * v)
}

impl Report {
    /// The table and, below it, the targets, the verdict counts and what could not be run.
    pub fn table(&self) -> String {
        let header = [
            "stack",
            "ran/unsup",
            "worker c/s cold",
            "warm",
            "judged",
            "judged, cached",
            "backend ms",
            "bare ms",
            "bare+q ms",
            "overhead",
            "worker/bare",
            "cold/warm",
            "oracle ms",
            "oracle/backend",
        ];
        let mut rows = vec![header.map(String::from).to_vec()];
        for s in &self.stacks {
            let d = s.derived(self.cases);
            let ran = s
                .in_process
                .as_ref()
                .map_or("-".into(), |p| format!("{}/{}", p.ran, p.unsupported));
            rows.push(vec![
                s.stack.name().into(),
                ran,
                cell(d.worker_cold_cps, |v| format!("{v:.0}")),
                cell(d.worker_warm_cps, |v| format!("{v:.0}")),
                cell(d.judged_cps, |v| format!("{v:.0}")),
                cell(d.judged_cached_cps, |v| format!("{v:.0}")),
                cell(d.backend_ms, |v| format!("{v:.3}")),
                cell(d.bare_ms, |v| format!("{v:.3}")),
                cell(d.bare_queries_ms, |v| format!("{v:.3}")),
                cell(d.overhead, pct),
                cell(d.worker_overhead, pct),
                cell(d.cold_over_warm, |v| format!("{v:.1}x")),
                cell(d.oracle_ms, |v| format!("{v:.3}")),
                cell(d.oracle_ratio, |v| format!("{:.0}%", 100.0 * v)),
            ]);
        }
        let widths: Vec<usize> = (0..header.len())
            .map(|c| rows.iter().map(|r| r[c].len()).max().unwrap_or(0))
            .collect();
        let mut out = String::new();
        for (i, r) in rows.iter().enumerate() {
            let line: Vec<String> = r
                .iter()
                .zip(&widths)
                .enumerate()
                .map(|(c, (v, w))| {
                    if c == 0 {
                        format!("{v:w$}")
                    } else {
                        format!("{v:>w$}")
                    }
                })
                .collect();
            let _ = writeln!(out, "{}", line.join(" | "));
            if i == 0 {
                let _ = writeln!(out, "{}", "-".repeat(line.join(" | ").len()));
            }
        }
        let _ = writeln!(
            out,
            "\n{} generated 64x64 scenes (seed {}), best of {} warm rounds, LP_NUM_THREADS={}.",
            self.cases, self.seed, self.rounds, self.lp_threads
        );
        for s in &self.stacks {
            let d = s.derived(self.cases);
            let name = s.stack.name();
            if let (Some(o), Some(p)) = (d.overhead, &s.in_process) {
                let verdict = if o <= MAX_OVERHEAD { "met" } else { "MISSED" };
                let b = p.bare.as_ref();
                let _ = writeln!(
                    out,
                    "{name}: harness overhead {} over the bare calls (target <= {}): {verdict}; \
                     {:.1} GL calls per case of which {:.1} queries; replay read {} of {} \
                     read-backs identically",
                    pct(o),
                    pct(MAX_OVERHEAD),
                    b.map_or(0.0, |b| b.calls as f64 / p.ran as f64),
                    b.map_or(0.0, |b| b.queries as f64 / p.ran as f64),
                    b.map_or(0, |b| b.reads - b.read_mismatches),
                    b.map_or(0, |b| b.reads),
                );
            }
            if let (true, Some(r)) = (s.stack == Stack::gl_llvmpipe(), d.oracle_ratio) {
                let verdict = if r <= MAX_ORACLE_RATIO {
                    "met"
                } else {
                    "MISSED"
                };
                let _ = writeln!(
                    out,
                    "{name}: oracle time per case {:.0}% of llvmpipe's (target <= {:.0}%): {verdict}",
                    100.0 * r,
                    100.0 * MAX_ORACLE_RATIO
                );
            }
            if let (true, Some(w), Some(j), Some(c)) = (
                s.stack == Stack::gl_llvmpipe(),
                d.worker_warm_cps,
                d.judged_cps,
                d.judged_cached_cps,
            ) {
                let verdict = |v: f64| {
                    if v >= MIN_JUDGED_SHARE {
                        "met"
                    } else {
                        "MISSED"
                    }
                };
                let _ = writeln!(
                    out,
                    "{name}: judged cases per second {:.0}% of the warm worker's (target >= \
                     {:.0}%): {}; with both predictions cached (as in umbra run) {:.0}%: {}",
                    100.0 * j / w,
                    100.0 * MIN_JUDGED_SHARE,
                    verdict(j / w),
                    100.0 * c / w,
                    verdict(c / w)
                );
            }
            if let Some(h) = &s.harness {
                let _ = writeln!(
                    out,
                    "{name}: worker start {:.0} ms; verdicts {} pass, {} fail, {} unsupported{}",
                    1e3 * h.spawn_s,
                    h.pass,
                    h.fail,
                    h.unsupported,
                    h.first_failure
                        .as_ref()
                        .map_or(String::new(), |f| format!(" (first: {f})"))
                );
            }
            if let Some(p) = &s.in_process {
                let _ = writeln!(
                    out,
                    "{name}: {} ({:.0} ms to open){}",
                    p.renderer,
                    1e3 * p.open_s,
                    p.unsupported_example
                        .as_ref()
                        .map_or(String::new(), |u| format!("; unsupported e.g.: {u}"))
                );
            }
            for m in &s.missing {
                let _ = writeln!(out, "{name}: not measured: {m}");
            }
        }
        out
    }

    /// The figures as JSON: per stack the raw totals (seconds) and the derived rates and ratios.
    pub fn json(&self) -> String {
        let num = |v: Option<f64>| v.filter(|v| v.is_finite());
        let stacks: Vec<serde_json::Value> = self
            .stacks
            .iter()
            .map(|s| {
                let d = s.derived(self.cases);
                let p = s.in_process.as_ref();
                let h = s.harness.as_ref();
                let b = p.and_then(|p| p.bare.as_ref());
                serde_json::json!({
                    "stack": s.stack.name(),
                    "ran": p.map(|p| p.ran),
                    "unsupported": p.map(|p| p.unsupported),
                    "worker_cold_cases_per_s": num(d.worker_cold_cps),
                    "worker_warm_cases_per_s": num(d.worker_warm_cps),
                    "judged_cases_per_s": num(d.judged_cps),
                    "judged_cached_cases_per_s": num(d.judged_cached_cps),
                    "backend_ms_per_case": num(d.backend_ms),
                    "bare_ms_per_case": num(d.bare_ms),
                    "bare_with_queries_ms_per_case": num(d.bare_queries_ms),
                    "harness_overhead": num(d.overhead),
                    "worker_overhead": num(d.worker_overhead),
                    "cold_over_warm": num(d.cold_over_warm),
                    "oracle_ms_per_case": num(d.oracle_ms),
                    "oracle_over_backend": num(d.oracle_ratio),
                    "gl_calls": b.map(|b| b.calls),
                    "gl_queries": b.map(|b| b.queries),
                    "replay_read_mismatches": b.map(|b| b.read_mismatches),
                    "verdict_pass": h.map(|h| h.pass),
                    "verdict_fail": h.map(|h| h.fail),
                    "missing": s.missing.join("; "),
                })
            })
            .collect();
        let doc = serde_json::json!({
            "cases": self.cases,
            "seed": self.seed,
            "rounds": self.rounds,
            "lp_num_threads": self.lp_threads,
            "stacks": stacks,
        });
        let mut text = serde_json::to_string_pretty(&doc).expect("a JSON value always serializes");
        text.push('\n');
        text
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn json_parses_back_with_nulls_for_what_was_not_measured() {
        let report = Report {
            lp_threads: "0".into(),
            cases: 3,
            seed: 7,
            rounds: 1,
            stacks: vec![StackReport {
                missing: vec!["worker: \"quoted\"\nand a newline".into()],
                ..StackReport::default()
            }],
        };
        let v: serde_json::Value = match serde_json::from_str(&report.json()) {
            Ok(v) => v,
            Err(e) => panic!("{e}\n{}", report.json()),
        };
        assert_eq!(v["cases"], 3);
        assert_eq!(v["lp_num_threads"], "0");
        let row = &v["stacks"][0];
        assert_eq!(row["stack"], "gl-llvmpipe");
        assert!(row["judged_cases_per_s"].is_null());
        assert_eq!(row["missing"], "worker: \"quoted\"\nand a newline");
    }
}
