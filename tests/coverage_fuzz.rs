//! The fuzz targets of `poise_app::fuzz`, coverage guided: `bash tests/fuzz.sh --coverage TARGET
//! SECONDS` runs one under libFuzzer through bolero (`cargo bolero test --sanitizer NONE`, on
//! stable Rust), seeded with the same seeds and corpus as the mutation fuzzer, and writes what
//! fails to `tests/fuzz-corpus/TARGET/` (which `tests/fuzz_corpus.rs` replays in CI). Under
//! `cargo test` each target runs a few hundred random inputs: the harness itself stays tested.

#![allow(clippy::panic)]

use poise_app::fuzz::Target;

/// A failure is a panic (bolero's signal): a target's `Err` names the broken oracle. A macro, so
/// that `check!` stands in each test's own function (bolero names the target after it).
macro_rules! target {
    ($name:ident, $target:expr, $iterations:expr) => {
        #[test]
        fn $name() {
            // The CLI inputs name files from the repository root.
            let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
            let _ = std::env::set_current_dir(root);
            let target: Target = $target;
            bolero::check!().with_iterations($iterations).with_max_len(1 << 16).for_each(|input: &[u8]| {
                if let Err(why) = target.run(input) {
                    panic!("{}: {why}", target.name());
                }
            });
        }
    };
}

target!(import, Target::Import, 300);
target!(project, Target::Project, 300);
target!(rig, Target::Rig, 300);
target!(cli, Target::Cli, 100);
target!(fit, Target::Fit, 100);
target!(catalogue, Target::Catalogue, 300);
target!(patients, Target::Patients, 300);
