//! Mutation tests of the keyword-deck reader through `deep-trails fe`: every defect (unknown
//! keyword, unhonoured value, NaN, a node an element lacks, duplicate ids, negative thickness
//! or density, truncated and empty files) exits 2 naming file and line and writes nothing;
//! `--lenient` turns the unsupported ones into warnings. Then a short fuzz run of the reader.

use crate::support::fuzz;
use std::path::Path;
use std::process::Command;

fn seed_deck() -> String {
    std::fs::read_to_string(fuzz::corpus_dir("deck").join("free.k")).unwrap()
}

struct Outcome {
    code: i32,
    stderr: String,
    wrote: bool,
}

fn run_fe(text: &str, extra: &[&str]) -> Outcome {
    let dir = tempfile::tempdir().unwrap();
    let deck = dir.path().join("bad.k");
    std::fs::write(&deck, text).unwrap();
    let out = dir.path().join("out");
    // -q hides warnings: keep them for the lenient runs, which are to show them
    let quiet: &[&str] = if extra.contains(&"--lenient") {
        &[]
    } else {
        &["-q"]
    };
    let o = Command::new(env!("CARGO_BIN_EXE_deep-trails"))
        .args(quiet)
        .args(["fe", deck.to_str().unwrap(), "--out", out.to_str().unwrap()])
        .args(extra)
        .output()
        .unwrap();
    Outcome {
        code: o.status.code().unwrap_or(-1),
        stderr: String::from_utf8_lossy(&o.stderr).into_owned(),
        wrote: Path::new(&out).exists(),
    }
}

/// 1-based line of the first occurrence of `needle` in `text`.
fn line_of(text: &str, needle: &str) -> usize {
    let at = text
        .find(needle)
        .unwrap_or_else(|| panic!("`{needle}` in the deck"));
    text[..at].matches('\n').count() + 1
}

/// `from` replaced by `to` once in the seed deck; the deck and the line of the change.
fn mutant(from: &str, to: &str) -> (String, usize) {
    let seed = seed_deck();
    assert_eq!(
        seed.matches(from).count(),
        1,
        "`{from}` once in the seed deck"
    );
    (seed.replacen(from, to, 1), line_of(&seed, from))
}

fn assert_rejected(text: &str, line: usize, needles: &[&str]) {
    let o = run_fe(text, &[]);
    assert_eq!(o.code, 2, "exit code; stderr: {}", o.stderr);
    assert!(!o.wrote, "nothing may be written: {}", o.stderr);
    let at = format!("bad.k:{line}");
    assert!(o.stderr.contains(&at), "expected `{at}` in: {}", o.stderr);
    for n in needles {
        assert!(o.stderr.contains(n), "expected `{n}` in: {}", o.stderr);
    }
    assert!(!o.stderr.contains("panicked"), "{}", o.stderr);
}

#[test]
fn the_seed_deck_runs() {
    let o = run_fe(&seed_deck(), &[]);
    assert_eq!(o.code, 0, "{}", o.stderr);
    assert!(o.wrote);
}

#[test]
fn misspelt_keyword_is_an_error_with_the_closest_keyword_unless_lenient() {
    let (text, _) = mutant("*KEYWORD\n", "*KEYWORD\n*CONTROL_HOURGLAS\n4,0.1\n");
    assert_rejected(
        &text,
        2,
        &[
            "unknown keyword *CONTROL_HOURGLAS",
            "did you mean *CONTROL_HOURGLASS?",
            "--lenient",
        ],
    );
    let o = run_fe(&text, &["--lenient"]);
    assert_eq!(o.code, 0, "{}", o.stderr);
    assert!(o.wrote);
    assert!(
        o.stderr
            .contains("bad.k:2: unknown keyword *CONTROL_HOURGLAS skipped"),
        "the warning names the place: {}",
        o.stderr
    );
}

#[test]
fn unhonoured_field_value_is_an_error_unless_lenient() {
    // ELFORM 16 (fully integrated) would silently run as Belytschko-Tsay.
    let (text, line) = mutant("1,2,0.8333,2\n", "1,16,0.8333,2\n");
    assert_rejected(&text, line, &["ELFORM = 16"]);
    assert_eq!(run_fe(&text, &["--lenient"]).code, 0);
}

#[test]
fn numeric_faults_name_their_line() {
    let cases: [(&str, &str, &str); 8] = [
        ("2,1,0,0\n", "2,NaN,0,0\n", "finite number"),
        (
            "2,1,2,5,6,3\n",
            "2,1,2,5,9,3\n",
            "uses node 9, which no *NODE card defines",
        ),
        ("5,2,0,0\n", "4,2,0,0\n", "node 4 is defined twice"),
        (
            "2,1,2,5,6,3\n",
            "1,1,2,5,6,3\n",
            "element 1 is defined twice",
        ),
        (
            "2,1,2,5,6,3\n",
            "2,7,2,5,6,3\n",
            "part 7, which no *PART card defines",
        ),
        ("0.01\n", "-0.01\n", "positive thickness"),
        ("1,1000.0,1e9,0.3\n", "1,-1000.0,1e9,0.3\n", "density > 0"),
        (
            "1,1000.0,1e9,0.3\n",
            "1,1000.0,0,0.3\n",
            "Young's modulus > 0",
        ),
    ];
    for (from, to, needle) in cases {
        let (text, line) = mutant(from, to);
        assert_rejected(&text, line, &[needle]);
    }
}

#[test]
fn truncated_and_empty_decks_are_rejected_with_a_place() {
    let seed = seed_deck();
    // cut inside *NODE: element 1 then uses node 3, which the file no longer defines
    let cut = &seed[..seed.find("3,1,1,0").unwrap()];
    let o = run_fe(cut, &[]);
    assert_eq!(o.code, 2, "{}", o.stderr);
    assert!(!o.wrote);
    assert!(
        o.stderr.contains("bad.k:") && o.stderr.contains("no *ELEMENT_SHELL"),
        "{}",
        o.stderr
    );
    // cut inside an element card: its N3 is empty
    let end = seed.find("2,1,2,5,6,3").unwrap() + "2,1,2,5,".len();
    assert_rejected(
        &seed[..end],
        line_of(&seed, "2,1,2,5,6,3"),
        &["N3 of *ELEMENT_SHELL"],
    );
    assert_rejected("", 1, &["no *ELEMENT_SHELL"]);
}

#[test]
fn missing_deck_names_the_file_without_a_position() {
    let o = Command::new(env!("CARGO_BIN_EXE_deep-trails"))
        .args(["fe", "/nonexistent/missing.k", "--out", "/nonexistent/out"])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("/nonexistent/missing.k: cannot read the deck"),
        "{err}"
    );
    assert!(!err.contains(":0"), "{err}");
}

#[test]
fn fuzzed_decks_never_panic() {
    let s = fuzz::run(
        "deck",
        &fuzz::corpus("deck"),
        3000,
        14,
        fuzz::deck_target(),
        |_| {},
    );
    assert_eq!(s.inputs, 3000);
    assert!(s.rejected > 0, "mutants must reach the error paths: {s:?}");
}
