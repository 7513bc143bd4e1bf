//! The committed release checkpoint (`models/reshaper`) on the demo scene: distance commands
//! move the path the way they say, without touching the object.

use std::path::PathBuf;
use std::sync::OnceLock;

use reshaper::model::Reshaper;
use reshaper::{Scene, Trajectory};

fn release_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../models/reshaper")
}

fn reshaper() -> &'static Reshaper {
    static RESHAPER: OnceLock<Reshaper> = OnceLock::new();
    RESHAPER.get_or_init(|| Reshaper::with_default_encoder(&release_dir()).expect("the release checkpoint loads"))
}

/// The smallest planar clearance from the object labelled `label` along `trajectory`
/// (densely resampled, so that segments count, not only waypoints).
fn clearance(scene: &Scene, trajectory: &Trajectory, label: &str) -> f64 {
    let object = scene.object(label).expect("the demo scene has the object");
    trajectory.resample(400).waypoints().iter().map(|p| object.clearance(p)).fold(f64::INFINITY, f64::min)
}

/// The demo scene with the route the planner gives it between the scene's start and goal.
///
/// The scene file's hand-drawn path passes 8 mm from the glasses; the planner that made every
/// training original keeps 5 cm from objects (training originals pass their target at 5 to 8 cm),
/// so that path is far outside what the model was trained on (see models/README.md).
fn demo_with_planned_route() -> (Scene, Trajectory) {
    let scene = Scene::demo();
    let route = reshaper::data::plan_route(&scene).expect("the demo scene has a route");
    (scene, route)
}

#[test]
fn further_command_increases_clearance_to_the_glasses_on_the_demo_scene() {
    let (scene, original) = demo_with_planned_route();
    let output = reshaper().reshape(&scene, &original, "stay further away from the glasses").unwrap();
    assert_eq!(output.target.label, "crystal glasses");
    let (before, after) =
        (clearance(&scene, &original, "crystal glasses"), clearance(&scene, &output.reshaped, "crystal glasses"));
    assert!(after > before + 0.005, "clearance to the glasses went from {before:.3} m to {after:.3} m");
}

#[test]
fn closer_command_decreases_clearance_to_the_glasses_without_touching_them() {
    let (scene, original) = demo_with_planned_route();
    let output = reshaper().reshape(&scene, &original, "get closer to the glasses").unwrap();
    assert_eq!(output.target.label, "crystal glasses");
    let (before, after) =
        (clearance(&scene, &original, "crystal glasses"), clearance(&scene, &output.reshaped, "crystal glasses"));
    assert!(after < before - 0.005, "clearance to the glasses went from {before:.3} m to {after:.3} m");
    assert!(after > 0.0, "the path touches the glasses (clearance {after:.3} m)");
}

#[test]
fn reshaping_keeps_start_goal_and_heights_and_reports_every_object() {
    let scene = Scene::demo();
    let original = scene.trajectory().unwrap().clone();
    let output = reshaper().reshape(&scene, &original, "go a bit more to the left").unwrap();
    let (start, goal) = (output.reshaped.start().unwrap(), output.reshaped.goal().unwrap());
    let (original_start, original_goal) = (original.start().unwrap(), original.goal().unwrap());
    for (a, b) in start.iter().zip(&original_start).chain(goal.iter().zip(&original_goal)) {
        assert!((a - b).abs() < 1e-9, "an end point moved: {a} vs {b}");
    }
    let heights = |t: &Trajectory| {
        t.waypoints()
            .iter()
            .map(|p| p[2])
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), z| (lo.min(z), hi.max(z)))
    };
    let (low, high) = heights(&original);
    for z in output.reshaped.waypoints().iter().map(|p| p[2]) {
        assert!(z >= low - 1e-9 && z <= high + 1e-9, "height {z} is outside the original's [{low}, {high}]");
    }
    assert_eq!(output.similarities.len(), scene.objects.len());
    assert!(output.timing_ms.total >= output.timing_ms.decode);
}

#[test]
fn an_empty_command_is_an_error_not_a_panic() {
    let scene = Scene::demo();
    let error = reshaper().reshape(&scene, scene.trajectory().unwrap(), "   ").unwrap_err();
    assert!(error.to_string().to_lowercase().contains("empty"), "{error}");
}

#[test]
fn a_single_waypoint_trajectory_is_rejected() {
    let scene = Scene::demo();
    let single = Trajectory::new(vec![[0.4, 0.0, 0.2]]);
    let error = reshaper().reshape(&scene, &single, "stay further away from the glasses").unwrap_err();
    assert!(error.to_string().contains("1 waypoints"), "{error}");
}

#[test]
fn an_object_the_scene_does_not_have_is_named_and_not_taken_for_the_closest_one() {
    let (scene, original) = demo_with_planned_route();
    let output = reshaper().reshape(&scene, &original, "keep away from the kettle").unwrap();
    let unknown = output.unknown_target.expect("there is no kettle on the bartender table");
    assert_eq!(unknown.named.as_deref(), Some("kettle"));
    assert!(unknown.message().contains("no 'kettle' in this scene"), "{}", unknown.message());
    for command in ["keep away from the wine bottle", "get a bit closer to the glasses", "stay on the left"] {
        let output = reshaper().reshape(&scene, &original, command).unwrap();
        assert!(output.unknown_target.is_none(), "'{command}' was flagged: {:?}", output.unknown_target);
    }
}

#[test]
fn direction_commands_name_no_object_and_distance_commands_do() {
    let (scene, original) = demo_with_planned_route();
    for (command, names) in [("move to the left", false), ("go more to the back", false), ("avoid the cellphone", true)]
    {
        let output = reshaper().reshape(&scene, &original, command).unwrap();
        assert_eq!(output.names_object, names, "'{command}'");
    }
}

#[test]
fn the_operator_can_say_which_object_a_command_is_about() {
    let (scene, original) = demo_with_planned_route();
    // The glasses are the object the route passes closest to (the bottle is 17 cm away, where
    // "keep away" asks for nothing).
    let glasses = scene.objects.iter().position(|o| o.label == "crystal glasses").unwrap();
    let output = reshaper().reshape_about(&scene, &original, "keep away from the kettle", glasses).unwrap();
    assert_eq!(output.target.label, "crystal glasses");
    assert!(output.unknown_target.is_none());
    let before = clearance(&scene, &original, "crystal glasses");
    let after = clearance(&scene, &output.reshaped, "crystal glasses");
    assert!(after > before + 0.005, "clearance to the glasses went from {before:.3} m to {after:.3} m");
    assert!(reshaper().reshape_about(&scene, &original, "avoid it", 7).is_err());
}

#[test]
fn every_proposal_keeps_the_safety_margin_between_its_waypoints() {
    let (scene, original) = demo_with_planned_route();
    let margin = reshaper::scene::CLEARANCE_MARGIN_M;
    for command in ["get much closer to the glasses", "move much more to the front", "hug the cellphone", "go right"] {
        let output = reshaper().reshape(&scene, &original, command).unwrap();
        for object in &scene.objects {
            let kept = reshaper::refine::edge_clearance(output.reshaped.waypoints(), object, margin);
            assert!(kept >= margin - 1e-9, "'{command}' passes {kept:.4} m from the edge of '{}'", object.label);
        }
    }
}
