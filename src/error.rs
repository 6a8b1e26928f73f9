//! The error style: every module returns its own error type (thiserror),
//! so that a caller can tell failures apart and the binary prints each as
//! one line.
//!
//! Most modules have an enum of what can go wrong ([`crate::files::ReadError`],
//! [`crate::preset::PresetError`], [`crate::gpu::GpuError`]). Parsers of
//! formats, whose failures are "this element of the file is wrong", carry
//! the one line that says which: [`crate::message_error!`] declares such a type.

/// Declares `pub struct $name(pub String)`: an error that is one line for
/// the user (the element of the input at fault and its value), with
/// `From<String>` and `From<&str>` so that `?` and `.into()` read as they
/// would with a plain message, and `Deref<Target = str>` to read it.
#[macro_export]
macro_rules! message_error {
    ($(#[$meta:meta])* $name:ident) => {
        $(#[$meta])*
        #[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
        #[error("{0}")]
        pub struct $name(pub String);

        impl From<String> for $name {
            fn from(message: String) -> Self {
                $name(message)
            }
        }

        impl From<&str> for $name {
            fn from(message: &str) -> Self {
                $name(message.to_string())
            }
        }

        /// The message, for callers that add context or search it.
        impl std::ops::Deref for $name {
            type Target = str;
            fn deref(&self) -> &str {
                &self.0
            }
        }

        impl PartialEq<&str> for $name {
            fn eq(&self, other: &&str) -> bool {
                self.0 == *other
            }
        }
    };
}
