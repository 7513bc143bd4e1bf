//! Mutation fuzzing on stable Rust for the workspace's parsers.
//!
//! Each harness lives in the tests of the crate that owns its parser. It gives [`Fuzz`] a seed
//! corpus (real committed files) and optionally generators of structured inputs; [`Fuzz::run`]
//! feeds the parser random bytes, generated inputs and stacked mutations of both
//! ([`Mutator`]), and fails — saving the input that did it — on a panic, on a case slower than
//! the case limit (1 s by default), on a hang (the process exits after ten times the limit), or
//! when the process's peak memory passes the memory limit (1 GiB by default).
//!
//! How long a harness runs comes from the environment, so plain `cargo test` runs a short
//! fixed-seed budget and `cargo xtask fuzz --minutes N` runs the same harnesses for longer:
//!
//! | variable | meaning |
//! |---|---|
//! | `SAYSHAPE_FUZZ_CASES` | cases per harness (default: the harness's own, a few seconds' worth) |
//! | `SAYSHAPE_FUZZ_SECONDS` | run each harness this long instead (a case count, if also set, caps it) |
//! | `SAYSHAPE_FUZZ_SEED` | the random seed (default fixed, so `cargo test` is reproducible) |
//! | `SAYSHAPE_FUZZ_REPORT` | a file each harness appends its one-line [`Report`] to |
//! | `SAYSHAPE_FUZZ_FAILURES` | the folder failing inputs are saved in (default: the temp folder) |

mod mutate;
mod rng;

use std::io::Write;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

pub use mutate::{INTERESTING_NUMBERS, Mutator};
pub use rng::Rng;

/// The seed `cargo test` uses when `SAYSHAPE_FUZZ_SEED` is not set.
pub const DEFAULT_SEED: u64 = 18;

/// How many cases to run, for how long, from which seed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Budget {
    /// Stop after this many cases.
    pub cases: Option<u64>,
    /// Stop after this long.
    pub duration: Option<Duration>,
    /// The random seed.
    pub seed: u64,
}

impl Budget {
    /// The budget the environment asks for, `default_cases` when it names neither a case count
    /// nor a duration. Panics on a variable that is not a number (a harness is a test).
    pub fn from_env(default_cases: u64) -> Budget {
        let cases = env_number("SAYSHAPE_FUZZ_CASES");
        let duration = env_number("SAYSHAPE_FUZZ_SECONDS").map(Duration::from_secs);
        let seed = env_number("SAYSHAPE_FUZZ_SEED").unwrap_or(DEFAULT_SEED);
        let cases = if cases.is_none() && duration.is_none() { Some(default_cases) } else { cases };
        Budget { cases, duration, seed }
    }

    fn exhausted(&self, cases: u64, elapsed: Duration) -> bool {
        self.cases.is_some_and(|max| cases >= max) || self.duration.is_some_and(|max| elapsed >= max)
    }
}

fn env_number(name: &str) -> Option<u64> {
    let value = std::env::var(name).ok()?;
    Some(value.trim().parse().unwrap_or_else(|_| panic!("{name}={value:?} is not a whole number")))
}

/// What one harness run did.
#[derive(Debug, Clone, PartialEq)]
pub struct Report {
    /// The parser's name.
    pub name: String,
    /// Cases run.
    pub cases: u64,
    /// Cases the parser accepted.
    pub accepted: u64,
    /// Wall time of the run.
    pub elapsed: Duration,
    /// The slowest case.
    pub slowest: Duration,
    /// The process's peak resident memory (MiB), where the system says.
    pub peak_memory_mib: Option<u64>,
    /// The seed.
    pub seed: u64,
}

impl std::fmt::Display for Report {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "fuzz {}: {} cases ({} accepted) in {:.1} s, slowest {:.1} ms, peak memory {}, seed {}",
            self.name,
            self.cases,
            self.accepted,
            self.elapsed.as_secs_f64(),
            self.slowest.as_secs_f64() * 1e3,
            self.peak_memory_mib.map_or_else(|| "unknown".to_string(), |mib| format!("{mib} MiB")),
            self.seed
        )
    }
}

/// A structured input generator.
type Generator<'g> = Box<dyn FnMut(&mut Rng) -> Vec<u8> + 'g>;

/// One parser's fuzz harness: its corpus, generators and limits.
pub struct Fuzz<'g> {
    name: String,
    corpus: Vec<Vec<u8>>,
    generators: Vec<Generator<'g>>,
    default_cases: u64,
    max_len: usize,
    case_limit: Duration,
    memory_limit_mib: u64,
}

impl<'g> Fuzz<'g> {
    /// A harness called `name` over `corpus` (at least one input): 1,000 cases by default, inputs
    /// of up to 64 KiB, 1 s a case, 1 GiB of memory.
    pub fn new(name: &str, corpus: Vec<Vec<u8>>) -> Fuzz<'g> {
        assert!(!corpus.is_empty(), "fuzz {name}: the corpus is empty");
        Fuzz {
            name: name.to_string(),
            corpus,
            generators: Vec::new(),
            default_cases: 1_000,
            max_len: 64 << 10,
            case_limit: Duration::from_secs(1),
            memory_limit_mib: 1024,
        }
    }

    /// Also feeds the parser inputs from `generate` (and mutations of them).
    pub fn generator(mut self, generate: impl FnMut(&mut Rng) -> Vec<u8> + 'g) -> Self {
        self.generators.push(Box::new(generate));
        self
    }

    /// The case count when the environment names no budget.
    pub fn cases(mut self, cases: u64) -> Self {
        self.default_cases = cases;
        self
    }

    /// The longest input made (mutations that grow an input stop here).
    pub fn max_len(mut self, bytes: usize) -> Self {
        self.max_len = bytes;
        self
    }

    /// The longest a case may take.
    pub fn case_limit(mut self, limit: Duration) -> Self {
        self.case_limit = limit;
        self
    }

    /// Runs the harness: `check` parses one input, panics where an invariant fails and returns
    /// whether the parser accepted it. Panics (saving the input) on the first failure; prints the
    /// report and appends it to `SAYSHAPE_FUZZ_REPORT`.
    pub fn run(mut self, mut check: impl FnMut(&[u8]) -> bool) -> Report {
        let budget = Budget::from_env(self.default_cases);
        let mut rng = Rng::new(budget.seed);
        let mutator = Mutator::new(self.corpus.clone(), self.max_len);
        let watchdog = Watchdog::start(&self.name, budget.seed, self.case_limit * 10);
        let started = Instant::now();
        let (mut cases, mut accepted, mut slowest) = (0, 0, Duration::ZERO);
        while !budget.exhausted(cases, started.elapsed()) {
            let input = self.next_input(&mut rng, &mutator);
            watchdog.begin(cases, &input);
            let case_started = Instant::now();
            let outcome = catch_unwind(AssertUnwindSafe(|| check(&input)));
            let took = case_started.elapsed();
            watchdog.end();
            let failure = match &outcome {
                Err(payload) => Some(format!("panicked: {}", panic_message(payload.as_ref()))),
                Ok(_) if took > self.case_limit => Some(format!(
                    "took {:.2} s, over the {:.2} s limit",
                    took.as_secs_f64(),
                    self.case_limit.as_secs_f64()
                )),
                Ok(_) => self.over_memory_limit(),
            };
            if let Some(failure) = failure {
                let saved = save_failure(&self.name, budget.seed, cases, &input);
                panic!(
                    "fuzz {}: case {cases} (seed {}) {failure}; the input is saved in {saved}",
                    self.name, budget.seed
                );
            }
            accepted += u64::from(outcome.unwrap_or(false));
            slowest = slowest.max(took);
            cases += 1;
        }
        let report = Report {
            name: self.name.clone(),
            cases,
            accepted,
            elapsed: started.elapsed(),
            slowest,
            peak_memory_mib: peak_memory_mib(),
            seed: budget.seed,
        };
        publish(&report);
        report
    }

    /// Random bytes one time in 10, a generated input (mutated half the time) three times in 10
    /// where there are generators, a mutated corpus input otherwise.
    fn next_input(&mut self, rng: &mut Rng, mutator: &Mutator) -> Vec<u8> {
        let roll = rng.below(10);
        if roll == 0 {
            let len = rng.below(512);
            return rng.bytes(len);
        }
        if roll <= 3 && !self.generators.is_empty() {
            let index = rng.below(self.generators.len());
            let generated = (self.generators[index])(rng);
            return if rng.one_in(2) { generated } else { mutator.mutate(rng, &generated) };
        }
        let base = rng.pick(&self.corpus).clone();
        mutator.mutate(rng, &base)
    }

    fn over_memory_limit(&self) -> Option<String> {
        let peak = peak_memory_mib()?;
        (peak > self.memory_limit_mib)
            .then(|| format!("brought the peak memory to {peak} MiB, over the {} MiB limit", self.memory_limit_mib))
    }
}

/// Ends the process when one case runs far past its limit (a hang cannot be caught otherwise),
/// saving the input first.
struct Watchdog {
    current: Arc<Mutex<Option<Running>>>,
    stop: Arc<AtomicBool>,
}

/// The case the watchdog watches.
struct Running {
    since: Instant,
    case: u64,
    input: Vec<u8>,
}

impl Watchdog {
    fn start(name: &str, seed: u64, hang_after: Duration) -> Watchdog {
        let current: Arc<Mutex<Option<Running>>> = Arc::default();
        let stop = Arc::new(AtomicBool::new(false));
        let (watched, stopped, name) = (current.clone(), stop.clone(), name.to_string());
        std::thread::spawn(move || {
            while !stopped.load(Ordering::Relaxed) {
                std::thread::sleep(Duration::from_millis(100));
                let guard = watched.lock().unwrap_or_else(|poisoned| poisoned.into_inner());
                if let Some(running) = guard.as_ref()
                    && running.since.elapsed() > hang_after
                {
                    let saved = save_failure(&name, seed, running.case, &running.input);
                    let seconds = running.since.elapsed().as_secs_f64();
                    eprintln!(
                        "fuzz {name}: case {} (seed {seed}) has run for {seconds:.0} s (a hang); the input is saved in {saved}",
                        running.case
                    );
                    std::process::exit(101);
                }
            }
        });
        Watchdog { current, stop }
    }

    fn begin(&self, case: u64, input: &[u8]) {
        let running = Running { since: Instant::now(), case, input: input.to_vec() };
        *self.current.lock().unwrap_or_else(|poisoned| poisoned.into_inner()) = Some(running);
    }

    fn end(&self) {
        *self.current.lock().unwrap_or_else(|poisoned| poisoned.into_inner()) = None;
    }
}

impl Drop for Watchdog {
    fn drop(&mut self) {
        self.stop.store(true, Ordering::Relaxed);
    }
}

fn panic_message(payload: &(dyn std::any::Any + Send)) -> String {
    payload
        .downcast_ref::<&str>()
        .map(|message| message.to_string())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "a panic without a message".to_string())
}

/// Writes a failing input to the failures folder; returns where (or why it could not).
fn save_failure(name: &str, seed: u64, case: u64, input: &[u8]) -> String {
    let dir = std::env::var_os("SAYSHAPE_FUZZ_FAILURES")
        .map(PathBuf::from)
        .unwrap_or_else(|| std::env::temp_dir().join("sayshape-fuzz-failures"));
    let path = dir.join(format!("{name}-seed{seed}-case{case}.bin"));
    match std::fs::create_dir_all(&dir).and_then(|()| std::fs::write(&path, input)) {
        Ok(()) => path.display().to_string(),
        Err(error) => format!("(nowhere: {}: {error})", path.display()),
    }
}

/// The process's peak resident set (Linux: `VmHWM` of `/proc/self/status`), MiB.
fn peak_memory_mib() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|line| line.starts_with("VmHWM:"))?;
    let kib: u64 = line.trim_start_matches("VmHWM:").trim().trim_end_matches("kB").trim().parse().ok()?;
    Some(kib / 1024)
}

/// Prints the report and appends it to `SAYSHAPE_FUZZ_REPORT` when that names a file.
fn publish(report: &Report) {
    eprintln!("{report}");
    if let Some(path) = std::env::var_os("SAYSHAPE_FUZZ_REPORT") {
        let appended = std::fs::OpenOptions::new()
            .create(true)
            .append(true)
            .open(Path::new(&path))
            .and_then(|mut file| writeln!(file, "{report}"));
        if let Err(error) = appended {
            eprintln!("fuzz {}: cannot append the report to {}: {error}", report.name, Path::new(&path).display());
        }
    }
}

/// The contents of `paths`, for a corpus; panics naming a file that cannot be read.
pub fn read_corpus(paths: impl IntoIterator<Item = PathBuf>) -> Vec<Vec<u8>> {
    paths
        .into_iter()
        .map(|path| std::fs::read(&path).unwrap_or_else(|error| panic!("corpus file {}: {error}", path.display())))
        .collect()
}

/// The files in `dir` whose names end in `extension` (".toml"), sorted; panics when there are none.
pub fn files_in(dir: &Path, extension: &str) -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap_or_else(|error| panic!("corpus folder {}: {error}", dir.display()))
        .filter_map(|entry| entry.ok().map(|entry| entry.path()))
        .filter(|path| path.is_file() && path.to_string_lossy().ends_with(extension))
        .collect();
    files.sort();
    assert!(!files.is_empty(), "no {extension} files in {}", dir.display());
    files
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_run_counts_its_cases_and_the_accepted_ones() {
        let report = Fuzz::new("unit", vec![b"abc".to_vec()])
            .cases(200)
            .generator(|rng| rng.bytes(3))
            .run(|input| input.len() == 3);
        if std::env::var_os("SAYSHAPE_FUZZ_CASES").is_none() && std::env::var_os("SAYSHAPE_FUZZ_SECONDS").is_none() {
            assert_eq!(report.cases, 200);
        }
        assert!(report.accepted > 0 && report.accepted < report.cases, "{report}");
    }

    #[test]
    fn a_panicking_parser_fails_the_run_and_its_input_is_saved() {
        let failure = catch_unwind(|| {
            Fuzz::new("unit-panic", vec![b"x".to_vec()]).cases(50).run(|_| panic!("boom"));
        })
        .unwrap_err();
        let message = panic_message(failure.as_ref());
        assert!(message.contains("fuzz unit-panic: case 0") && message.contains("panicked: boom"), "{message}");
        let saved = message.rsplit("saved in ").next().unwrap();
        std::fs::remove_file(saved).expect("the failing input was saved");
    }

    #[test]
    fn a_budget_without_variables_is_the_default_case_count() {
        if std::env::var_os("SAYSHAPE_FUZZ_CASES").is_none() && std::env::var_os("SAYSHAPE_FUZZ_SECONDS").is_none() {
            let budget = Budget::from_env(7);
            assert_eq!((budget.cases, budget.duration), (Some(7), None));
        }
        let timed = Budget { cases: None, duration: Some(Duration::from_secs(1)), seed: 0 };
        assert!(!timed.exhausted(1_000_000, Duration::from_millis(10)));
        assert!(timed.exhausted(0, Duration::from_secs(2)));
    }
}
