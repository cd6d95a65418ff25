//! plate-sim's rapier plant served in-process on 127.0.0.1 (what
//! `cargo run -p plate-sim --release --bin plant` runs), in the faster
//! representation (50 balls, 250 µs substeps; the README's validation
//! section gives its accuracy): the paper's disk (r = 34 mm, 48 g, μ = 0.6)
//! at rest at (30, -20) mm, 0 deg.

use std::net::UdpSocket;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::thread::JoinHandle;

use plate_core::{ObjectParams, PlateState, Shape};
use plate_sim::plant::Counters;
use plate_sim::validation::{Representation, scene_params};
use plate_sim::{Plant, Scene};

/// The served plant.
pub struct RapierPlant {
    /// Its UDP port on 127.0.0.1.
    pub port: u16,
    stop: Arc<AtomicBool>,
    server: JoinHandle<Counters>,
}

impl RapierPlant {
    /// Builds the scene and serves it from a thread.
    pub fn start() -> Self {
        let object = ObjectParams::new(Shape::disk(0.034).unwrap(), 0.048, 0.6).unwrap();
        let mut rep = Representation {
            balls: 50,
            ..Representation::default()
        };
        rep.solver.max_dt = 250e-6;
        let scene = Scene::new(
            scene_params(&object, &rep).unwrap(),
            [0.03, -0.02, 0.0],
            PlateState::default(),
        )
        .unwrap();
        let mut plant = Plant::new(scene);
        let sock = UdpSocket::bind("127.0.0.1:0").unwrap();
        let port = sock.local_addr().unwrap().port();
        let stop = Arc::new(AtomicBool::new(false));
        let st = stop.clone();
        let server = std::thread::spawn(move || {
            plate_sim::plant::serve(&sock, &mut plant, &st, None).unwrap()
        });
        Self { port, stop, server }
    }

    /// The `--plant` argument that reaches it.
    pub fn url(&self) -> String {
        format!("udp://127.0.0.1:{}", self.port)
    }

    /// Stops the server; returns its counters.
    pub fn finish(self) -> Counters {
        self.stop.store(true, Ordering::Relaxed);
        self.server.join().unwrap()
    }
}
