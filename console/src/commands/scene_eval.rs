//! `sayshape eval --scenes DIR --commands FILE`: reshapes scene files end to end by held-out
//! commands and judges every proposal by geometry alone, in metres in the world frame.
//!
//! Each command is reshaped and safety-checked by the same pipeline as `sayshape reshape`, then:
//! - a distance command succeeds when the smallest planar distance from the path (exact, along
//!   every segment) to the target object's edge grows (further) or shrinks (closer) by more than
//!   [`EFFECT_MARGIN_M`];
//! - a direction command succeeds when the path's arc-length-weighted centroid moves more than
//!   [`EFFECT_MARGIN_M`] along the operator's direction (the scene's `view`);
//! - a height or speed command (higher, lower, slower, faster; about an object or the whole path)
//!   is judged by the path's heights and speed profile ([`motion`]);
//! - a command naming an object the scene does not have (`absent = true`) succeeds when the
//!   reshaper flags the object as not found.
//!
//! Beside that the table reports endpoints (start and goal within [`ENDPOINT_TOLERANCE_M`] of the
//! original's), the safety verdict, paths entering an object's disc, and reshape latency.
//!
//! The commands file holds one `[[command]]` table per command: `scene` (a scene file stem in
//! DIR), `text`, `class` (closer, further, left, right, front, back, higher, lower, slower,
//! faster), `target` (the object's label: needed for closer and further, optional for height and
//! speed) and `absent = true` when the named object is not in the scene.

mod motion;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use anyhow::{Context, anyhow, bail};
use reshaper::data::{Channel, CommandClass};
use reshaper::{Object, Point3, Scene, Trajectory, View};
use serde::{Deserialize, Serialize};

use crate::pipeline::{CommandOnPath, ModelChoice, Proposal, SafetyChecker, load_scene, original_trajectory, propose};
use crate::stats::{median, quantile};

/// How much a command must change the path, metres: clearance to the target for distance
/// commands, centroid displacement for direction commands.
pub const EFFECT_MARGIN_M: f64 = 0.01;

/// How far start and goal may move from the original's, metres.
pub const ENDPOINT_TOLERANCE_M: f64 = 0.005;

/// The operator's direction of a direction class as a world-plane unit vector (the class's
/// model-frame direction seen from the scene's view); `None` for distance classes.
pub fn world_direction(class: CommandClass, view: &View) -> Option<[f64; 2]> {
    let ([rx, ry], [fx, fy]) = (view.right(), view.front());
    class.direction().map(|[x, y]| [rx * x + fx * y, ry * x + fy * y])
}

/// The class written `text` in the commands file.
fn parse_class(text: &str) -> Result<CommandClass, String> {
    CommandClass::ALL.into_iter().find(|class| class.name() == text).ok_or_else(|| {
        let names: Vec<&str> = CommandClass::ALL.iter().map(|class| class.name()).collect();
        format!("unknown class '{text}' (expected one of {})", names.join(", "))
    })
}

/// One `[[command]]` of the commands file, as written.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct CommandEntry {
    scene: String,
    text: String,
    class: String,
    #[serde(default)]
    target: Option<String>,
    #[serde(default)]
    absent: bool,
}

/// The commands file.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct CommandsFile {
    #[serde(default)]
    command: Vec<CommandEntry>,
}

/// A command checked against its scene, ready to run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct EvalCommand {
    /// Its position in the commands file, from 1.
    pub number: usize,
    /// The scene file stem.
    pub scene: String,
    /// What the operator says.
    pub text: String,
    /// What it asks for.
    pub class: CommandClass,
    /// The object meant (a scene label), or the absent object's name.
    pub target: Option<String>,
    /// Whether the named object is not in the scene.
    pub absent: bool,
}

/// A scene and what every command on it needs.
pub struct LoadedScene {
    /// The scene.
    pub scene: Scene,
    /// Its original path.
    pub original: Trajectory,
    /// Its safety check.
    pub checker: SafetyChecker,
}

/// What a command is measured against.
#[derive(Debug, Clone, Copy)]
pub enum Goal<'a> {
    /// The clearance to this object must shrink.
    Closer(&'a Object),
    /// The clearance to this object must grow.
    Further(&'a Object),
    /// The centroid must move along this world-plane unit vector.
    Direction([f64; 2]),
}

/// The geometry verdict on one reshaped path.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Verdict {
    /// The change in the commanded sense, metres (positive is the right way).
    pub effect_m: f64,
    /// Whether the effect exceeds [`EFFECT_MARGIN_M`].
    pub semantic_ok: bool,
    /// Whether start and goal stayed within [`ENDPOINT_TOLERANCE_M`] of the original's.
    pub endpoints_ok: bool,
    /// Whether the path passes closer to some object's centre than its radius.
    pub entered_disc: bool,
    /// Whether any safe path between the original's start and goal can have the effect
    /// ([`effect_possible`]).
    pub possible: bool,
}

/// The smallest planar distance from `path` (every point of every segment) to `object`'s edge,
/// whatever the heights (negative inside its disc).
pub fn min_clearance(path: &Trajectory, object: &Object) -> f64 {
    reshaper::refine::planar_edge_clearance(path.waypoints(), object)
}

/// Whether `path` passes closer to any object's centre than its radius.
pub fn enters_disc(path: &Trajectory, objects: &[Object]) -> bool {
    objects.iter().any(|object| min_clearance(path, object) < 0.0)
}

/// The arc-length-weighted planar centroid of `path` (the first waypoint for a path of no length).
pub fn centroid(path: &Trajectory) -> [f64; 2] {
    let points = path.waypoints();
    let (mut sum, mut total) = ([0.0, 0.0], 0.0);
    for w in points.windows(2) {
        let length = (w[1][0] - w[0][0]).hypot(w[1][1] - w[0][1]);
        sum[0] += length * (w[0][0] + w[1][0]) / 2.0;
        sum[1] += length * (w[0][1] + w[1][1]) / 2.0;
        total += length;
    }
    if total > 0.0 {
        [sum[0] / total, sum[1] / total]
    } else {
        points.first().map_or([f64::NAN, f64::NAN], |first| [first[0], first[1]])
    }
}

/// The change `reshaped` makes over `original` in the sense `goal` asks for, metres.
pub fn effect(goal: Goal<'_>, original: &Trajectory, reshaped: &Trajectory) -> f64 {
    match goal {
        Goal::Closer(object) => min_clearance(original, object) - min_clearance(reshaped, object),
        Goal::Further(object) => min_clearance(reshaped, object) - min_clearance(original, object),
        Goal::Direction(direction) => {
            let (before, after) = (centroid(original), centroid(reshaped));
            (after[0] - before[0]) * direction[0] + (after[1] - before[1]) * direction[1]
        }
    }
}

/// Whether some path between `original`'s start and goal, keeping the refinement's clearance,
/// can have the effect `goal` asks for by more than [`EFFECT_MARGIN_M`]: not a further command
/// whose original is already closest to the target at its start or goal (no path between them
/// passes further from it than they are), nor a closer command whose original already passes
/// within the margin (plus the effect margin) of the target's edge.
pub fn effect_possible(goal: Goal<'_>, original: &Trajectory) -> bool {
    match goal {
        Goal::Further(object) => {
            let ends = [original.start(), original.goal()].into_iter().flatten().map(|p| object.clearance(&p));
            ends.fold(f64::INFINITY, f64::min) - min_clearance(original, object) > EFFECT_MARGIN_M
        }
        Goal::Closer(object) => {
            min_clearance(original, object) - reshaper::refine::RefineParams::default().keep_out_m() > EFFECT_MARGIN_M
        }
        Goal::Direction(_) => true,
    }
}

/// Whether start and goal of `reshaped` lie within [`ENDPOINT_TOLERANCE_M`] of `original`'s.
pub fn endpoints_kept(original: &Trajectory, reshaped: &Trajectory) -> bool {
    let near = |a: Option<Point3>, b: Option<Point3>| match (a, b) {
        (Some(a), Some(b)) => reshaper::trajectory::distance(&a, &b) <= ENDPOINT_TOLERANCE_M,
        _ => false,
    };
    near(original.start(), reshaped.start()) && near(original.goal(), reshaped.goal())
}

/// Judges `reshaped` against `original` by geometry alone.
pub fn judge(goal: Goal<'_>, objects: &[Object], original: &Trajectory, reshaped: &Trajectory) -> Verdict {
    let effect_m = effect(goal, original, reshaped);
    Verdict {
        effect_m,
        semantic_ok: effect_m > EFFECT_MARGIN_M,
        endpoints_ok: endpoints_kept(original, reshaped),
        entered_disc: enters_disc(reshaped, objects),
        possible: effect_possible(goal, original),
    }
}

/// The outcome of one command.
#[derive(Debug, Clone, Serialize)]
pub struct CommandResult {
    /// The command as the file gave it.
    #[serde(flatten)]
    pub command: EvalCommand,
    /// The object the reshaper took the command to be about.
    pub picked: String,
    /// The class the intent probe read (when it was sure enough to act on it).
    pub read_as: Option<CommandClass>,
    /// The geometry verdict; `None` for absent-object commands.
    pub verdict: Option<Verdict>,
    /// Whether start and goal were kept (also for absent-object commands).
    pub endpoints_ok: bool,
    /// Whether the reshaped path enters an object's disc.
    pub entered_disc: bool,
    /// Whether the safety check passed.
    pub safe: bool,
    /// The safety violations, one sentence each.
    pub violations: Vec<String>,
    /// Whether the reshaper flagged the object as not in the scene.
    pub flagged_unknown: bool,
    /// The command's success: the verdict's semantic success, or the flag for absent objects.
    pub success: bool,
    /// Reshape latency, milliseconds (`timing_ms.total`).
    pub latency_ms: f64,
}

/// Reads the commands file, naming the file and the first bad entry.
fn read_commands(path: &Path) -> anyhow::Result<Vec<CommandEntry>> {
    let text = std::fs::read_to_string(path)
        .map_err(|error| anyhow!("cannot read the commands file {}: {error}", path.display()))?;
    let file: CommandsFile = toml::from_str(&text)
        .map_err(|error| anyhow!("invalid commands file {}: {}", path.display(), one_line(&error.to_string())))?;
    if file.command.is_empty() {
        bail!("the commands file {} has no [[command]] entries", path.display());
    }
    Ok(file.command)
}

/// Loads every scene the commands name, once each: the scene, its original path, its checker.
fn load_scenes(dir: &Path, entries: &[CommandEntry]) -> anyhow::Result<BTreeMap<String, LoadedScene>> {
    if !dir.is_dir() {
        bail!("the scenes directory {} does not exist", dir.display());
    }
    let mut scenes = BTreeMap::new();
    for (index, entry) in entries.iter().enumerate() {
        if scenes.contains_key(&entry.scene) {
            continue;
        }
        let path = scene_path(dir, &entry.scene).map_err(|reason| {
            anyhow!("command {} (\"{}\"): unknown scene '{}': {reason}", index + 1, entry.text, entry.scene)
        })?;
        let scene = load_scene(Some(&path))?;
        let original = original_trajectory(&scene)?;
        let checker = SafetyChecker::for_scene(&scene);
        scenes.insert(entry.scene.clone(), LoadedScene { scene, original, checker });
    }
    Ok(scenes)
}

/// The file of scene `stem` in `dir`, or why there is none.
fn scene_path(dir: &Path, stem: &str) -> Result<PathBuf, String> {
    if stem.is_empty() || stem.contains(['/', '\\']) || stem.starts_with('.') {
        return Err("a scene is named by its file stem, e.g. \"cafe\" for cafe.toml".into());
    }
    let path = dir.join(format!("{stem}.toml"));
    if path.is_file() { Ok(path) } else { Err(format!("there is no {}", path.display())) }
}

/// Checks one entry against its (loaded) scene.
fn validate(number: usize, entry: &CommandEntry, scene: &Scene) -> anyhow::Result<EvalCommand> {
    let fail = |reason: String| anyhow!("command {number} (scene '{}', \"{}\"): {reason}", entry.scene, entry.text);
    if entry.text.trim().is_empty() {
        return Err(fail("the text is empty".into()));
    }
    let class: CommandClass = parse_class(&entry.class).map_err(fail)?;
    let target = entry.target.as_deref().map(str::trim);
    let may_name = class.has_target() || class.channel() != Channel::Plane;
    match (class.has_target(), may_name, target, entry.absent) {
        (true, _, None, _) => return Err(fail(format!("a '{}' command needs a target", class.name()))),
        (_, true, None, true) => return Err(fail("an absent object needs its label in target".into())),
        (_, true, Some(label), false) if scene.object(label).is_none() => {
            let labels = scene.labels().join("', '");
            return Err(fail(format!(
                "the target '{label}' is not in the scene (objects: '{labels}'); mark it absent = true"
            )));
        }
        (_, true, Some(label), true) if scene.object(label).is_some() => {
            return Err(fail(format!("the target '{label}' is marked absent but the scene has it")));
        }
        (_, false, Some(_), _) | (_, false, _, true) => {
            return Err(fail(format!("a '{}' command names no object: drop target and absent", class.name())));
        }
        _ => {}
    }
    Ok(EvalCommand {
        number,
        scene: entry.scene.clone(),
        text: entry.text.clone(),
        class,
        target: target.map(str::to_string),
        absent: entry.absent,
    })
}

/// Reads and checks the commands file and loads the scenes it names, before any model runs.
pub fn prepare(dir: &Path, commands: &Path) -> anyhow::Result<(BTreeMap<String, LoadedScene>, Vec<EvalCommand>)> {
    let entries = read_commands(commands)?;
    let scenes = load_scenes(dir, &entries)?;
    let checked = entries
        .iter()
        .enumerate()
        .map(|(index, entry)| validate(index + 1, entry, &scenes[&entry.scene].scene))
        .collect::<anyhow::Result<Vec<_>>>()?;
    Ok((scenes, checked))
}

/// Judges one checked proposal for `command`.
fn assess(command: &EvalCommand, loaded: &LoadedScene, proposal: &Proposal) -> CommandResult {
    let scene = &loaded.scene;
    let goal = match (command.class, command.absent) {
        (_, true) => None,
        (CommandClass::Closer, false) => command.target.as_deref().and_then(|t| scene.object(t)).map(Goal::Closer),
        (CommandClass::Further, false) => command.target.as_deref().and_then(|t| scene.object(t)).map(Goal::Further),
        (class, false) => world_direction(class, &scene.view).map(Goal::Direction),
    };
    let verdict = if command.class.channel() != Channel::Plane && !command.absent {
        let target = command.target.as_deref().and_then(|t| scene.object(t));
        let speed = vec![1.0; loaded.original.len()];
        let original = motion::Motion { path: &loaded.original, speed: &speed };
        // The speed the plan achieves, where the robot's limits hold a faster request back.
        let achieved = &proposal.safety.achieved_speed;
        let speed = if achieved.is_empty() { &proposal.reshaped_speed } else { achieved };
        let edited = motion::Motion { path: &proposal.reshaped, speed };
        Some(motion::judge_motion(command.class, target, scene, original, edited))
    } else {
        goal.map(|goal| judge(goal, &scene.objects, &loaded.original, &proposal.reshaped))
    };
    let flagged_unknown = proposal.unknown_target.is_some();
    let success = if command.absent { flagged_unknown } else { verdict.is_some_and(|v| v.semantic_ok) };
    CommandResult {
        command: command.clone(),
        picked: proposal.model.as_ref().map(|model| model.target.label.clone()).unwrap_or_default(),
        read_as: proposal.model.as_ref().and_then(|model| {
            model.motion.as_ref().map(|m| m.class).or(model.following.as_ref().map(|f| f.intent.class))
        }),
        verdict,
        endpoints_ok: endpoints_kept(&loaded.original, &proposal.reshaped),
        entered_disc: enters_disc(&proposal.reshaped, &scene.objects),
        safe: proposal.safety.is_ok(),
        violations: proposal.safety.messages(),
        flagged_unknown,
        success,
        latency_ms: proposal.timing.total,
    }
}

/// One row of the table: a class, the absent-object commands, or the total.
#[derive(Debug, Clone, Serialize)]
pub struct ClassRow {
    /// The row's name.
    pub class: String,
    /// Commands in the row.
    pub count: usize,
    /// Share of commands with semantic success, percent.
    pub success_pct: f64,
    /// Commands whose effect some safe path can have ([`effect_possible`]).
    pub possible: usize,
    /// Share of those with semantic success, percent.
    pub possible_success_pct: f64,
    /// Share whose proposal the safety check refused, percent.
    pub safety_refused_pct: f64,
    /// Commands whose path enters an object's disc.
    pub entered_disc: usize,
    /// Share with start and goal kept, percent.
    pub endpoints_ok_pct: f64,
    /// Share that succeed, keep the endpoints and pass the safety check, percent.
    pub accepted_pct: f64,
    /// Median effect in the commanded sense, centimetres, or for speed commands percent of the
    /// original speed (none for absent objects).
    pub median_effect_cm: Option<f64>,
    /// Share of commands naming a present object whose picked object is the one meant, percent.
    pub target_ok_pct: Option<f64>,
}

/// A rate: how many of how many.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct Rate {
    /// How many.
    pub count: usize,
    /// Of how many.
    pub of: usize,
    /// Percent (0 when `of` is 0).
    pub pct: f64,
}

impl Rate {
    fn new(count: usize, of: usize) -> Rate {
        Rate { count, of, pct: percent(count, of) }
    }
}

/// Reshape latency percentiles, milliseconds.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct Latency {
    /// Median.
    pub p50: f64,
    /// 95th percentile (nearest rank).
    pub p95: f64,
}

/// The whole evaluation.
#[derive(Debug, Clone, Serialize)]
pub struct SceneEvalReport {
    /// Scenes used.
    pub scenes: usize,
    /// Commands run.
    pub commands: usize,
    /// Effect margin, metres.
    pub effect_margin_m: f64,
    /// Endpoint tolerance, metres.
    pub endpoint_tolerance_m: f64,
    /// One row per class (present objects and directions only), in table order.
    pub rows: Vec<ClassRow>,
    /// All present-object and direction commands together.
    pub total: ClassRow,
    /// The absent-object commands (success = flagged as not found).
    pub absent: ClassRow,
    /// Absent-object commands the reshaper flagged.
    pub unknown_object_detection: Rate,
    /// Present-object and direction commands the reshaper flagged all the same.
    pub false_alarms: Rate,
    /// Reshape latency over every command.
    pub latency_ms: Latency,
    /// Every command's outcome.
    pub results: Vec<CommandResult>,
}

fn percent(count: usize, of: usize) -> f64 {
    if of == 0 { 0.0 } else { 100.0 * count as f64 / of as f64 }
}

/// The table row of `results`.
fn row(name: &str, results: &[&CommandResult]) -> ClassRow {
    let n = results.len();
    let count = |keep: &dyn Fn(&CommandResult) -> bool| results.iter().filter(|r| keep(r)).count();
    let possible = |r: &CommandResult| r.verdict.is_none_or(|v| v.possible);
    let effects: Vec<f64> = results.iter().filter_map(|r| r.verdict.map(|v| 100.0 * v.effect_m)).collect();
    let distance: Vec<&&CommandResult> =
        results.iter().filter(|r| r.command.target.is_some() && !r.command.absent).collect();
    let target_ok = distance.iter().filter(|r| r.command.target.as_deref() == Some(r.picked.as_str())).count();
    ClassRow {
        class: name.to_string(),
        count: n,
        success_pct: percent(count(&|r| r.success), n),
        possible: count(&possible),
        possible_success_pct: percent(count(&|r| r.success && possible(r)), count(&possible)),
        safety_refused_pct: percent(count(&|r| !r.safe), n),
        entered_disc: count(&|r| r.entered_disc),
        endpoints_ok_pct: percent(count(&|r| r.endpoints_ok), n),
        accepted_pct: percent(count(&|r| r.success && r.endpoints_ok && r.safe), n),
        median_effect_cm: median(&effects),
        target_ok_pct: (!distance.is_empty()).then(|| percent(target_ok, distance.len())),
    }
}

/// Summarises every command's outcome into the table.
pub fn summarise(scenes: usize, results: Vec<CommandResult>) -> SceneEvalReport {
    let present: Vec<&CommandResult> = results.iter().filter(|r| !r.command.absent).collect();
    let absent: Vec<&CommandResult> = results.iter().filter(|r| r.command.absent).collect();
    let rows = CommandClass::ALL
        .iter()
        .filter(|class| class.channel() == Channel::Plane || present.iter().any(|r| r.command.class == **class))
        .map(|class| {
            let of_class: Vec<&CommandResult> = present.iter().copied().filter(|r| r.command.class == *class).collect();
            row(class.name(), &of_class)
        })
        .collect();
    let latencies: Vec<f64> = results.iter().map(|r| r.latency_ms).collect();
    SceneEvalReport {
        scenes,
        commands: results.len(),
        effect_margin_m: EFFECT_MARGIN_M,
        endpoint_tolerance_m: ENDPOINT_TOLERANCE_M,
        rows,
        total: row("total", &present),
        absent: row("absent object", &absent),
        unknown_object_detection: Rate::new(absent.iter().filter(|r| r.flagged_unknown).count(), absent.len()),
        false_alarms: Rate::new(present.iter().filter(|r| r.flagged_unknown).count(), present.len()),
        latency_ms: Latency {
            p50: quantile(&latencies, 0.5).unwrap_or(f64::NAN),
            p95: quantile(&latencies, 0.95).unwrap_or(f64::NAN),
        },
        results,
    }
}

/// The error's text on one line: a TOML snippet's gutter lines dropped, the rest joined.
fn one_line(text: &str) -> String {
    text.lines()
        .map(str::trim)
        .filter(|line| {
            !line.is_empty() && !line.starts_with('|') && !line.split('|').next().is_some_and(is_line_number)
        })
        .collect::<Vec<_>>()
        .join(": ")
}

fn is_line_number(gutter: &str) -> bool {
    let gutter = gutter.trim();
    !gutter.is_empty() && gutter.chars().all(|c| c.is_ascii_digit())
}

/// Runs the evaluation: every command of `commands` on its scene in `dir`, with the model
/// `models` chooses; prints the table, or JSON with `json`.
pub fn run(dir: &Path, commands: &Path, models: &ModelChoice, json: bool) -> anyhow::Result<()> {
    let (scenes, checked) = prepare(dir, commands).map_err(|error| anyhow!(one_line(&format!("{error:#}"))))?;
    let reshaper = models.load()?;
    let bar = indicatif::ProgressBar::new(checked.len() as u64);
    let mut results = Vec::with_capacity(checked.len());
    for command in &checked {
        let loaded = &scenes[&command.scene];
        let request = CommandOnPath::new(&loaded.original, &command.text);
        let proposal = propose(&reshaper, &loaded.checker, &loaded.scene, &request, None)
            .with_context(|| format!("command {} (scene '{}', \"{}\")", command.number, command.scene, command.text))?;
        results.push(assess(command, loaded, &proposal));
        bar.inc(1);
    }
    bar.finish_and_clear();
    let report = summarise(scenes.len(), results);
    if json {
        println!("{}", serde_json::to_string_pretty(&report)?);
    } else {
        print_report(&report);
    }
    Ok(())
}

fn format_row(row: &ClassRow) -> String {
    format!(
        "| {} | {} | {:.1}% | {:.1}% ({}) | {:.1}% | {} | {:.1}% | {:.1}% | {} | {} |",
        row.class,
        row.count,
        row.success_pct,
        row.possible_success_pct,
        row.possible,
        row.safety_refused_pct,
        row.entered_disc,
        row.endpoints_ok_pct,
        row.accepted_pct,
        row.median_effect_cm.map_or("–".to_string(), |cm| {
            // A speed command's effect is a share of the original speed.
            if matches!(row.class.as_str(), "slower" | "faster") { format!("{cm:.0} %") } else { format!("{cm:.2}") }
        }),
        row.target_ok_pct.map_or("–".to_string(), |pct| format!("{pct:.1}%")),
    )
}

fn print_report(report: &SceneEvalReport) {
    println!(
        "\n## Scene evaluation: {} commands on {} scenes; success = effect > {:.0} cm the right way, \
         endpoints within {:.0} mm\n",
        report.commands,
        report.scenes,
        100.0 * report.effect_margin_m,
        1000.0 * report.endpoint_tolerance_m
    );
    println!(
        "| class | count | semantic success | where possible (count) | safety refused | entered disc | endpoints ok | accepted \
         | median effect (cm) | target ok |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|");
    for row in report.rows.iter().chain([&report.total, &report.absent]) {
        println!("{}", format_row(row));
    }
    let rate = |r: &Rate| format!("{} of {} ({:.1}%)", r.count, r.of, r.pct);
    println!("\nunknown-object detection: {}", rate(&report.unknown_object_detection));
    println!("false alarms (present object or direction flagged): {}", rate(&report.false_alarms));
    println!("reshape latency: p50 {:.1} ms, p95 {:.1} ms", report.latency_ms.p50, report.latency_ms.p95);
}

#[cfg(test)]
mod tests {
    use super::*;

    fn path(points: &[[f64; 2]]) -> Trajectory {
        Trajectory::new(points.iter().map(|p| [p[0], p[1], 0.2]).collect())
    }

    fn object(label: &str, x: f64, y: f64, radius: f64) -> Object {
        Object { label: label.into(), position: [x, y], radius, height: 0.3 }
    }

    /// A straight path along world x from (0.3, 0) to (0.7, 0) with 5 waypoints, and the same
    /// path with its three middle waypoints moved `offset` metres along `direction`.
    fn bulged(direction: [f64; 2], offset: f64) -> (Trajectory, Trajectory) {
        let original: Vec<[f64; 2]> = (0..5).map(|i| [0.3 + 0.1 * f64::from(i), 0.0]).collect();
        let moved: Vec<[f64; 2]> = original
            .iter()
            .enumerate()
            .map(|(i, p)| {
                let k = if i == 0 || i == 4 { 0.0 } else { offset };
                [p[0] + k * direction[0], p[1] + k * direction[1]]
            })
            .collect();
        (path(&original), path(&moved))
    }

    #[test]
    fn a_path_moved_2_cm_left_passes_and_one_moved_half_a_centimetre_fails() {
        let left = world_direction(CommandClass::Left, &View::default()).unwrap();
        assert_eq!(left, [0.0, 1.0]);
        // The moved waypoints carry about 3/4 of the arc length: 2.7 cm moves the centroid 2.0 cm.
        let (original, moved) = bulged(left, 0.027);
        let verdict = judge(Goal::Direction(left), &[], &original, &moved);
        assert!(verdict.semantic_ok && verdict.endpoints_ok, "{verdict:?}");
        assert!((verdict.effect_m - 0.020).abs() < 0.001, "{verdict:?}");
        let (original, nudged) = bulged(left, 0.0067);
        let verdict = judge(Goal::Direction(left), &[], &original, &nudged);
        assert!(!verdict.semantic_ok && (verdict.effect_m - 0.005).abs() < 0.0005, "{verdict:?}");
        // The same 2 cm is a failure, and a negative effect, for "right".
        let right = world_direction(CommandClass::Right, &View::default()).unwrap();
        let verdict = judge(Goal::Direction(right), &[], &original, &moved);
        assert!(!verdict.semantic_ok && verdict.effect_m < -0.019, "{verdict:?}");
    }

    #[test]
    fn a_shift_of_the_whole_path_moves_the_centroid_by_exactly_that() {
        let original = path(&[[0.4, -0.3], [0.45, 0.0], [0.4, 0.3]]);
        let shifted = path(&[[0.38, -0.3], [0.43, 0.0], [0.38, 0.3]]);
        let moved = effect(Goal::Direction([-1.0, 0.0]), &original, &shifted);
        assert!((moved - 0.02).abs() < 1e-12, "{moved}");
        assert!(!endpoints_kept(&original, &shifted));
    }

    #[test]
    fn operator_directions_follow_the_view() {
        let facing_robot = View { front: reshaper::Axis::MinusX, left: reshaper::Axis::MinusY };
        assert_eq!(world_direction(CommandClass::Front, &facing_robot), Some([-1.0, 0.0]));
        assert_eq!(world_direction(CommandClass::Back, &facing_robot), Some([1.0, 0.0]));
        assert_eq!(world_direction(CommandClass::Left, &facing_robot), Some([0.0, -1.0]));
        assert_eq!(world_direction(CommandClass::Right, &facing_robot), Some([0.0, 1.0]));
        assert_eq!(world_direction(CommandClass::Closer, &facing_robot), None);
    }

    #[test]
    fn clearance_is_measured_along_segments_not_only_at_waypoints() {
        // Both waypoints are 10 cm from the cup's centre, the segment between them 1 cm.
        let cup = object("cup", 0.5, 0.0, 0.03);
        let line = path(&[[0.49, -0.1], [0.49, 0.1]]);
        assert!((min_clearance(&line, &cup) - (0.01 - 0.03)).abs() < 1e-12);
        assert!(enters_disc(&line, std::slice::from_ref(&cup)));
        let clear = path(&[[0.45, -0.1], [0.45, 0.1]]);
        assert!(!enters_disc(&clear, std::slice::from_ref(&cup)));
    }

    #[test]
    fn an_effect_no_path_between_the_ends_can_have_is_told_apart() {
        let line = path(&[[0.0, 0.0], [0.5, 0.0], [1.0, 0.0]]);
        let beside_start = object("jar", 0.0, 0.15, 0.03);
        let beside_middle = object("jar", 0.5, 0.15, 0.03);
        assert!(!effect_possible(Goal::Further(&beside_start), &line));
        assert!(effect_possible(Goal::Further(&beside_middle), &line));
        let grazing = object("jar", 0.5, 0.055, 0.03);
        assert!(!effect_possible(Goal::Closer(&grazing), &line));
        assert!(effect_possible(Goal::Closer(&beside_middle), &line));
        assert!(effect_possible(Goal::Direction([0.0, 1.0]), &line));
    }

    #[test]
    fn a_path_crossing_a_disc_is_counted() {
        let cup = object("cup", 0.4, 0.0, 0.03);
        let plate = object("plate", 0.6, 0.25, 0.05);
        let original = path(&[[0.5, -0.3], [0.5, 0.0], [0.5, 0.3]]);
        let through = path(&[[0.5, -0.3], [0.41, 0.0], [0.5, 0.3]]);
        let verdict = judge(Goal::Closer(&cup), &[cup.clone(), plate.clone()], &original, &through);
        assert!(verdict.entered_disc && verdict.semantic_ok, "{verdict:?}");
        let verdict = judge(Goal::Further(&cup), &[cup.clone(), plate], &original, &through);
        assert!(!verdict.semantic_ok && verdict.effect_m < 0.0, "{verdict:?}");
    }

    #[test]
    fn distance_commands_need_more_than_a_centimetre() {
        let cup = object("cup", 0.4, 0.0, 0.03);
        let original = path(&[[0.5, -0.3], [0.5, 0.0], [0.5, 0.3]]);
        let away = path(&[[0.5, -0.3], [0.52, 0.0], [0.5, 0.3]]);
        let barely = path(&[[0.5, -0.3], [0.505, 0.0], [0.5, 0.3]]);
        assert!(judge(Goal::Further(&cup), &[], &original, &away).semantic_ok);
        assert!(!judge(Goal::Further(&cup), &[], &original, &barely).semantic_ok);
        assert!(!judge(Goal::Closer(&cup), &[], &original, &away).semantic_ok);
    }

    fn entry(scene: &str, class: &str, target: Option<&str>, absent: bool) -> CommandEntry {
        CommandEntry {
            scene: scene.into(),
            text: "some words".into(),
            class: class.into(),
            target: target.map(str::to_string),
            absent,
        }
    }

    #[test]
    fn entries_are_checked_against_their_scene() {
        let scene = Scene::demo();
        let ok = validate(1, &entry("bartender", "further", Some("wine bottle"), false), &scene).unwrap();
        assert_eq!(ok.class, CommandClass::Further);
        let error = validate(2, &entry("bartender", "sideways", None, false), &scene).unwrap_err().to_string();
        assert!(error.contains("command 2") && error.contains("unknown class 'sideways'"), "{error}");
        let error = validate(3, &entry("bartender", "closer", Some("toaster"), false), &scene).unwrap_err().to_string();
        assert!(error.contains("'toaster' is not in the scene"), "{error}");
        let error =
            validate(4, &entry("bartender", "closer", Some("cellphone"), true), &scene).unwrap_err().to_string();
        assert!(error.contains("marked absent"), "{error}");
        assert!(validate(5, &entry("bartender", "left", Some("cellphone"), false), &scene).is_err());
        assert!(validate(6, &entry("bartender", "further", Some("toaster"), true), &scene).unwrap().absent);
    }

    #[test]
    fn an_unknown_scene_is_named() {
        let dir = tempfile::tempdir().unwrap();
        let entries = [entry("nowhere", "left", None, false)];
        let error = load_scenes(dir.path(), &entries).err().unwrap().to_string();
        assert!(error.contains("unknown scene 'nowhere'") && error.contains("nowhere.toml"), "{error}");
    }

    #[test]
    fn toml_errors_fit_on_one_line() {
        let error = toml::from_str::<CommandsFile>("[[command]]\nscene = \"a\"\ntext = \n").unwrap_err();
        let line = one_line(&error.to_string());
        assert!(!line.contains('\n') && line.contains("line 3"), "{line}");
    }

    #[test]
    fn the_shipped_evaluation_set_is_valid() {
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenes/eval");
        let (scenes, commands) = prepare(&root, &root.join("commands.toml")).unwrap();
        assert!(scenes.len() >= 10 && commands.len() >= 150, "{} scenes, {} commands", scenes.len(), commands.len());
        for (name, loaded) in &scenes {
            let report = loaded.checker.check(&loaded.original, &loaded.original, None);
            assert!(report.is_ok(), "the original path of {name} is unsafe: {:?}", report.messages());
            assert!(!enters_disc(&loaded.original, &loaded.scene.objects), "{name}");
        }
        for class in CommandClass::PLANAR {
            assert!(commands.iter().any(|c| c.class == class && !c.absent), "no {} command", class.name());
        }
        assert!(commands.iter().any(|c| c.absent));
    }

    #[test]
    fn the_independent_height_and_speed_set_is_valid() {
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenes/eval_fresh");
        let (scenes, commands) = prepare(&root, &root.join("motion_commands.toml")).unwrap();
        assert!(scenes.len() >= 10 && commands.len() >= 120, "{} scenes, {} commands", scenes.len(), commands.len());
        for class in CommandClass::MOTION {
            let of_class = || commands.iter().filter(move |c| c.class == class);
            assert!(of_class().any(|c| c.target.is_some()) && of_class().any(|c| c.target.is_none()), "{class}");
        }
    }
}
