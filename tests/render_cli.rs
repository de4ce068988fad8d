//! `tamshy render` as a user runs it: a short render writes one PNG per frame time, and bad
//! arguments end with a clear message and a non-zero exit, never a panic.

mod common;

use common::{stderr, tamshy};
use std::path::PathBuf;

/// Where a render may write: nothing is there yet (bad arguments must not create it).
fn temp_dir(name: &str) -> PathBuf {
    common::fresh_path(&format!("render-{name}"))
}

fn assert_clean_failure(args: &[&str], expected: &[&str]) {
    common::assert_clean_failure(&tamshy(args), expected);
}

#[test]
fn render_writes_one_png_per_frame_time() {
    let dir = temp_dir("ok");
    let out = dir.to_str().unwrap();
    let args = ["render", "hydrostatic", "--particles", "500", "--time", "0.1", "--fps", "20", "--size", "100x60"];
    let output = tamshy(&[&args[..], &["--out", out, "--color", "density-error", "--camera", "-30,20,1.5"]].concat());
    assert!(output.status.success(), "render failed: {}", stderr(&output));
    let mut frames: Vec<String> =
        std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
    frames.sort();
    let expected: Vec<String> = (0..=2).map(|k| format!("frame_{k:05}.png")).collect();
    assert_eq!(frames, expected, "t = 0, 0.05, 0.1 s");
    let (width, height, _) = tamshy::render::read_png(&dir.join("frame_00002.png")).unwrap();
    assert_eq!((width, height), (100, 60));
    let stdout = String::from_utf8_lossy(&output.stdout);
    assert!(stdout.contains("rendered 3 frames") && stdout.lines().count() == 1, "summary: {stdout}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn bad_render_arguments_are_refused_clearly() {
    let out = temp_dir("bad");
    let out = out.to_str().unwrap();
    let base = ["render", "hydrostatic", "--out", out];
    let with = |extra: &[&'static str]| -> Vec<&str> { base.iter().chain(extra).copied().collect() };
    assert_clean_failure(&with(&["--size", "640by360"]), &["--size", "WIDTHxHEIGHT", "640by360"]);
    assert_clean_failure(&with(&["--size", "0x360"]), &["--size", "1x1"]);
    assert_clean_failure(&with(&["--fps", "0"]), &["--fps", "positive"]);
    assert_clean_failure(&with(&["--time", "-1"]), &["--time", "non-negative"]);
    assert_clean_failure(&with(&["--time=-0.5"]), &["--time"]);
    assert_clean_failure(&with(&["--camera", "10,20"]), &["--camera", "yaw,pitch,distance"]);
    assert_clean_failure(&with(&["--camera", "10,20,-1"]), &["distance"]);
    assert_clean_failure(&with(&["--target", "a,b,c"]), &["--target", "x,y,z"]);
    assert_clean_failure(&with(&["--color", "rainbow"]), &["rainbow", "speed", "density-error"]);
    assert_clean_failure(&["render", "no_such_scene", "--out", out], &["no_such_scene", "no scene `no_such_scene`"]);
    assert!(!std::path::Path::new(out).exists(), "a refused render must not create its output directory");
}

#[test]
fn a_scripted_stir_changes_the_rendered_frames() {
    let render = |name: &str, stir: Option<&str>| -> Vec<u8> {
        let dir = temp_dir(name);
        let out = dir.to_str().unwrap().to_string();
        let mut args =
            vec!["render", "dam_break", "--particles", "1500", "--time", "0.2", "--fps", "10", "--size", "160x90"];
        args.extend(["--color", "speed", "--out", &out]);
        if let Some(script) = stir {
            args.extend(["--stir", script]);
        }
        let output = tamshy(&args);
        assert!(output.status.success(), "render failed: {}", stderr(&output));
        let (_, _, pixels) = tamshy::render::read_png(&dir.join("frame_00002.png")).unwrap();
        let _ = std::fs::remove_dir_all(&dir);
        pixels
    };
    let script = std::env::temp_dir().join(format!("tamshy-render-stir-{}.toml", std::process::id()));
    // Pressed on the column (left of centre in the default view) and dragged right.
    std::fs::write(
        &script,
        "viewport = [160, 90]\n[[key]]\ntime = 0.0\ncursor = [60, 55]\npressed = true\nmode = \"push\"\n\
         [[key]]\ntime = 0.2\ncursor = [100, 55]\npressed = true\n",
    )
    .unwrap();
    let plain = render("plain", None);
    let again = render("again", None);
    let stirred = render("stirred", Some(script.to_str().unwrap()));
    assert_eq!(plain, again, "rendering without a stir is deterministic");
    let differing = plain.chunks_exact(4).zip(stirred.chunks_exact(4)).filter(|(a, b)| a != b).count();
    assert!(differing > 100, "the stir changed only {differing} pixels");
    let _ = std::fs::remove_file(&script);
}

/// The solids are drawn: the obstacle scene's frame holds their warm grey, the same scene without
/// its `[[solids]]` none.
#[test]
fn render_draws_the_solids_shaded() {
    let render = |name: &str, scene: &str| -> Vec<u8> {
        let dir = temp_dir(name);
        let args = ["render", scene, "--particles", "500", "--time", "0", "--size", "160x100"];
        let output = tamshy(&[&args[..], &["--out", dir.to_str().unwrap()]].concat());
        assert!(output.status.success(), "render failed: {}", stderr(&output));
        let (_, _, pixels) = tamshy::render::read_png(&dir.join("frame_00000.png")).unwrap();
        let _ = std::fs::remove_dir_all(&dir);
        pixels
    };
    let text = std::fs::read_to_string(common::scene_path("dam_break_obstacle.toml")).unwrap();
    let bare = text.split("[[solids]]").next().unwrap();
    let bare_path = common::fresh_path("render-no-solids.toml");
    std::fs::write(&bare_path, bare).unwrap();
    let with = common::solid_share(&render("solids", "dam_break_obstacle"));
    let without = common::solid_share(&render("no-solids", bare_path.to_str().unwrap()));
    let _ = std::fs::remove_file(&bare_path);
    assert!(with > 0.005, "only {:.2} % of the frame is the solids' grey", 100.0 * with);
    assert!(without < 0.0005, "{:.2} % grey without solids", 100.0 * without);
}

/// `--overlay` writes the caption (time, particles, speed) into the bottom-left corner of every
/// frame; without it that corner is the background.
#[test]
fn render_overlay_writes_the_caption_into_each_frame() {
    let ink = tamshy::render::overlays::text::INK;
    let inked = |path: &std::path::Path| {
        let (width, height, pixels) = tamshy::render::read_png(path).unwrap();
        (height - 40..height)
            .flat_map(|y| (0..200).map(move |x| (x, y)))
            .filter(|&(x, y)| {
                let p = &pixels[4 * (y * width + x) as usize..][..3];
                p.iter().zip(ink).all(|(a, b)| a.abs_diff(b) <= 3)
            })
            .count()
    };
    let args = ["render", "hydrostatic", "--particles", "300", "--time", "0.05", "--fps", "20", "--size", "480x270"];
    for (overlay, name) in [(true, "caption-on"), (false, "caption-off")] {
        let dir = temp_dir(name);
        let mut all = args.to_vec();
        all.extend(["--out", dir.to_str().unwrap()]);
        if overlay {
            all.push("--overlay");
        }
        let output = tamshy(&all);
        assert!(output.status.success(), "render failed: {}", stderr(&output));
        let count = inked(&dir.join("frame_00001.png"));
        assert_eq!(count > 20, overlay, "{name}: {count} caption pixels");
        let _ = std::fs::remove_dir_all(&dir);
    }
}
