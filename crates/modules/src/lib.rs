//! ferromol's module library: loaders, processors and (later) renderers and views, each a
//! [`ferromol_core::Module`], plus the call types that join them.

pub mod calls;
mod selection;
mod structure_loader;

pub use calls::StructureCall;
pub use selection::AtomSelection;
pub use structure_loader::StructureLoader;

use ferromol_core::Registry;

/// Every call and module type of the product, registered.
pub fn registry() -> Registry {
    let mut r = Registry::new();
    r.register_data_call::<StructureCall>();
    r.register_module::<StructureLoader>();
    r.register_module::<AtomSelection>();
    r
}
