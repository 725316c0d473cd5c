//! The metrics JSON document that `simulate --metrics` writes and the viewer exports: the
//! metrics at the top level, then the capture file and what the run was.

use crate::metrics::Metrics;
use crate::run::{RunInfo, RunOutput};
use serde::Serialize;

/// The metrics JSON document (keys documented in the README).
#[derive(Debug, Serialize)]
pub struct MetricsDoc<'a> {
    /// The metrics, flattened into the top level.
    #[serde(flatten)]
    pub metrics: &'a Metrics,
    /// The capture file, as given.
    pub file: String,
    /// What the run was.
    pub run: &'a RunInfo,
}

impl<'a> MetricsDoc<'a> {
    /// The document for a run of the capture `file`.
    pub fn new(output: &'a RunOutput, file: impl Into<String>) -> Self {
        MetricsDoc { metrics: &output.metrics, file: file.into(), run: &output.info }
    }

    /// Pretty-printed JSON, without a trailing newline.
    pub fn to_json_pretty(&self) -> Result<String, serde_json::Error> {
        serde_json::to_string_pretty(self)
    }
}
