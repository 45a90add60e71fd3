//! A seeded, in-process mutation fuzzer for the targets in `poise_app::fuzz` (stable Rust, no
//! cargo-fuzz): each input is a seed with one to four mutations stacked (byte flips, inserted
//! tokens such as `1e308`, `1e-320`, `NaN`, an empty cell or another delimiter, deleted or
//! repeated ranges, swapped or dropped lines, numbers replaced, truncation, splices of two seeds).
//! A panic, a hang (one input over `--hang-s` seconds) or an oracle failure is written to
//! `--corpus DIR/TARGET/` as a file that `tests/fuzz_corpus.rs` then replays in CI.
//!
//! `cargo run --release -p poise-app --example fuzz -- --target import --inputs 1000000 --seed 1
//!   --seeds DIR... --corpus tests/fuzz-corpus`

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use poise_app::fuzz::Target;
use poise_core::math::rng::Rng;

const TOKENS: &[&str] = &[
    "1e308",
    "-1e308",
    "1e-320",
    "-1e-320",
    "NaN",
    "nan",
    "inf",
    "-inf",
    "",
    ",",
    ";",
    "\t",
    "\n",
    "\r\n",
    "\"",
    "0",
    "-0",
    "-1",
    "99999999999999999999",
    "\u{feff}",
    "1,5",
    "0,0200",
    "1.234,5",
    "1e",
    "--",
    "=",
    "==",
    "-",
    "{",
    "}",
    "[",
    "]",
    "null",
    "true",
    "\"version\": 2",
    "(mm)",
    "[N]",
    "(s)",
    "()",
    "#",
    "\u{2212}1",
    "1'234.5",
    "P1",
    "D1",
    "x",
    "1e400",
    "0x10",
    "--set",
    "--json",
    "k1=",
    "1-3",
    "3-1",
    "2-2",
    ",,,,",
    "\u{00e9}",
    "\u{65f6}\u{95f4}",
];

fn random_token(rng: &mut Rng) -> &'static str {
    TOKENS[(rng.next_u64() % TOKENS.len() as u64) as usize]
}

fn below(rng: &mut Rng, n: usize) -> usize {
    if n == 0 { 0 } else { (rng.next_u64() % n as u64) as usize }
}

/// One mutation of `data` (another seed `other` for splices).
fn mutate(data: &mut Vec<u8>, other: &[u8], rng: &mut Rng) {
    let n = data.len();
    match rng.next_u64() % 11 {
        0 if n > 0 => {
            let i = below(rng, n);
            data[i] ^= 1 << (rng.next_u64() % 8);
        }
        1 if n > 0 => {
            let i = below(rng, n);
            data[i] = (rng.next_u64() & 0xff) as u8;
        }
        2 => {
            let i = below(rng, n + 1);
            let t = random_token(rng).as_bytes().to_vec();
            data.splice(i..i, t);
        }
        3 if n > 0 => {
            let a = below(rng, n);
            let b = (a + 1 + below(rng, 64)).min(n);
            data.drain(a..b);
        }
        4 if n > 0 => {
            let a = below(rng, n);
            let b = (a + 1 + below(rng, 256)).min(n);
            let chunk = data[a..b].to_vec();
            let at = below(rng, n + 1);
            data.splice(at..at, chunk);
        }
        5 => {
            // Swap or drop a line.
            let mut lines: Vec<Vec<u8>> = data.split(|b| *b == b'\n').map(<[u8]>::to_vec).collect();
            if lines.len() > 1 {
                let (i, j) = (below(rng, lines.len()), below(rng, lines.len()));
                if rng.next_u64().is_multiple_of(2) {
                    lines.swap(i, j);
                } else {
                    lines.remove(i);
                }
                *data = lines.join(&b'\n');
            }
        }
        6 => {
            // Replace a number with a token.
            let starts: Vec<usize> =
                (0..n).filter(|&i| data[i].is_ascii_digit() && (i == 0 || !data[i - 1].is_ascii_digit())).collect();
            if !starts.is_empty() {
                let a = starts[below(rng, starts.len())];
                let mut b = a;
                while b < n && (data[b].is_ascii_digit() || data[b] == b'.' || data[b] == b'e') {
                    b += 1;
                }
                let t = random_token(rng).as_bytes().to_vec();
                data.splice(a..b, t);
            }
        }
        7 if n > 0 => data.truncate(below(rng, n)),
        8 if !other.is_empty() => {
            let cut = below(rng, n + 1);
            let from = below(rng, other.len());
            data.truncate(cut);
            data.extend_from_slice(&other[from..]);
        }
        9 if n > 0 => {
            // Scale a number by 1e300 (or shrink it) by appending an exponent.
            let i = below(rng, n);
            if let Some(p) = (i..n).find(|&j| data[j].is_ascii_digit()) {
                let t: &[u8] = if rng.next_u64().is_multiple_of(2) { b"e300" } else { b"e-320" };
                data.splice(p + 1..p + 1, t.to_vec());
            }
        }
        _ => {
            let i = below(rng, n + 1);
            data.insert(i, b"\n,;\t\" 0-e."[below(rng, 10)]);
        }
    }
}

fn seeds_of(paths: &[PathBuf], max_bytes: usize) -> Vec<Vec<u8>> {
    let mut out = Vec::new();
    for p in paths {
        let files: Vec<PathBuf> = if p.is_dir() {
            let mut v: Vec<PathBuf> = std::fs::read_dir(p).into_iter().flatten().flatten().map(|e| e.path()).collect();
            v.sort();
            v
        } else {
            vec![p.clone()]
        };
        for f in files.into_iter().filter(|f| f.is_file()) {
            if let Ok(mut b) = std::fs::read(&f) {
                b.truncate(max_bytes);
                out.push(b);
            }
        }
    }
    out
}

fn save(corpus: &Path, target: Target, kind: &str, input: &[u8]) -> PathBuf {
    let dir = corpus.join(target.name());
    let _ = std::fs::create_dir_all(&dir);
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in input {
        h = (h ^ *b as u64).wrapping_mul(0x100_0000_01b3);
    }
    let path = dir.join(format!("{kind}-{h:016x}"));
    let _ = std::fs::write(&path, input);
    path
}

fn main() {
    let mut target = Target::Import;
    let (mut inputs, mut seed, mut hang_s, mut max_bytes) = (100_000u64, 1u64, 10.0f64, 16_384usize);
    let mut seed_paths = Vec::new();
    let mut corpus = PathBuf::from("tests/fuzz-corpus");
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        let mut val = || args.next().unwrap_or_default();
        match a.as_str() {
            "--target" => {
                let v = val();
                target = Target::parse(&v).unwrap_or_else(|| {
                    eprintln!("fuzz: unknown target `{v}` (import, project, rig, cli, fit)");
                    std::process::exit(2)
                })
            }
            "--inputs" => inputs = val().parse().unwrap_or(inputs),
            "--seed" => seed = val().parse().unwrap_or(seed),
            "--hang-s" => hang_s = val().parse().unwrap_or(hang_s),
            "--max-bytes" => max_bytes = val().parse().unwrap_or(max_bytes),
            "--corpus" => corpus = PathBuf::from(val()),
            "--seeds" => seed_paths.push(PathBuf::from(val())),
            other => {
                eprintln!("fuzz: unknown flag `{other}`");
                std::process::exit(2)
            }
        }
    }
    let seeds = seeds_of(&seed_paths, max_bytes);
    if seeds.is_empty() {
        eprintln!("fuzz: no seed inputs (--seeds FILE_OR_DIR)");
        std::process::exit(2);
    }
    if std::env::var_os("FUZZ_SHOW_PANICS").is_none() {
        std::panic::set_hook(Box::new(|_| {}));
    }
    // Watchdog: an input that runs past the limit is saved as a hang and the run stops.
    let current: Arc<Mutex<Vec<u8>>> = Arc::new(Mutex::new(Vec::new()));
    let started = Arc::new(AtomicU64::new(u64::MAX));
    let epoch = Instant::now();
    {
        let (current, started, corpus) = (current.clone(), started.clone(), corpus.clone());
        // The harness's watchdog, not the workbench's background work.
        #[allow(clippy::disallowed_methods)]
        std::thread::spawn(move || {
            loop {
                std::thread::sleep(Duration::from_millis(200));
                let s = started.load(Ordering::Relaxed);
                if s != u64::MAX && epoch.elapsed().as_secs_f64() - s as f64 / 1e3 > hang_s {
                    let input = current.lock().map(|c| c.clone()).unwrap_or_default();
                    let p = save(&corpus, target, "hang", &input);
                    eprintln!("fuzz: HANG over {hang_s} s, saved {}", p.display());
                    std::process::exit(1);
                }
            }
        });
    }
    let mut rng = Rng::new(seed);
    let (mut failures, mut slowest) = (0u64, 0.0f64);
    let t0 = Instant::now();
    for i in 0..inputs {
        let mut data = seeds[below(&mut rng, seeds.len())].clone();
        let other = &seeds[below(&mut rng, seeds.len())];
        for _ in 0..1 + below(&mut rng, 4) {
            mutate(&mut data, other, &mut rng);
        }
        data.truncate(max_bytes * 2);
        if let Ok(mut c) = current.lock() {
            c.clone_from(&data);
        }
        let t = Instant::now();
        started.store((epoch.elapsed().as_secs_f64() * 1e3) as u64, Ordering::Relaxed);
        let outcome = std::panic::catch_unwind(|| target.run(&data));
        started.store(u64::MAX, Ordering::Relaxed);
        slowest = slowest.max(t.elapsed().as_secs_f64());
        let kind = match outcome {
            Ok(Ok(())) => None,
            Ok(Err(why)) => Some(("oracle", why)),
            Err(p) => Some((
                "panic",
                p.downcast_ref::<&str>()
                    .map(|s| s.to_string())
                    .or_else(|| p.downcast_ref::<String>().cloned())
                    .unwrap_or_default(),
            )),
        };
        if let Some((kind, why)) = kind {
            failures += 1;
            let p = save(&corpus, target, kind, &data);
            eprintln!("fuzz: {kind} at input {i}: {why} (saved {})", p.display());
        }
        if (i + 1) % 100_000 == 0 {
            eprintln!("fuzz: {} inputs, {failures} failures, {:.0} s", i + 1, t0.elapsed().as_secs_f64());
        }
    }
    let secs = t0.elapsed().as_secs_f64();
    println!(
        "fuzz {}: {inputs} inputs from {} seeds (seed {seed}) in {secs:.1} s ({:.0} inputs/s), {failures} failures, slowest input {:.3} s",
        target.name(),
        seeds.len(),
        inputs as f64 / secs.max(1e-9),
        slowest
    );
    std::process::exit(if failures == 0 { 0 } else { 1 });
}
