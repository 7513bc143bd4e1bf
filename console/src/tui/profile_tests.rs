//! The side view on the screen: a proposal that raises the path over an object and slows it near
//! one shows its heights and speeds beside the original's, and says what it changes.

use crossterm::event::KeyCode;
use reshaper::Trajectory;

use super::components::plot::PROPOSAL_COLOUR;
use super::tests::{Harness, count_plot_cells, proposal_from};
use crate::core::action::Action;
use crate::pipeline::Proposal;
use crate::strings::PROFILE_TITLE;

/// What the reshaper says of the hand-made proposal.
const RAISED: &str = "up to 6.0 cm higher over the crystal glasses";
const SLOWED: &str = "45 % slower within 10 cm of the crystal glasses";

/// The demo path lifted up to 6 cm over the glasses (waypoints 3 to 5) and slowed to 0.55 of the
/// default speed beside them.
fn raised_and_slowed(original: &Trajectory) -> Proposal {
    let lift = [0.0, 0.0, 0.02, 0.045, 0.06, 0.045, 0.02, 0.0, 0.0];
    let slow = [1.0, 1.0, 0.8, 0.55, 0.55, 0.55, 0.8, 1.0, 1.0];
    let reshaped = original.waypoints().iter().zip(lift).map(|(p, up)| [p[0], p[1], p[2] + up]).collect();
    Proposal {
        reshaped: Trajectory::new(reshaped),
        reshaped_speed: slow.to_vec(),
        notes: vec![RAISED.to_owned(), SLOWED.to_owned()],
        ..proposal_from(original, &[])
    }
}

/// A connected demo console with `proposal` (made from the request's original) pending.
fn proposed(command: &str, proposal: fn(&Trajectory) -> Proposal) -> Harness {
    let mut harness = Harness::new();
    let request = harness.submit(command);
    harness.apply(Action::ProposalReady(request.id, Box::new(proposal(&request.original))));
    harness
}

#[test]
fn snapshot_a_proposal_that_raises_the_path_and_slows_it() {
    let harness = proposed("go higher over the glasses and slow down near them", raised_and_slowed);
    insta::assert_snapshot!("raised_and_slowed_80x24", harness.screen(80, 24));
    insta::assert_snapshot!("raised_and_slowed_160x48", harness.screen(160, 48));
}

#[test]
fn the_proposal_panel_says_what_the_proposal_changes() {
    let harness = proposed("go higher over the glasses and slow down near them", raised_and_slowed);
    let screen = harness.screen(160, 48);
    assert!(screen.contains(&format!("changes  {RAISED}")), "{screen}");
    assert!(screen.contains(SLOWED), "{screen}");
}

#[test]
fn a_small_terminal_shows_the_side_view_only_while_height_or_speed_change() {
    let mut harness = Harness::new();
    assert!(!harness.screen(80, 24).contains(PROFILE_TITLE), "the scene's own path: nothing changed");
    assert!(harness.screen(160, 48).contains(PROFILE_TITLE), "a tall screen always has room for it");
    let bent = proposed("stay further away from the glasses", |original| proposal_from(original, &[]));
    assert!(!bent.screen(80, 24).contains(PROFILE_TITLE), "a sideways bend changes no height or speed");
    let request = harness.submit("go higher over the glasses and slow down near them");
    harness.apply(Action::ProposalReady(request.id, Box::new(raised_and_slowed(&request.original))));
    let terminal = harness.terminal(80, 24);
    assert!(terminal.backend().to_string().contains(PROFILE_TITLE));
    let top_down_only = proposed("stay further away from the glasses", |original| proposal_from(original, &[]));
    assert!(
        count_plot_cells(&terminal, PROPOSAL_COLOUR)
            > count_plot_cells(&top_down_only.terminal(80, 24), PROPOSAL_COLOUR),
        "the side view draws the proposal in the proposal's colour"
    );
    harness.press(KeyCode::Enter);
    assert!(harness.screen(80, 24).contains(PROFILE_TITLE), "the accepted path differs from the scene's");
}

#[test]
fn the_side_view_renders_at_every_size_without_panicking() {
    let harness = proposed("go higher over the glasses and slow down near them", raised_and_slowed);
    for (width, height) in [(1, 1), (10, 4), (20, 8), (39, 12), (80, 5), (80, 16), (60, 20), (100, 30), (120, 34)] {
        harness.screen(width, height);
    }
}
