//! Modules: the units of a graph, with typed caller slots, callee slots and parameters.

use crate::call::{CallType, DataCall, GetData, GetExtent, Intent};
use crate::context::Context;
use crate::error::ModuleError;
use crate::param::{
    Color, ParamKind, ParamSpec, ParamValue, PathExistence, PathKind, TransferFunction,
};
use std::any::{Any, TypeId};
use std::marker::PhantomData;
use std::sync::Arc;

/// A module instance: owns what it produces and answers requests on its callee slots.
pub trait Module: Any + Send {}

/// A registrable module type: its name, description and how to build an instance.
pub trait ModuleType: Module + Sized {
    /// Type name used in projects (`mmCreateModule("StructureLoader", "::loader")`).
    const NAME: &'static str;
    /// One-line description for listings and `mmHelp`.
    const DESCRIPTION: &'static str;

    /// Declares slots and parameters on `b` and returns a fresh instance holding their handles.
    /// Must be cheap and deterministic: it also runs to list the type's interface.
    fn build(b: &mut ModuleBuilder<Self>) -> Self;
}

/// Handle to a caller slot of call type `C`, used with [`Context::pull`].
#[derive(Debug)]
pub struct CallerSlot<C> {
    pub(crate) index: usize,
    _call: PhantomData<fn() -> C>,
}

impl<C> Clone for CallerSlot<C> {
    fn clone(&self) -> Self {
        *self
    }
}
impl<C> Copy for CallerSlot<C> {}

/// Handle to a parameter of Rust type `T`, used with [`Context::param`].
#[derive(Debug)]
pub struct Param<T> {
    pub(crate) index: usize,
    _ty: PhantomData<fn() -> T>,
}

impl<T> Clone for Param<T> {
    fn clone(&self) -> Self {
        *self
    }
}
impl<T> Copy for Param<T> {}

/// Rust types that parameters hold.
pub trait ParamType: Sized + 'static {
    /// Whether a parameter of this kind can be read as `Self`.
    fn fits(kind: &ParamKind) -> bool;
    /// Reads the value (only called on fitting kinds).
    fn from_value(v: &ParamValue) -> Self;
}

macro_rules! param_type {
    ($t:ty, $($pat:pat => $e:expr),+ ; $kinds:pat) => {
        impl ParamType for $t {
            fn fits(kind: &ParamKind) -> bool {
                matches!(kind, $kinds)
            }
            fn from_value(v: &ParamValue) -> Self {
                match v {
                    $($pat => $e,)+
                    other => unreachable!("parameter kind checked at registration, got {other:?}"),
                }
            }
        }
    };
}

param_type!(bool, ParamValue::Bool(b) => *b; ParamKind::Bool);
param_type!(i64, ParamValue::Int(i) => *i; ParamKind::Int { .. });
param_type!(f64, ParamValue::Float(f) => *f; ParamKind::Float { .. });
param_type!(String, ParamValue::Text(s) => s.clone();
    ParamKind::Enum { .. } | ParamKind::FlexEnum { .. } | ParamKind::String | ParamKind::FilePath { .. });
param_type!(Color, ParamValue::Color(c) => *c; ParamKind::Color);
param_type!([f32; 2], ParamValue::Vec2(v) => *v; ParamKind::Vec2);
param_type!([f32; 3], ParamValue::Vec3(v) => *v; ParamKind::Vec3);
param_type!([f32; 4], ParamValue::Vec4(v) => *v; ParamKind::Vec4);
param_type!(u64, ParamValue::Button(n) => *n; ParamKind::Button { .. });
param_type!(TransferFunction, ParamValue::Transfer(t) => t.clone(); ParamKind::TransferFunction);

pub(crate) type ErasedHandler = Box<
    dyn Fn(
            &mut dyn Any,
            &Context<'_>,
            Box<dyn Any + Send>,
        ) -> Result<Box<dyn Any + Send>, ModuleError>
        + Send
        + Sync,
>;

/// The typed function answering intent `I` on a module of type `M`.
pub type HandlerFn<M, I> = fn(
    &mut M,
    &Context<'_>,
    <I as Intent>::Request,
) -> Result<<I as Intent>::Response, ModuleError>;

pub(crate) struct Handler {
    pub(crate) intent: TypeId,
    pub(crate) intent_name: &'static str,
    pub(crate) f: ErasedHandler,
}

/// Declaration of a caller slot (an input).
#[derive(Debug, Clone, serde::Serialize)]
pub struct CallerSpec {
    /// Slot name within the module.
    pub name: &'static str,
    /// One-line description.
    pub description: &'static str,
    /// Call type name.
    pub call: &'static str,
    /// Whether validation reports the slot when unconnected.
    pub required: bool,
    #[serde(skip)]
    pub(crate) call_id: TypeId,
}

/// Declaration of a callee slot (an output) with its intent handlers.
#[derive(serde::Serialize)]
pub struct CalleeSpec {
    /// Slot name within the module.
    pub name: &'static str,
    /// One-line description.
    pub description: &'static str,
    /// Call type name.
    pub call: &'static str,
    /// Intents the slot answers (all of its call type's).
    pub intents: &'static [&'static str],
    #[serde(skip)]
    pub(crate) call_id: TypeId,
    #[serde(skip)]
    pub(crate) handlers: Vec<Handler>,
}

impl std::fmt::Debug for CalleeSpec {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("CalleeSpec")
            .field("name", &self.name)
            .field("call", &self.call)
            .field(
                "intents",
                &self
                    .handlers
                    .iter()
                    .map(|h| h.intent_name)
                    .collect::<Vec<_>>(),
            )
            .finish()
    }
}

impl CalleeSpec {
    pub(crate) fn handler(&self, intent: TypeId) -> Option<&Handler> {
        self.handlers.iter().find(|h| h.intent == intent)
    }
}

/// Everything the registry knows about a module type.
#[derive(Debug, serde::Serialize)]
pub struct ModuleInfo {
    /// Type name.
    pub name: &'static str,
    /// One-line description.
    pub description: &'static str,
    /// Whether instances are views (graph entry points that render).
    pub is_view: bool,
    /// Caller slots (inputs).
    pub callers: Vec<CallerSpec>,
    /// Callee slots (outputs).
    pub callees: Vec<CalleeSpec>,
    /// Parameters.
    pub params: Arc<Vec<ParamSpec>>,
    #[serde(skip)]
    pub(crate) create: fn() -> Box<dyn Module>,
}

impl ModuleInfo {
    /// Describes module type `M` by running its builder once.
    pub fn of<M: ModuleType>() -> ModuleInfo {
        let mut b = ModuleBuilder::<M>::new();
        let _ = M::build(&mut b);
        b.finish()
    }

    /// Index of a caller slot by name.
    pub fn caller_index(&self, name: &str) -> Option<usize> {
        self.callers
            .iter()
            .position(|c| c.name.eq_ignore_ascii_case(name))
    }

    /// Index of a callee slot by name.
    pub fn callee_index(&self, name: &str) -> Option<usize> {
        self.callees
            .iter()
            .position(|c| c.name.eq_ignore_ascii_case(name))
    }
}

/// Collects a module type's slots and parameters while its [`ModuleType::build`] runs.
pub struct ModuleBuilder<M> {
    callers: Vec<CallerSpec>,
    callees: Vec<CalleeSpec>,
    params: Vec<ParamSpec>,
    is_view: bool,
    _m: PhantomData<fn(&mut M)>,
}

impl<M: ModuleType> ModuleBuilder<M> {
    fn new() -> Self {
        ModuleBuilder {
            callers: Vec::new(),
            callees: Vec::new(),
            params: Vec::new(),
            is_view: false,
            _m: PhantomData,
        }
    }

    /// Marks the module type as a view: a graph entry point that renders.
    pub fn view(&mut self) {
        self.is_view = true;
    }

    fn add_caller<C: CallType>(
        &mut self,
        name: &'static str,
        description: &'static str,
        required: bool,
    ) -> CallerSlot<C> {
        assert!(
            self.callers.iter().all(|c| c.name != name)
                && self.callees.iter().all(|c| c.name != name),
            "{}: duplicate slot name `{name}`",
            M::NAME
        );
        self.callers.push(CallerSpec {
            name,
            description,
            call: C::NAME,
            required,
            call_id: TypeId::of::<C>(),
        });
        CallerSlot {
            index: self.callers.len() - 1,
            _call: PhantomData,
        }
    }

    /// A required caller slot (input) of call type `C`.
    pub fn caller<C: CallType>(
        &mut self,
        name: &'static str,
        description: &'static str,
    ) -> CallerSlot<C> {
        self.add_caller(name, description, true)
    }

    /// An optional caller slot; the module works without it.
    pub fn optional_caller<C: CallType>(
        &mut self,
        name: &'static str,
        description: &'static str,
    ) -> CallerSlot<C> {
        self.add_caller(name, description, false)
    }

    /// A callee slot (output) of call type `C`; register one handler per intent on the result.
    pub fn callee<C: CallType>(
        &mut self,
        name: &'static str,
        description: &'static str,
    ) -> CalleeBuilder<'_, M, C> {
        assert!(
            self.callers.iter().all(|c| c.name != name)
                && self.callees.iter().all(|c| c.name != name),
            "{}: duplicate slot name `{name}`",
            M::NAME
        );
        self.callees.push(CalleeSpec {
            name,
            description,
            call: C::NAME,
            intents: C::INTENTS,
            call_id: TypeId::of::<C>(),
            handlers: Vec::new(),
        });
        let index = self.callees.len() - 1;
        CalleeBuilder {
            spec: &mut self.callees[index],
            _m: PhantomData,
        }
    }

    /// A callee slot of a [`DataCall`] with its two handlers.
    pub fn data_callee<C: DataCall>(
        &mut self,
        name: &'static str,
        description: &'static str,
        extent: HandlerFn<M, GetExtent<C>>,
        data: HandlerFn<M, GetData<C>>,
    ) {
        self.callee::<C>(name, description)
            .on::<GetExtent<C>>(extent)
            .on::<GetData<C>>(data);
    }

    /// A parameter of any kind; `T` must fit the kind.
    pub fn param<T: ParamType>(&mut self, spec: ParamSpec) -> Param<T> {
        assert!(
            T::fits(&spec.kind),
            "{}: parameter `{}` declared with a mismatched Rust type",
            M::NAME,
            spec.name
        );
        assert!(
            self.params
                .iter()
                .all(|p| !p.name.eq_ignore_ascii_case(&spec.name)),
            "{}: duplicate parameter `{}`",
            M::NAME,
            spec.name
        );
        let checked = spec.check(spec.default.clone());
        assert!(
            checked.is_ok(),
            "{}: default of `{}` is invalid: {checked:?}",
            M::NAME,
            spec.name
        );
        self.params.push(spec);
        Param {
            index: self.params.len() - 1,
            _ty: PhantomData,
        }
    }

    /// A bool parameter.
    pub fn bool(&mut self, name: &str, description: &str, default: bool) -> Param<bool> {
        self.param(ParamSpec::new(
            name,
            description,
            ParamKind::Bool,
            ParamValue::Bool(default),
        ))
    }

    /// An integer parameter with inclusive bounds.
    pub fn int(
        &mut self,
        name: &str,
        description: &str,
        default: i64,
        min: i64,
        max: i64,
    ) -> Param<i64> {
        self.param(ParamSpec::new(
            name,
            description,
            ParamKind::Int { min, max },
            ParamValue::Int(default),
        ))
    }

    /// A float parameter with inclusive bounds.
    pub fn float(
        &mut self,
        name: &str,
        description: &str,
        default: f64,
        min: f64,
        max: f64,
    ) -> Param<f64> {
        self.param(ParamSpec::new(
            name,
            description,
            ParamKind::Float { min, max },
            ParamValue::Float(default),
        ))
    }

    /// An enum parameter; the value is the option's name.
    pub fn enumeration(
        &mut self,
        name: &str,
        description: &str,
        options: &[&str],
        default: &str,
    ) -> Param<String> {
        let kind = ParamKind::Enum {
            options: options.iter().map(|s| s.to_string()).collect(),
        };
        self.param(ParamSpec::new(
            name,
            description,
            kind,
            ParamValue::Text(default.into()),
        ))
    }

    /// A free-text parameter.
    pub fn string(&mut self, name: &str, description: &str, default: &str) -> Param<String> {
        self.param(ParamSpec::new(
            name,
            description,
            ParamKind::String,
            ParamValue::Text(default.into()),
        ))
    }

    /// A file-path parameter.
    pub fn file_path(
        &mut self,
        name: &str,
        description: &str,
        kind: PathKind,
        existence: PathExistence,
        extensions: &[&str],
    ) -> Param<String> {
        let kind = ParamKind::FilePath {
            kind,
            existence,
            extensions: extensions.iter().map(|s| s.to_string()).collect(),
        };
        self.param(ParamSpec::new(
            name,
            description,
            kind,
            ParamValue::Text(String::new()),
        ))
    }

    /// A colour parameter.
    pub fn color(&mut self, name: &str, description: &str, default: Color) -> Param<Color> {
        self.param(ParamSpec::new(
            name,
            description,
            ParamKind::Color,
            ParamValue::Color(default),
        ))
    }

    /// A button parameter; its value counts presses.
    pub fn button(&mut self, name: &str, description: &str, hotkey: Option<&str>) -> Param<u64> {
        let kind = ParamKind::Button {
            hotkey: hotkey.map(str::to_string),
        };
        self.param(ParamSpec::new(
            name,
            description,
            kind,
            ParamValue::Button(0),
        ))
    }

    pub(crate) fn finish(self) -> ModuleInfo {
        ModuleInfo {
            name: M::NAME,
            description: M::DESCRIPTION,
            is_view: self.is_view,
            callers: self.callers,
            callees: self.callees,
            params: Arc::new(self.params),
            create: create::<M>,
        }
    }
}

fn create<M: ModuleType>() -> Box<dyn Module> {
    Box::new(M::build(&mut ModuleBuilder::<M>::new()))
}

/// Registers intent handlers on one callee slot.
pub struct CalleeBuilder<'b, M, C> {
    spec: &'b mut CalleeSpec,
    _m: PhantomData<fn(&mut M, C)>,
}

impl<M: ModuleType, C: CallType> CalleeBuilder<'_, M, C> {
    /// Answers intent `I` of this slot's call type with `handler`.
    pub fn on<I: Intent<Call = C>>(self, handler: HandlerFn<M, I>) -> Self {
        assert!(
            C::INTENTS.contains(&I::NAME),
            "{}: intent `{}` is not part of {}",
            M::NAME,
            I::NAME,
            C::NAME
        );
        let f: ErasedHandler = Box::new(move |module, ctx, request| {
            let module = module
                .downcast_mut::<M>()
                .expect("handler bound to its own module type");
            let request = *request
                .downcast::<I::Request>()
                .expect("request type fixed by the intent");
            handler(module, ctx, request).map(|r| Box::new(r) as Box<dyn Any + Send>)
        });
        self.spec.handlers.push(Handler {
            intent: TypeId::of::<I>(),
            intent_name: I::NAME,
            f,
        });
        self
    }
}

impl<M, C> Drop for CalleeBuilder<'_, M, C> {
    fn drop(&mut self) {
        if std::thread::panicking() {
            return;
        }
        let have: Vec<&str> = self.spec.handlers.iter().map(|h| h.intent_name).collect();
        let missing: Vec<&str> = self
            .spec
            .intents
            .iter()
            .copied()
            .filter(|i| !have.contains(i))
            .collect();
        assert!(
            missing.is_empty(),
            "callee slot `{}` does not answer intents {missing:?}",
            self.spec.name
        );
    }
}
