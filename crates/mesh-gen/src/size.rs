//! Resolution presets.

/// Resolution preset of the procedural benchmark shapes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Size {
    /// About 1–1.5k vertices per shape: for unit tests.
    Tiny,
    /// About 5–7k vertices per shape: benchmark scale (like FAUST/SCAPE/TOSCA).
    Full,
}

impl Size {
    /// `"tiny"` or `"full"`.
    pub fn name(self) -> &'static str {
        match self {
            Size::Tiny => "tiny",
            Size::Full => "full",
        }
    }

    /// Inclusive vertex-count range the generators aim for.
    pub fn vertex_range(self) -> (usize, usize) {
        match self {
            Size::Tiny => (900, 1600),
            Size::Full => (5000, 7000),
        }
    }
}
