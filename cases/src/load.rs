//! Reading and writing scene files (RON).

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
    let io = |source| LoadError::Io {
        file: file.clone(),
        source,
    };
    let len = std::fs::metadata(path).map_err(io)?.len();
    if len > MAX_FILE_BYTES {
        return Err(LoadError::Invalid {
            file,
            path: "(file)".into(),
            message: format!("{len} bytes, at most {MAX_FILE_BYTES}"),
        });
    }
    let text = std::fs::read_to_string(path).map_err(io)?;
    parse(&text, &file)
}

/// Parses and validates scene text; `file` names it in errors.
pub fn parse(text: &str, file: &str) -> Result<Scene, LoadError> {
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
