//! A stage between the law and the plant input that reads the plant's measured state (the
//! pneumatic papers' pre-feedback, which lives with its plant kind): the law sees the stage's
//! sliding variable instead of the error and its rate, and its output becomes the input
//! through the stage's model.

use std::fmt;

use crate::engine::signal::Derivatives;

/// The stage, as the loop holds it.
pub trait PreFeedbackStage: fmt::Debug + Send + Sync {
    /// Takes the controller sample's measurement of the plant state `x` (once per sample,
    /// before [`Self::sliding`]).
    fn observe(&mut self, x: &[f64]);
    /// The law's input `(s, ṡ)` at plant state `x` and reference `r`.
    fn sliding(&self, x: &[f64], r: &Derivatives) -> (f64, f64);
    /// The plant input for the law's output `nu`, given the law's input `sliding` (from
    /// [`Self::sliding`] at the same `x`); updates [`Self::record`].
    fn apply(&mut self, x: &[f64], r: &Derivatives, sliding: (f64, f64), nu: f64) -> f64;
    /// The recorded values of the last [`Self::apply`], one per [`Self::columns`] entry.
    fn record(&self) -> &[f64];
    /// The recorded columns' names (after `pre_feedback.`) and units.
    fn columns(&self) -> &'static [(&'static str, &'static str)];
    /// A copy.
    fn clone_box(&self) -> Box<dyn PreFeedbackStage>;
}

impl Clone for Box<dyn PreFeedbackStage> {
    fn clone(&self) -> Self {
        self.clone_box()
    }
}
