//! What a compiled module checks when it starts: that the graph it loaded
//! has the structure it was compiled for, and that each block has the type
//! it holds.

use crate::codegen::CompileError;
use crate::engine::{Block, FromPrepared, Layout, Simulation, StructureSource};

/// Checks that `actual` (the loaded graph's [`Layout`]) is the `expected`
/// one a module was compiled for; the error names the first difference and
/// says to regenerate. `graph` is the file, for the message.
pub fn check_layout(expected: &Layout, actual: &Layout, graph: &str) -> Result<(), CompileError> {
    let differs = |difference: String| {
        Err(CompileError::Structure {
            graph: graph.to_string(),
            difference,
        })
    };
    if expected.blocks.len() != actual.blocks.len() {
        return differs(format!(
            "{} blocks, compiled for {}",
            actual.blocks.len(),
            expected.blocks.len()
        ));
    }
    for (e, a) in expected.blocks.iter().zip(&actual.blocks) {
        if e.name != a.name || e.type_name != a.type_name {
            return differs(format!(
                "block `{}` ({}) where the compiled graph has `{}` ({})",
                a.name, a.type_name, e.name, e.type_name
            ));
        }
        let what = if e.inputs != a.inputs {
            Some("its inputs")
        } else if e.out != a.out || e.outputs != a.outputs {
            Some("its outputs (sizes)")
        } else if e.rate != a.rate {
            Some("its rate")
        } else if e.reads_own != a.reads_own {
            Some("its wiring to itself")
        } else if e.type_args != a.type_args {
            Some("its sizes or model")
        } else {
            None
        };
        if let Some(what) = what {
            return differs(format!("block `{}` ({}): {what}", a.name, a.type_name));
        }
        if e.structure != a.structure {
            let value = |s: &Option<StructureSource>| {
                s.as_ref()
                    .map_or_else(|| "none".to_string(), |s| s.value.clone())
            };
            let (given, compiled) = (value(&a.structure), value(&e.structure));
            return differs(
                match super::structure_text::differences(&format!("{}.", a.name), &given, &compiled)
                {
                    Some(said) => format!("block `{}` ({}): {said}", a.name, a.type_name),
                    None => format!(
                        "block `{}` ({}): its structural parameters are {given}, compiled for {compiled}",
                        a.name, a.type_name
                    ),
                },
            );
        }
    }
    if expected.order != actual.order || expected.stateful != actual.stateful {
        return differs("the schedule".to_string());
    }
    if expected.signal_len != actual.signal_len {
        return differs(format!(
            "{} signal values, compiled for {}",
            actual.signal_len, expected.signal_len
        ));
    }
    Ok(())
}

/// A copy of block `b` of `sim` (prepared, in its current state) as its
/// concrete type `T`; an error if it is another type.
pub fn take<T: Block + Clone + 'static>(sim: &Simulation, b: usize) -> Result<T, CompileError> {
    let (name, type_name) = sim.blocks().nth(b).ok_or(CompileError::NoBlock(b))?;
    sim.block(b)
        .clone_box()
        .into_any()
        .downcast::<T>()
        .map(|t| *t)
        .map_err(|_| CompileError::BlockType {
            name: name.to_string(),
            type_name,
            expected: std::any::type_name::<T>(),
        })
}

/// Block `b` of `sim` ([`take`] as the engine's type `B`) in the form `T`
/// a compiled module holds it in, with its sizes, model and structure
/// fixed ([`FromPrepared`]); an error if it is another type or does not
/// fit `T`.
pub fn take_fixed<T: FromPrepared<B>, B: Block + Clone + 'static>(
    sim: &Simulation,
    b: usize,
) -> Result<T, CompileError> {
    T::from_prepared(take::<B>(sim, b)?).map_err(CompileError::Form)
}

/// The fault of a signal buffer of another length than compiled (cannot
/// happen after [`check_layout`]; reported, not a panic).
#[cold]
pub fn wrong_length() -> crate::engine::KernelFault {
    crate::engine::KernelFault {
        block: 0,
        position: None,
        fault: crate::engine::Fault::new(
            "the signal buffer's length differs from the compiled one",
        ),
    }
}
