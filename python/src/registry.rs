//! `nodes()`: the node registry as Python values (names, ports, defaults, docs), from the
//! same registry `shadetree nodes` prints.

use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use shadetree::graph::reference::{port_default, port_type, reference};
use shadetree::nodes::{self, Default, Port};

fn port<'py>(py: Python<'py>, p: &Port) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("name", p.name)?;
    d.set_item("type", port_type(p))?;
    d.set_item("default", port_default(p))?;
    d.set_item("doc", p.doc)?;
    Ok(d)
}

/// Every node of the registry, in its order: name, aliases, category, summary, doc,
/// reference (the text `shadetree nodes NAME` prints), inputs and outputs.
#[pyfunction]
#[pyo3(name = "nodes")]
pub fn registry(py: Python<'_>) -> PyResult<Bound<'_, PyList>> {
    let list = PyList::empty(py);
    for n in nodes::registry() {
        let d = PyDict::new(py);
        d.set_item("name", n.name)?;
        d.set_item("aliases", n.aliases.to_vec())?;
        d.set_item("category", n.category)?;
        d.set_item("summary", n.summary)?;
        d.set_item("doc", n.doc)?;
        d.set_item("reference", reference(n))?;
        let inputs = PyList::empty(py);
        for p in n.inputs {
            inputs.append(port(py, p)?)?;
        }
        d.set_item("inputs", inputs)?;
        if let Some(v) = &n.variadic {
            let fields = PyList::empty(py);
            for p in v.fields {
                fields.append(port(py, p)?)?;
            }
            let var = PyDict::new(py);
            var.set_item("name", v.name)?;
            var.set_item("fields", fields)?;
            var.set_item("min", v.min)?;
            d.set_item("variadic", var)?;
        } else {
            d.set_item("variadic", py.None())?;
        }
        let outputs = PyList::empty(py);
        for o in n.outputs {
            let od = PyDict::new(py);
            od.set_item("name", o.name)?;
            od.set_item(
                "type",
                port_type(&Port::new(o.name, o.ty, Default::Required, o.doc)),
            )?;
            od.set_item("doc", o.doc)?;
            outputs.append(od)?;
        }
        d.set_item("outputs", outputs)?;
        list.append(d)?;
    }
    Ok(list)
}
