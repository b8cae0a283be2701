//! Helpers shared by the integration tests.

use slidemode_sim::ScenarioError;

/// Asserts that a scenario was refused at key `path` with a message containing `words`.
pub fn assert_refused<T>(result: Result<T, ScenarioError>, path: &str, words: &str) {
    let err = match result {
        Ok(_) => panic!("{path}: accepted"),
        Err(e) => e,
    };
    assert_eq!(err.path, path, "{err}");
    assert!(err.message.contains(words), "{path}: {err}");
}
