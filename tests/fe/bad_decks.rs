//! Mutation tests of the keyword-deck reader through `deep-trails fe`: every defect (unknown
//! keyword, unhonoured value, NaN, a node an element lacks, duplicate ids, negative thickness
//! or density, truncated and empty files) exits 2 naming file and line and writes nothing;
//! `--lenient` turns the unsupported ones into warnings. Then a short fuzz run of the reader.

use crate::support::cli::{Outcome, Workdir};
use crate::support::fuzz;

fn seed_deck() -> String {
    std::fs::read_to_string(fuzz::corpus_dir("deck").join("free.k")).unwrap()
}

/// A folder holding `text` as `bad.k`, and the arguments of `deep-trails fe` on it with
/// `extra` (output folder `out`).
fn fe_on(text: &str, extra: &[&'static str]) -> (Workdir, Vec<&'static str>) {
    let w = Workdir::new();
    w.write("bad.k", text);
    // -q hides warnings: keep them for the lenient runs, which are to show them
    let mut args = if extra.contains(&"--lenient") {
        vec![]
    } else {
        vec!["-q"]
    };
    args.extend(["fe", "bad.k", "--out", "out"]);
    args.extend(extra);
    (w, args)
}

/// `deep-trails fe` on `text` with `extra`: its outcome and whether it wrote its folder.
fn run_fe(text: &str, extra: &[&'static str]) -> (Outcome, bool) {
    let (w, args) = fe_on(text, extra);
    let o = w.run(&args);
    (o, w.path("out").exists())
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
    let (w, args) = fe_on(text, &[]);
    w.expect_rejected(&args, &format!("bad.k:{line}"), needles);
}

#[test]
fn the_seed_deck_runs() {
    let (o, wrote) = run_fe(&seed_deck(), &[]);
    assert_eq!(o.code, 0, "{}", o.stderr);
    assert!(wrote);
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
    let (o, wrote) = run_fe(&text, &["--lenient"]);
    assert_eq!(o.code, 0, "{}", o.stderr);
    assert!(wrote);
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
    assert_eq!(run_fe(&text, &["--lenient"]).0.code, 0);
}

#[test]
fn numeric_faults_name_their_line() {
    let cases: [(&str, &str, &str); 9] = [
        // 2^32 + 2 would wrap to ELFORM 2 in an i32 and run silently
        (
            "1,2,0.8333,2\n",
            "1,4294967298,0.8333,2\n",
            "4294967298 is out of range for this field",
        ),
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
    let (w, args) = fe_on(cut, &[]);
    w.expect_rejected(&args, "bad.k:", &["no *ELEMENT_SHELL"]);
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
    let o = Workdir::new().expect_rejected(
        &["fe", "/nonexistent/missing.k", "--out", "out"],
        "/nonexistent/missing.k: cannot read the deck",
        &[],
    );
    assert!(!o.stderr.contains(":0"), "{}", o.stderr);
}

#[test]
fn fuzzed_decks_never_panic() {
    fuzz::short_run("deck", fuzz::deck_target());
}
