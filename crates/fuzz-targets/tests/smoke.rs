//! A short deterministic fuzz run of every target in the test suite (the
//! timed runs are `cargo xtask fuzz`): every seed is accepted, no mutated
//! input panics, and the mutations reach both outcomes.

use fuzz_targets::{exec, Mutator, Outcome, TARGETS};

/// Mutated inputs per target (debug build: ~1.5 s for all targets).
const EXECS: usize = 20_000;

#[test]
fn every_target_survives_a_short_deterministic_run() {
    let mut report = Vec::new();
    for t in TARGETS {
        let corpus = (t.seeds)();
        for (i, s) in corpus.iter().enumerate() {
            assert_eq!(exec(t, s), Ok(Outcome::Accepted), "{}: seed {i}", t.name);
        }
        let mut mu = Mutator::new(0x5EED ^ t.name.len() as u64, 1 << 16);
        let mut accepted = 0usize;
        for it in 0..EXECS {
            let input = mu.next_input(&corpus);
            match exec(t, &input) {
                Ok(Outcome::Accepted) => accepted += 1,
                Ok(Outcome::Rejected(kind)) => assert!(!kind.is_empty()),
                Err(msg) => panic!(
                    "{}: panicked at iteration {it}: {msg}\ninput: {:?}",
                    t.name,
                    String::from_utf8_lossy(&input)
                ),
            }
        }
        assert!(
            accepted > 0 && accepted < EXECS,
            "{}: mutations should sometimes parse and sometimes fail ({accepted})",
            t.name
        );
        report.push(format!("{} {accepted}/{EXECS}", t.name));
    }
    println!("accepted: {}", report.join(", "));
}
