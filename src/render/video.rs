//! `tamshy render --video FILE`: the frames piped to ffmpeg as they are drawn, encoded into one
//! video. ffmpeg reads raw RGBA frames of the render's size from its standard input at the
//! render's `--fps` (so one simulated second plays as one second) and picks the container from
//! the file's extension (`.mp4`: H.264 where ffmpeg has libx264). The pixels go out as yuv420p,
//! which every player reads; that format needs even sides, so an odd width or height is padded by
//! one row or column of black. ffmpeg is a program the user installs, not a dependency: without
//! it `--video` is refused before anything is simulated, and ffmpeg's own message is passed on
//! when it fails.

use anyhow::{anyhow, bail, Context, Result};
use std::io::{Read, Write};
use std::path::{Path, PathBuf};
use std::process::{Child, ChildStdin, Command, Stdio};
use std::thread::JoinHandle;

use super::FrameSize;

/// The program run (looked up on PATH).
pub const FFMPEG: &str = "ffmpeg";

/// An ffmpeg process encoding the frames written to it into one file.
pub struct VideoEncoder {
    path: PathBuf,
    child: Child,
    stdin: Option<ChildStdin>,
    /// ffmpeg's standard error, drained while it runs so that it can never block on it.
    messages: Option<JoinHandle<String>>,
    frame_bytes: usize,
}

/// ffmpeg's arguments for raw RGBA frames of `size` at `fps` into `path`.
pub fn ffmpeg_arguments(path: &Path, size: FrameSize, fps: f64) -> Vec<String> {
    let mut arguments: Vec<String> = ["-hide_banner", "-loglevel", "error", "-nostdin", "-y"]
        .into_iter()
        .chain(["-f", "rawvideo", "-pix_fmt", "rgba"])
        .map(str::to_owned)
        .collect();
    arguments.extend(["-s".to_owned(), size.to_string(), "-r".to_owned(), format!("{fps}")]);
    arguments.extend(["-i", "-", "-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2", "-pix_fmt", "yuv420p"].map(str::to_owned));
    arguments.push(path.display().to_string());
    arguments
}

impl VideoEncoder {
    /// Starts ffmpeg writing `path` (given with `--video`) from frames of `size` at `fps`.
    pub fn start(path: &Path, size: FrameSize, fps: f64) -> Result<Self> {
        crate::output::check_file(path, "--video")?;
        check_extension(path)?;
        let mut child = Command::new(FFMPEG)
            .args(ffmpeg_arguments(path, size, fps))
            .stdin(Stdio::piped())
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .map_err(|e| match e.kind() {
                std::io::ErrorKind::NotFound => anyhow!(
                    "--video {}: it needs ffmpeg, which is not on PATH; install it (Debian and Ubuntu: \
                     apt install ffmpeg) or write PNG frames with --out",
                    path.display()
                ),
                _ => anyhow!("--video {}: could not start ffmpeg: {e}", path.display()),
            })?;
        let mut stderr = child.stderr.take().expect("stderr is piped");
        let messages = std::thread::spawn(move || {
            let mut text = String::new();
            let _ = stderr.read_to_string(&mut text);
            text
        });
        let stdin = child.stdin.take();
        let frame_bytes = 4 * size.width as usize * size.height as usize;
        Ok(Self { path: path.to_owned(), child, stdin, messages: Some(messages), frame_bytes })
    }

    /// Hands one frame (tightly packed RGBA8 rows, top first) to ffmpeg.
    pub fn write(&mut self, rgba: &[u8]) -> Result<()> {
        assert_eq!(rgba.len(), self.frame_bytes, "a frame of the size the video was started with");
        let stdin = self.stdin.as_mut().expect("frames are written before finish");
        if stdin.write_all(rgba).is_err() {
            // ffmpeg stopped reading: it exited, and says why.
            return Err(self.failure("stopped taking frames"));
        }
        Ok(())
    }

    /// Closes ffmpeg's input and waits for it to write the file.
    pub fn finish(mut self) -> Result<()> {
        drop(self.stdin.take());
        let status =
            self.child.wait().with_context(|| format!("waiting for ffmpeg to write {}", self.path.display()))?;
        if !status.success() {
            return Err(self.failure(&format!("failed ({status})")));
        }
        Ok(())
    }

    fn failure(&mut self, what: &str) -> anyhow::Error {
        drop(self.stdin.take());
        let _ = self.child.wait();
        let messages = self.messages.take().and_then(|m| m.join().ok()).unwrap_or_default();
        let tail: Vec<&str> = messages.lines().rev().take(6).collect::<Vec<_>>().into_iter().rev().collect();
        anyhow!("--video {}: ffmpeg {what}:\n  {}", self.path.display(), tail.join("\n  "))
    }
}

/// A render that stops before `finish` (an error while building its World, say) still closes
/// ffmpeg's input and waits for it, so no ffmpeg outlives the command.
impl Drop for VideoEncoder {
    fn drop(&mut self) {
        drop(self.stdin.take());
        let _ = self.child.wait();
    }
}

/// Refuses a `--video` path without the extension ffmpeg tells the container from.
fn check_extension(path: &Path) -> Result<()> {
    match path.extension().and_then(|e| e.to_str()) {
        Some(_) => Ok(()),
        None => bail!(
            "--video {}: give the file an extension (.mp4, .mkv, .webm) so ffmpeg knows the format",
            path.display()
        ),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_arguments_describe_the_frames() {
        let arguments = ffmpeg_arguments(Path::new("out/dam.mp4"), FrameSize { width: 641, height: 360 }, 30.0);
        let joined = arguments.join(" ");
        assert!(joined.contains("-f rawvideo -pix_fmt rgba -s 641x360 -r 30 -i -"), "{joined}");
        assert!(joined.ends_with("-pix_fmt yuv420p out/dam.mp4"), "{joined}");
        assert!(check_extension(Path::new("video")).is_err());
        assert!(check_extension(Path::new("video.mkv")).is_ok());
    }
}
