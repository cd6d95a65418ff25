//! The live stream: a Foxglove WebSocket server (protocol
//! `foxglove.websocket.v1`) carrying the log's channels while the run goes
//! on, so the Foxglove app can watch the plate and the object live.
//!
//! It is a [`Sink`] beside the MCAP log: [`crate::Recorder`] encodes each
//! message once and both get the same bytes, with the same channel table
//! ([`crate::CHANNELS`]) and the same schemas ([`ChannelSpec::schema`]). The
//! protocol messages (server info, advertisements, subscriptions, message
//! data, time) are the `foxglove` crate's own `ws_protocol` types.
//!
//! What the stream does, and why:
//! - The server runs on its own thread (`plate-live`, a single-threaded
//!   tokio runtime). [`Sink::put`] never waits: it appends to each
//!   subscribed client's queue and returns.
//! - Each client has a queue of [`LiveOptions::client_queue`] messages. When a
//!   client reads too slowly (or not at all) the *oldest* queued message is
//!   dropped for that client alone and counted ([`ClientStats::dropped`]):
//!   a live view wants the newest data, and the run must not wait for a viewer.
//! - The periodic channels ([`ChannelSpec::periodic`]: the per-tick JSON
//!   channels and `/tf`) are thinned to one message per
//!   [`LiveOptions::every_ticks`] ticks (default 10 = 100 Hz, the rate of
//!   `/tf` in the log); events, `/log`, `/scene` and `/summary` all go out.
//!   The log keeps the full rate.
//! - Message log times are the log's (tick × 1 ms), and the server has the
//!   `time` capability: it sends every client the run's time at each tick it
//!   streams periodic channels of (before that tick's messages), so
//!   Foxglove's clock is the run's simulated time, as when it opens the log.
//! - Each accepted connection gets a 256 KiB kernel send buffer: a stalled
//!   client fills it and then its queue, and what it misses is counted rather
//!   than buffered for minutes.
//! - At the end of the run ([`LiveServer::finish`]) each connection sends
//!   everything queued for it, then a WebSocket Close frame, and waits
//!   briefly for the client's Close in reply; all of it within 2 s, after
//!   which a client that has not taken its messages is cut off and what was
//!   still queued for it is counted as dropped. So every message queued for
//!   a client is sent to it or counted as dropped (but for those of a
//!   channel it unsubscribed from before they went out).

use std::collections::VecDeque;
use std::net::SocketAddr;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::{Arc, Condvar, Mutex, MutexGuard};
use std::thread::JoinHandle;
use std::time::Duration;

use foxglove::ws_protocol::client::ClientMessage;
use foxglove::ws_protocol::schema::Schema;
use foxglove::ws_protocol::server::{Advertise, Channel, MessageData, ServerInfo, Time};
use foxglove::ws_protocol::{BinaryMessage, JsonMessage};
use futures_util::{SinkExt, StreamExt};
use tokio::sync::Notify;
use tokio_tungstenite::tungstenite::Message;
use tokio_tungstenite::tungstenite::handshake::server::{ErrorResponse, Request, Response};
use tokio_tungstenite::tungstenite::http::{HeaderValue, StatusCode};

use crate::channels::{CHANNELS, ChannelSpec};
use crate::error::LogError;
use crate::recorder::tick_ns;
use crate::sink::Sink;

/// The WebSocket subprotocol of Foxglove's live protocol.
pub const SUBPROTOCOL: &str = "foxglove.websocket.v1";
/// The address `--live` binds when given none: loopback, Foxglove's default port.
pub const DEFAULT_ADDR: &str = "127.0.0.1:8765";
/// The kernel send buffer of each client connection \[bytes\].
const SEND_BUFFER_BYTES: usize = 256 * 1024;
/// How long [`LiveServer::finish`] lets clients take what is queued for them.
const DRAIN_TIMEOUT: Duration = Duration::from_secs(2);
/// How long a connection waits for the client's Close after sending its own
/// (within [`DRAIN_TIMEOUT`]).
const CLOSE_REPLY_TIMEOUT: Duration = Duration::from_millis(500);

/// Options of the live stream.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct LiveOptions {
    /// Periodic channels are streamed at most once per this many ticks
    /// (default 10 = 100 Hz; range 1..=1000).
    pub every_ticks: u64,
    /// Messages queued per client before its oldest are dropped (default
    /// 4096, about 4 s of the default stream; range 16..=1_000_000).
    pub client_queue: usize,
}

impl Default for LiveOptions {
    fn default() -> Self {
        Self {
            every_ticks: 10,
            client_queue: 4096,
        }
    }
}

impl LiveOptions {
    fn validate(&self) -> Result<(), LogError> {
        if !(1..=1000).contains(&self.every_ticks) {
            return Err(LogError::BadOption {
                name: "live every_ticks",
                value: self.every_ticks,
                allowed: "1..=1000".into(),
            });
        }
        if !(16..=1_000_000).contains(&self.client_queue) {
            return Err(LogError::BadOption {
                name: "live client_queue",
                value: self.client_queue as u64,
                allowed: "16..=1000000".into(),
            });
        }
        Ok(())
    }
}

/// What one client got during the run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ClientStats {
    /// The client's address.
    pub addr: SocketAddr,
    /// Messages handed to its connection (message data and time).
    pub sent: u64,
    /// Messages dropped for it: its queue was full, or its connection ended
    /// (it left, or was cut off at the end of the run) with messages still
    /// queued.
    pub dropped: u64,
}

/// One item of a client's queue.
enum Out {
    Data {
        channel: usize,
        log_time: u64,
        data: Arc<[u8]>,
    },
    Time(u64),
}

struct Client {
    /// Connection order (0 = first).
    order: u64,
    addr: SocketAddr,
    /// Subscription id per channel index (`None`: not subscribed).
    subs: Mutex<Vec<Option<u32>>>,
    queue: Mutex<VecDeque<Out>>,
    capacity: usize,
    wake: Notify,
    closing: AtomicBool,
    sent: AtomicU64,
    dropped: AtomicU64,
}

impl Client {
    fn stats(&self) -> (u64, ClientStats) {
        (
            self.order,
            ClientStats {
                addr: self.addr,
                sent: self.sent.load(Ordering::Relaxed),
                dropped: self.dropped.load(Ordering::Relaxed),
            },
        )
    }

    fn push(&self, out: Out) {
        let mut q = lock(&self.queue);
        if q.len() >= self.capacity {
            q.pop_front();
            self.dropped.fetch_add(1, Ordering::Relaxed);
        }
        q.push_back(out);
        drop(q);
        self.wake.notify_one();
    }

    fn subscribed(&self, channel: usize) -> bool {
        lock(&self.subs)[channel].is_some()
    }

    fn queue_is_empty(&self) -> bool {
        lock(&self.queue).is_empty()
    }

    /// Counts what is still queued as dropped and empties the queue: for a
    /// client whose connection has ended, it will never go out.
    fn drop_queued(&self) {
        let n = {
            let mut q = lock(&self.queue);
            let n = q.len();
            q.clear();
            n
        };
        self.dropped.fetch_add(n as u64, Ordering::Relaxed);
    }
}

/// Locks `m`, and takes the value even when a thread panicked holding it.
fn lock<T>(m: &Mutex<T>) -> MutexGuard<'_, T> {
    m.lock().unwrap_or_else(|e| e.into_inner())
}

struct Shared {
    opts: LiveOptions,
    advertise: String,
    server_info: String,
    clients: Mutex<Vec<Arc<Client>>>,
    /// The counts of the clients that have left, with their connection order.
    gone: Mutex<Vec<(u64, ClientStats)>>,
    connected: AtomicU64,
    subscribed: (Mutex<bool>, Condvar),
    stop: Notify,
    stopping: AtomicBool,
}

impl Shared {
    fn clients(&self) -> MutexGuard<'_, Vec<Arc<Client>>> {
        lock(&self.clients)
    }
}

/// The running live server. Feed it as a [`Sink`] (from the logging thread),
/// then [`LiveServer::finish`] it for the per-client counts.
pub struct LiveServer {
    shared: Arc<Shared>,
    addr: SocketAddr,
    thread: Option<JoinHandle<()>>,
    /// The tick each channel was last streamed at.
    last_streamed: Vec<Option<u64>>,
    /// The tick of the last time message.
    last_time: Option<u64>,
}

impl std::fmt::Debug for LiveServer {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("LiveServer")
            .field("addr", &self.addr)
            .finish_non_exhaustive()
    }
}

/// The channel id a channel is advertised with (its index in [`CHANNELS`] + 1).
pub fn channel_id(spec: &ChannelSpec) -> Option<u64> {
    CHANNELS
        .iter()
        .position(|c| c.topic == spec.topic)
        .map(|i| i as u64 + 1)
}

fn advertisement() -> Result<String, LogError> {
    let mut channels = Vec::new();
    for (i, spec) in CHANNELS.iter().enumerate() {
        let s = spec.schema()?;
        let ch = Channel::builder(i as u64 + 1, spec.topic, spec.message_encoding())
            .with_schema(Schema::new(s.name, s.encoding, s.data))
            .build()
            .map_err(|e| LogError::Protobuf(format!("cannot advertise {}: {e}", spec.topic)))?;
        channels.push(ch);
    }
    Ok(Advertise::new(channels).to_string())
}

impl LiveServer {
    /// Binds `addr` (port 0 picks a free port) and starts serving. `name` is
    /// the server name shown by Foxglove; `session` tells a reconnecting
    /// client whether it is the same run. Fails with [`LogError::LiveBind`]
    /// when the address cannot be bound.
    pub fn start(
        addr: SocketAddr,
        opts: LiveOptions,
        name: &str,
        session: &str,
    ) -> Result<Self, LogError> {
        opts.validate()?;
        let bind_err = |source| LogError::LiveBind { addr, source };
        let listener = std::net::TcpListener::bind(addr).map_err(bind_err)?;
        listener.set_nonblocking(true).map_err(bind_err)?;
        let local = listener.local_addr().map_err(bind_err)?;
        let server_info = ServerInfo::new(name)
            .with_capabilities([foxglove::ws_protocol::server::server_info::Capability::Time])
            .with_session_id(session)
            .to_string();
        let shared = Arc::new(Shared {
            opts,
            advertise: advertisement()?,
            server_info,
            clients: Mutex::new(Vec::new()),
            gone: Mutex::new(Vec::new()),
            connected: AtomicU64::new(0),
            subscribed: (Mutex::new(false), Condvar::new()),
            stop: Notify::new(),
            stopping: AtomicBool::new(false),
        });
        let runtime = tokio::runtime::Builder::new_current_thread()
            .enable_io()
            .enable_time()
            .build()
            .map_err(bind_err)?;
        let sh = shared.clone();
        let thread = std::thread::Builder::new()
            .name("plate-live".into())
            .spawn(move || runtime.block_on(serve(listener, sh)))
            .map_err(bind_err)?;
        Ok(Self {
            shared,
            addr: local,
            thread: Some(thread),
            last_streamed: vec![None; CHANNELS.len()],
            last_time: None,
        })
    }

    /// The address the server listens on.
    pub fn local_addr(&self) -> SocketAddr {
        self.addr
    }

    /// Waits up to `timeout` until some client has subscribed to a channel;
    /// true if one has.
    pub fn wait_for_subscriber(&self, timeout: Duration) -> bool {
        let (m, cv) = &self.shared.subscribed;
        let (g, _) = cv
            .wait_timeout_while(lock(m), timeout, |s| !*s)
            .unwrap_or_else(|e| e.into_inner());
        *g
    }

    /// The counts of the clients connected now and of those that have left.
    pub fn clients(&self) -> Vec<ClientStats> {
        let mut v = lock(&self.shared.gone).clone();
        v.extend(self.shared.clients().iter().map(|c| c.stats()));
        in_connection_order(v)
    }

    /// Lets every client take what is queued for it (up to 2 s; a stalled
    /// client is cut off then), closes the connections and the server, and
    /// returns every client's counts in the order they connected. Call it
    /// after the last [`Sink::put`]: what was put before is all streamed.
    pub fn finish(mut self) -> Vec<ClientStats> {
        self.shared.stopping.store(true, Ordering::SeqCst);
        for c in self.shared.clients().iter() {
            c.closing.store(true, Ordering::SeqCst);
            c.wake.notify_one();
        }
        self.shared.stop.notify_one();
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
        let gone = lock(&self.shared.gone).clone();
        in_connection_order(gone)
    }
}

fn in_connection_order(mut v: Vec<(u64, ClientStats)>) -> Vec<ClientStats> {
    v.sort_by_key(|(order, _)| *order);
    v.into_iter().map(|(_, s)| s).collect()
}

impl Drop for LiveServer {
    fn drop(&mut self) {
        if self.thread.is_some() {
            self.shared.stopping.store(true, Ordering::SeqCst);
            self.shared.stop.notify_one();
        }
    }
}

impl Sink for LiveServer {
    fn put(&mut self, spec: &'static ChannelSpec, tick: u64, data: &[u8]) -> Result<(), LogError> {
        let Some(index) = CHANNELS.iter().position(|c| c.topic == spec.topic) else {
            return Err(LogError::UnknownChannel(spec.topic));
        };
        let mut new_time = false;
        if spec.periodic {
            let every = self.shared.opts.every_ticks;
            match self.last_streamed[index] {
                Some(last) if tick < last.saturating_add(every) => return Ok(()),
                _ => self.last_streamed[index] = Some(tick),
            }
            new_time = self.last_time.is_none_or(|t| tick > t);
            if new_time {
                self.last_time = Some(tick);
            }
        }
        let clients = self.shared.clients();
        if new_time {
            // Every client gets the clock, whatever it subscribed to.
            for c in clients.iter() {
                c.push(Out::Time(tick_ns(tick)));
            }
        }
        let mut bytes: Option<Arc<[u8]>> = None;
        for c in clients.iter().filter(|c| c.subscribed(index)) {
            let data = bytes.get_or_insert_with(|| Arc::from(data)).clone();
            c.push(Out::Data {
                channel: index,
                log_time: tick_ns(tick),
                data,
            });
        }
        Ok(())
    }
}

async fn serve(listener: std::net::TcpListener, shared: Arc<Shared>) {
    let listener = match tokio::net::TcpListener::from_std(listener) {
        Ok(l) => l,
        Err(e) => {
            eprintln!("plate-ctl: live: cannot serve: {e}");
            return;
        }
    };
    let mut tasks = tokio::task::JoinSet::new();
    loop {
        tokio::select! {
            _ = shared.stop.notified() => break,
            r = listener.accept() => match r {
                Ok((stream, addr)) => {
                    tasks.spawn(connection(stream, addr, shared.clone()));
                }
                Err(e) => eprintln!("plate-ctl: live: accept failed: {e}"),
            },
        }
    }
    drop(listener);
    let _ = tokio::time::timeout(DRAIN_TIMEOUT, async {
        while tasks.join_next().await.is_some() {}
    })
    .await;
    tasks.abort_all();
    while tasks.join_next().await.is_some() {}
    // A client still connected here was cut off mid-drain: what is still
    // queued for it never went out, so it counts as dropped.
    let left: Vec<Arc<Client>> = shared.clients().drain(..).collect();
    for c in &left {
        c.drop_queued();
    }
    lock(&shared.gone).extend(left.iter().map(|c| c.stats()));
}

fn offers_subprotocol(req: &Request) -> bool {
    req.headers()
        .get_all("sec-websocket-protocol")
        .iter()
        .filter_map(|v| v.to_str().ok())
        .flat_map(|v| v.split(','))
        .any(|p| p.trim() == SUBPROTOCOL)
}

async fn connection(stream: tokio::net::TcpStream, addr: SocketAddr, shared: Arc<Shared>) {
    let _ = stream.set_nodelay(true);
    let _ = socket2::SockRef::from(&stream).set_send_buffer_size(SEND_BUFFER_BYTES);
    #[allow(clippy::result_large_err)] // the signature is tungstenite's
    let callback = |req: &Request, mut resp: Response| -> Result<Response, ErrorResponse> {
        if !offers_subprotocol(req) {
            let mut e = ErrorResponse::new(Some(format!(
                "this is a Foxglove WebSocket server: connect with the subprotocol {SUBPROTOCOL}"
            )));
            *e.status_mut() = StatusCode::BAD_REQUEST;
            return Err(e);
        }
        resp.headers_mut().insert(
            "sec-websocket-protocol",
            HeaderValue::from_static(SUBPROTOCOL),
        );
        Ok(resp)
    };
    let Ok(ws) = tokio_tungstenite::accept_hdr_async(stream, callback).await else {
        return;
    };
    let (mut tx, mut rx) = ws.split();
    if tx
        .send(Message::text(shared.server_info.clone()))
        .await
        .is_err()
        || tx
            .send(Message::text(shared.advertise.clone()))
            .await
            .is_err()
    {
        return;
    }
    let client = Arc::new(Client {
        order: shared.connected.fetch_add(1, Ordering::SeqCst),
        addr,
        subs: Mutex::new(vec![None; CHANNELS.len()]),
        queue: Mutex::new(VecDeque::new()),
        capacity: shared.opts.client_queue,
        wake: Notify::new(),
        closing: AtomicBool::new(shared.stopping.load(Ordering::SeqCst)),
        sent: AtomicU64::new(0),
        dropped: AtomicU64::new(0),
    });
    shared.clients().push(client.clone());
    // A connection that `finish` did not see in the list (it sets
    // `stopping` before it looks) sees `stopping` here.
    if shared.stopping.load(Ordering::SeqCst) {
        client.closing.store(true, Ordering::SeqCst);
    }

    let reader = async {
        while let Some(Ok(msg)) = rx.next().await {
            if msg.is_close() {
                break;
            }
            match ClientMessage::try_from(&msg) {
                Ok(ClientMessage::Subscribe(s)) => {
                    let mut any = false;
                    {
                        let mut subs = lock(&client.subs);
                        for sub in s.subscriptions {
                            let i = sub.channel_id as usize;
                            if (1..=CHANNELS.len()).contains(&i) {
                                subs[i - 1] = Some(sub.id);
                                any = true;
                            }
                        }
                    }
                    if any {
                        let (m, cv) = &shared.subscribed;
                        *lock(m) = true;
                        cv.notify_all();
                    }
                }
                Ok(ClientMessage::Unsubscribe(u)) => {
                    let mut subs = lock(&client.subs);
                    for s in subs.iter_mut() {
                        if s.is_some_and(|id| u.subscription_ids.contains(&id)) {
                            *s = None;
                        }
                    }
                }
                // Nothing else is offered (no client publishing, parameters
                // or services), so other requests are ignored.
                _ => {}
            }
        }
    };

    // One message at a time off the queue, so what has not gone out yet is
    // always in the queue, where a full queue drops (and counts) it.
    //
    // The end: `finish` sets `closing` after the last push, so the queue is
    // drained only if it is empty when looked at *after* `closing` was seen
    // set. (The flush awaits, and the logging thread goes on pushing
    // meanwhile: a queue seen empty before the flush says nothing about the
    // queue once `closing` is set.)
    let writer = async {
        loop {
            let next = lock(&client.queue).pop_front();
            let Some(out) = next else {
                if tx.flush().await.is_err() {
                    return false;
                }
                if client.closing.load(Ordering::SeqCst) {
                    if client.queue_is_empty() {
                        break;
                    }
                    continue;
                }
                client.wake.notified().await;
                continue;
            };
            let msg = match out {
                Out::Time(t) => Message::binary(Time::new(t).to_bytes()),
                Out::Data {
                    channel,
                    log_time,
                    data,
                } => {
                    let Some(sub) = lock(&client.subs)[channel] else {
                        continue;
                    };
                    Message::binary(MessageData::new(sub, log_time, &data[..]).to_bytes())
                }
            };
            if tx.feed(msg).await.is_err() {
                return false;
            }
            client.sent.fetch_add(1, Ordering::Relaxed);
        }
        tx.send(Message::Close(None)).await.is_ok()
    };

    // The reader ends when the client closes or goes away; the writer when
    // everything is sent and the Close is out (true) or the connection
    // failed (false). After our Close the client's Close (or its end of the
    // connection) is awaited, briefly, so that the connection ends as the
    // protocol says rather than with data still unread on either side.
    tokio::pin!(reader);
    tokio::select! {
        _ = &mut reader => {},
        closed = writer => if closed {
            let _ = tokio::time::timeout(CLOSE_REPLY_TIMEOUT, &mut reader).await;
        },
    }
    let mut clients = shared.clients();
    clients.retain(|c| !Arc::ptr_eq(c, &client));
    drop(clients);
    // Out of the list, nothing more is pushed: what is left never went out.
    client.drop_queued();
    lock(&shared.gone).push(client.stats());
}

#[cfg(test)]
mod tests {
    use super::*;

    fn client(capacity: usize) -> Client {
        Client {
            order: 0,
            addr: "127.0.0.1:1".parse().unwrap(),
            subs: Mutex::new(vec![None; CHANNELS.len()]),
            queue: Mutex::new(VecDeque::new()),
            capacity,
            wake: Notify::new(),
            closing: AtomicBool::new(false),
            sent: AtomicU64::new(0),
            dropped: AtomicU64::new(0),
        }
    }

    /// A full queue loses its oldest message, one per new one, and counts
    /// each: a viewer that catches up sees the newest data.
    #[test]
    fn a_full_queue_drops_the_oldest_and_counts() {
        let c = client(3);
        for t in 0..5 {
            c.push(Out::Time(t));
        }
        let kept: Vec<u64> = c
            .queue
            .lock()
            .unwrap()
            .iter()
            .map(|o| match o {
                Out::Time(t) => *t,
                Out::Data { .. } => unreachable!(),
            })
            .collect();
        assert_eq!(kept, vec![2, 3, 4]);
        assert_eq!(c.stats().1.dropped, 2);
    }

    #[test]
    fn options_are_checked() {
        let ok = LiveOptions::default();
        assert!(ok.validate().is_ok());
        for bad in [
            LiveOptions {
                every_ticks: 0,
                ..ok
            },
            LiveOptions {
                every_ticks: 1001,
                ..ok
            },
            LiveOptions {
                client_queue: 15,
                ..ok
            },
        ] {
            let e = bad.validate().unwrap_err().to_string();
            assert!(e.contains("allowed"), "{e}");
        }
    }

    /// Channel ids are the table's order from 1, the ids the advertisement uses.
    #[test]
    fn channel_ids_follow_the_table() {
        for (i, c) in CHANNELS.iter().enumerate() {
            assert_eq!(channel_id(c), Some(i as u64 + 1));
        }
        let adv: serde_json::Value = serde_json::from_str(&advertisement().unwrap()).unwrap();
        let chans = adv["channels"].as_array().unwrap();
        assert_eq!(chans.len(), CHANNELS.len());
        for (ch, spec) in chans.iter().zip(CHANNELS) {
            assert_eq!(ch["id"], channel_id(spec).unwrap());
            assert_eq!(ch["topic"], spec.topic);
        }
    }
}
