//! Fuzzing on stable Rust (issue 18, item 5): a seeded mutation driver, no nightly, no
//! extra crate. Each target mutates seed inputs (bytes or text: flips, deletions, repeats,
//! tokens such as `nan`, `1e308`, `-1`, `18446744073709551615`) and feeds them to a decoder
//! and to what uses its result; a panic is a crash. Targets: the scene parser
//! (`Scene::from_toml`, public API), the dump reader, the agglomerate and checkpoint decoders
//! (payload mutated, then re-framed with a valid checksum so the decoder and the validation
//! are reached), the capillary table loader, and the CLI's numeric arguments.
//!
//! In `cargo test`: a short seeded run per target (CAPDEM_FUZZ_CASES, default below).
//! Outside CI, `scripts/fuzz.sh` runs each target for CAPDEM_FUZZ_SECONDS; every crash is
//! written under verification/fixtures/fuzz/TARGET/ (CAPDEM_FUZZ_SAVE=1), and every file there
//! is replayed by these tests. Allocation aborts cannot be caught: the input in flight is
//! kept in CAPDEM_FUZZ_DIR/TARGET.current, which the script saves when a run dies.

use capdem::agglomerate::formation::AgglomerateFile;
use capdem::capillary::table::CapillaryTable;
use capdem::engine::ContactId;
use capdem::impact::run::{Impact, decode_agglomerate, decode_checkpoint};
use capdem::io::checkpoint;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::{Path, PathBuf};
use std::sync::OnceLock;
use std::time::{Duration, Instant};

/// SplitMix64: the seeded source of every choice.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
}

/// Values that break careless numeric code.
const TOKENS: &[&str] = &[
    "nan",
    "NaN",
    "inf",
    "-inf",
    "1e308",
    "-1e308",
    "1e-308",
    "5e-324",
    "0",
    "-0",
    "-1",
    "1e300",
    "1e-300",
    "18446744073709551615",
    "4294967296",
    "65536",
    "1e12",
    "0.0",
    "99.9",
    "100",
    "3",
    "[",
    "]",
    "=",
    "\"",
    ",",
    "\n",
    "#",
    "[[particles]]",
    "ITEM:",
    "null",
    "{",
    "}",
];

/// One mutation of text: a token replacing or inserted at a random place, a cut, a
/// repeated or deleted range.
fn mutate_text(rng: &mut Rng, s: &str) -> String {
    let mut b = s.as_bytes().to_vec();
    for _ in 0..1 + rng.below(4) {
        let at = rng.below(b.len() + 1);
        let len = rng.below(16).min(b.len() - at);
        let token = TOKENS[rng.below(TOKENS.len())].as_bytes();
        match rng.below(6) {
            0 => {
                b.splice(at..at + len, token.iter().cloned());
            }
            1 => {
                b.splice(at..at, token.iter().cloned());
            }
            2 => b.truncate(at),
            3 => {
                let piece: Vec<u8> = b[at..at + len].to_vec();
                b.splice(at..at, piece);
            }
            4 => {
                b.drain(at..at + len);
            }
            _ => {
                // A number replaced: find the next digit run from `at`.
                if let Some(p) = b[at..].iter().position(|c| c.is_ascii_digit()) {
                    let start = at + p;
                    let end = start
                        + b[start..]
                            .iter()
                            .position(|c| !(c.is_ascii_digit() || b".eE-+".contains(c)))
                            .unwrap_or(b.len() - start);
                    b.splice(start..end, token.iter().cloned());
                }
            }
        }
    }
    String::from_utf8_lossy(&b).into_owned()
}

/// One mutation of bytes: flips, bytes set to 0 or 0xFF, a cut, an insertion.
fn mutate_bytes(rng: &mut Rng, s: &[u8]) -> Vec<u8> {
    let mut b = s.to_vec();
    for _ in 0..1 + rng.below(4) {
        if b.is_empty() {
            b.push(rng.next() as u8);
            continue;
        }
        let at = rng.below(b.len());
        match rng.below(6) {
            0 => b[at] ^= 1 << rng.below(8),
            1 => b[at] = 0xFF,
            2 => b[at] = 0,
            3 => b.truncate(at),
            4 => {
                let n = rng.below(9);
                b.splice(at..at, (0..n).map(|_| rng.next() as u8));
            }
            _ => {
                let n = rng.below(9).min(b.len() - at);
                b.drain(at..at + n);
            }
        }
    }
    b
}

fn fixtures_dir(target: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("verification/fixtures/fuzz")
        .join(target)
}

fn work_dir() -> PathBuf {
    let d = std::env::var_os("CAPDEM_FUZZ_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| {
            std::env::temp_dir().join(format!("capdem-fuzz-{}", std::process::id()))
        });
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Runs `target` on `make(rng)` inputs: the count (CAPDEM_FUZZ_CASES, default `cases`) or,
/// with CAPDEM_FUZZ_SECONDS, for that long; then replays the fixtures. Panics with the list of
/// crashes if any.
fn drive(target: &str, cases: u64, mut make: impl FnMut(&mut Rng) -> Vec<u8>, run: impl Fn(&[u8])) {
    static HOOK: OnceLock<()> = OnceLock::new();
    HOOK.get_or_init(|| std::panic::set_hook(Box::new(|_| {})));
    let seed: u64 = std::env::var("CAPDEM_FUZZ_SEED")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(18);
    let seconds: Option<f64> = std::env::var("CAPDEM_FUZZ_SECONDS")
        .ok()
        .and_then(|s| s.parse().ok());
    let cases: u64 = std::env::var("CAPDEM_FUZZ_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(cases);
    let save = std::env::var_os("CAPDEM_FUZZ_SAVE").is_some();
    let current = work_dir().join(format!("{target}.current"));
    let mut rng = Rng(seed ^ target.bytes().fold(0, |h, b| h * 31 + b as u64));
    let start = Instant::now();
    let mut crashes = Vec::new();
    let mut slowest = Duration::ZERO;
    let mut n = 0u64;
    let mut one = |input: &[u8], label: String, crashes: &mut Vec<String>| {
        if seconds.is_some() {
            std::fs::write(&current, input).unwrap();
        }
        let t = Instant::now();
        let result = catch_unwind(AssertUnwindSafe(|| run(input)));
        slowest = slowest.max(t.elapsed());
        if let Err(e) = result {
            let msg = e
                .downcast_ref::<String>()
                .cloned()
                .or_else(|| e.downcast_ref::<&str>().map(|s| s.to_string()))
                .unwrap_or_default();
            if save {
                let dir = fixtures_dir(target);
                std::fs::create_dir_all(&dir).unwrap();
                std::fs::write(dir.join(format!("crash-seed{seed}-{label}")), input).unwrap();
            }
            crashes.push(format!("{label}: {msg}"));
        }
    };
    loop {
        let done = match seconds {
            Some(s) => start.elapsed().as_secs_f64() >= s,
            None => n >= cases,
        };
        if done {
            break;
        }
        let input = make(&mut rng);
        one(&input, format!("case{n}"), &mut crashes);
        n += 1;
    }
    let mut replayed = 0;
    if let Ok(entries) = std::fs::read_dir(fixtures_dir(target)) {
        for e in entries {
            let p = e.unwrap().path();
            let input = std::fs::read(&p).unwrap();
            one(&input, format!("fixture {}", p.display()), &mut crashes);
            replayed += 1;
        }
    }
    let _ = std::fs::remove_file(&current);
    eprintln!(
        "fuzz {target}: seed {seed}, {n} cases in {:.1} s (slowest {:.3} s), {replayed} fixtures \
         replayed, {} crashes",
        start.elapsed().as_secs_f64(),
        slowest.as_secs_f64(),
        crashes.len()
    );
    assert!(crashes.is_empty(), "fuzz {target}: {}", crashes.join("\n"));
}

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// A 20-particle agglomerate cut from paper/timestep/agglomerates/dry300.ck (its contacts
/// among the first 20), so every decoded case sets up an impact in milliseconds.
fn tiny_agglomerate() -> &'static AgglomerateFile {
    static A: OnceLock<AgglomerateFile> = OnceLock::new();
    A.get_or_init(|| {
        let mut a =
            AgglomerateFile::load(&root().join("paper/timestep/agglomerates/dry300.ck")).unwrap();
        let k = 20;
        let p = &mut a.state.particles;
        p.position.truncate(k);
        p.velocity.truncate(k);
        p.angular_velocity.truncate(k);
        p.force.truncate(k);
        p.torque.truncate(k);
        p.radius.truncate(k);
        p.mass.truncate(k);
        p.material.truncate(k);
        p.liquid.truncate(k);
        a.state.bridge_share.truncate(k);
        a.state.contacts.retain(|(id, _)| match *id {
            ContactId::Pair(_, j) => (j as usize) < k,
            ContactId::Wall(i) => (i as usize) < k,
        });
        a
    })
}

fn payload(bytes: &[u8]) -> &[u8] {
    &bytes[28..]
}

const SCENE: &str = "time_step = 1e-10\nlaw = \"wet_hertz_bridge\"\nliquid_content = 0.001\n\
[wall]\npoint = [0.0, 0.0, 0.0]\nnormal = [0.0, 0.0, 1.0]\n[liquid]\nviscosity = 0.1\n\
[[particles]]\nposition = [0.0, 0.0, 20e-6]\nvelocity = [0.0, 0.0, -1.0]\nradius = 11e-6\n\
[[particles]]\nposition = [0.0, 0.0, 44e-6]\nradius = 11e-6\n";

#[test]
fn fuzz_scene() {
    capdem::scene::Scene::from_toml(SCENE).unwrap();
    let mut seeds = vec![SCENE.to_string()];
    for e in std::fs::read_dir(root().join("verification/fixtures/bad_input")).unwrap() {
        seeds.push(std::fs::read_to_string(e.unwrap().path()).unwrap());
    }
    drive(
        "scene",
        300,
        |rng| {
            let k = rng.below(seeds.len());
            mutate_text(rng, &seeds[k]).into_bytes()
        },
        |input| {
            let text = String::from_utf8_lossy(input);
            if let Ok(scene) = capdem::scene::Scene::from_toml(&text) {
                if let Ok(mut sim) = scene.into_simulation() {
                    let _ = sim.run(3);
                }
            }
        },
    );
}

#[test]
fn fuzz_dump() {
    let a = tiny_agglomerate();
    let impact = Impact::new(a, 1.0, None, None, 1e-6).unwrap();
    let (analysis, _, _) = impact.analyse_now();
    let dir = work_dir().join("dump_seed");
    impact.write_dumps(&dir, &analysis).unwrap();
    let seed = std::fs::read_to_string(dir.join("dump.0000000000.txt")).unwrap();
    assert_eq!(capdem::io::dump::parse_dump(&seed).unwrap().len(), 1);
    let mut seeds = vec![seed];
    for e in std::fs::read_dir(root().join("verification/fixtures/bad_dumps")).unwrap() {
        seeds.push(std::fs::read_to_string(e.unwrap().path()).unwrap());
    }
    drive(
        "dump",
        400,
        |rng| {
            let k = rng.below(seeds.len());
            mutate_text(rng, &seeds[k]).into_bytes()
        },
        |input| {
            let text = String::from_utf8_lossy(input);
            if let Ok(frames) = capdem::io::dump::parse_dump(&text) {
                for f in &frames {
                    let kind = f.meta.model.unwrap_or(capdem::analysis::BondKind::Dry);
                    let settings = capdem::analysis::AnalysisSettings::thesis(kind);
                    let _ = capdem::analysis::analyse(&f.as_input(), &settings);
                }
            }
        },
    );
}

#[test]
fn fuzz_agglomerate() {
    let a = tiny_agglomerate();
    let bytes = bincode::serde::encode_to_vec(a, bincode::config::standard()).unwrap();
    let path = Path::new("fuzzed.agg");
    // The seed itself decodes and validates: the mutations start from a valid file.
    decode_agglomerate(path, &checkpoint::frame(&bytes)).unwrap();
    // ... and is struck within the step budget below.
    let every = Impact::new(a, 1.0, None, None, 1e-6)
        .unwrap()
        .ck
        .settings
        .sample_every;
    assert!(every <= 5000, "the seed samples every {every} steps");
    eprintln!("fuzz agglomerate: the seed samples every {every} steps");
    drive(
        "agglomerate",
        300,
        |rng| checkpoint::frame(&mutate_bytes(rng, &bytes)),
        |input| {
            // Decoded, validated, then struck for two samples. The impact's setup reads no
            // porosity grid (its stopping radius is `characterise::equivalent_radius`) and
            // the grid itself is bounded (`characterise::MAX_POROSITY_POINTS`). As `capdem
            // impact` bounds the projected steps before a run, a case whose two samples
            // need more than 1e4 steps (a mutated radius or mass that shrinks the step; the
            // seed takes 2 × 46) is set up but not run.
            if let Ok(a) = decode_agglomerate(path, input) {
                if let Ok(mut imp) = Impact::new(&a, 1.0, None, None, 1e-6) {
                    if imp.ck.settings.sample_every <= 5000 {
                        let _ = imp.run(None, Some(2), |_| {});
                    }
                }
            }
        },
    );
}

#[test]
fn fuzz_checkpoint() {
    let a = tiny_agglomerate();
    let mut imp = Impact::new(a, 1.0, None, None, 1e-6).unwrap();
    imp.run(None, Some(2), |_| {}).unwrap();
    imp.ck.state = imp.sim.state();
    let bytes = bincode::serde::encode_to_vec(&imp.ck, bincode::config::standard()).unwrap();
    let path = Path::new("fuzzed.ck");
    decode_checkpoint(path, &checkpoint::frame(&bytes)).unwrap();
    drive(
        "checkpoint",
        300,
        |rng| checkpoint::frame(&mutate_bytes(rng, &bytes)),
        |input| {
            // Raw bytes too: a fixture may be a whole file.
            let _ = decode_checkpoint(path, payload_or_all(input));
            if let Ok(ck) = decode_checkpoint(path, input) {
                let n = ck.sample_count;
                if let Ok(mut imp) = Impact::resume(ck) {
                    let _ = imp.run(None, Some(n + 1), |_| {});
                }
            }
        },
    );
}

fn payload_or_all(input: &[u8]) -> &[u8] {
    if input.len() > 28 {
        payload(input)
    } else {
        input
    }
}

#[test]
fn fuzz_table() {
    let text =
        std::fs::read_to_string(root().join("paper/young_laplace/capillary_table.json")).unwrap();
    let file = work_dir().join("fuzzed_table.json");
    drive(
        "table",
        60,
        |rng| mutate_text(rng, &text).into_bytes(),
        |input| {
            // Through the file loader, as `bridge --model table` reads it.
            let file = file.with_extension(format!("{:?}.json", std::thread::current().id()));
            std::fs::write(&file, input).unwrap();
            if let Ok(t) = CapillaryTable::load(&file) {
                for (r2, v, s, th) in [
                    (Some(1e-5), 1e-18, 1e-7, 0.1),
                    (None, 1e-16, 0.0, 0.5),
                    (Some(4e-5), 1e-20, 1e-6, 0.0),
                ] {
                    if t.check_domain(1e-5, r2, v, th).is_ok() {
                        let f = t.force(1e-5, r2, v, s, th, 0.073);
                        let d = t.rupture_distance(1e-5, r2, v, th);
                        assert!(f.is_finite() && d.is_finite(), "force {f}, rupture {d}");
                    }
                }
            }
        },
    );
}

/// Argument lines of the quick commands, numbers drawn from the extremes and from random
/// magnitudes; each is parsed and run in process.
#[test]
fn fuzz_cli_numbers() {
    let dir = work_dir().join("cli");
    std::fs::create_dir_all(&dir).unwrap();
    let agg = dir.join("tiny.agg");
    checkpoint::save(&agg, tiny_agglomerate()).unwrap();
    let agg = agg.display().to_string();
    let out = dir.join("out").display().to_string();
    let number = |rng: &mut Rng| -> String {
        if rng.below(2) == 0 {
            TOKENS[rng.below(20)].to_string()
        } else {
            let m = (rng.next() % 1000) as f64 / 100.0;
            let e = rng.below(40) as i32 - 25;
            let sign = if rng.below(4) == 0 { "-" } else { "" };
            format!("{sign}{m}e{e}")
        }
    };
    drive(
        "cli",
        150,
        |rng| {
            let mut args: Vec<String> = match rng.below(4) {
                0 => {
                    let model = ["rabinovich", "table", "young-laplace"][rng.below(3)];
                    ["bridge", "force", "--model", model]
                        .map(String::from)
                        .to_vec()
                }
                1 => {
                    let model = ["willett", "lian", "table", "young-laplace"][rng.below(4)];
                    ["bridge", "rupture", "--model", model]
                        .map(String::from)
                        .to_vec()
                }
                2 => vec![
                    "impact".into(),
                    agg.clone(),
                    "--output".into(),
                    out.clone(),
                    "--stop-after-samples".into(),
                    "0".into(),
                ],
                _ => vec![
                    "wet".into(),
                    agg.clone(),
                    "--output".into(),
                    format!("{out}.agg"),
                    "--max-steps".into(),
                    "1".into(),
                ],
            };
            let flags: &[&str] = match args[0].as_str() {
                "bridge" if args[1] == "force" => &[
                    "--r1",
                    "--r2",
                    "--volume",
                    "--separation",
                    "--contact-angle",
                    "--surface-tension",
                    "--tolerance",
                ],
                "bridge" => &["--r1", "--r2", "--volume", "--contact-angle", "--tolerance"],
                "impact" => &[
                    "--velocity",
                    "--time-step",
                    "--gap",
                    "--max-time",
                    "--cg-tolerance",
                    "--max-steps",
                    "--max-output-gb",
                ],
                _ => &[
                    "--liquid-content",
                    "--time-step",
                    "--viscosity",
                    "--max-time",
                ],
            };
            for f in flags {
                // Mostly plausible values, one or two extreme ones.
                let v = if rng.below(3) == 0 {
                    number(rng)
                } else {
                    match *f {
                        "--r1" | "--r2" => "1e-5".into(),
                        "--volume" => "1e-18".into(),
                        "--separation" => "1e-7".into(),
                        "--contact-angle" => "5".into(),
                        "--surface-tension" => "0.073".into(),
                        "--tolerance" | "--cg-tolerance" => "1e-8".into(),
                        "--velocity" => "1".into(),
                        "--liquid-content" => "0.01".into(),
                        _ => continue,
                    }
                };
                args.push(format!("{f}={v}"));
            }
            args.join("\u{1}").into_bytes()
        },
        |input| {
            let text = String::from_utf8_lossy(input);
            let argv = std::iter::once("capdem").chain(text.split('\u{1}'));
            if let Ok(cli) = <capdem::cli::Cli as clap::Parser>::try_parse_from(argv) {
                let _ = capdem::cli::run(cli);
            }
        },
    );
}

// ---------------------------------------------------------------- regressions, by what broke
//
// Each saved crash is replayed above by its target's driver; here each is also a test named
// after what broke, checking that the input is now refused, and how.

fn fixture(target: &str, name: &str) -> Vec<u8> {
    std::fs::read(fixtures_dir(target).join(name)).unwrap()
}

/// A saved CLI crash, parsed and run in process as `fuzz_cli_numbers` runs it.
fn run_cli_fixture(name: &str) -> Result<(), String> {
    let text = String::from_utf8(fixture("cli", name)).unwrap();
    let argv = std::iter::once("capdem").chain(text.split('\u{1}'));
    let cli =
        <capdem::cli::Cli as clap::Parser>::try_parse_from(argv).map_err(|e| e.to_string())?;
    capdem::cli::run(cli).map_err(|e| e.to_string())
}

/// The agglomerate target's 10-minute run (seed 2026, paper/reliability.md) died on an
/// allocation abort: a 5 kB file whose bincode length prefix claimed 5.2e17 bytes. Payloads
/// now decode under `checkpoint::DECODE_LIMIT_BYTES`, and the file is refused by that limit.
#[test]
fn regression_agglomerate_huge_length_prefix_aborted_allocation() {
    let input = fixture("agglomerate", "huge_length_prefix");
    let e = decode_agglomerate(Path::new("huge_length_prefix"), &input)
        .unwrap_err()
        .to_string();
    let limit = format!(
        "a length in the file claims more than the decode limit of {} bytes",
        checkpoint::DECODE_LIMIT_BYTES
    );
    assert!(e.contains(&limit), "{e}");
}

/// The driver's first crash (seed 18): a mutated particle position far from the others made
/// the characterisation's grid ask for 1.09e14 bytes (abort). An agglomerate's particles must
/// now lie within twice its insertion radius of their centre of mass.
#[test]
fn regression_agglomerate_far_particle_aborted_on_a_1e14_byte_porosity_grid() {
    let input = fixture("agglomerate", "far_particle.agg");
    let e = decode_agglomerate(Path::new("far_particle.agg"), &input)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("distance to the centre of mass") && e.contains("(twice the insertion radius)"),
        "{e}"
    );
}

/// CLI target, seed 2026 case 5827: `bridge rupture --model young-laplace` with r1 = 35 pm
/// indexed the fold search's 2-point history at n − 3 and panicked. The command line now
/// refuses the volume by the pendular limit (the library's own fix is
/// `regression_young_laplace_fold_search_panicked_after_a_failed_first_thinning`, in
/// verification/reliability.rs).
#[test]
fn regression_cli_young_laplace_rupture_panicked_in_the_fold_search() {
    let e = run_cli_fixture("bridge_rupture_young_laplace_small_r1").unwrap_err();
    assert!(
        e.contains("invalid r1: 3.53e-11") && e.contains("volume/R^3 at most 9.563115149540044"),
        "{e}"
    );
}

/// CLI target: `wet --time-step=2.66e-4` blew the 300-particle state apart, and the
/// characterisation after the wetting asked `characterise::core_porosity` for 5.4e12 bytes
/// (abort). The scene check now refuses the step (and the grid is bounded:
/// `regression_core_porosity_grid_asked_5e12_bytes_and_looped_forever`, in
/// verification/reliability.rs).
#[test]
fn regression_cli_wet_huge_time_step_aborted_on_a_5e12_byte_porosity_grid() {
    let e = run_cli_fixture("wet_time_step_2.66e-4").unwrap_err();
    assert!(
        e.contains("invalid wetting.time_step: 2.66e-4 is outside the valid range (0, 1e-6] s"),
        "{e}"
    );
}
