//! The dataset on disk: determinism, loading, map-level and vocabulary splits, drawing.

use std::collections::{BTreeSet, HashSet};

use reshaper::data::{CommandClass, DataError, Dataset, GeneratorConfig, Split};

fn config(seed: u64) -> GeneratorConfig {
    GeneratorConfig { samples: 120, seed, ..GeneratorConfig::default() }
}

fn generate_with_threads(config: GeneratorConfig, threads: usize) -> Dataset {
    let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
    pool.install(|| Dataset::generate(config, &|_| {}).unwrap().0)
}

fn files(dir: &std::path::Path) -> Vec<(String, Vec<u8>)> {
    let mut names: Vec<_> = std::fs::read_dir(dir).unwrap().map(|e| e.unwrap().path()).collect();
    names.sort();
    names
        .into_iter()
        .map(|p| (p.file_name().unwrap().to_string_lossy().into_owned(), std::fs::read(&p).unwrap()))
        .collect()
}

#[test]
fn the_same_seed_gives_byte_identical_files_whatever_the_thread_count() {
    let (one, two) = (tempfile::tempdir().unwrap(), tempfile::tempdir().unwrap());
    generate_with_threads(config(5), 1).write(one.path()).unwrap();
    generate_with_threads(config(5), 2).write(two.path()).unwrap();
    let (a, b) = (files(one.path()), files(two.path()));
    assert_eq!(a.len(), 11, "manifest plus two files per split");
    assert_eq!(a, b);
    let other = tempfile::tempdir().unwrap();
    generate_with_threads(config(6), 2).write(other.path()).unwrap();
    assert_ne!(files(other.path()), a, "another seed gives other data");
}

#[test]
fn height_and_speed_samples_leave_the_planar_samples_as_they_were_and_load_back() {
    let planar = generate_with_threads(config(9), 2);
    let both = generate_with_threads(GeneratorConfig { motion_samples: 60, ..config(9) }, 2);
    let dir = tempfile::tempdir().unwrap();
    both.write(dir.path()).unwrap();
    let loaded = Dataset::load(dir.path()).unwrap();
    assert_eq!(loaded.splits, both.splits);
    assert_eq!(loaded.manifest.config, both.manifest.config);
    let mut motion = 0;
    for split in Split::ALL {
        let (before, after) = (planar.split(split), both.split(split));
        let n = before.len();
        assert_eq!(before.records, after.records[..n], "{split}");
        assert_eq!(before.reshaped, after.reshaped[..before.reshaped.len()], "{split}");
        for i in n..after.len() {
            let class = after.records[i].class;
            assert!(CommandClass::MOTION.contains(&class), "{split} {i}: {class}");
            assert_eq!(after.original_path(i), after.reshaped_path(i), "a height or speed sample keeps the plane");
            assert_ne!(after.original_motion(i), after.reshaped_motion(i), "{split} {i}: nothing changed");
            motion += 1;
        }
        for i in 0..n {
            assert_eq!(after.original_motion(i), after.reshaped_motion(i), "a planar sample keeps heights and speeds");
        }
    }
    assert_eq!(motion, 60);
}

#[test]
fn a_written_dataset_loads_back_unchanged() {
    let dataset = generate_with_threads(config(8), 2);
    let dir = tempfile::tempdir().unwrap();
    dataset.write(dir.path()).unwrap();
    let loaded = Dataset::load(dir.path()).unwrap();
    assert_eq!(loaded.splits, dataset.splits);
    assert_eq!(loaded.manifest.config, dataset.manifest.config);
    let total: usize = loaded.splits.values().map(|s| s.len()).sum();
    assert_eq!(total, 120);
    assert_eq!(loaded.manifest.per_class.values().sum::<usize>(), 120);
    let train = loaded.split(Split::Train);
    let tensors = train.tensors(&candle_core::Device::Cpu).unwrap();
    assert_eq!(tensors.original.dims(), &[train.len(), 20, 2]);
    assert_eq!(tensors.objects.dims(), &[train.len(), 6, 3]);
    for (i, record) in train.records.iter().enumerate() {
        assert_eq!(CommandClass::from_index(train.class[i]), Some(record.class));
        assert_eq!(train.target[i], record.target.map_or(-1, |t| t as i64));
        assert_eq!(train.sample_objects(i).len(), record.labels.len());
        if let Some(t) = record.target {
            assert_eq!(record.target_label.as_deref(), Some(record.labels[t].as_str()));
            assert!(record.text.contains(record.labels[t].as_str()), "{}", record.text);
        }
    }
}

#[test]
fn splits_share_no_scene_and_the_novel_split_shares_no_object_name() {
    let dataset = generate_with_threads(GeneratorConfig { samples: 400, ..config(2) }, 2);
    let scenes = |split: Split| dataset.split(split).records.iter().map(|r| r.scene).collect::<BTreeSet<_>>();
    for (i, a) in Split::ALL.iter().enumerate() {
        assert!(!dataset.split(*a).is_empty(), "{a} is empty");
        for b in &Split::ALL[i + 1..] {
            assert!(scenes(*a).is_disjoint(&scenes(*b)), "{a} and {b} share a scene");
        }
    }
    let seen: HashSet<&String> = [Split::Train, Split::Validation, Split::Test]
        .iter()
        .flat_map(|s| dataset.split(*s).records.iter().flat_map(|r| &r.labels))
        .collect();
    let novel = dataset.split(Split::Novel);
    assert!(novel.records.iter().flat_map(|r| &r.labels).all(|l| !seen.contains(l)));
    let novel_templates: HashSet<&String> =
        dataset.manifest.templates.iter().filter(|(_, novel)| **novel).map(|(id, _)| id).collect();
    for split in [Split::Train, Split::Validation, Split::Test] {
        assert!(
            dataset.split(split).records.iter().all(|r| !r.novel_phrasing && !novel_templates.contains(&r.template))
        );
    }
    assert!(novel.records.iter().any(|r| r.novel_phrasing));
    let phrasing = dataset.split(Split::Phrasing);
    assert!(phrasing.records.iter().all(|r| r.novel_phrasing && novel_templates.contains(&r.template)));
    let novel_names: HashSet<&String> = novel.records.iter().flat_map(|r| &r.labels).collect();
    assert!(phrasing.records.iter().flat_map(|r| &r.labels).all(|l| !novel_names.contains(l)));
    assert!(dataset.manifest.per_class.values().all(|&count| count > 0), "{:?}", dataset.manifest.per_class);
}

#[test]
fn loading_a_missing_directory_names_the_file() {
    let error = Dataset::load("/nonexistent/dataset").unwrap_err();
    assert!(matches!(error, DataError::Io { .. }));
    assert!(error.to_string().contains("/nonexistent/dataset/manifest.json"), "{error}");
}

#[test]
fn loading_another_format_is_rejected() {
    let dataset = generate_with_threads(GeneratorConfig { samples: 10, ..config(1) }, 1);
    let dir = tempfile::tempdir().unwrap();
    dataset.write(dir.path()).unwrap();
    let path = dir.path().join("manifest.json");
    let text = std::fs::read_to_string(&path).unwrap().replace("sayshape-synthetic/1", "other/9");
    std::fs::write(&path, text).unwrap();
    let error = Dataset::load(dir.path()).unwrap_err();
    assert!(error.to_string().contains("other/9"), "{error}");
}

#[test]
fn a_sample_and_a_contact_sheet_are_drawn_as_png() {
    let dataset = generate_with_threads(GeneratorConfig { samples: 40, ..config(3) }, 2);
    let dir = tempfile::tempdir().unwrap();
    let train = dataset.split(Split::Train);
    let single = dir.path().join("one.png");
    reshaper::data::draw_sample(train, Split::Train, 0, &single).unwrap();
    let sheet = dir.path().join("sheet.png");
    reshaper::data::draw_contact_sheet(train, Split::Train, &[0, 1, 2, 3], 2, &sheet).unwrap();
    for file in [single, sheet] {
        assert_eq!(&std::fs::read(&file).unwrap()[..4], b"\x89PNG");
    }
    let error = reshaper::data::draw_sample(train, Split::Train, train.len(), dir.path().join("x.png")).unwrap_err();
    assert!(error.to_string().contains("has"), "{error}");
}
