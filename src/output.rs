//! Where commands write, checked before any work: a file path must not be a directory and its
//! directory must exist; an output directory is created, must not be a file, and the numbered
//! files an earlier run left in it (frames, exports) are either replaced on `--overwrite` or make
//! the command refuse, so a video glob never picks up a stale frame from a longer run.

use anyhow::{bail, Context, Result};
use std::path::Path;

/// Checks that `path` (given with the option `flag`, e.g. `--stats`) can be written as a file,
/// without creating it.
pub fn check_file(path: &Path, flag: &str) -> Result<()> {
    let shown = path.display();
    if path.is_dir() {
        bail!("{flag} {shown}: is a directory; give the path of a file to write");
    }
    let parent = path.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
    if !parent.is_dir() {
        bail!("{flag} {shown}: the directory {} does not exist", parent.display());
    }
    if let Ok(metadata) = std::fs::metadata(path) {
        if metadata.permissions().readonly() {
            bail!("{flag} {shown}: the file exists and is read-only");
        }
    }
    Ok(())
}

/// Files of a numbered series a command writes into a directory: `prefix`, then exactly
/// `digits` digits, then one of `extensions` (e.g. `frame_`, 5, `["png"]`), and the unnumbered
/// `companions` written with them (an index of the series).
#[derive(Clone, Copy, Debug)]
pub struct NumberedFiles {
    pub prefix: &'static str,
    pub digits: usize,
    pub extensions: &'static [&'static str],
    pub companions: &'static [&'static str],
}

impl NumberedFiles {
    /// Whether `name` is a file of this series.
    pub fn matches(&self, name: &str) -> bool {
        if self.companions.contains(&name) {
            return true;
        }
        let Some(rest) = name.strip_prefix(self.prefix) else { return false };
        let Some((number, extension)) = rest.split_once('.') else { return false };
        number.len() == self.digits
            && number.bytes().all(|b| b.is_ascii_digit())
            && self.extensions.contains(&extension)
    }

    /// The series' files in `dir`, sorted by name.
    fn in_directory(&self, dir: &Path) -> Result<Vec<std::path::PathBuf>> {
        let mut found = Vec::new();
        for entry in std::fs::read_dir(dir).with_context(|| format!("cannot list {}", dir.display()))? {
            let entry = entry?;
            if entry.file_type()?.is_file() && entry.file_name().to_str().is_some_and(|name| self.matches(name)) {
                found.push(entry.path());
            }
        }
        found.sort();
        Ok(found)
    }
}

/// Makes `dir` (given with `flag`, e.g. `--out`) ready for a series of `files`: created if
/// missing, refused if it is a file. Files of the series already there are removed when
/// `overwrite` is set, and refused otherwise, naming how many and the first and last.
pub fn prepare_directory(dir: &Path, flag: &str, files: Option<NumberedFiles>, overwrite: bool) -> Result<()> {
    let shown = dir.display();
    if dir.exists() && !dir.is_dir() {
        bail!("{flag} {shown}: exists and is a file, not a directory; give a directory to write into");
    }
    std::fs::create_dir_all(dir).with_context(|| format!("{flag} {shown}: cannot create the directory"))?;
    let Some(files) = files else { return Ok(()) };
    let stale = files.in_directory(dir)?;
    let (Some(first), Some(last)) = (stale.first(), stale.last()) else { return Ok(()) };
    if !overwrite {
        let name = |p: &Path| p.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
        let (which, them) =
            if stale.len() == 1 { (name(first), "it") } else { (format!("{} .. {}", name(first), name(last)), "them") };
        bail!(
            "{flag} {shown}: already holds {} of an earlier run ({which}); pass --overwrite to replace \
             {them}, or choose an empty directory",
            crate::show::count(stale.len() as u64, "file"),
        );
    }
    for path in &stale {
        std::fs::remove_file(path).with_context(|| format!("--overwrite: cannot remove {}", path.display()))?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    const FRAMES: NumberedFiles =
        NumberedFiles { prefix: "frame_", digits: 5, extensions: &["png"], companions: &["index.txt"] };

    #[test]
    fn only_the_series_own_names_match() {
        assert!(FRAMES.matches("frame_00012.png") && FRAMES.matches("index.txt"));
        for other in [
            "index.txt.bak",
            "frame_0012.png",
            "frame_00012.jpg",
            "frame_00012.png.bak",
            "frame_0001a.png",
            "notes.txt",
        ] {
            assert!(!FRAMES.matches(other), "{other}");
        }
    }

    #[test]
    fn stale_files_are_refused_or_replaced_and_others_kept() {
        let dir = std::env::temp_dir().join(format!("tamshy-output-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        for name in ["frame_00000.png", "frame_00007.png", "notes.txt"] {
            std::fs::write(dir.join(name), b"x").unwrap();
        }
        let message = prepare_directory(&dir, "--out", Some(FRAMES), false).unwrap_err().to_string();
        assert!(message.contains("2 files") && message.contains("frame_00007.png") && message.contains("--overwrite"));
        prepare_directory(&dir, "--out", Some(FRAMES), true).unwrap();
        assert!(!dir.join("frame_00007.png").exists() && dir.join("notes.txt").exists());
        let file = dir.join("notes.txt");
        assert!(prepare_directory(&file, "--out", None, false).unwrap_err().to_string().contains("not a directory"));
        assert!(check_file(&dir, "--json").unwrap_err().to_string().contains("is a directory"));
        assert!(check_file(&dir.join("missing/x.json"), "--json").unwrap_err().to_string().contains("does not exist"));
        check_file(&dir.join("new.json"), "--json").unwrap();
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
