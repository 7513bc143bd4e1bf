//! What each word reader says of commands given on the command line (or one per line on
//! standard input): the height or speed words, the direction words, the distance words and the
//! intensity words, in the order the reshaper asks them:
//! `cargo run -p reshaper --example read_words -- "you rushed past the glasses" …`.

use std::io::BufRead;

use reshaper::model::{
    direction_class_from_words, distance_class_from_words, intensity_from_words, motion_class_from_words,
};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut commands: Vec<String> = std::env::args().skip(1).collect();
    if commands.is_empty() {
        commands = std::io::stdin().lock().lines().collect::<Result<_, _>>()?;
    }
    for command in commands {
        println!(
            "{command}\n  motion {:?}  direction {:?}  distance {:?}  intensity {:?}",
            motion_class_from_words(&command, &[]),
            direction_class_from_words(&command),
            distance_class_from_words(&command),
            intensity_from_words(&command)
        );
    }
    Ok(())
}
