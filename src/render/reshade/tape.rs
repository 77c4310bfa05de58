//! What one tile of a traced frame recorded: per camera sample, the camera ray's hit and the
//! node of its shading; per node (one shaded hit), the ray-traced values its graph asked for,
//! keyed by the service and its arguments, so a re-shade with other parameters finds them
//! (and traces only what it asks for anew).
//!
//! A node's entries are a list threaded through one arena, so a tile holds a handful of
//! vectors, never one allocation per sample.

use std::mem::size_of;

use glam::Vec3;

use crate::trace::Hit;

/// No node: the hit is not recorded (no tape, or a tape that is not kept).
pub(crate) const NONE: u32 = u32::MAX;

/// What a recorded value answers: a service's traced part and its arguments (as bits).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Key {
    /// The fraction of light `i` blocked at the hit: `luminance`, `shadow` and `specular`
    /// are arithmetic on it. The only light-dependent key.
    LightShadow(u32),
    Ao(u32, u32),
    Outline(u32),
    Border(u32, u32),
    Seen([u32; 3]),
    /// The mirror-reflected ray's hit, and the node of its shading.
    Mirror,
    /// A background sample beside a silhouette: the probe that found an object.
    Line,
    /// A background sample under a stroke, at the strokes' reach (bits).
    Stroke(u32),
}

impl Key {
    /// Whether a change of the lights makes the value stale.
    fn lights(self) -> bool {
        matches!(self, Key::LightShadow(_))
    }
}

/// A probe or reflected ray's closest hit, with the ray (origin, direction) that found it.
pub(crate) type Found = Option<(Hit, Vec3, Vec3)>;

#[derive(Clone, Copy, Debug)]
enum Value {
    Float(f32),
    /// An index into `found` (or [`NONE`]: nothing was hit).
    Found(u32),
    /// The reflected ray's hit (an index into `found`, or [`NONE`]) and its node.
    Mirror(u32, u32),
}

#[derive(Clone, Copy, Debug)]
struct Entry {
    key: Key,
    value: Value,
    /// The lights changed since it was traced: traced again on its next ask.
    stale: bool,
    next: u32,
}

/// One tile's record. Samples are numbered pixel by pixel in the tile loop's order, then by
/// sample within the pixel.
#[derive(Default)]
pub(crate) struct TileTape {
    camera: Vec<Option<Hit>>,
    /// The node of each sample's shading at the camera (its hit, or its background probe's).
    roots: Vec<u32>,
    /// Each node's first entry.
    nodes: Vec<u32>,
    entries: Vec<Entry>,
    found: Vec<(Hit, Vec3, Vec3)>,
    /// The first sample of the pixel being shaded, and the pixels begun in this render.
    base: usize,
    pixels: usize,
    /// The node the next reflected hit's shading uses (set just before it is shaded).
    pending: u32,
}

impl TileTape {
    /// Starts a render of the tile: its pixels come again in the same order.
    pub(crate) fn rewind(&mut self) {
        self.base = 0;
        self.pixels = 0;
        self.pending = NONE;
    }

    /// Marks every light-dependent value stale.
    pub(crate) fn lights_changed(&mut self) {
        for e in &mut self.entries {
            e.stale |= e.key.lights();
        }
    }

    /// Bytes held.
    pub(crate) fn bytes(&self) -> usize {
        self.camera.capacity() * size_of::<Option<Hit>>()
            + (self.roots.capacity() + self.nodes.capacity()) * size_of::<u32>()
            + self.entries.capacity() * size_of::<Entry>()
            + self.found.capacity() * size_of::<(Hit, Vec3, Vec3)>()
    }

    /// Begins the next pixel of `spp` samples: its recorded camera hits, if it has any.
    pub(crate) fn pixel(&mut self, spp: usize) -> Option<&[Option<Hit>]> {
        self.base = self.pixels * spp;
        self.pixels += 1;
        self.camera.get(self.base..self.base + spp)
    }

    /// Records the camera hits of the pixel begun last (which had none), one node each.
    pub(crate) fn record_pixel(&mut self, hits: &[Option<Hit>]) {
        debug_assert_eq!(self.camera.len(), self.base);
        self.camera.extend_from_slice(hits);
        for _ in hits {
            let node = self.node();
            self.roots.push(node);
        }
    }

    fn node(&mut self) -> u32 {
        self.nodes.push(NONE);
        (self.nodes.len() - 1) as u32
    }

    /// The node of a hit shaded at `depth` for sample `sample` of the current pixel.
    pub(crate) fn open(&mut self, depth: u32, sample: u32) -> u32 {
        if depth == 0 {
            self.roots
                .get(self.base + sample as usize)
                .copied()
                .unwrap_or(NONE)
        } else {
            std::mem::replace(&mut self.pending, NONE)
        }
    }

    fn find(&self, node: u32, key: Key) -> Option<usize> {
        let mut e = self.nodes[node as usize];
        while e != NONE {
            let entry = &self.entries[e as usize];
            if entry.key == key {
                return Some(e as usize);
            }
            e = entry.next;
        }
        None
    }

    fn get(&self, node: u32, key: Key) -> Option<Value> {
        let e = &self.entries[self.find(node, key)?];
        (!e.stale).then_some(e.value)
    }

    fn put(&mut self, node: u32, key: Key, value: Value) {
        if let Some(i) = self.find(node, key) {
            self.entries[i].value = value;
            self.entries[i].stale = false;
            return;
        }
        let head = &mut self.nodes[node as usize];
        self.entries.push(Entry {
            key,
            value,
            stale: false,
            next: *head,
        });
        *head = (self.entries.len() - 1) as u32;
    }

    /// The recorded float at `key` of `node`.
    pub(crate) fn float(&self, node: u32, key: Key) -> Option<f32> {
        match self.get(node, key)? {
            Value::Float(v) => Some(v),
            _ => None,
        }
    }

    pub(crate) fn put_float(&mut self, node: u32, key: Key, v: f32) {
        self.put(node, key, Value::Float(v));
    }

    fn found_at(&self, i: u32) -> Found {
        (i != NONE).then(|| self.found[i as usize])
    }

    fn keep_found(&mut self, found: Found) -> u32 {
        found.map_or(NONE, |f| {
            self.found.push(f);
            (self.found.len() - 1) as u32
        })
    }

    /// The recorded probe at `key` of `node`.
    pub(crate) fn probe(&self, node: u32, key: Key) -> Option<Found> {
        match self.get(node, key)? {
            Value::Found(i) => Some(self.found_at(i)),
            _ => None,
        }
    }

    pub(crate) fn put_probe(&mut self, node: u32, key: Key, found: Found) {
        let i = self.keep_found(found);
        self.put(node, key, Value::Found(i));
    }

    /// The recorded reflected hit of `node`; a hit's shading (the next one opened at a
    /// depth > 0) opens its node.
    pub(crate) fn mirror(&mut self, node: u32) -> Option<Option<Hit>> {
        match self.get(node, Key::Mirror)? {
            Value::Mirror(found, child) => {
                self.pending = child;
                Some(self.found_at(found).map(|f| f.0))
            }
            _ => None,
        }
    }

    /// Records `node`'s reflected hit, and for a hit a new node for its shading, which the
    /// next reflected shading opens (a miss shades nothing).
    pub(crate) fn put_mirror(&mut self, node: u32, hit: Option<Hit>) {
        let found = self.keep_found(hit.map(|h| (h, Vec3::ZERO, Vec3::ZERO)));
        let child = if hit.is_some() { self.node() } else { NONE };
        self.put(node, Key::Mirror, Value::Mirror(found, child));
        self.pending = child;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn hit(t: f32) -> Hit {
        Hit {
            t,
            triangle: 3,
            u: 0.25,
            v: 0.5,
        }
    }

    #[test]
    fn a_pixel_is_recorded_once_and_read_back_in_the_same_order() {
        let mut tape = TileTape::default();
        tape.rewind();
        assert!(tape.pixel(2).is_none());
        tape.record_pixel(&[Some(hit(1.0)), None]);
        assert!(tape.pixel(2).is_none());
        tape.record_pixel(&[None, Some(hit(2.0))]);
        tape.rewind();
        assert_eq!(tape.pixel(2).unwrap(), &[Some(hit(1.0)), None]);
        assert_eq!(tape.open(0, 1), 1);
        assert_eq!(tape.pixel(2).unwrap(), &[None, Some(hit(2.0))]);
        assert_eq!(tape.open(0, 0), 2);
    }

    #[test]
    fn values_are_kept_by_key_and_light_changes_make_only_shadows_stale() {
        let mut tape = TileTape::default();
        tape.pixel(1);
        tape.record_pixel(&[Some(hit(1.0))]);
        let node = tape.open(0, 0);
        tape.put_float(node, Key::LightShadow(0), 0.5);
        tape.put_float(node, Key::Ao(8, 1.0f32.to_bits()), 0.25);
        assert_eq!(tape.float(node, Key::Ao(8, 2.0f32.to_bits())), None);
        tape.lights_changed();
        assert_eq!(tape.float(node, Key::LightShadow(0)), None);
        assert_eq!(tape.float(node, Key::Ao(8, 1.0f32.to_bits())), Some(0.25));
        // Traced again, the stale entry is overwritten, not added to.
        tape.put_float(node, Key::LightShadow(0), 0.75);
        assert_eq!(tape.float(node, Key::LightShadow(0)), Some(0.75));
        assert_eq!(tape.entries.len(), 2);
    }

    #[test]
    fn a_reflected_hit_opens_its_own_node() {
        let mut tape = TileTape::default();
        tape.pixel(1);
        tape.record_pixel(&[Some(hit(1.0))]);
        let node = tape.open(0, 0);
        tape.put_mirror(node, Some(hit(4.0)));
        let child = tape.open(1, 0);
        assert_ne!(child, NONE);
        assert_ne!(child, node);
        tape.put_float(child, Key::LightShadow(0), 1.0);
        assert_eq!(tape.open(1, 0), NONE);
        assert_eq!(tape.mirror(node), Some(Some(hit(4.0))));
        assert_eq!(tape.open(1, 0), child);
        assert_eq!(tape.float(child, Key::LightShadow(0)), Some(1.0));
    }

    #[test]
    fn a_reflected_miss_leaves_no_node_for_the_next_reflection() {
        let mut tape = TileTape::default();
        tape.pixel(2);
        tape.record_pixel(&[Some(hit(1.0)), Some(hit(2.0))]);
        let first = tape.open(0, 0);
        tape.put_mirror(first, None);
        assert_eq!(tape.mirror(first), Some(None));
        assert_eq!(tape.open(1, 1), NONE);
    }
}
