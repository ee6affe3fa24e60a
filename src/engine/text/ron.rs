//! The RON options of graph files, defined once: every reader of a graph
//! file, a model file, a section or a `--set` value uses them.

/// The RON options of graph files (and of `--set` values): implicit `Some`
/// (an optional parameter is written as its value).
pub fn ron_options() -> ron::Options {
    ron::Options::default().with_default_extension(ron::extensions::Extensions::IMPLICIT_SOME)
}
