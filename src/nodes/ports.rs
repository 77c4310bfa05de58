//! Named ports: [`ports!`] declares a node's inputs once, in order, and derives from that list
//! the index of every port (an associated `const usize`), the port count and the `[Port; N]`
//! array the [`NodeDef`](super::NodeDef) lists. A kernel reads `f.float(Ramp::T)` and a
//! builder `args.name(Ramp::INTERPOLATION)`: the names are constants, so a read compiles to
//! the same fixed index a literal would, with no lookup at run time.
//!
//! Port groups compose: a group is itself declared with `ports!`, and a node includes it as
//! `NAME: Group`, which reserves `Group::COUNT` consecutive ports and makes `Node::NAME` the
//! index of the group's first port (so the group's own code reads `first + Group::PORT`).
//!
//! ```ignore
//! ports! {
//!     /// The inputs of `ramp`.
//!     struct Ramp {
//!         T = Port::new("t", F, Default::Required, "the driver"),
//!         INTERPOLATION = lookup::INTERPOLATION,
//!         BALANCE: RampBalance,
//!     }
//! }
//! // Ramp::T == 0, Ramp::INTERPOLATION == 1, Ramp::BALANCE == 2, Ramp::COUNT == 2 + 6
//! ```

use super::{Default, Port, PortType};
use crate::types::Type;

/// Declares a set of named ports; see the [module docs](self).
macro_rules! ports {
    ($(#[$meta:meta])* $vis:vis struct $name:ident { $($body:tt)* }) => {
        $(#[$meta])*
        #[derive(Clone, Copy, Debug)]
        $vis struct $name;

        #[allow(dead_code)]
        impl $name {
            $crate::nodes::ports::ports!(@item $vis, 0usize; []; $($body)*);
        }
    };
    // One port: `NAME = port_expression`.
    (@item $vis:vis, $at:expr; [$($part:expr,)*];
        $(#[$meta:meta])* $id:ident = $port:expr $(, $($rest:tt)*)?) => {
        $(#[$meta])*
        $vis const $id: usize = $at;
        $crate::nodes::ports::ports!(@item $vis, $at + 1; [$($part,)* &[$port],]; $($($rest)*)?);
    };
    // A group of ports: `NAME: Group` (the index of its first port).
    (@item $vis:vis, $at:expr; [$($part:expr,)*];
        $(#[$meta:meta])* $id:ident : $group:ident $(, $($rest:tt)*)?) => {
        $(#[$meta])*
        $vis const $id: usize = $at;
        $crate::nodes::ports::ports!(
            @item $vis, $at + $group::COUNT; [$($part,)* &$group::PORTS,]; $($($rest)*)?
        );
    };
    (@item $vis:vis, $at:expr; [$($part:expr,)*];) => {
        /// Number of ports.
        $vis const COUNT: usize = $at;
        /// The ports in index order.
        $vis const PORTS: [$crate::nodes::Port; $at] =
            $crate::nodes::ports::concat(&[$($part),*]);
    };
}
pub(crate) use ports;

/// The ports of `parts` in order, as one array of exactly `N` (checked at compile time).
pub const fn concat<const N: usize>(parts: &[&[Port]]) -> [Port; N] {
    const HOLE: Port = Port::new("", PortType::Fixed(Type::Float), Default::Required, "");
    let mut out = [HOLE; N];
    let mut n = 0;
    let mut i = 0;
    while i < parts.len() {
        let mut j = 0;
        while j < parts[i].len() {
            out[n] = parts[i][j];
            n += 1;
            j += 1;
        }
        i += 1;
    }
    assert!(n == N, "a port list's length differs from its count");
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    const F: PortType = PortType::Fixed(Type::Float);

    ports! {
        struct Pair {
            A = Port::new("a", F, Default::Float(1.0), "first"),
            B = Port::new("b", F, Default::Float(2.0), "second"),
        }
    }

    ports! {
        struct Node {
            X = Port::new("x", F, Default::Required, "own"),
            PAIR: Pair,
            Y = Port::new("y", F, Default::Float(0.0), "after the group"),
        }
    }

    #[test]
    fn indices_counts_and_groups_are_derived() {
        assert_eq!((Pair::A, Pair::B, Pair::COUNT), (0, 1, 2));
        assert_eq!((Node::X, Node::PAIR, Node::Y, Node::COUNT), (0, 1, 3, 4));
        let names: Vec<&str> = Node::PORTS.iter().map(|p| p.name).collect();
        assert_eq!(names, ["x", "a", "b", "y"]);
        assert_eq!(
            Node::PORTS[Node::PAIR + Pair::B].default,
            Default::Float(2.0)
        );
    }
}
