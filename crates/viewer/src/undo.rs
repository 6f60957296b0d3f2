//! Undo and redo of parameter changes.

use ferromol_core::ParamValue;

/// One parameter change: its path and the values before and after.
#[derive(Debug, Clone, PartialEq)]
pub struct ParamEdit {
    /// Full parameter path.
    pub path: String,
    /// Value before the change.
    pub before: ParamValue,
    /// Value after the change.
    pub after: ParamValue,
}

/// The history of parameter edits.
#[derive(Debug, Default)]
pub struct UndoStack {
    done: Vec<ParamEdit>,
    undone: Vec<ParamEdit>,
}

impl UndoStack {
    /// Records an edit; `merge` folds it into the previous edit of the same parameter (one
    /// slider drag is one undo step).
    pub fn record(&mut self, edit: ParamEdit, merge: bool) {
        self.undone.clear();
        if merge {
            if let Some(last) = self.done.last_mut().filter(|l| l.path == edit.path) {
                last.after = edit.after;
                return;
            }
        }
        self.done.push(edit);
    }

    /// Takes the newest edit to undo; it becomes redoable.
    pub fn undo(&mut self) -> Option<ParamEdit> {
        let e = self.done.pop()?;
        self.undone.push(e.clone());
        Some(e)
    }

    /// Takes the newest undone edit to apply again.
    pub fn redo(&mut self) -> Option<ParamEdit> {
        let e = self.undone.pop()?;
        self.done.push(e.clone());
        Some(e)
    }

    /// Number of undoable edits.
    pub fn undo_len(&self) -> usize {
        self.done.len()
    }

    /// Number of redoable edits.
    pub fn redo_len(&self) -> usize {
        self.undone.len()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn edit(a: i64, b: i64) -> ParamEdit {
        ParamEdit {
            path: "::m::p".into(),
            before: ParamValue::Int(a),
            after: ParamValue::Int(b),
        }
    }

    #[test]
    fn drags_merge_and_redo_clears_on_new_edit() {
        let mut u = UndoStack::default();
        u.record(edit(1, 2), false);
        u.record(edit(2, 3), true);
        assert_eq!(u.undo_len(), 1);
        assert_eq!(u.undo(), Some(edit(1, 3)));
        assert_eq!(u.redo(), Some(edit(1, 3)));
        u.undo();
        u.record(edit(1, 5), false);
        assert_eq!(u.redo_len(), 0);
    }
}
