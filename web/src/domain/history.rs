//! Undo and redo over the configurations the page applied.
//!
//! Contract: every configuration the page applies is recorded ([`Undo::observe`]), by
//! whatever applied it (an edit, an import, a sweep's Apply), except what undo and redo
//! themselves apply. A new edit after an undo drops what was redoable.
//! [`Shortcut::of`] reads the keys: Ctrl+Z (⌘Z) undoes, Ctrl+Shift+Z and Ctrl+Y redo,
//! except in a text field, whose own undo the browser keeps.

use roadid_core::Config;

/// An undo/redo history of configurations: every applied one is recorded.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct History {
    past: Vec<Config>,
    future: Vec<Config>,
}

impl History {
    /// `current` is being replaced by a new configuration (not by undo or redo).
    pub fn record(&mut self, current: Config) {
        self.past.push(current);
        self.future.clear();
    }

    /// The configuration before `current`, if any; `current` becomes redoable.
    pub fn undo(&mut self, current: Config) -> Option<Config> {
        let previous = self.past.pop()?;
        self.future.push(current);
        Some(previous)
    }

    /// The configuration undone last, if any; `current` becomes undoable again.
    pub fn redo(&mut self, current: Config) -> Option<Config> {
        let next = self.future.pop()?;
        self.past.push(current);
        Some(next)
    }

    pub fn can_undo(&self) -> bool {
        !self.past.is_empty()
    }

    pub fn can_redo(&self) -> bool {
        !self.future.is_empty()
    }
}

/// The page's undo: the [`History`] and the configuration in use, so that a configuration
/// undo or redo applied is not recorded as an edit when the page reports it back.
#[derive(Debug, Clone, PartialEq)]
pub struct Undo {
    history: History,
    current: Config,
}

impl Undo {
    pub fn new(current: Config) -> Undo {
        Undo {
            history: History::default(),
            current,
        }
    }

    /// The configuration in use is now `config`; true if that is a change, recorded.
    pub fn observe(&mut self, config: &Config) -> bool {
        if *config == self.current {
            return false;
        }
        let before = std::mem::replace(&mut self.current, config.clone());
        self.history.record(before);
        true
    }

    /// The configuration to apply to undo the last change, if any.
    pub fn undo(&mut self) -> Option<Config> {
        let previous = self.history.undo(self.current.clone())?;
        self.current = previous.clone();
        Some(previous)
    }

    /// The configuration to apply to redo the last undone change, if any.
    pub fn redo(&mut self) -> Option<Config> {
        let next = self.history.redo(self.current.clone())?;
        self.current = next.clone();
        Some(next)
    }

    /// The configuration in use, as last observed or applied.
    pub fn current(&self) -> &Config {
        &self.current
    }

    pub fn can_undo(&self) -> bool {
        self.history.can_undo()
    }

    pub fn can_redo(&self) -> bool {
        self.history.can_redo()
    }
}

/// A key press that undoes or redoes the configuration.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Shortcut {
    Undo,
    Redo,
}

impl Shortcut {
    /// The shortcut of a key press: `key` as the browser names it, `command` Ctrl or ⌘
    /// held; none in a text field.
    pub fn of(key: &str, command: bool, shift: bool, in_text_field: bool) -> Option<Shortcut> {
        if !command || in_text_field {
            return None;
        }
        match (key.to_ascii_lowercase().as_str(), shift) {
            ("z", false) => Some(Shortcut::Undo),
            ("z", true) | ("y", false) => Some(Shortcut::Redo),
            _ => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ctrl_z_undoes_and_ctrl_shift_z_or_ctrl_y_redo_outside_text_fields() {
        assert_eq!(Shortcut::of("z", true, false, false), Some(Shortcut::Undo));
        assert_eq!(Shortcut::of("Z", true, true, false), Some(Shortcut::Redo));
        assert_eq!(Shortcut::of("y", true, false, false), Some(Shortcut::Redo));
        // Without Ctrl or ⌘, in a text field, or another key: nothing.
        assert_eq!(Shortcut::of("z", false, false, false), None);
        assert_eq!(Shortcut::of("z", true, false, true), None);
        assert_eq!(Shortcut::of("x", true, false, false), None);
    }

    #[test]
    fn undo_and_redo_walk_the_history() {
        let (a, b, c) = (Config::default(), Config::paper(), {
            let mut c = Config::default();
            c.estimator.window_s = 0.5;
            c
        });
        let mut h = History::default();
        assert!(!h.can_undo() && h.undo(a.clone()).is_none());
        h.record(a.clone()); // a → b
        h.record(b.clone()); // b → c
        assert_eq!(h.undo(c.clone()), Some(b.clone()));
        assert_eq!(h.undo(b.clone()), Some(a.clone()));
        assert!(!h.can_undo());
        assert_eq!(h.redo(a.clone()), Some(b.clone()));
        h.record(b.clone()); // a new edit drops what was redoable
        assert!(!h.can_redo());
    }

    fn with_window(window_s: f64) -> Config {
        let mut c = Config::default();
        c.estimator.window_s = window_s;
        c
    }

    #[test]
    fn what_undo_applies_is_not_recorded_as_an_edit() {
        let (a, b, c) = (with_window(0.2), with_window(0.3), with_window(0.4));
        let mut undo = Undo::new(a.clone());
        assert!(!undo.observe(&a), "the same configuration is no change");
        assert!(undo.observe(&b) && undo.observe(&c));
        assert_eq!(undo.undo(), Some(b.clone()));
        // The page applies b and reports it back: not an edit, so c stays redoable.
        assert!(!undo.observe(&b));
        assert!(undo.can_redo());
        assert_eq!(undo.undo(), Some(a.clone()));
        assert!(!undo.can_undo() && undo.undo().is_none());
        assert_eq!(undo.redo(), Some(b.clone()));
        // An edit now drops the redo of c.
        assert!(undo.observe(&with_window(0.5)));
        assert!(!undo.can_redo() && undo.redo().is_none());
        assert_eq!(undo.undo(), Some(b));
    }
}
