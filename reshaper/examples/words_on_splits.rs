//! How often the command words (`reshaper::model::motion_class_from_words`, then
//! `direction_class_from_words`, then `distance_class_from_words`, the order the reshaper asks
//! them in) speak on a dataset's splits, and how often they disagree with a sample's label, per
//! class, and the same for the intensity words (`intensity_from_words`):
//! `cargo run -p reshaper --example words_on_splits -- DATA/test.jsonl DATA/novel.jsonl`.
//! With `SHOW_DISAGREEMENTS` set it prints each disagreeing command, with `SHOW_SILENT` each
//! command the words say nothing for (never for a held-out split you mean to keep held out).

use std::collections::BTreeMap;
use std::io::BufRead;

/// Commands, readings and disagreements of one class.
#[derive(Default)]
struct Counts {
    commands: usize,
    spoke: usize,
    disagreed: usize,
    /// Commands whose words say an intensity (`reshaper::model::intensity_from_words`), and
    /// those where it is not the sample's.
    intensity_spoke: usize,
    intensity_disagreed: usize,
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let show = std::env::var_os("SHOW_DISAGREEMENTS").is_some();
    let show_silent = std::env::var_os("SHOW_SILENT").is_some();
    for path in std::env::args().skip(1) {
        let mut per_class: BTreeMap<String, Counts> = BTreeMap::new();
        for line in std::io::BufReader::new(std::fs::File::open(&path)?).lines() {
            let sample: serde_json::Value = serde_json::from_str(&line?)?;
            let (text, class) = (sample["text"].as_str().unwrap_or(""), sample["class"].as_str().unwrap_or(""));
            let counts = per_class.entry(class.to_string()).or_default();
            counts.commands += 1;
            let labels: Vec<&str> =
                sample["labels"].as_array().into_iter().flatten().filter_map(|l| l.as_str()).collect();
            if let Some(intensity) = reshaper::model::intensity_from_words(text) {
                counts.intensity_spoke += 1;
                let said = sample["intensity"].as_str().unwrap_or("");
                if intensity.name() != said {
                    counts.intensity_disagreed += 1;
                    if show {
                        println!("  {class} at {said} read as {}: {text}", intensity.name());
                    }
                }
            }
            let read = reshaper::model::motion_class_from_words(text, &labels)
                .or_else(|| reshaper::model::direction_class_from_words(text))
                .or_else(|| reshaper::model::distance_class_from_words(text));
            let Some(read) = read else {
                if show_silent {
                    println!("  {class} unread: {text}");
                }
                continue;
            };
            counts.spoke += 1;
            let read = format!("{read:?}").to_lowercase();
            if read != class {
                counts.disagreed += 1;
                if show {
                    println!("  {class} read as {read}: {text}");
                }
            }
        }
        println!("{path}");
        for (class, counts) in &per_class {
            let Counts { commands, spoke, disagreed, intensity_spoke, intensity_disagreed } = counts;
            println!(
                "  {class:8} {commands:5} commands, the words speak for {spoke:5}, disagree on {disagreed}; \
                 intensity for {intensity_spoke:5}, disagree on {intensity_disagreed}"
            );
        }
    }
    Ok(())
}
