//! The help screen: `?` opens it with every key, the ones that work now first; any key closes
//! it; a `?` typed into a command is text.

use crossterm::event::{KeyCode, KeyEvent, KeyModifiers};
use ratatui::Terminal;
use ratatui::backend::TestBackend;

use super::keys::{KeyBinding, KeyCommand, KeyConfig};
use super::screen::Screen;
use super::tests::demo_app;
use crate::core::driver::Reducer;
use crate::strings;

fn press(screen: &mut Screen, code: KeyCode) {
    if let Some(action) = screen.handle_key(KeyEvent::new(code, KeyModifiers::NONE)) {
        screen.update(action);
    }
}

fn text(screen: &Screen, width: u16, height: u16) -> String {
    let Ok(mut terminal) = Terminal::new(TestBackend::new(width, height));
    terminal.draw(|frame| screen.draw(frame)).unwrap();
    terminal.backend().to_string()
}

#[test]
fn question_mark_opens_the_help_with_every_key_and_any_key_closes_it() {
    let mut screen = demo_app(KeyConfig::default());
    press(&mut screen, KeyCode::Char('?'));
    let help = text(&screen, 160, 48);
    for entry in KeyConfig::default().entries() {
        assert!(help.contains(entry.command.description()), "{} missing:\n{help}", entry.command.description());
    }
    assert!(help.contains(strings::HELP_NOW) && help.contains("confirmation popup"), "{help}");
    press(&mut screen, KeyCode::Char('x'));
    assert!(!text(&screen, 160, 48).contains(strings::HELP_CLOSE));
    assert_eq!(screen.command_text(), "", "the closing key is not typed");
}

#[test]
fn a_question_mark_in_a_command_is_text() {
    let mut screen = demo_app(KeyConfig::default());
    press(&mut screen, KeyCode::Char('w'));
    press(&mut screen, KeyCode::Char('?'));
    assert_eq!(screen.command_text(), "w?");
    assert!(!text(&screen, 80, 24).contains(strings::HELP_CLOSE));
}

#[test]
fn the_help_shows_remapped_keys() {
    let keys = KeyConfig::default().with_keys(KeyCommand::Undo, vec![KeyBinding::ctrl('u')]);
    let mut screen = demo_app(keys);
    press(&mut screen, KeyCode::F(1));
    let help = text(&screen, 160, 48);
    assert!(help.contains("Ctrl-U undo") && !help.contains("Ctrl-Z"), "{help}");
}

#[test]
fn snapshot_help_80x24() {
    let mut screen = demo_app(KeyConfig::default());
    press(&mut screen, KeyCode::Char('?'));
    insta::assert_snapshot!("help_80x24", text(&screen, 80, 24));
}
