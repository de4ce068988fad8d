//! The README's example outputs come from the binary, so they cannot go stale. Every fenced block
//! of README.md whose first line is `$ tamshy ...` is an example: the command is run from the crate
//! directory and its standard output compared with the rest of the block, line by line and token by
//! token (whitespace-separated, so column widths do not matter). Numbers agree within 2 % (with an
//! absolute floor of 1e-5 for values near 0); what depends on the machine or the wall clock is
//! masked: the adapter's description (`name (Backend, Type, driver)`), a number before `s wall` or
//! `particle-steps/s`, and the N of `in N s`. A README with no example, an example the README must
//! keep (`REQUIRED`) gone missing, an example without output, a stray `$ tamshy` line outside a
//! block's first line, or a command that fails is a failure.
//!
//! After an intended change of the output, rewrite the blocks that differ from the actual output
//! (it prints what changed) and review the diff:
//!
//! ```sh
//! TAMSHY_UPDATE_README=1 cargo test --release --test readme
//! ```

use std::path::{Path, PathBuf};
use std::process::Command;

/// Relative tolerance of a number.
const RELATIVE_TOLERANCE: f64 = 0.02;
/// Absolute tolerance, for numbers near 0 (round-off-sized density errors, for one).
const ABSOLUTE_TOLERANCE: f64 = 1e-5;
/// Examples the README must keep: removing or mangling one fails the test instead of silently
/// testing less.
const REQUIRED: &[&str] = &["tamshy run hydrostatic --steps 30"];
/// What a masked token reads as, in both the expected and the actual output.
const MASK: &str = "<masked>";
/// Backends as `describe_adapter` spells them (`{:?}` of `wgpu::Backend`).
const BACKENDS: &[&str] = &["Vulkan", "Gl", "Metal", "Dx12", "BrowserWebGpu", "Noop"];

fn readme_path() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("README.md")
}

fn update_requested() -> bool {
    std::env::var_os("TAMSHY_UPDATE_README").is_some_and(|v| !v.is_empty() && v != "0")
}

/// One example: the `$ tamshy ...` line and the output lines after it, up to the closing fence.
#[derive(Debug)]
struct Example {
    /// 0-based index of the `$ tamshy ...` line.
    command_line: usize,
    /// 0-based index of the closing fence.
    fence_end: usize,
    /// The command as written, without `$ `.
    command: String,
    /// The arguments after `tamshy`.
    args: Vec<String>,
    /// The output lines the block shows.
    expected: Vec<String>,
}

/// The opening fence of a fenced code block (up to 3 spaces of indent, then 3 or more backticks or
/// tildes): its character and length.
fn opening_fence(line: &str) -> Option<(char, usize)> {
    let indent = line.len() - line.trim_start_matches(' ').len();
    if indent > 3 {
        return None;
    }
    let rest = &line[indent..];
    let c = rest.chars().next()?;
    if c != '`' && c != '~' {
        return None;
    }
    let n = rest.chars().take_while(|&x| x == c).count();
    (n >= 3).then_some((c, n))
}

fn closes(line: &str, (c, n): (char, usize)) -> bool {
    let t = line.trim();
    t.len() >= n && t.chars().all(|x| x == c) && line.len() - line.trim_start_matches(' ').len() <= 3
}

/// Every example of `text`, in order; an error for an unclosed block, a stray `$ tamshy` line or
/// a second command in one block.
fn examples(text: &str) -> Result<Vec<Example>, String> {
    let lines: Vec<&str> = text.lines().collect();
    let mut found = Vec::new();
    let mut i = 0;
    while i < lines.len() {
        let Some(fence) = opening_fence(lines[i]) else {
            if lines[i].trim_start().starts_with("$ tamshy") {
                return Err(format!(
                    "README.md:{}: `{}` is not the first line of a fenced block, so it is not tested",
                    i + 1,
                    lines[i].trim()
                ));
            }
            i += 1;
            continue;
        };
        let end = (i + 1..lines.len())
            .find(|&j| closes(lines[j], fence))
            .ok_or_else(|| format!("README.md:{}: code block never closed", i + 1))?;
        let is_example = i + 1 < end && lines[i + 1].trim_start().starts_with("$ tamshy");
        for (j, line) in lines.iter().enumerate().take(end).skip(i + 2) {
            let later = line.trim_start();
            if later.starts_with("$ tamshy") || (is_example && later.starts_with("$ ")) {
                return Err(format!("README.md:{}: one command per example block, on the block's first line", j + 1));
            }
        }
        if i + 1 < end {
            if let Some(command) = lines[i + 1].trim().strip_prefix("$ ") {
                let words: Vec<&str> = command.split_whitespace().collect();
                if words.first() == Some(&"tamshy") {
                    if command.contains(['"', '\'', '\\', '|', '>', '<', '&', ';', '$', '`']) {
                        return Err(format!(
                            "README.md:{}: an example is plain words after `tamshy` (no quotes, pipes, \
                             redirections or variables): `{command}`",
                            i + 2
                        ));
                    }
                    found.push(Example {
                        command_line: i + 1,
                        fence_end: end,
                        command: words.join(" "),
                        args: words[1..].iter().map(|w| w.to_string()).collect(),
                        expected: lines[i + 2..end].iter().map(|l| l.trim_end().to_string()).collect(),
                    });
                }
            }
        }
        i = end + 1;
    }
    Ok(found)
}

/// Runs an example's command from the crate directory; its standard output, lines trimmed at the
/// end, trailing empty lines dropped.
fn run(example: &Example) -> Vec<String> {
    let output = Command::new(env!("CARGO_BIN_EXE_tamshy"))
        .args(&example.args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("the tamshy binary runs");
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(
        output.status.success(),
        "README.md:{}: `{}` failed ({}):\n{stderr}",
        example.command_line + 1,
        example.command,
        output.status
    );
    let stdout = String::from_utf8(output.stdout).expect("the output is UTF-8");
    let mut lines: Vec<String> = stdout.lines().map(|l| l.trim_end().to_string()).collect();
    while lines.last().is_some_and(|l| l.is_empty()) {
        lines.pop();
    }
    assert!(
        !lines.is_empty(),
        "README.md:{}: `{}` printed nothing on stdout; stderr:\n{stderr}",
        example.command_line + 1,
        example.command
    );
    assert!(
        lines.iter().all(|l| opening_fence(l).is_none()),
        "`{}` printed a line that would close the README's block",
        example.command
    );
    lines
}

/// `line` with every adapter description replaced by `MASK`. A description ends with
/// `(Backend, Type[, driver])`; it starts after the last ` on ` before that (the runner's and
/// the suites' headers), else after `] ` (the adapter list), else after `: `, else at the line's
/// start.
fn mask_adapters(line: &str) -> String {
    let mut out = String::new();
    let mut rest = line;
    loop {
        let marker = BACKENDS
            .iter()
            .filter_map(|b| rest.find(&format!("({b}, ")).or_else(|| rest.find(&format!("({b})"))))
            .min();
        let Some(open) = marker else {
            out.push_str(rest);
            return out;
        };
        let mut depth = 0usize;
        let mut end = rest.len();
        for (k, c) in rest[open..].char_indices() {
            match c {
                '(' => depth += 1,
                ')' => {
                    depth -= 1;
                    if depth == 0 {
                        end = open + k + 1;
                        break;
                    }
                }
                _ => {}
            }
        }
        let before = &rest[..open];
        let start = before
            .rfind(" on ")
            .map(|k| k + 4)
            .or_else(|| before.find("] ").map(|k| k + 2))
            .or_else(|| before.rfind(": ").map(|k| k + 2))
            .unwrap_or(0);
        out.push_str(&rest[..start]);
        out.push_str(MASK);
        rest = &rest[end..];
    }
}

/// Characters that may surround a number in a token: `(0.5`, `30,`, `12%`.
const NUMBER_PREFIX: &[char] = &['(', '['];
const NUMBER_SUFFIX: &[char] = &[',', ';', ':', ')', ']', '%'];

/// A token as prefix, number, suffix, if its middle is a number.
fn number(token: &str) -> Option<(&str, f64, &str)> {
    let core = token.trim_start_matches(NUMBER_PREFIX).trim_end_matches(NUMBER_SUFFIX);
    let starts = core.chars().next().is_some_and(|c| c.is_ascii_digit() || "+-.".contains(c));
    if !starts || !core.chars().any(|c| c.is_ascii_digit()) {
        return None;
    }
    let value: f64 = core.parse().ok()?;
    let start = token.len() - token.trim_start_matches(NUMBER_PREFIX).len();
    Some((&token[..start], value, &token[start + core.len()..]))
}

/// The tokens of a line, machine- and clock-dependent ones masked.
fn tokens(line: &str) -> Vec<String> {
    let words: Vec<String> = mask_adapters(line).split_whitespace().map(str::to_string).collect();
    let bare = |k: usize| words.get(k).map(|w| w.trim_end_matches(NUMBER_SUFFIX));
    (0..words.len())
        .map(|k| {
            let wall = bare(k + 1) == Some("s") && bare(k + 2) == Some("wall");
            let rate = bare(k + 1) == Some("particle-steps/s");
            let elapsed = k > 0 && words[k - 1] == "in" && bare(k + 1) == Some("s");
            if number(&words[k]).is_some() && (wall || rate || elapsed) {
                MASK.to_string()
            } else {
                words[k].clone()
            }
        })
        .collect()
}

fn same_token(expected: &str, actual: &str) -> bool {
    if expected == actual {
        return true;
    }
    match (number(expected), number(actual)) {
        (Some((p, a, s)), Some((q, b, t))) if p == q && s == t => {
            (a - b).abs() <= (RELATIVE_TOLERANCE * a.abs().max(b.abs())).max(ABSOLUTE_TOLERANCE)
        }
        _ => false,
    }
}

/// Where the output differs from the block, one line each (none if they agree).
fn differences(expected: &[String], actual: &[String]) -> Vec<String> {
    let mut out = Vec::new();
    if expected.len() != actual.len() {
        out.push(format!("{} lines in the README, {} printed", expected.len(), actual.len()));
    }
    for (k, (e, a)) in expected.iter().zip(actual).enumerate() {
        let (te, ta) = (tokens(e), tokens(a));
        let bad = te.len() != ta.len() || te.iter().zip(&ta).any(|(x, y)| !same_token(x, y));
        if bad {
            let which = te
                .iter()
                .zip(&ta)
                .find(|(x, y)| !same_token(x, y))
                .map(|(x, y)| format!(" (`{x}` vs `{y}`)"))
                .unwrap_or_else(|| format!(" ({} tokens vs {})", te.len(), ta.len()));
            out.push(format!("output line {}{which}:\n  README:  {e}\n  printed: {a}", k + 1));
        }
    }
    out
}

fn check_required(found: &[Example]) {
    assert!(!found.is_empty(), "README.md has no example block (a fenced block starting with `$ tamshy ...`)");
    for required in REQUIRED {
        assert!(
            found.iter().any(|e| e.command == *required),
            "README.md lacks the example `{required}` (a fenced block whose first line is `$ {required}`); \
             the examples found: {:?}",
            found.iter().map(|e| &e.command).collect::<Vec<_>>()
        );
    }
}

#[test]
fn readme_examples_print_what_the_readme_shows() {
    let path = readme_path();
    let text = std::fs::read_to_string(&path).expect("README.md is readable");
    let found = examples(&text).unwrap_or_else(|e| panic!("{e}"));
    check_required(&found);

    let update = update_requested();
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    let mut failures = Vec::new();
    let mut changed = 0;
    // Back to front, so that rewriting a block leaves the earlier blocks' line numbers alone.
    for example in found.iter().rev() {
        let actual = run(example);
        eprintln!("README.md:{}: `{}`: {} lines", example.command_line + 1, example.command, actual.len());
        if update {
            if example.expected.is_empty() || !differences(&example.expected, &actual).is_empty() {
                changed += 1;
                println!("README.md:{}: `{}`:", example.command_line + 1, example.command);
                for line in &example.expected {
                    println!("- {line}");
                }
                for line in &actual {
                    println!("+ {line}");
                }
                lines.splice(example.command_line + 1..example.fence_end, actual);
            }
            continue;
        }
        if example.expected.is_empty() {
            failures.push(format!(
                "README.md:{}: `{}` shows no output (fill it with TAMSHY_UPDATE_README=1)",
                example.command_line + 1,
                example.command
            ));
            continue;
        }
        let diff = differences(&example.expected, &actual);
        if !diff.is_empty() {
            failures.push(format!(
                "README.md:{}: `{}` prints something else:\n{}\nactual output:\n{}",
                example.command_line + 1,
                example.command,
                diff.join("\n"),
                actual.join("\n")
            ));
        }
    }
    if update {
        if changed > 0 {
            let mut new_text = lines.join("\n");
            if text.ends_with('\n') {
                new_text.push('\n');
            }
            std::fs::write(&path, new_text).expect("README.md is writable");
            println!("rewrote {changed} of {} example blocks in {}", found.len(), path.display());
        } else {
            println!("all {} example blocks already match", found.len());
        }
        // What was written is what the test checks from now on.
        let rewritten = std::fs::read_to_string(&path).unwrap();
        check_required(&examples(&rewritten).unwrap_or_else(|e| panic!("{e}")));
        return;
    }
    failures.reverse();
    assert!(
        failures.is_empty(),
        "{} of {} README examples are stale; if the change is intended, run \
         `TAMSHY_UPDATE_README=1 cargo test --release --test readme` and review the diff:\n\n{}",
        failures.len(),
        found.len(),
        failures.join("\n\n")
    );
}

#[test]
fn examples_are_found_only_as_a_block_s_first_line() {
    let text = "intro\n\n```\n$ tamshy run hydrostatic --steps 30\nline one\n  line two  \n```\n\n\
                ```sh\ntamshy run drop\n```\n\n````\n$ tamshy adapters\n````\n";
    let found = examples(text).unwrap();
    assert_eq!(found.len(), 2);
    assert_eq!(found[0].command, "tamshy run hydrostatic --steps 30");
    assert_eq!(found[0].args, ["run", "hydrostatic", "--steps", "30"]);
    assert_eq!(found[0].expected, ["line one", "  line two"]);
    assert_eq!((found[0].command_line, found[0].fence_end), (3, 6));
    assert!(found[1].expected.is_empty());

    assert!(examples("text\n$ tamshy run\n").unwrap_err().contains("not the first line"));
    assert!(examples("```\n$ tamshy run\n").unwrap_err().contains("never closed"));
    assert!(examples("```\n$ tamshy run\nout\n$ tamshy adapters\n```\n").unwrap_err().contains("one command"));
    assert!(examples("```\n# a comment\n$ tamshy run\n```\n").unwrap_err().contains("first line"));
    assert!(examples("```\n$ tamshy run --stats \"a b\"\n```\n").unwrap_err().contains("plain words"));
    assert!(examples("no blocks at all\n").unwrap().is_empty());
}

#[test]
fn adapters_and_wall_clock_figures_are_masked() {
    let lavapipe = "Hydrostatic tank: 2304 particles, h = 0.0500 m, SESPH k = 1000, muller kernel on llvmpipe \
                    (LLVM 15.0.6, 256 bits) (Vulkan, Cpu, Mesa 22.3.6 (LLVM 15.0.6))";
    let other = "Hydrostatic tank: 2304 particles, h = 0.0500 m, SESPH k = 1000, muller kernel on NVIDIA H100 \
                 (Vulkan, DiscreteGpu, 570.1)";
    assert_eq!(tokens(lavapipe), tokens(other));
    assert_eq!(tokens(lavapipe).last().unwrap(), MASK);
    assert_eq!(
        mask_adapters("[1] llvmpipe (LLVM 15.0.6, 256 bits) (Gl, Cpu, 4.5 (Core Profile) Mesa 22.3.6)"),
        format!("[1] {MASK}")
    );
    assert_eq!(mask_adapters("adapter: Some GPU (Metal, IntegratedGpu) and more"), format!("adapter: {MASK} and more"));
    assert_eq!(mask_adapters("no adapter here (Vulkanish, 3)"), "no adapter here (Vulkanish, 3)");

    let a = "done: 0.0142 s simulated in 30 steps, 0.35 s wall, 1.979e5 particle-steps/s";
    let b = "done: 0.0142 s simulated in 30 steps, 4.10 s wall, 2.5e3 particle-steps/s";
    assert!(differences(&[a.into()], &[b.into()]).is_empty());
    assert_eq!(tokens("rendered in 12.5 s"), ["rendered", "in", MASK, "s"]);
    // Not wall-clock: the step count after `in`, the simulated time.
    let c = "done: 0.0142 s simulated in 31 steps, 0.35 s wall, 1.979e5 particle-steps/s";
    assert!(!differences(&[a.into()], &[c.into()]).is_empty());
    let d = "done: 0.0242 s simulated in 30 steps, 0.35 s wall, 1.979e5 particle-steps/s";
    assert!(!differences(&[a.into()], &[d.into()]).is_empty());
}

#[test]
fn numbers_agree_within_the_tolerance_and_words_exactly() {
    assert!(same_token("-8.541e-2", "-8.600e-2"));
    assert!(!same_token("-8.541e-2", "-1.160e-2"));
    assert!(same_token("1.192e-6", "3.934e-6"), "near 0 the absolute floor applies");
    assert!(!same_token("1.192e-4", "3.934e-4"));
    assert!(same_token("0.0000e0", "0.000e0"));
    assert!(same_token("1000,", "1010,"));
    assert!(!same_token("1000,", "1000"), "the punctuation around a number must match");
    assert!(!same_token("100", "-100"));
    assert!(!same_token("nan", "inf"), "words are not numbers");
    assert!(!same_token("muller", "wendland_c2"));
    assert!(same_token("(0.5", "(0.501"));
    let expected = ["a 1.0".to_string(), "b 2.0".to_string()];
    assert_eq!(differences(&expected, &expected[..1]).len(), 1, "a missing line is a difference");
    assert_eq!(differences(&expected, &["a 1.0 x".into(), "b 2.0".into()]).len(), 1, "so is an extra token");
}
