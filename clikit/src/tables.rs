//! Where the binaries find their default table when no `--table` is given, so that an
//! installed or moved binary still works, and says where it looked when it cannot.

use std::path::{Path, PathBuf};

/// The places searched for the table file `name` (e.g. `default.h5`), in order:
/// `$CAPBRIDGE_TABLE` (a file path, used as given); next to the executable (`DIR/name`,
/// `DIR/tables/name`, `DIR/../share/capbridge/name`); `$XDG_DATA_HOME/capbridge/name`
/// (default `~/.local/share`); each `$XDG_DATA_DIRS` entry (default `/usr/local/share:/usr/share`)
/// `/capbridge/name`; the source tree the binary was built from (`source/tables/name`).
pub fn candidates(name: &str, source: &Path) -> Vec<PathBuf> {
    let mut c = Vec::new();
    if let Some(p) = std::env::var_os("CAPBRIDGE_TABLE") {
        return vec![PathBuf::from(p)];
    }
    if let Some(dir) = std::env::current_exe().ok().and_then(|e| e.parent().map(Path::to_path_buf))
    {
        c.push(dir.join(name));
        c.push(dir.join("tables").join(name));
        c.push(dir.join("../share/capbridge").join(name));
    }
    let home = std::env::var_os("HOME").map(PathBuf::from);
    match std::env::var_os("XDG_DATA_HOME").filter(|v| !v.is_empty()) {
        Some(d) => c.push(PathBuf::from(d).join("capbridge").join(name)),
        None => {
            if let Some(h) = &home {
                c.push(h.join(".local/share/capbridge").join(name));
            }
        }
    }
    let dirs = std::env::var("XDG_DATA_DIRS")
        .ok()
        .filter(|v| !v.is_empty())
        .unwrap_or_else(|| "/usr/local/share:/usr/share".into());
    for d in dirs.split(':').filter(|d| !d.is_empty()) {
        c.push(Path::new(d).join("capbridge").join(name));
    }
    c.push(source.join("tables").join(name));
    c
}

/// The first of [`candidates`] that is a file.
///
/// # Errors
/// None is: the message lists every place searched and how to name a table.
pub fn find(name: &str, source: &Path) -> Result<PathBuf, String> {
    let c = candidates(name, source);
    if let Some(p) = c.iter().find(|p| p.is_file()) {
        return Ok(std::fs::canonicalize(p).unwrap_or_else(|_| p.clone()));
    }
    let list: Vec<String> = c.iter().map(|p| format!("  {}", p.display())).collect();
    Err(format!(
        "no table given (--table) and no {name} found; looked in:\n{}\nset CAPBRIDGE_TABLE, pass \
         --table, or copy the table to one of these places",
        list.join("\n")
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_environment_wins_and_a_miss_lists_the_places() {
        // One test, so the environment is not changed under another test of this crate.
        let dir = std::env::temp_dir().join(format!("clikit-tables-{}", std::process::id()));
        std::fs::create_dir_all(dir.join("capbridge")).unwrap();
        std::env::remove_var("CAPBRIDGE_TABLE");
        std::env::set_var("XDG_DATA_HOME", &dir);
        std::env::set_var("XDG_DATA_DIRS", "/nonexistent-a:/nonexistent-b");
        let nowhere = Path::new("/nonexistent-source");
        let e = find("t.h5", nowhere).unwrap_err();
        for p in ["/nonexistent-a/capbridge/t.h5", "/nonexistent-source/tables/t.h5"] {
            assert!(e.contains(p), "{e}");
        }
        assert!(e.contains(&dir.join("capbridge/t.h5").display().to_string()), "{e}");
        std::fs::write(dir.join("capbridge/t.h5"), b"x").unwrap();
        assert_eq!(find("t.h5", nowhere).unwrap(), dir.join("capbridge/t.h5"));
        std::env::set_var("CAPBRIDGE_TABLE", "/elsewhere/mine.h5");
        assert_eq!(candidates("t.h5", nowhere), vec![PathBuf::from("/elsewhere/mine.h5")]);
        std::env::remove_var("CAPBRIDGE_TABLE");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
