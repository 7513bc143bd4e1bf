//! Fuzz harness of the scene parser (`Scene::from_toml`, `Scene::load`) and of the A* route
//! planned for what it accepts: mutations of every committed scene and generated scenes, some
//! sane and some with extreme numbers and counts. `cargo xtask fuzz` runs it longer.

use std::path::Path;
use std::time::Duration;

use fuzz_support::{Fuzz, INTERESTING_NUMBERS, Rng, files_in, read_corpus};
use reshaper::data::{DEFAULT_ROUTE_WAYPOINTS, GridPlanner, plan_route, planar_scene_scaled};
use reshaper::scene::{
    MAX_COORDINATE_M, MAX_OBJECTS, MAX_ROUTE_LENGTH_M, MAX_SCENE_BYTES, MAX_TABLE_SIDE_M, MAX_WAYPOINTS,
};
use reshaper::{FrameScale, Route, Scene};

fn corpus() -> Vec<Vec<u8>> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenes");
    let mut files = files_in(&root, ".toml");
    files.extend(files_in(&root.join("eval"), ".toml").into_iter().filter(|path| !path.ends_with("commands.toml")));
    read_corpus(files)
}

/// A number: mostly in `[low, high)`, sometimes one that breaks parsers.
fn number(rng: &mut Rng, low: f64, high: f64) -> String {
    if rng.one_in(12) { rng.pick(INTERESTING_NUMBERS).to_string() } else { format!("{:?}", rng.float(low, high)) }
}

fn point(rng: &mut Rng, min: [f64; 2], max: [f64; 2], dims: usize) -> String {
    let mut values = vec![number(rng, min[0], max[0]), number(rng, min[1], max[1])];
    if dims == 3 {
        values.push(number(rng, 0.05, 0.6));
    }
    format!("[{}]", values.join(", "))
}

/// A scene of random shape: a table of up to 4 m, a few (or, rarely, too many) objects and a
/// route of waypoints or start and goal.
fn generated_scene(rng: &mut Rng) -> Vec<u8> {
    let min = [rng.float(-1.0, 0.5), rng.float(-1.0, 0.5)];
    let max = [min[0] + rng.float(0.1, 4.0), min[1] + rng.float(0.1, 4.0)];
    let mut text =
        format!("name = \"fuzz\"\n[table]\nmin = {}\nmax = {}\n", point(rng, min, min, 2), point(rng, max, max, 2));
    let objects = if rng.one_in(30) { MAX_OBJECTS + 1 } else { rng.below(6) };
    for index in 0..objects {
        text += &format!(
            "[[objects]]\nlabel = \"object {index}\"\nposition = {}\nradius = {}\n",
            point(rng, min, max, 2),
            number(rng, 0.01, 0.12)
        );
    }
    text += "[trajectory]\n";
    if rng.one_in(2) {
        text += &format!("start = {}\ngoal = {}\n", point(rng, min, max, 3), point(rng, min, max, 3));
    } else {
        let count = if rng.one_in(30) { MAX_WAYPOINTS + 1 } else { 1 + rng.below(30) };
        let points: Vec<String> = (0..count).map(|_| point(rng, min, max, 3)).collect();
        text += &format!("waypoints = [{}]\n", points.join(", "));
    }
    text.into_bytes()
}

/// Parses `input` (through a file one time in 8, and always when it is not UTF-8), checks what
/// an accepted scene promises and plans its route.
fn check(input: &[u8], dir: &Path, case: &mut u64) -> bool {
    *case += 1;
    let parsed = match std::str::from_utf8(input) {
        Ok(text) if !case.is_multiple_of(8) => Scene::from_toml(text),
        _ => {
            let path = dir.join("scene.toml");
            std::fs::write(&path, input).unwrap();
            Scene::load(&path)
        }
    };
    let Ok(scene) = parsed else { return false };
    assert_invariants(&scene);
    assert_eq!(Scene::from_toml(&scene.to_toml()).as_ref(), Ok(&scene), "an accepted scene round-trips");
    if let Ok(route) = plan_route(&scene) {
        assert_eq!(route.len(), DEFAULT_ROUTE_WAYPOINTS);
        assert!(route.waypoints().iter().flatten().all(|value| value.is_finite()), "{route:?}");
    }
    let (planar, _) = planar_scene_scaled(&scene, FrameScale::Metric);
    let _ = GridPlanner::default().plan(&planar, DEFAULT_ROUTE_WAYPOINTS);
    true
}

fn assert_invariants(scene: &Scene) {
    let size = scene.table.size();
    assert!(size.iter().all(|side| *side > 0.0 && *side <= MAX_TABLE_SIDE_M), "table {size:?}");
    assert!(scene.objects.len() <= MAX_OBJECTS);
    let mut numbers: Vec<f64> = [scene.table.min, scene.table.max].concat();
    numbers.extend([scene.table.min_height, scene.table.max_height]);
    for object in &scene.objects {
        numbers.extend([object.position[0], object.position[1], object.radius, object.height]);
        assert!(object.radius > 0.0 && !object.label.trim().is_empty());
    }
    match &scene.route {
        Route::Waypoints(trajectory) => {
            assert!((2..=MAX_WAYPOINTS).contains(&trajectory.len()));
            assert!(trajectory.arc_length() <= MAX_ROUTE_LENGTH_M);
            numbers.extend(trajectory.waypoints().iter().flatten());
        }
        Route::StartGoal { start, goal } => numbers.extend(start.iter().chain(goal)),
    }
    assert!(numbers.iter().all(|value| value.is_finite() && value.abs() <= MAX_COORDINATE_M), "{numbers:?}");
}

#[test]
fn fuzz_scene_parser_never_panics_and_accepts_only_bounded_scenes() {
    let dir = tempfile::tempdir().unwrap();
    let mut case = 0;
    let report = Fuzz::new("scene", corpus())
        .generator(generated_scene)
        .max_len(MAX_SCENE_BYTES as usize + 4096)
        .case_limit(Duration::from_secs(1))
        .cases(6_000)
        .run(|input| check(input, dir.path(), &mut case));
    assert!(report.accepted > 0, "no case was accepted: {report}");
}
