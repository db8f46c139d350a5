//! The conformance matrix: feature group x column, counts per status.

use std::collections::BTreeMap;

use super::case::{CaseReport, Status};

/// Renders the matrix as text: one row per group, one column per stack (or profile), each cell
/// the non-zero status counts, e.g. "12 pass 1 FAIL".
pub fn render(reports: &[CaseReport], columns: &[String]) -> String {
    let mut cells: BTreeMap<(&str, &str), BTreeMap<Status, usize>> = BTreeMap::new();
    let mut groups: Vec<&str> = reports.iter().map(|r| r.group.as_str()).collect();
    groups.sort_unstable();
    groups.dedup();
    for r in reports {
        *cells
            .entry((r.group.as_str(), r.column.as_str()))
            .or_default()
            .entry(r.status)
            .or_default() += 1;
    }
    let cell = |g: &str, c: &str| -> String {
        match cells.get(&(g, c)) {
            None => "-".into(),
            Some(counts) => Status::ALL
                .iter()
                .filter_map(|s| counts.get(s).map(|n| format!("{n} {s}")))
                .collect::<Vec<_>>()
                .join(" "),
        }
    };
    let group_width = groups.iter().map(|g| g.len()).max().unwrap_or(5).max(5);
    let widths: Vec<usize> = columns
        .iter()
        .map(|c| {
            groups
                .iter()
                .map(|g| cell(g, c).len())
                .max()
                .unwrap_or(1)
                .max(c.len())
        })
        .collect();
    let mut out = format!("{:group_width$}", "group");
    for (c, w) in columns.iter().zip(&widths) {
        out.push_str(&format!(" | {c:w$}"));
    }
    out.push('\n');
    out.push_str(&"-".repeat(out.len().saturating_sub(1)));
    out.push('\n');
    for g in &groups {
        out.push_str(&format!("{g:group_width$}"));
        for (c, w) in columns.iter().zip(&widths) {
            out.push_str(&format!(" | {:w$}", cell(g, c)));
        }
        out.push('\n');
    }
    out
}
