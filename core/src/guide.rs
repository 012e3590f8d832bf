//! # Writing physics plugins
//!
//! Ressac's physics lives in plugins behind traits. A plugin written in your own crate is
//! used exactly like a bundled one: implement the trait, register a scene name with
//! [typetag](https://docs.rs/typetag), link the crate, and name it in a scene file. The crate
//! `ressac-custom-physics` (`examples/custom-physics/`) is a complete example: a truncated
//! Gaussian kernel, Tait with a background pressure, Morris laminar viscosity as an extra
//! pair pass, an Euler-Cromer integrator, a wall-clearance gauge and a Lennard-Jones wall,
//! run from `examples/custom-physics/scenes/custom.toml`.
//!
//! ## Which trait for which physics
//!
//! | physics | implement | scene section | called |
//! |---|---|---|---|
//! | smoothing kernel | [`Kernel`], registered with [`kernel_plugin!`](crate::kernel_plugin) | `[kernel] type = ".."` | inlined in the pair loop |
//! | equation of state | [`EquationOfState`] | `[eos] type = ".."` | once per particle per evaluation, batched |
//! | time integration | [`Integrator`] | `[integrator] type = ".."` | once per step |
//! | walls | [`WallModel`], registered with [`wall_plugin!`](crate::wall_plugin) | `[wall] type = ".."` | before and after the interaction pass |
//! | measurements | [`Gauge`], registered with [`gauge_plugin!`](crate::gauge_plugin) | `[[gauges]] type = ".."` | every `run.gauge_interval` |
//! | tank motion | [`Motion`] | `[tank.motion] type = ".."` | every evaluation |
//! | viscosity, density diffusion | [`ViscosityTerm`], [`DiffusionTerm`] | `[viscosity]`, `[density_diffusion]` | inlined in the pair loop |
//! | any other pair physics | [`ExtraPairPass`] + [`PairPassPlugin`] | `[[pair_passes]] type = ".."` | after the interaction pass |
//!
//! The built-in viscosity and density-diffusion terms are a closed set ([`ViscosityChoice`],
//! [`DiffusionChoice`]): the interaction pass is monomorphised over them and the kernel, so a
//! pair term costs nothing when absent and inlines when present. Pair physics of your own
//! (surface tension, another viscosity law) is an [`ExtraPairPass`]: one virtual call per
//! evaluation, its own loop over the neighbour grid.
//!
//! ## Conventions: what each method returns
//!
//! SI units throughout; in 2D a "mass" is kg/m and a pressure force per unit length.
//!
//! - **Kernel.** `W(r, h) = σ_d / h^d · f(q)`, `q = r/h`. [`Kernel::shape`] is `f(q)`,
//!   [`Kernel::shape_derivative`] is `f'(q)` (≤ 0 for a bell-shaped kernel),
//!   [`Kernel::support`] the cut-off in units of h (`f(q) = 0` beyond), and
//!   [`Kernel::normalisation`] `σ_d` so that `∫ W dV = 1` in `d` = 1, 2, 3 dimensions. The
//!   pass uses `∇_i W_ij = F(r) (x_i − x_j)` with `F(r) = σ_d / h^(d+2) · f'(q) / q`
//!   ([`KernelEval::gradient_factor`]); `F ≤ 0`, so `∇_i W_ij` points from i towards j.
//!   `f'(q)/q` comes from [`Kernel::shape_derivative_over_q`], which divides by default;
//!   override it when `f'` has a factor q (Wendland C2's is `−5 (1 − q/2)³`) to save a
//!   division per pair.
//! - **Interaction pass** ([`crate::force`]): continuity
//!   `dρ_i/dt = Σ_j m_j (v_i − v_j)·∇_i W_ij`, momentum
//!   `dv_i/dt = g − Σ_j m_j (p_i/ρ_i² + p_j/ρ_j²) ∇_i W_ij + viscosity` (`p/ρ²` of every
//!   particle is [`PassInput::pressure_term`], computed once per evaluation). An
//!   [`ExtraPairPass::add`] *adds* its `dv_i/dt` (m/s²) and `dρ_i/dt` (kg/m³/s) to the fluid
//!   entries `0..fluid_count` of [`PassOutput`]; it must not overwrite them, and it should be
//!   a gather (each particle sums over its own neighbours and writes only its own entry) so it
//!   can run in parallel and stays deterministic. It receives the kernel's support radius but
//!   not the kernel: evaluate the scene's kernel through [`DynKernel`] (a copy of
//!   `scene.kernel` made with [`clone_via_json`]) or bring a kernel of its own.
//! - **Equation of state.** [`EquationOfState::pressure`] in Pa *relative to the ambient
//!   pressure at the free surface*: scenes build their initial state with
//!   `density(ρ0 g depth)` and the free surface carries zero pressure, so `density(0)` is the
//!   density of fluid at rest at the surface. [`EquationOfState::density`] is the inverse of
//!   `pressure`, [`EquationOfState::sound_speed`] is `sqrt(dp/dρ)` (it sets the time step),
//!   and [`EquationOfState::calibrate`] receives ρ0 and c0 once before the run and returns a
//!   [`SceneError`] naming the bad parameter. Override [`EquationOfState::evaluate`] to
//!   vectorise the batch.
//! - **Integrator.** [`Integrator::step`] advances [`OdeState`] (flat `f64` slices of the
//!   moving particles: one implementation serves 2D and 3D) from `t` to `t + dt`, calling
//!   [`OdeSystem::evaluate`] as many times as [`Integrator::evaluations_per_step`] says.
//!   After `evaluate`, `acceleration` and `density_rate` hold the derivatives at the current
//!   state. The system reorders its particles by cell between steps; an integrator that
//!   keeps per-particle values from one step to the next (as `Symplectic` keeps the
//!   previous derivatives) moves them in [`Integrator::reorder`], helped by
//!   [`reorder_strided`].
//! - **Wall model.** [`WallModel::boundary_in_sums`] says whether wall particles enter the
//!   SPH sums; [`WallModel::prepare`] sets their pressure, density and velocity before the
//!   pass; [`WallModel::add_forces`] adds accelerations (m/s²) to fluid particles after it
//!   (and density rates, kg/m³/s, for walls outside the sums whose force follows the
//!   fluid's density, as the repulsive walls' mirrored pressure does),
//!   and [`WallModel::potential_energy`] gives their potential energy when they derive from
//!   one (the energy watchdog counts it).
//!   [`WallPlugin::build_2d`] checks the parameters and returns the model or a
//!   [`SceneError`].
//! - **Gauge.** [`Gauge::measure`] returns one number per gauge time, or `None` for an empty
//!   cell; positions in the tank frame ([`GaugeView::tank_position`]).
//!
//! ## A plugin gets only what it asks for
//!
//! No plugin sees the whole simulation. Each stage hands its plugin a view with exactly the
//! slices that stage may read or write: [`EquationOfState::evaluate`] gets densities and
//! fills pressures and sound speeds; an integrator gets [`OdeState`]; a wall model gets
//! [`WallPrepare`] (it may set boundary pressure, density and velocity) and [`WallForces`]
//! (read-only, plus the acceleration slice); an extra pass gets [`PassInput`] (read-only) and
//! [`PassOutput`]; a gauge gets [`GaugeView`]. Arrays that only some physics needs are
//! allocated only when a plugin asks for them: [`Particles::anchor`] (rest positions of
//! moving walls) exists when the tank moves, and [`Particles::viscous_velocity`] when the wall
//! model returns `true` from [`WallModel::needs_viscous_velocity`]. Parameters that a plugin
//! needs from the scene belong where they fail before any time step: when the scene is read
//! ([`EquationOfState::calibrate`], [`GaugePlugin::validate`], and serde itself:
//! `deny_unknown_fields`, `#[serde(try_from = "...")]` for a kernel, which has no check of
//! its own) or when the simulation is built ([`WallPlugin::build_2d`] returns a
//! [`SceneError`]).
//!
//! ## State across steps: checkpoints
//!
//! A run with `run.checkpoint_interval` saves its whole state so that `ressac run --restart`
//! continues it bit for bit ([`crate::checkpoint`]). The scene rebuilds every plugin; what a
//! plugin changes while the run goes on it must save itself. Wall models, interaction
//! passes, extra pair passes, equations of state and motions are called through `&self`
//! during a run, so they hold no such state. An [`Integrator`] and a [`Gauge`] are called
//! through `&mut self`: one that keeps something from one step (or one measurement) to the
//! next overrides [`Integrator::save_state`] and [`Integrator::restore_state`] (or
//! [`Gauge::save_state`], [`Gauge::restore_state`]), writing with a
//! [`StateWriter`](crate::checkpoint::StateWriter) and reading back in the same order with a
//! [`StateReader`](crate::checkpoint::StateReader) (`f64` values come back exactly). The
//! defaults save nothing, which is right for a plugin whose scratch buffers are filled anew
//! before they are read. Per-particle history is saved in the particles' current order, the
//! order in which [`Integrator::reorder`] keeps it:
//!
//! ```
//! use ressac_core::checkpoint::{StateError, StateReader, StateWriter};
//! # #[derive(Default)]
//! # struct Leapfrog { previous_acceleration: Vec<f64>, started: bool }
//! impl Leapfrog {
//!     // The bodies of `Integrator::save_state` and `Integrator::restore_state`.
//!     fn save_state(&self, state: &mut StateWriter) {
//!         state.bool(self.started);
//!         state.f64s(&self.previous_acceleration);
//!     }
//!     fn restore_state(&mut self, state: &mut StateReader) -> Result<(), StateError> {
//!         self.started = state.bool()?;
//!         self.previous_acceleration = state.f64s()?;
//!         Ok(())
//!     }
//! }
//! let saved = Leapfrog { previous_acceleration: vec![0.1, -9.81], started: true };
//! let mut w = StateWriter::new();
//! saved.save_state(&mut w);
//! let bytes = w.into_bytes();
//! let mut restored = Leapfrog::default();
//! restored.restore_state(&mut StateReader::new(&bytes)).unwrap();
//! assert_eq!(restored.previous_acceleration, saved.previous_acceleration);
//! ```
//!
//! The run checks that a restore reads every byte its save wrote, so a checkpoint of another
//! version of the plugin is refused rather than misread.
//!
//! ## Registration and linking
//!
//! Each plugin trait is `#[typetag::serde(tag = "type")]`: a scene section
//! `[eos] type = "MyEos"` is deserialised into whichever type registered the name `"MyEos"`
//! with `#[typetag::serde(name = "MyEos")]`. The registrations are collected at program
//! start from every crate *linked into the program*. The linker drops a library crate none
//! of whose items is used, and its registrations with it, so each plugin crate offers an
//! empty `pub fn link() {}` (`ressac_kernels::link()`, `ressac_eos::link()`,
//! `ressac_integrators::link()`, `ressac_boundaries::link()`) to call once before reading a
//! scene. [`catalogue::catalogue`](crate::catalogue::catalogue) lists every registered name
//! with its parameters and defaults (`ressac plugins`); a plugin with required parameters
//! adds an example of them with one line, `ressac_core::plugin_example!("MyGauge", "name =
//! \"g\"\nx = 0.1");`, so the listing shows their types. An `Option` parameter left at
//! `None` is listed as unset by default when the plugin's table has
//! `#[serde(deny_unknown_fields)]` (its keys are then known). Naming a plugin that is not
//! registered stops the scene with a one-line error that lists the registered names:
//!
//! ```
//! use ressac_core::Scene;
//! // No kernel crate is linked into this example: the list of known kernels is empty.
//! let err = Scene::from_toml("[kernel]\ntype = \"Gaussian\"\n", &[]).unwrap_err();
//! let message = err.to_string();
//! assert!(message.contains("unknown variant `Gaussian`"), "{message}");
//! assert!(message.contains("there are no variants"), "{message}");
//! ```
//!
//! With kernels registered, the message reads ``unknown variant `Gaussian`, expected one of
//! `CubicSpline`, `QuinticSpline`, ...`` (the complete example below checks it).
//!
//! ## A complete example
//!
//! A kernel, an equation of state, an integrator, a wall model and a gauge, registered and
//! and a pair pass, registered and named in a scene, then the scene run.
//! The same code in a crate of its own works unchanged (add `serde` and `typetag` to its
//! dependencies).
//!
//! ```
//! use ressac_core::eos::{EosReference, EquationOfState};
//! use ressac_core::force::{ExtraPairPass, PairPassContext, PairPassPlugin, PassInput, PassOutput};
//! use ressac_core::gauges::{Gauge, GaugeView};
//! use ressac_core::integrator::{Integrator, OdeSystem};
//! use ressac_core::kernel::Kernel;
//! use ressac_core::neighbours::ParticleSet;
//! use ressac_core::wall::{WallModel, WallPrepare};
//! use ressac_core::{DVec2, DVec3, RunError, Scene, SceneError, Vector};
//! use serde::{Deserialize, Serialize};
//!
//! // A kernel: f(q) = (1 − q²/4)³ on q < 2 (the "poly6" shape), σ_d = 1 / ∫ f dᵈq.
//! #[derive(Clone, Copy, Debug, Serialize, Deserialize)]
//! struct Bell;
//! impl Kernel for Bell {
//!     fn support(&self) -> f64 { 2.0 }
//!     fn shape(&self, q: f64) -> f64 { if q < 2.0 { (1.0 - 0.25 * q * q).powi(3) } else { 0.0 } }
//!     fn shape_derivative(&self, q: f64) -> f64 {
//!         if q < 2.0 { -1.5 * q * (1.0 - 0.25 * q * q).powi(2) } else { 0.0 }
//!     }
//!     fn normalisation(&self, dim: usize) -> f64 {
//!         let pi = std::f64::consts::PI;
//!         [35.0 / 64.0, 1.0 / pi, 315.0 / (512.0 * pi)][dim - 1]
//!     }
//! }
//! ressac_core::kernel_plugin!(Bell, "Bell");
//!
//! // An equation of state: Tait, p = B((ρ/ρ0)^7 − 1), B = c0² ρ0 / 7.
//! #[derive(Clone, Debug, Default, Serialize, Deserialize)]
//! struct MyTait {
//!     #[serde(skip)] rho0: f64,
//!     #[serde(skip)] c0: f64,
//! }
//! #[typetag::serde(name = "MyTait")]
//! impl EquationOfState for MyTait {
//!     fn calibrate(&mut self, reference: EosReference) -> Result<(), SceneError> {
//!         self.rho0 = reference.density;
//!         self.c0 = reference.sound_speed;
//!         Ok(())
//!     }
//!     fn pressure(&self, rho: f64) -> f64 {
//!         self.c0 * self.c0 * self.rho0 / 7.0 * ((rho / self.rho0).powi(7) - 1.0)
//!     }
//!     fn density(&self, p: f64) -> f64 {
//!         self.rho0 * (p * 7.0 / (self.c0 * self.c0 * self.rho0) + 1.0).powf(1.0 / 7.0)
//!     }
//!     fn sound_speed(&self, rho: f64) -> f64 { self.c0 * (rho / self.rho0).powi(3) }
//! }
//!
//! // An integrator: symplectic Euler (kick, drift, then the density with the new velocity).
//! #[derive(Clone, Debug, Default, Serialize, Deserialize)]
//! struct SymplecticEuler;
//! #[typetag::serde(name = "SymplecticEuler")]
//! impl Integrator for SymplecticEuler {
//!     fn evaluations_per_step(&self) -> usize { 2 }
//!     fn order(&self) -> usize { 1 }
//!     fn step(&mut self, system: &mut dyn OdeSystem, t: f64, dt: f64) -> Result<(), RunError> {
//!         system.evaluate(t)?;
//!         {
//!             let s = system.state();
//!             for (v, a) in s.velocity.iter_mut().zip(s.acceleration) { *v += dt * a; }
//!             for (x, v) in s.position.iter_mut().zip(s.velocity.iter()) { *x += dt * v; }
//!         }
//!         system.evaluate(t + dt)?;
//!         let s = system.state();
//!         for (rho, d) in s.density.iter_mut().zip(s.density_rate) { *rho += dt * d; }
//!         Ok(())
//!     }
//! }
//!
//! // A wall model: dynamic boundary particles (in the sums, density by continuity, never
//! // below the density of zero pressure).
//! #[derive(Clone, Debug, Default, Serialize, Deserialize)]
//! struct Dynamic;
//! impl<V: Vector> WallModel<V> for Dynamic {
//!     fn boundary_density_evolves(&self) -> bool { true }
//!     fn prepare(&self, c: &mut WallPrepare<V>) {
//!         let rest = c.eos.density(0.0);
//!         for b in c.fluid_count..c.density.len() {
//!             if c.density[b] < rest { c.density[b] = rest; c.pressure[b] = 0.0; }
//!         }
//!     }
//! }
//! ressac_core::wall_plugin!(Dynamic, "Dynamic");
//!
//! // A gauge: the largest fluid density.
//! #[derive(Clone, Debug, Serialize, Deserialize)]
//! struct MaxDensity { name: String }
//! impl<V: Vector> Gauge<V> for MaxDensity {
//!     fn measure(&mut self, view: &GaugeView<V>) -> Option<f64> {
//!         let p = view.particles;
//!         p.density[..p.fluid_count].iter().cloned().reduce(f64::max)
//!     }
//! }
//! ressac_core::gauge_plugin!(MaxDensity, "MaxDensity");
//!
//! // A pair pass: a drag towards the mean velocity of the neighbours (a crude viscosity),
//! // dv_i/dt += −k Σ_j (m_j/ρ_j) W_ij (v_i − v_j).
//! struct Drag { k: f64, kernel: Bell, h: f64 }
//! impl<V: Vector> ExtraPairPass<V> for Drag {
//!     fn name(&self) -> String { format!("Drag(k = {})", self.k) }
//!     fn add(&self, input: &PassInput<V>, radius: f64, output: &mut PassOutput<V>) {
//!         let sigma = self.kernel.normalisation(V::DIM) / self.h.powi(V::DIM as i32);
//!         for i in 0..input.fluid_count {
//!             let mut sum = V::ZERO;
//!             input.grid.for_each_neighbour(
//!                 input.position[i], input.position, radius * radius, ParticleSet::Fluid,
//!                 |j, _offset, r2| {
//!                     let w = sigma * self.kernel.shape(r2.sqrt() / self.h);
//!                     sum += (input.velocity[i] - input.velocity[j])
//!                         * (input.mass[j] / input.density[j] * w);
//!                 },
//!             );
//!             output.acceleration[i] += sum * (-self.k); // add, never overwrite
//!         }
//!     }
//! }
//! // Its scene entry, `[[pair_passes]] type = "Drag"`, built with the scene's parameters.
//! #[derive(Clone, Debug, Serialize, Deserialize)]
//! struct DragEntry { k: f64 }
//! #[typetag::serde(name = "Drag")]
//! impl PairPassPlugin for DragEntry {
//!     fn build_2d(&self, c: &PairPassContext) -> Result<Box<dyn ExtraPairPass<DVec2>>, SceneError> {
//!         Ok(Box::new(Drag { k: self.k, kernel: Bell, h: c.spec.smoothing_length }))
//!     }
//! }
//!
//! // The plugins pass Ressac's kernel checks (see "Testing a plugin" below).
//! use ressac_core::testing::{gradient_consistency, radial_integral};
//! for dim in 1..=3 { assert!((radial_integral(&Bell, dim) - 1.0).abs() < 1e-9); }
//! assert!(gradient_consistency(&Bell) < 1e-6);
//!
//! // A scene naming them: still water, 0.2 m × 0.1 m, in a 0.3 m × 0.15 m tank.
//! let text = r#"
//!     name = "guide"
//!     [physics]
//!     gravity = [0.0, -9.81]
//!     density = 1000.0
//!     kinematic_viscosity = 1.0e-6
//!     [resolution]
//!     spacing = 0.01
//!     [tank]
//!     size = [0.3, 0.15]
//!     [[fluid]]
//!     min = [0.0, 0.0]
//!     max = [0.2, 0.1]
//!     [kernel]
//!     type = "Bell"
//!     [eos]
//!     type = "MyTait"
//!     [integrator]
//!     type = "SymplecticEuler"
//!     [wall]
//!     type = "Dynamic"
//!     [viscosity]
//!     type = "Artificial"
//!     alpha = 0.1
//!     [density_diffusion]
//!     type = "None"
//!     [run]
//!     end_time = 0.01
//!     [[gauges]]
//!     type = "MaxDensity"
//!     name = "rho_max"
//!     [[pair_passes]]
//!     type = "Drag"
//!     k = 50.0
//! "#;
//! let scene = Scene::from_toml(text, &[]).expect("scene");
//!
//! // A misspelt name lists the registered ones.
//! let bad = Scene::from_toml(&text.replace("\"Bell\"", "\"Bel\""), &[]).unwrap_err();
//! assert!(bad.to_string().contains("expected `Bell`"), "{bad}");
//!
//! // The usual path: run the scene into a run folder; each gauge is a column of gauges.csv.
//! let dir = std::env::temp_dir().join(format!("ressac-guide-{}", std::process::id()));
//! let outcome = ressac_core::run::run_scene(&scene, &dir, &mut |_| {}).expect("run");
//! assert!(outcome.failure.is_none(), "{:?}", outcome.failure);
//! // GaugeTable reads it back strictly (a bad cell is an error naming its line and column).
//! let table = ressac_core::gauges::GaugeTable::read(&dir.join("gauges.csv")).unwrap();
//! assert_eq!(table.columns, ["t", "rho_max"]);
//! let (_, rho_max) = *table.required_series("rho_max").unwrap().last().unwrap();
//! // Hydrostatic: the bottom row starts at ρ ≈ ρ0 + ρ0 g h / c0² ≈ 1009 kg/m³
//! // (c0 = 10 sqrt(g h), so the density varies by about 1 %).
//! assert!(rho_max > 1005.0 && rho_max < 1015.0, "{rho_max}");
//! std::fs::remove_dir_all(&dir).ok();
//!
//! // Or drive the loop in Rust: build, then advance.
//! let mut sim = scene.build_2d().expect("build");
//! assert!(sim.system.force.describe().contains("Bell"));
//! while sim.time < scene.run.end_time - 1e-12 {
//!     sim.advance(scene.run.end_time).expect("step");
//! }
//! assert!(sim.step >= 5);
//! // The pass's share of the accelerations: evaluate with and without it.
//! sim.system.evaluate(sim.time).unwrap();
//! let with = sim.system.particles.acceleration.clone();
//! let passes = std::mem::take(&mut sim.system.extra_passes);
//! assert_eq!(passes.len(), 1);
//! sim.system.evaluate(sim.time).unwrap();
//! let p = &sim.system.particles;
//! let largest = (0..p.fluid_count)
//!     .map(|i| (with[i] - p.acceleration[i]).length())
//!     .fold(0.0, f64::max);
//! assert!(largest > 0.0, "the drag changed nothing");
//! sim.system.extra_passes = passes;
//! ```
//!
//! A pair pass runs in every evaluation, the first included. Note that the force time-step
//! criterion only sees the accelerations of the interaction pass, not those added by extra
//! passes or [`WallModel::add_forces`]; a viscous pass reports its ν through
//! [`ExtraPairPass::time_step_viscosity`] so that the viscous criterion `dt ≤ 0.125 h² / ν`
//! covers it. [`run_built`](crate::run::run_built) runs a simulation built (or changed) in
//! Rust exactly as [`run_scene`](crate::run::run_scene) runs a scene.
//!
//! ## Testing a plugin
//!
//! [`crate::testing`] holds the checks Ressac's own kernels pass: [`radial_integral`]
//! (`∫ W dV = 1` in 1, 2, 3 dimensions), [`lattice_moments`] (on a regular lattice
//! `Σ V_j W_ij ≈ 1`, `Σ V_j ∇W_ij = 0`, `Σ V_j (x_j − x_i) ⊗ ∇W(x_j − x_i) ≈ −I`) and
//! [`gradient_consistency`] (`f'` against a finite difference of `f`):
//!
//! ```
//! use ressac_core::kernel::Kernel;
//! use ressac_core::testing::{gradient_consistency, lattice_moments, radial_integral};
//!
//! #[derive(Clone, Copy, Debug)]
//! struct Bell;
//! impl Kernel for Bell {
//!     fn support(&self) -> f64 { 2.0 }
//!     fn shape(&self, q: f64) -> f64 { if q < 2.0 { (1.0 - 0.25 * q * q).powi(3) } else { 0.0 } }
//!     fn shape_derivative(&self, q: f64) -> f64 {
//!         if q < 2.0 { -1.5 * q * (1.0 - 0.25 * q * q).powi(2) } else { 0.0 }
//!     }
//!     fn normalisation(&self, dim: usize) -> f64 {
//!         let pi = std::f64::consts::PI;
//!         [35.0 / 64.0, 1.0 / pi, 315.0 / (512.0 * pi)][dim - 1]
//!     }
//! }
//! for dim in 1..=3 {
//!     assert!((radial_integral(&Bell, dim) - 1.0).abs() < 1e-9);
//! }
//! let m = lattice_moments(&Bell, 2, 1.3);
//! assert!((m.sum_w - 1.0).abs() < 0.02, "Σ V W = {}", m.sum_w);
//! assert!(m.sum_gradient[0].abs() < 1e-9 && m.sum_gradient[1].abs() < 1e-9);
//! // −1.024 for this kernel at h/dx = 1.3: the lattice sum is a quadrature of the integral.
//! assert!((m.moment[0][0] + 1.0).abs() < 0.03, "moment {:?}", m.moment);
//! assert!(m.moment[0][1].abs() < 1e-9, "moment {:?}", m.moment);
//! assert!(gradient_consistency(&Bell) < 1e-6);
//! ```
//!
//! For an equation of state, check `density(pressure(ρ)) = ρ` and
//! `sound_speed² = dp/dρ` by a finite difference. For a wall model, an equation of state or a
//! pair pass, the hydrostatic check is the one that matters: still water in a tank must keep
//! its floor pressure at `ρ g h` and stay still. Write the scene with your plugin in it (as
//! `examples/ressac/tests/common/mod.rs` does with `still_water_2d`), run it for about a second with
//! [`run_scene`](crate::run::run_scene) (gauges land in `gauges.csv`), and compare the mean of
//! a `PressureProbe` at the floor over the last part of the run with `ρ g h`
//! (`examples/ressac/tests/physics.rs`: within 5 % at 15 particles across the depth). Make the test
//! able to fail: run it once with a deliberately wrong plugin (a kernel with the wrong
//! normalisation, a wall with no force) and see it fail. Run physics tests with
//! `cargo test --release`.
//!
//! [`Kernel`]: crate::kernel::Kernel
//! [`Kernel::shape`]: crate::kernel::Kernel::shape
//! [`Kernel::shape_derivative`]: crate::kernel::Kernel::shape_derivative
//! [`Kernel::shape_derivative_over_q`]: crate::kernel::Kernel::shape_derivative_over_q
//! [`Kernel::support`]: crate::kernel::Kernel::support
//! [`Kernel::normalisation`]: crate::kernel::Kernel::normalisation
//! [`KernelPlugin`]: crate::plugin::KernelPlugin
//! [`DynKernel`]: crate::kernel::DynKernel
//! [`clone_via_json`]: crate::scene::clone_via_json
//! [`KernelEval::gradient_factor`]: crate::kernel::KernelEval::gradient_factor
//! [`PassInput::pressure_term`]: crate::force::PassInput::pressure_term
//! [`EquationOfState`]: crate::eos::EquationOfState
//! [`EquationOfState::pressure`]: crate::eos::EquationOfState::pressure
//! [`EquationOfState::density`]: crate::eos::EquationOfState::density
//! [`EquationOfState::sound_speed`]: crate::eos::EquationOfState::sound_speed
//! [`EquationOfState::calibrate`]: crate::eos::EquationOfState::calibrate
//! [`EquationOfState::evaluate`]: crate::eos::EquationOfState::evaluate
//! [`Integrator`]: crate::integrator::Integrator
//! [`Integrator::step`]: crate::integrator::Integrator::step
//! [`Integrator::evaluations_per_step`]: crate::integrator::Integrator::evaluations_per_step
//! [`Integrator::reorder`]: crate::integrator::Integrator::reorder
//! [`Integrator::save_state`]: crate::integrator::Integrator::save_state
//! [`Integrator::restore_state`]: crate::integrator::Integrator::restore_state
//! [`reorder_strided`]: crate::integrator::reorder_strided
//! [`OdeState`]: crate::integrator::OdeState
//! [`OdeSystem::evaluate`]: crate::integrator::OdeSystem::evaluate
//! [`WallPlugin`]: crate::wall::WallPlugin
//! [`WallPlugin::build_2d`]: crate::wall::WallPlugin::build_2d
//! [`WallModel`]: crate::wall::WallModel
//! [`WallModel::boundary_in_sums`]: crate::wall::WallModel::boundary_in_sums
//! [`WallModel::prepare`]: crate::wall::WallModel::prepare
//! [`WallModel::add_forces`]: crate::wall::WallModel::add_forces
//! [`WallModel::potential_energy`]: crate::wall::WallModel::potential_energy
//! [`WallModel::needs_viscous_velocity`]: crate::wall::WallModel::needs_viscous_velocity
//! [`WallPrepare`]: crate::wall::WallPrepare
//! [`WallForces`]: crate::wall::WallForces
//! [`GaugePlugin`]: crate::gauges::GaugePlugin
//! [`GaugePlugin::validate`]: crate::gauges::GaugePlugin::validate
//! [`Gauge`]: crate::gauges::Gauge
//! [`Gauge::measure`]: crate::gauges::Gauge::measure
//! [`Gauge::save_state`]: crate::gauges::Gauge::save_state
//! [`Gauge::restore_state`]: crate::gauges::Gauge::restore_state
//! [`GaugeView`]: crate::gauges::GaugeView
//! [`GaugeView::tank_position`]: crate::gauges::GaugeView::tank_position
//! [`Motion`]: crate::motion::Motion
//! [`ViscosityTerm`]: crate::pair_terms::ViscosityTerm
//! [`DiffusionTerm`]: crate::pair_terms::DiffusionTerm
//! [`ViscosityChoice`]: crate::pair_terms::ViscosityChoice
//! [`DiffusionChoice`]: crate::pair_terms::DiffusionChoice
//! [`ExtraPairPass`]: crate::force::ExtraPairPass
//! [`ExtraPairPass::time_step_viscosity`]: crate::force::ExtraPairPass::time_step_viscosity
//! [`PairPassPlugin`]: crate::force::PairPassPlugin
//! [`ExtraPairPass::add`]: crate::force::ExtraPairPass::add
//! [`PassInput`]: crate::force::PassInput
//! [`PassOutput`]: crate::force::PassOutput
//! [`Particles::anchor`]: crate::particles::Particles::anchor
//! [`Particles::viscous_velocity`]: crate::particles::Particles::viscous_velocity
//! [`SceneError`]: crate::SceneError
//! [`Scene::from_document`]: crate::scene::Scene::from_document
//! [`Simulation::advance`]: crate::simulation::Simulation::advance
//! [`radial_integral`]: crate::testing::radial_integral
//! [`lattice_moments`]: crate::testing::lattice_moments
//! [`gradient_consistency`]: crate::testing::gradient_consistency
