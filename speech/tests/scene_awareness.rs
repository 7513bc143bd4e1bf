//! Object-phrase matching, the prompt and word error rate, without a model.

use speech::evaluation::word_errors;
use speech::scene::{
    apply_correction, apply_replacements, find_misheard_verbs, find_object, initial_prompt, phonetic_key, similarity,
};

fn labels(names: &[&str]) -> Vec<String> {
    names.iter().map(|name| name.to_string()).collect()
}

fn bartender() -> Vec<String> {
    labels(&["wine bottle", "crystal glasses", "cellphone"])
}

#[test]
fn exact_mentions_find_the_label_without_correction() {
    for (text, label) in [
        ("Stay a bit further away from the glasses.", "crystal glasses"),
        ("move closer to the wine bottle", "wine bottle"),
        ("Pass closer to the cellphone!", "cellphone"),
        ("go lower near the phone", "cellphone"),
    ] {
        let found = find_object(text, &bartender(), false).unwrap_or_else(|| panic!("nothing in {text:?}"));
        assert_eq!(found.label, label, "{text:?}");
        assert_eq!(found.heard, found.corrected, "{text:?}");
    }
}

#[test]
fn misheard_object_snaps_to_the_nearest_label_only_when_fuzzy() {
    let scene = bartender();
    assert_eq!(find_object("move closer to the model", &scene, false), None);
    let found = find_object("Move closer to the model.", &scene, true).unwrap();
    assert_eq!(
        (found.label.as_str(), found.heard.as_str(), found.corrected.as_str()),
        ("wine bottle", "model", "bottle")
    );
    assert_eq!(apply_correction("Move closer to the model.", &found), "Move closer to the bottle.");

    let found = find_object("stay away from the crystal glasss", &scene, true).unwrap();
    assert_eq!(found.label, "crystal glasses");

    let found = find_object("Move closer to the metal.", &scene, true).unwrap();
    assert_eq!((found.label.as_str(), found.corrected.as_str()), ("wine bottle", "bottle"));
    let found = find_object("pass close to the mule", &labels(&["coffee mug", "fruit bowl", "kettle"]), true).unwrap();
    assert_eq!((found.label.as_str(), found.corrected.as_str()), ("fruit bowl", "bowl"));
}

#[test]
fn commands_without_an_object_find_none_even_when_fuzzy() {
    for text in ["Go to the left.", "go a bit to the right", "Move a bit faster.", "Go up a little.", "go down a bit"] {
        assert_eq!(find_object(text, &bartender(), true), None, "{text:?}");
    }
}

#[test]
fn without_labels_nothing_is_found() {
    assert_eq!(find_object("move closer to the bottle", &[], true), None);
}

#[test]
fn sound_alike_words_share_a_phonetic_key() {
    assert_eq!(phonetic_key("cellphone"), phonetic_key("sell phone"));
    assert_eq!(phonetic_key("kettle"), phonetic_key("cattle"));
    assert_eq!(phonetic_key("bottle"), "PTL");
    assert_eq!(phonetic_key("model"), "PTL");
    assert_eq!(phonetic_key("mule"), phonetic_key("bowl"));
}

#[test]
fn similarity_ranks_the_right_label_first() {
    assert!(similarity("wind glasses", "crystal glasses") > similarity("wind glasses", "wine bottle"));
    assert!(similarity("model", "bottle") > similarity("model", "cellphone"));
    assert_eq!(similarity("Laptop", "lap top"), 1.0);
}

#[test]
fn prompt_lists_commands_and_scene_objects_when_asked() {
    let prompt = initial_prompt(true, &bartender());
    assert!(prompt.contains("further away") && prompt.contains("wine bottle, crystal glasses, cellphone"));
    assert!(!initial_prompt(false, &bartender()).contains("further"));
    assert!(initial_prompt(false, &[]).is_empty());
}

#[test]
fn word_errors_count_substitutions_insertions_and_deletions_ignoring_case_and_punctuation() {
    assert_eq!(word_errors("move closer to the bottle", "Move closer to the bottle."), (0, 5));
    assert_eq!(word_errors("move closer to the bottle", "move closer to the model"), (1, 5));
    assert_eq!(word_errors("go to the left", "go to left"), (1, 4));
    assert_eq!(word_errors("go left", "go to the left"), (2, 2));
    assert_eq!(word_errors("go left", ""), (2, 2));
    assert_eq!(word_errors("move a bit faster", "move a-bit faster"), (0, 4));
}

#[test]
fn a_sentence_starting_with_a_near_miss_of_a_verb_gets_the_verb() {
    for (text, heard, corrected) in [
        ("Low down when near the laptop.", "Low", "Slow"),
        ("past close to the mule.", "past", "pass"),
        ("Slowed down near the bottle.", "Slowed", "Slow"),
        ("Go left. Stage a bit further away.", "Stage", "Stay"),
    ] {
        let found = find_misheard_verbs(text);
        assert_eq!(found.len(), 1, "{text:?}: {found:?}");
        assert_eq!((found[0].heard.as_str(), found[0].corrected.as_str()), (heard, corrected), "{text:?}");
        assert_eq!(&text[found[0].span.clone()], heard);
    }
}

#[test]
fn sentences_that_start_with_a_verb_or_no_near_verb_keep_their_first_word() {
    for text in [
        "Go to the left.",
        "Slowly, move left.",
        "Please go higher.",
        "Left.",
        "Up a bit.",
        "Higher.",
        "A bit more to the right.",
        "We'll closer to the model.",
    ] {
        assert_eq!(find_misheard_verbs(text), Vec::new(), "{text:?}");
    }
}

#[test]
fn replacements_apply_together_and_a_label_spelled_apart_takes_the_label_spelling() {
    let text = "past close to the cell phone.";
    let found = find_object(text, &bartender(), true).unwrap();
    assert_eq!((found.heard.as_str(), found.corrected.as_str()), ("cell phone", "cellphone"));
    let verb = &find_misheard_verbs(text)[0];
    let corrected = apply_replacements(
        text,
        &[(found.span.clone(), found.corrected.as_str()), (verb.span.clone(), verb.corrected.as_str())],
    );
    assert_eq!(corrected, "pass close to the cellphone.");
}

#[test]
fn a_misheard_direction_command_is_never_snapped_to_an_object() {
    // The issue's case: "drift a little towards the back" heard as "Board a little towards the
    // mag" in a kitchen with a cutting board and a coffee mug.
    let kitchen = labels(&["cutting board", "coffee mug", "kettle"]);
    assert_eq!(find_object("Board a little towards the mag.", &kitchen, true), None);
    assert_eq!(find_object("Go a bit to the left, mag.", &kitchen, true), None);
    // A side of an object is not a direction: "to the right of the mug" keeps its target.
    let found = find_object("go to the right of the mag", &kitchen, true).unwrap();
    assert_eq!(found.label, "coffee mug");
}

#[test]
fn only_a_phrase_in_an_object_slot_names_an_object() {
    let kitchen = labels(&["cutting board", "coffee mug", "kettle"]);
    // Exact mentions after a determiner or a slot word count ...
    assert_eq!(find_object("avoid the kettle", &kitchen, true).unwrap().label, "kettle");
    assert_eq!(find_object("stay away from kettle", &kitchen, true).unwrap().label, "kettle");
    // ... but not a label word standing alone, and misheard ones only right after a slot word.
    assert_eq!(find_object("Board a little further", &kitchen, false), None);
    assert_eq!(find_object("avoid the cattle", &kitchen, true), None);
    assert_eq!(find_object("stay away from the cattle", &kitchen, true).unwrap().label, "kettle");
}
