//! `umbra merge --out DIR SHARD...`: joins the reports of shard runs (`umbra run --shard I/N`)
//! into one, read from their journals: the cases in the order one run of them all gives
//! (column, then suite before generated cases, then the unsharded case list), the case folders
//! copied, the provenance of every shard's stacks. A shard that did not finish makes the
//! merged report incomplete.

use std::collections::HashSet;
use std::path::{Path, PathBuf};

use clap::Parser;

use super::journal::{self, Entry, Line};
use super::{console, missing_note, write_files, RunSummary};
use crate::cli::{self, Outcome};
use crate::report::completion::Completion;
use crate::report::output;
use crate::report::provenance::Provenance;
use crate::report::results;

/// `umbra merge`'s arguments.
#[derive(Debug, Parser)]
pub struct MergeArgs {
    /// Report directory of the merged report.
    #[arg(long)]
    pub out: PathBuf,
    /// The shards' report directories.
    #[arg(required = true)]
    pub shards: Vec<PathBuf>,
}

/// Merges the shards, prints a line per column and the verdict; exit status 1 on an unexpected
/// failure, crash or timeout, or a shard that did not finish.
pub fn merge_command(args: MergeArgs) -> Outcome {
    let (summary, completion) = merge(&args.out, &args.shards)?;
    for line in console::column_lines(&summary.reports, &summary.columns) {
        println!("{line}");
    }
    if let Some(marker) = completion.marker() {
        println!("{marker}");
    }
    println!("report: {}", args.out.join("summary.txt").display());
    println!(
        "{}",
        console::verdict_line(&summary.reports, summary.missing.len())
    );
    let clean = summary.bad().is_empty() && completion == Completion::Finished;
    Ok(cli::verdict(clean))
}

/// What the shards' journals hold together.
#[derive(Default)]
struct Joined {
    columns: Vec<String>,
    missing: Vec<(String, String)>,
    lints: Vec<(usize, String)>,
    notes: Vec<String>,
    cases: Vec<Entry>,
    unfinished: Vec<String>,
    provenance: Option<Provenance>,
}

/// Writes the merged report of `shards` into `out`; returns it and whether every shard finished.
pub fn merge(out: &Path, shards: &[PathBuf]) -> Result<(RunSummary, Completion), String> {
    let same = |d: &PathBuf| d.canonicalize().ok() == out.canonicalize().ok();
    if let Some(d) = shards.iter().find(|d| same(d)) {
        return Err(format!(
            "{}: a shard cannot be merged into itself",
            d.display()
        ));
    }
    let _lock = output::prepare(out)?;
    let mut joined = Joined::default();
    for dir in shards {
        join_shard(&mut joined, dir)?;
        copy_tree(&dir.join("cases"), &out.join("cases"))
            .map_err(|e| format!("{}: cannot copy its case folders: {e}", dir.display()))?;
    }
    let position = |c: &str| joined.columns.iter().position(|x| x == c);
    joined
        .cases
        .sort_by_key(|e| (position(&e.record.column), e.stage, e.index));
    let mut seen = HashSet::new();
    for e in &joined.cases {
        if !seen.insert((&e.record.column, e.stage, e.index)) {
            return Err(format!(
                "case {} is in two shards (the same shard given twice?)",
                e.record.name
            ));
        }
    }
    joined.lints.sort_by_key(|(index, _)| *index);
    let mut summary = RunSummary {
        reports: joined
            .cases
            .iter()
            .map(Entry::report)
            .collect::<Result<_, _>>()?,
        columns: joined.columns,
        provenance: joined.provenance.unwrap_or_default(),
        notes: joined.notes,
        ..RunSummary::default()
    };
    summary.provenance.command_line = std::env::args().collect();
    let mut notes: Vec<String> = joined
        .missing
        .iter()
        .map(|(stack, why)| missing_note(stack, why))
        .collect();
    notes.extend(joined.lints.into_iter().map(|(_, text)| text));
    notes.extend(summary.notes.iter().cloned());
    let completion = match joined.unfinished.is_empty() {
        true => Completion::Finished,
        false => Completion::Failed(format!(
            "merged shards that did not finish: {}",
            joined.unfinished.join("; ")
        )),
    };
    write_files(out, &mut summary, &notes, &completion)?;
    Ok((summary, completion))
}

/// Adds the journal, provenance and completion of the shard in `dir`.
fn join_shard(joined: &mut Joined, dir: &Path) -> Result<(), String> {
    for line in journal::read(&dir.join(journal::FILE))? {
        match line {
            Line::Run { .. } => {}
            Line::Column { name } => {
                if !joined.columns.contains(&name) {
                    joined.columns.push(name);
                }
            }
            Line::Missing { stack, why } => {
                if !joined.missing.iter().any(|(s, _)| *s == stack) {
                    joined.missing.push((stack, why));
                }
            }
            Line::Lint { index, text } => joined.lints.push((index, text)),
            Line::Note { text } => joined.notes.push(text),
            Line::Case(e) => {
                if !joined.columns.contains(&e.record.column) {
                    joined.columns.push(e.record.column.clone());
                }
                joined.cases.push(*e);
            }
        }
    }
    let results = results::read_json(&dir.join("results.json"))?;
    if let Some(marker) = results.incomplete {
        joined
            .unfinished
            .push(format!("{}: {marker}", dir.display()));
    }
    let Some(p) = Provenance::read(dir) else {
        return Ok(());
    };
    match &mut joined.provenance {
        None => joined.provenance = Some(p),
        Some(all) => {
            for s in p.stacks {
                if !all.stacks.iter().any(|x| x.name == s.name) {
                    all.stacks.push(s);
                }
            }
            for w in p.warnings {
                if !all.warnings.contains(&w) {
                    all.warnings.push(w);
                }
            }
        }
    }
    Ok(())
}

/// Copies the files under `from` into `to` (folders created; a missing `from` copies nothing).
fn copy_tree(from: &Path, to: &Path) -> std::io::Result<()> {
    let Ok(entries) = std::fs::read_dir(from) else {
        return Ok(());
    };
    std::fs::create_dir_all(to)?;
    for entry in entries {
        let entry = entry?;
        let target = to.join(entry.file_name());
        if entry.file_type()?.is_dir() {
            copy_tree(&entry.path(), &target)?;
        } else {
            std::fs::copy(entry.path(), &target)?;
        }
    }
    Ok(())
}
