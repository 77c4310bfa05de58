//! A call of a registry node: arguments matched to ports (by position or name), variadic
//! entries (stops, positional, records), each port's value built from its argument or default.

use super::hints::{record_signature, signature};
use super::scope::Scope;
use super::{Builder, Val};
use crate::graph::{ports_of, Source, MAX_ENTRIES};
use crate::lang::ast::{Arg, Expr, ExprKind, Stop};
use crate::lang::{Diagnostic, FileId, Span};
use crate::nodes::{
    self, Default as PortDefault, NodeDef, Port, PortType, Variadic, VariadicSyntax,
};
use crate::types::{Type, Value};

/// An argument expression and where the whole argument was written.
type Slot<'a> = Option<(&'a Expr, Span)>;

/// A built input: its value, its type, where it was written (none for a default).
pub(super) type Built = (Source, Type, Option<Span>);

impl Builder<'_> {
    /// Matches arguments to ports, builds inputs, checks types and adds the node.
    pub(super) fn node_call(
        &mut self,
        file: FileId,
        def: &'static NodeDef,
        args: &[Arg],
        stops: Option<&[Stop]>,
        span: Span,
        scope: &mut Scope,
    ) -> Val {
        let mut ok = true;
        let (slots, extra) = self.fixed_slots(def, args, &mut ok);
        let entries = self.entries(def, &extra, stops, span, &mut ok);
        let flat: Vec<Slot> = slots
            .into_iter()
            .chain(entries.iter().flatten().copied())
            .collect();
        let ports: Vec<&Port> = ports_of(def, entries.len()).collect();
        let mut built = Vec::with_capacity(ports.len());
        for (port, slot) in ports.iter().zip(&flat) {
            let b = match slot {
                Some((e, _)) => self.port_value(file, def, port, e, scope),
                None => self.port_default(file, def, port, span, scope),
            };
            ok &= b.is_some();
            built.push(b);
        }
        if !ok {
            return Val::Error;
        }
        let built: Vec<Built> = built.into_iter().map(Option::unwrap).collect();
        self.add_op(def, &ports, built, entries.len(), span)
    }

    /// Fills the fixed ports from positional and named arguments; returns the positional
    /// arguments past them (variadic entries).
    fn fixed_slots<'a>(
        &mut self,
        def: &NodeDef,
        args: &'a [Arg],
        ok: &mut bool,
    ) -> (Vec<Slot<'a>>, Vec<&'a Arg>) {
        let fixed = def.inputs.len();
        let listed = def
            .variadic
            .is_some_and(|v| v.syntax != VariadicSyntax::Stops);
        // With positional or record entries (`bspline(t, c0, c1, ..., degree: 2)`,
        // `layeredTexture(layer(a), layer(b))`), positional arguments fill only the leading
        // required ports; optional ones are given by name.
        let positional_fixed = if listed {
            def.inputs
                .iter()
                .take_while(|p| p.default == PortDefault::Required)
                .count()
        } else {
            fixed
        };
        let mut slots: Vec<Slot> = vec![None; fixed];
        let mut extra = Vec::new();
        let mut positional = 0;
        for a in args {
            match &a.name {
                None if positional < positional_fixed => {
                    slots[positional] = Some((&a.value, a.span));
                    positional += 1;
                }
                None if listed => extra.push(a),
                None => {
                    self.diags.push(
                        Diagnostic::error(
                            "E0240",
                            format!("too many arguments: `{}` takes {fixed}", def.name),
                        )
                        .at(a.span, "extra argument")
                        .hint(signature(def)),
                    );
                    *ok = false;
                }
                Some(n) => match def.input(&n.name) {
                    Some(i) if slots[i].is_some() => {
                        self.diags.push(
                            Diagnostic::error("E0242", format!("`{}` is given twice", n.name))
                                .at(n.span, "given again here")
                                .hint("give each argument once, by position or by name"),
                        );
                        *ok = false;
                    }
                    Some(i) => slots[i] = Some((&a.value, a.span)),
                    None => {
                        self.unknown_argument(n, def.inputs.iter().map(|p| p.name), def.name);
                        *ok = false;
                    }
                },
            }
        }
        (slots, extra)
    }

    /// The variadic entries: a stops block, extra positional arguments, or record calls.
    fn entries<'a>(
        &mut self,
        def: &NodeDef,
        extra: &[&'a Arg],
        stops: Option<&'a [Stop]>,
        span: Span,
        ok: &mut bool,
    ) -> Vec<Vec<Slot<'a>>> {
        let mut entries: Vec<Vec<Slot>> = Vec::new();
        match (def.variadic, stops) {
            (Some(v), Some(stops)) if v.syntax == VariadicSyntax::Stops => {
                for s in stops {
                    entries.push(vec![
                        Some((&s.position, s.position.span)),
                        Some((&s.value, s.value.span)),
                    ]);
                }
            }
            (_, Some(stops)) => {
                let at = stops.first().map_or(span, |s| s.span);
                self.diags.push(
                    Diagnostic::error("E0243", format!("`{}` takes no stops block", def.name))
                        .at(at, "unexpected stops")
                        .hint("only ramp-like nodes take `{ position: value }` entries"),
                );
                *ok = false;
            }
            _ => {}
        }
        let Some(v) = def.variadic else {
            return entries;
        };
        match v.syntax {
            VariadicSyntax::Positional => {
                entries.extend(extra.iter().map(|a| vec![Some((&a.value, a.span))]));
            }
            VariadicSyntax::Record(record) => {
                for a in extra {
                    if let Some(e) = self.record_entry(def, v, record, a, ok) {
                        entries.push(e);
                    }
                }
            }
            VariadicSyntax::Stops => {}
        }
        if entries.len() > MAX_ENTRIES {
            let at = stops
                .and_then(|s| s.get(MAX_ENTRIES))
                .map(|s| s.span)
                .or_else(|| extra.get(MAX_ENTRIES).map(|a| a.span))
                .unwrap_or(span);
            self.diags.push(
                Diagnostic::error(
                    "E0247",
                    format!(
                        "`{}` takes at most {MAX_ENTRIES} {}; {} given",
                        def.name,
                        v.name,
                        entries.len()
                    ),
                )
                .at(at, "the first one too many")
                .hint("sample the curve more coarsely, or read it from an image"),
            );
            *ok = false;
            entries.truncate(MAX_ENTRIES);
        }
        if entries.len() < v.min {
            self.diags.push(
                Diagnostic::error(
                    "E0245",
                    format!("`{}` needs at least {} {}", def.name, v.min, v.name),
                )
                .at(span, format!("{} given", entries.len()))
                .hint(signature(def)),
            );
            *ok = false;
        }
        entries
    }

    /// One `record(field: value, ...)` entry; `None` (reported) when `a` is not one.
    fn record_entry<'a>(
        &mut self,
        def: &NodeDef,
        v: Variadic,
        record: &str,
        a: &'a Arg,
        ok: &mut bool,
    ) -> Option<Vec<Slot<'a>>> {
        let rargs = match &a.value.kind {
            ExprKind::Call {
                callee,
                args,
                stops: None,
                ..
            } if callee.name == record => args,
            _ => {
                self.diags.push(
                    Diagnostic::error(
                        "E0244",
                        format!("`{}` takes `{record}(...)` entries", def.name),
                    )
                    .at(a.value.span, format!("expected `{record}(...)`"))
                    .hint(record_signature(record, v.fields)),
                );
                *ok = false;
                return None;
            }
        };
        let mut fields: Vec<Slot> = vec![None; v.fields.len()];
        let mut pos = 0;
        for ra in rargs {
            let slot = match &ra.name {
                None => {
                    pos += 1;
                    if pos > v.fields.len() {
                        self.diags.push(
                            Diagnostic::error(
                                "E0240",
                                format!("too many arguments: `{record}` takes {}", v.fields.len()),
                            )
                            .at(ra.span, "extra argument")
                            .hint(record_signature(record, v.fields)),
                        );
                        *ok = false;
                        continue;
                    }
                    pos - 1
                }
                Some(n) => match v.fields.iter().position(|f| f.name == n.name) {
                    Some(i) => i,
                    None => {
                        self.unknown_argument(n, v.fields.iter().map(|f| f.name), record);
                        *ok = false;
                        continue;
                    }
                },
            };
            fields[slot] = Some((&ra.value, ra.span));
        }
        Some(fields)
    }

    /// The value of a port no argument gave: its default, or a context node, or an error.
    fn port_default(
        &mut self,
        file: FileId,
        def: &NodeDef,
        port: &Port,
        span: Span,
        scope: &mut Scope,
    ) -> Option<Built> {
        match port.default {
            PortDefault::Required => {
                self.diags.push(
                    Diagnostic::error(
                        "E0246",
                        format!("`{}` needs its `{}` argument", def.name, port.name),
                    )
                    .at(span, format!("`{}` missing", port.name))
                    .hint(signature(def)),
                );
                None
            }
            PortDefault::Context(name) => {
                let ctx_def = nodes::find(name).expect("context defaults name registered nodes");
                match self.node_call(file, ctx_def, &[], None, span, scope) {
                    Val::One(s, t) => Some((s, t, None)),
                    Val::Many(o) => o.first().map(|(_, s, t)| (s.clone(), *t, None)),
                    _ => None,
                }
            }
            d => d.value().map(|v| {
                let t = v.ty();
                (Source::Const(v), t, None)
            }),
        }
    }

    /// The value for one port from its argument expression.
    fn port_value(
        &mut self,
        file: FileId,
        def: &NodeDef,
        port: &Port,
        e: &Expr,
        scope: &mut Scope,
    ) -> Option<Built> {
        if let PortType::Enum(names) = port.ty {
            return self.enum_value(def, port, names, e);
        }
        let want = match port.ty {
            PortType::Fixed(t) => Some(t),
            _ => None,
        };
        let e = if want == Some(Type::Texture) {
            self.texture_file(def, e)?
        } else {
            e
        };
        let v = self.expr(file, e, scope, Some(port.ty));
        let (src, ty) = self.single(v, want, e.span)?;
        Some((src, ty, Some(e.span)))
    }

    /// In a texture port, `image("t.png")` names the file to sample, not a colour.
    fn texture_file<'e>(&mut self, def: &NodeDef, e: &'e Expr) -> Option<&'e Expr> {
        let ExprKind::Call {
            callee,
            args,
            stops: None,
            ..
        } = &e.kind
        else {
            return Some(e);
        };
        if !matches!(callee.name.as_str(), "image" | "file") {
            return Some(e);
        }
        match args.as_slice() {
            [a] if a.name.as_ref().is_none_or(|n| n.name == "file") => Some(&a.value),
            _ => {
                self.diags.push(
                    Diagnostic::error(
                        "E0232",
                        format!(
                            "`{}` samples the texture itself: give `image` only its file",
                            def.name
                        ),
                    )
                    .at(e.span, "options of `image` have no effect here")
                    .hint(format!(
                        "write `image(\"file.png\")` and set filter, wrap or colorspace on `{}`",
                        def.name
                    )),
                );
                None
            }
        }
    }

    /// An enum port's value: a bare name or a string among `names`.
    fn enum_value(
        &mut self,
        def: &NodeDef,
        port: &Port,
        names: &[&str],
        e: &Expr,
    ) -> Option<Built> {
        let name = match &e.kind {
            ExprKind::Ident(id) => Some(id.name.as_str()),
            ExprKind::Str(s) => Some(s.as_str()),
            _ => None,
        };
        if let Some(n) = name.filter(|n| names.contains(n)) {
            return Some((
                Source::Const(Value::Enum(n.to_string())),
                Type::Enum,
                Some(e.span),
            ));
        }
        let written = name.map_or_else(|| "this".to_string(), |n| format!("`{n}`"));
        let hint = name
            .and_then(|n| nodes::closest(n, names.iter().copied()))
            .map(|s| format!("did you mean `{s}`?"))
            .unwrap_or_else(|| format!("choose one of {}", names.join(", ")));
        self.diags.push(
            Diagnostic::error(
                "E0231",
                format!(
                    "{written} is not a valid `{}` for `{}`",
                    port.name, def.name
                ),
            )
            .at(e.span, format!("expected one of {}", names.join(", ")))
            .hint(hint),
        );
        None
    }
}
