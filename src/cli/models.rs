//! `fpiac models`: every registered model type (the `model` parameter of
//! `Plant` and `InverseDynamics`), its parameters with units and valid
//! ranges, coordinates, gravity, domain and an example that loads.

use super::blocks::print_params;
use fpiac::models::registered_models;

/// Prints every registered model type.
pub fn list() {
    outln!(
        "Every model type M(q) qdd + h(q, qd) = tau, for the `model` parameter of a Plant or an \
         InverseDynamics (SpringsJerkInverse takes CoupledSprings' parameters without the tag). \
         Parameters: valid range [unit] (default): meaning. Coordinates count from 0 in graph \
         files (`actuated: [0]` is q1 of the paper)."
    );
    for info in registered_models() {
        outln!();
        outln!("{}: {}", info.name, info.summary);
        outln!("  coordinates: {}", info.coordinates);
        outln!("  gravity: {}", info.gravity);
        outln!("  domain: {}", info.domain);
        print_params(info.params);
        outln!("  example: model: {}", info.example);
    }
}
