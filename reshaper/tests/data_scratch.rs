use reshaper::data::*;

#[test]
fn scratch() {
    let t = std::time::Instant::now();
    let (ds, times) = Dataset::generate(GeneratorConfig { samples: 400, seed: 1, ..GeneratorConfig::default() }, &|_| {}).unwrap();
    eprintln!("wall {:?} {:?}", t.elapsed(), times);
    eprintln!("rej scenes {} cmds {}", ds.manifest.rejected_scenes, ds.manifest.rejected_commands);
    eprintln!("{:?}", ds.manifest.per_class);
    let train = ds.split(Split::Train);
    for i in 0..12 { eprintln!("{}", train.records[i].text); }
    // monotonic check on CHOMP directly
    let g = Generator::new(GeneratorConfig::default()).unwrap();
    let chomp = Chomp::new(ChompParams::default()).unwrap();
    let mut rng = <rand_chacha::ChaCha8Rng as rand::SeedableRng>::seed_from_u64(5);
    let (mut ok, mut total, mut enter) = (0, 0, 0);
    let mut disp = vec![0.0; 3];
    for _ in 0..200 {
        let Some(scene) = draw_scene(&mut rng, &SceneParams::default()) else { continue };
        let Ok(dense) = g.config().planner.plan(&scene, 40) else { continue };
        for class in CommandClass::ALL {
            let targets: Vec<Option<usize>> = if class.has_target() { (0..scene.objects.len()).filter(|&i| min_clearance_to(&dense, &scene.objects[i]) < 0.2).map(Some).collect() } else { vec![None] };
            for target in targets {
                let d: Vec<f64> = Intensity::ALL.iter().map(|i| {
                    let out = chomp.optimise(&scene, &dense, &SemanticGoal { class, target, intensity: i.weight() }).unwrap();
                    if scene.path_clearance(&out.path) <= 0.0 { enter += 1; }
                    if !out.converged { eprintln!("not converged {class} {}", out.iterations); }
                    mean_displacement(&out.path, &out.original)
                }).collect();
                total += 1;
                for k in 0..3 { disp[k] += d[k]; }
                if d[0] < d[1] && d[1] < d[2] { ok += 1 } else { eprintln!("non-monotone {class} {d:?}"); }
            }
        }
    }
    eprintln!("monotone {ok}/{total} enter {enter} mean disp {:?}", disp.iter().map(|d| d / total as f64).collect::<Vec<_>>());
}
