//! Every input the fuzzer (or a person) ever found failing, replayed through its target's oracle:
//! no panic, no non-finite success, a message for every refusal. `tests/fuzz-corpus/TARGET/`
//! holds them, one file each (the CLI's: one argument per line, paths from the repository root).

#![allow(clippy::unwrap_used, clippy::panic)]

use std::path::PathBuf;
use std::time::Instant;

use poise_app::fuzz::Target;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..")
}

#[test]
fn every_corpus_input_is_handled() {
    // The CLI inputs name files from the repository root.
    std::env::set_current_dir(root()).unwrap();
    let mut seen = 0;
    for target in Target::ALL {
        let dir = root().join("tests/fuzz-corpus").join(target.name());
        let mut files: Vec<PathBuf> = std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().path()).collect();
        files.sort();
        assert!(!files.is_empty(), "no corpus for {}", target.name());
        for f in files {
            let input = std::fs::read(&f).unwrap();
            let t = Instant::now();
            let outcome = std::panic::catch_unwind(|| target.run(&input));
            match outcome {
                Ok(Ok(())) => {}
                Ok(Err(why)) => panic!("{}: {why}", f.display()),
                Err(_) => panic!("{}: panicked", f.display()),
            }
            // A hang was a defect: each input is handled in well under a minute (debug build).
            assert!(t.elapsed().as_secs() < 60, "{}: took {:?}", f.display(), t.elapsed());
            seen += 1;
        }
    }
    assert!(seen >= 60, "only {seen} corpus inputs");
}
