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

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(name: &str) -> PathBuf {
        let d = Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../target/viewer-test-output/recent")
            .join(name);
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    #[test]
    fn the_list_keeps_ten_newest_first_without_repeats_and_survives_a_restart() {
        let dir = scratch("keep");
        let file = dir.join("sub/recent.txt");
        let mut r = RecentFiles::load(Some(file.clone()));
        assert!(r.paths.is_empty(), "a missing list is empty");
        for i in 0..12 {
            r.add(&dir.join(format!("f{i}.pdb")));
        }
        r.add(&dir.join("f5.pdb"));
        assert_eq!(r.paths.len(), KEEP);
        assert!(r.paths[0].ends_with("f5.pdb"));
        assert!(r.paths[1].ends_with("f11.pdb"));
        assert_eq!(r.paths.iter().filter(|p| p.ends_with("f5.pdb")).count(), 1);
        let again = RecentFiles::load(Some(file));
        assert_eq!(again.paths, r.paths);
    }

    #[test]
    fn ferromol_recent_overrides_the_config_folder() {
        // Each test runs in its own process under nextest, so the variable stays local.
        let file = scratch("env").join("mine.txt");
        std::env::set_var("FERROMOL_RECENT", &file);
        assert_eq!(default_file(), Some(file));
        std::env::remove_var("FERROMOL_RECENT");
        std::env::set_var("XDG_CONFIG_HOME", "/tmp/ferromol-config");
        assert_eq!(
            default_file(),
            Some(PathBuf::from("/tmp/ferromol-config/ferromol/recent.txt"))
        );
    }
}
