//! Experiments: bit-identical at any thread count, seeds separate runs, rows make sense.

use sim::control::ControllerKind;
use sim::experiment::paper::{run_paper_table, PaperTable, PAPER_WIND};
use sim::experiment::study::run_study;
use sim::experiment::{run_seed, AnyController};
use sim::mission::MissionConfig;
use sim::Vehicle;

fn both(vehicle: &Vehicle) -> Vec<AnyController> {
    AnyController::build_all(&[ControllerKind::Fuzzy, ControllerKind::Pid], vehicle).unwrap()
}

#[test]
fn a_table_is_bit_identical_on_one_and_two_threads() {
    let controllers = both(&Vehicle::paper());
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| {
            run_paper_table(
                PaperTable::Noise,
                &controllers,
                2,
                7,
                &MissionConfig::default(),
            )
            .unwrap()
        })
    };
    let one = serde_json::to_string(&run(1)).unwrap();
    let two = serde_json::to_string(&run(2)).unwrap();
    assert_eq!(one, two);
    let other_seed = run_paper_table(
        PaperTable::Noise,
        &controllers,
        2,
        8,
        &MissionConfig::default(),
    )
    .unwrap();
    assert_ne!(one, serde_json::to_string(&other_seed).unwrap());
}

#[test]
fn run_seeds_differ_across_every_coordinate() {
    let mut seen = std::collections::HashSet::new();
    for seed in 0..3 {
        for table in 0..3 {
            for row in 0..10 {
                for run in 0..20 {
                    assert!(seen.insert(run_seed(seed, table, row, run)));
                }
            }
        }
    }
}

#[test]
fn short_wind_table_rows_are_sane() {
    let controllers = both(&Vehicle::paper());
    let t = run_paper_table(
        PaperTable::Wind,
        &controllers,
        2,
        1,
        &MissionConfig::default(),
    )
    .unwrap();
    assert_eq!(t.rows.len(), 10);
    for (row, (force, paper)) in t.rows.iter().zip(PAPER_WIND) {
        assert_eq!(row.setting, force);
        assert_eq!(row.paper, paper);
        let w = row.wind_speed.unwrap();
        assert!(w.is_finite() && w > 0.0);
        for s in &row.ours {
            assert_eq!(s.runs, 2);
            assert_eq!(s.failures, 0, "{force} N");
            assert!(
                s.paper_error >= 0.0 && s.paper_error < 1.0,
                "{force} N: {}",
                s.paper_error
            );
            assert!(s.final_error < 0.1);
        }
    }
    // A stronger force costs more: the top row's error exceeds the bottom row's.
    assert!(t.rows[9].ours[0].paper_error > t.rows[0].ours[0].paper_error);
}

#[test]
fn study_rows_grow_with_the_wind() {
    let vehicle = Vehicle::hummingbird();
    let s = run_study(
        &vehicle,
        &both(&vehicle),
        &[0.0, 8.0],
        3,
        1,
        &MissionConfig::default(),
    )
    .unwrap();
    assert_eq!(s.controllers, ["fuzzy", "pid"]);
    for row in &s.rows {
        for r in &row.ours {
            assert_eq!(r.failures, 0);
            assert!(r.rms_cross_track < 0.1, "{}", r.rms_cross_track);
        }
    }
    assert!(s.rows[1].ours[0].rms_cross_track > s.rows[0].ours[0].rms_cross_track);
}

#[test]
fn a_recorded_rerun_matches_the_table() {
    use sim::experiment::paper::fly_paper_run;
    let controllers = both(&Vehicle::paper());
    let config = MissionConfig::default();
    let table = run_paper_table(PaperTable::Noise, &controllers[..1], 1, 5, &config).unwrap();
    let recorded = MissionConfig {
        record_every: Some(0.05),
        ..config
    };
    let mut fuzzy = controllers[0].clone();
    let (plan, flight) = fly_paper_run(PaperTable::Noise, &mut fuzzy, 9, 0, 5, &recorded).unwrap();
    assert_eq!(
        table.rows[9].ours[0].paper_error,
        flight.metrics.paper_error
    );
    assert!((plan.length() - 10.0).abs() < 1e-9);
    assert!(!flight.trajectory.is_empty());
}

#[test]
fn a_table_lists_every_controller_by_name_and_the_surfaces_plot() {
    let vehicle = Vehicle::paper();
    let kinds = ControllerKind::ALL;
    let controllers = AnyController::build_all(&kinds, &vehicle).unwrap();
    let table = run_paper_table(
        PaperTable::Wind,
        &controllers,
        1,
        3,
        &MissionConfig::default(),
    )
    .unwrap();
    let json = serde_json::to_value(&table).unwrap();
    for row in json["rows"].as_array().unwrap() {
        let by_name = row["by_controller"].as_object().unwrap();
        let names: Vec<&str> = kinds.iter().map(|k| k.name()).collect();
        assert_eq!(by_name.len(), names.len());
        for name in names {
            assert!(by_name[name]["paper_error"].is_number(), "{name}: {row}");
        }
    }
    // Each kind round-trips through its command-line name.
    for kind in kinds {
        assert_eq!(ControllerKind::by_name(kind.name()), Some(kind));
    }
    let dir = std::env::temp_dir().join(format!("sim-surfaces-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let svg = dir.join("paper-surfaces.svg");
    sim::experiment::surfaces::plot_paper_surfaces(&svg).unwrap();
    let text = std::fs::read_to_string(&svg).unwrap();
    for panel in ["approach", "cross", "attitude", "heading"] {
        assert!(text.contains(panel), "{panel} missing");
    }
    let svg = dir.join("tuned-surfaces.svg");
    sim::experiment::surfaces::plot_cascade_surfaces(
        &svg,
        &sim::control::FuzzyLaws::tuned(),
        &sim::control::PidLaws::tuned(),
    )
    .unwrap();
    let text = std::fs::read_to_string(&svg).unwrap();
    for panel in [
        "lateral",
        "vertical",
        "tilt",
        "yaw",
        "fuzzy (solid), PID (dashed)",
    ] {
        assert!(text.contains(panel), "{panel} missing");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}
