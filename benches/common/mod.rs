//! Shared by the benchmarks: where the shared models and data are.

use std::path::PathBuf;

/// `$OSC_SHARED`, else `../shared` next to the repository; `None` when absent.
pub fn shared_dir() -> Option<PathBuf> {
    let dir = std::env::var_os("OSC_SHARED")
        .filter(|s| !s.is_empty())
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..").join("shared"));
    dir.is_dir().then_some(dir)
}
