//! Call types: typed connections that bundle every intent for one kind of data.

use crate::version::Versioned;
use std::marker::PhantomData;

/// A kind of connection between a caller slot and a callee slot (`StructureCall`,
/// `RenderCall`, …). It bundles the intents (requests) a consumer can make.
pub trait CallType: Send + Sync + 'static {
    /// Name used in projects and listings (`mmCreateCall("StructureCall", …)`).
    const NAME: &'static str;
    /// One-line description.
    const DESCRIPTION: &'static str;
    /// Names of the intents every callee of this type must answer.
    const INTENTS: &'static [&'static str];
}

/// One request a call type carries, with its request and response types.
pub trait Intent: 'static {
    /// The call type this intent belongs to.
    type Call: CallType;
    /// Name, one of `Call::INTENTS`.
    const NAME: &'static str;
    /// What the consumer sends.
    type Request: Send + Sync + 'static;
    /// What the producer answers.
    type Response: Send + 'static;
}

/// An axis-aligned bounding box.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize)]
pub struct Aabb {
    /// Minimum corner.
    pub min: [f32; 3],
    /// Maximum corner.
    pub max: [f32; 3],
}

impl Aabb {
    /// The smallest box holding both.
    pub fn union(self, other: Aabb) -> Aabb {
        let mut out = self;
        for k in 0..3 {
            out.min[k] = out.min[k].min(other.min[k]);
            out.max[k] = out.max[k].max(other.max[k]);
        }
        out
    }
}

/// A request for one frame of time-dependent data.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct FrameRequest {
    /// The frame wanted; sources may answer another one (the response says which).
    pub frame: u32,
}

/// What a data source says about its data without producing it.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize)]
pub struct Extent {
    /// Number of frames (1 for static data).
    pub frame_count: u32,
    /// Bounds of the data in the requested frame, if known.
    pub bounds: Option<Aabb>,
}

/// A call type of the common "extent + data for a frame" shape.
pub trait DataCall: CallType {
    /// The payload type.
    type Data: Send + Sync + 'static;

    /// A small JSON summary of a payload, for scripts (`mmPull`) and the remote console.
    fn summarize(data: &Self::Data) -> serde_json::Value;
}

/// The "extent" intent of a [`DataCall`]: frame count and bounds.
pub struct GetExtent<C>(PhantomData<C>);

impl<C: DataCall> Intent for GetExtent<C> {
    type Call = C;
    const NAME: &'static str = "extent";
    type Request = FrameRequest;
    type Response = Extent;
}

/// The "data" intent of a [`DataCall`]: the payload for a frame, shared and versioned.
pub struct GetData<C>(PhantomData<C>);

impl<C: DataCall> Intent for GetData<C> {
    type Call = C;
    const NAME: &'static str = "data";
    type Request = FrameRequest;
    type Response = Versioned<C::Data>;
}

/// The intent names of every [`DataCall`].
pub const DATA_INTENTS: &[&str] = &["extent", "data"];
