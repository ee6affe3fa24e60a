//! Writes the compiled module of Fig. 13 into `OUT_DIR` (the graph is
//! loaded and checked here: an invalid graph fails the build).

fn main() {
    let manifest = std::path::PathBuf::from(std::env::var("CARGO_MANIFEST_DIR").unwrap());
    let graph = manifest.join("../../graphs/fig13_springs_affine.ron");
    println!("cargo::rerun-if-changed={}", graph.display());
    let code = fpiac::codegen::module_source(&graph).unwrap_or_else(|e| panic!("{e}"));
    let out = std::path::PathBuf::from(std::env::var("OUT_DIR").unwrap());
    std::fs::write(out.join("fig13.rs"), code).unwrap();
}
