//! Recently opened files, kept in `$XDG_CONFIG_HOME/ferromol/recent.txt`.

use std::path::{Path, PathBuf};

/// The list of recent files, newest first.
#[derive(Debug, Default, Clone)]
pub struct RecentFiles {
    file: Option<PathBuf>,
    /// The files, newest first.
    pub paths: Vec<PathBuf>,
}

const KEEP: usize = 10;

/// The default list file (`FERROMOL_RECENT` overrides; `None` without a home).
pub fn default_file() -> Option<PathBuf> {
    if let Some(p) = std::env::var_os("FERROMOL_RECENT") {
        return Some(PathBuf::from(p));
    }
    let base = std::env::var_os("XDG_CONFIG_HOME")
        .map(PathBuf::from)
        .or_else(|| std::env::var_os("HOME").map(|h| PathBuf::from(h).join(".config")))?;
    Some(base.join("ferromol").join("recent.txt"))
}

impl RecentFiles {
    /// Reads the list from `file` (missing file: empty list).
    pub fn load(file: Option<PathBuf>) -> RecentFiles {
        let paths = file
            .as_ref()
            .and_then(|f| std::fs::read_to_string(f).ok())
            .map(|t| {
                t.lines()
                    .filter(|l| !l.is_empty())
                    .map(PathBuf::from)
                    .collect()
            })
            .unwrap_or_default();
        RecentFiles { file, paths }
    }

    /// Puts `path` first and writes the list back (failures only logged: a read-only home
    /// must not stop the viewer).
    pub fn add(&mut self, path: &Path) {
        let path = path.canonicalize().unwrap_or_else(|_| path.to_path_buf());
        self.paths.retain(|p| p != &path);
        self.paths.insert(0, path);
        self.paths.truncate(KEEP);
        if let Some(f) = &self.file {
            let text: String = self
                .paths
                .iter()
                .map(|p| format!("{}\n", p.display()))
                .collect();
            let written = f
                .parent()
                .map_or(Ok(()), std::fs::create_dir_all)
                .and_then(|_| std::fs::write(f, text));
            if let Err(e) = written {
                tracing::debug!("recent files {}: {e}", f.display());
            }
        }
    }
}
