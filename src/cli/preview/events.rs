//! Server-sent events to every open page: each event goes to every subscriber, and the
//! latest signature, frame and error are replayed to a page that connects later.

use std::sync::mpsc::{channel, Receiver, Sender};
use std::sync::Mutex;

use serde_json::Value as Json;

#[derive(Default)]
struct Latest {
    signature: Option<String>,
    frame: Option<String>,
    /// Cleared by the next frame: the page shows an error until an image replaces it.
    error: Option<String>,
}

#[derive(Default)]
pub struct Hub {
    clients: Mutex<Vec<Sender<String>>>,
    latest: Mutex<Latest>,
}

/// One event in the text/event-stream format (`data` is one line of JSON).
fn event(kind: &str, data: &Json) -> String {
    format!("event: {kind}\ndata: {data}\n\n")
}

impl Hub {
    /// The graph's parameters and viewable values changed (or may have).
    pub fn signature(&self, data: &Json) {
        let e = event("signature", data);
        self.lock().signature = Some(e.clone());
        self.send(e);
    }

    /// A rendered pass.
    pub fn frame(&self, data: &Json) {
        let e = event("frame", data);
        let mut l = self.lock();
        l.frame = Some(e.clone());
        l.error = None;
        drop(l);
        self.send(e);
    }

    /// Diagnostics: the page keeps the last image, dimmed.
    pub fn error(&self, data: &Json) {
        let e = event("failure", data);
        self.lock().error = Some(e.clone());
        self.send(e);
    }

    /// A new page: the state so far, then every event from now on.
    pub fn subscribe(&self) -> Receiver<String> {
        let (tx, rx) = channel();
        let mut clients = self.clients.lock().unwrap_or_else(|e| e.into_inner());
        let l = self.lock();
        for e in [&l.signature, &l.frame, &l.error].into_iter().flatten() {
            let _ = tx.send(e.clone());
        }
        clients.push(tx);
        rx
    }

    fn lock(&self) -> std::sync::MutexGuard<'_, Latest> {
        self.latest.lock().unwrap_or_else(|e| e.into_inner())
    }

    /// Sends to every page still listening, dropping the ones that went away.
    fn send(&self, e: String) {
        let mut clients = self.clients.lock().unwrap_or_else(|e| e.into_inner());
        clients.retain(|c| c.send(e.clone()).is_ok());
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn a_late_page_gets_the_signature_the_frame_and_a_pending_error() {
        let hub = Hub::default();
        hub.signature(&json!({"params": []}));
        hub.frame(&json!({"gen": 1}));
        hub.error(&json!({"gen": 2}));
        let rx = hub.subscribe();
        let got: Vec<String> = rx.try_iter().collect();
        assert_eq!(
            got,
            vec![
                "event: signature\ndata: {\"params\":[]}\n\n",
                "event: frame\ndata: {\"gen\":1}\n\n",
                "event: failure\ndata: {\"gen\":2}\n\n",
            ]
        );
        hub.frame(&json!({"gen": 3}));
        assert_eq!(rx.try_iter().count(), 1);
        assert_eq!(
            hub.subscribe().try_iter().count(),
            2,
            "the error was cleared"
        );
    }
}
