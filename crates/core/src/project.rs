//! Writing a graph as a Lua project file that `ferromol run` (or `mmLoadProject`) reads back.

use crate::graph::Graph;
use crate::param::ParamKind;

/// Quotes text as a Lua string literal that reads back byte for byte.
pub fn lua_string(text: &str) -> String {
    let mut out = String::with_capacity(text.len() + 2);
    out.push('"');
    for c in text.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            '\n' => out.push_str("\\n"),
            '\r' => out.push_str("\\r"),
            '\t' => out.push_str("\\t"),
            c if (c as u32) < 0x20 || c as u32 == 0x7f => {
                out.push_str(&format!("\\{:03}", c as u32))
            }
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

impl Graph {
    /// The graph as a Lua project: modules in creation order, then calls, then every parameter
    /// (buttons excepted). Loading the text and writing it again gives the same text.
    pub fn to_lua(&self) -> String {
        let mut out = String::from("-- ferromol project\n");
        let ids: Vec<_> = self.module_ids().collect();
        for &id in &ids {
            let name = lua_string(&format!("::{}", self.name(id)));
            let ty = lua_string(self.info(id).name);
            match self.view_graph(id) {
                Some(g) => {
                    out.push_str(&format!("mmCreateView({}, {ty}, {name})\n", lua_string(g)))
                }
                None => out.push_str(&format!("mmCreateModule({ty}, {name})\n")),
            }
        }
        if !self.calls().is_empty() {
            out.push('\n');
        }
        for c in self.calls() {
            out.push_str(&format!(
                "mmCreateCall({}, {}, {})\n",
                lua_string(c.call),
                lua_string(&self.caller_path(c.caller)),
                lua_string(&self.callee_path(c.callee))
            ));
        }
        for &id in &ids {
            let params = self.params(id);
            let settable: Vec<_> = params
                .iter()
                .filter(|(spec, _, _)| {
                    !matches!(spec.kind, ParamKind::Button { .. }) && !spec.hints.read_only
                })
                .collect();
            if settable.is_empty() {
                continue;
            }
            out.push('\n');
            for (spec, value, _) in settable {
                out.push_str(&format!(
                    "mmSetParamValue({}, {})\n",
                    lua_string(&format!("::{}::{}", self.name(id), spec.name)),
                    lua_string(&value.to_string_form())
                ));
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::lua_string;

    #[test]
    fn quoting() {
        assert_eq!(lua_string("a\"b\\c\nd"), r#""a\"b\\c\nd""#);
        assert_eq!(lua_string("\u{1}"), r#""\001""#);
    }
}
