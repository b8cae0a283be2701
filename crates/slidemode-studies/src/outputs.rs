//! The files of one run, as `slidemode run` writes them: the scenario text, `timeseries.csv`,
//! `metrics.json` and the figures (PNG and SVG).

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
