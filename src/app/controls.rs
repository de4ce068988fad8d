//! What each key and mouse button does in the window. The table is printed by H (a unit test
//! checks every key in it does something); the README's Controls table is a copy of it, kept by hand.

use winit::keyboard::{Key, NamedKey};

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Action {
    TogglePause,
    SingleStep,
    ResetScene,
    ResetView,
    NextColourMode,
    NextView,
    NextStirMode,
    StirStronger,
    StirWeaker,
    StirWider,
    StirNarrower,
    /// Index into the scene catalogue (key 1 → 0).
    PickScene(usize),
    Help,
    Quit,
}

/// Input → effect, for the help text and the README.
pub const CONTROLS: &[(&str, &str)] = &[
    ("left drag", "on a dynamic body: drag it by a spring; elsewhere: stir the fluid along the ray under the cursor"),
    ("right drag", "orbit the camera"),
    ("middle drag, shift + right drag", "pan"),
    ("wheel", "zoom"),
    ("M", "stir mode: swirl → push → pull"),
    ("+ / -", "stir speed × 1.25 / ÷ 1.25 (capped at 0.3 × sound speed)"),
    ("] / [", "stir radius × 1.25 / ÷ 1.25 (between h and the box diagonal)"),
    ("space", "pause / resume"),
    ("N", "advance one step (pauses)"),
    ("R", "reset the scene"),
    ("V", "reset the view"),
    ("C", "colour mode: water → speed → density error → pressure → vorticity"),
    ("F", "fluid view: sprites → points → liquid surface"),
    ("1-9", "open the n-th scene of assets/scenes (alphabetical)"),
    ("H", "print this help"),
    ("Esc", "quit"),
];

/// The action of the key a scripted press names (src/interaction/script.rs): one character, or
/// `space` or `escape`.
pub fn action_for_name(name: &str) -> Option<Action> {
    match name.to_lowercase().as_str() {
        "space" => Some(Action::TogglePause),
        "escape" | "esc" => Some(Action::Quit),
        other if other.chars().count() == 1 => action_for_character(other),
        _ => None,
    }
}

/// The keys `action_for_name` knows, for messages.
pub const KEY_NAMES: &str = "c, f, h, m, n, r, v, 1-9, +, -, ], [, space and escape";

pub fn action_for_key(key: &Key) -> Option<Action> {
    match key {
        Key::Named(NamedKey::Space) => Some(Action::TogglePause),
        Key::Named(NamedKey::Escape) => Some(Action::Quit),
        Key::Character(text) => action_for_character(text.as_str()),
        _ => None,
    }
}

fn action_for_character(text: &str) -> Option<Action> {
    let action = match text.to_lowercase().as_str() {
        "n" => Action::SingleStep,
        "r" => Action::ResetScene,
        "v" => Action::ResetView,
        "c" => Action::NextColourMode,
        "f" => Action::NextView,
        "m" => Action::NextStirMode,
        "+" | "=" => Action::StirStronger,
        "-" | "_" => Action::StirWeaker,
        "]" => Action::StirWider,
        "[" => Action::StirNarrower,
        "h" => Action::Help,
        digit @ ("1" | "2" | "3" | "4" | "5" | "6" | "7" | "8" | "9") => {
            Action::PickScene(digit.parse::<usize>().expect("a digit") - 1)
        }
        _ => return None,
    };
    Some(action)
}

/// The help text H prints.
pub fn help_text() -> String {
    let width = CONTROLS.iter().map(|(input, _)| input.chars().count()).max().unwrap_or(0);
    let mut text = String::from("tamshy controls:\n");
    for (input, effect) in CONTROLS {
        text += &format!("  {input:<width$}  {effect}\n");
    }
    text
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_key_in_the_table_does_something() {
        for key in ["M", "+", "-", "]", "[", "N", "R", "V", "C", "F", "H", "1", "9"] {
            assert!(action_for_character(key).is_some(), "{key}");
            let listed = CONTROLS.iter().any(|(input, _)| input.split([' ', '/']).any(|k| k == key));
            assert!(listed || key.parse::<u8>().is_ok(), "{key} missing from CONTROLS");
        }
        assert_eq!(action_for_character("3"), Some(Action::PickScene(2)));
        assert_eq!(action_for_key(&Key::Named(NamedKey::Escape)), Some(Action::Quit));
        assert!(action_for_character("q").is_none());
        assert_eq!(action_for_name("F"), Some(Action::NextView));
        assert_eq!(action_for_name("space"), Some(Action::TogglePause));
        assert!(action_for_name("ff").is_none() && action_for_name("q").is_none());
        for name in KEY_NAMES.replace(" and ", ", ").split(", ") {
            assert!(name == "1-9" || action_for_name(name).is_some(), "{name}");
        }
    }
}
