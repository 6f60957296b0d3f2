//! The graph's modules and parameters as the JSON the client builds its panel from.

use ferromol_core::Graph;
use serde_json::{json, Value};

/// `{"modules": [{"name", "type", "params": [{"path", "name", "description", "kind",
/// "value", "is_default"}]}]}` — `kind` is the parameter type with its bounds and options.
pub fn params_json(graph: &Graph) -> Value {
    let modules: Vec<Value> = graph
        .module_ids()
        .map(|id| {
            let name = graph.name(id);
            let params: Vec<Value> = graph
                .params(id)
                .into_iter()
                .map(|(spec, value, is_default)| {
                    json!({
                        "path": format!("::{name}::{}", spec.name),
                        "name": spec.name,
                        "description": spec.description,
                        "kind": serde_json::to_value(&spec.kind).unwrap_or(Value::Null),
                        "value": value.to_string_form(),
                        "is_default": is_default,
                    })
                })
                .collect();
            json!({"name": name, "type": graph.info(id).name, "params": params})
        })
        .collect();
    json!({ "modules": modules })
}
