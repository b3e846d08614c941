//! The function table both standards expand their function list into.

/// A function the caller needs that the library does not export.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Missing(pub &'static str);

impl std::fmt::Display for Missing {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "the library does not export {}", self.0)
    }
}

impl std::error::Error for Missing {}

/// Expands a standard's function list into its pointer types, its [`Functions`] table and,
/// with the `linked` feature, its `extern "C"` declarations.
macro_rules! declare_functions {
    ([] $( $name:ident : $fty:ident ( $($arg:ident : $ty:ty),* $(,)? ) $(-> $ret:ty)? ; )*) => {
        $(
            #[doc = concat!("`", stringify!($name), "`: a pointer to the function of that name.")]
            pub type $fty = unsafe extern "C" fn($($arg: $ty),*) $(-> $ret)?;
        )*

        /// Every function of the standard, `None` where a library does not export it.
        #[derive(Clone, Copy)]
        pub struct Functions {
            $( #[doc = concat!("`", stringify!($name), "`")] pub $name: Option<$fty>, )*
        }

        impl Functions {
            /// The names of the standard's functions, in the header's order.
            pub const NAMES: &'static [&'static str] = &[$(stringify!($name)),*];

            /// Resolves every function by name from a loaded library.
            ///
            /// # Safety
            /// The library's symbols of these names must have the standard's signatures.
            #[must_use]
            pub unsafe fn load(lib: &libloading::Library) -> Self {
                Functions {
                    $( $name: lib
                        .get::<$fty>(concat!(stringify!($name), "\0").as_bytes())
                        .ok()
                        .map(|s| *s), )*
                }
            }

            /// The functions linked into this program (an exporting crate's rlib).
            #[cfg(feature = "linked")]
            #[must_use]
            pub fn linked() -> Self {
                Functions { $( $name: Some(linked::$name as $fty), )* }
            }

            /// `Ok` when the library exports every function named in `names`, else the first
            /// one it lacks (a caller's list of what it will call).
            pub fn require_all(&self, names: &[&'static str]) -> Result<(), $crate::Missing> {
                match names.iter().find(|n| self.missing().any(|m| m == **n)) {
                    Some(n) => Err($crate::Missing(n)),
                    None => Ok(()),
                }
            }

            /// The names of the functions the library does not export.
            pub fn missing(&self) -> impl Iterator<Item = &'static str> + '_ {
                [$( (stringify!($name), self.$name.is_none()), )*]
                    .into_iter()
                    .filter_map(|(n, absent)| absent.then_some(n))
            }
        }

        /// The functions as `extern "C"` symbols, resolved when the program is linked.
        #[cfg(feature = "linked")]
        pub mod linked {
            use super::*;
            extern "C" {
                $( pub fn $name($($arg: $ty),*) $(-> $ret)?; )*
            }
        }
    };
}
pub(crate) use declare_functions;
