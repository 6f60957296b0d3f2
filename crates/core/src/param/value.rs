//! Parameter values and the one string form every frontend shares.

use super::{Color, ParamError, ParamKind, ParamSpec, PathExistence, PathKind, TransferFunction};

/// The value of a parameter.
#[derive(Debug, Clone, PartialEq)]
pub enum ParamValue {
    /// Bool parameter.
    Bool(bool),
    /// Int parameter.
    Int(i64),
    /// Float parameter.
    Float(f64),
    /// Enum (option name), flex-enum, string or file path parameter.
    Text(String),
    /// Colour parameter.
    Color(Color),
    /// Vec2 parameter.
    Vec2([f32; 2]),
    /// Vec3 parameter.
    Vec3([f32; 3]),
    /// Vec4 parameter.
    Vec4([f32; 4]),
    /// Button: how often it has been pressed.
    Button(u64),
    /// Transfer-function parameter.
    Transfer(TransferFunction),
}

impl ParamValue {
    /// The string form (see the module docs); `parse(to_string_form())` gives the value back.
    pub fn to_string_form(&self) -> String {
        match self {
            ParamValue::Bool(b) => b.to_string(),
            ParamValue::Int(i) => i.to_string(),
            ParamValue::Float(f) => f.to_string(),
            ParamValue::Text(s) => s.clone(),
            ParamValue::Color(c) => c.to_hex(),
            ParamValue::Vec2(v) => join(v),
            ParamValue::Vec3(v) => join(v),
            ParamValue::Vec4(v) => join(v),
            ParamValue::Button(_) => String::new(),
            ParamValue::Transfer(t) => t.to_json(),
        }
    }

    /// Name of the value's type, for error messages.
    pub fn type_name(&self) -> &'static str {
        match self {
            ParamValue::Bool(_) => "bool",
            ParamValue::Int(_) => "int",
            ParamValue::Float(_) => "float",
            ParamValue::Text(_) => "text",
            ParamValue::Color(_) => "color",
            ParamValue::Vec2(_) => "vec2",
            ParamValue::Vec3(_) => "vec3",
            ParamValue::Vec4(_) => "vec4",
            ParamValue::Button(_) => "button",
            ParamValue::Transfer(_) => "transfer_function",
        }
    }
}

fn join(v: &[f32]) -> String {
    v.iter()
        .map(|x| x.to_string())
        .collect::<Vec<_>>()
        .join(";")
}

pub(super) fn serialize_as_string<S: serde::Serializer>(
    v: &ParamValue,
    s: S,
) -> Result<S::Ok, S::Error> {
    s.serialize_str(&v.to_string_form())
}

fn malformed(spec: &ParamSpec, text: &str) -> ParamError {
    ParamError::Malformed {
        param: spec.name.clone(),
        value: text.to_string(),
        expected: spec.kind.accepted_form(),
    }
}

fn out_of_range(spec: &ParamSpec, value: impl ToString) -> ParamError {
    ParamError::OutOfRange {
        param: spec.name.clone(),
        value: value.to_string(),
        expected: spec.kind.accepted_form(),
    }
}

fn floats<const N: usize>(spec: &ParamSpec, text: &str) -> Result<[f32; N], ParamError> {
    let parts: Vec<&str> = text.split(';').collect();
    if parts.len() != N {
        return Err(malformed(spec, text));
    }
    let mut out = [0.0; N];
    for (o, p) in out.iter_mut().zip(parts) {
        *o = p.trim().parse::<f32>().map_err(|_| malformed(spec, text))?;
        if !o.is_finite() {
            return Err(malformed(spec, text));
        }
    }
    Ok(out)
}

pub(super) fn parse(spec: &ParamSpec, text: &str) -> Result<ParamValue, ParamError> {
    let t = text.trim();
    let value = match &spec.kind {
        ParamKind::Bool => match t.to_ascii_lowercase().as_str() {
            "true" | "1" | "on" | "yes" => ParamValue::Bool(true),
            "false" | "0" | "off" | "no" => ParamValue::Bool(false),
            _ => return Err(malformed(spec, text)),
        },
        ParamKind::Int { .. } => ParamValue::Int(t.parse().map_err(|_| malformed(spec, text))?),
        ParamKind::Float { .. } => {
            let f: f64 = t.parse().map_err(|_| malformed(spec, text))?;
            if !f.is_finite() {
                return Err(malformed(spec, text));
            }
            ParamValue::Float(f)
        }
        ParamKind::Enum { options } => {
            let by_name = options.iter().find(|o| o.eq_ignore_ascii_case(t));
            // MegaMol projects also set enums by their index.
            let by_index = || t.parse::<usize>().ok().and_then(|i| options.get(i));
            match by_name.or_else(by_index) {
                Some(o) => ParamValue::Text(o.clone()),
                None => return Err(out_of_range(spec, text)),
            }
        }
        ParamKind::FlexEnum { .. } | ParamKind::String | ParamKind::FilePath { .. } => {
            ParamValue::Text(text.to_string())
        }
        ParamKind::Color => {
            ParamValue::Color(Color::parse(t).ok_or_else(|| malformed(spec, text))?)
        }
        ParamKind::Vec2 => ParamValue::Vec2(floats(spec, t)?),
        ParamKind::Vec3 => ParamValue::Vec3(floats(spec, t)?),
        ParamKind::Vec4 => ParamValue::Vec4(floats(spec, t)?),
        ParamKind::Button { .. } => ParamValue::Button(0),
        ParamKind::TransferFunction => {
            ParamValue::Transfer(TransferFunction::from_json(t).map_err(|e| {
                ParamError::Malformed {
                    param: spec.name.clone(),
                    value: text.to_string(),
                    expected: format!("{} ({e})", spec.kind.accepted_form()),
                }
            })?)
        }
    };
    check(spec, value)
}

pub(super) fn check(spec: &ParamSpec, value: ParamValue) -> Result<ParamValue, ParamError> {
    let wrong = |v: &ParamValue| ParamError::WrongType {
        param: spec.name.clone(),
        got: v.type_name().into(),
        expected: spec.kind.type_name().into(),
    };
    match (&spec.kind, value) {
        (ParamKind::Bool, v @ ParamValue::Bool(_)) => Ok(v),
        (ParamKind::Int { min, max }, ParamValue::Int(i)) => {
            if (*min..=*max).contains(&i) {
                Ok(ParamValue::Int(i))
            } else if spec.clamp {
                Ok(ParamValue::Int(i.clamp(*min, *max)))
            } else {
                Err(out_of_range(spec, i))
            }
        }
        (ParamKind::Float { min, max }, ParamValue::Float(f)) => {
            if !f.is_finite() {
                Err(out_of_range(spec, f))
            } else if (*min..=*max).contains(&f) {
                Ok(ParamValue::Float(f))
            } else if spec.clamp {
                Ok(ParamValue::Float(f.clamp(*min, *max)))
            } else {
                Err(out_of_range(spec, f))
            }
        }
        // An int given to a float parameter is what Lua scripts naturally write.
        (ParamKind::Float { .. }, ParamValue::Int(i)) => check(spec, ParamValue::Float(i as f64)),
        (ParamKind::Enum { options }, ParamValue::Text(s)) => options
            .iter()
            .find(|o| o.eq_ignore_ascii_case(&s))
            .map(|o| ParamValue::Text(o.clone()))
            .ok_or_else(|| out_of_range(spec, s)),
        (
            ParamKind::FilePath {
                kind,
                existence,
                extensions,
            },
            ParamValue::Text(s),
        ) => {
            check_path(spec, *kind, *existence, extensions, &s)?;
            Ok(ParamValue::Text(s))
        }
        (ParamKind::FlexEnum { .. } | ParamKind::String, v @ ParamValue::Text(_)) => Ok(v),
        (ParamKind::Color, v @ ParamValue::Color(_)) => Ok(v),
        (ParamKind::Vec2, v @ ParamValue::Vec2(_)) => Ok(v),
        (ParamKind::Vec3, v @ ParamValue::Vec3(_)) => Ok(v),
        (ParamKind::Vec4, v @ ParamValue::Vec4(_)) => Ok(v),
        (ParamKind::Button { .. }, v @ ParamValue::Button(_)) => Ok(v),
        (ParamKind::TransferFunction, v @ ParamValue::Transfer(_)) => Ok(v),
        (_, v) => Err(wrong(&v)),
    }
}

fn check_path(
    spec: &ParamSpec,
    kind: PathKind,
    existence: PathExistence,
    extensions: &[String],
    s: &str,
) -> Result<(), ParamError> {
    // An empty path means "not set yet"; modules report it when they need one.
    if s.is_empty() {
        return Ok(());
    }
    let path = std::path::Path::new(s);
    if !extensions.is_empty() && kind == PathKind::File {
        let name = path
            .file_name()
            .and_then(|n| n.to_str())
            .unwrap_or("")
            .to_ascii_lowercase();
        if !extensions
            .iter()
            .any(|e| name.ends_with(&format!(".{}", e.to_ascii_lowercase())))
        {
            return Err(out_of_range(spec, s));
        }
    }
    if existence == PathExistence::MustExist {
        let ok = match kind {
            PathKind::File => path.is_file(),
            PathKind::Directory => path.is_dir(),
        };
        if !ok {
            return Err(out_of_range(spec, s));
        }
    }
    Ok(())
}
