//! Process-wide counters of what the plugins of this crate did, for the report printed by the
//! `custom-physics` binary. They are shared by every simulation of the process (tests check
//! results, not these counters).

use std::sync::atomic::{AtomicU64, Ordering};

static EOS_PARTICLES: AtomicU64 = AtomicU64::new(0);
static WALL_CALLS: AtomicU64 = AtomicU64::new(0);
static WALL_CONTACTS: AtomicU64 = AtomicU64::new(0);
static WALL_MAX_ACCELERATION: AtomicU64 = AtomicU64::new(0);
static PASS_CALLS: AtomicU64 = AtomicU64::new(0);
static PASS_MAX_ACCELERATION: AtomicU64 = AtomicU64::new(0);
static INTEGRATOR_STEPS: AtomicU64 = AtomicU64::new(0);

/// A copy of the counters.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Snapshot {
    /// Particles whose pressure `TaitBackground` evaluated.
    pub eos_particles: u64,
    /// Calls of the Lennard-Jones wall's `add_forces`.
    pub wall_calls: u64,
    /// Fluid–wall particle pairs closer than the wall's cut-off, summed over calls.
    pub wall_contacts: u64,
    /// Largest wall acceleration on a fluid particle, m/s².
    pub wall_max_acceleration: f64,
    /// Calls of the Morris viscosity pass.
    pub pass_calls: u64,
    /// Largest viscous acceleration of the pass, m/s².
    pub pass_max_acceleration: f64,
    /// Steps of the Euler-Cromer integrator.
    pub integrator_steps: u64,
}

/// The counters now.
pub fn snapshot() -> Snapshot {
    Snapshot {
        eos_particles: EOS_PARTICLES.load(Ordering::Relaxed),
        wall_calls: WALL_CALLS.load(Ordering::Relaxed),
        wall_contacts: WALL_CONTACTS.load(Ordering::Relaxed),
        wall_max_acceleration: f64::from_bits(WALL_MAX_ACCELERATION.load(Ordering::Relaxed)),
        pass_calls: PASS_CALLS.load(Ordering::Relaxed),
        pass_max_acceleration: f64::from_bits(PASS_MAX_ACCELERATION.load(Ordering::Relaxed)),
        integrator_steps: INTEGRATOR_STEPS.load(Ordering::Relaxed),
    }
}

fn record_max(cell: &AtomicU64, value: f64) {
    // Non-negative floats order like their bit patterns.
    cell.fetch_max(value.max(0.0).to_bits(), Ordering::Relaxed);
}

pub(crate) fn record_eos(particles: usize) {
    EOS_PARTICLES.fetch_add(particles as u64, Ordering::Relaxed);
}

pub(crate) fn record_wall(contacts: u64, max_acceleration: f64) {
    WALL_CALLS.fetch_add(1, Ordering::Relaxed);
    WALL_CONTACTS.fetch_add(contacts, Ordering::Relaxed);
    record_max(&WALL_MAX_ACCELERATION, max_acceleration);
}

pub(crate) fn record_pass(max_acceleration: f64) {
    PASS_CALLS.fetch_add(1, Ordering::Relaxed);
    record_max(&PASS_MAX_ACCELERATION, max_acceleration);
}

pub(crate) fn record_step() {
    INTEGRATOR_STEPS.fetch_add(1, Ordering::Relaxed);
}
