//! `--live`: the command-line options of the Foxglove live stream, their
//! checks, and the summary line of what each client got. The server itself
//! is `plate_log::live`; the logging thread feeds it (never the tick).

use std::net::{SocketAddr, ToSocketAddrs};
use std::time::Duration;

use plate_log::live::{ClientStats, DEFAULT_ADDR, LiveOptions, LiveServer};

use crate::app::AppError;

/// The live-stream options of `run` and `bench-rt`.
#[derive(Debug, Clone, PartialEq, clap::Args)]
pub struct LiveArgs {
    /// Stream the run live to Foxglove (WebSocket, protocol foxglove.websocket.v1) on
    /// HOST:PORT; without a value 127.0.0.1:8765. Port 0 picks a free port. A
    /// non-loopback address is reachable by anyone on that network: the stream
    /// is unauthenticated and unencrypted.
    #[arg(long, value_name = "HOST:PORT", num_args = 0..=1, default_missing_value = DEFAULT_ADDR)]
    pub live: Option<String>,
    /// Live stream: the per-tick channels and /tf at most this often, in Hz, rounded
    /// to whole ticks (1..=1000; the log keeps every tick).
    #[arg(
        long,
        default_value_t = 1000.0 / LiveOptions::default().every_ticks as f64,
        requires = "live",
        allow_negative_numbers = true
    )]
    pub live_rate_hz: f64,
    /// Live stream: messages queued per client before its oldest are dropped (and counted).
    #[arg(long, default_value_t = LiveOptions::default().client_queue, requires = "live")]
    pub live_queue: usize,
    /// Live stream: before the loop starts, wait up to this many seconds for a client to
    /// subscribe (0..=3600), so a viewer sees the run from its first tick.
    #[arg(long, requires = "live", allow_negative_numbers = true)]
    pub live_wait_s: Option<f64>,
}

/// The checked live-stream settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LiveSpec {
    /// The address to listen on.
    pub addr: SocketAddr,
    /// Stream options.
    pub opts: LiveOptions,
    /// Wait for a subscriber this long before the loop starts.
    pub wait: Option<Duration>,
}

impl LiveArgs {
    /// The checked settings, or `None` without `--live`.
    pub fn spec(&self) -> Result<Option<LiveSpec>, AppError> {
        let Some(text) = &self.live else {
            return Ok(None);
        };
        let addr = parse_addr(text)?;
        let r = self.live_rate_hz;
        if !(r.is_finite() && (1.0..=1000.0).contains(&r)) {
            return Err(AppError::Usage(format!(
                "--live-rate-hz {r} is not allowed; allowed: 1 to 1000 Hz (the loop runs at 1 kHz)"
            )));
        }
        let every_ticks = (1000.0 / r).round().max(1.0) as u64;
        if !(16..=1_000_000).contains(&self.live_queue) {
            return Err(AppError::Usage(format!(
                "--live-queue {} is not allowed; allowed: 16 to 1000000 messages",
                self.live_queue
            )));
        }
        let wait = match self.live_wait_s {
            None => None,
            Some(w) if w.is_finite() && (0.0..=3600.0).contains(&w) => {
                Some(Duration::from_secs_f64(w))
            }
            Some(w) => {
                return Err(AppError::Usage(format!(
                    "--live-wait-s {w} is not allowed; allowed: 0 to 3600 s"
                )));
            }
        };
        Ok(Some(LiveSpec {
            addr,
            opts: LiveOptions {
                every_ticks,
                client_queue: self.live_queue,
            },
            wait,
        }))
    }
}

/// Parses `HOST:PORT` (a name such as `localhost` is resolved; the first
/// address is taken).
pub fn parse_addr(text: &str) -> Result<SocketAddr, AppError> {
    let bad = |why: String| {
        AppError::Usage(format!(
            "--live {text:?}: {why}; expected HOST:PORT, e.g. 127.0.0.1:8765, [::1]:8765 or localhost:0 (0 = any free port)"
        ))
    };
    if let Ok(a) = text.parse::<SocketAddr>() {
        return Ok(a);
    }
    let Some((host, port)) = text.rsplit_once(':') else {
        return Err(bad("no port".into()));
    };
    if host.is_empty() {
        return Err(bad("no host".into()));
    }
    if port.parse::<u16>().is_err() {
        return Err(bad(format!("port {port:?} is not a number in 0..=65535")));
    }
    text.to_socket_addrs()
        .map_err(|e| bad(format!("cannot resolve the host: {e}")))?
        .next()
        .ok_or_else(|| bad("the host has no address".into()))
}

/// Starts the server and says where it is (and, for a non-loopback
/// address, that anyone who can reach it may watch). Call it before the
/// loop thread switches to real-time scheduling, so the server's thread
/// keeps the normal policy.
pub fn start(spec: &LiveSpec, session: &str) -> Result<LiveServer, AppError> {
    let server = LiveServer::start(spec.addr, spec.opts, "plate-ctl", session)?;
    let addr = server.local_addr();
    if let Some(w) = exposure_warning(addr) {
        eprintln!("plate-ctl: WARNING: {w}");
    }
    eprintln!(
        "plate-ctl: live: Foxglove WebSocket server on ws://{addr} (per-tick channels and /tf at {:.0} Hz; in Foxglove: Open connection > Foxglove WebSocket > ws://{addr})",
        1000.0 / spec.opts.every_ticks as f64
    );
    if let Some(wait) = spec.wait {
        eprintln!(
            "plate-ctl: live: waiting up to {:.1} s for a client to subscribe...",
            wait.as_secs_f64()
        );
        if !server.wait_for_subscriber(wait) {
            eprintln!("plate-ctl: live: no client subscribed; starting anyway");
        }
    }
    Ok(server)
}

/// The warning for an address off loopback: the stream has no
/// authentication and no encryption.
pub fn exposure_warning(addr: SocketAddr) -> Option<String> {
    (!addr.ip().is_loopback()).then(|| {
        format!(
            "the live stream on {addr} is not on loopback: it is unauthenticated and unencrypted, so anyone who can reach this address can watch the run"
        )
    })
}

/// The summary line of the live stream: each client's sent and dropped
/// messages, in the order they connected.
pub fn format_clients(addr: SocketAddr, clients: &[ClientStats]) -> String {
    let dropped: u64 = clients.iter().map(|c| c.dropped).sum();
    let mut s = format!(
        "live stream ws://{addr}: {} client(s), {dropped} message(s) dropped for slow clients",
        clients.len()
    );
    for c in clients {
        s.push_str(&format!(
            "\n  client {}: {} sent, {} dropped",
            c.addr, c.sent, c.dropped
        ));
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Loopback (v4 and v6) is quiet; any other address, including the
    /// wildcard, warns.
    #[test]
    fn warns_off_loopback_only() {
        for a in ["127.0.0.1:8765", "127.0.0.2:1", "[::1]:8765"] {
            assert_eq!(exposure_warning(a.parse().unwrap()), None, "{a}");
        }
        for a in ["0.0.0.0:8765", "192.168.1.5:8765", "[::]:8765"] {
            let w = exposure_warning(a.parse().unwrap()).unwrap();
            assert!(w.contains("unauthenticated"), "{a}: {w}");
        }
    }

    #[test]
    fn parses_host_port() {
        assert_eq!(
            parse_addr("127.0.0.1:0").unwrap(),
            "127.0.0.1:0".parse().unwrap()
        );
        assert!(parse_addr("localhost:9").unwrap().ip().is_loopback());
        for (bad, why) in [
            ("nonsense", "no port"),
            (":80", "no host"),
            ("127.0.0.1:99999", "not a number"),
            ("127.0.0.1:http", "not a number"),
        ] {
            let e = parse_addr(bad).unwrap_err().to_string();
            assert!(e.contains(why) && e.contains("HOST:PORT"), "{bad}: {e}");
        }
    }
}
