//! Which cases a run executes: `--include` and `--exclude` globs and `--caselist` on the scene
//! names, then `--shard I/N`, which keeps every N-th of the cases left (deqp-runner's
//! `--fraction`), so that N machines given the same list run each case exactly once.

use std::collections::BTreeSet;
use std::fmt;
use std::path::Path;
use std::str::FromStr;

/// One of N parts of the cases: the `index`-th (1-based, as CI systems count CI_NODE_INDEX).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    pub index: usize,
    pub total: usize,
}

impl FromStr for Shard {
    type Err = String;

    fn from_str(text: &str) -> Result<Shard, String> {
        let bad = || format!("shard {text:?}: expected I/N with 1 <= I <= N (e.g. 2/4)");
        let (i, n) = text.split_once('/').ok_or_else(bad)?;
        let index: usize = i.trim().parse().map_err(|_| bad())?;
        let total: usize = n.trim().parse().map_err(|_| bad())?;
        if index == 0 || index > total {
            return Err(bad());
        }
        Ok(Shard { index, total })
    }
}

impl fmt::Display for Shard {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}/{}", self.index, self.total)
    }
}

/// The case filter of a run.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct Selection {
    /// Globs (`*`, `?`) of scene names to run; empty: every scene.
    pub include: Vec<String>,
    /// Globs of scene names not to run.
    pub exclude: Vec<String>,
    /// The scene names of a case list file, when one was given.
    pub caselist: Option<BTreeSet<String>>,
    pub shard: Option<Shard>,
}

impl Selection {
    /// The names of a case list: one per line, blank lines and `#` comments skipped; a
    /// `<column>@<scene>` line (as results.csv names cases) selects its scene.
    pub fn read_caselist(path: &Path) -> Result<BTreeSet<String>, String> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| format!("{}: cannot read the case list: {e}", path.display()))?;
        Ok(text
            .lines()
            .map(|l| l.split('#').next().unwrap_or("").trim())
            .filter(|l| !l.is_empty())
            .map(|l| {
                let name = l.split(',').next().unwrap_or(l);
                name.rsplit_once('@')
                    .map_or(name, |(_, scene)| scene)
                    .to_string()
            })
            .collect())
    }

    /// Whether the filters (not the shard) keep the scene `name`.
    pub fn wants(&self, name: &str) -> bool {
        (self.include.is_empty() || self.include.iter().any(|g| glob_match(g, name)))
            && !self.exclude.iter().any(|g| glob_match(g, name))
            && self.caselist.as_ref().is_none_or(|l| l.contains(name))
    }

    /// The positions in `names` this run executes: those the filters keep, then this shard's
    /// every N-th of them.
    pub fn pick<'a>(&self, names: impl IntoIterator<Item = &'a str>) -> Vec<usize> {
        let wanted = names
            .into_iter()
            .enumerate()
            .filter(|(_, n)| self.wants(n))
            .map(|(i, _)| i);
        match self.shard {
            None => wanted.collect(),
            Some(s) => wanted
                .enumerate()
                .filter(|(k, _)| k % s.total == s.index - 1)
                .map(|(_, i)| i)
                .collect(),
        }
    }

    /// The selection in words (part of what a resumed run must match).
    pub fn describe(&self) -> String {
        let list = self.caselist.as_ref().map(|l| {
            let names: Vec<&str> = l.iter().map(String::as_str).collect();
            names.join(",")
        });
        format!(
            "include [{}] exclude [{}] caselist [{}] shard {}",
            self.include.join(","),
            self.exclude.join(","),
            list.unwrap_or_else(|| "none".into()),
            self.shard.map_or("none".into(), |s| s.to_string())
        )
    }
}

/// Whether `name` matches `pattern`, where `*` stands for any run of characters and `?` for
/// one.
pub fn glob_match(pattern: &str, name: &str) -> bool {
    let p: Vec<char> = pattern.chars().collect();
    let n: Vec<char> = name.chars().collect();
    // The classic greedy match with one backtrack point: the last `*` seen.
    let (mut pi, mut ni) = (0, 0);
    let mut star: Option<(usize, usize)> = None;
    while ni < n.len() {
        match p.get(pi) {
            Some('*') => {
                star = Some((pi, ni));
                pi += 1;
            }
            Some(&c) if c == '?' || c == n[ni] => {
                pi += 1;
                ni += 1;
            }
            _ => match star {
                Some((sp, sn)) => {
                    pi = sp + 1;
                    ni = sn + 1;
                    star = Some((sp, sn + 1));
                }
                None => return false,
            },
        }
    }
    p[pi..].iter().all(|&c| c == '*')
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn globs_match_runs_and_single_characters() {
        assert!(glob_match("blend-*", "blend-add-rgba8"));
        assert!(glob_match("*-rgba8", "blend-add-rgba8"));
        assert!(glob_match("b?end*a*8", "blend-add-rgba8"));
        assert!(glob_match("*", ""));
        assert!(!glob_match("blend-*", "stencil-incr"));
        assert!(!glob_match("blend", "blend-add"));
        assert!(!glob_match("*-rgba", "blend-add-rgba8"));
    }

    #[test]
    fn shards_partition_the_filtered_cases() {
        let names = ["a1", "b1", "a2", "a3", "b2", "a4", "a5"];
        let only_a = Selection {
            include: vec!["a*".into()],
            ..Selection::default()
        };
        assert_eq!(only_a.pick(names), vec![0, 2, 3, 5, 6]);
        let parts: Vec<Vec<usize>> = (1..=2)
            .map(|index| {
                let s = Selection {
                    shard: Some(Shard { index, total: 2 }),
                    ..only_a.clone()
                };
                s.pick(names)
            })
            .collect();
        assert_eq!(parts, vec![vec![0, 3, 6], vec![2, 5]]);
    }

    #[test]
    fn a_shard_is_i_of_n_counted_from_one() {
        assert_eq!("2/4".parse(), Ok(Shard { index: 2, total: 4 }));
        assert!("0/4".parse::<Shard>().is_err());
        assert!("5/4".parse::<Shard>().is_err());
        assert!("2".parse::<Shard>().is_err());
    }
}
