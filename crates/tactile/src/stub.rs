//! Topology C (docs/tactile-model.md §2.3): the contact shortens a stub. Each element is a
//! series branch across the line closed by its contact, as in topology A, but its coil is wound
//! along the strip: the loop closes at the contact nearest the feed, so it encloses the fixed part
//! of the coil and the stub up to the contact. With a stub fraction `s`,
//!
//! ```text
//! L_i(x) = L_i (1 + s (x - 1/2)),   R_i(x) = R0_i + rho_i x + Rc,
//! f_i(x) = f_i / sqrt(1 + s (x - 1/2)),   Z_i = R_i(x) + j (w L_i(x) - 1/(w C_i)),
//! ```
//!
//! so the position moves the resonance across the element's own sub-band
//! `[f_i / sqrt(1 + s/2), f_i / sqrt(1 - s/2)]` (about +-0.5 % for s = 0.02) and enters the branch
//! admittance through its reactance as well as its resistance; the plan's `f_i` is the
//! resonance at mid-strip, where the reader puts the tone. Everything else (the line, the
//! parasitics, the state-space form) is topology A's.
//!
//! The stub must stay within a few bandwidths: at a strip end the branch is detuned at its tone
//! by `w L s / 2`, which against the branch resistance `R0 + rho x` sets how much in-phase
//! conductance is left to detect. The default s = 0.02 detunes the reference design's top
//! element (63 kHz, L = 10 mH) by 40 ohm at the ends; s = 0.2 would detune it by 400 ohm and
//! lose contacts near the strip ends in noise.
use crate::circuit::{BranchState, Network};
use crate::error::{in_range, Result};
use crate::nodal::Netlist;
use crate::topology::{
    series_branch_netlist, series_branch_state_space, StateSpace, Topology, Wiring,
};

/// Topology C: series R-L(x)-C branches in parallel across the line, `L_i(x) = L_i (1 + s (x - 1/2))`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TopologyC {
    /// Stub fraction s in (0, 1): the share of L_i that the contact position sweeps.
    pub stub: f64,
}

impl Default for TopologyC {
    /// s = 0.02: a +-1 % inductance swing, a sub-band of about +-0.5 % of f_i.
    fn default() -> Self {
        TopologyC { stub: 0.02 }
    }
}

impl TopologyC {
    /// A checked topology C: `stub` in \[0.001, 1).
    pub fn new(stub: f64) -> Result<Self> {
        in_range("stub fraction of topology C", stub, 1e-3, 0.999)?;
        Ok(TopologyC { stub })
    }

    fn inductance(&self, network: &Network, label: usize, state: &BranchState) -> f64 {
        let e = &network.elements[label];
        let x = match *state {
            BranchState::Closed { position, .. } => position,
            // An open switch (with its capacitance) leaves the whole stub in the loop.
            BranchState::Open => 1.0,
        };
        Wiring::C { stub: self.stub }.inductance(e, x)
    }
}

impl Topology for TopologyC {
    fn name(&self) -> &'static str {
        "C: series RLC branches in parallel, the contact shortening a stub of each coil"
    }

    fn wiring(&self) -> Wiring {
        Wiring::C { stub: self.stub }
    }

    fn loaded_resistance(&self, network: &Network, label: usize, extra: f64) -> f64 {
        network.elements[label].r0 + extra + network.line.series_resistance()
    }

    fn line_terminals(&self) -> (usize, usize) {
        (2, 3)
    }

    fn netlist(&self, network: &Network, states: &[BranchState]) -> Result<Netlist> {
        series_branch_netlist(network, states, &|l, s| self.inductance(network, l, s))
    }

    fn state_space(&self, network: &Network, states: &[BranchState]) -> Result<StateSpace> {
        series_branch_state_space(network, states, &|l, s| self.inductance(network, l, s))
    }
}
