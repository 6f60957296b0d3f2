//! Typed module parameters with one string form shared by Lua, project files, GUI and network.
//!
//! String forms (MegaMol's convention): booleans `true`/`false`, numbers in decimal, vectors
//! `x;y;z`, colours `#RRGGBBAA` (or `#RRGGBB`, or a colour name), enums by option name,
//! transfer functions as JSON.

mod color;
mod store;
mod transfer;
mod value;

pub use color::Color;
pub use store::ParamStore;
pub use transfer::{ControlPoint, Interpolation, TransferFunction};
pub use value::ParamValue;

use std::fmt;

/// What a file-path parameter points to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum PathKind {
    /// A regular file.
    File,
    /// A directory.
    Directory,
}

/// Whether a file-path parameter's target must exist.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum PathExistence {
    /// Anything goes (checked by the module when used).
    Any,
    /// The path must exist when set (a file to read).
    MustExist,
    /// The path is to be created (an output).
    ToBeCreated,
}

/// The type of a parameter, with its bounds and choices.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
#[serde(tag = "type", rename_all = "snake_case")]
pub enum ParamKind {
    /// true / false.
    Bool,
    /// An integer within inclusive bounds.
    Int {
        /// Smallest accepted value.
        min: i64,
        /// Largest accepted value.
        max: i64,
    },
    /// A float within inclusive bounds.
    Float {
        /// Smallest accepted value.
        min: f64,
        /// Largest accepted value.
        max: f64,
    },
    /// One of a fixed list of options, named in the string form.
    Enum {
        /// The options, in display order.
        options: Vec<String>,
    },
    /// Any string, with suggested options for the GUI.
    FlexEnum {
        /// Suggestions, in display order.
        suggestions: Vec<String>,
    },
    /// Free text.
    String,
    /// A file or directory path.
    FilePath {
        /// File or directory.
        kind: PathKind,
        /// Existence requirement.
        existence: PathExistence,
        /// Accepted extensions without dots (empty: any).
        extensions: Vec<String>,
    },
    /// An RGBA colour.
    Color,
    /// Two floats.
    Vec2,
    /// Three floats.
    Vec3,
    /// Four floats.
    Vec4,
    /// A button; setting it presses it.
    Button {
        /// Keyboard shortcut shown in GUIs (e.g. `Ctrl+R`).
        hotkey: Option<String>,
    },
    /// A transfer function (control points and interpolation), JSON in string form.
    TransferFunction,
}

impl ParamKind {
    /// Short type name for listings (`float`, `enum`, …).
    pub fn type_name(&self) -> &'static str {
        match self {
            ParamKind::Bool => "bool",
            ParamKind::Int { .. } => "int",
            ParamKind::Float { .. } => "float",
            ParamKind::Enum { .. } => "enum",
            ParamKind::FlexEnum { .. } => "flex_enum",
            ParamKind::String => "string",
            ParamKind::FilePath { .. } => "file_path",
            ParamKind::Color => "color",
            ParamKind::Vec2 => "vec2",
            ParamKind::Vec3 => "vec3",
            ParamKind::Vec4 => "vec4",
            ParamKind::Button { .. } => "button",
            ParamKind::TransferFunction => "transfer_function",
        }
    }

    /// Human description of the accepted string form, used in error messages.
    pub fn accepted_form(&self) -> String {
        match self {
            ParamKind::Bool => "true or false".into(),
            ParamKind::Int { min, max } => format!("an integer in {min}..={max}"),
            ParamKind::Float { min, max } => format!("a number in {min}..={max}"),
            ParamKind::Enum { options } => format!("one of {}", options.join(", ")),
            ParamKind::FlexEnum { .. } | ParamKind::String => "any text".into(),
            ParamKind::FilePath {
                kind,
                existence,
                extensions,
            } => {
                let mut s = match kind {
                    PathKind::File => "a file path".to_string(),
                    PathKind::Directory => "a directory path".to_string(),
                };
                if *existence == PathExistence::MustExist {
                    s.push_str(" that exists");
                }
                if !extensions.is_empty() {
                    s.push_str(&format!(" ending in .{}", extensions.join(", .")));
                }
                s
            }
            ParamKind::Color => "a colour #RRGGBBAA, #RRGGBB, r;g;b;a in 0..1 or a name".into(),
            ParamKind::Vec2 => "two numbers x;y".into(),
            ParamKind::Vec3 => "three numbers x;y;z".into(),
            ParamKind::Vec4 => "four numbers x;y;z;w".into(),
            ParamKind::Button { .. } => "anything (presses the button)".into(),
            ParamKind::TransferFunction => {
                "JSON {\"points\":[{\"x\":0,\"color\":\"#RRGGBBAA\"},...],\"interpolation\":\"linear\"}"
                    .into()
            }
        }
    }
}

/// Hints for GUIs: how to present a parameter.
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize)]
pub struct GuiHints {
    /// Hidden from parameter panels (still reachable from scripts).
    pub hidden: bool,
    /// Shown but not editable (e.g. a frame count a loader reports).
    pub read_only: bool,
    /// Drag widget instead of a slider for numbers.
    pub drag: bool,
    /// Step for numeric widgets.
    pub step: Option<f64>,
}

/// Declaration of one parameter: name, type, default and presentation.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ParamSpec {
    /// Name within the module; may contain groups (`anim::speed`).
    pub name: String,
    /// One-line description.
    pub description: String,
    /// Type, bounds and options.
    pub kind: ParamKind,
    /// Default value.
    #[serde(serialize_with = "value::serialize_as_string")]
    pub default: ParamValue,
    /// Clamp out-of-range numbers instead of rejecting them.
    pub clamp: bool,
    /// GUI hints.
    pub hints: GuiHints,
}

impl ParamSpec {
    /// A spec with default hints that rejects out-of-range values.
    pub fn new(name: &str, description: &str, kind: ParamKind, default: ParamValue) -> Self {
        ParamSpec {
            name: name.to_string(),
            description: description.to_string(),
            kind,
            default,
            clamp: false,
            hints: GuiHints::default(),
        }
    }

    /// Clamps out-of-range numbers instead of rejecting them.
    pub fn clamped(mut self) -> Self {
        self.clamp = true;
        self
    }

    /// Shown but not editable in GUIs.
    pub fn read_only(mut self) -> Self {
        self.hints.read_only = true;
        self
    }

    /// Parses a value from its string form, enforcing type and bounds (or clamping).
    pub fn parse(&self, text: &str) -> Result<ParamValue, ParamError> {
        value::parse(self, text)
    }

    /// Checks a typed value against the spec (bounds, options), clamping where declared.
    pub fn check(&self, value: ParamValue) -> Result<ParamValue, ParamError> {
        value::check(self, value)
    }

    /// The group part of the name (`anim` for `anim::speed`), empty when ungrouped.
    pub fn group(&self) -> &str {
        self.name.rsplit_once("::").map(|(g, _)| g).unwrap_or("")
    }
}

/// A malformed or out-of-range parameter value.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ParamError {
    /// The text does not parse as the parameter's type.
    #[error("parameter `{param}`: cannot read `{value}`: expected {expected}")]
    Malformed {
        /// Parameter name.
        param: String,
        /// The offending text.
        value: String,
        /// The accepted form.
        expected: String,
    },
    /// The value parses but lies outside the bounds or options.
    #[error("parameter `{param}`: `{value}` is out of range: expected {expected}")]
    OutOfRange {
        /// Parameter name.
        param: String,
        /// The offending value.
        value: String,
        /// The accepted form.
        expected: String,
    },
    /// The value has the wrong type (a typed set from code).
    #[error("parameter `{param}`: a {got} value was given to a {expected} parameter")]
    WrongType {
        /// Parameter name.
        param: String,
        /// Type given.
        got: String,
        /// Type expected.
        expected: String,
    },
}

impl fmt::Display for ParamValue {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.to_string_form())
    }
}
