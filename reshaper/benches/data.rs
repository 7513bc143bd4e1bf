//! Synthetic data generation: per-stage costs and a whole labelled batch on rayon's pool.

use criterion::{Criterion, criterion_group, criterion_main};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use reshaper::data::{
    Chomp, CommandClass, Dataset, GeneratorConfig, Intensity, LabelGenerator, SceneParams, SemanticGoal, draw_scene,
};

fn stages(c: &mut Criterion) {
    let config = GeneratorConfig::default();
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let scenes: Vec<_> = std::iter::from_fn(|| draw_scene(&mut rng, &SceneParams::default())).take(32).collect();
    let mut index = 0;
    c.bench_function("data/astar_plan_40_points", |b| {
        b.iter(|| {
            index = (index + 1) % scenes.len();
            config.planner.plan(&scenes[index], config.chomp.points).ok()
        })
    });
    let planned: Vec<_> =
        scenes.iter().filter_map(|s| Some((s.clone(), config.planner.plan(s, config.chomp.points).ok()?))).collect();
    let chomp = Chomp::new(config.chomp).unwrap();
    c.bench_function("data/chomp_further", |b| {
        b.iter(|| {
            index = (index + 1) % planned.len();
            let (scene, dense) = &planned[index];
            let goal = SemanticGoal { class: CommandClass::Further, target: Some(0), intensity: 1.0 };
            chomp.optimise(scene, dense, &goal).unwrap()
        })
    });
    let mut rng = ChaCha8Rng::seed_from_u64(2);
    c.bench_function("data/label_phrase", |b| {
        b.iter(|| LabelGenerator.phrase(&mut rng, CommandClass::Closer, Intensity::Much, "wine bottle", true))
    });
}

fn batch(c: &mut Criterion) {
    let mut group = c.benchmark_group("data");
    group.sample_size(10);
    group.bench_function("generate_1000_samples", |b| {
        b.iter(|| {
            Dataset::generate(GeneratorConfig { samples: 1000, seed: 3, ..GeneratorConfig::default() }, &|_| {})
                .unwrap()
        })
    });
    group.finish();
}

criterion_group!(benches, stages, batch);
criterion_main!(benches);
