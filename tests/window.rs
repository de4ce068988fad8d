//! The real window: `tamshy view` under a virtual X server (Xvfb) opens the dam break, stirs it
//! with a scripted cursor for a few frames, is resized halfway, writes a screenshot of the last
//! frame and quits with success. Without a display it fails with a message pointing to the headless commands.
//!
//! The test starts its own Xvfb; where Xvfb is not installed it uses $DISPLAY, and with neither it
//! fails and says what to install (it never skips).

mod common;

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::time::{Duration, Instant};

struct VirtualDisplay {
    server: Option<Child>,
    name: String,
    guard: Option<std::sync::MutexGuard<'static, ()>>,
}

impl Drop for VirtualDisplay {
    fn drop(&mut self) {
        if let Some(server) = &mut self.server {
            // SIGTERM lets Xvfb remove its lock file (a SIGKILL would leave it behind).
            let _ = Command::new("kill").arg(server.id().to_string()).status();
            let _ = server.wait();
        }
        // The guard is released after the server has gone (fields drop after this body).
    }
}

/// Window tests run one at a time, each with its own server: two starting at once could pick the
/// same display number, and one's server would go away under the other.
static ONE_AT_A_TIME: std::sync::Mutex<()> = std::sync::Mutex::new(());

/// Starts Xvfb on the first free display number from :91 and waits for its socket. The guard it
/// holds keeps the other window tests waiting until this one's display is gone.
fn virtual_display() -> VirtualDisplay {
    let guard = ONE_AT_A_TIME.lock().unwrap_or_else(|poisoned| poisoned.into_inner());
    let mut display = start_display();
    display.guard = Some(guard);
    display
}

/// Whether display `number` has a live server: its lock file names a process that exists (a lock
/// left by a killed server does not count, and Xvfb replaces it).
fn display_in_use(number: u32) -> bool {
    match std::fs::read_to_string(format!("/tmp/.X{number}-lock")) {
        Ok(pid) => Path::new(&format!("/proc/{}", pid.trim())).exists() || !Path::new("/proc/self").exists(),
        Err(_) => false,
    }
}

fn start_display() -> VirtualDisplay {
    for number in 91..120 {
        if display_in_use(number) {
            continue;
        }
        let spawned = Command::new("Xvfb")
            .args([format!(":{number}").as_str(), "-screen", "0", "800x600x24", "-nolisten", "tcp"])
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn();
        let Ok(mut server) = spawned else {
            return match std::env::var("DISPLAY") {
                Ok(name) if !name.is_empty() => VirtualDisplay { server: None, name, guard: None },
                _ => panic!("the window test needs Xvfb (apt-get install xvfb) or a DISPLAY"),
            };
        };
        let socket = PathBuf::from(format!("/tmp/.X11-unix/X{number}"));
        let start = Instant::now();
        while start.elapsed() < Duration::from_secs(10) {
            if socket.exists() {
                return VirtualDisplay { server: Some(server), name: format!(":{number}"), guard: None };
            }
            if server.try_wait().ok().flatten().is_some() {
                break;
            }
            std::thread::sleep(Duration::from_millis(50));
        }
        let _ = server.kill();
    }
    panic!("could not start Xvfb on any display from :91 to :119");
}

fn tamshy(args: &[&str], display: Option<&str>) -> Output {
    let mut command = Command::new(env!("CARGO_BIN_EXE_tamshy"));
    command.args(args).env_remove("WAYLAND_DISPLAY").env_remove("DISPLAY");
    if let Some(display) = display {
        command.env("DISPLAY", display);
    }
    command.output().expect("the tamshy binary runs")
}

#[test]
fn the_window_opens_stirs_takes_a_screenshot_and_quits() {
    let display = virtual_display();
    let dir = common::temp_dir("window");
    let script = dir.join("stir.toml");
    std::fs::write(
        &script,
        "viewport = [320, 240]\n[[key]]\ntime = 0.0\ncursor = [120, 150]\npressed = true\nmode = \"swirl\"\n\
         [[key]]\ntime = 0.2\ncursor = [200, 150]\npressed = true\n",
    )
    .unwrap();
    let shot = dir.join("window.png");
    let output = tamshy(
        &[
            "view",
            "dam_break",
            "--particles",
            "2000",
            "--size",
            "320x240",
            "--frames",
            "12",
            "--color",
            "speed",
            "--stir",
            script.to_str().unwrap(),
            "--screenshot",
            shot.to_str().unwrap(),
            "--resize",
            "400x300",
        ],
        Some(&display.name),
    );
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(output.status.success(), "tamshy view failed: {stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    let (width, height, pixels) = tamshy::render::read_png(&shot).unwrap();
    // The window was resized halfway: the last frame has the new size.
    assert_eq!((width, height), (400, 300));
    let mut colours: Vec<[u8; 4]> = pixels.chunks_exact(4).map(|p| [p[0], p[1], p[2], p[3]]).collect();
    let background = colours[0];
    let covered = colours.iter().filter(|c| **c != background).count() as f64 / colours.len() as f64;
    colours.sort();
    colours.dedup();
    assert!(covered > 0.05, "only {:.1}% of the screenshot differs from the background", 100.0 * covered);
    assert!(colours.len() > 50, "the screenshot has only {} colours", colours.len());
}

/// A script's key presses work the window's controls: C four times reaches the vorticity colour,
/// F goes through the points and the surface back to the sprites, and Escape ends the run long
/// before --frames, with the screenshot of its last frame showing the vorticity's legend.
#[test]
fn scripted_key_presses_switch_the_colour_mode_and_the_view() {
    let display = virtual_display();
    let dir = common::temp_dir("window-keys");
    let script = dir.join("keys.toml");
    let presses: String =
        [(0.0, "c"), (0.0, "C"), (0.0, "c"), (0.0, "c"), (0.0, "f"), (0.001, "f"), (0.002, "f"), (0.003, "escape")]
            .iter()
            .map(|(time, key)| format!("[[press]]\ntime = {time}\nkey = \"{key}\"\n"))
            .collect();
    let keys = "viewport = [480, 300]\n[[key]]\ntime = 0.0\ncursor = [240, 150]\npressed = false\n";
    std::fs::write(&script, format!("{keys}{presses}")).unwrap();
    let shot = dir.join("keys.png");
    let args = ["view", "dam_break", "--particles", "1000", "--size", "480x300", "--frames", "100000"];
    let rest = ["--stir", script.to_str().unwrap(), "--screenshot", shot.to_str().unwrap()];
    let output = tamshy(&[&args[..], &rest[..]].concat(), Some(&display.name));
    let (stdout, stderr) = (String::from_utf8_lossy(&output.stdout), String::from_utf8_lossy(&output.stderr));
    assert!(output.status.success() && !stderr.contains("panicked"), "tamshy view failed: {stderr}");
    let said: Vec<&str> = stdout.lines().filter(|l| l.starts_with("colour: ") || l.starts_with("view: ")).collect();
    assert_eq!(
        said,
        [
            "colour: speed |v|",
            "colour: density error ρ/ρ0 − 1",
            "colour: pressure p",
            "colour: vorticity |ω|",
            "view: points",
            "view: surface",
            "view: sprites"
        ],
        "{stdout}"
    );
    let frames: u64 = stdout
        .lines()
        .find_map(|l| l.strip_prefix("tamshy view: ")?.split(" frame").next()?.parse().ok())
        .unwrap_or_else(|| panic!("no closing summary: {stdout}"));
    assert!(frames < 1000, "Escape did not end the run: {frames} frames");
    let (width, _, pixels) = tamshy::render::read_png(&shot).unwrap();
    // The legend's bar, top right, ends in viridis' last sample.
    let top = tamshy::render::colour::viridis(1.0).map(|v| (v * 255.0).round() as i32);
    let in_legend = (0..90u32).flat_map(|y| (width - 260..width).map(move |x| (x, y))).any(|(x, y)| {
        let i = 4 * (y * width + x) as usize;
        (0..3).all(|c| (pixels[i + c] as i32 - top[c]).abs() <= 3)
    });
    assert!(in_legend, "no vorticity legend in the last frame");
    // A key the window does not have is refused before a window opens.
    std::fs::write(&script, format!("{keys}[[press]]\ntime = 0.1\nkey = \"q\"\n")).unwrap();
    let refused = tamshy(&["view", "--stir", script.to_str().unwrap()], Some(&display.name));
    common::assert_clean_failure(&refused, &["press[0].key", "`q` is not a window key", "space and escape"]);
    // tamshy render has no keys to press.
    let render = common::tamshy(&["render", "--stir", script.to_str().unwrap(), "--time", "0"]);
    common::assert_clean_failure(&render, &["press", "window only", "--view"]);
}

/// The window draws the scene's solids shaded, as `tamshy render` does.
#[test]
fn the_window_draws_the_solids() {
    let display = virtual_display();
    let shot = common::temp_dir("window-solids").join("solids.png");
    let args = ["view", "dam_break_obstacle", "--particles", "500", "--size", "160x100", "--frames", "3"];
    let output = tamshy(&[&args[..], &["--screenshot", shot.to_str().unwrap()]].concat(), Some(&display.name));
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(output.status.success() && !stderr.contains("panicked"), "tamshy view failed: {stderr}");
    let (_, _, pixels) = tamshy::render::read_png(&shot).unwrap();
    let share = common::solid_share(&pixels);
    assert!(share > 0.005, "only {:.2} % of the window is the solids' grey", 100.0 * share);
}

/// The window draws the liquid surface (`--view surface`, what F switches to), through a resize,
/// over the solids, and the screenshot (a copy of the surface's frame) shows water.
#[test]
fn the_window_shows_the_liquid_surface_through_a_resize() {
    let display = virtual_display();
    let shot = common::temp_dir("window-surface").join("surface.png");
    let args = ["view", "dam_break_obstacle", "--particles", "1000", "--size", "320x240", "--view", "surface"];
    let rest = ["--frames", "6", "--resize", "400x300", "--screenshot", shot.to_str().unwrap()];
    let output = tamshy(&[&args[..], &rest[..]].concat(), Some(&display.name));
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(output.status.success() && !stderr.contains("panicked"), "tamshy view failed: {stderr}");
    let (width, height, pixels) = tamshy::render::read_png(&shot).unwrap();
    assert_eq!((width, height), (400, 300));
    let water = pixels.chunks_exact(4).filter(|p| p[2] > 80 && p[2] as i32 > p[0] as i32 + 30).count();
    let share = water as f64 / (width * height) as f64;
    assert!(share > 0.01, "only {:.2} % of the window is water", 100.0 * share);
    assert!(common::solid_share(&pixels) > 0.005, "the solids are not drawn under the surface");
}

#[test]
fn without_a_display_the_window_points_to_the_headless_commands() {
    let output = tamshy(&["view", "dam_break", "--frames", "1"], None);
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(!output.status.success());
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert!(stderr.contains("no display") && stderr.contains("tamshy render"), "{stderr}");
}

#[test]
fn without_a_count_the_window_picks_one_for_the_adapter_and_says_so() {
    let display = virtual_display();
    let output = tamshy(&["view", "dam_break", "--size", "320x240", "--frames", "3"], Some(&display.name));
    let (stdout, stderr) = (String::from_utf8_lossy(&output.stdout), String::from_utf8_lossy(&output.stderr));
    assert!(output.status.success(), "tamshy view failed: {stderr}");
    let line = stdout.lines().find(|l| l.starts_with("tamshy view:")).unwrap_or_default();
    assert!(line.contains("chosen for this adapter") && line.contains("--particles N overrides"), "{stdout}");
    let particles: usize = line["tamshy view: ".len()..].split(' ').next().unwrap().parse().unwrap();
    let range = tamshy::app::sizing::MIN_PARTICLES..=tamshy::app::sizing::MAX_PARTICLES;
    assert!(range.contains(&particles), "{line}");
}

#[test]
fn a_fault_pauses_the_window_with_the_run_diagnostic_and_fails_the_exit() {
    let display = virtual_display();
    let dir = common::temp_dir("window-fault");
    // Gravity at its bound with c0 = 20 m/s: the density cuts drive dt below dt_min at once.
    let scene = common::column().set("forces.gravity", [0.0, -1e4, 0.0]);
    let path = dir.join("crushed.toml");
    std::fs::write(&path, scene.to_string()).unwrap();
    let path = path.to_str().unwrap();
    let run = tamshy(&["run", path, "--time", "0.05"], None);
    let run_stderr = String::from_utf8_lossy(&run.stderr);
    let diagnostic = run_stderr.lines().find(|l| l.contains("the run stopped")).expect("run stops").to_owned();
    let output =
        tamshy(&["view", path, "--particles", "1280", "--size", "160x120", "--frames", "40"], Some(&display.name));
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(!output.status.success(), "the window's exit fails after a fault: {stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert!(stderr.contains("the window is paused"), "{stderr}");
    // The same diagnostic, from the same report; its figures differ, as the window paces its steps
    // to wall time and caps speeds at 0.5 c0.
    let cause = diagnostic.split_once("demanded by").unwrap().1;
    for part in ["tamshy view: the run stopped: the stable time step", "fell below time.dt_min = 1e-7 s", cause] {
        assert!(stderr.contains(part), "`{part}` missing; run said:\n{diagnostic}\nthe window:\n{stderr}");
    }
    assert!(stderr.contains("tamshy: error: the run stopped"), "the exit error is the diagnostic: {stderr}");
}

#[test]
fn a_scene_that_holds_only_at_its_own_spacing_runs_at_its_own_count() {
    let display = virtual_display();
    let dir = common::temp_dir("window-own-count");
    // 128 particles at spacing 0.025 with dt_min just under their CFL bound, 0.3 * 0.05 / 20 s:
    // the finer spacing of any count the window would pick undercuts dt_min, and is refused.
    let scene = common::column().set("fluid.spacing", 0.025).set("time.dt_min", 7e-4);
    let path = dir.join("coarse.toml");
    std::fs::write(&path, scene.to_string()).unwrap();
    let output = tamshy(&["view", path.to_str().unwrap(), "--size", "160x120", "--frames", "3"], Some(&display.name));
    let (stdout, stderr) = (String::from_utf8_lossy(&output.stdout), String::from_utf8_lossy(&output.stderr));
    assert!(output.status.success(), "tamshy view failed: {stderr}");
    assert!(stdout.contains("runs at its own 128 particles") && stdout.contains("time.dt_min"), "{stdout}");
    assert!(stdout.contains("tamshy view: 128 particles of"), "{stdout}");
}
