//! Findings grouped by what they are: every bad case (new) and every expected failure (known),
//! keyed by its signature, or by its status and the first line of its detail when it has none
//! (a crash, a timeout). New groups come first ("newest": not excused by the expectations or
//! the baseline), each group's cases and the groups in report order.

use super::case::{CaseReport, Status};

/// The cases that share one key.
#[derive(Debug, Clone)]
pub struct FindingGroup<'a> {
    /// The signature's text, or `<status>: <first line of detail>`.
    pub key: String,
    /// Expected failures (known bugs), not new findings.
    pub known: bool,
    pub cases: Vec<&'a CaseReport>,
}

/// What a finding is, as the report groups it.
pub fn key(r: &CaseReport) -> String {
    match &r.signature {
        Some(s) if !s.is_empty() => s.to_string(),
        _ => format!("{}: {}", r.status, r.detail.lines().next().unwrap_or("")),
    }
}

/// The finding groups of `reports`: new ones first.
pub fn groups(reports: &[CaseReport]) -> Vec<FindingGroup<'_>> {
    let mut groups: Vec<FindingGroup> = Vec::new();
    for known in [false, true] {
        let start = groups.len();
        for r in reports {
            let counts = if known {
                r.status == Status::ExpectedFail
            } else {
                r.status.is_bad()
            };
            if !counts {
                continue;
            }
            let k = key(r);
            match groups[start..].iter_mut().find(|g| g.key == k) {
                Some(g) => g.cases.push(r),
                None => groups.push(FindingGroup {
                    key: k,
                    known,
                    cases: vec![r],
                }),
            }
        }
    }
    groups
}
