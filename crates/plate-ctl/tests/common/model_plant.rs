//! The built-in model behind UDP, for the link tests: the plate-core model
//! with ideal actuators (what `--plant builtin` does), served on 127.0.0.1
//! by a thread with the plant-side rules of plate-sim's plant: a `SetPoint`
//! whose `seq` is not above the last accepted one is stale (a duplicate or
//! reordered datagram) and is answered with the current state without a
//! step. In front of it, plate-wire's [`Gate`]: a datagram that does not
//! decode, fails authentication, is replayed, comes from an address that
//! does not own the plant, or is beyond the plant's limits gets no reply
//! and is counted; one of the other protocol version gets a version notice.

use std::net::UdpSocket;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;
use std::time::Duration;

use plate_core::{Model, ModelParams, ObjectState, PlateState};
use plate_wire::{Command, Gate, GateCounters, Link, ObjectPose, PlateSample, Rejection, Reply};

/// What the plant saw.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct PlantStats {
    /// Datagrams received.
    pub received: u64,
    /// `SetPoint`s that stepped the model.
    pub stepped: u64,
    /// Stale `SetPoint`s (answered without a step).
    pub stale: u64,
    /// The gate's counters (every rejection by reason).
    pub gate: GateCounters,
    /// Version notices sent.
    pub notices: u64,
}

/// A running model plant. Dropping it stops it.
pub struct ModelPlant {
    /// Its port on 127.0.0.1.
    pub port: u16,
    stats: Arc<Mutex<PlantStats>>,
    stop: Arc<AtomicBool>,
    handle: Option<JoinHandle<()>>,
}

impl ModelPlant {
    /// Starts the paper-disk model plant on a version 1 link; it stops by
    /// itself after `lifetime`.
    pub fn start(lifetime: Duration) -> Self {
        Self::start_with(lifetime, Gate::new(Link::Plain))
    }

    /// As [`ModelPlant::start`], behind `gate`.
    pub fn start_with(lifetime: Duration, mut gate: Gate) -> Self {
        let sock = UdpSocket::bind("127.0.0.1:0").unwrap();
        let port = sock.local_addr().unwrap().port();
        let stats = Arc::new(Mutex::new(PlantStats::default()));
        let stop = Arc::new(AtomicBool::new(false));
        let (st, sp) = (stats.clone(), stop.clone());
        let handle = std::thread::spawn(move || {
            let _ = plate_ctl::rt::setup_realtime(70, None);
            let end = plate_ctl::rt::now_ns() + lifetime.as_nanos() as u64;
            let mut model = Model::new(ModelParams::paper_disk()).unwrap();
            let mut obj = ObjectState::default();
            let mut plate = PlateState::default();
            let (mut tick, mut last_seq) = (0u64, None::<u64>);
            let mut s = PlantStats::default();
            let mut buf = [0u8; 512];
            let mut last_notice = 0u64;
            while !sp.load(Ordering::Relaxed) && plate_ctl::rt::now_ns() < end {
                if !plate_ctl::rt::wait_readable(std::os::fd::AsRawFd::as_raw_fd(&sock), 20_000_000)
                {
                    continue;
                }
                let Ok((n, from)) = sock.recv_from(&mut buf) else {
                    continue;
                };
                s.received += 1;
                let now = plate_ctl::rt::now_ns();
                let admitted = gate.admit(&buf[..n], from, now);
                s.gate = *gate.counters();
                let cmd = match admitted {
                    Ok(c) => c,
                    Err(e) => {
                        // A version notice at most every 100 ms.
                        if let Rejection::Version(plate_wire::WireError::VersionMismatch { .. }) = e
                            && now.saturating_sub(last_notice) >= 100_000_000
                        {
                            last_notice = now;
                            let seq = buf
                                .get(8..16)
                                .map_or(0, |b| u64::from_le_bytes(b.try_into().unwrap()));
                            let _ = sock.send_to(gate.link().version_notice(seq).as_bytes(), from);
                            s.notices += 1;
                        }
                        *st.lock().unwrap() = s;
                        continue;
                    }
                };
                match cmd {
                    Command::Reset { seq, object, .. } => {
                        model.reset();
                        obj = ObjectState::at_rest(object.x_m, object.y_m, object.theta_rad);
                        plate = PlateState::default();
                        tick = 0;
                        last_seq = Some(seq);
                    }
                    Command::SetPoint { seq, plate: p, .. } => {
                        if last_seq.is_some_and(|l| seq <= l) {
                            s.stale += 1;
                        } else {
                            last_seq = Some(seq);
                            plate = PlateState::from(p);
                            model.step(&mut obj, &plate, 1e-3).unwrap();
                            tick += 1;
                            s.stepped += 1;
                        }
                    }
                    Command::Ping { .. } => {}
                }
                let reply = Reply {
                    seq: cmd.seq(),
                    tick,
                    plate: PlateSample::from(plate),
                    object: ObjectPose {
                        x_m: obj.x,
                        y_m: obj.y,
                        theta_rad: obj.theta,
                    },
                    object_pose_valid: true,
                    fell: false,
                    lift_off: false,
                    watchdog: false,
                };
                let _ = sock.send_to(gate.link().encode_reply(&reply).unwrap().as_bytes(), from);
                *st.lock().unwrap() = s;
            }
        });
        Self {
            port,
            stats,
            stop,
            handle: Some(handle),
        }
    }

    /// Stops the plant and returns its counters.
    pub fn finish(mut self) -> PlantStats {
        self.stop.store(true, Ordering::Relaxed);
        if let Some(h) = self.handle.take() {
            h.join().unwrap();
        }
        *self.stats.lock().unwrap()
    }
}

impl Drop for ModelPlant {
    fn drop(&mut self) {
        self.stop.store(true, Ordering::Relaxed);
        if let Some(h) = self.handle.take() {
            let _ = h.join();
        }
    }
}
