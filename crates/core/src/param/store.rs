//! A module instance's parameter values with change detection.

use super::{ParamError, ParamSpec, ParamValue};

/// One parameter's value and the generation at which it last changed.
#[derive(Debug, Clone)]
struct Slot {
    value: ParamValue,
    changed_at: u64,
}

/// The values of one module instance's parameters, in declaration order.
#[derive(Debug, Clone)]
pub struct ParamStore {
    specs: std::sync::Arc<Vec<ParamSpec>>,
    slots: Vec<Slot>,
    generation: u64,
}

impl ParamStore {
    /// A store holding every parameter at its default.
    pub fn new(specs: std::sync::Arc<Vec<ParamSpec>>) -> Self {
        let slots = specs
            .iter()
            .map(|s| Slot {
                value: s.default.clone(),
                changed_at: 0,
            })
            .collect();
        ParamStore {
            specs,
            slots,
            generation: 0,
        }
    }

    /// The declarations.
    pub fn specs(&self) -> &[ParamSpec] {
        &self.specs
    }

    /// Index of a parameter by name (case-insensitive, as MegaMol matches).
    pub fn index_of(&self, name: &str) -> Option<usize> {
        self.specs
            .iter()
            .position(|s| s.name.eq_ignore_ascii_case(name))
    }

    /// Current value by index.
    pub fn value(&self, index: usize) -> &ParamValue {
        &self.slots[index].value
    }

    /// Generation at which the parameter last changed (0 = never).
    pub fn changed_at(&self, index: usize) -> u64 {
        self.slots[index].changed_at
    }

    /// Generation of the newest change of any parameter (0 = none since creation).
    pub fn generation(&self) -> u64 {
        self.generation
    }

    /// Whether the parameter differs from its default.
    pub fn is_default(&self, index: usize) -> bool {
        self.slots[index].value == self.specs[index].default
    }

    /// Sets a value from its string form; returns whether it changed.
    pub fn set_from_str(&mut self, index: usize, text: &str) -> Result<bool, ParamError> {
        let v = self.specs[index].parse(text)?;
        Ok(self.store(index, v))
    }

    /// Sets a typed value; returns whether it changed.
    pub fn set(&mut self, index: usize, value: ParamValue) -> Result<bool, ParamError> {
        let v = self.specs[index].check(value)?;
        Ok(self.store(index, v))
    }

    fn store(&mut self, index: usize, v: ParamValue) -> bool {
        let slot = &mut self.slots[index];
        // A button changes on every press; everything else only when the value differs.
        let v = match (&slot.value, v) {
            (ParamValue::Button(n), ParamValue::Button(_)) => ParamValue::Button(n + 1),
            (_, v) => v,
        };
        if slot.value == v {
            return false;
        }
        self.generation += 1;
        slot.value = v;
        slot.changed_at = self.generation;
        true
    }
}
