//! `cargo run -p plate-sim --release --bin validate [-- --out DIR] [--only NAME] [--no-study]`
//!
//! Runs every validation scenario in plate-core and in the rapier scene,
//! prints the comparison table and writes it as `validation.md` and
//! `validation.csv` under `--out` (default `target/validation/`). Exits
//! with status 1 if a row fails its tolerance without a documented known
//! gap (README validation section).

use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;

use clap::Parser;
use indicatif::{ProgressBar, ProgressStyle};
use plate_sim::SimError;
use plate_sim::validation::{self, Representation, Row};

/// Compare plate-core with the rapier scene on the paper's scenarios.
#[derive(Parser, Debug)]
#[command(version, about)]
struct Args {
    /// Directory for validation.md and validation.csv.
    #[arg(long, default_value = "target/validation")]
    out: PathBuf,
    /// Run only the scenarios whose key contains this (keys: x_threshold,
    /// tilt_threshold, x_creep, y_slide, rotation_disk, rotation_rectangle,
    /// rotation_stick, pressure_slope, moment_eq6, spin_friction, goal_set, study).
    #[arg(long)]
    only: Option<String>,
    /// Skip the representation study (ball count, step size, rapier
    /// defaults), which takes most of the run time.
    #[arg(long)]
    no_study: bool,
    /// Number of contact balls of the default representation.
    #[arg(long, default_value_t = plate_sim::layout::DEFAULT_BALLS)]
    balls: usize,
    /// Largest rapier step of the default representation (µs).
    #[arg(long, default_value_t = 125.0)]
    max_dt_us: f64,
}

type Scenario = fn(&Representation) -> Result<Row, SimError>;

fn main() -> ExitCode {
    match run(Args::parse()) {
        Ok(true) => ExitCode::SUCCESS,
        Ok(false) => ExitCode::from(1),
        Err(e) => {
            eprintln!("validate: {e}");
            ExitCode::from(2)
        }
    }
}

fn run(args: Args) -> Result<bool, SimError> {
    let mut rep = Representation {
        balls: args.balls,
        ..Representation::default()
    };
    rep.solver.max_dt = args.max_dt_us * 1e-6;
    let scenarios: [(&str, Scenario); 10] = [
        ("spin_friction", validation::spin_friction),
        ("moment_eq6", validation::moment_eq6),
        ("x_threshold", validation::x_threshold),
        ("tilt_threshold", validation::tilt_threshold),
        ("x_creep", validation::x_creep),
        ("y_slide", validation::y_slide),
        ("rotation_disk", validation::rotation_disk),
        ("rotation_rectangle", validation::rotation_rectangle),
        ("rotation_stick", validation::rotation_stick),
        ("pressure_slope", validation::pressure_slope),
    ];
    let wanted = |key: &str| args.only.as_deref().is_none_or(|o| key.contains(o));
    let mut rows = Vec::new();
    println!("rapier representation: {}", rep.label());
    // a progress bar on a terminal (stderr); indicatif draws nothing when
    // stderr is not one, so CI and pipes stay quiet
    let groups = ["thickness", "goal_set"]
        .iter()
        .filter(|k| wanted(k))
        .count()
        + usize::from(!args.no_study && wanted("study"));
    let steps = scenarios.iter().filter(|(k, _)| wanted(k)).count() + groups;
    let bar = ProgressBar::new(steps as u64);
    bar.set_style(
        ProgressStyle::with_template("{bar:30} {pos}/{len} scenarios, {elapsed} elapsed: {msg}")
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    let print_row = |row: &Row| bar.suspend(|| print_row(row));
    for (key, f) in scenarios {
        if !wanted(key) {
            continue;
        }
        bar.set_message(key);
        let row = f(&rep)?;
        print_row(&row);
        rows.push(row);
        bar.inc(1);
    }
    if wanted("thickness") {
        bar.set_message("thickness");
        for row in validation::rotation_thickness(&rep)? {
            print_row(&row);
            rows.push(row);
        }
        let row = validation::tipping_threshold(&rep)?;
        print_row(&row);
        rows.push(row);
        bar.inc(1);
    }
    if wanted("goal_set") {
        bar.set_message("goal_set");
        for row in validation::goal_set_rows(&rep)? {
            print_row(&row);
            rows.push(row);
        }
        bar.inc(1);
    }
    if !args.no_study && wanted("study") {
        bar.set_message("studies");
        for row in validation::representation_study(&validation::study_representations())? {
            print_row(&row);
            rows.push(row);
        }
        for row in validation::spin_study(&rep)? {
            print_row(&row);
            rows.push(row);
        }
        for row in validation::threshold_study(&[5e-4, 2.5e-4, 6.25e-5])? {
            print_row(&row);
            rows.push(row);
        }
        bar.inc(1);
    }
    bar.finish_and_clear();
    let md = validation::markdown(&rows);
    println!("\n{md}");
    std::fs::create_dir_all(&args.out).map_err(|source| SimError::Io {
        path: args.out.display().to_string(),
        source,
    })?;
    for (name, text) in [
        ("validation.md", md.clone()),
        ("validation.csv", validation::csv(&rows)),
    ] {
        let path = args.out.join(name);
        std::fs::write(&path, text).map_err(|source| SimError::Io {
            path: path.display().to_string(),
            source,
        })?;
        println!("wrote {}", path.display());
    }
    for r in rows.iter().filter(|r| !r.pass()) {
        match r.known_gap {
            Some(why) => println!("known gap: {}: {why}", r.scenario),
            None => println!("FAILED: {}", r.scenario),
        }
    }
    Ok(rows.iter().all(Row::acceptable))
}

fn print_row(r: &Row) {
    println!(
        "{:<70} core {:>10.4}  rapier {:>10.4}  diff {:>+9.4}  [{}] {}",
        r.scenario,
        r.core,
        r.rapier,
        r.difference(),
        r.tolerance,
        if r.pass() {
            "ok"
        } else if r.known_gap.is_some() {
            "FAIL (known gap)"
        } else {
            "FAIL"
        }
    );
    let _ = std::io::stdout().flush();
}
