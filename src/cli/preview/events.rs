//! Server-sent events to every open page: each event goes to every subscriber, and the
//! latest signature, frame and error are replayed to a page that connects later.
//!
//! A page that stops reading must not make the preview hold every frame for it: each page
//! has a queue of at most one unsent event of each kind (a newer frame replaces an unsent
//! older one, which no page needs once the newer is there), and the number of pages is
//! capped.

use std::collections::VecDeque;
use std::sync::{Arc, Condvar, Mutex};
use std::time::Duration;

use serde_json::Value as Json;

/// Pages that may follow the events at once; more are refused (a page needs one).
pub const MAX_CLIENTS: usize = 16;

#[derive(Default)]
struct Latest {
    signature: Option<Event>,
    frame: Option<Event>,
    /// Cleared by the next frame: the page shows an error until an image replaces it.
    error: Option<Event>,
}

/// One event in the text/event-stream format (`data` is one line of JSON), and its kind.
#[derive(Clone, Debug)]
struct Event {
    kind: &'static str,
    text: String,
}

fn event(kind: &'static str, data: &Json) -> Event {
    Event {
        kind,
        text: format!("event: {kind}\ndata: {data}\n\n"),
    }
}

/// The unsent events of one page.
#[derive(Default)]
struct Queue {
    events: Mutex<VecDeque<Event>>,
    ready: Condvar,
}

impl Queue {
    /// Queues `e` in place of an unsent event of its kind.
    fn push(&self, e: Event) {
        let mut q = lock(&self.events);
        q.retain(|old| old.kind != e.kind);
        q.push_back(e);
        self.ready.notify_one();
    }
}

#[derive(Default)]
pub struct Hub {
    clients: Mutex<Vec<Arc<Queue>>>,
    latest: Mutex<Latest>,
}

/// A page's place in the hub; dropping it leaves.
pub struct Subscription<'a> {
    hub: &'a Hub,
    queue: Arc<Queue>,
}

impl Subscription<'_> {
    /// The next event, or `None` after `wait` without one.
    pub fn next(&self, wait: Duration) -> Option<String> {
        let q = lock(&self.queue.events);
        let (mut q, _) = self
            .queue
            .ready
            .wait_timeout_while(q, wait, |q| q.is_empty())
            .unwrap_or_else(|e| e.into_inner());
        q.pop_front().map(|e| e.text)
    }

    /// How many events wait to be sent.
    #[cfg(test)]
    fn pending(&self) -> usize {
        lock(&self.queue.events).len()
    }
}

impl Drop for Subscription<'_> {
    fn drop(&mut self) {
        lock(&self.hub.clients).retain(|c| !Arc::ptr_eq(c, &self.queue));
    }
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

    /// A new page: the state so far, then every event from now on; `None` when
    /// [`MAX_CLIENTS`] pages follow already.
    pub fn subscribe(&self) -> Option<Subscription<'_>> {
        let mut clients = lock(&self.clients);
        if clients.len() >= MAX_CLIENTS {
            return None;
        }
        let queue = Arc::new(Queue::default());
        let l = self.lock();
        for e in [&l.signature, &l.frame, &l.error].into_iter().flatten() {
            queue.push(e.clone());
        }
        clients.push(queue.clone());
        Some(Subscription { hub: self, queue })
    }

    fn lock(&self) -> std::sync::MutexGuard<'_, Latest> {
        lock(&self.latest)
    }

    /// Queues `e` for every page.
    fn send(&self, e: Event) {
        for c in lock(&self.clients).iter() {
            c.push(e.clone());
        }
    }
}

fn lock<T>(m: &Mutex<T>) -> std::sync::MutexGuard<'_, T> {
    m.lock().unwrap_or_else(|e| e.into_inner())
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    fn drain(s: &Subscription) -> Vec<String> {
        std::iter::from_fn(|| s.next(Duration::ZERO)).collect()
    }

    #[test]
    fn a_late_page_gets_the_signature_the_frame_and_a_pending_error() {
        let hub = Hub::default();
        hub.signature(&json!({"params": []}));
        hub.frame(&json!({"gen": 1}));
        hub.error(&json!({"gen": 2}));
        let s = hub.subscribe().unwrap();
        assert_eq!(
            drain(&s),
            vec![
                "event: signature\ndata: {\"params\":[]}\n\n",
                "event: frame\ndata: {\"gen\":1}\n\n",
                "event: failure\ndata: {\"gen\":2}\n\n",
            ]
        );
        hub.frame(&json!({"gen": 3}));
        assert_eq!(drain(&s).len(), 1);
        assert_eq!(
            drain(&hub.subscribe().unwrap()).len(),
            2,
            "the error was cleared"
        );
    }

    #[test]
    fn a_page_that_does_not_read_keeps_only_the_newest_of_each_kind() {
        let hub = Hub::default();
        let s = hub.subscribe().unwrap();
        for gen in 0..1000 {
            hub.signature(&json!({"gen": gen}));
            hub.frame(&json!({"gen": gen}));
        }
        assert_eq!(s.pending(), 2);
        assert_eq!(
            drain(&s),
            [
                "event: signature\ndata: {\"gen\":999}\n\n",
                "event: frame\ndata: {\"gen\":999}\n\n"
            ]
        );
    }

    #[test]
    fn pages_past_the_cap_are_refused_until_one_leaves() {
        let hub = Hub::default();
        let mut pages: Vec<_> = (0..MAX_CLIENTS).map(|_| hub.subscribe().unwrap()).collect();
        assert!(hub.subscribe().is_none());
        pages.pop();
        assert!(hub.subscribe().is_some());
    }
}
