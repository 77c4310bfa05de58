//! Importers: other tools' shading networks turned into `.shade` text.

pub mod maya;
