//! A message in the status bar.

#[derive(Debug, Clone, PartialEq, Default)]
pub struct Message {
    pub text: String,
    pub is_error: bool,
    /// The design revision a message about a result is for (a solve's outcome): it goes once
    /// the design changes. `None`: a message about an action, which stays until the next.
    pub for_revision: Option<u64>,
}

impl Message {
    pub fn info(text: impl Into<String>) -> Message {
        Message { text: text.into(), is_error: false, for_revision: None }
    }

    pub fn error(text: impl Into<String>) -> Message {
        Message { text: text.into(), is_error: true, for_revision: None }
    }
}
