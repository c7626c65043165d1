//! Replays every input kept in `fuzz/regressions/<target>/` through the same function the
//! `cargo fuzz` target of that name calls (`fuzz/src/lib.rs`, included here), on stable: the
//! crashes the fuzzers found (and the hand-written inputs beside them) stay fixed in `make test`.
//!
//! Each target's function panics if the contract breaks (a panic in screwkit, an error without a
//! message, a result that breaks its invariant); each input must also finish within
//! `TIME_LIMIT`, so an input that once hung the fuzzer fails here if it hangs again.

#[allow(unreachable_pub, dead_code)]
#[path = "../../../fuzz/src/lib.rs"]
mod targets;

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};
use targets::{Outcome, TARGETS};

/// The longest one input may take (debug build).
const TIME_LIMIT: Duration = Duration::from_secs(20);

fn regressions() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fuzz/regressions")
}

fn inputs(target: &str) -> Vec<PathBuf> {
    let dir = regressions().join(target);
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.unwrap().path())
        .filter(|p| p.is_file() && !p.file_name().is_some_and(|n| n.to_string_lossy().starts_with('.')))
        .collect();
    files.sort();
    files
}

/// Replays a target's inputs; returns how many it answered, refused and skipped.
fn replay(target: &str) -> [usize; 3] {
    let run = TARGETS.iter().find(|(n, _)| *n == target).expect("a known target").1;
    let files = inputs(target);
    assert!(!files.is_empty(), "no inputs in fuzz/regressions/{target}");
    let mut counts = [0; 3];
    for f in &files {
        let data = std::fs::read(f).unwrap();
        let start = Instant::now();
        let outcome = run(&data);
        let took = start.elapsed();
        assert!(took <= TIME_LIMIT, "{}: took {took:?}", f.display());
        counts[match outcome {
            Outcome::Answered => 0,
            Outcome::Refused => 1,
            Outcome::Skipped => 2,
        }] += 1;
    }
    counts
}

#[test]
fn every_target_has_a_regression_folder() {
    let mut dirs: Vec<String> = std::fs::read_dir(regressions())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| !n.starts_with('.') && n != "README.md")
        .collect();
    dirs.sort();
    let mut names: Vec<String> = TARGETS.iter().map(|(n, _)| (*n).to_owned()).collect();
    names.sort();
    assert_eq!(dirs, names);
}

#[test]
fn urdf_bytes_regressions() {
    let [answered, refused, _] = replay("urdf_bytes");
    assert!(answered >= 1 && refused >= 1, "{answered} answered, {refused} refused");
}

#[test]
fn urdf_mutate_regressions() {
    let [answered, refused, _] = replay("urdf_mutate");
    assert!(answered >= 1 && refused >= 1, "{answered} answered, {refused} refused");
}

#[test]
fn constructors_regressions() {
    let [answered, refused, _] = replay("constructors");
    assert!(answered >= 1 && refused >= 1, "{answered} answered, {refused} refused");
}

#[test]
fn rigid_log_regressions() {
    let [answered, _, _] = replay("rigid_log");
    assert!(answered >= 1, "{answered} answered");
}

#[test]
fn ik_regressions() {
    let [answered, refused, _] = replay("ik");
    assert!(answered >= 1 && refused >= 1, "{answered} answered, {refused} refused");
}
