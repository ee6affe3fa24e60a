//! Where the entries that need files write them: one folder per process and
//! thread (the replay test runs on several threads), emptied of the previous
//! input's files before each input, so that an input's result depends on
//! that input alone.

use std::path::{Path, PathBuf};

/// This thread's scratch folder, created on first use.
pub fn folder() -> PathBuf {
    let id = format!("{:?}", std::thread::current().id());
    let digits: String = id.chars().filter(char::is_ascii_digit).collect();
    let dir = std::env::temp_dir().join(format!("fpiac-fuzz-{}-{digits}", std::process::id()));
    let _ = std::fs::create_dir_all(&dir);
    dir
}

/// Writes `files` (name, bytes) into this thread's scratch folder after
/// removing `names` (every name an entry may write), and returns the folder.
pub fn write(names: &[&str], files: &[(&str, &[u8])]) -> PathBuf {
    let dir = folder();
    for name in names {
        let _ = std::fs::remove_file(dir.join(name));
    }
    for (name, bytes) in files {
        let _ = std::fs::write(dir.join(name), bytes);
    }
    dir
}

/// The repository's root (the fuzz crate is one folder below it).
pub fn repository() -> PathBuf {
    let here = Path::new(env!("CARGO_MANIFEST_DIR"));
    if here.join("graphs").is_dir() {
        here.to_path_buf()
    } else {
        here.join("..")
    }
}
