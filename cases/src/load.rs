//! Reading and writing scene files (RON).

use std::fs::File;
use std::io::Read;
use std::path::Path;

use crate::ir::Scene;
use crate::validate::validate;

/// Why a scene file was refused: where (file, line, column or field path) and what.
#[derive(Debug, thiserror::Error)]
pub enum LoadError {
    #[error("{file}: cannot read: {source}")]
    Io {
        file: String,
        source: std::io::Error,
    },
    #[error("{file}:{line}:{column}: {message}")]
    Syntax {
        file: String,
        line: usize,
        column: usize,
        message: String,
    },
    #[error("{file}: {path}: {message}")]
    Invalid {
        file: String,
        path: String,
        message: String,
    },
}

/// Largest scene file read, in bytes.
pub const MAX_FILE_BYTES: u64 = 64 << 20;

/// Reads, parses and validates a scene file.
pub fn load_file(path: &Path) -> Result<Scene, LoadError> {
    let file = path.display().to_string();
    match File::open(path) {
        Ok(f) => load_reader(f, &file),
        Err(source) => Err(LoadError::Io { file, source }),
    }
}

/// Reads at most [`MAX_FILE_BYTES`] from `reader` whatever it claims to hold (a pipe or a
/// device has no size), then parses and validates the scene; `file` names it in errors.
pub fn load_reader(reader: impl Read, file: &str) -> Result<Scene, LoadError> {
    let mut bytes = Vec::new();
    reader
        .take(MAX_FILE_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(|source| LoadError::Io {
            file: file.to_string(),
            source,
        })?;
    if bytes.len() as u64 > MAX_FILE_BYTES {
        return Err(LoadError::Invalid {
            file: file.to_string(),
            path: "(file)".into(),
            message: format!("longer than the limit of {MAX_FILE_BYTES} bytes"),
        });
    }
    match String::from_utf8(bytes) {
        Ok(text) => parse(&text, file),
        Err(e) => {
            let valid = &e.as_bytes()[..e.utf8_error().valid_up_to()];
            let (line, column) = end_position(std::str::from_utf8(valid).unwrap_or_default());
            Err(LoadError::Syntax {
                file: file.to_string(),
                line,
                column,
                message: "invalid UTF-8".into(),
            })
        }
    }
}

/// Line and column (1-based, in characters) just past the end of `text`.
fn end_position(text: &str) -> (usize, usize) {
    let line = text.matches('\n').count() + 1;
    let last = text.rsplit('\n').next().unwrap_or_default();
    (line, last.chars().count() + 1)
}

/// Parses and validates scene text; `file` names it in errors. A leading byte order mark is
/// skipped, as editors do; positions count from the character after it.
pub fn parse(text: &str, file: &str) -> Result<Scene, LoadError> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let scene: Scene = ron::from_str(text).map_err(|e| LoadError::Syntax {
        file: file.to_string(),
        line: e.span.start.line,
        column: e.span.start.col,
        message: e.code.to_string(),
    })?;
    validate(&scene).map_err(|e| LoadError::Invalid {
        file: file.to_string(),
        path: e.path,
        message: e.message,
    })?;
    Ok(scene)
}

/// Writes a scene as pretty RON.
pub fn to_ron(scene: &Scene) -> String {
    let config = ron::ser::PrettyConfig::new()
        .depth_limit(6)
        .struct_names(false)
        .compact_arrays(true);
    ron::ser::to_string_pretty(scene, config).expect("a Scene always serializes")
}
