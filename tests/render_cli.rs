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

/// A scene with dynamic bodies renders with its bodies drawn where they are (the solids overlay
/// composes the bodies' state without the step's solver or solids blocks: a helper of the step's
/// placed there broke every body scene's render).
#[test]
fn a_scene_with_bodies_renders_them() {
    let dir = temp_dir("bodies");
    let out = dir.to_str().unwrap();
    let args =
        ["render", "floating_bodies", "--particles", "1500", "--time", "0.05", "--fps", "20", "--size", "160x90"];
    let output = tamshy(&[&args[..], &["--out", out]].concat());
    assert!(output.status.success(), "render failed: {}", stderr(&output));
    let (_, _, pixels) = tamshy::render::read_png(&dir.join("frame_00001.png")).unwrap();
    assert!(common::solid_share(&pixels) > 0.002, "the bodies are drawn: {}", common::solid_share(&pixels));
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

/// ffmpeg's decoding of frame `index` of `video`, cropped to `width` × `height` (RGBA rows).
fn decoded_frame(video: &std::path::Path, index: usize, width: u32, height: u32) -> Vec<u8> {
    let select = format!("select=eq(n\\,{index}),format=rgba,crop={width}:{height}:0:0");
    let output = std::process::Command::new("ffmpeg")
        .args(["-v", "error", "-i"])
        .arg(video)
        .args(["-vf", &select, "-frames:v", "1", "-f", "rawvideo", "-pix_fmt", "rgba", "-"])
        .output()
        .expect("ffmpeg runs (.ci/run installs it where it is missing)");
    assert!(output.status.success(), "ffmpeg could not decode {}: {}", video.display(), stderr(&output));
    output.stdout
}

#[test]
fn render_encodes_the_frames_into_a_video_with_ffmpeg() {
    let dir = temp_dir("video");
    let video = dir.join("dam.mp4");
    // An odd size: yuv420p needs even sides, so the video is padded by one pixel each way.
    let args = ["render", "dam_break", "--particles", "800", "--time", "0.2", "--fps", "20", "--size", "321x181"];
    let (out, path) = (dir.to_str().unwrap(), video.to_str().unwrap());
    let output = tamshy(&[&args[..], &["--color", "speed", "--out", out, "--video", path]].concat());
    assert!(output.status.success(), "render failed: {}", stderr(&output));
    assert!(String::from_utf8_lossy(&output.stdout).contains(&format!("to {out} and {path}")));
    let probe = std::process::Command::new("ffprobe")
        .args(["-v", "error", "-count_frames", "-select_streams", "v:0"])
        .args(["-show_entries", "stream=codec_name,width,height,nb_read_frames,r_frame_rate", "-of", "csv=p=0"])
        .arg(&video)
        .output()
        .expect("ffprobe runs (it comes with ffmpeg)");
    assert_eq!(String::from_utf8_lossy(&probe.stdout).trim(), "h264,322,182,20/1,5", "{}", stderr(&probe));
    // Each frame of the video is the PNG of the same index, up to the lossy encoding, and
    // nearer to it than to the other frame's.
    let png = |index: usize| tamshy::render::read_png(&dir.join(format!("frame_{index:05}.png"))).unwrap().2;
    let mean = |a: &[u8], b: &[u8]| a.iter().zip(b).map(|(x, y)| x.abs_diff(*y) as f64).sum::<f64>() / a.len() as f64;
    for (index, other) in [(0, 4), (4, 0)] {
        let decoded = decoded_frame(&video, index, 321, 181);
        assert_eq!(decoded.len(), png(index).len());
        let (own, others) = (mean(&decoded, &png(index)), mean(&decoded, &png(other)));
        eprintln!("frame {index}: mean channel difference {own:.2} to its PNG, {others:.2} to frame {other}'s");
        assert!(own < 2.5, "frame {index} of the video differs from its PNG by {own:.2} per channel on average");
        assert!(own < 0.8 * others, "frame {index} of the video is not nearer its own PNG than frame {other}'s");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_video_without_ffmpeg_or_with_a_failing_one_is_refused_clearly() {
    let dir = temp_dir("no-ffmpeg");
    std::fs::create_dir_all(&dir).unwrap();
    let video = dir.join("v.mp4");
    let args = ["render", "hydrostatic", "--particles", "300", "--time", "0.05", "--size", "64x48", "--video"];
    let run_with_path = |path: &std::path::Path| {
        std::process::Command::new(env!("CARGO_BIN_EXE_tamshy"))
            .args(args)
            .arg(&video)
            .env("PATH", path)
            .output()
            .unwrap()
    };
    let missing = run_with_path(&dir);
    common::assert_clean_failure(&missing, &["--video", "needs ffmpeg, which is not on PATH", "--out"]);
    // An ffmpeg that refuses its input: its message is passed on.
    let fake = dir.join("ffmpeg");
    std::fs::write(&fake, "#!/bin/sh\necho 'Unknown encoder for this test' >&2\nexit 1\n").unwrap();
    std::fs::set_permissions(&fake, std::os::unix::fs::PermissionsExt::from_mode(0o755)).unwrap();
    let failing = run_with_path(&dir);
    common::assert_clean_failure(&failing, &["--video", "ffmpeg", "Unknown encoder for this test"]);
    common::assert_clean_failure(&tamshy(&[&args[..], &["novideo"]].concat()), &["--video", "extension"]);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn looks_that_a_render_cannot_show_are_noted_not_dropped_silently() {
    let dir = temp_dir("notes");
    let args = ["render", "hydrostatic", "--particles", "300", "--time", "0", "--size", "100x60", "--overlay"];
    let output =
        tamshy(&[&args[..], &["--view", "surface", "--color", "speed", "--out", dir.to_str().unwrap()]].concat());
    let err = stderr(&output);
    assert!(output.status.success(), "render failed: {err}");
    assert!(err.contains("--color speed |v| does not apply to the surface view"), "{err}");
    assert!(err.contains("--overlay draws nothing on frames smaller than 400x240, and --size is 100x60"), "{err}");
    let _ = std::fs::remove_dir_all(&dir);
}
