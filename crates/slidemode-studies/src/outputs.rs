//! The files of one run: in full as `slidemode run` writes them (the scenario text,
//! `timeseries.csv`, `metrics.json` and the figures, PNG and SVG), or lean, a study's default:
//! the scenario, `metrics.json` and `timeseries.csv` thinned to at most [`LEAN_ROWS`] rows (the
//! report's figures are drawn from the full record and sit in `figures/`).

use slidemode_sim::JobOutput;

/// `(file name, bytes)` of a finished run.
pub fn run_files(
    scenario_text: &str,
    output: &JobOutput,
    name: &str,
) -> Result<Vec<(String, Vec<u8>)>, String> {
    let mut files = vec![
        (
            "scenario.toml".to_string(),
            scenario_text.as_bytes().to_vec(),
        ),
        (
            "timeseries.csv".to_string(),
            output.series().to_csv().into_bytes(),
        ),
        (
            "metrics.json".to_string(),
            output.metrics_json().into_bytes(),
        ),
    ];
    for (stem, fig) in slidemode_plot::figures(output, name) {
        let png = fig
            .to_png()
            .map_err(|e| format!("cannot encode {stem}.png: {e}"))?;
        files.push((format!("{stem}.png"), png));
        files.push((format!("{stem}.svg"), fig.to_svg().into_bytes()));
    }
    Ok(files)
}

/// Rows of a lean run's `timeseries.csv` at most.
pub const LEAN_ROWS: usize = 2000;

/// The lean files of a finished run: the scenario, `metrics.json` and `timeseries.csv` with
/// every k-th recorded row (and the last), k chosen so that at most [`LEAN_ROWS`] remain.
pub fn lean_run_files(scenario_text: &str, output: &JobOutput) -> Vec<(String, Vec<u8>)> {
    let series = output.series();
    let rows = series.rows();
    let stride = rows.div_ceil(LEAN_ROWS).max(1);
    let mut thin = slidemode_sim::recorder::TimeSeries::new(series.columns.clone());
    let w = series.columns.len();
    for i in (0..rows).filter(|i| i % stride == 0 || i + 1 == rows) {
        thin.data
            .extend_from_slice(&series.data[i * w..(i + 1) * w]);
    }
    vec![
        (
            "scenario.toml".to_string(),
            scenario_text.as_bytes().to_vec(),
        ),
        ("timeseries.csv".to_string(), thin.to_csv().into_bytes()),
        (
            "metrics.json".to_string(),
            output.metrics_json().into_bytes(),
        ),
    ]
}
