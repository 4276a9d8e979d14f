//! The commands the README and docs/*.md show still do what they show. Every `$ ringcenter ...`
//! line of a code block (fenced, or indented by four spaces) is run from a scratch directory
//! (arguments naming files of the repository are given their full path; files a command writes
//! land in the scratch directory), and must exit 0, or N where the line ends in `# exit N`.
//! The lines shown under it, up to a blank line or the next `$` line, must match its output
//! line by line, word by word: `...` stands for any number of lines, and wall-clock figures
//! (`wall time 0.120 s`, `20.5 s wall (585 cycles/min)`) are not compared. A doc may show
//! fewer lines than the command prints.
//!
//! New blocks are picked up by themselves; a command too slow for CI goes in [`SKIP`] with the
//! reason, and an entry that no longer matches a doc line fails the test.

use std::path::{Path, PathBuf};
use std::process::Command;

/// Commands not run, by their text after `$ `, with the reason.
const SKIP: &[(&str, &str)] = &[
    (
        "ringcenter batch --part thesis-part-1 --part thesis-part-2 --part thesis-part-3 --part thesis-part-4 --cycles 50",
        "200 cycles, about 20 s on 2 cores; the 2-cycle batches of tests/contracts.rs run the command",
    ),
    (STORE_DEMO[0], STORE_WHY),
    (STORE_DEMO[1], STORE_WHY),
    (STORE_DEMO[2], STORE_WHY),
    (
        "ringcenter serve --speed 20 --bind 127.0.0.1:7979",
        "a server runs until stopped; tests/serve.rs starts it on an ephemeral port and checks its startup line",
    ),
    ("ringcenter serve --speed 20 &", "a server runs until stopped; tests/serve.rs starts it on an ephemeral port and checks its startup line"),
    ("ringcenter serve --speed 5", "a server runs until stopped; tests/page.rs starts it and drives its page in headless Chromium"),
];

/// The README's results-store example reads the store its two shell loops build (45 cycles,
/// about 15 s), and prints ids and times of the day it ran; tests/store.rs runs these commands.
const STORE_DEMO: [&str; 3] =
    ["ringcenter history --db demo.sqlite --limit 4", "ringcenter export --db demo.sqlite --format dfq --limit 1", "ringcenter drift --db demo.sqlite"];
const STORE_WHY: &str = "reads the demo store the README's loops build (45 cycles); its ids and times are the clock's";

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..").canonicalize().unwrap()
}

/// A command shown in a doc: where, what, the exit code and output it shows.
#[derive(Debug)]
struct Shown {
    place: String,
    command: String,
    exit: i32,
    output: Vec<String>,
}

/// The `$ ringcenter` lines of one markdown text and the lines shown under them.
fn shown_commands(file: &str, text: &str) -> Vec<Shown> {
    let mut found: Vec<Shown> = Vec::new();
    let mut fenced = false;
    // The command whose output the following lines of the block are.
    let mut open: Option<usize> = None;
    for (i, raw) in text.lines().enumerate() {
        if raw.trim_start().starts_with("```") {
            fenced = !fenced;
            open = None;
            continue;
        }
        let in_block = fenced || raw.starts_with("    ");
        if !in_block || raw.trim().is_empty() {
            open = None;
            continue;
        }
        let line = if fenced { raw } else { &raw[4..] };
        if let Some(cmd) = line.trim_start().strip_prefix("$ ") {
            open = None;
            if cmd.starts_with("ringcenter ") || cmd == "ringcenter" {
                let (command, exit) = match cmd.split_once(" # exit ") {
                    Some((c, n)) => (c.trim().to_string(), n.trim().parse().unwrap_or_else(|_| panic!("{file}:{}: `# exit {n}`", i + 1))),
                    None => (cmd.trim().to_string(), 0),
                };
                found.push(Shown { place: format!("{file}:{}", i + 1), command, exit, output: Vec::new() });
                open = Some(found.len() - 1);
            }
        } else if let Some(k) = open {
            found[k].output.push(line.to_string());
        }
    }
    found
}

/// Words of a line, wall-clock figures replaced by `<wall>`.
fn words(line: &str) -> Vec<String> {
    let w: Vec<&str> = line.split_whitespace().collect();
    let bare = |s: &str| s.trim_matches(|c: char| "(),;".contains(c)).to_string();
    let is_number = |s: &str| bare(s).parse::<f64>().is_ok();
    (0..w.len())
        .map(|i| {
            let next = |k: usize| w.get(i + k).map_or(String::new(), |s| bare(s));
            let prev = |k: usize| if i >= k { bare(w[i - k]) } else { String::new() };
            let wall =
                is_number(w[i]) && ((next(1) == "s" && next(2) == "wall") || (prev(1) == "time" && prev(2) == "wall") || next(1).starts_with("cycles/min"));
            if wall {
                "<wall>".to_string()
            } else {
                w[i].to_string()
            }
        })
        .collect()
}

/// Whether `actual` shows the `shown` lines in order, `...` matching any run of lines.
fn matches(shown: &[String], actual: &[&str]) -> Result<(), String> {
    let mut a = 0;
    let mut gap = false;
    for s in shown {
        if s.trim() == "..." {
            gap = true;
            continue;
        }
        let want = words(s);
        loop {
            let Some(line) = actual.get(a) else {
                return Err(format!("the output has no line `{}`", s.trim()));
            };
            a += 1;
            if words(line) == want {
                break;
            }
            if !gap {
                return Err(format!("shown `{}`\n  printed `{}`", s.trim(), line.trim()));
            }
        }
        gap = false;
    }
    Ok(())
}

/// Splits a command line into words, with single and double quotes (no other shell syntax).
fn split(command: &str) -> Result<Vec<String>, String> {
    if command.contains(['|', '>', '<', '&', ';', '`', '$']) {
        return Err("the harness runs plain commands: no pipes, redirections or substitutions".into());
    }
    // `any`: the current word has begun (an empty quoted word counts).
    let (mut words, mut word, mut quote, mut any) = (Vec::new(), String::new(), None, false);
    for c in command.chars() {
        match quote {
            None if c == '\'' || c == '"' => {
                quote = Some(c);
                any = true;
            }
            Some(q) if c == q => quote = None,
            None if c.is_whitespace() => {
                if any {
                    words.push(std::mem::take(&mut word));
                }
                any = false;
            }
            _ => {
                word.push(c);
                any = true;
            }
        }
    }
    if quote.is_some() {
        return Err("an unclosed quote".into());
    }
    if any {
        words.push(word);
    }
    Ok(words)
}

#[test]
fn the_harness_reads_blocks_and_masks_the_wall_clock() {
    let text = "Text\n\n    $ ringcenter run # exit 1\n    centering x\n    wall time 0.120 s\n\n    not output\n```\n$ ringcenter fit a.csv\nkey: 1\n```\n$ ringcenter no\n";
    let found = shown_commands("t.md", text);
    assert_eq!(found.len(), 2, "{found:?}");
    assert_eq!((found[0].command.as_str(), found[0].exit, found[0].output.len()), ("ringcenter run", 1, 2));
    assert_eq!((found[1].command.as_str(), found[1].place.as_str(), found[1].output.clone()), ("ringcenter fit a.csv", "t.md:9", vec!["key: 1".to_string()]));
    assert_eq!(words("seed 1; 20.5 s wall (585 cycles/min)"), ["seed", "1;", "<wall>", "s", "wall", "<wall>", "cycles/min)"]);
    assert_eq!(words("(tolerance 2.5 um); wall time 0.120 s"), ["(tolerance", "2.5", "um);", "wall", "time", "<wall>", "s"]);
    let shown: Vec<String> = ["a 1", "...", "d 4"].iter().map(|s| s.to_string()).collect();
    assert!(matches(&shown, &["a  1", "b", "c", "d 4", "e"]).is_ok());
    assert!(matches(&shown, &["a 2", "d 4"]).is_err());
    assert_eq!(split("ringcenter fit 'a b.csv' --json").unwrap(), ["ringcenter", "fit", "a b.csv", "--json"]);
    assert!(split("ringcenter run | head").is_err());
}

#[test]
fn every_command_in_the_readme_and_docs_does_what_it_shows() {
    let root = repo();
    let mut files = vec![root.join("README.md")];
    let mut docs: Vec<PathBuf> =
        std::fs::read_dir(root.join("docs")).unwrap().map(|e| e.unwrap().path()).filter(|p| p.extension().is_some_and(|e| e == "md")).collect();
    docs.sort();
    files.extend(docs);
    let scratch = std::env::temp_dir().join(format!("ringcenter-docs-{}", std::process::id()));
    std::fs::create_dir_all(&scratch).unwrap();
    let mut failures = Vec::new();
    let mut skipped = Vec::new();
    let mut ran = 0;
    for file in &files {
        let name = file.strip_prefix(&root).unwrap().display().to_string();
        for shown in shown_commands(&name, &std::fs::read_to_string(file).unwrap()) {
            if let Some((_, why)) = SKIP.iter().find(|(c, _)| *c == shown.command) {
                assert!(!why.is_empty());
                skipped.push(shown.command.clone());
                continue;
            }
            let words = match split(&shown.command) {
                Ok(w) => w,
                Err(e) => {
                    failures.push(format!("{}: `{}`: {e}", shown.place, shown.command));
                    continue;
                }
            };
            // Arguments naming a file of the repository get its full path.
            let args: Vec<String> =
                words[1..].iter().map(|w| if !w.starts_with('-') && root.join(w).exists() { root.join(w).display().to_string() } else { w.clone() }).collect();
            let out = Command::new(env!("CARGO_BIN_EXE_ringcenter")).args(&args).current_dir(&scratch).output().unwrap();
            ran += 1;
            let stdout = String::from_utf8_lossy(&out.stdout);
            if out.status.code() != Some(shown.exit) {
                failures.push(format!(
                    "{}: `{}` exited {:?}, the doc says {}: {}",
                    shown.place,
                    shown.command,
                    out.status.code(),
                    shown.exit,
                    String::from_utf8_lossy(&out.stderr).trim()
                ));
                continue;
            }
            let lines: Vec<&str> = stdout.lines().collect();
            if let Err(e) = matches(&shown.output, &lines) {
                failures.push(format!("{}: `{}`: {e}", shown.place, shown.command));
            }
        }
    }
    std::fs::remove_dir_all(&scratch).ok();
    for (command, _) in SKIP {
        assert!(skipped.iter().any(|s| s == command), "SKIP entry `{command}` matches no doc line: remove it");
    }
    assert!(ran >= 5, "only {ran} commands found in the docs");
    assert!(failures.is_empty(), "{} doc command(s) do not do what the docs show:\n{}", failures.len(), failures.join("\n"));
}
