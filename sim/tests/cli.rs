//! The quadsim command line: bad input is a message and a non-zero exit, good input writes
//! its outputs.

use std::path::PathBuf;
use std::process::{Command, Output};

/// Runs the quadsim binary with `args` (shared with the other command-line tests).
pub(crate) fn quadsim(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_quadsim"))
        .args(args)
        .output()
        .expect("quadsim runs")
}

/// An empty scratch directory for one test.
pub(crate) fn scratch(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .join("cli")
        .join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn fails_with(args: &[&str], needle: &str) {
    let out = quadsim(args);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success(), "{args:?} succeeded");
    assert!(out.status.code().is_some_and(|c| c != 0));
    assert!(
        stderr.contains(needle),
        "{args:?}: stderr lacks `{needle}`:\n{stderr}"
    );
    assert!(!stderr.contains("panicked"), "{stderr}");
}

#[test]
fn bad_arguments_are_clear_errors() {
    let out = scratch("bad");
    let o = out.to_str().unwrap();
    fails_with(&["fly", "--mass", "0", "-o", o], "mass");
    fails_with(&["fly", "--mass", "-2", "-o", o], "mass");
    fails_with(&["fly", "--dt", "0", "-o", o], "dt");
    fails_with(&["fly", "--dt", "-0.001", "-o", o], "dt");
    fails_with(
        &["fly", "--vehicle", "blimp", "-o", o],
        "unknown vehicle `blimp`",
    );
    fails_with(
        &["fly", "--control-rate", "5000", "-o", o],
        "--control-rate is 5000 Hz",
    );
    fails_with(&["fly", "--from", "1,2", "-o", o], "--from");
    fails_with(&["fly", "--wind", "hurricane", "-o", o], "hurricane");
    fails_with(&["paper", "wind", "--runs", "0", "-o", o], "--runs");
    fails_with(&["paper", "--dt", "0", "-o", o], "dt");
    fails_with(&["study", "--vehicle", "blimp", "-o", o], "unknown vehicle");
}

#[test]
fn malformed_command_csv_names_the_line() {
    let dir = scratch("csv");
    let bad = dir.join("bad.csv");
    std::fs::write(
        &bad,
        "t,w1,w2,w3,w4\n0,500,500,500,500\n0.1,500,abc,500,500\n",
    )
    .unwrap();
    let traj = dir.join("traj.csv");
    fails_with(
        &[
            "replay",
            bad.to_str().unwrap(),
            "-o",
            traj.to_str().unwrap(),
        ],
        "bad.csv:3",
    );
    fails_with(
        &[
            "replay",
            dir.join("missing.csv").to_str().unwrap(),
            "-o",
            traj.to_str().unwrap(),
        ],
        "missing.csv",
    );
}

#[test]
fn replay_writes_a_trajectory() {
    let dir = scratch("replay");
    let cmds = dir.join("cmds.csv");
    std::fs::write(
        &cmds,
        "t,w1,w2,w3,w4\n0,470,470,470,470\n0.5,480,460,480,460\n1,480,460,480,460\n",
    )
    .unwrap();
    let traj = dir.join("traj.csv");
    let out = quadsim(&[
        "replay",
        cmds.to_str().unwrap(),
        "-o",
        traj.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(&traj).unwrap();
    assert!(text.starts_with("t,x,y,z,"));
    assert_eq!(text.lines().count(), 1 + 101);
    // Starting from its own output's first row reproduces the same file.
    let again = dir.join("again.csv");
    let out = quadsim(&[
        "replay",
        cmds.to_str().unwrap(),
        "-o",
        again.to_str().unwrap(),
        "--initial-state",
        traj.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_eq!(std::fs::read_to_string(&again).unwrap(), text);
}

#[test]
fn fly_writes_csv_json_and_plots() {
    let dir = scratch("fly");
    let out = quadsim(&[
        "fly",
        "--vehicle",
        "paper",
        "--wind",
        "paper",
        "--force",
        "40",
        "--noise",
        "paper",
        "--noise-percent",
        "2",
        "--controller",
        "pid",
        "--from",
        "0,0,10",
        "--to=-3,4,12",
        "--seed",
        "3",
        "-o",
        dir.to_str().unwrap(),
    ]);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(stdout.contains("no failure"), "{stdout}");
    for file in [
        "flight.csv",
        "summary.json",
        "path.svg",
        "series.svg",
        "flight.html",
    ] {
        let len = std::fs::metadata(dir.join(file)).unwrap().len();
        assert!(len > 500, "{file}: {len} bytes");
    }
    let csv = std::fs::read_to_string(dir.join("flight.csv")).unwrap();
    assert_eq!(
        csv.lines().next().unwrap(),
        sim::plot::FLIGHT_HEADER.join(",")
    );
    // The paper's force is recorded: some row has a non-zero fx.
    assert!(csv.lines().skip(1).any(|l| l
        .split(',')
        .nth(28)
        .is_some_and(|f| f.parse::<f64>().unwrap() != 0.0)));
    // The page of a flight read back from its CSV holds the same samples as the one fly wrote.
    let page = dir.join("again.html");
    let out = quadsim(&[
        "view",
        dir.join("flight.csv").to_str().unwrap(),
        "-o",
        page.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let rows = csv.lines().count() - 1;
    for html in [page, dir.join("flight.html")] {
        let text = std::fs::read_to_string(&html).unwrap();
        assert!(
            text.contains(&format!("\"samples\":{rows}")),
            "{}",
            html.display()
        );
        assert!(text.contains("\"vehicle\":{\"name\":\"paper\""));
    }
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["controller"], "pid");
    assert!(summary["metrics"]["paper_error"].as_f64().unwrap() >= 0.0);
    let svg = std::fs::read_to_string(dir.join("path.svg")).unwrap();
    assert!(svg.contains("<svg") && svg.contains("planned line"));
}

#[test]
fn paper_prints_the_table_beside_the_paper() {
    let dir = scratch("paper");
    let out = quadsim(&[
        "paper",
        "wind",
        "--runs",
        "1",
        "--no-pid",
        "-o",
        dir.to_str().unwrap(),
    ]);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(stdout.contains("Table 1"), "{stdout}");
    assert!(
        stdout.contains("0.02617") && stdout.contains("0.08062"),
        "{stdout}"
    );
    assert!(dir.join("paper-wind.json").exists() && dir.join("paper-wind.svg").exists());
    assert!(dir.join("paper-wind-row10-run0.html").exists());
}

/// A flight CSV of `rows` samples 10 ms apart (a hover drifting along x), as `quadsim fly`
/// writes them.
fn synthetic_flight(rows: usize) -> String {
    let mut text = sim::plot::FLIGHT_HEADER.join(",") + "\n";
    for i in 0..rows {
        let t = i as f64 * 0.01;
        let x = 0.5 * t + 0.01 * (3.0 * t).sin();
        let row = [
            t,
            x,
            0.02 * t.sin(),
            5.0,
            0.5,
            0.0,
            0.0,
            0.01,
            0.0,
            0.0,
            1.0,
            0.0,
            0.0,
            0.0,
            470.0,
            471.0,
            472.0,
            473.0,
            0.5 * t,
            0.0,
            5.0,
            470.0,
            471.0,
            472.0,
            473.0,
            1.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
        ];
        let cells: Vec<String> = row.iter().map(|v| format!("{v}")).collect();
        text += &(cells.join(",") + "\n");
    }
    text
}

#[test]
fn view_writes_one_self_contained_page() {
    let dir = scratch("view");
    let csv = dir.join("twelve.csv");
    std::fs::write(&csv, synthetic_flight(1201)).unwrap();
    let traj = dir.join("rotorpy.csv");
    let trajectory: String = synthetic_flight(300)
        .lines()
        .map(|l| l.split(',').take(18).collect::<Vec<_>>().join(",") + "\n")
        .collect();
    std::fs::write(&traj, trajectory).unwrap();
    let page = dir.join("both.html");
    let out = quadsim(&[
        "view",
        csv.to_str().unwrap(),
        traj.to_str().unwrap(),
        "--names",
        "ours,theirs",
        "-o",
        page.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let html = std::fs::read_to_string(&page).unwrap();
    // Everything is in the file: three.js, the script, the samples of both flights.
    assert!(html.contains("Copyright 2010-2024 Three.js Authors"));
    assert!(html.contains(&format!("three.js {}", sim::view::html::THREE_VERSION)));
    assert!(html.contains("window.__replay"));
    assert!(html.contains("\"name\":\"ours\"") && html.contains("\"samples\":1201"));
    assert!(html.contains("\"name\":\"theirs\"") && html.contains("\"samples\":300"));
    assert!(html.contains("\"plan\":null"), "the trajectory has no plan");
    // Nothing is fetched: no external src, href, import or url().
    let lower = html.to_lowercase();
    for fetch in [
        "src=\"http",
        "href=\"http",
        "src='http",
        "href='http",
        "import(\"http",
        "url(http",
        "<link",
    ] {
        assert!(!lower.contains(fetch), "the page fetches: {fetch}");
    }
    // A 12 s flight at 100 Hz, three.js included, stays under 2 MB.
    let one = dir.join("one.html");
    let out = quadsim(&["view", csv.to_str().unwrap(), "-o", one.to_str().unwrap()]);
    assert!(out.status.success());
    let size = std::fs::metadata(&one).unwrap().len();
    assert!(size < 2_000_000, "{size} bytes");
    // The default output sits beside the CSV.
    let out = quadsim(&["view", csv.to_str().unwrap()]);
    assert!(out.status.success());
    assert!(dir.join("twelve.html").exists());
}

#[test]
fn view_rejects_bad_csvs_with_file_line_and_column() {
    let dir = scratch("view-bad");
    let good = synthetic_flight(5);
    let mut lines: Vec<String> = good.lines().map(str::to_string).collect();
    let header = lines[0].clone();
    let missing = header.replace(",qw,", ",q_w,");
    let mut non_numeric = lines.clone();
    non_numeric[3] = non_numeric[3].replacen(",5,", ",five,", 1);
    let mut backwards = lines.clone();
    backwards.swap(2, 4);
    lines[0] = missing;
    let cases = [
        (
            "empty.csv",
            String::new(),
            "empty.csv:1:1: the file is empty",
        ),
        ("missing.csv", lines.join("\n"), "missing.csv:1:"),
        ("cell.csv", non_numeric.join("\n"), "cell.csv:4:"),
        (
            "backwards.csv",
            backwards.join("\n"),
            "backwards.csv:4:1: time 0.02 s goes backwards",
        ),
    ];
    for (name, text, needle) in cases {
        let csv = dir.join(name);
        std::fs::write(&csv, text).unwrap();
        let page = dir.join(format!("{name}.html"));
        let out = quadsim(&["view", csv.to_str().unwrap(), "-o", page.to_str().unwrap()]);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{name}: {stderr}");
        assert_eq!(stderr.lines().count(), 1, "{name}: one line, got {stderr}");
        assert!(
            stderr.contains(needle),
            "{name}: `{needle}` not in {stderr}"
        );
        assert!(!page.exists(), "{name}: a page was written");
    }
    // The missing column and the bad cell are named.
    let out = quadsim(&[
        "view",
        dir.join("missing.csv").to_str().unwrap(),
        "-o",
        dir.join("m.html").to_str().unwrap(),
    ]);
    assert!(String::from_utf8_lossy(&out.stderr).contains("lacks column `qw`"));
    let out = quadsim(&[
        "view",
        dir.join("cell.csv").to_str().unwrap(),
        "-o",
        dir.join("c.html").to_str().unwrap(),
    ]);
    assert!(
        String::from_utf8_lossy(&out.stderr).contains("column `z` is `five`, not a finite number")
    );
    // A bad file among good ones writes nothing either.
    let page = dir.join("mixed.html");
    std::fs::write(dir.join("good.csv"), good).unwrap();
    let out = quadsim(&[
        "view",
        dir.join("good.csv").to_str().unwrap(),
        dir.join("cell.csv").to_str().unwrap(),
        "-o",
        page.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(!page.exists());
}

#[test]
fn paper_flies_the_controllers_asked_for_and_refuses_unknown_ones() {
    let dir = scratch("paper-controllers");
    let out = quadsim(&[
        "paper",
        "wind",
        "--runs",
        "1",
        "--controllers",
        "paper-fuzzy,pid",
        "-o",
        dir.to_str().unwrap(),
    ]);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        stdout.contains("paper-fuzzy m")
            && stdout.contains("pid m")
            && !stdout.contains(" fuzzy m"),
        "{stdout}"
    );
    assert!(dir.join("paper-surfaces.svg").exists());
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("paper-wind.json")).unwrap())
            .unwrap();
    assert_eq!(
        json["controllers"],
        serde_json::json!(["paper-fuzzy", "pid"])
    );
    assert!(json["rows"][0]["by_controller"]["paper-fuzzy"]["paper_error"].is_number());

    let bad = quadsim(&["paper", "--controllers", "fuzzy,mamdani"]);
    let stderr = String::from_utf8_lossy(&bad.stderr);
    assert_eq!(bad.status.code(), Some(64), "a usage error: {stderr}");
    assert!(
        stderr.contains("unknown controller `mamdani`") && stderr.contains("paper-fuzzy"),
        "{stderr}"
    );
    let none = quadsim(&["paper", "--controllers", "pid", "--no-pid"]);
    assert_eq!(none.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&none.stderr).contains("no controller left"));
}

#[test]
fn fly_takes_the_paper_controller() {
    let dir = scratch("fly-paper-fuzzy");
    let out = quadsim(&[
        "fly",
        "--vehicle",
        "paper",
        "--controller",
        "paper-fuzzy",
        "--wind",
        "paper",
        "--force",
        "10",
        "--from",
        "0,0,15",
        "--to",
        "8,6,15",
        "-o",
        dir.to_str().unwrap(),
    ]);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(stdout.starts_with("paper-fuzzy on `paper`"), "{stdout}");
    assert!(stdout.contains("no failure"), "{stdout}");
}

/// A refusal: exit 2, one line on stderr naming the flag, the value and the limit, nothing on
/// stdout (the run never started).
fn refused(args: &[&str], line: &str) {
    let out = quadsim(args);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{args:?}: {stderr}");
    assert_eq!(stderr.trim_end(), format!("error: {line}"), "{args:?}");
    assert!(out.stdout.is_empty(), "{args:?} printed before refusing");
}

#[test]
fn work_without_end_and_values_beyond_the_arithmetic_are_refused_before_flying() {
    let dir = scratch("limits");
    let o = dir.to_str().unwrap();
    refused(
        &["fly", "--hold", "1e308", "-o", o],
        "--hold is 1e308 s; it must be between 0 s and 3600 s",
    );
    refused(
        &["fly", "--dt", "1e-300", "-o", o],
        "--dt is 1e-300 s; it must be a finite number of at least 1e-6 s",
    );
    refused(
        &["fly", "--dt", "-1", "-o", o],
        "--dt is -1 s; it must be a finite number of at least 1e-6 s",
    );
    refused(
        &["fly", "--dt", "0.02", "-o", o],
        "--dt is 0.02 s; it must be at most 0.005 s, the motor time constant of `hummingbird` (its fastest dynamics)",
    );
    refused(
        &["fly", "--from", "1e308,0,5", "-o", o],
        "--from is 1e308 m; it must be between -10000 m and 10000 m",
    );
    let out = quadsim(&["fly", "--max-speed", "1e-300", "-o", o]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.starts_with("error: the flight (its planned duration plus --hold) is ")
            && stderr
                .trim_end()
                .ends_with("it must be between 0 s and 3600 s"),
        "{stderr}"
    );
    refused(
        &["fly", "--control-rate", "1e-9", "-o", o],
        "--control-rate is 1e-9 Hz; it must be between 1 Hz and 1000 Hz",
    );
    let out = quadsim(&["fly", "--dt", "0.0011", "-o", o]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("--control-rate is 500 Hz") && stderr.contains("divided by a whole number"),
        "{stderr}"
    );
    for (flag, value, line) in [
        (
            "--wind-speed",
            "nan",
            "--wind-speed is NaN m/s; it must be between 0 m/s and 100 m/s",
        ),
        (
            "--wind-speed",
            "1e308",
            "--wind-speed is 1e308 m/s; it must be between 0 m/s and 100 m/s",
        ),
        (
            "--wind-heading",
            "nan",
            "--wind-heading is NaN degrees; it must be between -360 degrees and 360 degrees",
        ),
    ] {
        refused(&["fly", "--wind", "constant", flag, value, "-o", o], line);
    }
    refused(
        &["fly", "--wind", "paper", "--force", "1e308", "-o", o],
        "--force is 1e308 N; it must be between 0 N and 10000 N",
    );
    refused(
        &["paper", "--threads", "0", "-o", o],
        "--threads is 0; it must be between 1 and 1024",
    );
    refused(
        &["paper", "--runs", "1000000000", "-o", o],
        "--runs is 1e9; it must be between 1 and 1000000",
    );
    refused(
        &["study", "--winds", "1e308", "-o", o],
        "--winds is 1e308 m/s; it must be between 0 m/s and 100 m/s",
    );
}

#[test]
fn usage_errors_exit_64_and_help_exits_0() {
    for args in [
        &["fly", "--bogus"][..],
        &["paper", "sideways"],
        &["fly", "--controller", "x"],
        &[],
    ] {
        let out = quadsim(args);
        assert_eq!(out.status.code(), Some(64), "{args:?}");
        assert!(!out.stderr.is_empty());
    }
    let help = quadsim(&["--help"]);
    assert_eq!(help.status.code(), Some(0));
    assert!(String::from_utf8_lossy(&help.stdout).contains("Exit codes"));
}

#[test]
fn a_closed_pipe_loses_no_file_and_a_full_disk_is_an_error() {
    use std::process::Stdio;
    let dir = scratch("pipes");
    let flight = [
        "fly", "--hold", "0.2", "--to", "1,0,5", "--from", "0,0,5", "-o",
    ];
    // Closed at once: every file is still written, and the exit is clean.
    let closed = dir.join("closed");
    let mut child = Command::new(env!("CARGO_BIN_EXE_quadsim"))
        .args(flight)
        .arg(&closed)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    let out = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    for file in ["flight.csv", "summary.json", "flight.html"] {
        assert!(closed.join(file).exists(), "{file} lost");
    }
    if let Ok(full) = std::fs::OpenOptions::new().write(true).open("/dev/full") {
        let out = Command::new(env!("CARGO_BIN_EXE_quadsim"))
            .args(flight)
            .arg(dir.join("full"))
            .stdout(full)
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(74), "{stderr}");
        assert!(
            stderr.contains("cannot write to standard output"),
            "{stderr}"
        );
        assert!(!stderr.contains("panicked"), "{stderr}");
    }
}

#[test]
fn replay_refuses_a_disagreeing_initial_state_and_clips_its_rotor_speeds() {
    let dir = scratch("replay-limits");
    let commands = dir.join("c.csv");
    std::fs::write(
        &commands,
        "t,w1,w2,w3,w4\n0,470,470,470,470\n0.5004,475,465,475,465\n1.0007,470,470,470,470\n",
    )
    .unwrap();
    let trajectory = dir.join("t.csv");
    let run = |extra: &[&str]| {
        let mut args = vec![
            "replay",
            commands.to_str().unwrap(),
            "-o",
            trajectory.to_str().unwrap(),
        ];
        args.extend_from_slice(extra);
        quadsim(&args)
    };
    let out = run(&[]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(&trajectory).unwrap();
    assert!(
        text.lines().last().unwrap().starts_with("1.0007,"),
        "the end is exact"
    );
    let header = text.lines().next().unwrap();
    let state = |row: &str| {
        let path = dir.join(format!("s{}.csv", row.len()));
        std::fs::write(&path, format!("{header}\n{row}\n")).unwrap();
        path
    };
    // At t = 0.5 s, but the commands start at 0.
    let late = state("0.5,0,0,0,0,0,0,0,0,0,1,0,0,0,470,470,470,470");
    let out = run(&["--initial-state", late.to_str().unwrap()]);
    assert!(String::from_utf8_lossy(&out.stderr).contains("the two must agree"));
    // A huge quaternion is a direction; rotor speeds beyond the motors are clipped, with a warning.
    let odd = state("0,0,0,1,0,0,0,1e308,0,0,1e308,0,0,0,1e6,470,470,470");
    let out = run(&["--initial-state", odd.to_str().unwrap()]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    assert!(stderr.contains("clipped"), "{stderr}");
    let text = std::fs::read_to_string(&trajectory).unwrap();
    assert!(!text.contains("NaN") && !text.contains("inf"), "{text}");
    let out = run(&["--wind=1e308,0,0"]);
    assert_eq!(
        String::from_utf8_lossy(&out.stderr).trim_end(),
        "error: --wind is 1e308 m/s; it must be between -100 m/s and 100 m/s"
    );
    let multiline = dir.join("m.csv");
    std::fs::write(
        &multiline,
        "t,w1,w2,w3,w4\n0,\"47\n0\",470,470,470\n1,470,470,470,470\n",
    )
    .unwrap();
    let out = quadsim(&[
        "replay",
        multiline.to_str().unwrap(),
        "-o",
        trajectory.to_str().unwrap(),
    ]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
}
