//! The README stays a page a newcomer reads (issue 21): at most 250 lines, a Quick start of
//! exactly the two commands, the fmpy example where the package's test finds it, and every
//! relative link of the README and of `docs/*.md` pointing at a file that exists. Every guide
//! in `docs/` is listed in the index `docs/README.md`, so none is unreachable.

use std::path::{Path, PathBuf};

/// The most lines the README may have.
const README_MAX_LINES: usize = 250;

/// The Quick start's commands, in order: the main job and the tests.
const QUICK_START: [&str; 2] = ["scripts/run-experiments", "scripts/run-tests"];

/// The line that marks the README's fmpy example for the installed-package test.
const FMPY_MARKER: &str = "<!-- fmpy-example -->";

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn read(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// The README and every Markdown page of `docs/`, sorted.
fn pages() -> Vec<PathBuf> {
    let mut pages: Vec<PathBuf> = std::fs::read_dir(root().join("docs"))
        .expect("docs/")
        .map(|entry| entry.expect("docs/ entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "md"))
        .collect();
    pages.sort();
    pages.insert(0, root().join("README.md"));
    pages
}

/// The lines outside fenced code blocks, with their 1-based numbers.
fn prose_lines(text: &str) -> Vec<(usize, &str)> {
    let mut in_fence = false;
    let mut lines = Vec::new();
    for (i, line) in text.lines().enumerate() {
        if line.trim_start().starts_with("```") {
            in_fence = !in_fence;
        } else if !in_fence {
            lines.push((i + 1, line));
        }
    }
    lines
}

/// A line without its code spans: `` `q[i](t)` `` is code, not a link.
fn without_code_spans(line: &str) -> String {
    line.split('`')
        .enumerate()
        .filter(|(i, _)| i % 2 == 0)
        .map(|(_, part)| part)
        .collect()
}

/// The targets of the inline links and images `[text](target)` of a page, with their lines.
fn links(text: &str) -> Vec<(usize, String)> {
    let mut found = Vec::new();
    for (number, line) in prose_lines(text) {
        let line = without_code_spans(line);
        let mut rest = line.as_str();
        while let Some(at) = rest.find("](") {
            let after = &rest[at + 2..];
            let Some(end) = after.find(')') else { break };
            found.push((number, after[..end].trim().to_string()));
            rest = &after[end + 1..];
        }
    }
    found
}

/// A link to elsewhere (a URL, a mail address) or to a place in the same page: not a file.
fn is_external_or_anchor(target: &str) -> bool {
    target.starts_with('#') || target.contains("://") || target.starts_with("mailto:")
}

/// The links of `text` (a page in directory `dir`) whose file does not exist, as messages.
fn broken_links(page: &str, dir: &Path, text: &str) -> Vec<String> {
    links(text)
        .into_iter()
        .filter(|(_, target)| !is_external_or_anchor(target))
        .filter_map(|(line, target)| {
            let file = target.split('#').next().unwrap_or_default();
            let resolved = dir.join(file);
            (file.is_empty() || !resolved.exists()).then(|| {
                format!(
                    "{page}:{line}: ({target}) -> {} does not exist",
                    resolved.display()
                )
            })
        })
        .collect()
}

#[test]
fn the_readme_is_short() {
    let readme = read(&root().join("README.md"));
    let lines = readme.lines().count();
    assert!(
        lines <= README_MAX_LINES,
        "README.md has {lines} lines, at most {README_MAX_LINES}: move reference material to docs/"
    );
}

#[test]
fn the_quick_start_is_exactly_the_two_commands() {
    let readme = read(&root().join("README.md"));
    let section = readme
        .split("\n## ")
        .find(|s| s.starts_with("Quick start\n"))
        .expect("README.md has no '## Quick start' section");
    let block = section
        .split("```sh\n")
        .nth(1)
        .and_then(|rest| rest.split("```").next())
        .expect("the Quick start has no ```sh block");
    let commands: Vec<&str> = block
        .lines()
        .map(|l| l.split('#').next().unwrap_or_default().trim())
        .filter(|l| !l.is_empty())
        .collect();
    assert_eq!(commands, QUICK_START, "the Quick start's commands");
    for command in QUICK_START {
        let script = root().join(command);
        assert!(script.is_file(), "{command} does not exist");
        #[cfg(unix)]
        {
            use std::os::unix::fs::PermissionsExt;
            let mode = std::fs::metadata(&script)
                .expect(command)
                .permissions()
                .mode();
            assert!(mode & 0o111 != 0, "{command} is not executable");
        }
    }
}

#[test]
fn the_fmpy_example_is_marked_for_its_test() {
    let readme = read(&root().join("README.md"));
    let lines: Vec<&str> = readme.lines().collect();
    let at = lines
        .iter()
        .position(|l| *l == FMPY_MARKER)
        .unwrap_or_else(|| panic!("README.md has no line {FMPY_MARKER}"));
    assert_eq!(
        lines.get(at + 1).copied(),
        Some("```python"),
        "the line after {FMPY_MARKER} must open a ```python block"
    );
    let code: Vec<&str> = lines[at + 2..]
        .iter()
        .take_while(|l| !l.starts_with("```"))
        .copied()
        .collect();
    assert!(
        code.iter().any(|l| l.contains("fmpy.simulate_fmu(")),
        "the fmpy example calls fmpy.simulate_fmu"
    );
    assert!(
        code.iter().any(|l| l.contains("dist/MotionSystem.fmu")),
        "the fmpy example runs dist/MotionSystem.fmu"
    );
}

#[test]
fn every_relative_link_resolves() {
    let mut broken = Vec::new();
    let mut checked = 0;
    for page in pages() {
        let text = read(&page);
        let name = page
            .strip_prefix(root())
            .unwrap_or(&page)
            .display()
            .to_string();
        checked += links(&text)
            .iter()
            .filter(|(_, t)| !is_external_or_anchor(t))
            .count();
        broken.extend(broken_links(
            &name,
            page.parent().expect("a page's directory"),
            &text,
        ));
    }
    // The README links to every guide, so a parser that finds nothing is itself broken.
    assert!(
        checked >= 20,
        "only {checked} relative links found: the link parser is broken"
    );
    assert!(broken.is_empty(), "broken links:\n{}", broken.join("\n"));
}

#[test]
fn the_link_check_finds_a_missing_file() {
    let text = "See [here](no-such-page.md) and [there](README.md#x), `q[i](t_k)`, and\n\
                ```sh\n[not a link](inside-a-fence.md)\n```\n![figure](figures/missing.png)\n";
    let broken = broken_links("test.md", &root().join("docs"), text);
    assert_eq!(broken.len(), 2, "{broken:?}");
    assert!(
        broken[0].starts_with("test.md:1: (no-such-page.md)"),
        "{broken:?}"
    );
    assert!(
        broken[1].starts_with("test.md:5: (figures/missing.png)"),
        "{broken:?}"
    );
}

#[test]
fn every_guide_is_in_the_index() {
    let index = read(&root().join("docs/README.md"));
    let listed: Vec<String> = links(&index).into_iter().map(|(_, t)| t).collect();
    let missing: Vec<String> = pages()
        .iter()
        .skip(1)
        .filter_map(|p| p.file_name()?.to_str().map(str::to_string))
        .filter(|name| name != "README.md" && !listed.contains(name))
        .collect();
    assert!(
        missing.is_empty(),
        "docs/README.md does not list {missing:?}"
    );
}
