//! A tool's action as the workbench's `Action` carries it: boxed, with its type, so that the
//! workbench's vocabulary need not name every tool ([`ToolAction`]).

use std::any::Any;
use std::fmt::Debug;

/// A tool's action inside the workbench's [`Action`]: which tool, and what.
pub struct ToolAction(Box<dyn AnyAction>);

impl ToolAction {
    pub fn new<A: Debug + Clone + PartialEq + Send + 'static>(a: A) -> ToolAction {
        ToolAction(Box::new(a))
    }

    /// The action, if it is of tool action type `A`.
    pub fn downcast<A: 'static>(self) -> Option<A> {
        self.0.into_any().downcast::<A>().ok().map(|b| *b)
    }

    pub fn is<A: 'static>(&self) -> bool {
        self.0.as_any().is::<A>()
    }
}

/// A tool's action type (one line in the tool's folder: `impl IsToolAction for MyAction {}`):
/// it converts into the workbench's `Action`.
pub trait IsToolAction: Debug + Clone + PartialEq + Send + 'static {}

trait AnyAction: Send {
    fn as_any(&self) -> &dyn Any;
    fn into_any(self: Box<Self>) -> Box<dyn Any>;
    fn clone_box(&self) -> Box<dyn AnyAction>;
    fn eq_any(&self, other: &dyn Any) -> bool;
    fn debug(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result;
}

impl<A: Debug + Clone + PartialEq + Send + 'static> AnyAction for A {
    fn as_any(&self) -> &dyn Any {
        self
    }
    fn into_any(self: Box<Self>) -> Box<dyn Any> {
        self
    }
    fn clone_box(&self) -> Box<dyn AnyAction> {
        Box::new(self.clone())
    }
    fn eq_any(&self, other: &dyn Any) -> bool {
        other.downcast_ref::<A>().is_some_and(|o| o == self)
    }
    fn debug(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        self.fmt(f)
    }
}

impl Clone for ToolAction {
    fn clone(&self) -> Self {
        ToolAction(self.0.clone_box())
    }
}

impl PartialEq for ToolAction {
    fn eq(&self, other: &Self) -> bool {
        self.0.eq_any(other.0.as_any())
    }
}

impl Debug for ToolAction {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        self.0.debug(f)
    }
}
