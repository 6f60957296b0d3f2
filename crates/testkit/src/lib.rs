//! Test-only modules for graph tests, never registered in the product: a counting source, a transform, a pair sink, barrier sources, a slow module.

use ferromol_core::*;
use std::collections::HashMap;
use std::sync::{Arc, Condvar, Mutex};
use std::time::Duration;

/// Integers travel on this call.
pub struct IntCall;
impl CallType for IntCall {
    const NAME: &'static str = "IntCall";
    const DESCRIPTION: &'static str = "an integer per frame";
    const INTENTS: &'static [&'static str] = call::DATA_INTENTS;
}
impl DataCall for IntCall {
    type Data = i64;
    fn summarize(v: &i64) -> serde_json::Value {
        serde_json::json!({ "value": v })
    }
}

/// Floats travel on this call (to provoke mismatches).
pub struct FloatCall;
impl CallType for FloatCall {
    const NAME: &'static str = "FloatCall";
    const DESCRIPTION: &'static str = "a float";
    const INTENTS: &'static [&'static str] = call::DATA_INTENTS;
}
impl DataCall for FloatCall {
    type Data = f64;
    fn summarize(v: &f64) -> serde_json::Value {
        serde_json::json!({ "value": v })
    }
}

static RUNS: Mutex<Option<HashMap<String, usize>>> = Mutex::new(None);

/// Counts one computation of the named module instance.
fn count_run(module: &str) {
    *RUNS
        .lock()
        .unwrap()
        .get_or_insert_with(HashMap::new)
        .entry(module.to_string())
        .or_default() += 1;
}

/// How often the named module instance computed (tests use unique names, so they may run in parallel).
pub fn runs(module: &str) -> usize {
    RUNS.lock()
        .unwrap()
        .as_ref()
        .and_then(|m| m.get(module).copied())
        .unwrap_or(0)
}

/// Emits `base + frame` for `frames` frames; answers the last frame when asked beyond.
pub struct Counter {
    base: Param<i64>,
    frames: Param<i64>,
    memo: Memo<i64>,
}
impl Module for Counter {}
impl ModuleType for Counter {
    const NAME: &'static str = "Counter";
    const DESCRIPTION: &'static str = "counting source";
    fn build(b: &mut ModuleBuilder<Self>) -> Self {
        b.data_callee::<IntCall>("out", "the count", Self::extent, Self::data);
        Counter {
            base: b.int("base", "first value", 0, -1000, 1000),
            frames: b.int("frames", "frame count", 1, 1, 100),
            memo: Memo::default(),
        }
    }
}
impl Counter {
    fn extent(&mut self, ctx: &Context, _r: FrameRequest) -> Result<Extent, ModuleError> {
        Ok(Extent {
            frame_count: ctx.param(&self.frames) as u32,
            bounds: None,
        })
    }
    fn data(&mut self, ctx: &Context, r: FrameRequest) -> Result<Versioned<i64>, ModuleError> {
        let frame = r.frame.min(ctx.param(&self.frames) as u32 - 1);
        let base = ctx.param(&self.base);
        self.memo
            .get_or_try(key_of((ctx.params_generation(), frame)), frame, || {
                count_run(ctx.module_name());
                Ok(base + frame as i64)
            })
    }
}

/// Multiplies its input by `factor`; recomputes only when input version or factor change.
pub struct Scale {
    input: CallerSlot<IntCall>,
    factor: Param<i64>,
    _label: Param<String>,
    memo: Memo<i64>,
}
impl Module for Scale {}
impl ModuleType for Scale {
    const NAME: &'static str = "Scale";
    const DESCRIPTION: &'static str = "multiplies";
    fn build(b: &mut ModuleBuilder<Self>) -> Self {
        let input = b.caller::<IntCall>("in", "value to scale");
        b.data_callee::<IntCall>("out", "scaled value", Self::extent, Self::data);
        Scale {
            input,
            factor: b.int("factor", "multiplier", 2, -100, 100),
            // Only affects presentation: changing it must not recompute.
            _label: b.string("label", "a label", "x"),
            memo: Memo::default(),
        }
    }
}
impl Scale {
    fn extent(&mut self, ctx: &Context, r: FrameRequest) -> Result<Extent, ModuleError> {
        ctx.extent(&self.input, r.frame)
    }
    fn data(&mut self, ctx: &Context, r: FrameRequest) -> Result<Versioned<i64>, ModuleError> {
        let up = ctx.data(&self.input, r.frame)?;
        let f = ctx.param(&self.factor);
        self.memo.get_or_try(
            key_of((up.version, ctx.changed_at(&self.factor))),
            up.version.frame,
            || {
                count_run(ctx.module_name());
                Ok(*up.data * f)
            },
        )
    }
}

/// Adds two inputs, pulling both concurrently.
pub struct Sum {
    a: CallerSlot<IntCall>,
    b: CallerSlot<IntCall>,
    memo: Memo<i64>,
}
impl Module for Sum {}
impl ModuleType for Sum {
    const NAME: &'static str = "Sum";
    const DESCRIPTION: &'static str = "adds two branches in parallel";
    fn build(b: &mut ModuleBuilder<Self>) -> Self {
        let a = b.caller::<IntCall>("a", "first");
        let bb = b.caller::<IntCall>("b", "second");
        b.data_callee::<IntCall>("out", "sum", Self::extent, Self::data);
        Sum {
            a,
            b: bb,
            memo: Memo::default(),
        }
    }
}
impl Sum {
    fn extent(&mut self, _ctx: &Context, _r: FrameRequest) -> Result<Extent, ModuleError> {
        Ok(Extent {
            frame_count: 1,
            bounds: None,
        })
    }
    fn data(&mut self, ctx: &Context, r: FrameRequest) -> Result<Versioned<i64>, ModuleError> {
        let (a, b) = (self.a, self.b);
        let (ra, rb) = ctx.join(move |c| c.data(&a, r.frame), move |c| c.data(&b, r.frame));
        let (ra, rb) = (ra?, rb?);
        self.memo
            .get_or_try(key_of((ra.version, rb.version)), r.frame, || {
                Ok(*ra.data + *rb.data)
            })
    }
}

/// A two-party barrier with a timeout, so a failed overlap fails the test instead of hanging.
pub struct TimedBarrier {
    state: Mutex<usize>,
    cv: Condvar,
}
impl TimedBarrier {
    /// Waits until `parties` callers have arrived; false when `timeout` passed first.
    pub fn wait(&self, parties: usize, timeout: Duration) -> bool {
        let mut n = self.state.lock().unwrap();
        *n += 1;
        self.cv.notify_all();
        let (n, res) = self
            .cv
            .wait_timeout_while(n, timeout, |n| *n < parties)
            .unwrap();
        drop(n);
        !res.timed_out()
    }
}
/// The barrier [`Rendezvous`] instances meet at.
pub static BARRIER: TimedBarrier = TimedBarrier {
    state: Mutex::new(0),
    cv: Condvar::new(),
};

/// Produces 1 only after meeting another instance at [`BARRIER`].
pub struct Rendezvous;
impl Module for Rendezvous {}
impl ModuleType for Rendezvous {
    const NAME: &'static str = "Rendezvous";
    const DESCRIPTION: &'static str = "waits at a barrier";
    fn build(b: &mut ModuleBuilder<Self>) -> Self {
        b.data_callee::<IntCall>(
            "out",
            "1 after the barrier",
            |_, _, _| Ok(Extent::default()),
            Self::data,
        );
        Rendezvous
    }
}
impl Rendezvous {
    fn data(&mut self, ctx: &Context, r: FrameRequest) -> Result<Versioned<i64>, ModuleError> {
        if BARRIER.wait(2, Duration::from_secs(10)) {
            Ok(Versioned::fresh(1, r.frame))
        } else {
            Err(ctx.error("the other branch never ran concurrently"))
        }
    }
}

/// Emits a float (only to test mismatched connections).
pub struct FloatSource;
impl Module for FloatSource {}
impl ModuleType for FloatSource {
    const NAME: &'static str = "FloatSource";
    const DESCRIPTION: &'static str = "a float";
    fn build(b: &mut ModuleBuilder<Self>) -> Self {
        b.data_callee::<FloatCall>(
            "out",
            "a float",
            |_, _, _| Ok(Extent::default()),
            |_, _, r| Ok(Versioned::fresh(1.5, r.frame)),
        );
        FloatSource
    }
}

/// A gate the slow module's background job waits on.
pub static GATE: Mutex<Option<std::sync::mpsc::Receiver<()>>> = Mutex::new(None);

/// Squares its input in the background; serves the last good value meanwhile.
pub struct Slow {
    input: CallerSlot<IntCall>,
    job: Background<i64>,
}
impl Module for Slow {}
impl ModuleType for Slow {
    const NAME: &'static str = "Slow";
    const DESCRIPTION: &'static str = "squares in the background";
    fn build(b: &mut ModuleBuilder<Self>) -> Self {
        let input = b.caller::<IntCall>("in", "value");
        b.data_callee::<IntCall>(
            "out",
            "square, maybe stale",
            |_, _, _| Ok(Extent::default()),
            Self::data,
        );
        Slow {
            input,
            job: Background::default(),
        }
    }
}
impl Slow {
    fn data(&mut self, ctx: &Context, r: FrameRequest) -> Result<Versioned<i64>, ModuleError> {
        let up = ctx.data(&self.input, r.frame)?;
        let v = *up.data;
        let status = self.job.poll(
            key_of(up.version),
            up.version.frame,
            ctx.notifier(),
            move || {
                if let Some(rx) = GATE.lock().unwrap().as_ref() {
                    rx.recv_timeout(Duration::from_secs(10))
                        .map_err(|e| e.to_string())?;
                }
                Ok(v * v)
            },
        );
        match status {
            BackgroundStatus::Ready(v) => Ok(v),
            BackgroundStatus::Pending(Some(last)) | BackgroundStatus::Failed(_, Some(last)) => {
                Ok(last)
            }
            BackgroundStatus::Pending(None) => Err(ctx.error("computing…")),
            BackgroundStatus::Failed(e, None) => Err(ctx.error(e)),
        }
    }
}

/// A module with one parameter of every kind.
pub struct Everything;
impl Module for Everything {}
impl ModuleType for Everything {
    const NAME: &'static str = "Everything";
    const DESCRIPTION: &'static str = "every parameter kind";
    fn build(b: &mut ModuleBuilder<Self>) -> Self {
        b.optional_caller::<IntCall>("in", "unused");
        b.bool("flag", "a bool", true);
        b.int("count", "an int", 3, 0, 10);
        b.param::<i64>(
            ParamSpec::new(
                "clamped",
                "clamps",
                ParamKind::Int { min: 0, max: 10 },
                ParamValue::Int(5),
            )
            .clamped(),
        );
        b.float("view::scale", "a float", 1.5, 0.0, 10.0);
        b.enumeration("mode", "an enum", &["fast", "pretty"], "fast");
        b.param::<String>(ParamSpec::new(
            "theme",
            "a flex enum",
            ParamKind::FlexEnum {
                suggestions: vec!["chain".into()],
            },
            ParamValue::Text("chain".into()),
        ));
        b.string("title", "a string", "hello; \"world\"");
        b.file_path(
            "input",
            "a path",
            PathKind::File,
            PathExistence::Any,
            &["pdb", "cif"],
        );
        b.color("background", "a colour", Color([1.0, 1.0, 1.0, 1.0]));
        b.param::<[f32; 2]>(ParamSpec::new(
            "v2",
            "vec2",
            ParamKind::Vec2,
            ParamValue::Vec2([1.0, 2.0]),
        ));
        b.param::<[f32; 3]>(ParamSpec::new(
            "v3",
            "vec3",
            ParamKind::Vec3,
            ParamValue::Vec3([1.0, 2.0, 3.5]),
        ));
        b.param::<[f32; 4]>(ParamSpec::new(
            "v4",
            "vec4",
            ParamKind::Vec4,
            ParamValue::Vec4([0.0, 0.25, 0.5, 1.0]),
        ));
        b.button("reset", "a button", Some("Ctrl+R"));
        b.param::<TransferFunction>(ParamSpec::new(
            "tf",
            "a transfer function",
            ParamKind::TransferFunction,
            ParamValue::Transfer(TransferFunction::default()),
        ));
        Everything
    }
}

/// A registry with every test module.
pub fn registry() -> Arc<Registry> {
    let mut r = Registry::new();
    r.register_data_call::<IntCall>();
    r.register_data_call::<FloatCall>();
    r.register_module::<Counter>();
    r.register_module::<Scale>();
    r.register_module::<Sum>();
    r.register_module::<Rendezvous>();
    r.register_module::<FloatSource>();
    r.register_module::<Slow>();
    r.register_module::<Everything>();
    Arc::new(r)
}
