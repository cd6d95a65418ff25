//! A Foxglove WebSocket client for measuring `plate-ctl --live`: it
//! connects, subscribes to every advertised channel, and then either reads
//! everything (`--read`, as a viewer would) or never reads again
//! (`--stall`, a frozen viewer). `scripts/bench-live` runs `bench-rt` with
//! each beside it.
//!
//! `cargo run --release -p plate-ctl --example live_client -- --read 127.0.0.1:8765`

#[path = "../tests/common/live_client.rs"]
mod live_client;

use std::time::{Duration, Instant};

use live_client::{Frame, LiveClient};

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let (mode, addr) = match args.as_slice() {
        [m, a] if m == "--read" || m == "--stall" => (m.as_str(), a.as_str()),
        _ => {
            eprintln!("usage: live_client --read|--stall HOST:PORT");
            std::process::exit(2);
        }
    };
    let addr: std::net::SocketAddr = addr.parse().unwrap_or_else(|e| {
        eprintln!("live_client: {addr:?} is not HOST:PORT ({e})");
        std::process::exit(2);
    });
    // A stalled viewer with a small receive buffer fills its connection sooner.
    let mut c = LiveClient::connect(addr, (mode == "--stall").then_some(4096));
    let n = c.subscribe_all().len();
    eprintln!("live_client: subscribed to {n} channels on ws://{addr} ({mode})");
    if mode == "--stall" {
        // Never read again; the server cuts the connection off at the end of
        // the run, and the process is ended by whoever started it.
        loop {
            std::thread::sleep(Duration::from_secs(3600));
        }
    }
    let t0 = Instant::now();
    let (mut data, mut time, mut bytes, mut summaries) = (0u64, 0u64, 0u64, 0u64);
    while let Some(f) = c.next() {
        match f {
            Frame::Data { topic, payload, .. } => {
                data += 1;
                bytes += payload.len() as u64;
                summaries += (topic == "/summary") as u64;
            }
            Frame::Time(_) => time += 1,
            Frame::Json(_) => {}
        }
    }
    println!(
        "live_client: {data} messages ({:.1} MB) and {time} time updates in {:.1} s; {summaries} summary",
        bytes as f64 * 1e-6,
        t0.elapsed().as_secs_f64()
    );
}
