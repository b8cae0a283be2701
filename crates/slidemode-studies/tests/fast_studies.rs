//! CI's fast variant of every study: it runs, and its claims file is complete and well formed
//! (every listed claim present, every field filled, values computed, verdicts valid).

use serde_json::Value;
use slidemode_studies::{run_study, Options, STUDIES};

#[test]
fn every_study_writes_a_complete_claims_file() {
    let options = Options {
        fast_duration: Some(4.0),
        full: false,
    };
    for def in STUDIES {
        let (files, claims) =
            run_study(def, &options, None).unwrap_or_else(|e| panic!("{}: {e}", def.name));
        let file = |name: &str| {
            files
                .iter()
                .find(|(n, _)| n == name)
                .map(|(_, b)| b.clone())
        };
        let json: Value =
            serde_json::from_slice(&file("claims.json").expect("claims.json")).unwrap();
        let rows = json.as_array().expect("an array");
        assert_eq!(rows.len(), claims.len());
        assert!(rows.len() >= 10, "{}: only {} claims", def.name, rows.len());
        let mut ids = std::collections::BTreeSet::new();
        for r in rows {
            for key in [
                "id", "claim", "source", "metric", "value", "verdict", "details",
            ] {
                assert!(
                    r.get(key).is_some(),
                    "{}: a claim lacks `{key}`: {r}",
                    def.name
                );
            }
            for key in ["id", "claim", "source", "metric"] {
                assert!(
                    !r[key].as_str().unwrap_or_default().is_empty(),
                    "{}: empty `{key}`",
                    def.name
                );
            }
            assert!(
                ids.insert(r["id"].as_str().unwrap().to_string()),
                "{}: duplicate id {}",
                def.name,
                r["id"]
            );
            let verdict = r["verdict"].as_str().unwrap();
            assert!(
                ["holds", "does_not_hold", "not_testable"].contains(&verdict),
                "{verdict}"
            );
            if verdict != "not_testable" {
                assert!(
                    !r["value"].is_null(),
                    "{}: {} has a verdict but no value",
                    def.name,
                    r["id"]
                );
            }
            assert!(!r.to_string().contains("NaN"));
        }
        let report = String::from_utf8(file("report.md").expect("report.md")).unwrap();
        // The summary first, then one collapsible detail per claim.
        assert!(report.contains("| id | claim | key number | verdict |"));
        assert_eq!(
            report.matches("<details><summary>").count(),
            claims.len(),
            "{}: one detail per claim",
            def.name
        );
        assert!(report.contains("Fast variant"));
        for (name, _) in def.scenarios {
            assert!(
                files
                    .iter()
                    .any(|(n, _)| n.starts_with(&format!("runs/{name}/"))),
                "{}: no folder for {name}",
                def.name
            );
        }
        assert!(files
            .iter()
            .any(|(n, _)| n.starts_with("figures/") && n.ends_with(".png")));
        // Lean run folders: no per-run plots, a thinned record.
        for (n, bytes) in &files {
            if n.starts_with("runs/") {
                assert!(!n.ends_with(".png") && !n.ends_with(".svg"), "{n}");
                if n.ends_with("timeseries.csv") {
                    let lines = bytes.iter().filter(|b| **b == b'\n').count();
                    assert!(
                        lines <= slidemode_studies::outputs::LEAN_ROWS + 2,
                        "{n}: {lines}"
                    );
                }
            }
        }
    }
}

#[test]
fn conventions_both_parts_and_premises_are_reported() {
    let options = Options {
        fast_duration: Some(4.0),
        full: false,
    };
    let def = slidemode_studies::find("salgado2014").unwrap();
    let (files, claims) = run_study(def, &options, None).unwrap();
    // The differentiator's start is run both ways: every claim carries its verdict under z0(0) = 0.
    for c in &claims {
        assert_eq!(c.conventions.len(), 1, "{}", c.id);
        assert_eq!(c.conventions[0].convention, "differentiator_start");
    }
    assert!(files
        .iter()
        .any(|(n, _)| n.starts_with("conventions/differentiator_start/pendulum_pdsta_pi/")));
    let report = files.iter().find(|(n, _)| n == "report.md").unwrap();
    let report = String::from_utf8(report.1.clone()).unwrap();
    assert!(report.contains("## Conventions"));
    assert!(report.contains("| under the alternative of `differentiator_start` |"));
    // Every reading of (23) is enumerated; the printed P2 comes from one of them.
    let p2 = claims
        .iter()
        .find(|c| c.id == "cert_p2_printed_equation")
        .unwrap();
    assert_eq!(p2.value["readings"].as_array().unwrap().len(), 12);
    assert!(p2.details.contains("A, −PRP, shift 2α"), "{}", p2.details);
    // The zone claim compares with both laws of Fig. 10.
    let zone = claims
        .iter()
        .find(|c| c.id == "arm_pdsta_shrinks_zone")
        .unwrap();
    assert!(zone.value.get("twt").is_some() && zone.value.get("pd").is_some());

    // seed 001's (25): both parts are judged and named.
    let def = slidemode_studies::find("aguilar2012").unwrap();
    let (_, claims) = run_study(def, &options, None).unwrap();
    let b = claims.iter().find(|c| c.id == "bound_25").unwrap();
    assert!(
        b.details.contains("First part") && b.details.contains("second part"),
        "{}",
        b.details
    );
    let beyond = claims
        .iter()
        .find(|c| c.id == "beyond_sampled_1ms_keeps_2.3e-3")
        .unwrap();
    assert_eq!(
        beyond.extends.as_deref(),
        Some("sim_error_below_2.3e-3_printed")
    );
}
