//! Where the sample loop meets the tape: each traced value is looked up in the tile's record
//! first and recorded after it is traced. Without a tape every hook simply traces.

use crate::trace::Hit;

use super::super::context::Machines;
use super::tape::{Found, Key, TileTape, NONE};

impl Machines<'_> {
    /// Gives the thread the tape of the tile it renders next (or none).
    pub(crate) fn load_tape(&self, tape: Option<TileTape>) {
        let mut tape = tape;
        if let Some(t) = &mut tape {
            t.rewind();
        }
        *self.tape.borrow_mut() = tape;
    }

    /// Takes back the tape of the tile just rendered.
    pub(crate) fn unload_tape(&self) -> Option<TileTape> {
        self.tape.borrow_mut().take()
    }

    /// Begins the next pixel of the tile; true (and `hits` filled) when it was recorded.
    pub(crate) fn recorded_pixel(&self, spp: usize, hits: &mut Vec<Option<Hit>>) -> bool {
        let mut tape = self.tape.borrow_mut();
        let Some(recorded) = tape.as_mut().and_then(|t| t.pixel(spp)) else {
            return false;
        };
        hits.extend_from_slice(recorded);
        true
    }

    /// Records the camera hits of the pixel just begun.
    pub(crate) fn record_pixel(&self, hits: &[Option<Hit>]) {
        if let Some(t) = self.tape.borrow_mut().as_mut() {
            t.record_pixel(hits);
        }
    }

    /// The record node of a hit shaded at `depth` for sample `sample` of the pixel.
    pub(crate) fn open(&self, depth: u32, sample: u32) -> u32 {
        self.tape
            .borrow_mut()
            .as_mut()
            .map_or(NONE, |t| t.open(depth, sample))
    }

    /// The value at `key` of `node`: recorded, or traced by `trace` and recorded.
    pub(crate) fn remember(&self, node: u32, key: Key, trace: impl FnOnce() -> f32) -> f32 {
        if node == NONE {
            return trace();
        }
        if let Some(v) = self.tape.borrow().as_ref().and_then(|t| t.float(node, key)) {
            return v;
        }
        // Traced with the tape released: a trace may shade a reflection, which records too.
        let v = trace();
        if let Some(t) = self.tape.borrow_mut().as_mut() {
            t.put_float(node, key, v);
        }
        v
    }

    /// The probe at `key` of `node`: recorded, or traced by `trace` and recorded.
    pub(crate) fn probe(&self, node: u32, key: Key, trace: impl FnOnce() -> Found) -> Found {
        if node == NONE {
            return trace();
        }
        if let Some(f) = self.tape.borrow().as_ref().and_then(|t| t.probe(node, key)) {
            return f;
        }
        let f = trace();
        if let Some(t) = self.tape.borrow_mut().as_mut() {
            t.put_probe(node, key, f);
        }
        f
    }

    /// The reflected hit of `node`: recorded, or traced by `trace` and recorded. Either way
    /// the reflected hit's shading (the next one opened at a depth > 0) gets its node.
    pub(crate) fn mirror(&self, node: u32, trace: impl FnOnce() -> Option<Hit>) -> Option<Hit> {
        if node == NONE {
            return trace();
        }
        if let Some(h) = self.tape.borrow_mut().as_mut().and_then(|t| t.mirror(node)) {
            return h;
        }
        let h = trace();
        if let Some(t) = self.tape.borrow_mut().as_mut() {
            t.put_mirror(node, h);
        }
        h
    }
}
