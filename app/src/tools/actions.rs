//! The tools' actions as one closed enum, [`ToolAction`], generated from the registry in
//! `tools/mod.rs`: a variant per tool, matched at compile time. It names only the tools' action
//! types (their `action.rs`), so the workbench's `Action` can hold it with no import cycle.

/// Declares [`ToolAction`] over the registry's action types.
macro_rules! tool_action {
    ($($field:ident: $ty:ident, $act:path => $variant:ident),* $(,)?) => {
        /// A tool's own action, as the workbench's `Action` carries it: which tool, and what.
        #[derive(Debug, Clone, PartialEq)]
        pub enum ToolAction {
            $($variant($act),)*
        }
    };
}

registry!(tool_action);
