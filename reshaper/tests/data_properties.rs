//! Property tests of the synthetic data generator on random seeds.

use proptest::prelude::*;
use reshaper::data::{
    Chomp, CommandClass, Generator, GeneratorConfig, Intensity, PlanarScene, Sample, SemanticGoal, centroid, effect,
    mean_displacement, min_clearance_to, min_dense_clearance_to, resample_polyline,
};

fn generator(seed: u64) -> Generator {
    Generator::new(GeneratorConfig { samples: 15, seed, ..GeneratorConfig::default() }).unwrap()
}

fn samples(generator: &Generator) -> Vec<Sample> {
    (0..generator.config().scene_count()).flat_map(|scene| generator.scene(scene).unwrap().0.samples).collect()
}

fn planar_scene(sample: &Sample) -> PlanarScene {
    PlanarScene {
        objects: sample.objects.clone(),
        bounds: sample.bounds,
        start: sample.original[0],
        goal: *sample.original.last().unwrap(),
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(10))]

    #[test]
    fn reshapes_keep_start_and_goal_exactly_and_stay_outside_every_object(seed in any::<u64>()) {
        let generator = generator(seed);
        for sample in samples(&generator) {
            let scene = planar_scene(&sample);
            let inset = generator.config().scene.endpoint_inset;
            let [hx, hy] = scene.bounds.half_extents();
            let on_a_side = |p: &[f64; 2]| (p[0].abs() - (hx - inset)).abs() < 1e-9 || (p[1].abs() - (hy - inset)).abs() < 1e-9;
            prop_assert!(on_a_side(&sample.original[0]) && on_a_side(sample.original.last().unwrap()));
            prop_assert_eq!(sample.reshaped[0], sample.original[0]);
            prop_assert_eq!(sample.reshaped.last(), sample.original.last());
            prop_assert_eq!(sample.reshaped.len(), generator.config().waypoints);
            for object in &sample.objects {
                prop_assert!(min_clearance_to(&sample.original, object) > 0.0, "original enters {}", object.label);
                prop_assert!(min_clearance_to(&sample.reshaped, object) > 0.0, "reshape enters {}", object.label);
                let safety = generator.config().safety_clearance;
                prop_assert!(min_dense_clearance_to(&sample.reshaped, object) >= safety, "reshape comes within {safety} of {}", object.label);
            }
            prop_assert!(sample.reshaped.iter().all(|p| scene.bounds.contains(p)));
        }
    }

    #[test]
    fn every_command_moves_the_path_the_way_it_says_by_the_margin(seed in any::<u64>()) {
        let generator = generator(seed);
        let margin = generator.config().effect_margin;
        for sample in samples(&generator) {
            let change = effect(&sample.objects, &sample.original, &sample.reshaped, sample.class, sample.target)
                .unwrap_or_else(|| panic!("a {} sample with target {:?}", sample.class, sample.target));
            if let Some(u) = sample.class.direction() {
                let (before, after) = (centroid(&sample.original), centroid(&sample.reshaped));
                prop_assert!(((after[0] - before[0]) * u[0] + (after[1] - before[1]) * u[1] - change).abs() < 1e-12);
            }
            prop_assert!(change >= margin, "{} ({}): change {change} < {margin}", sample.phrase.text, sample.class);
        }
    }

    #[test]
    fn stronger_intensities_change_the_path_more(seed in any::<u64>()) {
        let generator = generator(seed);
        let config = generator.config();
        let chomp = Chomp::new(config.chomp).unwrap();
        for sample in samples(&generator) {
            let scene = planar_scene(&sample);
            let dense = config.planner.plan(&scene, config.chomp.points).unwrap();
            let replanned = resample_polyline(&dense, config.waypoints);
            prop_assert_eq!(&replanned, &sample.original, "{:?}", sample.objects);
            let displacement = |intensity: Intensity| {
                let goal = SemanticGoal { class: sample.class, target: sample.target, intensity: intensity.weight() };
                let outcome = chomp.optimise(&scene, &dense, &goal).unwrap();
                if intensity == sample.intensity {
                    assert_eq!(resample_polyline(&outcome.path, config.waypoints), sample.reshaped);
                }
                mean_displacement(&outcome.path, &outcome.original)
            };
            let a_bit = displacement(Intensity::ABit);
            let normal = displacement(Intensity::Normal);
            let much = displacement(Intensity::Much);
            match sample.intensity {
                Intensity::ABit => prop_assert!(a_bit < normal, "{a_bit} !< {normal}"),
                Intensity::Normal => prop_assert!(a_bit < normal && normal < much, "{a_bit}, {normal}, {much}"),
                Intensity::Much => prop_assert!(normal < much, "{normal} !< {much}"),
            }
        }
    }
}

#[test]
fn closer_commands_never_enter_their_target_even_at_full_strength() {
    let generator = generator(77);
    let config = generator.config();
    let chomp = Chomp::new(config.chomp).unwrap();
    let mut tried = 0;
    for sample in samples(&generator) {
        let scene = planar_scene(&sample);
        let dense = config.planner.plan(&scene, config.chomp.points).unwrap();
        for target in 0..scene.objects.len() {
            let goal = SemanticGoal { class: CommandClass::Closer, target: Some(target), intensity: 1.5 };
            let outcome = chomp.optimise(&scene, &dense, &goal).unwrap();
            assert!(scene.path_clearance(&outcome.path) > 0.0, "closer to {target} entered an object");
            tried += 1;
        }
    }
    assert!(tried >= 30);
}
