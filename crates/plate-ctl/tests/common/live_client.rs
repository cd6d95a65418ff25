//! A Foxglove WebSocket client written from the protocol's text, not from
//! the server's code: it asks for the `foxglove.websocket.v1` subprotocol,
//! reads the `serverInfo` and `advertise` JSON, sends `subscribe` /
//! `unsubscribe` JSON ops, and parses the binary frames by hand (opcode 1
//! message data: u32 subscription id, u64 log time, payload; opcode 2 time:
//! u64), all little-endian. Used by tests/live.rs and examples/live_client.rs.
#![allow(dead_code)]

use std::collections::BTreeMap;
use std::io::ErrorKind;
use std::net::{SocketAddr, TcpStream};
use std::time::Duration;

use serde_json::{Value, json};
use tokio_tungstenite::tungstenite::client::IntoClientRequest;
use tokio_tungstenite::tungstenite::http::HeaderValue;
use tokio_tungstenite::tungstenite::{self, Message, WebSocket};

/// One thing the server sent.
#[derive(Debug, Clone, PartialEq)]
pub enum Frame {
    /// A message of a subscribed channel.
    Data {
        /// Its topic (from the subscription).
        topic: String,
        /// Its log time \[ns\].
        log_time: u64,
        /// The encoded message.
        payload: Vec<u8>,
    },
    /// The server's time \[ns\].
    Time(u64),
    /// A JSON op (e.g. a status).
    Json(Value),
}

/// A connected client.
pub struct LiveClient {
    ws: WebSocket<TcpStream>,
    /// The `serverInfo` op.
    pub server_info: Value,
    /// The advertised channels (the `channels` of the `advertise` op).
    pub channels: Vec<Value>,
    subs: BTreeMap<u32, String>,
    next_sub: u32,
}

impl LiveClient {
    /// Connects to `ws://addr`; `recv_buffer` sets the socket's receive
    /// buffer first (a small one makes a stalled client stall sooner).
    pub fn connect(addr: SocketAddr, recv_buffer: Option<usize>) -> Self {
        let sock = socket2::Socket::new(
            socket2::Domain::for_address(addr),
            socket2::Type::STREAM,
            None,
        )
        .unwrap();
        if let Some(b) = recv_buffer {
            sock.set_recv_buffer_size(b).unwrap();
        }
        sock.connect_timeout(&addr.into(), Duration::from_secs(10))
            .unwrap();
        let stream: TcpStream = sock.into();
        stream
            .set_read_timeout(Some(Duration::from_secs(30)))
            .unwrap();
        let mut req = format!("ws://{addr}").into_client_request().unwrap();
        req.headers_mut().insert(
            "sec-websocket-protocol",
            HeaderValue::from_static("foxglove.websocket.v1"),
        );
        let (mut ws, resp) = tungstenite::client::client(req, stream).unwrap();
        assert_eq!(
            resp.headers()
                .get("sec-websocket-protocol")
                .map(|v| v.to_str().unwrap()),
            Some("foxglove.websocket.v1"),
            "the server must accept the subprotocol"
        );
        let server_info = read_json(&mut ws);
        assert_eq!(server_info["op"], "serverInfo", "{server_info}");
        let adv = read_json(&mut ws);
        assert_eq!(adv["op"], "advertise", "{adv}");
        let channels = adv["channels"].as_array().unwrap().clone();
        Self {
            ws,
            server_info,
            channels,
            subs: BTreeMap::new(),
            next_sub: 1,
        }
    }

    /// The advertised channel of `topic`.
    pub fn channel(&self, topic: &str) -> &Value {
        self.channels
            .iter()
            .find(|c| c["topic"] == topic)
            .unwrap_or_else(|| panic!("{topic} is not advertised"))
    }

    /// Subscribes to `topics`; returns their subscription ids.
    pub fn subscribe(&mut self, topics: &[&str]) -> Vec<u32> {
        let mut subs = Vec::new();
        let mut ids = Vec::new();
        for t in topics {
            let id = self.next_sub;
            self.next_sub += 1;
            subs.push(json!({"id": id, "channelId": self.channel(t)["id"]}));
            self.subs.insert(id, t.to_string());
            ids.push(id);
        }
        let op = json!({"op": "subscribe", "subscriptions": subs});
        self.ws.send(Message::text(op.to_string())).unwrap();
        ids
    }

    /// Subscribes to every advertised channel.
    pub fn subscribe_all(&mut self) -> Vec<u32> {
        let topics: Vec<String> = self
            .channels
            .iter()
            .map(|c| c["topic"].as_str().unwrap().to_string())
            .collect();
        let refs: Vec<&str> = topics.iter().map(|s| s.as_str()).collect();
        self.subscribe(&refs)
    }

    /// Ends subscriptions.
    pub fn unsubscribe(&mut self, ids: &[u32]) {
        let op = json!({"op": "unsubscribe", "subscriptionIds": ids});
        self.ws.send(Message::text(op.to_string())).unwrap();
    }

    /// The next frame, or `None` once the server closed the connection.
    pub fn next(&mut self) -> Option<Frame> {
        loop {
            let msg = match self.ws.read() {
                Ok(m) => m,
                Err(tungstenite::Error::ConnectionClosed | tungstenite::Error::AlreadyClosed) => {
                    return None;
                }
                Err(tungstenite::Error::Io(e)) if e.kind() == ErrorKind::ConnectionReset => {
                    return None;
                }
                Err(e) => panic!("websocket read: {e}"),
            };
            match msg {
                Message::Binary(b) => {
                    let b = &b[..];
                    match b[0] {
                        1 => {
                            let sub = u32::from_le_bytes(b[1..5].try_into().unwrap());
                            let log_time = u64::from_le_bytes(b[5..13].try_into().unwrap());
                            let Some(topic) = self.subs.get(&sub) else {
                                // sent before an unsubscribe took effect
                                continue;
                            };
                            return Some(Frame::Data {
                                topic: topic.clone(),
                                log_time,
                                payload: b[13..].to_vec(),
                            });
                        }
                        2 => {
                            return Some(Frame::Time(u64::from_le_bytes(
                                b[1..9].try_into().unwrap(),
                            )));
                        }
                        op => panic!("unknown binary opcode {op}"),
                    }
                }
                Message::Text(t) => return Some(Frame::Json(serde_json::from_str(&t).unwrap())),
                Message::Close(_) => {
                    // Send the Close reply tungstenite queued, as a client
                    // should, so the server need not wait for it.
                    let _ = self.ws.flush();
                    return None;
                }
                _ => continue,
            }
        }
    }

    /// Closes the connection.
    pub fn close(mut self) {
        let _ = self.ws.close(None);
        while self.ws.read().is_ok() {}
    }
}

fn read_json(ws: &mut WebSocket<TcpStream>) -> Value {
    match ws.read().unwrap() {
        Message::Text(t) => serde_json::from_str(&t).unwrap(),
        m => panic!("expected a JSON op, got {m:?}"),
    }
}

/// Reads the child's stderr until the live server says where it listens;
/// the rest of stderr is collected by the returned thread.
pub fn live_addr(
    stderr: std::process::ChildStderr,
) -> (SocketAddr, std::thread::JoinHandle<String>) {
    use std::io::BufRead;
    let mut lines = std::io::BufReader::new(stderr).lines();
    let mut seen = String::new();
    loop {
        let line = lines
            .next()
            .unwrap_or_else(|| panic!("no live address printed; stderr:\n{seen}"))
            .unwrap();
        seen.push_str(&line);
        seen.push('\n');
        if let Some(rest) = line.split("server on ws://").nth(1) {
            let addr = rest.split_whitespace().next().unwrap().parse().unwrap();
            let rest = std::thread::spawn(move || {
                let mut s = seen;
                for l in lines.map_while(Result::ok) {
                    s.push_str(&l);
                    s.push('\n');
                }
                s
            });
            return (addr, rest);
        }
    }
}
