//! Our side of `scripts/conformance`: test points for a controller, and our outputs on them
//! compared with a peer's.
//!
//! ```text
//! conformance_eval points FILE RANDOM SEED      # CSV of inputs: corners, centre, vertices, random
//! conformance_eval compare FILE INPUTS PEER     # rows, max |diff| / range, NaN rows, clamped rows, worst
//! conformance_eval exact FILE INPUTS PEER       # the same with every output integrated exactly
//! conformance_eval dataset FILE FLD INPUTS RECORDED  # a fuzzylite dataset (.fld) as two CSVs
//! conformance_eval twins FILE TWIN INPUTS      # rows, max |FILE - TWIN| / range, both exact
//! ```
//! FILE is `.fll` (read with `fcl_lang::formats::fll`) or `.fz`. Rows where the peer gives NaN
//! (fuzzylite's `default: nan` when no rule fires) are counted apart and must get our default (NaN
//! when the file says `default: nan`);
//! so are rows where the peer's value lies outside the output's range (fuzzylite's
//! `lock-range: false`) and ours is that value clamped to the range.

use std::process::ExitCode;

use fcl_lang::formats::fll;
use fcl_lang::{compile, Controller, Engine, SourceFile};

fn load(path: &str) -> Result<Controller, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("cannot read {path}: {e}"))?;
    let file = SourceFile::new(path, text);
    let controllers = if path.ends_with(".fll") {
        fll::read(&file)
    } else if path.ends_with(".fcl") {
        fcl_lang::formats::fcl::read(&file)
    } else {
        compile(&file)
    };
    match controllers {
        Ok(mut c) if !c.is_empty() => Ok(c.remove(0)),
        Ok(_) => Err(format!("{path}: no controller")),
        Err(diagnostics) => {
            let first = &diagnostics[0];
            Err(format!(
                "{} [{}] {} ({} error{})",
                first.location(&file),
                first.code,
                first.message,
                diagnostics.len(),
                if diagnostics.len() == 1 { "" } else { "s" }
            ))
        }
    }
}

/// splitmix64: a seeded, portable stream of test points (no statistical demands here).
struct Points(u64);

impl Points {
    fn unit(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64
    }
}

fn points(c: &Controller, random: usize, seed: u64) -> Vec<Vec<f64>> {
    let n = c.inputs.len();
    let centre: Vec<f64> = c
        .inputs
        .iter()
        .map(|v| 0.5 * (v.range.lo + v.range.hi))
        .collect();
    let mut rows = vec![centre.clone()];
    if n <= 8 {
        for mask in 0..(1u32 << n) {
            rows.push(
                c.inputs
                    .iter()
                    .enumerate()
                    .map(|(i, v)| {
                        if mask & (1 << i) == 0 {
                            v.range.lo
                        } else {
                            v.range.hi
                        }
                    })
                    .collect(),
            );
        }
    }
    for (i, v) in c.inputs.iter().enumerate() {
        for t in &v.terms {
            for x in t.shape.breakpoints() {
                if x >= v.range.lo && x <= v.range.hi {
                    let mut row = centre.clone();
                    row[i] = x;
                    rows.push(row);
                }
            }
        }
    }
    let mut rng = Points(seed);
    for _ in 0..random {
        rows.push(
            c.inputs
                .iter()
                .map(|v| v.range.lo + rng.unit() * v.range.width())
                .collect(),
        );
    }
    rows
}

fn read_csv(path: &str) -> Result<(Vec<String>, Vec<Vec<f64>>), String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("cannot read {path}: {e}"))?;
    let mut lines = text.lines();
    let header = lines.next().ok_or(format!("{path}: empty"))?;
    let names = header.split(',').map(str::to_string).collect();
    let mut rows = Vec::new();
    for line in lines.filter(|l| !l.is_empty()) {
        let row: Result<Vec<f64>, String> = line
            .split(',')
            .map(|cell| {
                if cell.contains("nan") {
                    Ok(f64::NAN)
                } else {
                    cell.parse()
                        .map_err(|_| format!("{path}: `{cell}` is not a number"))
                }
            })
            .collect();
        rows.push(row?);
    }
    Ok((names, rows))
}

fn compare(c: &Controller, inputs: &str, peer: &str) -> Result<String, String> {
    let (input_names, rows) = read_csv(inputs)?;
    let (output_names, expected) = read_csv(peer)?;
    if rows.len() != expected.len() {
        return Err(format!(
            "{} input rows, {} peer rows",
            rows.len(),
            expected.len()
        ));
    }
    let order: Vec<usize> = c
        .inputs
        .iter()
        .map(|v| {
            input_names
                .iter()
                .position(|n| *n == v.name)
                .ok_or(format!("no column {}", v.name))
        })
        .collect::<Result<_, _>>()?;
    let outputs: Vec<usize> = output_names
        .iter()
        .map(|n| {
            // A name `.fz` cannot write was renamed on import (`output` is `output_`).
            c.output(n)
                .or_else(|| c.output(&fcl_lang::formats::fz_name(n)))
                .map(|id| id.index())
                .ok_or(format!("no output {n}"))
        })
        .collect::<Result<_, _>>()?;
    let engine = Engine::new(c);
    // The peers evaluate the rows in order, as one sequence (fuzzylite's `lock-previous`).
    let mut memory = fcl_lang::engine::Memory::new(c);
    let (mut worst, mut worst_at, mut nan_rows, mut nan_bad) = (0.0f64, String::from("-"), 0, 0);
    let mut clamped = 0;
    for (r, (row, peer_row)) in rows.iter().zip(&expected).enumerate() {
        let x: Vec<f64> = order.iter().map(|&i| row[i]).collect();
        let ours = engine.step(&mut memory, &x).map_err(|e| e.to_string())?;
        for (k, &o) in outputs.iter().enumerate() {
            let out = &c.outputs[o];
            if peer_row[k].is_nan() {
                nan_rows += 1;
                // Our default, NaN itself when the file says `default: nan`.
                let at_default =
                    ours[o] == out.default || (ours[o].is_nan() && out.default.is_nan());
                if !at_default {
                    nan_bad += 1;
                }
                continue;
            }
            let range = out.variable.range;
            let outside = peer_row[k] < range.lo || peer_row[k] > range.hi;
            if outside && (range.clamp(peer_row[k]) - ours[o]).abs() <= 1e-9 * range.width() {
                clamped += 1;
                continue;
            }
            // The same infinity agrees; a NaN of ours against a number is the worst there is.
            let diff = match peer_row[k] == ours[o] {
                true => 0.0,
                false => (peer_row[k] - ours[o]).abs() / range.width(),
            };
            let diff = if diff.is_nan() { f64::INFINITY } else { diff };
            if diff > worst {
                worst = diff;
                worst_at = format!(
                    "row {} ({}) {}: peer {} ours {}",
                    r + 2,
                    row.iter()
                        .map(|v| format!("{v}"))
                        .collect::<Vec<_>>()
                        .join(" "),
                    out.variable.name,
                    peer_row[k],
                    ours[o]
                );
            }
        }
    }
    Ok(format!(
        "{}\t{worst:.2e}\t{nan_rows}\t{nan_bad}\t{clamped}\t{worst_at}",
        rows.len()
    ))
}

/// Two imports of one controller (fuzzylite's FCL and FLL of an example) on the same inputs,
/// each output integrated exactly: the rows and the largest difference over the output range.
fn twins(mut a: Controller, mut b: Controller, inputs: &str) -> Result<String, String> {
    for o in a.outputs.iter_mut().chain(b.outputs.iter_mut()) {
        o.resolution = None;
    }
    let (_, rows) = read_csv(inputs)?;
    let (ea, eb) = (Engine::new(&a), Engine::new(&b));
    let (mut ma, mut mb) = (
        fcl_lang::engine::Memory::new(&a),
        fcl_lang::engine::Memory::new(&b),
    );
    let mut worst = 0.0f64;
    for row in &rows {
        let ya = ea.step(&mut ma, row).map_err(|e| e.to_string())?;
        let yb = eb.step(&mut mb, row).map_err(|e| e.to_string())?;
        for (o, (x, y)) in a.outputs.iter().zip(ya.iter().zip(&yb)) {
            if x == y || (x.is_nan() && y.is_nan()) {
                continue;
            }
            let d = (x - y).abs() / o.variable.range.width();
            worst = worst.max(if d.is_nan() { f64::INFINITY } else { d });
        }
    }
    Ok(format!("{}\t{worst:.2e}", rows.len()))
}

/// A fuzzylite dataset (`.fld`: a header of variable names, inputs first, then rows of
/// blank-separated numbers) written as a CSV of its inputs and a CSV of the outputs it records,
/// with our names.
fn dataset(c: &Controller, fld: &str, inputs: &str, recorded: &str) -> Result<(), String> {
    let text = std::fs::read_to_string(fld).map_err(|e| format!("cannot read {fld}: {e}"))?;
    let mut lines = text
        .lines()
        .filter(|l| !l.trim().is_empty() && !l.starts_with('#'));
    let header: Vec<&str> = lines
        .next()
        .ok_or(format!("{fld}: empty"))?
        .split_whitespace()
        .collect();
    let n = c.inputs.len();
    if header.len() < n {
        return Err(format!(
            "{fld}: {} columns, the engine has {n} inputs",
            header.len()
        ));
    }
    let names: Vec<String> = c.inputs.iter().map(|v| v.name.clone()).collect();
    let outputs: Vec<String> = header[n..]
        .iter()
        .map(|h| fcl_lang::formats::fz_name(h))
        .collect();
    let (mut ins, mut outs) = (vec![names.join(",")], vec![outputs.join(",")]);
    for line in lines {
        let cells: Vec<&str> = line.split_whitespace().collect();
        if cells.len() != header.len() {
            return Err(format!(
                "{fld}: a row of {} cells under {} names",
                cells.len(),
                header.len()
            ));
        }
        ins.push(cells[..n].join(","));
        outs.push(cells[n..].join(","));
    }
    let write = |path: &str, rows: &[String]| {
        std::fs::write(path, rows.join("\n") + "\n")
            .map_err(|e| format!("cannot write {path}: {e}"))
    };
    write(inputs, &ins)?;
    write(recorded, &outs)
}

/// One line to standard output; a reader that has gone away (`| head`) ends the output quietly.
fn emit(out: &mut impl std::io::Write, line: &str) -> Result<(), String> {
    match writeln!(out, "{line}") {
        Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe => Err(format!("stdout: {e}")),
        _ => Ok(()),
    }
}

fn run(args: &[String]) -> Result<(), String> {
    match args {
        [mode, file, random, seed] if mode == "points" => {
            let c = load(file)?;
            let random = random.parse().map_err(|_| "RANDOM is a count")?;
            let seed = seed.parse().map_err(|_| "SEED is a whole number")?;
            let names: Vec<&str> = c.inputs.iter().map(|v| v.name.as_str()).collect();
            let mut out = std::io::stdout().lock();
            let mut lines = std::iter::once(names.join(",")).chain(
                points(&c, random, seed).into_iter().map(|row| {
                    let cells: Vec<String> = row.iter().map(|v| format!("{v:?}")).collect();
                    cells.join(",")
                }),
            );
            lines.try_for_each(|line| emit(&mut out, &line))
        }
        [mode, file, inputs, peer] if mode == "compare" || mode == "exact" => {
            let mut c = load(file)?;
            if mode == "exact" {
                // Our exact engine: how far the peer's sampling is from the integral.
                for o in &mut c.outputs {
                    o.resolution = None;
                }
            }
            emit(&mut std::io::stdout().lock(), &compare(&c, inputs, peer)?)
        }
        [mode, file, fld, inputs, recorded] if mode == "dataset" => {
            let c = load(file)?;
            dataset(&c, fld, inputs, recorded)
        }
        [mode, file, twin, inputs] if mode == "twins" => {
            let (a, b) = (load(file)?, load(twin)?);
            emit(&mut std::io::stdout().lock(), &twins(a, b, inputs)?)
        }
        [mode, file] if mode == "check" => load(file).map(|_| ()),
        _ => Err("usage: conformance_eval points FILE RANDOM SEED | compare|exact FILE INPUTS PEER | dataset FILE FLD INPUTS RECORDED | check FILE".into()),
    }
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match run(&args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("{e}");
            ExitCode::from(2)
        }
    }
}
