//! Fuzz harness of the script reader (`Script::load`): mutations of the committed scripts and
//! generated scripts of random steps, some with extreme numbers and counts. `cargo xtask fuzz`
//! runs it longer.

use std::path::Path;
use std::time::Duration;

use fuzz_support::{Fuzz, INTERESTING_NUMBERS, Rng, files_in, read_corpus};
use reshaper::limits::MAX_COMMAND_CHARS;
use reshaper::scene::MAX_COORDINATE_M;

use super::{MAX_SCRIPT_BYTES, MAX_SCRIPT_STEPS, MAX_STEP_POINTS, Script, Step};
use crate::core::state::WEIGHT_LIMIT;

fn corpus() -> Vec<Vec<u8>> {
    read_corpus(files_in(&Path::new(env!("CARGO_MANIFEST_DIR")).join("../recordings/scripts"), ".toml"))
}

fn number(rng: &mut Rng) -> String {
    if rng.one_in(8) { rng.pick(INTERESTING_NUMBERS).to_string() } else { format!("{:?}", rng.float(-1.0, 1.0)) }
}

fn points(rng: &mut Rng, dims: usize) -> String {
    let count = if rng.one_in(20) { MAX_STEP_POINTS + 1 } else { rng.below(6) };
    let points: Vec<String> =
        (0..count).map(|_| format!("[{}]", (0..dims).map(|_| number(rng)).collect::<Vec<_>>().join(", "))).collect();
    format!("points = [{}]", points.join(", "))
}

/// One step of any kind, with random fields.
fn step(rng: &mut Rng) -> String {
    let body = match rng.below(8) {
        0 => {
            let length = if rng.one_in(10) { MAX_COMMAND_CHARS + 1 } else { rng.below(40) };
            format!("do = \"type\"\ntext = \"{}\"", "a".repeat(length))
        }
        1 => format!("do = \"set_weights\"\ndistance = {}\nleft = {}", number(rng), number(rng)),
        2 => format!("do = \"draw\"\n{}", points(rng, 2)),
        3 => format!("do = \"guide\"\n{}", points(rng, 3)),
        4 => "do = \"speak\"\nfile = \"../cmd01.wav\"".to_string(),
        5 => "do = \"expect_safety\"\nresult = \"ok\"".to_string(),
        6 => "do = \"mark\"\nresult = \"success\"".to_string(),
        _ => "do = \"confirm\"".to_string(),
    };
    format!("[[step]]\n{body}\n")
}

/// A script of a random interface, trial number and up to 10 (rarely too many) steps.
fn generated_script(rng: &mut Rng) -> Vec<u8> {
    let interface = rng.pick(&["nl", "prog", "draw", "kinesthetic"]);
    let trial = if rng.one_in(4) { rng.pick(INTERESTING_NUMBERS).to_string() } else { (1 + rng.below(9)).to_string() };
    let participant = rng.below(99);
    let mut text = format!("participant = \"P{participant}\"\ninterface = \"{interface}\"\nfirst_trial = {trial}\n");
    let steps = if rng.one_in(50) { MAX_SCRIPT_STEPS + 1 } else { rng.below(10) };
    for _ in 0..steps {
        text += &step(rng);
    }
    text.into_bytes()
}

/// Loads `input` from a file; an accepted script keeps every bound and its interface.
fn check(input: &[u8], path: &Path) -> bool {
    std::fs::write(path, input).unwrap();
    let Ok(script) = Script::load(path) else { return false };
    assert!(script.steps.len() <= MAX_SCRIPT_STEPS);
    for step in &script.steps {
        assert!(step.interface().is_none_or(|needs| needs == script.interface), "{step:?}");
        match step {
            Step::Type { text } => assert!(text.chars().count() <= MAX_COMMAND_CHARS),
            Step::SetWeights { distance, left, right, front, back, .. } => {
                assert!([distance, left, right, front, back].into_iter().all(|w| within(*w, WEIGHT_LIMIT)));
            }
            Step::Draw { points } => assert_points(points.len(), points.iter().flatten()),
            Step::Guide { points } => assert_points(points.len(), points.iter().flatten()),
            _ => {}
        }
    }
    true
}

fn within(value: f64, limit: f64) -> bool {
    value.is_finite() && value.abs() <= limit
}

fn assert_points<'a>(count: usize, mut values: impl Iterator<Item = &'a f64>) {
    assert!(count <= MAX_STEP_POINTS && values.all(|value| within(*value, MAX_COORDINATE_M)));
}

#[test]
fn fuzz_script_reader_never_panics_and_accepts_only_bounded_scripts() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("script.toml");
    let report = Fuzz::new("script", corpus())
        .generator(generated_script)
        .max_len(MAX_SCRIPT_BYTES as usize + 4096)
        .case_limit(Duration::from_secs(1))
        .cases(5_000)
        .run(|input| check(input, &path));
    assert!(report.accepted > 0, "no case was accepted: {report}");
}
