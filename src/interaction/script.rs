//! Scripted cursor paths: what a user's mouse would do, as keys at simulated times, so headless
//! renders and tests stir the fluid through the same ray code as the window.
//!
//! ```toml
//! viewport = [640, 360]     # pixel frame the cursor positions refer to (scaled to the real size)
//! [[key]]
//! time = 0.2                # simulated time (s), >= 0, increasing from key to key
//! cursor = [320.0, 200.0]   # pixel position, x right, y down, inside the viewport
//! pressed = true            # left button held from this key to the next
//! mode = "swirl"            # optional: "push" | "pull" | "swirl" (default: keep the previous)
//! speed = 2.0               # optional: stir speed (m/s), > 0 (capped at 0.3 c0)
//! radius = 0.1              # optional: stir radius (m), > 0 (kept within [h, domain diagonal])
//! [[press]]                 # optional, window only: a key pressed at a simulated time
//! time = 0.5                # (s), >= 0, in time order
//! key = "f"                 # as the window's controls name it: a letter, "space" or "escape"
//! ```
//! The cursor moves linearly between keys; button, mode, speed and radius hold until the next key.
//! Presses are carried out by `tamshy view` (src/app/), which checks their keys; `tamshy render`
//! refuses a script that has any.

use super::grab::CursorTool;
use super::stir::{Stir, StirMode, StirSettings};
use crate::render::{FrameHook, FrameTime, FrameView, OrbitCamera, Ray};
use crate::scene::SceneError;
use crate::sim::World;
use glam::Vec2;
use serde::Deserialize;
use std::path::Path;

#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct StirKey {
    pub time: f64,
    pub cursor: [f32; 2],
    pub pressed: bool,
    pub mode: Option<StirMode>,
    pub speed: Option<f64>,
    pub radius: Option<f64>,
}

/// A key the window presses at a simulated time.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct KeyPress {
    pub time: f64,
    pub key: String,
}

#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct StirScript {
    pub viewport: [f32; 2],
    #[serde(rename = "key")]
    pub keys: Vec<StirKey>,
    #[serde(rename = "press", default)]
    pub presses: Vec<KeyPress>,
}

/// Where the scripted cursor is at one time, in the script's viewport.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CursorState {
    pub cursor: Vec2,
    pub pressed: bool,
}

/// The times of a script's keys or presses, which start at 0 and never go back: the time before.
struct TimeOrder(f64);

impl TimeOrder {
    /// Takes the next entry's `time` (an entry of `entries`, e.g. "keys"), or says why not.
    fn admit(&mut self, time: f64, entries: &str) -> Result<(), String> {
        if !(time.is_finite() && time >= self.0) {
            return Err(format!("must be >= {} ({entries} in time order), got {time}", self.0));
        }
        self.0 = time;
        Ok(())
    }
}

impl StirScript {
    /// Errors name the file, the key and the allowed range, as a scene's do.
    pub fn load(path: &Path) -> Result<Self, SceneError> {
        let text = crate::scene::read_text_file(path, "stir script")?;
        Self::parse(&text, &path.display().to_string())
    }

    pub fn parse(text: &str, file: &str) -> Result<Self, SceneError> {
        let error = |key: String, message: String| SceneError::new(file, Some(&key), message);
        // The toml crate's own text gives the line, the column and the offending snippet.
        let script: StirScript = toml::from_str(text).map_err(|e| crate::scene::toml_error(file, text, &e))?;
        let [width, height] = script.viewport;
        if !(width >= 1.0 && height >= 1.0 && width.is_finite() && height.is_finite()) {
            return Err(error("viewport".into(), format!("must be two sizes >= 1 pixel, got {:?}", script.viewport)));
        }
        if script.keys.is_empty() {
            return Err(error("key".into(), "at least one [[key]] is required".into()));
        }
        let mut order = TimeOrder(0.0);
        for (index, key) in script.keys.iter().enumerate() {
            let name = |field: &str| format!("key[{index}].{field}");
            order.admit(key.time, "keys").map_err(|message| error(name("time"), message))?;
            let [x, y] = key.cursor;
            if !(0.0..=width).contains(&x) || !(0.0..=height).contains(&y) {
                return Err(error(
                    name("cursor"),
                    format!("must lie in [0, {width}] x [0, {height}], got {:?}", key.cursor),
                ));
            }
            for (field, value) in [("speed", key.speed), ("radius", key.radius)] {
                if let Some(v) = value {
                    if !(v.is_finite() && v > 0.0) {
                        return Err(error(name(field), format!("must be > 0, got {v}")));
                    }
                }
            }
        }
        let mut order = TimeOrder(0.0);
        for (index, press) in script.presses.iter().enumerate() {
            order.admit(press.time, "presses").map_err(|message| error(format!("press[{index}].time"), message))?;
        }
        Ok(script)
    }

    /// Checks every press's key with `is_key` (the window's controls), naming the first that is
    /// not one and the `known` keys.
    pub fn check_presses(&self, file: &str, is_key: impl Fn(&str) -> bool, known: &str) -> Result<(), SceneError> {
        match self.presses.iter().position(|press| !is_key(&press.key)) {
            Some(index) => Err(SceneError::new(
                file,
                Some(&format!("press[{index}].key")),
                format!("`{}` is not a window key; the keys are {known}", self.presses[index].key),
            )),
            None => Ok(()),
        }
    }

    /// The cursor at `time`, scaled to a `viewport` pixel frame.
    pub fn cursor_at(&self, time: f64, viewport: Vec2) -> CursorState {
        let scale = viewport / Vec2::from(self.viewport);
        let after = self.keys.partition_point(|k| k.time <= time);
        let state = |cursor: Vec2, pressed| CursorState { cursor: cursor * scale, pressed };
        if after == 0 {
            return state(self.keys[0].cursor.into(), false);
        }
        let key = &self.keys[after - 1];
        let Some(next) = self.keys.get(after) else {
            return state(key.cursor.into(), key.pressed);
        };
        let span = next.time - key.time;
        let s = if span > 0.0 { ((time - key.time) / span) as f32 } else { 0.0 };
        state(Vec2::from(key.cursor).lerp(next.cursor.into(), s), key.pressed)
    }

    /// Applies the settings of every key at or before `time` to `settings`.
    pub fn settings_at(&self, time: f64, settings: &mut StirSettings) {
        for key in self.keys.iter().take_while(|k| k.time <= time) {
            if let Some(mode) = key.mode {
                settings.mode = mode;
            }
            if let Some(speed) = key.speed {
                settings.set_speed(speed);
            }
            if let Some(radius) = key.radius {
                settings.set_radius(radius);
            }
        }
    }

    /// The cursor's ray at `time` through `camera` in a `viewport` pixel frame, with the stir
    /// settings of the keys so far applied to `settings`: `None` while the scripted button is up.
    pub fn ray_at(&self, time: f64, camera: &OrbitCamera, viewport: Vec2, settings: &mut StirSettings) -> Option<Ray> {
        self.settings_at(time, settings);
        let state = self.cursor_at(time, viewport);
        state.pressed.then(|| camera.ray_through_pixel(state.cursor, viewport))
    }

    /// The stir at `time` (`ray_at` along with the settings): what a press that grabs no body does.
    pub fn stir_at(
        &self,
        time: f64,
        camera: &OrbitCamera,
        viewport: Vec2,
        settings: &mut StirSettings,
    ) -> Option<Stir> {
        self.ray_at(time, camera, viewport, settings).map(|ray| settings.along(ray))
    }
}

/// Longest stretch of simulated time a headless render holds one cursor position for: the cursor
/// moves in steps no coarser than a 120 Hz mouse.
const CURSOR_INTERVAL: f64 = 1.0 / 120.0;

/// Applies a script to a headless frame sequence (`tamshy render --stir`): between frames the
/// World is stepped in stretches of at most `CURSOR_INTERVAL`, each with the cursor the script
/// gives at its start, seen through the frame's camera: a press on a dynamic body grabs it, any
/// other press stirs (`CursorTool`).
pub struct ScriptedStir {
    script: StirScript,
    settings: StirSettings,
    viewport: Vec2,
    time: f64,
    cursor: CursorTool,
}

impl ScriptedStir {
    pub fn new(script: StirScript, settings: StirSettings, viewport: Vec2) -> Self {
        Self { script, settings, viewport, time: 0.0, cursor: CursorTool::default() }
    }

    /// The body the scripted cursor holds now, if any.
    pub fn grabbed(&self) -> Option<usize> {
        self.cursor.grabbed()
    }
}

impl FrameHook for ScriptedStir {
    fn before_frame(&mut self, world: &mut World, view: &mut FrameView, frame: FrameTime) -> anyhow::Result<()> {
        while self.time < frame.time {
            let ray = self.script.ray_at(self.time, &view.camera, self.viewport, &mut self.settings);
            self.cursor.apply(world, ray, &self.settings);
            self.time = (self.time + CURSOR_INTERVAL).min(frame.time);
            world.advance_to(self.time);
        }
        let ray = self.script.ray_at(frame.time, &view.camera, self.viewport, &mut self.settings);
        self.cursor.apply(world, ray, &self.settings);
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const SCRIPT: &str = r#"
viewport = [200, 100]
[[key]]
time = 0.1
cursor = [0, 0]
pressed = true
mode = "push"
[[key]]
time = 0.3
cursor = [200, 100]
pressed = false
"#;

    #[test]
    fn the_cursor_moves_linearly_and_the_button_holds() {
        let script = StirScript::parse(SCRIPT, "s.toml").unwrap();
        let size = Vec2::new(400.0, 200.0);
        assert_eq!(script.cursor_at(0.0, size), CursorState { cursor: Vec2::ZERO, pressed: false });
        let mid = script.cursor_at(0.2, size);
        assert!((mid.cursor - Vec2::new(200.0, 100.0)).length() < 1e-3);
        assert!(mid.pressed);
        assert_eq!(script.cursor_at(5.0, size), CursorState { cursor: size, pressed: false });
    }

    #[test]
    fn bad_scripts_name_the_key() {
        let cases = [
            ("viewport = [0, 10]\n[[key]]\ntime=0\ncursor=[0,0]\npressed=true", "viewport"),
            ("viewport = [10, 10]\nkey = []", "key"),
            ("viewport = [10, 10]\n[[key]]\ntime=1\ncursor=[0,0]\npressed=true\n[[key]]\ntime=0.5\ncursor=[0,0]\npressed=true", "key[1].time"),
            ("viewport = [10, 10]\n[[key]]\ntime=0\ncursor=[11,0]\npressed=true", "key[0].cursor"),
            ("viewport = [10, 10]\n[[key]]\ntime=0\ncursor=[1,0]\npressed=true\nspeed=-1", "key[0].speed"),
            ("viewport = [10, 10]\n[[key]]\ntime=0\ncursor=[1,0]\npressed=true\nmode=\"spin\"", "key[0].mode"),
            (
                "viewport = [10, 10]\n[[key]]\ntime=0\ncursor=[1,0]\npressed=true\n\
                 [[press]]\ntime=0.2\nkey=\"f\"\n[[press]]\ntime=0.1\nkey=\"c\"",
                "press[1].time",
            ),
        ];
        for (text, key) in cases {
            let error = StirScript::parse(text, "s.toml").unwrap_err();
            assert_eq!(error.key.as_deref(), Some(key), "{error}");
            assert!(error.to_string().starts_with("s.toml: "));
        }
        // Presses are checked against the keys the caller knows.
        let script = StirScript::parse(
            "viewport = [10, 10]\n[[key]]\ntime=0\ncursor=[1,0]\npressed=true\n[[press]]\ntime=0\nkey=\"f\"\n\
             [[press]]\ntime=0\nkey=\"zz\"",
            "s.toml",
        )
        .unwrap();
        let error = script.check_presses("s.toml", |key| key == "f", "f").unwrap_err();
        assert_eq!(error.key.as_deref(), Some("press[1].key"), "{error}");
        // A syntax error says where it is.
        let error = StirScript::parse(
            "viewport = [10, 10]\n[[key]]\ntime=0\ncursor=[1,0]\npressed=true\nmode=\"spin\"",
            "s.toml",
        )
        .unwrap_err()
        .to_string();
        assert!(error.contains("line 6, column 6"), "{error}");
    }
}
