//! Scenes: the table, the objects on it, the original route and the operator's view.
//!
//! A scene is a TOML file (format in the README). Loading validates it and names the first
//! problem precisely; nothing invalid reaches the planner or the model. Every size a scene can
//! give is bounded (the `MAX_*` constants below, listed in the README's "Input limits"), so no
//! scene makes the planner, the model or the safety check work or allocate without bound.

use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::limits::{read_text, readable_number};
use crate::trajectory::{Point3, Trajectory, planar_distance};

/// The built-in demo: the paper's robot bartender.
pub const DEMO_SCENE_TOML: &str = include_str!("../../scenes/bartender.toml");

/// How far (metres) the tool must stay beyond every object's radius where it is not above the
/// object's top plus this margin. The one owner of the number: the safety envelope is built with
/// it, the reshaper's refinement keeps it and the data generator never teaches less.
pub const CLEARANCE_MARGIN_M: f64 = 0.02;

/// The largest scene file (bytes) read: 1 MiB, a thousand times the shipped scenes.
pub const MAX_SCENE_BYTES: u64 = 1 << 20;
/// The largest magnitude (m) of every number in a scene (corners, heights, positions, radii,
/// waypoints): 5 m from the robot base, where a Panda reaches about 0.85 m.
pub const MAX_COORDINATE_M: f64 = 5.0;
/// The longest table side (m): the planner's grid and the model frame scale with the table.
pub const MAX_TABLE_SIDE_M: f64 = 3.0;
/// The most objects a scene may hold.
pub const MAX_OBJECTS: usize = 64;
/// The most waypoints a scene's trajectory may give.
pub const MAX_WAYPOINTS: usize = 1_000;
/// The longest trajectory (m) a scene may give, followed along its waypoints: the safety check
/// follows it at 2 cm steps.
pub const MAX_ROUTE_LENGTH_M: f64 = 20.0;
/// The longest scene name and object label (characters).
pub const MAX_LABEL_CHARS: usize = 100;
/// The longest scene description (characters).
pub const MAX_DESCRIPTION_CHARS: usize = 1_000;

/// The table area in the world frame (`panda_link0`), metres.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Table {
    /// The corner with the smallest x and y.
    pub min: [f64; 2],
    /// The corner with the largest x and y.
    pub max: [f64; 2],
    /// Lowest allowed tool height above the base, metres.
    #[serde(default = "default_min_height")]
    pub min_height: f64,
    /// Highest allowed tool height above the base, metres.
    #[serde(default = "default_max_height")]
    pub max_height: f64,
}

fn default_min_height() -> f64 {
    0.05
}

fn default_max_height() -> f64 {
    0.6
}

impl Table {
    /// Whether the planar point lies on the table (edges included).
    pub fn contains(&self, x: f64, y: f64) -> bool {
        (self.min[0]..=self.max[0]).contains(&x) && (self.min[1]..=self.max[1]).contains(&y)
    }

    /// The table's centre.
    pub fn centre(&self) -> [f64; 2] {
        [(self.min[0] + self.max[0]) / 2.0, (self.min[1] + self.max[1]) / 2.0]
    }

    /// Width along x and depth along y, metres.
    pub fn size(&self) -> [f64; 2] {
        [self.max[0] - self.min[0], self.max[1] - self.min[1]]
    }
}

/// An object on the table, seen from above as a disc.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Object {
    /// What the operator calls it ("crystal glasses").
    pub label: String,
    /// Centre on the table `[x, y]`, metres.
    pub position: [f64; 2],
    /// Radius of the disc that must not be entered, metres.
    pub radius: f64,
    /// Height of the object, metres (for drawing).
    #[serde(default = "default_object_height")]
    pub height: f64,
}

fn default_object_height() -> f64 {
    0.15
}

impl Object {
    /// Planar signed distance from `point` to the disc's edge (negative inside).
    pub fn clearance(&self, point: &Point3) -> f64 {
        planar_distance(point, &[self.position[0], self.position[1], 0.0]) - self.radius
    }
}

/// A direction in the world plane, written `"+x"`, `"-x"`, `"+y"` or `"-y"`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Axis {
    /// Along +x (forward from the robot base).
    #[serde(rename = "+x")]
    PlusX,
    /// Along -x.
    #[serde(rename = "-x")]
    MinusX,
    /// Along +y (the robot's left).
    #[serde(rename = "+y")]
    PlusY,
    /// Along -y.
    #[serde(rename = "-y")]
    MinusY,
}

impl Axis {
    /// The unit vector of this axis in the world plane.
    pub fn vector(self) -> [f64; 2] {
        match self {
            Axis::PlusX => [1.0, 0.0],
            Axis::MinusX => [-1.0, 0.0],
            Axis::PlusY => [0.0, 1.0],
            Axis::MinusY => [0.0, -1.0],
        }
    }
}

/// Which world directions the operator means by "front" and "left".
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct View {
    /// The operator's "front" (away from them).
    pub front: Axis,
    /// The operator's "left".
    pub left: Axis,
}

impl Default for View {
    /// The operator stands behind the robot: front is +x, left is +y.
    fn default() -> Self {
        View { front: Axis::PlusX, left: Axis::PlusY }
    }
}

impl View {
    /// The operator's right, as a world-plane unit vector.
    pub fn right(&self) -> [f64; 2] {
        let left = self.left.vector();
        [-left[0], -left[1]]
    }

    /// The operator's front, as a world-plane unit vector.
    pub fn front(&self) -> [f64; 2] {
        self.front.vector()
    }
}

/// How the original route is given: explicit waypoints, or a start and goal to plan between.
#[derive(Debug, Clone, PartialEq)]
pub enum Route {
    /// The original trajectory, waypoint by waypoint.
    Waypoints(Trajectory),
    /// Only the end points; the A* planner fills in the path.
    StartGoal {
        /// Where the path starts.
        start: Point3,
        /// Where the path ends.
        goal: Point3,
    },
}

/// A validated scene.
#[derive(Debug, Clone, PartialEq)]
pub struct Scene {
    /// A short name ("bartender").
    pub name: String,
    /// One line for people.
    pub description: String,
    /// The table area and height band.
    pub table: Table,
    /// The objects, in file order (this order is the model's object order).
    pub objects: Vec<Object>,
    /// The original route.
    pub route: Route,
    /// The operator's view mapping.
    pub view: View,
}

/// What is wrong with a scene, precisely.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SceneError {
    /// The file could not be read.
    #[error("cannot read scene file {path}: {reason}")]
    Read {
        /// The file.
        path: String,
        /// The operating system's reason.
        reason: String,
    },
    /// The scene text is longer than [`MAX_SCENE_BYTES`].
    #[error("the scene is {bytes} bytes long; scenes over {max} bytes are refused")]
    TooLarge {
        /// Its length in bytes.
        bytes: usize,
        /// The limit.
        max: u64,
    },
    /// The TOML is malformed, has an unknown key, or a value of the wrong type.
    #[error("invalid scene TOML: {0}")]
    Syntax(String),
    /// A number is NaN or infinite.
    #[error("{field} is not a finite number ({value})")]
    NotFinite {
        /// Where the number is.
        field: String,
        /// The value found.
        value: f64,
    },
    /// A number is further than [`MAX_COORDINATE_M`] from zero.
    #[error("{field} is {} m; scene numbers must lie within ±{max} m of the robot base", readable_number(.value))]
    OutOfRange {
        /// Where the number is.
        field: String,
        /// The value found.
        value: f64,
        /// The limit, [`MAX_COORDINATE_M`].
        max: f64,
    },
    /// The table's max corner is not beyond its min corner, or the height band is empty.
    #[error("the table is empty: {0}")]
    EmptyTable(String),
    /// A table side is longer than [`MAX_TABLE_SIDE_M`].
    #[error("the table is {size} m along {axis}; tables over {max} m a side are refused")]
    TableTooLarge {
        /// `x` or `y`.
        axis: &'static str,
        /// The side's length (m).
        size: f64,
        /// The limit, [`MAX_TABLE_SIDE_M`].
        max: f64,
    },
    /// More objects than [`MAX_OBJECTS`].
    #[error("the scene has {count} objects; scenes with over {max} are refused")]
    TooManyObjects {
        /// How many were given.
        count: usize,
        /// The limit.
        max: usize,
    },
    /// More waypoints than [`MAX_WAYPOINTS`].
    #[error("the trajectory has {count} waypoints; trajectories with over {max} are refused")]
    TooManyWaypoints {
        /// How many were given.
        count: usize,
        /// The limit.
        max: usize,
    },
    /// A trajectory longer than [`MAX_ROUTE_LENGTH_M`].
    #[error("the trajectory is {length:.1} m long; trajectories over {max} m are refused")]
    RouteTooLong {
        /// Its length along the waypoints (m).
        length: f64,
        /// The limit.
        max: f64,
    },
    /// The name, a label or the description is too long.
    #[error("{field} is {chars} characters long; at most {max} are allowed")]
    TextTooLong {
        /// Which text (`name`, `objects[2].label`, `description`).
        field: String,
        /// Its length in characters.
        chars: usize,
        /// The limit.
        max: usize,
    },
    /// An object has an empty label.
    #[error("object {index} has an empty label")]
    EmptyLabel {
        /// The object's position in the file (0-based).
        index: usize,
    },
    /// An object's radius is zero or negative.
    #[error("object '{label}' has radius {radius} m; it must be positive")]
    BadRadius {
        /// The object's label.
        label: String,
        /// The radius given.
        radius: f64,
    },
    /// Two objects share a label.
    #[error("two objects are labelled '{label}'; labels must be unique")]
    DuplicateLabel {
        /// The repeated label.
        label: String,
    },
    /// An object's centre is off the table.
    #[error("object '{label}' at [{x}, {y}] is outside the table [{min_x}..{max_x}] x [{min_y}..{max_y}]")]
    ObjectOutsideTable {
        /// The object's label.
        label: String,
        /// Its x.
        x: f64,
        /// Its y.
        y: f64,
        /// Table min x.
        min_x: f64,
        /// Table max x.
        max_x: f64,
        /// Table min y.
        min_y: f64,
        /// Table max y.
        max_y: f64,
    },
    /// Neither waypoints nor start and goal were given, or both were.
    #[error("the [trajectory] table needs either `waypoints` or both `start` and `goal`: {0}")]
    RouteShape(String),
    /// Fewer than two waypoints.
    #[error("the trajectory has {count} waypoint(s); at least 2 are needed")]
    TooFewWaypoints {
        /// How many were given.
        count: usize,
    },
    /// A waypoint (or the start or goal) lies inside an object's disc.
    #[error("waypoint {index} at [{x:.3}, {y:.3}] is inside '{label}' ({depth:.3} m inside its {radius} m radius)")]
    WaypointInsideObject {
        /// The waypoint's index (0 for a start, 1 for a goal when only those are given).
        index: usize,
        /// Its x.
        x: f64,
        /// Its y.
        y: f64,
        /// The object's label.
        label: String,
        /// How far inside, metres.
        depth: f64,
        /// The object's radius.
        radius: f64,
    },
    /// The view's front and left are not perpendicular.
    #[error("view.front {front:?} and view.left {left:?} must be perpendicular")]
    BadView {
        /// The front axis given.
        front: Axis,
        /// The left axis given.
        left: Axis,
    },
    /// Two consecutive waypoints are identical.
    #[error("waypoints {index} and {} are the same point", index + 1)]
    RepeatedWaypoint {
        /// The first of the pair.
        index: usize,
    },
}

/// The on-disk shape of a scene, before validation.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct SceneFile {
    name: String,
    #[serde(default)]
    description: String,
    table: Table,
    #[serde(default)]
    view: View,
    #[serde(default, rename = "objects")]
    objects: Vec<Object>,
    trajectory: RouteFile,
}

#[derive(Debug, Clone, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct RouteFile {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    waypoints: Option<Vec<Point3>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    start: Option<Point3>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    goal: Option<Point3>,
}

impl Scene {
    /// The built-in bartender demo scene.
    pub fn demo() -> Scene {
        Scene::from_toml(DEMO_SCENE_TOML).expect("the built-in demo scene is valid")
    }

    /// Reads and validates a scene file: a regular file of at most [`MAX_SCENE_BYTES`].
    pub fn load(path: impl AsRef<Path>) -> Result<Scene, SceneError> {
        let path = path.as_ref();
        let text = read_text(path, MAX_SCENE_BYTES)
            .map_err(|error| SceneError::Read { path: path.display().to_string(), reason: error.to_string() })?;
        Scene::from_toml(&text)
    }

    /// Parses and validates a scene from TOML text of at most [`MAX_SCENE_BYTES`].
    pub fn from_toml(text: &str) -> Result<Scene, SceneError> {
        if text.len() as u64 > MAX_SCENE_BYTES {
            return Err(SceneError::TooLarge { bytes: text.len(), max: MAX_SCENE_BYTES });
        }
        let file: SceneFile = toml::from_str(text).map_err(|e| SceneError::Syntax(e.to_string()))?;
        let route = match (file.trajectory.waypoints, file.trajectory.start, file.trajectory.goal) {
            (Some(waypoints), None, None) => Route::Waypoints(Trajectory::new(waypoints)),
            (None, Some(start), Some(goal)) => Route::StartGoal { start, goal },
            (Some(_), _, _) => {
                return Err(SceneError::RouteShape("give waypoints or start/goal, not both".into()));
            }
            _ => return Err(SceneError::RouteShape("nothing usable was given".into())),
        };
        let scene = Scene {
            name: file.name,
            description: file.description,
            table: file.table,
            objects: file.objects,
            route,
            view: file.view,
        };
        scene.validate()?;
        Ok(scene)
    }

    /// The scene as TOML text in the documented format.
    pub fn to_toml(&self) -> String {
        let trajectory = match &self.route {
            Route::Waypoints(t) => RouteFile { waypoints: Some(t.waypoints().to_vec()), ..Default::default() },
            Route::StartGoal { start, goal } => {
                RouteFile { start: Some(*start), goal: Some(*goal), ..Default::default() }
            }
        };
        let file = SceneFile {
            name: self.name.clone(),
            description: self.description.clone(),
            table: self.table,
            view: self.view,
            objects: self.objects.clone(),
            trajectory,
        };
        toml::to_string(&file).expect("a scene always serialises")
    }

    /// Checks every rule of the scene format, returning the first violation. Counts and text
    /// lengths come first, so nothing is computed per element of an oversized scene.
    pub fn validate(&self) -> Result<(), SceneError> {
        self.check_sizes()?;
        self.check_numbers()?;
        self.check_table()?;
        let (front, left) = (self.view.front.vector(), self.view.left.vector());
        if front[0] * left[0] + front[1] * left[1] != 0.0 {
            return Err(SceneError::BadView { front: self.view.front, left: self.view.left });
        }
        self.check_objects()?;
        let points: Vec<Point3> = match &self.route {
            Route::Waypoints(trajectory) => {
                check_waypoints(trajectory)?;
                trajectory.waypoints().to_vec()
            }
            Route::StartGoal { start, goal } => vec![*start, *goal],
        };
        self.check_free(&points)
    }

    /// The object and waypoint counts and the lengths of the texts.
    fn check_sizes(&self) -> Result<(), SceneError> {
        if self.objects.len() > MAX_OBJECTS {
            return Err(SceneError::TooManyObjects { count: self.objects.len(), max: MAX_OBJECTS });
        }
        if let Route::Waypoints(trajectory) = &self.route
            && trajectory.len() > MAX_WAYPOINTS
        {
            return Err(SceneError::TooManyWaypoints { count: trajectory.len(), max: MAX_WAYPOINTS });
        }
        check_text(|| "name".into(), &self.name, MAX_LABEL_CHARS)?;
        check_text(|| "description".into(), &self.description, MAX_DESCRIPTION_CHARS)?;
        for (index, object) in self.objects.iter().enumerate() {
            check_text(|| format!("objects[{index}].label"), &object.label, MAX_LABEL_CHARS)?;
        }
        Ok(())
    }

    /// The table's extent and height band.
    fn check_table(&self) -> Result<(), SceneError> {
        let t = &self.table;
        if t.max[0] <= t.min[0] || t.max[1] <= t.min[1] {
            return Err(SceneError::EmptyTable(format!("max {:?} must exceed min {:?}", t.max, t.min)));
        }
        if t.max_height <= t.min_height {
            return Err(SceneError::EmptyTable(format!(
                "max_height {} must exceed min_height {}",
                t.max_height, t.min_height
            )));
        }
        for (axis, size) in ["x", "y"].into_iter().zip(t.size()) {
            if size > MAX_TABLE_SIDE_M {
                return Err(SceneError::TableTooLarge { axis, size, max: MAX_TABLE_SIDE_M });
            }
        }
        Ok(())
    }

    /// Labels, radii and positions of the objects.
    fn check_objects(&self) -> Result<(), SceneError> {
        let t = &self.table;
        for (index, object) in self.objects.iter().enumerate() {
            if object.label.trim().is_empty() {
                return Err(SceneError::EmptyLabel { index });
            }
            if object.radius <= 0.0 {
                return Err(SceneError::BadRadius { label: object.label.clone(), radius: object.radius });
            }
            if self.objects[..index].iter().any(|o| o.label == object.label) {
                return Err(SceneError::DuplicateLabel { label: object.label.clone() });
            }
            let [x, y] = object.position;
            if !t.contains(x, y) {
                return Err(SceneError::ObjectOutsideTable {
                    label: object.label.clone(),
                    x,
                    y,
                    min_x: t.min[0],
                    max_x: t.max[0],
                    min_y: t.min[1],
                    max_y: t.max[1],
                });
            }
        }
        Ok(())
    }

    /// Fails on the first point inside any object's disc.
    fn check_free(&self, points: &[Point3]) -> Result<(), SceneError> {
        for (index, point) in points.iter().enumerate() {
            if let Some(object) = self.objects.iter().find(|o| o.clearance(point) < 0.0) {
                return Err(SceneError::WaypointInsideObject {
                    index,
                    x: point[0],
                    y: point[1],
                    label: object.label.clone(),
                    depth: -object.clearance(point),
                    radius: object.radius,
                });
            }
        }
        Ok(())
    }

    /// Every number is finite and within [`MAX_COORDINATE_M`] of zero.
    fn check_numbers(&self) -> Result<(), SceneError> {
        for (field, value) in self.numbers() {
            if !value.is_finite() {
                return Err(SceneError::NotFinite { field, value });
            }
            if value.abs() > MAX_COORDINATE_M {
                return Err(SceneError::OutOfRange { field, value, max: MAX_COORDINATE_M });
            }
        }
        Ok(())
    }

    /// Every number of the scene with the field it is in, in file order.
    fn numbers(&self) -> Vec<(String, f64)> {
        let mut numbers: Vec<(String, f64)> = vec![
            ("table.min[0]".into(), self.table.min[0]),
            ("table.min[1]".into(), self.table.min[1]),
            ("table.max[0]".into(), self.table.max[0]),
            ("table.max[1]".into(), self.table.max[1]),
            ("table.min_height".into(), self.table.min_height),
            ("table.max_height".into(), self.table.max_height),
        ];
        for (i, o) in self.objects.iter().enumerate() {
            numbers.push((format!("objects[{i}].position[0]"), o.position[0]));
            numbers.push((format!("objects[{i}].position[1]"), o.position[1]));
            numbers.push((format!("objects[{i}].radius"), o.radius));
            numbers.push((format!("objects[{i}].height"), o.height));
        }
        let named_points: Vec<(String, Point3)> = match &self.route {
            Route::Waypoints(t) => {
                t.waypoints().iter().enumerate().map(|(i, p)| (format!("trajectory.waypoints[{i}]"), *p)).collect()
            }
            Route::StartGoal { start, goal } => {
                vec![("trajectory.start".into(), *start), ("trajectory.goal".into(), *goal)]
            }
        };
        for (name, point) in named_points {
            for (axis, value) in point.iter().enumerate() {
                numbers.push((format!("{name}[{axis}]"), *value));
            }
        }
        numbers
    }

    /// The original trajectory, when the scene gives waypoints.
    pub fn trajectory(&self) -> Option<&Trajectory> {
        match &self.route {
            Route::Waypoints(trajectory) => Some(trajectory),
            Route::StartGoal { .. } => None,
        }
    }

    /// The object labels in scene order.
    pub fn labels(&self) -> Vec<&str> {
        self.objects.iter().map(|o| o.label.as_str()).collect()
    }

    /// The object with this label.
    pub fn object(&self, label: &str) -> Option<&Object> {
        self.objects.iter().find(|o| o.label == label)
    }
}

/// At least 2 waypoints, no repeated neighbours, at most [`MAX_ROUTE_LENGTH_M`] long.
fn check_waypoints(trajectory: &Trajectory) -> Result<(), SceneError> {
    if trajectory.len() < 2 {
        return Err(SceneError::TooFewWaypoints { count: trajectory.len() });
    }
    if let Some(index) = trajectory.waypoints().windows(2).position(|w| w[0] == w[1]) {
        return Err(SceneError::RepeatedWaypoint { index });
    }
    let length = trajectory.arc_length();
    if length > MAX_ROUTE_LENGTH_M {
        return Err(SceneError::RouteTooLong { length, max: MAX_ROUTE_LENGTH_M });
    }
    Ok(())
}

/// Refuses `text` over `max` characters, naming its field.
fn check_text(field: impl FnOnce() -> String, text: &str, max: usize) -> Result<(), SceneError> {
    let chars = text.chars().count();
    if chars > max { Err(SceneError::TextTooLong { field: field(), chars, max }) } else { Ok(()) }
}

#[cfg(test)]
mod tests {
    use super::*;

    const GOOD: &str = r#"
name = "test"
[table]
min = [0.0, -0.5]
max = [1.0, 0.5]
[[objects]]
label = "cup"
position = [0.5, 0.0]
radius = 0.05
[[objects]]
label = "plate"
position = [0.3, 0.3]
radius = 0.08
[trajectory]
waypoints = [[0.3, -0.3, 0.2], [0.5, -0.1, 0.2], [0.7, 0.3, 0.2]]
"#;

    fn error_of(text: &str) -> SceneError {
        Scene::from_toml(text).expect_err("the scene should be rejected")
    }

    #[test]
    fn a_good_scene_loads_and_round_trips_through_toml() {
        let scene = Scene::from_toml(GOOD).unwrap();
        assert_eq!(scene.labels(), vec!["cup", "plate"]);
        assert_eq!(scene.trajectory().unwrap().len(), 3);
        assert_eq!(scene.view, View::default());
        assert_eq!(Scene::from_toml(&scene.to_toml()).unwrap(), scene);
    }

    #[test]
    fn the_demo_scene_is_valid() {
        let demo = Scene::demo();
        assert_eq!(demo.labels(), vec!["wine bottle", "crystal glasses", "cellphone"]);
        assert_eq!(demo.table.size(), [1.0, 1.0]);
    }

    #[test]
    fn nan_is_rejected_with_the_field_named() {
        let error = error_of(&GOOD.replace("radius = 0.05", "radius = nan"));
        assert!(matches!(&error, SceneError::NotFinite { field, .. } if field == "objects[0].radius"), "{error}");
    }

    #[test]
    fn infinity_in_a_waypoint_is_rejected() {
        let error = error_of(&GOOD.replace("[0.5, -0.1, 0.2]", "[0.5, -inf, 0.2]"));
        assert!(
            matches!(&error, SceneError::NotFinite { field, .. } if field == "trajectory.waypoints[1][1]"),
            "{error}"
        );
    }

    #[test]
    fn object_outside_the_table_is_rejected() {
        let error = error_of(&GOOD.replace("position = [0.3, 0.3]", "position = [1.3, 0.3]"));
        assert!(matches!(&error, SceneError::ObjectOutsideTable { label, .. } if label == "plate"), "{error}");
        assert!(error.to_string().contains("outside the table"));
    }

    #[test]
    fn duplicate_labels_are_rejected() {
        let error = error_of(&GOOD.replace("\"plate\"", "\"cup\""));
        assert_eq!(error, SceneError::DuplicateLabel { label: "cup".into() });
    }

    #[test]
    fn fewer_than_two_waypoints_are_rejected() {
        let error = error_of(&GOOD.replace(
            "waypoints = [[0.3, -0.3, 0.2], [0.5, -0.1, 0.2], [0.7, 0.3, 0.2]]",
            "waypoints = [[0.3, -0.3, 0.2]]",
        ));
        assert_eq!(error, SceneError::TooFewWaypoints { count: 1 });
    }

    #[test]
    fn a_waypoint_through_an_object_is_rejected() {
        let error = error_of(&GOOD.replace("[0.5, -0.1, 0.2]", "[0.51, 0.01, 0.2]"));
        assert!(
            matches!(&error, SceneError::WaypointInsideObject { index: 1, label, .. } if label == "cup"),
            "{error}"
        );
    }

    #[test]
    fn unknown_keys_are_rejected_by_name() {
        let error = error_of(&GOOD.replace("radius = 0.05", "radius = 0.05\ncolour = \"red\""));
        assert!(matches!(&error, SceneError::Syntax(text) if text.contains("colour")), "{error}");
    }

    #[test]
    fn start_and_goal_without_waypoints_is_a_route_to_plan() {
        let text = GOOD.replace(
            "waypoints = [[0.3, -0.3, 0.2], [0.5, -0.1, 0.2], [0.7, 0.3, 0.2]]",
            "start = [0.3, -0.3, 0.2]\ngoal = [0.7, 0.3, 0.2]",
        );
        let scene = Scene::from_toml(&text).unwrap();
        assert!(matches!(scene.route, Route::StartGoal { .. }));
        assert!(scene.trajectory().is_none());
    }

    #[test]
    fn waypoints_and_start_together_are_ambiguous() {
        let text = GOOD.replace("[trajectory]\n", "[trajectory]\nstart = [0.3, -0.3, 0.2]\n");
        assert!(matches!(error_of(&text), SceneError::RouteShape(_)));
    }

    #[test]
    fn a_view_with_parallel_axes_is_rejected() {
        let text = GOOD.replace("[table]", "[view]\nfront = \"+x\"\nleft = \"-x\"\n[table]");
        assert!(matches!(error_of(&text), SceneError::BadView { .. }));
    }

    #[test]
    fn non_positive_radius_and_empty_labels_are_rejected() {
        assert!(matches!(error_of(&GOOD.replace("radius = 0.05", "radius = 0.0")), SceneError::BadRadius { .. }));
        assert_eq!(error_of(&GOOD.replace("\"cup\"", "\" \"")), SceneError::EmptyLabel { index: 0 });
    }

    #[test]
    fn a_device_is_refused_without_being_read() {
        let error = Scene::load("/dev/zero").unwrap_err();
        assert_eq!(error.to_string(), "cannot read scene file /dev/zero: it is a character device, not a regular file");
    }

    #[test]
    fn scene_text_over_the_size_limit_is_refused() {
        let text = format!("{GOOD}\n{}", "#".repeat(MAX_SCENE_BYTES as usize));
        assert!(matches!(error_of(&text), SceneError::TooLarge { max: MAX_SCENE_BYTES, .. }));
    }

    #[test]
    fn a_huge_coordinate_is_refused_naming_its_field_and_value() {
        let error = error_of(&GOOD.replace("position = [0.5, 0.0]", "position = [1e308, 0.0]"));
        assert_eq!(
            error.to_string(),
            "objects[0].position[0] is 1e308 m; scene numbers must lie within ±5 m of the robot base"
        );
    }

    #[test]
    fn a_table_over_the_side_limit_is_refused() {
        let error = error_of(&GOOD.replace("max = [1.0, 0.5]", "max = [1.0, 3.5]"));
        assert_eq!(error.to_string(), "the table is 4 m along y; tables over 3 m a side are refused");
    }

    #[test]
    fn too_many_objects_or_waypoints_are_refused_with_the_count() {
        let objects: String = (0..=MAX_OBJECTS)
            .map(|i| format!("[[objects]]\nlabel = \"o{i}\"\nposition = [0.9, 0.4]\nradius = 0.001\n"))
            .collect();
        let error = error_of(&GOOD.replace("[trajectory]", &format!("{objects}[trajectory]")));
        assert_eq!(error, SceneError::TooManyObjects { count: MAX_OBJECTS + 3, max: MAX_OBJECTS });
        let waypoints: Vec<String> =
            (0..=MAX_WAYPOINTS).map(|i| format!("[0.1, {}, 0.2]", -0.4 + 0.0008 * i as f64)).collect();
        let text = GOOD.replace(
            "waypoints = [[0.3, -0.3, 0.2], [0.5, -0.1, 0.2], [0.7, 0.3, 0.2]]",
            &format!("waypoints = [{}]", waypoints.join(", ")),
        );
        assert_eq!(error_of(&text), SceneError::TooManyWaypoints { count: MAX_WAYPOINTS + 1, max: MAX_WAYPOINTS });
    }

    #[test]
    fn a_trajectory_over_the_length_limit_is_refused() {
        let zigzag: Vec<String> = (0..30).map(|i| format!("[{}, 0.45, 0.2]", 0.1 + 0.8 * f64::from(i % 2))).collect();
        let text = GOOD.replace(
            "waypoints = [[0.3, -0.3, 0.2], [0.5, -0.1, 0.2], [0.7, 0.3, 0.2]]",
            &format!("waypoints = [{}]", zigzag.join(", ")),
        );
        assert!(matches!(error_of(&text), SceneError::RouteTooLong { max: MAX_ROUTE_LENGTH_M, .. }));
    }

    #[test]
    fn a_label_over_the_text_limit_is_refused_naming_the_object() {
        let error = error_of(&GOOD.replace("\"plate\"", &format!("\"{}\"", "p".repeat(MAX_LABEL_CHARS + 1))));
        assert_eq!(error.to_string(), "objects[1].label is 101 characters long; at most 100 are allowed");
    }
}
