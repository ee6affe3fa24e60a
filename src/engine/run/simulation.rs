//! [`Simulation`]: a checked graph compiled into a flat schedule over
//! preallocated buffers. The cycle loop does not allocate.

use crate::engine::record::log::{EMPTY_LOG, Recorder, SignalLog};
use crate::engine::run::fault::{RunFault, all_below, round_time};
use crate::engine::run::kernel::{BlockLayout, Kernel, Layout};
use crate::engine::system::block::{Block, Cycle};
use crate::engine::system::io::{Inputs, Outputs};
use crate::engine::system::signal::Signal;

/// A block's buffers: where its inputs are read and its outputs written.
///
/// Every input port reads a contiguous range of the signal buffer (a whole
/// output, or a selection of it), so inputs are read in place: nothing is
/// gathered. Outputs are written in place too, into the block's range of the
/// signal buffer, except for a block that reads its own outputs (through a
/// non-feedthrough port): it writes into `out_buf`, which is then copied.
#[derive(Debug, Clone)]
pub(crate) struct BlockIo {
    /// Per input port, its `(start, end)` in the signal buffer.
    pub in_ranges: Vec<(usize, usize)>,
    /// The block's outputs, `out.0..out.1` in the signal buffer.
    pub out: (usize, usize),
    /// Per output port, its `(start, end)` relative to `out.0`.
    pub out_ranges: Vec<(usize, usize)>,
    /// Scratch space for the outputs of one cycle of a block that reads its
    /// own outputs (empty otherwise).
    pub out_buf: Vec<f64>,
    /// The block runs every `rate` base cycles and holds its outputs in
    /// between.
    pub rate: usize,
}

impl BlockIo {
    /// The buffers of a block, with `out_buf` allocated only if an input
    /// reads the block's own outputs.
    pub fn new(
        in_ranges: Vec<(usize, usize)>,
        out: (usize, usize),
        out_ranges: Vec<(usize, usize)>,
        rate: usize,
    ) -> Self {
        let (o0, o1) = out;
        let reads_own = in_ranges.iter().any(|&(a, e)| a < o1 && o0 < e);
        BlockIo {
            in_ranges,
            out,
            out_ranges,
            out_buf: if reads_own {
                vec![0.0; o1 - o0]
            } else {
                Vec::new()
            },
            rate,
        }
    }

    /// Whether the block runs in base cycle `k`, and the cycle it sees then
    /// ([`Cycle::at_rate`]). (A graph whose blocks all have rate 1 never
    /// asks: every block runs.)
    #[inline(always)]
    fn runs(&self, base: &Cycle) -> Option<Cycle> {
        base.at_rate(self.rate)
    }
}

/// The cycle that block `io` sees in base cycle `base`, if it runs then:
/// `base` itself in a graph without rates (`MULTI` false: no test at all),
/// else its own cycle, written into `own`.
#[inline(always)]
fn seen<'a, const MULTI: bool>(
    io: &BlockIo,
    base: &'a Cycle,
    own: &'a mut Cycle,
) -> Option<&'a Cycle> {
    if !MULTI {
        return Some(base);
    }
    *own = io.runs(base)?;
    Some(own)
}

/// The summary of a run of `cycles` cycles of `dt` that took `wall`
/// seconds: `10000 cycles, 10 s simulated, 0.075 s wall, 133882 cycles/s`.
pub fn run_summary(cycles: usize, dt: f64, wall: f64) -> String {
    let rate = if wall > 0.0 {
        cycles as f64 / wall
    } else {
        f64::INFINITY
    };
    format!(
        "{cycles} cycles, {} s simulated, {wall:.3} s wall, {rate:.0} cycles/s",
        round_time(cycles as f64 * dt)
    )
}

/// What the compiler hands to [`Simulation::new`].
pub(crate) struct Parts {
    pub name: String,
    pub dt: f64,
    pub cycles: usize,
    pub blocks: Vec<Box<dyn Block>>,
    pub names: Vec<String>,
    pub types: Vec<&'static str>,
    /// Output port names per block.
    pub ports: Vec<Vec<String>>,
    /// Resolved output port types per block (for `fpiac dot`).
    pub output_types: Vec<Vec<Option<Signal>>>,
    /// Resolved input port types per block (what `prepare` was given).
    pub input_types: Vec<Vec<Signal>>,
    pub io: Vec<BlockIo>,
    /// The schedule: block indices in output order.
    pub order: Vec<usize>,
    /// Length of the signal buffer.
    pub signal_len: usize,
    /// Names of the recorded columns.
    pub columns: Vec<String>,
    /// Recorded ranges of the signal buffer.
    pub recorded: Vec<(usize, usize)>,
    pub divergence_bound: Option<f64>,
}

/// A compiled graph, ready to run.
///
/// ```
/// # use fpiac::engine::Graph;
/// # use fpiac::blocks::Constant;
/// # let mut g = Graph::new("c", 0.1, 1.0);
/// # g.add("c", Constant::new(vec![2.0]));
/// let mut sim = g.build()?;
/// sim.run()?;                 // all cycles; signals in sim.log()
/// sim.reset();                // back to cycle 0, same parameters
/// sim.run()?;                 // same signals again
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug, Clone)]
pub struct Simulation {
    name: String,
    dt: f64,
    cycles: usize,
    k: usize,
    pub(super) blocks: Vec<Box<dyn Block>>,
    pub(super) names: Vec<String>,
    pub(super) types: Vec<&'static str>,
    ports: Vec<Vec<String>>,
    output_types: Vec<Vec<Option<Signal>>>,
    pub(super) input_types: Vec<Vec<Signal>>,
    pub(super) io: Vec<BlockIo>,
    order: Vec<usize>,
    /// The blocks with a state ([`Block::has_state`]), in graph order.
    stateful: Vec<usize>,
    /// Whether some block has a rate other than 1.
    multirate: bool,
    signals: Vec<f64>,
    recorded: Vec<(usize, usize)>,
    log: Box<dyn Recorder>,
    recording: bool,
    limit: f64,
}

impl Simulation {
    pub(crate) fn new(parts: Parts) -> Self {
        let log = Box::new(SignalLog::with_capacity(parts.columns, parts.cycles));
        let multirate = parts.io.iter().any(|io| io.rate != 1);
        let stateful = (0..parts.blocks.len())
            .filter(|&b| parts.blocks[b].has_state())
            .collect();
        let mut sim = Simulation {
            name: parts.name,
            dt: parts.dt,
            cycles: parts.cycles,
            k: 0,
            blocks: parts.blocks,
            names: parts.names,
            types: parts.types,
            ports: parts.ports,
            output_types: parts.output_types,
            input_types: parts.input_types,
            io: parts.io,
            order: parts.order,
            stateful,
            multirate,
            signals: vec![0.0; parts.signal_len],
            recorded: parts.recorded,
            log,
            recording: true,
            limit: parts.divergence_bound.unwrap_or(f64::INFINITY),
        };
        sim.reset();
        sim
    }

    /// The graph's name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Length of a cycle (s).
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// Number of cycles of a full run.
    pub fn cycles(&self) -> usize {
        self.cycles
    }

    /// The next cycle to compute.
    pub fn cycle(&self) -> usize {
        self.k
    }

    /// The schedule: block names in the order their outputs are computed.
    pub fn schedule(&self) -> Vec<&str> {
        self.order.iter().map(|&b| self.names[b].as_str()).collect()
    }

    /// Names and types of the blocks, in graph order.
    pub fn blocks(&self) -> impl Iterator<Item = (&str, &'static str)> {
        self.names
            .iter()
            .map(String::as_str)
            .zip(self.types.iter().copied())
    }

    /// Turns recording on or off (on by default). Off, runs keep no signals.
    pub fn set_recording(&mut self, on: bool) {
        self.recording = on;
    }

    /// The recorded signals, when they are kept in memory (the default);
    /// an empty log when another [`Recorder`] is installed.
    pub fn log(&self) -> &SignalLog {
        self.log.memory().unwrap_or(&EMPTY_LOG)
    }

    /// Moves the recorded signals out when they are kept in memory (an
    /// empty log, with the columns, stays); an empty log otherwise. For a
    /// host that keeps the log of a finished run without copying it.
    pub fn take_log(&mut self) -> SignalLog {
        self.log.take_memory().unwrap_or_default()
    }

    /// The recorder (an in-memory [`SignalLog`] unless replaced).
    pub fn recorder(&self) -> &dyn Recorder {
        self.log.as_ref()
    }

    /// The recorder, mutable (e.g. to [`Recorder::finish`] a stream).
    pub fn recorder_mut(&mut self) -> &mut dyn Recorder {
        self.log.as_mut()
    }

    /// Records through `recorder` from now on (e.g. a
    /// [`StreamLog`](crate::engine::record::stream::StreamLog)); returns the previous one.
    pub fn set_recorder(&mut self, recorder: Box<dyn Recorder>) -> Box<dyn Recorder> {
        std::mem::replace(&mut self.log, recorder)
    }

    /// The resolved type of output `port` (by index) of block `b` (flat
    /// graph order, as [`Simulation::blocks`]).
    pub(crate) fn output_type(&self, b: usize, port: usize) -> Option<Signal> {
        self.output_types.get(b)?.get(port).copied().flatten()
    }

    /// The current value of output `port` of block `block`, as of the last
    /// computed cycle.
    pub fn output(&self, block: &str, port: &str) -> Option<&[f64]> {
        let b = self.names.iter().position(|n| n == block)?;
        let p = self.ports[b].iter().position(|n| n == port)?;
        let (a, e) = self.io[b].out_ranges[p];
        let o = self.io[b].out.0;
        Some(&self.signals[o + a..o + e])
    }

    /// Back to cycle 0: every block's initial state, an empty log.
    pub fn reset(&mut self) {
        self.k = 0;
        for b in &mut self.blocks {
            b.reset();
        }
        self.signals.fill(0.0);
        for io in &mut self.io {
            io.out_buf.fill(0.0);
        }
        self.log.clear();
    }

    /// Computes one cycle: all outputs in schedule order, the record, then
    /// all state updates. On a fault nothing of the faulty cycle is recorded.
    #[inline]
    pub fn step(&mut self) -> Result<(), RunFault> {
        if self.multirate {
            self.step_with::<true>()
        } else {
            self.step_with::<false>()
        }
    }

    /// [`Simulation::step`], with the rate tests compiled in only if `MULTI`.
    #[inline(always)]
    fn step_with<const MULTI: bool>(&mut self) -> Result<(), RunFault> {
        let base = Cycle::new(self.k, self.dt);
        for i in 0..self.order.len() {
            let b = self.order[i];
            let io = &mut self.io[b];
            // a block of rate N runs in cycles k % N == 0 and holds its
            // outputs (they stay in the signal buffer) in between
            let mut own = base;
            let Some(cycle) = seen::<MULTI>(io, &base, &mut own) else {
                continue;
            };
            let (o0, o1) = io.out;
            let result = if io.out_buf.is_empty() {
                // in place: the inputs lie before or after the outputs
                let (lo, rest) = self.signals.split_at_mut(o0);
                let (out, hi) = rest.split_at_mut(o1 - o0);
                let u = Inputs::split(lo, hi, o1, &io.in_ranges);
                let mut y = Outputs::new(out, &io.out_ranges);
                self.blocks[b].output(cycle, &u, &mut y)
            } else {
                let u = Inputs::new(&self.signals, &io.in_ranges);
                let mut y = Outputs::new(&mut io.out_buf, &io.out_ranges);
                let r = self.blocks[b].output(cycle, &u, &mut y);
                self.signals[o0..o1].copy_from_slice(&io.out_buf);
                r
            };
            if let Err(f) = result {
                // a non-finite value upstream is the cause, if there is one
                return Err(self
                    .first_bad_output(i, &base)
                    .unwrap_or_else(|| self.fault(b, &base, f.message)));
            }
        }
        self.check_and_record(all_below(&self.signals, self.limit), &base)?;
        for &b in &self.stateful {
            let io = &self.io[b];
            let mut own = base;
            let Some(cycle) = seen::<MULTI>(io, &base, &mut own) else {
                continue;
            };
            let u = Inputs::new(&self.signals, &io.in_ranges);
            if let Err(f) = self.blocks[b].update(cycle, &u) {
                return Err(self.fault(b, &base, f.message));
            }
        }
        self.k += 1;
        Ok(())
    }

    /// The end of the output phase: one pass over every output (NaN,
    /// infinities, the default limit, and the bound; the first block in
    /// schedule order is the culprit), then the record.
    #[inline(always)]
    fn check_and_record(&mut self, below: bool, base: &Cycle) -> Result<(), RunFault> {
        if !below && let Some(f) = self.first_bad_output(self.order.len(), base) {
            return Err(f);
        }
        if self.recording {
            self.log.record(base.t, &self.signals, &self.recorded);
        }
        Ok(())
    }

    /// [`Simulation::step`] with the blocks' calls made by `kernel` (a
    /// compiled schedule of this simulation's graph, see [`Kernel`]) instead
    /// of the simulation's own blocks: the same cycle, check, record, faults
    /// and messages. `kernel` must have been made for this simulation's
    /// [`Layout`] (it checks so when it is made).
    #[inline]
    pub fn step_kernel<K: Kernel>(&mut self, kernel: &mut K) -> Result<(), RunFault> {
        let base = Cycle::new(self.k, self.dt);
        if let Err(e) = kernel.outputs(&base, &mut self.signals) {
            let upstream = match e.position {
                Some(i) => self.first_bad_output(i, &base),
                None => None,
            };
            return Err(upstream.unwrap_or_else(|| self.fault(e.block, &base, e.fault.message)));
        }
        let below = kernel.all_below(&self.signals, self.limit);
        self.check_and_record(below, &base)?;
        if let Err(e) = kernel.updates(&base, &self.signals) {
            return Err(self.fault(e.block, &base, e.fault.message));
        }
        self.k += 1;
        Ok(())
    }

    /// [`Simulation::run`] through `kernel` ([`Simulation::step_kernel`]).
    pub fn run_kernel<K: Kernel>(&mut self, kernel: &mut K) -> Result<(), RunFault> {
        while self.k < self.cycles {
            self.step_kernel(kernel)?;
        }
        Ok(())
    }

    /// The simulation's structure: what a compiled schedule fixes.
    pub fn layout(&self) -> Layout {
        Layout {
            signal_len: self.signals.len(),
            blocks: (0..self.blocks.len())
                .map(|b| {
                    let io = &self.io[b];
                    let form = self.blocks[b].compiled_form();
                    BlockLayout {
                        name: self.names[b].clone(),
                        type_name: self.types[b].to_string(),
                        inputs: io.in_ranges.clone(),
                        out: io.out,
                        outputs: io.out_ranges.clone(),
                        rate: io.rate,
                        reads_own: !io.out_buf.is_empty(),
                        type_args: form.map_or_else(Vec::new, |f| f.type_args()),
                        structure: form.and_then(|f| f.structure_source()),
                    }
                })
                .collect(),
            order: self.order.clone(),
            stateful: self.stateful.clone(),
        }
    }

    /// Block `b` (graph order, as [`Simulation::blocks`]), prepared for
    /// this simulation and in its current state.
    pub fn block(&self, b: usize) -> &dyn Block {
        self.blocks[b].as_ref()
    }

    /// Runs the remaining cycles of the run (all of them after a reset).
    pub fn run(&mut self) -> Result<(), RunFault> {
        while self.k < self.cycles {
            self.step()?;
        }
        Ok(())
    }

    /// The fault for the first of the first `n` scheduled blocks with an
    /// output that is not finite or reaches the bound, if any.
    #[cold]
    fn first_bad_output(&self, n: usize, cycle: &Cycle) -> Option<RunFault> {
        let limit = self.limit;
        self.order[..n].iter().find_map(|&b| {
            let (o0, o1) = self.io[b].out;
            let out = &self.signals[o0..o1];
            let i = out.iter().position(|v| v.is_nan() || v.abs() >= limit)?;
            let msg = self.non_finite(b, i, out[i]);
            Some(self.fault(b, cycle, msg))
        })
    }

    #[cold]
    fn fault(&self, b: usize, cycle: &Cycle, message: String) -> RunFault {
        RunFault {
            block: self.names[b].clone(),
            block_type: self.types[b],
            cycle: cycle.k,
            time: cycle.t,
            message,
        }
    }

    fn non_finite(&self, b: usize, i: usize, v: f64) -> String {
        let io = &self.io[b];
        let p = io
            .out_ranges
            .iter()
            .position(|&(a, e)| i >= a && i < e)
            .unwrap_or(0);
        let comp = i - io.out_ranges.get(p).map_or(0, |r| r.0);
        let port = self.ports[b].get(p).map_or("?", String::as_str);
        if v.is_finite() {
            format!(
                "output `{}.{port}[{comp}]` = {v:e} reached the divergence bound {:e} (the controller or the plant diverged)",
                self.names[b], self.limit
            )
        } else {
            format!(
                "output `{}.{port}[{comp}]` is {v} (the controller or the plant diverged)",
                self.names[b]
            )
        }
    }
}
