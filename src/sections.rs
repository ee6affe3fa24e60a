//! The graph-file sections of fpiac's optional layers, registered whether
//! or not the layer is built in (features `plot` and `sweep`): a library
//! built without them still loads every graph file, keeps those sections'
//! text ([`crate::engine::Graph::section`]) and leaves them unused.

crate::register_section!(
    "plots",
    "figure panels drawn from a run's signals (fpiac run --plots); see fpiac::plot::PlotSpec"
);

crate::register_section!(
    "metrics",
    "which signals the sweep metrics use (fpiac sweep); see fpiac::sweep::MetricsSpec"
);

#[cfg(test)]
mod tests {
    /// Every bundled graph and controller loads and builds, whichever
    /// features the library has (`cargo test --lib --no-default-features`
    /// checks it without `plot` and `sweep`).
    #[test]
    fn every_bundled_graph_loads_with_the_features_built_in() {
        let mut files = Vec::new();
        for dir in [
            "graphs",
            "graphs/controllers",
            "graphs/control",
            "graphs/comparison",
        ] {
            for e in std::fs::read_dir(dir).unwrap() {
                let p = e.unwrap().path();
                if p.extension().is_some_and(|x| x == "ron") {
                    files.push(p);
                }
            }
        }
        assert!(files.len() > 10);
        for f in files {
            // a URDF model needs the `urdf` feature
            let text = std::fs::read_to_string(&f).unwrap();
            if !cfg!(feature = "urdf") && text.contains("\"Urdf\"") {
                continue;
            }
            let g = crate::engine::Graph::load(&f).unwrap_or_else(|e| panic!("{e}"));
            if g.dt.is_some() {
                g.build().unwrap_or_else(|e| panic!("{e}"));
            }
        }
    }
}
