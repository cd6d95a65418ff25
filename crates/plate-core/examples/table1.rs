//! Computes the paper's Table I from the model and prints it as markdown.
//!
//! Run: `cargo run -p plate-core --release --example table1`.
use plate_core::ModelParams;
use plate_core::adof::{PlateMount, SweepConfig, TableI};

fn main() {
    let params = ModelParams::paper_disk();
    let mount = PlateMount::at_centre(&params.plate);
    let cfg = SweepConfig::standard();
    let t0 = std::time::Instant::now();
    let table = match TableI::compute(&params, &mount, &cfg) {
        Ok(t) => t,
        Err(e) => {
            eprintln!("table1: {e}");
            std::process::exit(1);
        }
    };
    println!("{}", table.to_markdown());
    println!(
        "{} runs simulated in {:.1} s",
        table.simulated_runs,
        t0.elapsed().as_secs_f64()
    );
}
