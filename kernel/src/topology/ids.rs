//! Typed arena ids: an index that says what it indexes, so a face id cannot be used
//! where an edge is meant.

macro_rules! id {
    ($name:ident, $what:literal) => {
        #[doc = concat!("The id of ", $what, " in a [`Model`](super::Model).")]
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
        pub struct $name(pub(crate) u32);

        impl $name {
            /// The arena index.
            pub fn index(self) -> usize {
                self.0 as usize
            }

            /// The id of arena index `i` (looking it up checks that it exists).
            pub fn from_index(i: usize) -> Self {
                $name(i.min(u32::MAX as usize) as u32)
            }
        }

        impl std::fmt::Display for $name {
            fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                write!(f, "{}#{}", $what, self.0)
            }
        }
    };
}

id!(VertexId, "vertex");
id!(EdgeId, "edge");
id!(LoopId, "loop");
id!(FaceId, "face");
id!(ShellId, "shell");
id!(SolidId, "solid");
id!(CurveId, "curve");
id!(SurfaceId, "surface");
