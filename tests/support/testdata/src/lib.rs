//! Where the real test data lives, for the tests, the benchmarks and the examples alike:
//! `shared/data/` beside the checkout (as CI lays it out) or above it, or `$POISE_SHARED_DATA`.

use std::path::PathBuf;

/// The path of `shared/data/<rel>`; panics with what to set where it is not found (test code).
#[allow(clippy::panic)]
pub fn shared_data(rel: &str) -> PathBuf {
    if let Ok(dir) = std::env::var("POISE_SHARED_DATA") {
        return PathBuf::from(dir).join(rel);
    }
    let mut dir = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    loop {
        let candidate = dir.join("shared/data").join(rel);
        if candidate.exists() {
            return candidate;
        }
        if !dir.pop() {
            panic!(
                "shared/data/{rel} not found beside or above {} (set POISE_SHARED_DATA)",
                env!("CARGO_MANIFEST_DIR")
            );
        }
    }
}
